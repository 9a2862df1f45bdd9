//! The connections of a system checked against the FMUs' descriptions and resolved to buffer
//! slots: each component's connected and recorded variables in one buffer per type (one
//! Get/Set call moves them all), and the routes between them.

use std::collections::HashMap;
use std::sync::Arc;

use fmi2_schema::{Causality, ValueType};

use super::fmu::{Fmu, Instance, ScalarVariable};
use super::ssd::SystemStructure;
use super::{CosimError, Options, VariablePath};

/// The connected or recorded variables of one component, by type, with one buffer each so
/// that one Get/Set call moves them all. Enumerations have a buffer of their own: FMI 3.0
/// moves them with other functions than Integers.
#[derive(Default)]
pub(crate) struct Channels {
    real: (Vec<u32>, Vec<f64>),
    integer: (Vec<u32>, Vec<i32>),
    enumeration: (Vec<u32>, Vec<i32>),
    boolean: (Vec<u32>, Vec<i32>),
    /// For messages: the name of each Real, in order.
    real_names: Vec<String>,
    /// The slot of each value reference already added, by type.
    slots: HashMap<(ValueType, u32), usize>,
}

impl Channels {
    /// The index of `v` in its type's buffer, added if new.
    pub(crate) fn slot(&mut self, v: &ScalarVariable) -> (ValueType, usize) {
        let (list, kind) = match v.value_type {
            ValueType::Real => (&mut self.real.0, ValueType::Real),
            ValueType::Boolean => (&mut self.boolean.0, ValueType::Boolean),
            ValueType::Enumeration => (&mut self.enumeration.0, ValueType::Enumeration),
            _ => (&mut self.integer.0, ValueType::Integer),
        };
        if let Some(&i) = self.slots.get(&(kind, v.value_reference)) {
            return (kind, i);
        }
        self.slots.insert((kind, v.value_reference), list.len());
        list.push(v.value_reference);
        match kind {
            ValueType::Real => {
                self.real.1.push(0.0);
                self.real_names.push(v.name.clone());
            }
            ValueType::Boolean => self.boolean.1.push(0),
            ValueType::Enumeration => self.enumeration.1.push(0),
            _ => self.integer.1.push(0),
        }
        (kind, list.len() - 1)
    }

    pub(crate) fn value(&self, (kind, i): (ValueType, usize)) -> f64 {
        match kind {
            ValueType::Real => self.real.1[i],
            ValueType::Boolean => f64::from(self.boolean.1[i]),
            ValueType::Enumeration => f64::from(self.enumeration.1[i]),
            _ => f64::from(self.integer.1[i]),
        }
    }

    pub(crate) fn read(&mut self, instance: &mut Instance) -> Result<(), CosimError> {
        if !self.real.0.is_empty() {
            instance.get_real(&self.real.0, &mut self.real.1)?;
        }
        if !self.integer.0.is_empty() {
            instance.get_integer(&self.integer.0, &mut self.integer.1)?;
        }
        if !self.enumeration.0.is_empty() {
            instance.get_enumeration(&self.enumeration.0, &mut self.enumeration.1)?;
        }
        if !self.boolean.0.is_empty() {
            instance.get_boolean(&self.boolean.0, &mut self.boolean.1)?;
        }
        Ok(())
    }

    pub(crate) fn write(&self, instance: &mut Instance) -> Result<(), CosimError> {
        if !self.real.0.is_empty() {
            instance.set_real(&self.real.0, &self.real.1)?;
        }
        if !self.integer.0.is_empty() {
            instance.set_integer(&self.integer.0, &self.integer.1)?;
        }
        if !self.enumeration.0.is_empty() {
            instance.set_enumeration(&self.enumeration.0, &self.enumeration.1)?;
        }
        if !self.boolean.0.is_empty() {
            instance.set_boolean(&self.boolean.0, &self.boolean.1)?;
        }
        Ok(())
    }

    /// The first Real that is not finite.
    pub(crate) fn non_finite(&self) -> Option<(&str, f64)> {
        self.real.1.iter().position(|v| !v.is_finite()).map(|i| (self.real_names[i].as_str(), self.real.1[i]))
    }
}

/// One connection, resolved to buffer slots: y = factor x + offset.
pub(crate) struct Route {
    pub(crate) from: (usize, (ValueType, usize)),
    pub(crate) to: (usize, (ValueType, usize)),
    pub(crate) factor: f64,
    pub(crate) offset: f64,
}

