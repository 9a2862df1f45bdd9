//! Values set on the components: the SSD's bindings, the parameter sets and the settings of
//! `--set` or of a campaign, each read as its variable's type, and the master's one rule of
//! what may be set ([`super::fmu::ScalarVariable::settable`]).

use std::collections::HashMap;

use fmi2_schema::ValueType;

use super::fmu::{self, Instance, ScalarVariable};
use super::ssd::{self, ParameterValue, SystemStructure};
use super::wiring::Lookup;
use super::{CosimError, Options, VariablePath};

/// Sets the values, each later one winning: the SSD's bindings, the parameter sets, the
/// settings (which may not name a connected input).
pub(crate) fn assign_values(
    lookup: &Lookup,
    instances: &mut [Instance],
    structure: &SystemStructure,
    options: &Options,
    connected_inputs: &HashMap<(usize, u32), String>,
) -> Result<(), CosimError> {
    let mut assignments: Vec<(usize, String, ParameterValue)> = Vec::new();
    for (k, component) in structure.components.iter().enumerate() {
        for (name, value) in &component.parameters {
            assignments.push((k, name.clone(), value.clone()));
        }
    }
    for (component, path) in &options.parameter_sets {
        let shown = format!("--parameter-set {}", path.display());
        for (name, value) in ssd::read_parameter_set(path)? {
            let (k, name) = match component {
                Some(component) => (lookup.component(component, &shown)?, name),
                None => {
                    let target = VariablePath::parse(&name).map_err(|_| {
                        CosimError::Wiring(format!("{shown}: parameter \"{name}\" is not Component.variable (a set for one component is given as COMPONENT=FILE.ssv)"))
                    })?;
                    (lookup.component(&target.component, &shown)?, target.variable)
                }
            };
            assignments.push((k, name, value));
        }
    }
    for (k, name, value) in &assignments {
        let v = lookup.variable(*k, name)?;
        apply(&mut instances[*k], &v, &Parsed::Typed(value.clone()))?;
    }
    for setting in &options.settings {
        let k = lookup.component(&setting.target.component, &format!("--set {}", setting.target))?;
        let v = lookup.variable(k, &setting.target.variable)?;
        if let Some(connection) = connected_inputs.get(&(k, v.value_reference)) {
            return Err(CosimError::Wiring(format!(
                "--set {}: the input is driven by the connection {connection}, which would overwrite the value",
                setting.target
            )));
        }
        apply(&mut instances[k], &v, &Parsed::Text(&setting.value))?;
    }
    Ok(())
}

/// A value to set: from an SSD or .ssv (typed), or from the command line (text, parsed by
/// the variable's type).
pub(crate) enum Parsed<'a> {
    Typed(ParameterValue),
    Text(&'a str),
}

/// A value for one variable, of the variable's type.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Value {
    Real(f64),
    /// An Integer's or an Enumeration's value.
    Integer(i32),
    Boolean(bool),
}

/// `text` read as a value of `v` (a variable of `description`), as `--set` and a campaign's
/// values give it: a finite number for a Real, a whole number for an Integer, an item's name or
/// number for an Enumeration, true/false/1/0 for a Boolean. `target` names the variable in the
/// message. The campaign's checks call this too, so that what `check` accepts, a run can set.
pub fn parse_value(
    description: &fmu::ModelDescription,
    v: &ScalarVariable,
    target: &str,
    text: &str,
) -> Result<Value, CosimError> {
    v.settable(false).map_err(|why| CosimError::Wiring(format!("{target} {why}")))?;
    let wrong = || CosimError::Wiring(format!("{target} is {}; \"{text}\" does not fit it", v.value_type));
    match v.value_type {
        ValueType::Real => text.trim().parse::<f64>().ok().filter(|x| x.is_finite()).map(Value::Real).ok_or_else(wrong),
        ValueType::Integer | ValueType::Enumeration => {
            integer_value(description.items_of(v), v, target, text).map(Value::Integer)
        }
        ValueType::Boolean => match text.trim() {
            "true" | "1" => Ok(Value::Boolean(true)),
            "false" | "0" => Ok(Value::Boolean(false)),
            _ => Err(wrong()),
        },
        ValueType::String => {
            Err(CosimError::Wiring(format!("{target}: String variables cannot be set by this master")))
        }
    }
}

