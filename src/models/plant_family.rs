//! What the plant FMUs (`Mvms2Dof`, `MvmsCondensedCB`, `MvmsCB`) share, as `linear.rs` is what
//! the blocks share: the choices among damping models, ground excitation, actuator inputs and
//! stepping forms; the inputs and outputs of the two vertical plants; reading a plant file from
//! resources/ and finding its ports; and turning the parameter values into the physics' options.

use std::path::PathBuf;

use super::linear::{Linear, LinearModel, Stored};
use crate::control::saturate;
use crate::lti::{StateSpace, Stepping};
use crate::model::{
    Causality, EnumerationType, Kind, ModelError, Resources, Unit, ValueReference, Values, Variable, VariableTable,
};
use crate::structure::plant::{Observation, PlantOptions, StructuralPlant};
use crate::structure::plant_data::PlantData;
use crate::structure::{Actuators, StructureError};

crate::choice! {
    /// How the exact zero-order hold is evaluated (docs/models.md 2.4; lti/modal.rs).
    pub enum SteppingForm: STEPPING_TYPE = "Stepping", "How the exact zero-order hold is evaluated" {
        Modal = 1 ("modal", "real block-diagonal modal form, cost n (m + p) per step"),
        Dense = 2 ("dense", "dense Ad, Bd (the reference), cost n (n + m + p) per step"),
    }
}

impl From<SteppingForm> for Stepping {
    fn from(form: SteppingForm) -> Self {
        match form {
            SteppingForm::Modal => Stepping::Modal,
            SteppingForm::Dense => Stepping::Dense,
        }
    }
}

crate::choice! {
    /// The damping models of the structural plants; the first, dashpots along the two
    /// actuators, exists for the condensed plant only.
    pub enum StructureDamping: DAMPING_TYPE = "Damping", "Damping model of the structure" {
        Viscous = 1 ("viscous", "dashpots c1, c2 along the two actuators"),
        Rayleigh = 2 ("rayleigh", "C = alpha M + beta K of the structure"),
        Modal = 3 ("modal", "ratio xi on every mode of the plant with its large mass"),
        FixedInterface = 4 ("fixed_interface", "ratio xi on the Craig-Bampton modal DoFs only, Damp_CB of [2.2]"),
        Matrix = 5 ("matrix", "the damping matrix of the plant file (user plants)"),
    }
}

/// The damping models of the full Craig-Bampton plant: all but the dashpots, which it does not
/// have. The numbers are the same, so one value means the same model in both FMUs.
pub static FULL_DAMPING_TYPE: EnumerationType = EnumerationType {
    name: "Damping",
    description: "Damping model of the structure",
    items: StructureDamping::ITEMS.split_at(1).1,
};

crate::choice! {
    /// What drives the voice-coil actuators.
    pub enum ActuatorInput: ACTUATORS_TYPE = "Actuators", "What drives the voice-coil actuators" {
        Force = 1 ("force", "inputs f_c1, f_c2 are forces, saturated at f_sat"),
        Voltage = 2 ("voltage", "inputs e1, e2 are coil voltages; coil currents are states"),
    }
}

crate::choice! {
    /// How the ground acceleration enters a vertical plant.
    pub enum GroundExcitation: EXCITATION_TYPE = "Excitation", "How the ground acceleration a0 enters the plant" {
        Relative = 1 ("relative", "coordinates relative to the ground, exact"),
        LargeMass = 2 ("large_mass", "large ground mass on a soft spring driven by m0 a0"),
    }
}

/// Force or voltage actuators from the `actuators`, `L`, `R`, `mu` parameters.
pub fn actuators(
    values: &Values,
    [kind, inductance, resistance, force_constant]: [ValueReference; 4],
) -> Result<Actuators, ModelError> {
    Ok(match values.choice(kind)? {
        ActuatorInput::Force => Actuators::Force,
        ActuatorInput::Voltage => Actuators::Voltage {
            inductance: values.get(inductance),
            resistance: values.get(resistance),
            force_constant: values.get(force_constant),
        },
    })
}

