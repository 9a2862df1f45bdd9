//! Variable descriptors: the single source of truth of a model's interface.

use super::ValueReference;

/// A physical unit with its SI base-unit exponents, as modelDescription.xml declares it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Unit {
    pub name: &'static str,
    pub kg: i8,
    pub m: i8,
    pub s: i8,
    pub a: i8,
    pub rad: i8,
}

impl Unit {
    const fn new(name: &'static str, kg: i8, m: i8, s: i8, a: i8, rad: i8) -> Self {
        Unit { name, kg, m, s, a, rad }
    }
    pub const ONE: Unit = Unit::new("1", 0, 0, 0, 0, 0);
    pub const KILOGRAM: Unit = Unit::new("kg", 1, 0, 0, 0, 0);
    pub const METRE: Unit = Unit::new("m", 0, 1, 0, 0, 0);
    pub const SECOND: Unit = Unit::new("s", 0, 0, 1, 0, 0);
    pub const HERTZ: Unit = Unit::new("Hz", 0, 0, -1, 0, 0);
    pub const RADIAN: Unit = Unit::new("rad", 0, 0, 0, 0, 1);
    pub const RADIAN_PER_SECOND: Unit = Unit::new("rad/s", 0, 0, -1, 0, 1);
    pub const METRE_PER_SECOND: Unit = Unit::new("m/s", 0, 1, -1, 0, 0);
    pub const METRE_PER_SECOND2: Unit = Unit::new("m/s2", 0, 1, -2, 0, 0);
    pub const NEWTON: Unit = Unit::new("N", 1, 1, -2, 0, 0);
    pub const NEWTON_PER_METRE: Unit = Unit::new("N/m", 1, 0, -2, 0, 0);
    pub const NEWTON_SECOND_PER_METRE: Unit = Unit::new("N.s/m", 1, 0, -1, 0, 0);
    pub const AMPERE: Unit = Unit::new("A", 0, 0, 0, 1, 0);
    pub const VOLT: Unit = Unit::new("V", 1, 2, -3, -1, 0);
    pub const VOLT_SECOND_PER_METRE: Unit = Unit::new("V.s/m", 1, 1, -2, -1, 0);
    pub const OHM: Unit = Unit::new("Ohm", 1, 2, -3, -2, 0);
    pub const HENRY: Unit = Unit::new("H", 1, 2, -2, -2, 0);
    pub const NEWTON_PER_AMPERE: Unit = Unit::new("N/A", 1, 1, -2, -1, 0);
    pub const PER_SECOND: Unit = Unit::new("1/s", 0, 0, -1, 0, 0);
    pub const PER_SECOND2: Unit = Unit::new("1/s2", 0, 0, -2, 0, 0);
    pub const RADIAN_PER_SECOND2: Unit = Unit::new("rad/s2", 0, 0, -2, 0, 1);
    pub const NEWTON_METRE: Unit = Unit::new("N.m", 1, 2, -2, 0, 0);
}

/// An FMI 2.0 Enumeration type: a name and its (item name, value, description) list.
#[derive(Debug, PartialEq, Eq)]
pub struct EnumerationType {
    pub name: &'static str,
    pub description: &'static str,
    pub items: &'static [(&'static str, i32, &'static str)],
}

impl EnumerationType {
    pub fn contains(&self, value: i32) -> bool {
        self.items.iter().any(|(_, v, _)| *v == value)
    }
}

