//! FMI 2.0 as types, shared by the FMU crate (which writes modelDescription.xml and exports the
//! C functions) and by the co-simulation master (which reads descriptions and calls the
//! functions): one definition of the ABI, and of what a variable's causality, variability and
//! type are.

pub mod edit;
pub mod types;

use std::fmt;

/// A scalar variable's causality (FMI 2.0 section 2.2.7), spelled in modelDescription.xml as
/// [`Causality::as_str`] gives it. A variable without the attribute is [`Causality::Local`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Causality {
    Parameter,
    CalculatedParameter,
    Input,
    Output,
    Local,
    Independent,
}

/// A scalar variable's variability (FMI 2.0 section 2.2.7). A variable without the attribute
/// is [`Variability::Continuous`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Variability {
    Constant,
    Fixed,
    Tunable,
    Discrete,
    Continuous,
}

/// What a scalar variable holds: the element inside its `<ScalarVariable>`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ValueType {
    Real,
    Integer,
    Boolean,
    Enumeration,
    String,
}

/// An attribute or element name that is not one of the standard's.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct UnknownName {
    /// What was being read: "causality", "variability" or "variable type".
    pub what: &'static str,
    pub name: String,
}

impl fmt::Display for UnknownName {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{:?} is not an FMI 2.0 {}", self.name, self.what)
    }
}

impl std::error::Error for UnknownName {}

/// The name table of an enum: its spelling in modelDescription.xml, both ways.
macro_rules! spelled {
    ($type:ident, $what:literal, { $($variant:ident => $text:literal),+ $(,)? }) => {
        impl $type {
            /// Every value, in the standard's order.
            pub const ALL: &'static [$type] = &[$($type::$variant),+];

            /// The spelling in modelDescription.xml.
            pub fn as_str(self) -> &'static str {
                match self {
                    $($type::$variant => $text),+
                }
            }
        }

        impl std::str::FromStr for $type {
            type Err = UnknownName;

            /// # Errors
            /// [`UnknownName`] for any text that is not one of the standard's spellings (they
            /// are case-sensitive).
            fn from_str(text: &str) -> Result<Self, UnknownName> {
                match text {
                    $($text => Ok($type::$variant),)+
                    _ => Err(UnknownName { what: $what, name: text.to_owned() }),
                }
            }
        }

        impl fmt::Display for $type {
            fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str(self.as_str())
            }
        }
    };
}

spelled!(Causality, "causality", {
    Parameter => "parameter",
    CalculatedParameter => "calculatedParameter",
    Input => "input",
    Output => "output",
    Local => "local",
    Independent => "independent",
});

spelled!(Variability, "variability", {
    Constant => "constant",
    Fixed => "fixed",
    Tunable => "tunable",
    Discrete => "discrete",
    Continuous => "continuous",
});

spelled!(ValueType, "variable type", {
    Real => "Real",
    Integer => "Integer",
    Boolean => "Boolean",
    Enumeration => "Enumeration",
    String => "String",
});

impl Causality {
    /// What a description means by leaving the attribute out.
    pub const DEFAULT: Causality = Causality::Local;

    /// Whether an importer may set a variable of this causality at all: parameters and
    /// inputs (FMI 2.0 section 2.2.7; a calculated parameter is computed by the FMU).
    pub fn is_settable(self) -> bool {
        matches!(self, Causality::Parameter | Causality::Input)
    }
}

impl Variability {
    /// What a description means by leaving the attribute out.
    pub const DEFAULT: Variability = Variability::Continuous;
}

impl ValueType {
    /// Whether a value of `self` may be passed to a variable of `other`: the same type, or an
    /// Enumeration and an Integer (FMI 2.0 passes both through fmi2Get/SetInteger).
    ///
    /// ```
    /// use fmi2_schema::ValueType;
    /// assert!(ValueType::Enumeration.connects_to(ValueType::Integer));
    /// assert!(!ValueType::Real.connects_to(ValueType::Integer));
    /// ```
    pub fn connects_to(self, other: ValueType) -> bool {
        use ValueType::*;
        self == other || matches!((self, other), (Integer, Enumeration) | (Enumeration, Integer))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_spelling_reads_back_as_its_value() {
        for &c in Causality::ALL {
            assert_eq!(c.as_str().parse::<Causality>(), Ok(c));
        }
        for &v in Variability::ALL {
            assert_eq!(v.as_str().parse::<Variability>(), Ok(v));
        }
        for &t in ValueType::ALL {
            assert_eq!(t.as_str().parse::<ValueType>(), Ok(t));
        }
    }

    #[test]
    fn the_standards_spellings_are_case_sensitive_and_complete() {
        // FMI 2.0.4, Table "causality" and "variability" of fmi2ScalarVariable.
        let causalities = ["parameter", "calculatedParameter", "input", "output", "local", "independent"];
        assert_eq!(Causality::ALL.iter().map(|c| c.as_str()).collect::<Vec<_>>(), causalities);
        let variabilities = ["constant", "fixed", "tunable", "discrete", "continuous"];
        assert_eq!(Variability::ALL.iter().map(|v| v.as_str()).collect::<Vec<_>>(), variabilities);
        let wrong = "Parameter".parse::<Causality>().unwrap_err();
        assert_eq!(wrong.to_string(), "\"Parameter\" is not an FMI 2.0 causality");
        assert!("calculatedparameter".parse::<Causality>().is_err());
        assert!("real".parse::<ValueType>().is_err());
    }

    #[test]
    fn only_parameters_and_inputs_are_settable() {
        let settable: Vec<_> = Causality::ALL.iter().filter(|c| c.is_settable()).collect();
        assert_eq!(settable, [&Causality::Parameter, &Causality::Input]);
    }

    #[test]
    fn integers_and_enumerations_connect_both_ways_and_nothing_else_mixes() {
        for &a in ValueType::ALL {
            for &b in ValueType::ALL {
                let mixed = matches!(
                    (a, b),
                    (ValueType::Integer, ValueType::Enumeration) | (ValueType::Enumeration, ValueType::Integer)
                );
                assert_eq!(a.connects_to(b), a == b || mixed, "{a} to {b}");
            }
        }
    }
}
