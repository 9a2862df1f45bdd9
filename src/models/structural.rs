//! What the structural plant FMUs (`MvmsCondensedCB`, `MvmsCB`) share: reading their plant
//! data from resources/, finding its ports, and the parameters that choose damping, actuators
//! and the stepping form.

use std::path::PathBuf;

use crate::io::plant_data::PlantData;
use crate::lti::{StateSpace, Stepping};
use crate::model::{Causality, EnumerationType, ModelError, Resources, Values, VariableTable};
use crate::structure::plant::{Observation, PlantOptions, StructuralPlant};
use crate::structure::{Actuators, StructureError};

pub static STEPPING_TYPE: EnumerationType = EnumerationType {
    name: "Stepping",
    description: "How the exact zero-order hold is evaluated",
    items: &[
        ("modal", 1, "real block-diagonal modal form, cost n (m + p) per step"),
        ("dense", 2, "dense Ad, Bd (the reference), cost n (n + m + p) per step"),
    ],
};

pub static DAMPING_TYPE: EnumerationType = EnumerationType {
    name: "Damping",
    description: "Damping model of the structure",
    items: &[
        ("viscous", 1, "dashpots c1, c2 along the two actuators (condensed model only)"),
        ("rayleigh", 2, "C = alpha M + beta K of the structure"),
        ("modal", 3, "ratio xi on every mode of the plant with its large mass"),
        ("fixed_interface", 4, "ratio xi on the Craig-Bampton modal DoFs only, Damp_CB of [2.2]"),
        ("matrix", 5, "the damping matrix of the plant file (user plants)"),
    ],
};

/// A plant file read from an FMU's resources, with the ports the model uses found and the
/// file's parameter defaults resolved against the model's variables.
pub struct LoadedPlant {
    pub data: PlantData,
    /// The index in `data.ports` of each port name the model asked for, in its order.
    pub ports: Vec<usize>,
    /// The plant file's parameter defaults as (value reference, value).
    defaults: Vec<(u32, f64)>,
}

impl LoadedPlant {
    /// Reads and checks `file` when the FMU is instantiated, so that a missing, truncated or
    /// inconsistent plant file is reported at once; the errors name the first port the plant
    /// lacks, or a default for something that is not a parameter of `table`.
    pub fn load(resources: Resources, file: &str, port_names: &[&str], table: &VariableTable) -> Result<Self, ModelError> {
        let folder = resources.0.ok_or_else(|| ModelError::Resource { path: file.into(), reason: "the importer gave no resource location".into() })?;
        let path: PathBuf = folder.join(file);
        let data = PlantData::read(&path).map_err(|e| ModelError::Resource { path: path.display().to_string(), reason: e.to_string() })?;
        let refuse = |reason: String| ModelError::Resource { path: path.display().to_string(), reason };
        let ports = port_names
            .iter()
            .map(|name| data.ports.iter().position(|p| p.name == *name).ok_or_else(|| refuse(format!("the plant has no port named \"{name}\""))))
            .collect::<Result<_, _>>()?;
        let defaults = data
            .defaults
            .iter()
            .map(|(name, value)| match table.by_name(name) {
                Some(v) if v.causality == Causality::Parameter => Ok((v.vr, *value)),
                _ => Err(refuse(format!("it sets a default for \"{name}\", which is not a parameter of this FMU"))),
            })
            .collect::<Result<_, _>>()?;
        Ok(LoadedPlant { data, ports, defaults })
    }

    /// The observations with their port indices (into the requested names) mapped to the
    /// plant's own.
    pub fn observations(&self, list: &[Observation]) -> Vec<Observation> {
        list.iter()
            .map(|o| match *o {
                Observation::Port(k, d) => Observation::Port(self.ports[k], d),
                other => other,
            })
            .collect()
    }

    /// Writes the plant file's defaults over the variable table's start values.
    pub fn apply_defaults(&self, values: &mut Values) {
        for &(vr, value) in &self.defaults {
            values.set(vr, value);
        }
    }
}

/// Writes the plant's outputs `y` to the value references from `first_output` on.
pub fn publish(y: &[f64], first_output: u32, values: &mut Values) {
    for (k, value) in y.iter().enumerate() {
        values.set(first_output + k as u32, *value);
    }
}

pub fn stepping(values: &Values, vr: u32) -> Stepping {
    if values.get_int(vr) == 2 {
        Stepping::Dense
    } else {
        Stepping::Modal
    }
}