/// What a variable holds.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Kind {
    Real(Unit),
    Integer,
    Boolean,
    Enumeration(&'static EnumerationType),
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Causality {
    Parameter,
    Input,
    Output,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Variability {
    /// Set before initialisation, fixed afterwards.
    Fixed,
    /// May change between communication steps.
    Tunable,
    /// Changes only at communication points (integers, booleans).
    Discrete,
    Continuous,
}

/// One variable of a model's interface.
#[derive(Debug, Clone, PartialEq)]
pub struct Variable {
    pub vr: ValueReference,
    pub name: &'static str,
    pub kind: Kind,
    pub causality: Causality,
    pub variability: Variability,
    pub description: &'static str,
    /// Start value; required for parameters and inputs, absent for outputs.
    pub start: Option<f64>,
    pub min: Option<f64>,
    pub max: Option<f64>,
    /// For outputs: whether the output depends directly on the inputs (feedthrough), which
    /// the ModelStructure declares so that masters can detect algebraic loops.
    pub feedthrough: bool,
}

impl Variable {
    /// An output by default; the constructors below set what differs.
    fn new(vr: ValueReference, name: &'static str, kind: Kind, description: &'static str) -> Self {
        Variable {
            vr,
            name,
            kind,
            causality: Causality::Output,
            variability: Self::discrete_or_continuous(kind),
            description,
            start: None,
            min: None,
            max: None,
            feedthrough: false,
        }
    }

    fn discrete_or_continuous(kind: Kind) -> Variability {
        match kind {
            Kind::Real(_) => Variability::Continuous,
            _ => Variability::Discrete,
        }
    }

    /// A parameter, fixed after initialisation unless `.tunable()` follows.
    pub fn parameter(vr: ValueReference, name: &'static str, kind: Kind, start: f64, description: &'static str) -> Self {
        Variable {
            causality: Causality::Parameter,
            variability: Variability::Fixed,
            ..Variable::new(vr, name, kind, description).with_start(start)
        }
    }

    pub fn input(vr: ValueReference, name: &'static str, kind: Kind, start: f64, description: &'static str) -> Self {
        Variable {
            causality: Causality::Input,
            ..Variable::new(vr, name, kind, description).with_start(start)
        }
    }

    fn with_start(mut self, start: f64) -> Self {
        self.start = Some(start);
        self
    }

    /// An output that depends only on the internal state (see `.feedthrough()`).
    pub fn output(vr: ValueReference, name: &'static str, kind: Kind, description: &'static str) -> Self {
        Variable::new(vr, name, kind, description)
    }

    pub fn tunable(mut self) -> Self {
        self.variability = Variability::Tunable;
        self
    }

    pub fn min(mut self, min: f64) -> Self {
        self.min = Some(min);
        self
    }

    pub fn max(mut self, max: f64) -> Self {
        self.max = Some(max);
        self
    }

    /// The output depends directly on the current inputs.
    pub fn feedthrough(mut self) -> Self {
        self.feedthrough = true;
        self
    }
}

/// A model's variables, checked once so that every value reference indexes its variable.
#[derive(Debug, Clone)]
pub struct VariableTable {
    variables: Vec<Variable>,
}

impl VariableTable {
    /// Checks the invariants the plumbing and the XML writer rely on.
    pub fn new(variables: Vec<Variable>) -> Result<Self, String> {
        for (index, v) in variables.iter().enumerate() {
            if v.vr as usize != index {
                return Err(format!(
                    "variable {} has value reference {} at position {index}: value references must be dense and in order",
                    v.name, v.vr
                ));
            }
            if variables[..index].iter().any(|w| w.name == v.name) {
                return Err(format!("variable name {} is declared twice", v.name));
            }
            let needs_start = v.causality != Causality::Output;
            if needs_start != v.start.is_some() {
                return Err(format!("variable {}: start value given where it must not be, or missing", v.name));
            }
            if let (Kind::Enumeration(e), Some(start)) = (v.kind, v.start) {
                if !e.contains(start as i32) {
                    return Err(format!("variable {}: start {start} is not an item of {}", v.name, e.name));
                }
            }
            if v.description.is_empty() {
                return Err(format!("variable {} has no description", v.name));
            }
        }
        Ok(VariableTable { variables })
    }

    pub fn variables(&self) -> &[Variable] {
        &self.variables
    }

    pub fn get(&self, vr: ValueReference) -> Option<&Variable> {
        self.variables.get(vr as usize)
    }

    pub fn by_name(&self, name: &str) -> Option<&Variable> {
        self.variables.iter().find(|v| v.name == name)
    }

    pub fn len(&self) -> usize {
        self.variables.len()
    }

    pub fn is_empty(&self) -> bool {
        self.variables.is_empty()
    }
}
