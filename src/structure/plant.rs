//! A structural plant as the plant FMUs step it: plant data (mass, stiffness, ports; see
//! `io::plant_data`) with its ground rows tied to one DoF per direction and driven by the
//! large-mass method (docs/models.md 2.7), damping, voice-coil actuators (docs/models.md 2.3), written as a
//! state space in scaled modal coordinates.
//!
//! The coordinates are the undamped modes of the tied model with its large masses (mass
//! normalised, u = Phi q), and the state is x = [omega q; q'; i]. Scaling the displacement by
//! omega makes each mode's block [[0, omega], [-omega, -2 xi omega]]: every entry of A is of the
//! size of a rate, never of its square, so the stiffest mode (omega_max) and the 0.45 Hz
//! isolator mode sit in one matrix with their eigenvalues accurate to eps omega_max rather than
//! eps omega_max^2. With modal damping and force actuators A is block diagonal, which
//! `lti::ModalForm` exploits; voltage actuators couple the modes through the coil currents, and
//! Rayleigh, viscous and matrix damping through the damping matrix.

use nalgebra::{DMatrix, DVector};

use super::equivalent::Actuators;
use super::StructureError;
use crate::lti::StateSpace;
use crate::structure::plant_data::PlantData;
use crate::validate::{non_negative, positive};

/// How the plant is damped.
#[derive(Debug, Clone, PartialEq)]
pub enum PlantDamping {
    /// Dashpots along ports (index into the plant's ports, coefficient N s/m).
    Viscous(Vec<(usize, f64)>),
    /// C = alpha M + beta K of the structure (without the large masses) [2.26].
    Rayleigh { alpha: f64, beta: f64 },
    /// Ratio xi on every mode of the tied model: 2 xi omega on the modal diagonal.
    Modal { xi: f64 },
    /// Ratio xi on the Craig-Bampton modal rows only, Damp_CB of [2.2].
    FixedInterface { xi: f64 },
    /// The plant file's damping matrix.
    Matrix,
}

/// The derivative of a displacement that an output reads.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Derivative {
    Displacement,
    Velocity,
    Acceleration,
}

/// One output of the plant.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Observation {
    /// The displacement (or a derivative) along a port: p^T u.
    Port(usize, Derivative),
    /// The motion of a ground DoF (index of the ground group).
    Ground(usize, Derivative),
    /// The coil current of an actuator (zero in force mode).
    Current(usize),
    /// The force an actuator applies.
    Force(usize),
}

/// What to build from the data. Inputs of the state space, in order: one ground acceleration
/// per ground group, the actuator commands (forces, or coil voltages), the load ports' forces.
#[derive(Debug, Clone, PartialEq)]
pub struct PlantOptions {
    pub damping: PlantDamping,
    /// Each large mass is this ratio times the structure's mass along its direction.
    pub mass_ratio: f64,
    /// The soft spring that holds each large mass, N/m.
    pub ground_spring: f64,
    pub actuators: Actuators,
    /// The actuator ports (coil +1, body -1), as indices into the plant's ports.
    pub actuator_ports: Vec<usize>,
    pub load_ports: Vec<usize>,
    pub outputs: Vec<Observation>,
}

/// The built plant.
#[derive(Debug, Clone)]
pub struct StructuralPlant {
    pub system: StateSpace,
    /// Undamped natural frequencies of the tied model with its large masses, Hz, ascending.
    pub frequencies: Vec<f64>,
    /// The structure's mass along each ground direction, kg, and the large mass added there.
    pub structure_mass: Vec<f64>,
    pub large_mass: Vec<f64>,
}

fn parameter(name: &'static str, value: f64, reason: &'static str) -> StructureError {
    StructureError::Parameter { name, value, reason }
}

/// The data with its ground groups tied: each group's rows become one DoF (appended after
/// the free rows, in group order). `tie` maps old rows to new ones (u_old = T u_new).
struct TiedPlant {
    mass: DMatrix<f64>,
    stiffness: DMatrix<f64>,
    damping: Option<DMatrix<f64>>,
    tie: DMatrix<f64>,
    free: usize,
    /// New row of each old row.
    row_of: Vec<usize>,
}

