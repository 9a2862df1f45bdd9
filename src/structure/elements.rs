//! Finite elements of the MVMS model (docs/models.md 2.1): 3D Euler-Bernoulli beams with consistent
//! mass, 6-DoF springs (the Minus-K isolators), point masses with rotary inertia. Each node has
//! six DoFs in the order ux, uy, uz, rx, ry, rz.

use nalgebra::{Matrix3, SMatrix, Vector3};

use super::StructureError;
use crate::validate::positive;

pub type Matrix12 = SMatrix<f64, 12, 12>;

/// A linear elastic isotropic material.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Material {
    /// Young's modulus, Pa.
    pub young: f64,
    /// Shear modulus, Pa.
    pub shear: f64,
    /// Density, kg/m^3.
    pub density: f64,
}

impl Material {
    /// AISI 316 stainless steel (docs/models.md 2.1): E = 193 GPa, 8000 kg/m^3, Poisson's ratio 0.3.
    pub fn aisi_316() -> Self {
        let young = 193e9;
        Material { young, shear: young / (2.0 * 1.3), density: 8000.0 }
    }
}

/// Cross-section of a beam: area, second moments about the local y and z axes, torsion constant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Section {
    pub area: f64,
    pub iy: f64,
    pub iz: f64,
    pub torsion: f64,
}

impl Section {
    /// A solid rectangle `width` (along local y) by `height` (along local z); the torsion constant
    /// by the usual series approximation for rectangles.
    pub fn rectangle(width: f64, height: f64) -> Self {
        let (a, b) = if width >= height { (width, height) } else { (height, width) };
        let torsion = a * b.powi(3) * (1.0 / 3.0 - 0.21 * b / a * (1.0 - b.powi(4) / (12.0 * a.powi(4))));
        Section { area: width * height, iy: width * height.powi(3) / 12.0, iz: height * width.powi(3) / 12.0, torsion }
    }

    /// A thin-walled tube of outer diameter `outer` and wall `wall`.
    pub fn tube(outer: f64, wall: f64) -> Self {
        let inner = outer - 2.0 * wall;
        let i = std::f64::consts::PI * (outer.powi(4) - inner.powi(4)) / 64.0;
        Section { area: std::f64::consts::PI * (outer * outer - inner * inner) / 4.0, iy: i, iz: i, torsion: 2.0 * i }
    }
}

/// The rotation from global to element axes: local x along the beam from `a` to `b`, local z
/// in the plane of x and `up` (any vector not parallel to the beam).
pub fn beam_axes(a: Vector3<f64>, b: Vector3<f64>, up: Vector3<f64>) -> Result<Matrix3<f64>, StructureError> {
    let axis = b - a;
    let length = axis.norm();
    positive("beam length", length)?;
    let x = axis / length;
    let y = up.cross(&x);
    if y.norm() <= 1e-9 * up.norm().max(f64::MIN_POSITIVE) {
        return Err(StructureError::Parameter {
            name: "beam orientation vector",
            value: up.norm(),
            reason: "is parallel to the beam",
        });
    }
    let y = y.normalize();
    let z = x.cross(&y);
    Ok(Matrix3::from_rows(&[x.transpose(), y.transpose(), z.transpose()]))
}

/// The 12x12 block-diagonal transformation diag(R, R, R, R) of a two-node element.
pub fn element_rotation(r: &Matrix3<f64>) -> Matrix12 {
    let mut t = Matrix12::zeros();
    for block in 0..4 {
        t.fixed_view_mut::<3, 3>(3 * block, 3 * block).copy_from(r);
    }
    t
}

/// Stiffness of a 3D Euler-Bernoulli beam in its own axes (x along the beam): axial EA/L,
/// torsion GJ/L, bending about z (v, rz) and about y (w, ry, with ry = -dw/dx).
pub fn beam_stiffness_local(length: f64, material: &Material, section: &Section) -> Matrix12 {
    let l = length;
    let mut k = Matrix12::zeros();
    let axial = material.young * section.area / l;
    let torsion = material.shear * section.torsion / l;
    for (i, j, v) in [(0, 0, axial), (6, 6, axial), (0, 6, -axial), (3, 3, torsion), (9, 9, torsion), (3, 9, -torsion)]
    {
        k[(i, j)] = v;
        k[(j, i)] = v;
    }
    // Bending: the cubic Hermite beam, [12, 6L, -12, 6L; 6L, 4L^2, -6L, 2L^2; ...] EI / L^3.
    let bending = |ei: f64, dofs: [usize; 4], sign: f64, k: &mut Matrix12| {
        let c = ei / (l * l * l);
        let pattern = [
            [12.0, sign * 6.0 * l, -12.0, sign * 6.0 * l],
            [sign * 6.0 * l, 4.0 * l * l, -sign * 6.0 * l, 2.0 * l * l],
            [-12.0, -sign * 6.0 * l, 12.0, -sign * 6.0 * l],
            [sign * 6.0 * l, 2.0 * l * l, -sign * 6.0 * l, 4.0 * l * l],
        ];
        for (a, &i) in dofs.iter().enumerate() {
            for (b, &j) in dofs.iter().enumerate() {
                k[(i, j)] = c * pattern[a][b];
            }
        }
    };
    bending(material.young * section.iz, [1, 5, 7, 11], 1.0, &mut k);
    bending(material.young * section.iy, [2, 4, 8, 10], -1.0, &mut k);
    k
}