impl Route {
    /// Carries the output to the input, y = factor x + offset for a Real; returns whether the
    /// input's value changed.
    pub(crate) fn carry(&self, outputs: &[Channels], inputs: &mut [Channels]) -> bool {
        let x = outputs[self.from.0].value(self.from.1);
        let target = &mut inputs[self.to.0];
        let (kind, i) = self.to.1;
        match kind {
            ValueType::Real => {
                let y = self.factor * x + self.offset;
                let changed = target.real.1[i].to_bits() != y.to_bits();
                target.real.1[i] = y;
                changed
            }
            ValueType::Boolean => std::mem::replace(&mut target.boolean.1[i], x as i32) != x as i32,
            ValueType::Enumeration => std::mem::replace(&mut target.enumeration.1[i], x as i32) != x as i32,
            _ => std::mem::replace(&mut target.integer.1[i], x as i32) != x as i32,
        }
    }
}

pub(crate) fn index_of(
    names: &[String],
    index: &HashMap<&str, usize>,
    name: &str,
    what: &str,
) -> Result<usize, CosimError> {
    index.get(name).copied().ok_or_else(|| {
        // A system of thousands of components is named by its first few.
        let shown: Vec<&str> = names.iter().take(12).map(String::as_str).collect();
        let more =
            if names.len() > shown.len() { format!(" and {} more", names.len() - shown.len()) } else { String::new() };
        CosimError::Wiring(format!("{what}: the system has no component {name} (it has {}{more})", shown.join(", ")))
    })
}

/// Finds components and their variables, with messages that name them.
pub(crate) struct Lookup<'a> {
    pub(crate) names: &'a [String],
    pub(crate) index: &'a HashMap<&'a str, usize>,
    pub(crate) fmus: Vec<Arc<Fmu>>,
}

impl Lookup<'_> {
    pub(crate) fn component(&self, name: &str, what: &str) -> Result<usize, CosimError> {
        index_of(self.names, self.index, name, what)
    }

    pub(crate) fn variable(&self, component: usize, name: &str) -> Result<ScalarVariable, CosimError> {
        let fmu = &self.fmus[component];
        fmu.description.variable(name).cloned().ok_or_else(|| {
            let file = fmu.path.file_name().map(|f| f.to_string_lossy().into_owned()).unwrap_or_default();
            let component = &self.names[component];
            CosimError::Wiring(match fmu.description.unsupported(name) {
                Some(why) => format!("{component}.{name} ({file}) {why}"),
                None => format!("component {component} ({file}) has no variable {name}"),
            })
        })
    }
}

/// The connections checked against the FMUs and resolved to buffer slots.
pub(crate) struct Wiring {
    pub(crate) outputs: Vec<Channels>,
    pub(crate) inputs: Vec<Channels>,
    pub(crate) routes: Vec<Route>,
    /// Each driven input, with the connection that drives it (as shown in messages).
    pub(crate) connected_inputs: HashMap<(usize, u32), String>,
}

impl Wiring {
    pub(crate) fn of(lookup: &Lookup, structure: &SystemStructure) -> Result<Wiring, CosimError> {
        let count = lookup.names.len();
        let mut wiring = Wiring {
            outputs: (0..count).map(|_| Channels::default()).collect(),
            inputs: (0..count).map(|_| Channels::default()).collect(),
            routes: Vec::new(),
            connected_inputs: HashMap::new(),
        };
        for c in &structure.connections {
            let shown = format!("{}.{} -> {}.{}", c.start_element, c.start_connector, c.end_element, c.end_connector);
            let (from, to) = (lookup.component(&c.start_element, &shown)?, lookup.component(&c.end_element, &shown)?);
            let (output, input) = (lookup.variable(from, &c.start_connector)?, lookup.variable(to, &c.end_connector)?);
            let refuse = |why: String| Err(CosimError::Wiring(format!("connection {shown}: {why}")));
            if output.causality != Causality::Output {
                return refuse(format!("{}.{} is {}, not an output", c.start_element, output.name, output.causality));
            }
            if input.causality != Causality::Input {
                return refuse(format!("{}.{} is {}, not an input", c.end_element, input.name, input.causality));
            }
            if !output.value_type.connects_to(input.value_type) || output.value_type == ValueType::String {
                return refuse(format!("a {} output cannot drive a {} input", output.value_type, input.value_type));
            }
            if output.value_type != ValueType::Real && (c.factor != 1.0 || c.offset != 0.0) {
                return refuse("a linear transformation applies to Real connections only".into());
            }
            if let Some(earlier) = wiring.connected_inputs.insert((to, input.value_reference), shown.clone()) {
                return refuse(format!("{}.{} is already driven by {earlier}", c.end_element, input.name));
            }
            wiring.routes.push(Route {
                from: (from, wiring.outputs[from].slot(&output)),
                to: (to, wiring.inputs[to].slot(&input)),
                factor: c.factor,
                offset: c.offset,
            });
        }
        Ok(wiring)
    }
}