/// The one mapping of the physics' errors for every plant: a parameter the physics refuses is
/// named as such; anything else (a model that cannot be built or diagonalised from these values)
/// is a configuration the user has to change.
pub fn structure_error(error: StructureError) -> ModelError {
    match error {
        StructureError::Parameter { name, value, reason } => ModelError::InvalidParameter { name, value, reason },
        other => ModelError::Configuration(other.to_string()),
    }
}

/// How a vertical plant's masses couple, which decides which inputs reach the accelerations at
/// the same instant (M^-1 times the forces).
#[derive(Clone, Copy, PartialEq, Eq)]
pub enum MassCoupling {
    /// The 2DoF/3DoF equivalent: lumped masses, so the VIBISIO's acceleration sees only the two
    /// actuators, the MPLAT's only its actuator and the IUT, and the ground mass only a0 and the
    /// VIBISIO actuator that pushes against it.
    Lumped,
    /// A condensed Craig-Bampton model: the mass matrix couples every DoF, so every
    /// acceleration sees every force.
    Coupled,
}

/// A body whose acceleration a vertical plant outputs.
#[derive(Clone, Copy)]
enum Body {
    Vibisio,
    Mplat,
    Ground,
}

impl MassCoupling {
    /// The inputs whose forces reach `body`'s acceleration at once, counted from the start of
    /// [`vertical_io`].
    fn forces_on(self, body: Body) -> &'static [ValueReference] {
        use vertical_io::{A0, F_C1, F_C2, F_IUT};
        match (self, body) {
            (MassCoupling::Lumped, Body::Vibisio) => &[F_C1, F_C2],
            (MassCoupling::Lumped, Body::Mplat) => &[F_C2, F_IUT],
            (MassCoupling::Lumped, Body::Ground) => &[A0, F_C1],
            (MassCoupling::Coupled, _) => &[A0, F_C1, F_C2, F_IUT],
        }
    }
}

const NEWTON: Kind = Kind::Real(Unit::NEWTON);
const METRE: Kind = Kind::Real(Unit::METRE);
const VELOCITY: Kind = Kind::Real(Unit::METRE_PER_SECOND);
const ACCELERATION: Kind = Kind::Real(Unit::METRE_PER_SECOND2);

crate::variable_group! {
    /// The inputs and outputs of the vertical plants, `Mvms2Dof` and `MvmsCondensedCB`, which
    /// share their names (docs/fmus.md); the outputs in the order of
    /// `structure::equivalent::output`. The coil voltages feed no output directly: they drive
    /// the coil currents, which are states.
    pub mod vertical_io(coupling: MassCoupling) {
        A0 = Variable::input("a0", ACCELERATION, 0.0, "Ground acceleration"),
        F_C1 = Variable::input("f_c1", NEWTON, 0.0, "VIBISIO actuator force demand (force mode)"),
        F_C2 = Variable::input("f_c2", NEWTON, 0.0, "MPLAT actuator force demand (force mode)"),
        F_IUT = Variable::input("f_iut", NEWTON, 0.0, "Force of the item under test on the MPLAT"),
        E1 = Variable::input("e1", Kind::Real(Unit::VOLT), 0.0, "VIBISIO actuator coil voltage (voltage mode)"),
        E2 = Variable::input("e2", Kind::Real(Unit::VOLT), 0.0, "MPLAT actuator coil voltage (voltage mode)"),
        /// The first output: the plant's outputs follow in order from here.
        A1 = Variable::output("a1", ACCELERATION, "VIBISIO absolute acceleration")
            .depends_on(coupling.forces_on(Body::Vibisio)),
        A2 = Variable::output("a2", ACCELERATION, "MPLAT absolute acceleration")
            .depends_on(coupling.forces_on(Body::Mplat)),
        V1 = Variable::output("v1", VELOCITY, "VIBISIO absolute velocity"),
        V2 = Variable::output("v2", VELOCITY, "MPLAT absolute velocity"),
        U1 = Variable::output("u1", METRE, "VIBISIO absolute displacement"),
        U2 = Variable::output("u2", METRE, "MPLAT absolute displacement"),
        D_MPLAT = Variable::output(
            "d_mplat",
            METRE,
            "MPLAT displacement relative to the VIBISIO, u2 - u1 (what the interferometers see)",
        ),
        // Force mode: the saturated demand itself.
        F_ACT1 = Variable::output("f_act1", NEWTON, "Force actually applied by the VIBISIO actuator")
            .depends_on(&[F_C1]),
        F_ACT2 = Variable::output("f_act2", NEWTON, "Force actually applied by the MPLAT actuator")
            .depends_on(&[F_C2]),
        I1 = Variable::output("i1", Kind::Real(Unit::AMPERE), "VIBISIO coil current (voltage mode; 0 in force mode)"),
        I2 = Variable::output("i2", Kind::Real(Unit::AMPERE), "MPLAT coil current (voltage mode; 0 in force mode)"),
        U0 = Variable::output("u0", METRE, "Ground displacement"),
        V0 = Variable::output("v0", VELOCITY, "Ground velocity"),
        A_BASE = Variable::output(
            "a_base",
            ACCELERATION,
            "Ground acceleration as the plant sees it (the large mass lags a0 slightly)",
        )
        .depends_on(coupling.forces_on(Body::Ground)),
    }
}