fn tie_ground(data: &PlantData) -> TiedPlant {
    let n = data.dofs();
    let group_of = |row: usize| data.ground.iter().position(|g| g.rows.contains(&row));
    let free = (0..n).filter(|&r| group_of(r).is_none()).count();
    let mut row_of = vec![0; n];
    let mut next = 0;
    for (row, slot) in row_of.iter_mut().enumerate() {
        *slot = match group_of(row) {
            Some(g) => free + g,
            None => {
                next += 1;
                next - 1
            }
        };
    }
    let size = free + data.ground.len();
    let mut tie = DMatrix::zeros(n, size);
    for (row, &new) in row_of.iter().enumerate() {
        tie[(row, new)] = 1.0;
    }
    let congruent = |a: &DMatrix<f64>| tie.transpose() * a * &tie;
    TiedPlant {
        mass: congruent(&data.mass),
        stiffness: congruent(&data.stiffness),
        damping: data.damping.as_ref().map(congruent),
        tie,
        free,
        row_of,
    }
}

/// Symmetric part, so that the eigensolver sees an exactly symmetric matrix.
fn symmetric(a: DMatrix<f64>) -> DMatrix<f64> {
    (&a + a.transpose()) * 0.5
}

/// The undamped modes of the tied plant with its large masses: M = L L^T,
/// L^-1 K L^-T = Psi W Psi^T, Phi = L^-T Psi, in ascending frequency.
struct UndampedModes {
    /// Mass-normalised mode shapes, one per column.
    phi: DMatrix<f64>,
    omega2: Vec<f64>,
    omega: Vec<f64>,
    /// Displacement scale of each mode: omega, or 1 for a mode without stiffness.
    scale: Vec<f64>,
}

impl UndampedModes {
    fn of(mass: &DMatrix<f64>, stiffness: &DMatrix<f64>) -> Result<Self, StructureError> {
        let size = mass.nrows();
        let l = mass
            .clone()
            .cholesky()
            .ok_or_else(|| {
                parameter("mass matrix", size as f64, "is not positive definite after tying the ground rows")
            })?
            .unpack();
        let l_inv = l.clone().try_inverse().ok_or_else(|| parameter("mass matrix", size as f64, "is singular"))?;
        let eigen = symmetric(&l_inv * stiffness * l_inv.transpose()).symmetric_eigen();
        let mut order: Vec<usize> = (0..size).collect();
        order.sort_by(|&a, &b| eigen.eigenvalues[a].total_cmp(&eigen.eigenvalues[b]));
        let largest = eigen.eigenvalues.amax();
        let mut omega2 = Vec::with_capacity(size);
        for &k in &order {
            let w2 = eigen.eigenvalues[k];
            if w2 < -1e-12 * largest {
                return Err(StructureError::Interface(format!(
                    "the stiffness has a negative eigenvalue ({w2:.3e} rad^2/s^2): the tied plant is unstable"
                )));
            }
            omega2.push(w2.max(0.0));
        }
        let psi = DMatrix::from_fn(size, size, |i, j| eigen.eigenvectors[(i, order[j])]);
        let phi = l_inv.transpose() * psi;
        let omega: Vec<f64> = omega2.iter().map(|w| w.sqrt()).collect();
        let scale: Vec<f64> = omega.iter().map(|&w| if w > 0.0 { w } else { 1.0 }).collect();
        Ok(UndampedModes { phi, omega2, omega, scale })
    }
}

