//! Assembly of a finite-element model from nodes, beams, springs and point masses into sparse
//! stiffness and mass matrices on the free DoFs (six per node: ux, uy, uz, rx, ry, rz).

use std::collections::BTreeSet;

use nalgebra::{Matrix3, Vector3};

use super::elements::{beam, spring, Material, Matrix12, Section};
use super::StructureError;
use crate::sparse::Triplets;

pub const DOFS_PER_NODE: usize = 6;

#[derive(Debug, Clone, PartialEq)]
enum Element {
    Beam { a: usize, b: usize, up: Vector3<f64>, material: Material, section: Section },
    Spring { a: usize, b: usize, stiffness: [f64; 6], axes: Matrix3<f64> },
    PointMass { node: usize, mass: f64, inertia: Vector3<f64> },
}

/// A model under construction.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct FeModel {
    nodes: Vec<Vector3<f64>>,
    elements: Vec<Element>,
    fixed: BTreeSet<usize>,
}

/// The assembled matrices and which (node, DoF) each row stands for.
#[derive(Debug, Clone, PartialEq)]
pub struct Assembled {
    pub stiffness: Triplets,
    pub mass: Triplets,
    pub dofs: Vec<(usize, usize)>,
}

impl Assembled {
    /// The row of a node's DoF, if it is free.
    pub fn row(&self, node: usize, dof: usize) -> Option<usize> {
        self.dofs.binary_search(&(node, dof)).ok()
    }
}

impl FeModel {
    pub fn new() -> Self {
        FeModel::default()
    }

    pub fn add_node(&mut self, position: Vector3<f64>) -> usize {
        self.nodes.push(position);
        self.nodes.len() - 1
    }

    pub fn nodes(&self) -> &[Vector3<f64>] {
        &self.nodes
    }

    fn check_node(&self, node: usize) -> Result<(), StructureError> {
        if node < self.nodes.len() {
            Ok(())
        } else {
            Err(StructureError::Parameter { name: "node", value: node as f64, reason: "does not exist" })
        }
    }

    /// A beam from node `a` to node `b`; `up` fixes its local z axis (see `beam_axes`).
    pub fn add_beam(
        &mut self,
        a: usize,
        b: usize,
        up: Vector3<f64>,
        material: Material,
        section: Section,
    ) -> Result<(), StructureError> {
        self.check_node(a)?;
        self.check_node(b)?;
        beam(self.nodes[a], self.nodes[b], up, &material, &section)?; // validates
        self.elements.push(Element::Beam { a, b, up, material, section });
        Ok(())
    }

    /// A 6-DoF spring between nodes `a` and `b`, stiffnesses along the rows of `axes`.
    pub fn add_spring(
        &mut self,
        a: usize,
        b: usize,
        stiffness: [f64; 6],
        axes: Matrix3<f64>,
    ) -> Result<(), StructureError> {
        self.check_node(a)?;
        self.check_node(b)?;
        spring(stiffness, &axes)?;
        self.elements.push(Element::Spring { a, b, stiffness, axes });
        Ok(())
    }

    /// A point mass with rotary inertia about the global axes at a node.
    pub fn add_point_mass(&mut self, node: usize, mass: f64, inertia: Vector3<f64>) -> Result<(), StructureError> {
        self.check_node(node)?;
        if !(mass >= 0.0 && mass.is_finite()) || inertia.iter().any(|i| !(*i >= 0.0 && i.is_finite())) {
            return Err(StructureError::Parameter {
                name: "point mass",
                value: mass,
                reason: "mass and inertia must be zero or positive and finite",
            });
        }
        self.elements.push(Element::PointMass { node, mass, inertia });
        Ok(())
    }

    /// Fixes the listed DoFs (0..6) of a node.
    pub fn fix(&mut self, node: usize, dofs: &[usize]) -> Result<(), StructureError> {
        self.check_node(node)?;
        for &d in dofs {
            if d >= DOFS_PER_NODE {
                return Err(StructureError::Parameter { name: "DoF", value: d as f64, reason: "must be 0 to 5" });
            }
            self.fixed.insert(DOFS_PER_NODE * node + d);
        }
        Ok(())
    }

