//! CSV fields as every reader of the file can take them: RFC 4180 quoting for a field that
//! holds a comma, a quote or a line break, and a guard against spreadsheet formula injection
//! for text cells (OWASP's advice: a cell that a spreadsheet would evaluate, because it starts
//! with `=`, `+`, `-`, `@`, a tab or a carriage return, is prefixed with a single quote unless
//! it is a number).

use std::borrow::Cow;

/// Whether a spreadsheet would read `field` as a formula: it starts with one of the characters
/// that open one, and it is not a plain finite number (`-1.5` and `+3e-2` stay numbers; `-inf` is text).
fn opens_a_formula(field: &str) -> bool {
    field.starts_with(['=', '+', '-', '@', '\t', '\r']) && !field.parse::<f64>().is_ok_and(f64::is_finite)
}

/// `field` made safe to stand as one cell of a CSV row.
pub fn field(field: &str) -> Cow<'_, str> {
    let guarded: Cow<str> = if opens_a_formula(field) { Cow::Owned(format!("'{field}")) } else { Cow::Borrowed(field) };
    if guarded.contains([',', '"', '\n', '\r']) {
        Cow::Owned(format!("\"{}\"", guarded.replace('"', "\"\"")))
    } else {
        guarded
    }
}

/// One CSV line (without its line break) of the fields.
pub fn line<S: AsRef<str>>(fields: impl IntoIterator<Item = S>) -> String {
    let mut out = String::new();
    for (k, f) in fields.into_iter().enumerate() {
        if k > 0 {
            out.push(',');
        }
        out.push_str(&field(f.as_ref()));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fields_are_quoted_and_formulas_defused() {
        assert_eq!(field("plant.u2"), "plant.u2");
        assert_eq!(field("a,b"), "\"a,b\"");
        assert_eq!(field("say \"hi\""), "\"say \"\"hi\"\"\"");
        assert_eq!(field("two\nlines"), "\"two\nlines\"");
        assert_eq!(field("=HYPERLINK(\"x\")"), "\"'=HYPERLINK(\"\"x\"\")\"");
        assert_eq!(field("@SUM(A1)"), "'@SUM(A1)");
        assert_eq!(field("-1.5e-3"), "-1.5e-3");
        assert_eq!(field("+2"), "+2");
        assert_eq!(field("-inf"), "'-inf");
        assert_eq!(field("-x"), "'-x");
        assert_eq!(line(["time", "a,b", "=1+1"]), "time,\"a,b\",'=1+1");
    }
}
