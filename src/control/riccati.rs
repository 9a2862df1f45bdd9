//! Continuous algebraic Riccati equations A^T X + X A - X G X + Q = 0 through the stable
//! invariant subspace of the Hamiltonian H = [[A, -G], [-Q, -A^T]] (Laub, "A Schur method for
//! solving algebraic Riccati equations", IEEE TAC 24(6), 1979; the method of SLICOT SB02RD).
//!
//! Written here because no maintained Rust crate solves Riccati equations and neither nalgebra
//! nor faer reorders a Schur form. The reordering works on the complex Schur form, where a swap
//! of two adjacent eigenvalues is one plane rotation (as LAPACK's ZTREXC does); the real Schur
//! form of DTREXC would need 2x2-block swaps through a Sylvester equation for the same
//! subspace. The equation is scaled as SB02RD's scaling option does (Q / s, G s with
//! s = sqrt(||Q|| / ||G||)), so that X is not computed from a badly scaled Hamiltonian.

use nalgebra::{Complex, DMatrix};

type C64 = Complex<f64>;

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RiccatiError {
    #[error("matrix {name} is {rows}x{cols}, expected {expected}x{expected}")]
    Dimension { name: &'static str, rows: usize, cols: usize, expected: usize },
    #[error("matrix {0} has a non-finite entry")]
    NonFinite(&'static str),
    #[error("matrix {0} is not symmetric")]
    NotSymmetric(&'static str),
    #[error("the Hamiltonian has an eigenvalue {re:e} {im:+e}i on or within {tolerance:e} of the imaginary axis: no stabilising solution (the plant has an undamped mode that the weights do not reach; add damping, or a weight that sees the mode)")]
    ImaginaryAxis { re: f64, im: f64, tolerance: f64 },
    #[error("the Schur iteration did not converge")]
    Schur,
    #[error("the stable subspace has no invertible upper block: no stabilising solution (the pair (A, B) is not stabilisable or (A, Q) not detectable)")]
    NoStabilisingSolution,
    #[error("the solution misses the equation by a relative residual of {0:e}")]
    Residual(f64),
}

/// The stabilising solution and how well it satisfies the equation.
#[derive(Debug, Clone)]
pub struct CareSolution {
    pub x: DMatrix<f64>,
    /// ||A^T X + X A - X G X + Q||_F / (||Q||_F + 2 ||A||_F ||X||_F + ||G||_F ||X||_F^2).
    pub relative_residual: f64,
}

/// Relative residual above which a solution is refused rather than returned.
pub const RESIDUAL_LIMIT: f64 = 1e-8;

fn square(name: &'static str, m: &DMatrix<f64>, n: usize) -> Result<(), RiccatiError> {
    if m.nrows() != n || m.ncols() != n {
        return Err(RiccatiError::Dimension { name, rows: m.nrows(), cols: m.ncols(), expected: n });
    }
    if m.iter().any(|x| !x.is_finite()) {
        return Err(RiccatiError::NonFinite(name));
    }
    Ok(())
}

fn symmetric(name: &'static str, m: &DMatrix<f64>) -> Result<DMatrix<f64>, RiccatiError> {
    let scale = m.norm().max(f64::MIN_POSITIVE);
    if (m - m.transpose()).norm() > 1e-10 * scale {
        return Err(RiccatiError::NotSymmetric(name));
    }
    Ok((m + m.transpose()) * 0.5)
}

/// The residual of X in the (unscaled) equation, relative to the size of its terms.
pub fn relative_residual(a: &DMatrix<f64>, g: &DMatrix<f64>, q: &DMatrix<f64>, x: &DMatrix<f64>) -> f64 {
    let residual = a.transpose() * x + x * a - x * g * x + q;
    let size = q.norm() + 2.0 * a.norm() * x.norm() + g.norm() * x.norm() * x.norm();
    residual.norm() / size.max(f64::MIN_POSITIVE)
}

/// Swaps the adjacent eigenvalues k and k+1 of the upper triangular `t`, updating `z` so that
/// H = Z T Z^H still holds. The rotation's first column is the eigenvector of the 2x2 block for
/// t[k+1, k+1], so that eigenvalue moves to position k.
fn swap(t: &mut DMatrix<C64>, z: &mut DMatrix<C64>, k: usize) {
    let (t11, t22, t12) = (t[(k, k)], t[(k + 1, k + 1)], t[(k, k + 1)]);
    let (v1, v2) = (t12, t22 - t11);
    let norm = (v1.norm_sqr() + v2.norm_sqr()).sqrt();
    if norm == 0.0 {
        return; // equal eigenvalues with a zero coupling: nothing to move
    }
    let (c, s) = (v1 / norm, v2 / norm);
    // G = [[c, -conj(s)], [s, conj(c)]]; T <- G^H T G, Z <- Z G.
    let n = t.ncols();
    for j in 0..n {
        let (a, b) = (t[(k, j)], t[(k + 1, j)]);
        t[(k, j)] = c.conj() * a + s.conj() * b;
        t[(k + 1, j)] = -s * a + c * b;
    }
    for i in 0..n {
        let (a, b) = (t[(i, k)], t[(i, k + 1)]);
        t[(i, k)] = a * c + b * s;
        t[(i, k + 1)] = -a * s.conj() + b * c.conj();
    }
    for i in 0..z.nrows() {
        let (a, b) = (z[(i, k)], z[(i, k + 1)]);
        z[(i, k)] = a * c + b * s;
        z[(i, k + 1)] = -a * s.conj() + b * c.conj();
    }
    t[(k + 1, k)] = C64::new(0.0, 0.0);
    t[(k, k)] = t22;
    t[(k + 1, k + 1)] = t11;
}

/// Solves A^T X + X A - X G X + Q = 0 for the stabilising X (A - G X stable), with G and Q
/// symmetric (G = B R^-1 B^T for the control problem).
pub fn solve_care(a: &DMatrix<f64>, g: &DMatrix<f64>, q: &DMatrix<f64>) -> Result<CareSolution, RiccatiError> {
    let n = a.nrows();
    square("A", a, n)?;
    square("G", g, n)?;
    square("Q", q, n)?;
    let (g, q) = (symmetric("G", g)?, symmetric("Q", q)?);
    // SB02RD-style scaling: solve with Q / s and G s, whose solution is X / s.
    let s = if q.norm() > 0.0 && g.norm() > 0.0 { (q.norm() / g.norm()).sqrt() } else { 1.0 };
    let mut h = DMatrix::<f64>::zeros(2 * n, 2 * n);
    h.view_mut((0, 0), (n, n)).copy_from(a);
    h.view_mut((0, n), (n, n)).copy_from(&(&g * -s));
    h.view_mut((n, 0), (n, n)).copy_from(&(&q * (-1.0 / s)));
    h.view_mut((n, n), (n, n)).copy_from(&(-a.transpose()));
    // The Hamiltonian as it stands first, so that every problem it solves keeps its bits; when
    // it finds an eigenvalue within rounding of the imaginary axis, again after balancing
    // (docs/models.md 4.1): the eigenvalues of a structural plant span 1e-3 to 1e4 rad/s and its
    // weights 1e-9 to 1e9, and the slow ones are then lost in the rounding of ||H||, which
    // balancing brings down by orders of magnitude.
    let (u1, u2, scale) = match stable_basis(&h, n) {
        Err(RiccatiError::ImaginaryAxis { .. }) => {
            let (scale, balanced) = balance(&h);
            let (u1, u2) = stable_basis(&balanced, n)?;
            (u1, u2, scale)
        }
        Ok((u1, u2)) => (u1, u2, vec![1.0; 2 * n]),
        Err(e) => return Err(e),
    };
    // X = U2 U1^-1 from the stable subspace [U1; U2]: solve U1^T X^T = U2^T.
    let lu = u1.transpose().lu();
    if lu.u().diagonal().iter().any(|d| d.norm() <= f64::EPSILON * u1.norm() * n as f64) {
        return Err(RiccatiError::NoStabilisingSolution);
    }
    let xt = lu.solve(&u2.transpose()).ok_or(RiccatiError::NoStabilisingSolution)?;
    // With H = D Hb D^-1 the subspace of H is D [U1; U2], so X = D2 (U2 U1^-1) D1^-1.
    let x_complex = DMatrix::from_fn(n, n, |i, j| xt[(j, i)] * (scale[n + i] / scale[j]));
    let x = x_complex.map(|c| c.re) * s;
    let x = (&x + x.transpose()) * 0.5;
    let relative_residual = relative_residual(a, &g, &q, &x);
    if relative_residual.is_nan() || relative_residual > RESIDUAL_LIMIT {
        return Err(RiccatiError::Residual(relative_residual));
    }
    Ok(CareSolution { x, relative_residual })
}

/// The stable invariant subspace [U1; U2] of a 2n x 2n Hamiltonian, through its complex Schur
/// form reordered with the stable eigenvalues first; refused when an eigenvalue lies within
/// 1e3 eps ||H|| of the imaginary axis.
fn stable_basis(h: &DMatrix<f64>, n: usize) -> Result<(DMatrix<C64>, DMatrix<C64>), RiccatiError> {
    let tolerance = 1e3 * f64::EPSILON * h.norm();

    let complex = h.map(|x| C64::new(x, 0.0));
    // An iteration limit: with none (0) nalgebra's Schur never returns on some inputs.
    let schur = nalgebra::linalg::Schur::try_new(complex, f64::EPSILON, 400 * n.max(1)).ok_or(RiccatiError::Schur)?;
    let (mut z, mut t) = schur.unpack();
    for i in 0..2 * n {
        let lambda = t[(i, i)];
        if lambda.re.abs() <= tolerance {
            return Err(RiccatiError::ImaginaryAxis { re: lambda.re, im: lambda.im, tolerance });
        }
        for j in 0..i {
            t[(i, j)] = C64::new(0.0, 0.0); // below the diagonal only rounding remains
        }
    }
    // Bubble the stable eigenvalues to the leading positions, keeping their order.
    let mut placed = 0;
    for i in 0..2 * n {
        if t[(i, i)].re < 0.0 {
            for k in (placed..i).rev() {
                swap(&mut t, &mut z, k);
            }
            placed += 1;
        }
    }
    if placed != n {
        return Err(RiccatiError::NoStabilisingSolution);
    }
    Ok((z.view((0, 0), (n, n)).into_owned(), z.view((n, 0), (n, n)).into_owned()))
}

/// Diagonal similarity D^-1 H D by powers of two that brings each row's and column's norms
/// together (Parlett and Reinsch, as LAPACK's DGEBAL does without its permutations): the same
/// eigenvalues, and a norm that no longer carries the spread of the entries. Written by hand:
/// nalgebra and faer do not balance. Returns (D, D^-1 H D).
fn balance(h: &DMatrix<f64>) -> (Vec<f64>, DMatrix<f64>) {
    let m = h.nrows();
    let mut b = h.clone();
    let mut d = vec![1.0; m];
    let mut changed = true;
    let mut sweeps = 0;
    while changed && sweeps < 100 {
        changed = false;
        sweeps += 1;
        for i in 0..m {
            let column: f64 = (0..m).filter(|&k| k != i).map(|k| b[(k, i)].abs()).sum();
            let row: f64 = (0..m).filter(|&k| k != i).map(|k| b[(i, k)].abs()).sum();
            if column == 0.0 || row == 0.0 {
                continue;
            }
            // The power of two nearest sqrt(row / column) makes both sums alike.
            let f = 2f64.powi((0.5 * (row / column).log2()).round() as i32);
            // Scale only when it lowers the row-plus-column sum by 5 % at least.
            if f != 1.0 && column * f + row / f < 0.95 * (column + row) {
                changed = true;
                d[i] *= f;
                b.row_mut(i).scale_mut(1.0 / f);
                b.column_mut(i).scale_mut(f);
            }
        }
    }
    (d, b)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Scalar case: 2 a x - g x^2 + q = 0, stabilising root x = (a + sqrt(a^2 + g q)) / g.
    #[test]
    fn scalar_equation_has_the_closed_form_root() {
        for (a, g, q) in [(1.0, 2.0, 3.0), (-0.5, 1e-3, 10.0), (3.0, 1e4, 1e-6)] {
            let x = solve_care(
                &DMatrix::from_element(1, 1, a),
                &DMatrix::from_element(1, 1, g),
                &DMatrix::from_element(1, 1, q),
            )
            .unwrap()
            .x[(0, 0)];
            let expected: f64 = (a + (a * a + g * q).sqrt()) / g;
            assert!((x / expected - 1.0).abs() < 1e-12, "{a} {g} {q}: {x} vs {expected}");
        }
    }

    /// A double integrator with state weight I and unit control weight: X = [[sqrt 3, 1], [1, sqrt 3]].
    #[test]
    fn double_integrator_lqr() {
        let a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, 0.0, 0.0]);
        let g = DMatrix::from_row_slice(2, 2, &[0.0, 0.0, 0.0, 1.0]);
        let q = DMatrix::identity(2, 2);
        let x = solve_care(&a, &g, &q).unwrap().x;
        let r3 = 3f64.sqrt();
        let expected = DMatrix::from_row_slice(2, 2, &[r3, 1.0, 1.0, r3]);
        assert!((x - expected).norm() < 1e-12);
    }

    #[test]
    fn an_unreachable_undamped_mode_is_reported() {
        // An undamped oscillator that neither G nor Q sees: Hamiltonian eigenvalues +-j.
        let a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -1.0, 0.0]);
        let zero = DMatrix::zeros(2, 2);
        assert!(matches!(solve_care(&a, &zero, &zero), Err(RiccatiError::ImaginaryAxis { .. })));
        let bad = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, 0.0, 0.0]);
        assert!(matches!(solve_care(&a, &bad, &DMatrix::identity(2, 2)), Err(RiccatiError::NotSymmetric("G"))));
    }

    /// Two decoupled states whose weights are scaled oppositely by 1e20 (G large where Q is
    /// small, and the reverse), as a structural plant's weights are: no single scale s fixes
    /// both, ||H|| is 1e10 while the slow eigenvalue is 1e-3, so the plain Schur form cannot
    /// tell it from the imaginary axis; after balancing each state has the scalar closed form
    /// x = q / (sqrt(a^2 + g q) - a).
    #[test]
    fn a_badly_scaled_equation_is_solved_after_balancing() {
        let (a, g, q) = ([-1e-3, -2.0], [1e10, 1e-10], [1e-22, 1e10]);
        let diagonal = |v: [f64; 2]| DMatrix::from_diagonal(&nalgebra::DVector::from_row_slice(&v));
        let (am, gm, qm) = (diagonal(a), diagonal(g), diagonal(q));
        let mut h = DMatrix::<f64>::zeros(4, 4);
        h.view_mut((0, 0), (2, 2)).copy_from(&am);
        h.view_mut((0, 2), (2, 2)).copy_from(&(-&gm));
        h.view_mut((2, 0), (2, 2)).copy_from(&(-&qm));
        h.view_mut((2, 2), (2, 2)).copy_from(&(-&am));
        assert!(matches!(stable_basis(&h, 2), Err(RiccatiError::ImaginaryAxis { .. })));
        let x = solve_care(&am, &gm, &qm).unwrap().x;
        for i in 0..2 {
            let expected = q[i] / ((a[i] * a[i] + g[i] * q[i]).sqrt() - a[i]);
            assert!((x[(i, i)] / expected - 1.0).abs() < 1e-9, "x{i} = {} vs {expected}", x[(i, i)]);
        }
        // The coupling is zero; what remains is rounding of the larger entry.
        assert!(x[(0, 1)].abs() < 1e-12 * x.norm(), "{}", x[(0, 1)]);
    }
}