/// Force (1) or voltage (2) actuators from the `actuators`, `L`, `R`, `mu` parameters.
pub fn actuators(values: &Values, [kind, inductance, resistance, force_constant]: [u32; 4]) -> Actuators {
    if values.get_int(kind) == 1 {
        Actuators::Force
    } else {
        Actuators::Voltage { inductance: values.get(inductance), resistance: values.get(resistance), force_constant: values.get(force_constant) }
    }
}

pub fn build(data: &PlantData, options: &PlantOptions) -> Result<StateSpace, ModelError> {
    StructuralPlant::build(data, options).map(|p| p.system).map_err(|e| match e {
        StructureError::Parameter { name, value, reason } => ModelError::InvalidParameter { name, value, reason },
        other => ModelError::Configuration(other.to_string()),
    })
}

#[cfg(test)]
pub(crate) mod tests {
    use crate::model::{find_by_identifier, Model, Resources, Values};
    use std::path::Path;

    /// An instance of a plant FMU's model on the project's data/, initialised with `overrides`.
    pub fn instance(identifier: &str, overrides: &[(&str, f64)]) -> (Box<dyn Model>, Values, crate::model::VariableTable) {
        let spec = find_by_identifier(identifier).unwrap();
        let table = (spec.variables)();
        let mut values = Values::from_start(&table);
        for (name, value) in overrides {
            values.set(table.by_name(name).unwrap_or_else(|| panic!("{name}")).vr, *value);
        }
        let data = Path::new(env!("CARGO_MANIFEST_DIR")).join("data");
        let mut model = (spec.create)(Resources(Some(&data))).unwrap();
        model.start_values(&mut values);
        for (name, value) in overrides {
            values.set(table.by_name(name).unwrap().vr, *value);
        }
        model.initialize(&mut values, 0.0).unwrap();
        (model, values, table)
    }

    /// Drives the modal and the dense form of one plant with the same random inputs for
    /// `steps` steps; returns the worst relative difference of any output (relative to that
    /// output's largest magnitude).
    pub fn modal_against_dense(identifier: &str, overrides: &[(&str, f64)], inputs: &[&str], steps: usize) -> f64 {
        let mut modal_overrides = overrides.to_vec();
        modal_overrides.push(("stepping", 1.0));
        let mut dense_overrides = overrides.to_vec();
        dense_overrides.push(("stepping", 2.0));
        let (mut modal, mut modal_values, table) = instance(identifier, &modal_overrides);
        let (mut dense, mut dense_values, _) = instance(identifier, &dense_overrides);
        let inputs: Vec<u32> = inputs.iter().map(|n| table.by_name(n).unwrap().vr).collect();
        let outputs: Vec<u32> = table.variables().iter().filter(|v| v.causality == crate::model::Causality::Output).map(|v| v.vr).collect();
        let stream = crate::noise::SampleStream::new(11);
        let (mut worst, mut scale) = (vec![0.0f64; outputs.len()], vec![0.0f64; outputs.len()]);
        let step = 1e-4;
        for k in 0..steps {
            for (j, &vr) in inputs.iter().enumerate() {
                // Piecewise-constant random inputs that change every 50 steps.
                let u = stream.gaussian((k / 50 * inputs.len() + j) as i64);
                modal_values.set(vr, u);
                dense_values.set(vr, u);
            }
            let t = k as f64 * step;
            modal.do_step(&mut modal_values, t, step).unwrap();
            dense.do_step(&mut dense_values, t, step).unwrap();
            for (o, &vr) in outputs.iter().enumerate() {
                let (a, b) = (modal_values.get(vr), dense_values.get(vr));
                assert!(a.is_finite() && b.is_finite());
                worst[o] = worst[o].max((a - b).abs());
                scale[o] = scale[o].max(b.abs());
            }
        }
        worst.iter().zip(&scale).map(|(w, s)| if *s > 0.0 { w / s } else { *w }).fold(0.0, f64::max)
    }
}



#[cfg(test)]
mod timing {
    /// `cargo test --release --lib time_the_model_step -- --ignored --nocapture`: the model's
    /// own step, without the FMI plumbing (for profiling; benches/cb_step.rs is the benchmark).
    #[test]
    #[ignore]
    fn time_the_model_step() {
        for stepping in [1.0, 2.0] {
            let (mut model, mut values, _) = super::tests::instance("MvmsCB", &[("stepping", stepping)]);
            let begin = std::time::Instant::now();
            for k in 0..200_000 {
                values.set(14, (k as f64 * 1e-3).sin());
                model.do_step(&mut values, k as f64 * 1e-4, 1e-4).unwrap();
            }
            eprintln!("stepping {stepping}: {:.1} ns/step", begin.elapsed().as_secs_f64() / 2e5 * 1e9);
        }
    }
}