/// Consistent mass of the same beam: rho A L / 420 [156, 22L, 54, -13L; ...] in bending,
/// rho A L / 6 [2, 1; 1, 2] axially and rho (Iy + Iz) L / 6 [2, 1; 1, 2] in torsion.
pub fn beam_mass_local(length: f64, material: &Material, section: &Section) -> Matrix12 {
    let l = length;
    let mut m = Matrix12::zeros();
    let axial = material.density * section.area * l / 6.0;
    let torsion = material.density * (section.iy + section.iz) * l / 6.0;
    for (i, j, v) in [
        (0, 0, 2.0 * axial),
        (6, 6, 2.0 * axial),
        (0, 6, axial),
        (3, 3, 2.0 * torsion),
        (9, 9, 2.0 * torsion),
        (3, 9, torsion),
    ] {
        m[(i, j)] = v;
        m[(j, i)] = v;
    }
    let c = material.density * section.area * l / 420.0;
    let bending = |dofs: [usize; 4], sign: f64, m: &mut Matrix12| {
        let pattern = [
            [156.0, sign * 22.0 * l, 54.0, -sign * 13.0 * l],
            [sign * 22.0 * l, 4.0 * l * l, sign * 13.0 * l, -3.0 * l * l],
            [54.0, sign * 13.0 * l, 156.0, -sign * 22.0 * l],
            [-sign * 13.0 * l, -3.0 * l * l, -sign * 22.0 * l, 4.0 * l * l],
        ];
        for (a, &i) in dofs.iter().enumerate() {
            for (b, &j) in dofs.iter().enumerate() {
                m[(i, j)] = c * pattern[a][b];
            }
        }
    };
    bending([1, 5, 7, 11], 1.0, &mut m);
    bending([2, 4, 8, 10], -1.0, &mut m);
    m
}

/// A beam between two nodes in global axes: (stiffness, mass), each T^T K_local T.
pub fn beam(
    a: Vector3<f64>,
    b: Vector3<f64>,
    up: Vector3<f64>,
    material: &Material,
    section: &Section,
) -> Result<(Matrix12, Matrix12), StructureError> {
    positive("Young's modulus", material.young)?;
    positive("shear modulus", material.shear)?;
    positive("density", material.density)?;
    positive("section area", section.area)?;
    positive("section Iy", section.iy)?;
    positive("section Iz", section.iz)?;
    positive("torsion constant", section.torsion)?;
    let axes = beam_axes(a, b, up)?;
    let t = element_rotation(&axes);
    let length = (b - a).norm();
    let k = t.transpose() * beam_stiffness_local(length, material, section) * t;
    let m = t.transpose() * beam_mass_local(length, material, section) * t;
    Ok((k, m))
}