pub(crate) fn apply(instance: &mut Instance, v: &ScalarVariable, value: &Parsed) -> Result<(), CosimError> {
    let target = format!("{}.{}", instance.name, v.name);
    let wrong = |given: &str| CosimError::Wiring(format!("{target} is {}; {given} does not fit it", v.value_type));
    let typed = match value {
        Parsed::Text(text) => parse_value(&instance.fmu.description, v, &target, text)?,
        Parsed::Typed(given) => {
            v.settable(false).map_err(|why| CosimError::Wiring(format!("{target} {why}")))?;
            match (v.value_type, given) {
                (ValueType::Real, ParameterValue::Real(x)) => Value::Real(*x),
                (ValueType::Real, ParameterValue::Integer(i)) => Value::Real(f64::from(*i)),
                (ValueType::Integer | ValueType::Enumeration, ParameterValue::Integer(i)) => Value::Integer(*i),
                (ValueType::Integer | ValueType::Enumeration, ParameterValue::Enumeration(name)) => {
                    Value::Integer(integer_value(instance.fmu.description.items_of(v), v, &target, name)?)
                }
                (ValueType::Boolean, ParameterValue::Boolean(b)) => Value::Boolean(*b),
                (ValueType::String, _) => {
                    return Err(CosimError::Wiring(format!("{target}: String variables cannot be set by this master")))
                }
                (_, other) => return Err(wrong(&format!("{other:?}"))),
            }
        }
    };
    let vr = [v.value_reference];
    match typed {
        Value::Real(x) => instance.set_real(&vr, &[x]),
        Value::Integer(i) if v.value_type == ValueType::Enumeration => instance.set_enumeration(&vr, &[i]),
        Value::Integer(i) => instance.set_integer(&vr, &[i]),
        Value::Boolean(b) => instance.set_boolean(&vr, &[b as i32]),
    }
    .map_err(|e| match e {
        CosimError::Refused { component, function, time, message } => {
            CosimError::Refused { component, function, time, message: format!("setting {}: {message}", v.name) }
        }
        other => other,
    })
}

/// An Integer's or Enumeration's value from text: an item's name (an Enumeration's) or a
/// whole number.
pub(crate) fn integer_value(
    items: &[(String, i32)],
    v: &ScalarVariable,
    target: &str,
    text: &str,
) -> Result<i32, CosimError> {
    let text = text.trim();
    if let Some((_, value)) = items.iter().find(|(name, _)| name == text) {
        return Ok(*value);
    }
    let whole = text.parse::<f64>().ok().filter(|x| x.fract() == 0.0 && x.abs() <= f64::from(i32::MAX));
    match whole {
        Some(x) => Ok(x as i32),
        None if v.value_type == ValueType::Enumeration => {
            let known: Vec<String> = items.iter().map(|(n, k)| format!("{n} = {k}")).collect();
            Err(CosimError::Wiring(format!("{target}: \"{text}\" is not an item ({})", known.join(", "))))
        }
        None => Err(CosimError::Wiring(format!("{target} is Integer; \"{text}\" is not a whole number"))),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fmu::tests::DESCRIPTION;
    use fmi2_schema::Causality;

    #[test]
    fn enumerations_are_set_by_item_name_or_number() {
        let d = fmu::ModelDescription::parse(DESCRIPTION).unwrap();
        let mode = d.variable("mode").unwrap();
        assert_eq!(mode.value_type, ValueType::Enumeration);
        assert_eq!(integer_value(d.items_of(mode), mode, "c.mode", "voltage").unwrap(), 2);
        assert_eq!(integer_value(d.items_of(mode), mode, "c.mode", "1").unwrap(), 1);
        let e = integer_value(d.items_of(mode), mode, "c.mode", "sticky").unwrap_err().to_string();
        assert_eq!(e, "c.mode: \"sticky\" is not an item (force = 1, voltage = 2)");
        let n = d.variable("n").unwrap();
        assert!(integer_value(d.items_of(n), n, "c.n", "1.5").is_err());
        assert_eq!(d.variable("y").unwrap().causality, Causality::Output);
    }

    #[test]
    fn the_master_sets_parameters_and_unconnected_inputs_only_and_says_why_not() {
        let d = fmu::ModelDescription::parse(DESCRIPTION).unwrap();
        let mode = d.variable("mode").unwrap();
        assert_eq!(mode.settable(false), Ok(()));
        assert_eq!(mode.settable(true), Ok(()), "a parameter is never connected, so the flag cannot refuse it");
        let y = d.variable("y").unwrap();
        assert_eq!(y.settable(false), Err(fmu::NotSettable::Causality(Causality::Output)));
        let input = ScalarVariable { causality: Causality::Input, ..y.clone() };
        assert_eq!(input.settable(false), Ok(()));
        assert_eq!(input.settable(true), Err(fmu::NotSettable::ConnectedInput));
        let text = ScalarVariable { value_type: ValueType::String, ..input.clone() };
        assert_eq!(text.settable(false), Err(fmu::NotSettable::String));
        let e = parse_value(&d, y, "c.y", "1").unwrap_err().to_string();
        assert_eq!(e, "c.y is output: only parameters and inputs can be set");
    }
}
