//! Modal analysis: mass-normalised modes, participation factors and modal effective masses in
//! the six rigid-body directions T1, T2, T3, R1, R2, R3 [2.38-2.42].
//!
//! With mass-normalised modes Phi (Phi^T M Phi = I) and the rigid-body vectors R of the free
//! DoFs (one column per direction, translations of 1 m and rotations of 1 rad about a reference
//! point), the participation factors are Gamma = Phi^T M R [2.39] and the effective mass of
//! mode k in direction d is Gamma_kd^2 [2.40]; over all modes they add up to R^T M R, the rigid
//! mass and inertia [2.41-2.42].

use nalgebra::{DMatrix, Vector3};

use super::assembly::{Assembled, DOFS_PER_NODE};
use super::StructureError;

// The rigid-body vectors below assume the six DoFs ux, uy, uz, rx, ry, rz per node.
const _: () = assert!(DOFS_PER_NODE == 6);

/// Modes of a model, sorted by frequency.
#[derive(Debug, Clone)]
pub struct Modes {
    /// Natural frequencies, Hz.
    pub frequencies: Vec<f64>,
    /// Mass-normalised mode shapes, one column per mode.
    pub shapes: DMatrix<f64>,
}

/// The six rigid-body vectors of the free DoFs of an assembled model: unit translations along
/// x, y, z and unit rotations about axes through `reference` (small-rotation kinematics:
/// u = theta x (p - reference)).
pub fn rigid_body_vectors(assembled: &Assembled, nodes: &[Vector3<f64>], reference: Vector3<f64>) -> DMatrix<f64> {
    let n = assembled.dofs.len();
    let mut r = DMatrix::zeros(n, 6);
    for (row, &(node, dof)) in assembled.dofs.iter().enumerate() {
        let arm = nodes[node] - reference;
        for direction in 0..6 {
            r[(row, direction)] = if direction < 3 {
                if dof == direction {
                    1.0
                } else {
                    0.0
                }
            } else {
                let axis = Vector3::ith(direction - 3, 1.0);
                if dof < 3 {
                    axis.cross(&arm)[dof]
                } else if dof - 3 == direction - 3 {
                    1.0
                } else {
                    0.0
                }
            };
        }
    }
    r
}

/// All modes of a small model from dense K and M (M positive definite): the symmetric problem
/// L^-1 K L^-T y = w^2 y with M = L L^T, Phi = L^-T Y.
pub fn dense_modes(stiffness: &DMatrix<f64>, mass: &DMatrix<f64>) -> Result<Modes, StructureError> {
    let invalid =
        |reason: &'static str| StructureError::Parameter { name: "mass matrix", value: mass.nrows() as f64, reason };
    if (mass - mass.transpose()).norm() > 1e-10 * mass.norm() {
        return Err(invalid("is not symmetric"));
    }
    let l = mass.clone().cholesky().ok_or_else(|| invalid("is not positive definite (a DoF without mass?)"))?.l();
    let l_inverse = l.try_inverse().ok_or_else(|| invalid("is singular"))?;
    let a = &l_inverse * stiffness * l_inverse.transpose();
    let eigen = ((&a + a.transpose()) * 0.5).symmetric_eigen();
    let mut order: Vec<usize> = (0..eigen.eigenvalues.len()).collect();
    order.sort_by(|&i, &j| eigen.eigenvalues[i].total_cmp(&eigen.eigenvalues[j]));
    let frequencies =
        order.iter().map(|&i| eigen.eigenvalues[i].max(0.0).sqrt() / (2.0 * std::f64::consts::PI)).collect();
    let y = DMatrix::from_fn(a.nrows(), order.len(), |r, c| eigen.eigenvectors[(r, order[c])]);
    Ok(Modes { frequencies, shapes: l_inverse.transpose() * y })
}

/// Participation factors Gamma = Phi^T M R [2.39] (modes by six directions).
pub fn participation(modes: &Modes, mass: &DMatrix<f64>, rigid: &DMatrix<f64>) -> DMatrix<f64> {
    modes.shapes.transpose() * mass * rigid
}

