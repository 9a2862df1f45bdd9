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
    pub const NEWTON_METRE_SECOND_PER_RADIAN: Unit = Unit::new("N.m.s/rad", 1, 2, -1, 0, -1);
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
    /// For outputs: the inputs the output depends on at the same instant (direct
    /// feedthrough), in value-reference order; the ModelStructure declares them so that
    /// masters can find algebraic loops. The test suite checks them against what the model
    /// does, in every configuration (tests/python/fmi_interface/test_declarations.py).
    pub depends_on: Vec<ValueReference>,
}

impl Variable {
    /// An output by default; the constructors below set what differs. The value reference is
    /// the variable's position, which [`VariableTable::new`] gives it.
    fn new(name: &'static str, kind: Kind, description: &'static str) -> Self {
        Variable {
            vr: 0,
            name,
            kind,
            causality: Causality::Output,
            variability: Self::discrete_or_continuous(kind),
            description,
            start: None,
            min: None,
            max: None,
            depends_on: Vec::new(),
        }
    }

    fn discrete_or_continuous(kind: Kind) -> Variability {
        match kind {
            Kind::Real(_) => Variability::Continuous,
            _ => Variability::Discrete,
        }
    }

    /// A parameter, fixed after initialisation unless `.tunable()` follows.
    pub fn parameter(name: &'static str, kind: Kind, start: f64, description: &'static str) -> Self {
        Variable {
            causality: Causality::Parameter,
            variability: Variability::Fixed,
            ..Variable::new(name, kind, description).with_start(start)
        }
    }

    pub fn input(name: &'static str, kind: Kind, start: f64, description: &'static str) -> Self {
        Variable { causality: Causality::Input, ..Variable::new(name, kind, description).with_start(start) }
    }

    fn with_start(mut self, start: f64) -> Self {
        self.start = Some(start);
        self
    }