/// Holds the inputs of a vertical plant whose [`vertical_io`] starts at `io`: a0, the two
/// actuator commands (saturated forces in force mode, coil voltages in voltage mode) and the IUT
/// force, in the order of `structure::equivalent::input`.
pub fn hold_vertical_inputs(
    values: &Values,
    io: ValueReference,
    f_sat: ValueReference,
    force_mode: bool,
    u: &mut [f64],
) {
    use vertical_io::{A0, E1, E2, F_C1, F_C2, F_IUT};
    let at = |offset: ValueReference| values.get(io + offset);
    u[0] = at(A0);
    if force_mode {
        let level = values.get(f_sat);
        u[1] = saturate(at(F_C1), level);
        u[2] = saturate(at(F_C2), level);
    } else {
        u[1] = at(E1);
        u[2] = at(E2);
    }
    u[3] = at(F_IUT);
}

/// A plant file read from an FMU's resources, with the ports the model uses found and the
/// file's parameter defaults resolved against the model's variables.
pub struct LoadedPlant {
    pub data: PlantData,
    /// The index in `data.ports` of each port name the model asked for, in its order.
    pub ports: Vec<usize>,
    /// The plant file's parameter defaults as (value reference, value).
    defaults: Vec<(u32, f64)>,
    /// Where the file was read from, for the errors that name it.
    path: String,
}

impl LoadedPlant {
    /// Reads and checks `file` when the FMU is instantiated, so that a missing, truncated or
    /// inconsistent plant file is reported at once; the errors name the first port the plant
    /// lacks, or a default for something that is not a parameter of `table`.
    pub fn load(
        resources: Resources,
        file: &str,
        port_names: &[&str],
        table: &VariableTable,
    ) -> Result<Self, ModelError> {
        let folder = resources.0.ok_or_else(|| ModelError::Resource {
            path: file.into(),
            reason: "the importer gave no resource location".into(),
        })?;
        let path: PathBuf = folder.join(file);
        let data = PlantData::read(&path)
            .map_err(|e| ModelError::Resource { path: path.display().to_string(), reason: e.to_string() })?;
        Self::from_data(data, &path.display().to_string(), port_names, table)
    }