pub(crate) type RecordSlots = Vec<(usize, (ValueType, usize))>;

/// The recorded variables (default: every connected output): their names, per-component
/// buffers and slots.
pub(crate) fn recording(
    lookup: &Lookup,
    structure: &SystemStructure,
    options: &Options,
) -> Result<(Vec<VariablePath>, Vec<Channels>, RecordSlots), CosimError> {
    let wanted: Vec<VariablePath> = match &options.record {
        Some(list) => list.clone(),
        None => {
            let mut all = Vec::new();
            let mut seen = std::collections::HashSet::new();
            for c in &structure.connections {
                if seen.insert((c.start_element.as_str(), c.start_connector.as_str())) {
                    all.push(VariablePath { component: c.start_element.clone(), variable: c.start_connector.clone() });
                }
            }
            all
        }
    };
    let mut asked = std::collections::HashSet::new();
    if let Some(twice) = wanted.iter().find(|p| !asked.insert(*p)) {
        return Err(CosimError::Wiring(format!("--record {twice} is asked for twice")));
    }
    let mut recorded: Vec<Channels> = (0..lookup.names.len()).map(|_| Channels::default()).collect();
    let mut slots = Vec::with_capacity(wanted.len());
    for p in &wanted {
        let component = lookup.component(&p.component, &format!("--record {p}"))?;
        let v = lookup.variable(component, &p.variable)?;
        if v.value_type == ValueType::String {
            return Err(CosimError::Wiring(format!("--record {p}: String variables cannot be recorded")));
        }
        slots.push((component, recorded[component].slot(&v)));
    }
    Ok((wanted, recorded, slots))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fmu::ModelDescription;

    fn variable(name: &str) -> ScalarVariable {
        let description = ModelDescription::parse(crate::fmu::tests::DESCRIPTION).unwrap();
        description.variable(name).unwrap().clone()
    }

    #[test]
    fn a_variable_has_one_slot_in_its_type_s_buffer() {
        let mut channels = Channels::default();
        let (y, n, mode) = (variable("y"), variable("n"), variable("mode"));
        assert_eq!(channels.slot(&y), (ValueType::Real, 0));
        assert_eq!(channels.slot(&n), (ValueType::Integer, 0));
        // An Enumeration has a buffer of its own (FMI 3.0 moves it as an Int64).
        assert_eq!(channels.slot(&mode), (ValueType::Enumeration, 0));
        assert_eq!(channels.slot(&y), (ValueType::Real, 0), "asked again, the same slot");
        let buffers = (channels.real.0.clone(), channels.integer.0.clone(), channels.enumeration.0.clone());
        assert_eq!(buffers, (vec![0], vec![4], vec![3]));
        channels.real.1[0] = f64::NAN;
        assert!(matches!(channels.non_finite(), Some(("y", v)) if v.is_nan()));
    }

    #[test]
    fn a_route_carries_factor_times_output_plus_offset_and_says_whether_the_input_changed() {
        let (mut outputs, mut inputs) = (vec![Channels::default()], vec![Channels::default(), Channels::default()]);
        let from = (0, outputs[0].slot(&variable("y")));
        let real = Route { from, to: (1, inputs[1].slot(&variable("y"))), factor: 2.0, offset: 0.5 };
        let integer = Route { from, to: (0, inputs[0].slot(&variable("n"))), factor: 1.0, offset: 0.0 };
        outputs[0].real.1[0] = 1.25;
        assert!(real.carry(&outputs, &mut inputs));
        assert_eq!(inputs[1].real.1[0], 3.0);
        assert!(!real.carry(&outputs, &mut inputs), "the same value again: unchanged");
        // A Real output into an Integer input is truncated as a C cast does.
        assert!(integer.carry(&outputs, &mut inputs));
        assert_eq!(inputs[0].integer.1[0], 1);
        assert_eq!(inputs[0].value((ValueType::Integer, 0)), 1.0);
    }
}