/// The parameters of `options` that the physics needs in range, and the ports they name.
fn check_options(data: &PlantData, options: &PlantOptions) -> Result<(), StructureError> {
    data.check().map_err(|e| StructureError::Interface(e.to_string()))?;
    let ports = data.ports.len();
    for &p in options.actuator_ports.iter().chain(&options.load_ports) {
        if p >= ports {
            return Err(StructureError::Interface(format!("port index {p}, the plant has {ports} ports")));
        }
    }
    positive("mass_ratio", options.mass_ratio)?;
    // k0 holds the large mass.
    positive("k0", options.ground_spring)?;
    match &options.damping {
        PlantDamping::Viscous(dashpots) => {
            for &(p, coefficient) in dashpots {
                if p >= ports {
                    return Err(StructureError::Interface(format!(
                        "a dashpot along port index {p}, the plant has {ports} ports"
                    )));
                }
                non_negative("dashpot", coefficient)?;
            }
        }
        PlantDamping::Rayleigh { alpha, beta } => {
            non_negative("rayleigh_alpha", *alpha)?;
            non_negative("rayleigh_beta", *beta)?;
        }
        PlantDamping::FixedInterface { xi } | PlantDamping::Modal { xi } => {
            non_negative("xi", *xi)?;
        }
        PlantDamping::Matrix => {}
    }
    if let Actuators::Voltage { inductance, resistance, force_constant } = options.actuators {
        positive("L", inductance)?;
        positive("R", resistance)?;
        positive("mu", force_constant)?;
    }
    Ok(())
}

/// The structure's mass along each ground direction: the ground DoF moved by one with the rest
/// statically following, s^T M s (a rigid translation for a model held only at its ground rows).
fn structure_masses(tied: &TiedPlant, groups: usize) -> Result<Vec<f64>, StructureError> {
    let mut structure_mass = Vec::with_capacity(groups);
    if groups == 0 {
        return Ok(structure_mass);
    }
    let size = tied.mass.nrows();
    let free_stiffness = tied.stiffness.view((0, 0), (tied.free, tied.free)).into_owned();
    let factor = free_stiffness.cholesky().ok_or_else(|| {
        StructureError::Interface("the stiffness of the DoFs off the ground is not positive definite: the plant is not held by its ground rows alone (or has a mechanism)".into())
    })?;
    for g in 0..groups {
        let ground_row = tied.free + g;
        let coupling = tied.stiffness.view((0, ground_row), (tied.free, 1)).into_owned();
        let mut shape = DVector::zeros(size);
        shape.rows_mut(0, tied.free).copy_from(&(-factor.solve(&coupling)));
        shape[ground_row] = 1.0;
        structure_mass.push(shape.dot(&(&tied.mass * &shape)));
    }
    Ok(structure_mass)
}

/// The physical damping matrix in tied coordinates, before the large masses are added (a
/// Rayleigh alpha on them would brake the ground itself); `None` for modal damping, which is
/// set on the modes.
fn physical_damping(
    data: &PlantData,
    tied: &TiedPlant,
    damping: &PlantDamping,
) -> Result<Option<DMatrix<f64>>, StructureError> {
    let size = tied.mass.nrows();
    Ok(match damping {
        PlantDamping::Viscous(dashpots) => {
            let mut c = DMatrix::zeros(size, size);
            for &(p, coefficient) in dashpots {
                let v = tied.tie.transpose() * &data.ports[p].vector;
                c += &v * v.transpose() * coefficient;
            }
            Some(c)
        }
        PlantDamping::Rayleigh { alpha, beta } => Some(&tied.mass * *alpha + &tied.stiffness * *beta),
        PlantDamping::FixedInterface { xi } => {
            if data.modal.is_empty() {
                return Err(StructureError::Interface(
                    "fixed-interface modal damping needs the plant's modal rows, and it names none".into(),
                ));
            }
            let mut c = DMatrix::zeros(size, size);
            for &r in &data.modal {
                let row = tied.row_of[r];
                c[(row, row)] += 2.0 * xi * (tied.stiffness[(row, row)] * tied.mass[(row, row)]).max(0.0).sqrt();
            }
            Some(c)
        }
        PlantDamping::Matrix => Some(tied.damping.clone().ok_or_else(|| {
            StructureError::Interface(
                "damping from the plant's matrix, but the plant file has no damping matrix".into(),
            )
        })?),
        PlantDamping::Modal { .. } => None,
    })
}

/// The plant in modal coordinates, as the state equations and the observations are written
/// from it: the tied plant, its undamped modes with the large masses on the ground rows, and
/// the modal damping.
struct ModalPlant<'a> {
    data: &'a PlantData,
    options: &'a PlantOptions,
    tied: TiedPlant,
    modes: UndampedModes,
    modal_damping: DMatrix<f64>,
    large_mass: Vec<f64>,
    /// The size of the tied plant, and its ground groups.
    size: usize,
    groups: usize,
    /// The states of the coil currents (voltage mode: one per actuator), and the actuators'
    /// force constant.
    currents: usize,
    force_constant: f64,
}

