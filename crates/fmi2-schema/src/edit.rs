//! Edits of a modelDescription.xml that keep everything else byte for byte: the XML is read
//! event by event and written back, and only the attributes asked for change. (What
//! `mvms export-plant` needs: the template's description with the exported plant's start
//! values.)

use quick_xml::events::attributes::Attribute;
use quick_xml::events::{BytesStart, Event};
use quick_xml::{Reader, Writer};

/// Why a description could not be edited.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum EditError {
    #[error("modelDescription.xml is not well-formed XML at byte {offset}: {reason}")]
    Malformed { offset: u64, reason: String },
    #[error("modelDescription.xml has no variable {0}")]
    NoVariable(String),
    #[error("variable {0} has no start value")]
    NoStart(String),
}

/// A start value as the description writes numbers: an integral value without a fraction,
/// any other with the shortest digits that read back to the same bits.
pub fn number_text(value: f64) -> String {
    if value.fract() == 0.0 && value.abs() < 1e15 {
        format!("{}", value as i64)
    } else {
        format!("{value:?}")
    }
}

/// `xml` with the start value of each named variable replaced.
///
/// # Errors
/// [`EditError`] if the XML is malformed, a name is no variable's, or a variable has no start.
///
/// ```
/// let xml = r#"<m><ModelVariables><ScalarVariable name="xi" valueReference="1"><Real start="0.05"/></ScalarVariable></ModelVariables></m>"#;
/// let edited = fmi2_schema::edit::with_start_values(xml, &[("xi".into(), 0.02)]).unwrap();
/// assert_eq!(edited, xml.replace("0.05", "0.02"));
/// ```
pub fn with_start_values(xml: &str, starts: &[(String, f64)]) -> Result<String, EditError> {
    let mut reader = Reader::from_str(xml);
    let mut writer = Writer::new(Vec::with_capacity(xml.len()));
    // The variable whose element is open, with its new start, and which starts were written.
    let mut open: Option<usize> = None;
    let mut done = vec![false; starts.len()];
    loop {
        let offset = reader.buffer_position();
        let malformed = |e: &dyn std::fmt::Display| EditError::Malformed { offset, reason: e.to_string() };
        let event = reader.read_event().map_err(|e| malformed(&e))?;
        let event = match event {
            Event::Eof => break,
            Event::Start(element) if element.name().as_ref() == b"ScalarVariable" => {
                open = variable_name(&element).and_then(|name| starts.iter().position(|(n, _)| *n == name));
                Event::Start(element)
            }
            Event::End(end) if end.name().as_ref() == b"ScalarVariable" => {
                open = None;
                Event::End(end)
            }
            Event::Empty(element) if open.is_some() && element.attributes().any(is_start) => {
                let k = open.take().unwrap_or_default();
                done[k] = true;
                Event::Empty(replace_start(&element, &number_text(starts[k].1)).map_err(|e| malformed(&e))?)
            }
            // The type element with children (an Enumeration's or a Real's annotations).
            Event::Start(element) if open.is_some() && element.attributes().any(is_start) => {
                let k = open.take().unwrap_or_default();
                done[k] = true;
                Event::Start(replace_start(&element, &number_text(starts[k].1)).map_err(|e| malformed(&e))?)
            }
            other => other,
        };
        writer.write_event(event).map_err(|e| EditError::Malformed { offset, reason: e.to_string() })?;
    }
    if let Some(k) = done.iter().position(|d| !d) {
        let name = &starts[k].0;
        return Err(if xml.contains(&format!("name=\"{name}\"")) {
            EditError::NoStart(name.clone())
        } else {
            EditError::NoVariable(name.clone())
        });
    }
    String::from_utf8(writer.into_inner()).map_err(|e| EditError::Malformed { offset: 0, reason: e.to_string() })
}

fn is_start(attribute: Result<Attribute<'_>, quick_xml::events::attributes::AttrError>) -> bool {
    attribute.is_ok_and(|a| a.key.as_ref() == b"start")
}

fn variable_name(element: &BytesStart<'_>) -> Option<String> {
    element
        .attributes()
        .flatten()
        .find(|a| a.key.as_ref() == b"name")
        .and_then(|a| String::from_utf8(a.value.into_owned()).ok())
}

/// The element with its `start` attribute's value replaced, the others as they were.
fn replace_start(
    element: &BytesStart<'_>,
    start: &str,
) -> Result<BytesStart<'static>, quick_xml::events::attributes::AttrError> {
    let name = String::from_utf8_lossy(element.name().as_ref()).into_owned();
    let mut edited = BytesStart::new(name);
    for attribute in element.attributes() {
        let attribute = attribute?;
        if attribute.key.as_ref() == b"start" {
            edited.push_attribute(Attribute { key: attribute.key, value: start.as_bytes().into() });
        } else {
            edited.push_attribute(attribute);
        }
    }
    Ok(edited.into_owned())
}

#[cfg(test)]
mod tests {
    use super::*;

    const XML: &str = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<fmiModelDescription fmiVersion=\"2.0\">\n  <ModelVariables>\n    <!-- the damping -->\n    <ScalarVariable name=\"xi\" valueReference=\"1\" causality=\"parameter\" description=\"ratio &amp; more\">\n      <Real unit=\"1\" start=\"0.05\" min=\"0\"/>\n    </ScalarVariable>\n    <ScalarVariable name=\"damping\" valueReference=\"2\">\n      <Integer start=\"1\"/>\n    </ScalarVariable>\n    <ScalarVariable name=\"y\" valueReference=\"3\" causality=\"output\">\n      <Real/>\n    </ScalarVariable>\n  </ModelVariables>\n</fmiModelDescription>\n";

    #[test]
    fn only_the_start_values_change_and_every_other_byte_stays() {
        let edited = with_start_values(XML, &[("xi".into(), 0.125), ("damping".into(), 5.0)]).unwrap();
        let expected = XML.replace("start=\"0.05\"", "start=\"0.125\"").replace("start=\"1\"", "start=\"5\"");
        assert_eq!(edited, expected);
        assert_eq!(with_start_values(XML, &[]).unwrap(), XML);
        // A type element with children keeps its closing tag.
        let open = XML.replace("<Integer start=\"1\"/>", "<Integer start=\"1\"><Tool/></Integer>");
        let edited = with_start_values(&open, &[("damping".into(), 2.0)]).unwrap();
        assert_eq!(edited, open.replace("start=\"1\"", "start=\"2\""));
    }

    #[test]
    fn numbers_are_written_to_read_back_to_the_bit() {
        assert_eq!(number_text(5.0), "5");
        assert_eq!(number_text(0.1 + 0.2), "0.30000000000000004");
        assert_eq!(number_text(1e300), "1e300");
        assert_eq!(number_text(0.1 + 0.2).parse::<f64>().unwrap(), 0.1 + 0.2);
    }

    #[test]
    fn a_missing_variable_a_variable_without_start_and_broken_xml_are_named() {
        assert_eq!(with_start_values(XML, &[("zeta".into(), 1.0)]), Err(EditError::NoVariable("zeta".into())));
        assert_eq!(with_start_values(XML, &[("y".into(), 1.0)]), Err(EditError::NoStart("y".into())));
        let broken = XML.replace("</ModelVariables>", "</ModelVariable>");
        assert!(matches!(with_start_values(&broken, &[("xi".into(), 1.0)]), Err(EditError::Malformed { .. })));
    }
}