/// A 6-DoF spring between two nodes (a Minus-K isolator, or a stiff connection), with the six
/// stiffnesses given along the axes `axes` (rows: the spring's x, y, z in global coordinates).
pub fn spring(stiffness: [f64; 6], axes: &Matrix3<f64>) -> Result<Matrix12, StructureError> {
    for (k, name) in stiffness.iter().zip(["kx", "ky", "kz", "krx", "kry", "krz"]) {
        if !(*k >= 0.0 && k.is_finite()) {
            return Err(StructureError::Parameter { name, value: *k, reason: "must be zero or positive and finite" });
        }
    }
    let mut local = Matrix12::zeros();
    for (d, &k) in stiffness.iter().enumerate() {
        local[(d, d)] = k;
        local[(d + 6, d + 6)] = k;
        local[(d, d + 6)] = -k;
        local[(d + 6, d)] = -k;
    }
    let t = element_rotation(axes);
    Ok(t.transpose() * local * t)
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{DMatrix, DVector};

    /// A straight cantilever of `n` beams along `direction`, clamped at node 0: (K, M) of the
    /// free DoFs (6 n of them), assembled densely for the test.
    fn cantilever(
        n: usize,
        length: f64,
        direction: Vector3<f64>,
        up: Vector3<f64>,
        material: &Material,
        section: &Section,
    ) -> (DMatrix<f64>, DMatrix<f64>) {
        let size = 6 * (n + 1);
        let (mut k, mut m) = (DMatrix::zeros(size, size), DMatrix::zeros(size, size));
        let step = direction.normalize() * (length / n as f64);
        for e in 0..n {
            let (a, b) = (step * e as f64, step * (e + 1) as f64);
            let (ke, me) = beam(a, b, up, material, section).unwrap();
            for i in 0..12 {
                for j in 0..12 {
                    k[(6 * e + i, 6 * e + j)] += ke[(i, j)];
                    m[(6 * e + i, 6 * e + j)] += me[(i, j)];
                }
            }
        }
        let free = |x: &DMatrix<f64>| x.view((6, 6), (size - 6, size - 6)).into_owned();
        (free(&k), free(&m))
    }

    fn steel_bar() -> (Material, Section) {
        (Material::aisi_316(), Section::rectangle(0.02, 0.01))
    }

    #[test]
    fn cantilever_tip_deflection_and_rotation_match_beam_theory() {
        let (material, section) = steel_bar();
        let length = 1.0;
        let (k, _) = cantilever(10, length, Vector3::x(), Vector3::z(), &material, &section);
        let n = k.nrows();
        let p = 10.0;
        // Tip load along global z (local z, bending about y, EIy).
        let mut f = DVector::zeros(n);
        f[n - 6 + 2] = p;
        let u = k.clone().lu().solve(&f).unwrap();
        let ei = material.young * section.iy;
        assert!((u[n - 6 + 2] / (p * length.powi(3) / (3.0 * ei)) - 1.0).abs() < 1e-9);
        assert!((u[n - 6 + 4] / (-p * length * length / (2.0 * ei)) - 1.0).abs() < 1e-9, "rotation about y = -dw/dx");
        // Tip load along y (bending about z, EIz), axial load, torsion.
        let mut f = DVector::zeros(n);
        f[n - 6 + 1] = p;
        f[n - 6] = p;
        f[n - 6 + 3] = p;
        let u = k.lu().solve(&f).unwrap();
        assert!((u[n - 6 + 1] / (p * length.powi(3) / (3.0 * material.young * section.iz)) - 1.0).abs() < 1e-9);
        assert!((u[n - 6] / (p * length / (material.young * section.area)) - 1.0).abs() < 1e-9);
        assert!((u[n - 6 + 3] / (p * length / (material.shear * section.torsion)) - 1.0).abs() < 1e-9);
    }

    #[test]
    fn first_bending_frequency_matches_euler_bernoulli_within_half_a_percent_at_ten_elements() {
        let (material, section) = steel_bar();
        let length = 1.0;
        // Along an oblique direction, so that the rotation to global axes is exercised too.
        let direction = Vector3::new(1.0, 2.0, -0.5);
        let up = Vector3::new(0.3, -0.1, 1.0);
        let (k, m) = cantilever(10, length, direction, up, &material, &section);
        let l = m.clone().cholesky().unwrap().l();
        let l_inverse = l.clone().try_inverse().unwrap();
        let a = &l_inverse * k * l_inverse.transpose();
        let mut omega2: Vec<f64> = ((&a + a.transpose()) * 0.5).symmetric_eigen().eigenvalues.iter().copied().collect();
        omega2.sort_by(f64::total_cmp);
        // Beta_1 L = 1.875104: omega_1 = (1.875104 / L)^2 sqrt(E I / (rho A)), weaker axis first.
        let beta = 1.875_104_068_711_961 / length;
        let weak = material.young * section.iy.min(section.iz);
        let expected = beta * beta * (weak / (material.density * section.area)).sqrt();
        let first = omega2[0].sqrt();
        assert!((first / expected - 1.0).abs() < 0.005, "{first} vs {expected}");
        let strong =
            beta * beta * (material.young * section.iy.max(section.iz) / (material.density * section.area)).sqrt();
        assert!((omega2[1].sqrt() / strong - 1.0).abs() < 0.005);
    }

    #[test]
    fn element_matrices_are_symmetric_and_a_free_beam_has_six_rigid_modes() {
        let (material, section) = steel_bar();
        let (k, m) = beam(
            Vector3::new(0.1, 0.2, 0.3),
            Vector3::new(0.4, -0.2, 0.9),
            Vector3::new(0.0, 1.0, 0.0),
            &material,
            &section,
        )
        .unwrap();
        assert!((k - k.transpose()).norm() <= 1e-12 * k.norm());
        assert!((m - m.transpose()).norm() <= 1e-12 * m.norm());
        let eigen = DMatrix::from_fn(12, 12, |i, j| k[(i, j)]).symmetric_eigen();
        let scale = eigen.eigenvalues.amax();
        assert_eq!(eigen.eigenvalues.iter().filter(|l| l.abs() < 1e-9 * scale).count(), 6);
        // The consistent mass carries the bar's mass in every translation.
        let total = material.density * section.area * Vector3::<f64>::new(0.3, -0.4, 0.6).norm();
        for d in 0..3 {
            let mut rigid = nalgebra::SVector::<f64, 12>::zeros();
            rigid[d] = 1.0;
            rigid[6 + d] = 1.0;
            let carried: f64 = (rigid.transpose() * m * rigid)[(0, 0)];
            assert!((carried / total - 1.0).abs() < 1e-12);
        }
        assert!(beam(Vector3::zeros(), Vector3::x(), Vector3::x(), &material, &section).is_err());
    }
}