impl ModalPlant<'_> {
    fn ground_row(&self, g: usize) -> usize {
        self.tied.free + g
    }

    /// The modal participation of a physical force pattern (tied coordinates).
    fn modal(&self, v: &DVector<f64>) -> DVector<f64> {
        self.modes.phi.transpose() * v
    }

    /// A port's vector in tied coordinates, modal.
    fn port(&self, p: usize) -> DVector<f64> {
        self.modal(&(self.tied.tie.transpose() * &self.data.ports[p].vector))
    }

    /// The unit vector of one tied row, modal.
    fn row(&self, row: usize) -> DVector<f64> {
        let mut e = DVector::zeros(self.size);
        e[row] = 1.0;
        self.modal(&e)
    }

    /// A and B of x' = A x + B u with x = [q; q'; currents], q the modal displacements scaled
    /// by omega, u = [ground accelerations; actuators; loads] (docs/models.md 2.3, 2.7).
    fn state_equations(&self) -> (DMatrix<f64>, DMatrix<f64>) {
        let (size, groups) = (self.size, self.groups);
        let options = self.options;
        let UndampedModes { omega2, scale, .. } = &self.modes;
        let na = options.actuator_ports.len();
        let n = 2 * size + self.currents;
        let inputs = groups + na + options.load_ports.len();
        let (velocity, current) = (size, 2 * size);
        let mut a = DMatrix::zeros(n, n);
        let mut b = DMatrix::zeros(n, inputs);
        for i in 0..size {
            a[(i, velocity + i)] = scale[i];
            a[(velocity + i, i)] = -omega2[i] / scale[i];
        }
        a.view_mut((velocity, velocity), (size, size)).copy_from(&(-&self.modal_damping));
        for (g, &m0) in self.large_mass.iter().enumerate() {
            let column = self.row(self.ground_row(g)) * m0;
            b.view_mut((velocity, g), (size, 1)).copy_from(&column);
        }
        for (j, &p) in options.actuator_ports.iter().enumerate() {
            let pattern = self.port(p);
            match options.actuators {
                Actuators::Force => b.view_mut((velocity, groups + j), (size, 1)).copy_from(&pattern),
                Actuators::Voltage { inductance, resistance, .. } => {
                    // docs/models.md 2.3: the coil pushes with mu i; L di/dt = e - R i - mu v_rel.
                    let force_constant = self.force_constant;
                    a.view_mut((velocity, current + j), (size, 1)).copy_from(&(&pattern * force_constant));
                    a.view_mut((current + j, velocity), (1, size))
                        .copy_from(&(pattern.transpose() * (-force_constant / inductance)));
                    a[(current + j, current + j)] = -resistance / inductance;
                    b[(current + j, groups + j)] = 1.0 / inductance;
                }
            }
        }
        for (k, &p) in options.load_ports.iter().enumerate() {
            b.view_mut((velocity, groups + na + k), (size, 1)).copy_from(&self.port(p));
        }
        (a, b)
    }

    /// C and D of the options' outputs, given the state equations.
    fn observations(&self, a: &DMatrix<f64>, b: &DMatrix<f64>) -> Result<(DMatrix<f64>, DMatrix<f64>), StructureError> {
        let (size, groups, ports) = (self.size, self.groups, self.data.ports.len());
        let na = self.options.actuator_ports.len();
        let (velocity, current) = (size, 2 * size);
        let outputs = &self.options.outputs;
        let mut c = DMatrix::zeros(outputs.len(), a.nrows());
        let mut d = DMatrix::zeros(outputs.len(), b.ncols());
        for (row, observation) in outputs.iter().enumerate() {
            let (shape, derivative) = match *observation {
                Observation::Port(k, derivative) => {
                    if k >= ports {
                        return Err(StructureError::Interface(format!(
                            "output along port {k}, the plant has {ports} ports"
                        )));
                    }
                    (self.port(k), derivative)
                }
                Observation::Ground(g, derivative) => {
                    if g >= groups {
                        return Err(StructureError::Interface(format!(
                            "output of ground group {g}, the plant has {groups}"
                        )));
                    }
                    (self.row(self.ground_row(g)), derivative)
                }
                Observation::Current(j) | Observation::Force(j) if j >= na => {
                    return Err(StructureError::Interface(format!("output of actuator {j}, the plant has {na}")));
                }
                Observation::Current(j) => {
                    if self.currents > 0 {
                        c[(row, current + j)] = 1.0;
                    }
                    continue;
                }
                Observation::Force(j) => {
                    if self.currents > 0 {
                        c[(row, current + j)] = self.force_constant;
                    } else {
                        d[(row, groups + j)] = 1.0;
                    }
                    continue;
                }
            };
            match derivative {
                Derivative::Displacement => {
                    for i in 0..size {
                        c[(row, i)] = shape[i] / self.modes.scale[i];
                    }
                }
                Derivative::Velocity => c.view_mut((row, velocity), (1, size)).copy_from(&shape.transpose()),
                Derivative::Acceleration => {
                    // q'' is the velocity rows of the state equation.
                    c.row_mut(row).copy_from(&(shape.transpose() * a.rows(velocity, size)));
                    d.row_mut(row).copy_from(&(shape.transpose() * b.rows(velocity, size)));
                }
            }
        }
        Ok((c, d))
    }
}