    /// K and M on the free DoFs, in node order.
    pub fn assemble(&self) -> Result<Assembled, StructureError> {
        let total = DOFS_PER_NODE * self.nodes.len();
        let mut row_of = vec![usize::MAX; total];
        let mut dofs = Vec::new();
        for (g, row) in row_of.iter_mut().enumerate() {
            if !self.fixed.contains(&g) {
                *row = dofs.len();
                dofs.push((g / DOFS_PER_NODE, g % DOFS_PER_NODE));
            }
        }
        let n = dofs.len();
        let (mut stiffness, mut mass) = (Triplets::new(n, n), Triplets::new(n, n));
        let scatter = |target: &mut Triplets, matrix: &Matrix12, a: usize, b: usize| {
            let global = |k: usize| if k < 6 { DOFS_PER_NODE * a + k } else { DOFS_PER_NODE * b + k - 6 };
            for i in 0..12 {
                let ri = row_of[global(i)];
                if ri == usize::MAX {
                    continue;
                }
                for j in 0..12 {
                    let rj = row_of[global(j)];
                    if rj != usize::MAX && matrix[(i, j)] != 0.0 {
                        target.entries.push((ri, rj, matrix[(i, j)]));
                    }
                }
            }
        };
        for element in &self.elements {
            match element {
                Element::Beam { a, b, up, material, section } => {
                    let (k, m) = beam(self.nodes[*a], self.nodes[*b], *up, material, section)?;
                    scatter(&mut stiffness, &k, *a, *b);
                    scatter(&mut mass, &m, *a, *b);
                }
                Element::Spring { a, b, stiffness: s, axes } => scatter(&mut stiffness, &spring(*s, axes)?, *a, *b),
                Element::PointMass { node, mass: m, inertia } => {
                    for (d, value) in [*m, *m, *m, inertia.x, inertia.y, inertia.z].into_iter().enumerate() {
                        let r = row_of[DOFS_PER_NODE * node + d];
                        if r != usize::MAX && value != 0.0 {
                            mass.entries.push((r, r, value));
                        }
                    }
                }
            }
        }
        Ok(Assembled { stiffness, mass, dofs })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::DMatrix;

    fn frequencies(k: &DMatrix<f64>, m: &DMatrix<f64>) -> Vec<f64> {
        let l = m.clone().cholesky().expect("positive definite mass").l();
        let li = l.try_inverse().unwrap();
        let a = &li * k * li.transpose();
        let mut w: Vec<f64> = ((&a + a.transpose()) * 0.5)
            .symmetric_eigen()
            .eigenvalues
            .iter()
            .map(|x| x.max(0.0).sqrt() / (2.0 * std::f64::consts::PI))
            .collect();
        w.sort_by(f64::total_cmp);
        w
    }

    /// Ground -(k1)- m1 -(k2)- m2 along z, as springs and point masses with every other DoF
    /// fixed: the resonances of the 2DoF equivalent model of docs/models.md 2.5 (0.4535 and 0.9276 Hz).
    #[test]
    fn spring_mass_chain_has_the_equivalent_models_resonances() {
        let (m1, m2, k1, k2) = (202.5, 67.1, 2500.0, 1499.0);
        let mut model = FeModel::new();
        let ground = model.add_node(Vector3::zeros());
        let vibisio = model.add_node(Vector3::new(0.0, 0.0, 0.5));
        let mplat = model.add_node(Vector3::new(0.0, 0.0, 1.0));
        model.fix(ground, &[0, 1, 2, 3, 4, 5]).unwrap();
        for node in [vibisio, mplat] {
            model.fix(node, &[0, 1, 3, 4, 5]).unwrap();
        }
        model.add_spring(ground, vibisio, [0.0, 0.0, k1, 0.0, 0.0, 0.0], Matrix3::identity()).unwrap();
        model.add_spring(vibisio, mplat, [0.0, 0.0, k2, 0.0, 0.0, 0.0], Matrix3::identity()).unwrap();
        model.add_point_mass(vibisio, m1, Vector3::zeros()).unwrap();
        model.add_point_mass(mplat, m2, Vector3::zeros()).unwrap();
        let assembled = model.assemble().unwrap();
        assert_eq!(assembled.dofs, vec![(1, 2), (2, 2)]);
        let f = frequencies(&assembled.stiffness.to_dense(), &assembled.mass.to_dense());
        // Closed form: the roots of m1 m2 w^4 - (m1 k2 + m2 (k1 + k2)) w^2 + k1 k2 = 0.
        let (b, c) = (-(m1 * k2 + m2 * (k1 + k2)) / (m1 * m2), k1 * k2 / (m1 * m2));
        let roots = [(-b - (b * b - 4.0 * c).sqrt()) / 2.0, (-b + (b * b - 4.0 * c).sqrt()) / 2.0];
        for (ours, w2) in f.iter().zip(roots) {
            let expected = w2.sqrt() / (2.0 * std::f64::consts::PI);
            assert!((ours / expected - 1.0).abs() < 1e-12, "{ours} vs {expected}");
        }
        assert!((f[0] - 0.4535).abs() < 5e-4 && (f[1] - 0.9276).abs() < 5e-4, "{f:?}");
    }

    /// A cantilever carrying a tip mass a hundred times its own: Rayleigh's estimate
    /// w^2 = 3 E I / L^3 / (M + 0.2357 m_beam) is accurate to far better than 0.1 % here.
    #[test]
    fn cantilever_with_a_heavy_tip_mass() {
        let material = Material::aisi_316();
        let section = Section::tube(0.02, 0.002);
        let (length, n) = (0.8, 12);
        let mut model = FeModel::new();
        let nodes: Vec<usize> =
            (0..=n).map(|k| model.add_node(Vector3::new(0.0, 0.0, length * k as f64 / n as f64))).collect();
        for w in nodes.windows(2) {
            model.add_beam(w[0], w[1], Vector3::x(), material, section).unwrap();
        }
        let beam_mass = material.density * section.area * length;
        model.add_point_mass(nodes[n], 100.0 * beam_mass, Vector3::zeros()).unwrap();
        model.fix(nodes[0], &[0, 1, 2, 3, 4, 5]).unwrap();
        let assembled = model.assemble().unwrap();
        assert_eq!(assembled.stiffness.rows, 6 * n);
        let f = frequencies(&assembled.stiffness.to_dense(), &assembled.mass.to_dense());
        let ei = material.young * section.iy;
        let expected = (3.0 * ei / length.powi(3) / (100.0 * beam_mass + 0.2357 * beam_mass)).sqrt()
            / (2.0 * std::f64::consts::PI);
        // The tube is round: two equal bending modes first.
        assert!(
            (f[0] / expected - 1.0).abs() < 1e-3 && (f[1] / expected - 1.0).abs() < 1e-3,
            "{} {} vs {expected}",
            f[0],
            f[1]
        );
        assert!(model.add_beam(0, 99, Vector3::x(), material, section).is_err());
    }
}
