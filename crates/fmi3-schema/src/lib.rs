//! FMI 3.0 as types, shared by the FMU crate (which exports the C functions) and by the
//! co-simulation master (which loads and calls them): one definition of the ABI, as
//! `fmi2-schema` is for FMI 2.0 (docs/fmi.md, "FMI 3.0").

pub mod types;

/// The type element of a variable in an FMI 3.0 modelDescription.xml (`<Float64 .../>`), which
/// in FMI 3.0 is the variable's element itself.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum VariableType {
    Float32,
    Float64,
    Int8,
    UInt8,
    Int16,
    UInt16,
    Int32,
    UInt32,
    Int64,
    UInt64,
    Boolean,
    String,
    Binary,
    Enumeration,
    Clock,
}

impl VariableType {
    /// Every type, in the order of the standard's schema (fmi3Variable.xsd).
    pub const ALL: &'static [VariableType] = &[
        VariableType::Float32,
        VariableType::Float64,
        VariableType::Int8,
        VariableType::UInt8,
        VariableType::Int16,
        VariableType::UInt16,
        VariableType::Int32,
        VariableType::UInt32,
        VariableType::Int64,
        VariableType::UInt64,
        VariableType::Boolean,
        VariableType::String,
        VariableType::Binary,
        VariableType::Enumeration,
        VariableType::Clock,
    ];

    /// The element's name in modelDescription.xml.
    pub fn as_str(self) -> &'static str {
        match self {
            VariableType::Float32 => "Float32",
            VariableType::Float64 => "Float64",
            VariableType::Int8 => "Int8",
            VariableType::UInt8 => "UInt8",
            VariableType::Int16 => "Int16",
            VariableType::UInt16 => "UInt16",
            VariableType::Int32 => "Int32",
            VariableType::UInt32 => "UInt32",
            VariableType::Int64 => "Int64",
            VariableType::UInt64 => "UInt64",
            VariableType::Boolean => "Boolean",
            VariableType::String => "String",
            VariableType::Binary => "Binary",
            VariableType::Enumeration => "Enumeration",
            VariableType::Clock => "Clock",
        }
    }

    /// The type whose element is named `name` (case-sensitive), if any.
    ///
    /// ```
    /// use fmi3_schema::VariableType;
    /// assert_eq!(VariableType::from_element("Float64"), Some(VariableType::Float64));
    /// assert_eq!(VariableType::from_element("Real"), None);
    /// ```
    pub fn from_element(name: &str) -> Option<VariableType> {
        VariableType::ALL.iter().copied().find(|t| t.as_str() == name)
    }
}

impl std::fmt::Display for VariableType {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_element_name_reads_back_as_its_type_and_they_are_the_schemas() {
        // FMI 3.0.2, section 2.4.7: the fifteen variable elements.
        let names = [
            "Float32",
            "Float64",
            "Int8",
            "UInt8",
            "Int16",
            "UInt16",
            "Int32",
            "UInt32",
            "Int64",
            "UInt64",
            "Boolean",
            "String",
            "Binary",
            "Enumeration",
            "Clock",
        ];
        assert_eq!(VariableType::ALL.iter().map(|t| t.as_str()).collect::<Vec<_>>(), names);
        for &t in VariableType::ALL {
            assert_eq!(VariableType::from_element(t.as_str()), Some(t));
        }
        assert_eq!(VariableType::from_element("float64"), None);
    }
}