impl StructuralPlant {
    /// The plant of `data` with the options' damping, large masses, actuators and outputs, in
    /// modal coordinates (docs/models.md 2.3, 2.4, 2.7): checks, ties the ground, finds the
    /// undamped modes, then writes the state equations and the observations.
    ///
    /// # Errors
    /// [`StructureError`] when the options do not fit the plant (a port, a ground group or an
    /// actuator it does not have, damping from a matrix it lacks) or its modes cannot be found.
    pub fn build(data: &PlantData, options: &PlantOptions) -> Result<Self, StructureError> {
        check_options(data, options)?;
        let tied = tie_ground(data);
        let size = tied.mass.nrows();
        let groups = data.ground.len();
        let structure_mass = structure_masses(&tied, groups)?;
        let large_mass: Vec<f64> = structure_mass.iter().map(|m| m * options.mass_ratio).collect();
        let physical_damping = physical_damping(data, &tied, &options.damping)?;
        let (mut mass, mut stiffness) = (tied.mass.clone(), tied.stiffness.clone());
        for (g, m0) in large_mass.iter().enumerate() {
            let row = tied.free + g;
            mass[(row, row)] += m0;
            stiffness[(row, row)] += options.ground_spring;
        }
        let modes = UndampedModes::of(&mass, &stiffness)?;
        let modal_damping = match (&options.damping, physical_damping) {
            (PlantDamping::Modal { xi }, _) => {
                DMatrix::from_diagonal(&DVector::from_iterator(size, modes.omega.iter().map(|w| 2.0 * xi * w)))
            }
            (_, Some(c)) => modes.phi.transpose() * c * &modes.phi,
            (_, None) => DMatrix::zeros(size, size),
        };
        let (currents, force_constant) = match options.actuators {
            Actuators::Force => (0, 0.0),
            Actuators::Voltage { force_constant, .. } => (options.actuator_ports.len(), force_constant),
        };
        let plant = ModalPlant {
            data,
            options,
            tied,
            modes,
            modal_damping,
            large_mass,
            size,
            groups,
            currents,
            force_constant,
        };
        let (a, b) = plant.state_equations();
        let (c, d) = plant.observations(&a, &b)?;
        let system = StateSpace::new(a, b, c, d)?;
        let frequencies = plant.modes.omega.iter().map(|w| w / (2.0 * std::f64::consts::PI)).collect();
        Ok(StructuralPlant { system, frequencies, structure_mass, large_mass: plant.large_mass })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::structure::plant_data::{GroundGroup, Port};
    use nalgebra::Complex;

    /// ground - k1 - m1 - k2 - m2, as plant data with the ground as its third row.
    fn chain() -> PlantData {
        let (m1, m2, k1, k2, m_ground) = (202.5, 67.1, 2500.0, 1499.0, 0.0);
        let mass = DMatrix::from_row_slice(3, 3, &[m1, 0.0, 0.0, 0.0, m2, 0.0, 0.0, 0.0, m_ground + 1.0]);
        let stiffness = DMatrix::from_row_slice(3, 3, &[k1 + k2, -k2, -k1, -k2, k2, 0.0, -k1, 0.0, k1]);
        let vector = |v: [f64; 3]| DVector::from_vec(v.to_vec());
        PlantData {
            mass,
            stiffness,
            damping: None,
            ground: vec![GroundGroup { name: "z".into(), rows: vec![2] }],
            modal: vec![],
            ports: vec![
                Port { name: "vibisio".into(), vector: vector([1.0, 0.0, 0.0]) },
                Port { name: "mplat".into(), vector: vector([0.0, 1.0, 0.0]) },
                Port { name: "actuator1".into(), vector: vector([1.0, 0.0, -1.0]) },
                Port { name: "actuator2".into(), vector: vector([-1.0, 1.0, 0.0]) },
            ],
            description: String::new(),
            defaults: Vec::new(),
            decompositions: Vec::new(),
        }
    }

    fn options(damping: PlantDamping, actuators: Actuators) -> PlantOptions {
        PlantOptions {
            damping,
            mass_ratio: 1e6,
            ground_spring: 1.0,
            actuators,
            actuator_ports: vec![2, 3],
            load_ports: vec![1],
            outputs: vec![
                Observation::Port(0, Derivative::Acceleration),
                Observation::Port(1, Derivative::Displacement),
                Observation::Port(3, Derivative::Velocity),
                Observation::Ground(0, Derivative::Acceleration),
                Observation::Force(1),
                Observation::Current(1),
            ],
        }
    }

    /// The closed-form response of the same chain: (K + j w C - w^2 M) u = F with the large
    /// mass on the ground row, solved directly in physical coordinates.
    fn direct_response(
        data: &PlantData,
        c: &DMatrix<f64>,
        large: f64,
        omega: f64,
        force: &DVector<f64>,
    ) -> DVector<Complex<f64>> {
        let mut dynamic = DMatrix::from_fn(3, 3, |i, j| {
            Complex::new(data.stiffness[(i, j)] - omega * omega * data.mass[(i, j)], omega * c[(i, j)])
        });
        dynamic[(2, 2)] += Complex::new(1.0 - omega * omega * large, 0.0);
        dynamic.lu().solve(&force.map(|x| Complex::new(x, 0.0))).unwrap()
    }

    #[test]
    fn modal_state_space_matches_the_physical_frequency_response() {
        let data = chain();
        let dashpots = PlantDamping::Viscous(vec![(2, 92.3824), (3, 41.2)]);
        let plant = StructuralPlant::build(&data, &options(dashpots, Actuators::Force)).unwrap();
        // The structure's vertical mass is m1 + m2 plus the ground row's own 1 kg.
        assert!((plant.structure_mass[0] - (202.5 + 67.1 + 1.0)).abs() < 1e-9);
        let large = plant.large_mass[0];
        let mut c = DMatrix::zeros(3, 3);
        for (port, coefficient) in [(2, 92.3824), (3, 41.2)] {
            let v = &data.ports[port].vector;
            c += v * v.transpose() * coefficient;
        }
        for f in [0.05, 0.45, 0.93, 3.0, 20.0] {
            let omega = 2.0 * std::f64::consts::PI * f;
            let h = plant.system.frequency_response(omega).unwrap();
            // Input 0: ground acceleration a0 drives the large mass with m0 a0.
            let ground = direct_response(&data, &c, large, omega, &DVector::from_vec(vec![0.0, 0.0, large]));
            let jw = Complex::new(0.0, omega);
            let expected_acceleration = ground[0] * jw * jw;
            assert!(
                (h[(0, 0)] - expected_acceleration).norm() < 1e-7 * expected_acceleration.norm(),
                "a1/a0 at {f} Hz"
            );
            assert!((h[(3, 0)] - ground[2] * jw * jw).norm() < 1e-7 * (ground[2] * jw * jw).norm());
            // Input 2 (actuator 2, between VIBISIO and MPLAT): the MPLAT displacement and the
            // actuator's own relative velocity.
            let act = direct_response(&data, &c, large, omega, &data.ports[3].vector);
            assert!((h[(1, 2)] - act[1]).norm() < 1e-7 * act[1].norm(), "u2/f_c2 at {f} Hz");
            let relative = (act[1] - act[0]) * jw;
            assert!((h[(2, 2)] - relative).norm() < 1e-7 * relative.norm());
            // Input 3: the IUT load on the MPLAT.
            let iut = direct_response(&data, &c, large, omega, &data.ports[1].vector);
            assert!((h[(1, 3)] - iut[1]).norm() < 1e-7 * iut[1].norm());
            assert_eq!(h[(4, 2)], Complex::new(1.0, 0.0));
            assert_eq!(h[(5, 2)], Complex::new(0.0, 0.0));
        }
    }

    #[test]
    fn modal_damping_gives_every_mode_its_ratio() {
        let plant =
            StructuralPlant::build(&chain(), &options(PlantDamping::Modal { xi: 0.05 }, Actuators::Force)).unwrap();
        let poles = crate::control::analysis::eigenvalues(plant.system.a()).unwrap();
        assert_eq!(poles.len(), 6);
        for pole in poles {
            assert!((-pole.re / pole.norm() - 0.05).abs() < 1e-9, "{pole}");
        }
        // The isolator modes of the 2DoF equivalent with its large mass (docs/models.md 2.5).
        assert!(
            (plant.frequencies[1] - 0.4535).abs() < 1e-3 && (plant.frequencies[2] - 0.9276).abs() < 1e-3,
            "{:?}",
            plant.frequencies
        );
    }

    #[test]
    fn voltage_actuators_add_the_coil_dynamics() {
        let coil = Actuators::Voltage { inductance: 6e-4, resistance: 6.0, force_constant: 2.5 };
        let plant = StructuralPlant::build(&chain(), &options(PlantDamping::Modal { xi: 0.05 }, coil)).unwrap();
        assert_eq!(plant.system.states(), 8);
        // At low frequency the coil is a resistor: i = e / R and f = mu e / R.
        let h = plant.system.frequency_response(2.0 * std::f64::consts::PI * 1e-6).unwrap();
        assert!((h[(5, 2)].re - 1.0 / 6.0).abs() < 1e-6, "{}", h[(5, 2)]);
        assert!((h[(4, 2)].re - 2.5 / 6.0).abs() < 1e-6);
    }

    #[test]
    fn bad_requests_are_refused_with_the_reason() {
        let data = chain();
        let mut bad = options(PlantDamping::Modal { xi: 0.05 }, Actuators::Force);
        bad.actuator_ports = vec![9];
        assert!(
            matches!(StructuralPlant::build(&data, &bad), Err(StructureError::Interface(m)) if m.contains("port index 9"))
        );
        let fixed = options(PlantDamping::FixedInterface { xi: 0.05 }, Actuators::Force);
        assert!(
            matches!(StructuralPlant::build(&data, &fixed), Err(StructureError::Interface(m)) if m.contains("modal rows"))
        );
        let mut loose = data.clone();
        loose.ground.clear();
        loose.stiffness = DMatrix::zeros(3, 3);
        let free = options(PlantDamping::Modal { xi: 0.05 }, Actuators::Force);
        assert!(StructuralPlant::build(&loose, &PlantOptions { outputs: vec![], ..free }).is_ok());
        let mut held_nowhere = data;
        held_nowhere.ground[0].rows = vec![0];
        held_nowhere.stiffness[(2, 2)] = 0.0;
        held_nowhere.stiffness[(0, 2)] = 0.0;
        held_nowhere.stiffness[(2, 0)] = 0.0;
        assert!(
            matches!(StructuralPlant::build(&held_nowhere, &options(PlantDamping::Modal { xi: 0.05 }, Actuators::Force)), Err(StructureError::Interface(m)) if m.contains("not held"))
        );
    }
}