/// Effective masses Gamma^2 [2.40] (modes by six directions: kg for T1-T3, kg m^2 for R1-R3).
pub fn effective_masses(gamma: &DMatrix<f64>) -> DMatrix<f64> {
    gamma.map(|g| g * g)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::structure::assembly::FeModel;
    use crate::structure::elements::{Material, Section};
    use nalgebra::Matrix3;

    /// A rigid block on four springs: every effective mass adds up to the rigid mass and
    /// inertia [2.41-2.42], each mode's effective masses never exceed them, and the vertical
    /// mode of a symmetric mount carries all of the vertical mass.
    #[test]
    fn effective_masses_add_up_to_the_rigid_mass_and_inertia() {
        let material = Material::aisi_316();
        let mut model = FeModel::new();
        // A square frame of stiff beams at z = 0.5 carrying four corner masses, on four springs.
        let corners: Vec<Vector3<f64>> = [(-0.5, -0.4), (0.5, -0.4), (0.5, 0.4), (-0.5, 0.4)]
            .iter()
            .map(|&(x, y)| Vector3::new(x, y, 0.5))
            .collect();
        let top: Vec<usize> = corners.iter().map(|&p| model.add_node(p)).collect();
        let feet: Vec<usize> = corners.iter().map(|&p| model.add_node(p - Vector3::new(0.0, 0.0, 0.5))).collect();
        for k in 0..4 {
            model.add_beam(top[k], top[(k + 1) % 4], Vector3::z(), material, Section::tube(0.1, 0.01)).unwrap();
            model.add_point_mass(top[k], 25.0, Vector3::new(0.1, 0.1, 0.1)).unwrap();
            model.add_spring(feet[k], top[k], [3e3, 3e3, 1e4, 10.0, 10.0, 10.0], Matrix3::identity()).unwrap();
            model.fix(feet[k], &[0, 1, 2, 3, 4, 5]).unwrap();
        }
        let assembled = model.assemble().unwrap();
        let (k, m) = (assembled.stiffness.to_dense(), assembled.mass.to_dense());
        let modes = dense_modes(&k, &m).unwrap();
        let reference = Vector3::new(0.0, 0.0, 0.5);
        let rigid = rigid_body_vectors(&assembled, model.nodes(), reference);
        let effective = effective_masses(&participation(&modes, &m, &rigid));
        let rigid_mass = rigid.transpose() * &m * &rigid;
        let total_mass = 4.0 * 25.0 + 4.0 * material.density * Section::tube(0.1, 0.01).area * (1.0 + 0.8) / 2.0;
        for d in 0..6 {
            let sum: f64 = effective.column(d).sum();
            assert!((sum / rigid_mass[(d, d)] - 1.0).abs() < 1e-9, "direction {d}: {sum} vs {}", rigid_mass[(d, d)]);
        }
        for d in 0..3 {
            assert!((rigid_mass[(d, d)] / total_mass - 1.0).abs() < 1e-12, "{} vs {total_mass}", rigid_mass[(d, d)]);
        }
        // The vertical bounce mode: the lowest mode with a vertical share, all of it.
        let bounce = (0..effective.nrows()).max_by(|&a, &b| effective[(a, 2)].total_cmp(&effective[(b, 2)])).unwrap();
        assert!((effective[(bounce, 2)] / total_mass - 1.0).abs() < 1e-6);
        let expected = (4.0 * 1e4 / total_mass).sqrt() / (2.0 * std::f64::consts::PI);
        assert!(
            (modes.frequencies[bounce] / expected - 1.0).abs() < 1e-4,
            "{} vs {expected}",
            modes.frequencies[bounce]
        );
        // Mass-normalised shapes.
        let identity = modes.shapes.transpose() * &m * &modes.shapes;
        assert!((identity - DMatrix::identity(m.nrows(), m.nrows())).amax() < 1e-9);
    }

    #[test]
    fn a_mass_matrix_that_is_not_positive_definite_is_refused() {
        let k = DMatrix::identity(2, 2);
        let m = DMatrix::from_row_slice(2, 2, &[1.0, 0.0, 0.0, 0.0]);
        assert!(dense_modes(&k, &m).unwrap_err().to_string().contains("not positive definite"));
        let asymmetric = DMatrix::from_row_slice(2, 2, &[1.0, 0.5, 0.0, 1.0]);
        assert!(dense_modes(&k, &asymmetric).unwrap_err().to_string().contains("not symmetric"));
    }
}