    /// An output that depends only on the internal state (see `.depends_on()`).
    pub fn output(name: &'static str, kind: Kind, description: &'static str) -> Self {
        Variable::new(name, kind, description)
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

    /// The output depends directly on these inputs (in any configuration of the model).
    pub fn depends_on(mut self, inputs: &[ValueReference]) -> Self {
        self.depends_on = inputs.to_vec();
        self.depends_on.sort_unstable();
        self.depends_on.dedup();
        self
    }

    /// The variable of a shared group placed at `first`: its dependencies, which count from the
    /// group's start, move with it (see `variable_group!`).
    pub fn shifted(mut self, first: ValueReference) -> Self {
        for input in &mut self.depends_on {
            *input += first;
        }
        self
    }
}

impl Kind {
    /// The kind as a user reads it in a message.
    pub fn describe(&self) -> String {
        match self {
            Kind::Real(unit) => format!("Real [{}]", unit.name),
            Kind::Integer => "Integer".into(),
            Kind::Boolean => "Boolean".into(),
            Kind::Enumeration(e) => format!("Integer ({})", e.name),
        }
    }
}

impl Variable {
    /// Whether `value` may be stored in this variable: finite, within the declared min and
    /// max, a whole number for an Integer, an item for a choice, 0 or 1 for a Boolean. The one
    /// check behind every way a value enters an instance (a set call, a restored FMU state, a
    /// plant file's defaults); the message names the variable and the value.
    #[inline]
    pub fn check(&self, value: f64) -> Result<(), ValueRefused> {
        let refused = |problem| ValueRefused { name: self.name, value, problem };
        if !value.is_finite() {
            return Err(refused(ValueProblem::NotFinite));
        }
        if let Some(min) = self.min.filter(|&min| value < min) {
            return Err(refused(ValueProblem::BelowMinimum(min)));
        }
        if let Some(max) = self.max.filter(|&max| value > max) {
            return Err(refused(ValueProblem::AboveMaximum(max)));
        }
        match self.kind {
            Kind::Real(_) => {}
            Kind::Integer | Kind::Enumeration(_) if value.fract() != 0.0 || value.abs() > f64::from(i32::MAX) => {
                return Err(refused(ValueProblem::NotWhole));
            }
            Kind::Boolean if value != 0.0 && value != 1.0 => return Err(refused(ValueProblem::NotBoolean)),
            Kind::Enumeration(e) if !e.contains(value as i32) => return Err(refused(ValueProblem::NotAnItem(e))),
            _ => {}
        }
        Ok(())
    }
}

/// A value that a variable does not take, and why: what [`Variable::check`] returns.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ValueRefused {
    pub name: &'static str,
    pub value: f64,
    pub problem: ValueProblem,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ValueProblem {
    NotFinite,
    BelowMinimum(f64),
    AboveMaximum(f64),
    /// An Integer or Enumeration value that is not a 32-bit whole number.
    NotWhole,
    NotBoolean,
    NotAnItem(&'static EnumerationType),
}

impl std::fmt::Display for ValueRefused {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let (name, value) = (self.name, self.value);
        match self.problem {
            ValueProblem::NotFinite => write!(f, "{name} = {value:?} refused, values must be finite"),
            ValueProblem::BelowMinimum(min) => write!(f, "{name} = {value:?} is below its minimum {min:?}"),
            ValueProblem::AboveMaximum(max) => write!(f, "{name} = {value:?} is above its maximum {max:?}"),
            ValueProblem::NotWhole => write!(f, "{name} = {value:?} is not a 32-bit whole number"),
            ValueProblem::NotBoolean => write!(f, "{name} = {value:?} is not a Boolean (0 or 1)"),
            ValueProblem::NotAnItem(e) => {
                let items: Vec<String> = e.items.iter().map(|(n, k, _)| format!("{n} = {k}")).collect();
                write!(f, "{name} = {value:?} is not an item of {} ({})", e.name, items.join(", "))
            }
        }
    }
}

impl std::error::Error for ValueRefused {}

/// A model's variables, checked once so that every value reference indexes its variable.
#[derive(Debug, Clone)]
pub struct VariableTable {
    variables: Vec<Variable>,
}

impl VariableTable {
    /// Gives each variable its position as value reference, and checks the invariants the
    /// plumbing and the XML writer rely on.
    pub fn new(mut variables: Vec<Variable>) -> Result<Self, DeclarationError> {
        for (index, v) in variables.iter_mut().enumerate() {
            v.vr = index as ValueReference;
        }
        for (index, v) in variables.iter().enumerate() {
            let wrong = |problem| DeclarationError { variable: v.name, problem };
            if variables[..index].iter().any(|w| w.name == v.name) {
                return Err(wrong(DeclarationProblem::DeclaredTwice));
            }
            let needs_start = v.causality != Causality::Output;
            if needs_start != v.start.is_some() {
                return Err(wrong(DeclarationProblem::Start));
            }
            if let (Kind::Enumeration(e), Some(start)) = (v.kind, v.start) {
                if !e.contains(start as i32) {
                    return Err(wrong(DeclarationProblem::StartNotAnItem { start, enumeration: e.name }));
                }
            }
            for &input in &v.depends_on {
                let declared = variables.get(input as usize);
                if v.causality != Causality::Output || declared.map(|d| d.causality) != Some(Causality::Input) {
                    return Err(wrong(DeclarationProblem::Dependency(input)));
                }
            }
            if v.description.is_empty() {
                return Err(wrong(DeclarationProblem::NoDescription));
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

/// A variable table that breaks an invariant of the plumbing: what [`VariableTable::new`]
/// returns, naming the variable.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("variable {variable}: {problem}")]
pub struct DeclarationError {
    pub variable: &'static str,
    pub problem: DeclarationProblem,
}

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum DeclarationProblem {
    #[error("its name is declared twice")]
    DeclaredTwice,
    #[error("a start value is given where it must not be (an output), or missing")]
    Start,
    #[error("its start {start} is not an item of {enumeration}")]
    StartNotAnItem { start: f64, enumeration: &'static str },
    #[error("it depends on value reference {0}, which is not an input (or it is not an output)")]
    Dependency(ValueReference),
    #[error("it has no description")]
    NoDescription,
}