    /// As [`LoadedPlant::load`], for plant data already in memory (a writer's); `origin` names
    /// it in errors.
    pub fn from_data(
        data: PlantData,
        origin: &str,
        port_names: &[&str],
        table: &VariableTable,
    ) -> Result<Self, ModelError> {
        let refuse = |reason: String| ModelError::Resource { path: origin.to_string(), reason };
        let ports = port_names
            .iter()
            .map(|name| {
                data.ports
                    .iter()
                    .position(|p| p.name == *name)
                    .ok_or_else(|| refuse(format!("the plant has no port named \"{name}\"")))
            })
            .collect::<Result<_, _>>()?;
        let defaults = data
            .defaults
            .iter()
            .map(|(name, value)| match table.by_name(name) {
                // A default passes the checks of a value set through the C interface.
                Some(v) if v.causality == Causality::Parameter => {
                    v.check(*value).map(|()| (v.vr, *value)).map_err(|reason| refuse(format!("its default {reason}")))
                }
                _ => Err(refuse(format!("it sets a default for \"{name}\", which is not a parameter of this FMU"))),
            })
            .collect::<Result<_, _>>()?;
        Ok(LoadedPlant { data, ports, defaults, path: origin.to_string() })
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

/// What a plant FMU built from a plant file adds to [`FilePlant`], as [`LinearModel`] is what a
/// block adds to `Linear`: the options of the plant for the current parameter values, and how
/// the FMU's inputs become the plant's.
pub trait FilePlantModel: Send {
    /// The `stepping` parameter.
    const STEPPING: ValueReference;
    /// The first output; the plant's outputs follow in order from here.
    const FIRST_OUTPUT: ValueReference;
    /// The plant for these values; `plant` holds the file and the ports the model asked for.
    fn options(&self, plant: &LoadedPlant, values: &Values) -> Result<PlantOptions, ModelError>;
    /// Writes the plant's held inputs; `force_mode` says whether the actuators take forces.
    fn hold_inputs(&self, values: &Values, force_mode: bool, u: &mut [f64]);
}

/// A plant FMU read from a plant file: its data, the model's choices, and whether the actuators
/// take forces (else coil voltages), as the last initialisation decided.
pub struct FilePlant<M> {
    plant: LoadedPlant,
    model: M,
    force_mode: bool,
}

impl<M: FilePlantModel + 'static> FilePlant<M> {
    pub fn boxed(plant: LoadedPlant, model: M) -> Box<dyn crate::model::Model> {
        Linear::boxed(FilePlant { plant, model, force_mode: false })
    }
}

impl<M: FilePlantModel> LinearModel for FilePlant<M> {
    fn build(&mut self, values: &Values) -> Result<StateSpace, ModelError> {
        let options = self.model.options(&self.plant, values)?;
        self.force_mode = options.actuators == Actuators::Force;
        StructuralPlant::build(&self.plant.data, &options).map(|p| p.system).map_err(structure_error)
    }

    fn stepping(&self, values: &Values) -> Stepping {
        // The value was checked against the items when it was set; modal is the default form.
        values.choice::<SteppingForm>(M::STEPPING).map(Stepping::from).unwrap_or(Stepping::Modal)
    }

    fn start_values(&self, values: &mut Values) {
        self.plant.apply_defaults(values);
    }

    fn stored_decompositions(&self) -> Option<Stored<'_>> {
        Some(Stored { origin: &self.plant.path, decompositions: &self.plant.data.decompositions })
    }

    fn hold_inputs(&self, values: &Values, u: &mut [f64]) {
        self.model.hold_inputs(values, self.force_mode, u);
    }

    fn publish(&self, y: &[f64], _time: f64, values: &mut Values) {
        publish(y, M::FIRST_OUTPUT, values);
    }

    fn output_row(&self, vr: ValueReference) -> Option<usize> {
        // publish writes row k to FIRST_OUTPUT + k; rows past the system's are ignored by the
        // stepper.
        vr.checked_sub(M::FIRST_OUTPUT).map(|k| k as usize)
    }
}

/// The eigen-decompositions of the coupled components of `plant`'s system matrix for each of
/// `settings` (parameter overrides on the FMU's start values and the plant file's defaults),
/// as `model` builds the system: what a plant file stores so that an instance with one of
/// these settings skips the eigenvalue computation. Each matrix appears once.
///
/// # Errors
/// The model's refusal of a setting, or a modal form that does not exist for it.
pub fn decompositions_for<M: FilePlantModel>(
    model: &M,
    plant: &LoadedPlant,
    table: &VariableTable,
    settings: &[&[(ValueReference, f64)]],
) -> Result<Vec<crate::lti::ComponentDecomposition>, ModelError> {
    let mut found: Vec<crate::lti::ComponentDecomposition> = Vec::new();
    for setting in settings {
        let system = system_for(model, plant, table, setting)?;
        let computed =
            crate::lti::ModalForm::decompositions(&system).map_err(|e| ModelError::Configuration(e.to_string()))?;
        for d in computed {
            if !found.iter().any(|f| f.matrix_digest == d.matrix_digest) {
                found.push(d);
            }
        }
    }
    Ok(found)
}

/// The system `model` builds from `plant` with `setting` (parameter overrides on the FMU's
/// start values and the plant file's defaults), as an instance initialised so would.
///
/// # Errors
/// The model's refusal of the setting.
pub fn system_for<M: FilePlantModel>(
    model: &M,
    plant: &LoadedPlant,
    table: &VariableTable,
    setting: &[(ValueReference, f64)],
) -> Result<StateSpace, ModelError> {
    let mut values = Values::from_start(table);
    plant.apply_defaults(&mut values);
    for &(vr, value) in setting {
        values.set(vr, value);
    }
    let options = model.options(plant, &values)?;
    Ok(StructuralPlant::build(&plant.data, &options).map_err(structure_error)?.system)
}

/// Writes the plant's outputs `y` to the value references from `first_output` on.
pub fn publish(y: &[f64], first_output: ValueReference, values: &mut Values) {
    for (k, value) in y.iter().enumerate() {
        values.set(first_output + k as u32, *value);
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use crate::model::{Model, Resources, Values};
    use crate::models::find_by_identifier;
    use std::path::Path;

    /// An instance of a plant FMU's model on the project's data/, initialised with `overrides`.
    pub fn instance(
        identifier: &str,
        overrides: &[(&str, f64)],
    ) -> (Box<dyn Model>, Values, crate::model::VariableTable) {
        instance_in(&Path::new(env!("CARGO_MANIFEST_DIR")).join("data"), identifier, overrides)
    }

    /// As [`instance`], with the resources in `data`.
    pub fn instance_in(
        data: &Path,
        identifier: &str,
        overrides: &[(&str, f64)],
    ) -> (Box<dyn Model>, Values, crate::model::VariableTable) {
        let spec = find_by_identifier(identifier).unwrap();
        let table = (spec.variables)();
        let mut values = Values::from_start(&table);
        for (name, value) in overrides {
            values.set(table.by_name(name).unwrap_or_else(|| panic!("{name}")).vr, *value);
        }
        let mut model = (spec.create)(Resources(Some(data))).unwrap();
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
        let outputs: Vec<u32> =
            table.variables().iter().filter(|v| v.causality == crate::model::Causality::Output).map(|v| v.vr).collect();
        let stream = mvms_signal::noise::SampleStream::new(11);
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
        for (stepping, actuators) in [(1.0, 2.0), (1.0, 1.0), (2.0, 2.0)] {
            let overrides = [("stepping", stepping), ("actuators", actuators), ("f_sat", 0.0)];
            let (mut model, mut values, _) = super::tests::instance("MvmsCB", &overrides);
            let begin = std::time::Instant::now();
            for k in 0..200_000 {
                values.set(crate::models::mvms_cb::vr::GROUND + 2, (k as f64 * 1e-3).sin());
                model.do_step(&mut values, k as f64 * 1e-4, 1e-4).unwrap();
            }
            eprintln!(
                "stepping {stepping}, actuators {actuators}: {:.1} ns/step",
                begin.elapsed().as_secs_f64() / 2e5 * 1e9
            );
        }
    }
}
