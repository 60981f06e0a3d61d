//! The inverse of a 6×6 symmetric positive definite matrix by its Cholesky factor, for a free
//! joint's joint-space inertia `D` in the articulated-body algorithm.
//!
//! It performs nalgebra's `Cholesky::new` and `Cholesky::inverse` (`L Lᵀ X = 1` by forward,
//! then backward substitution) operation for operation, in the same order, so its results are
//! theirs bit for bit; what it saves is their general loops over run-time sizes and views. One
//! difference in work, none in result: the forward substitution of identity column `c` starts
//! at row `c`. Above it the column is `+0` and stays `+0` (`+0 / L_ii = +0` for a pivot
//! `L_ii > 0`, and `+0 − 0·L_ri = +0` for a finite `L_ri`). Every entry below the diagonal of a
//! factor that exists is finite: an infinite or NaN `L_ri` subtracts `L_ri²` from pivot `r`,
//! which then is `−∞` or NaN, and the factorisation declines.

use nalgebra::Matrix6;

const N: usize = 6;

/// `D⁻¹` and the diagonal of `D`'s Cholesky factor `L` (`D = L Lᵀ`), read from the lower
/// triangle of `d` only; `None` where nalgebra's `Cholesky::new` declines (a diagonal pivot
/// that is zero, negative or NaN).
pub(crate) fn spd_inverse6(d: &Matrix6<f64>) -> Option<(Matrix6<f64>, [f64; N])> {
    let l = cholesky_lower(d)?;
    // Row-major: the substitutions run over all six columns at once, each column's operations
    // in its own order, so the columns' independent division chains overlap.
    let mut x = [[0.0; N]; N];
    for (i, row) in x.iter_mut().enumerate() {
        row[i] = 1.0;
    }
    forward_substitute(&l, &mut x);
    backward_substitute(&l, &mut x);
    let diag = std::array::from_fn(|j| l[j][j]);
    // `x` is row-major, nalgebra's storage column-major (and `D⁻¹` is symmetric only up to
    // rounding).
    Some((
        Matrix6::from_data(nalgebra::ArrayStorage(x)).transpose(),
        diag,
    ))
}

/// The Cholesky factor, column-major (`l[col][row]`), lower triangle; the strict upper
/// triangle keeps `d`'s entries and is never read. Column `j` subtracts each earlier column's
/// contribution in turn (`L_ij ← L_ij − L_jk L_ik`, k ascending), then takes the square root
/// of its pivot and divides the rest of the column by it.
fn cholesky_lower(d: &Matrix6<f64>) -> Option<[[f64; N]; N]> {
    let mut l = d.data.0;
    for j in 0..N {
        let (done, rest) = l.split_at_mut(j);
        let col = &mut rest[0];
        for prev in done.iter() {
            let factor = -prev[j];
            for (x, p) in col[j..].iter_mut().zip(&prev[j..]) {
                *x += factor * p;
            }
        }
        let pivot = col[j];
        // nalgebra declines a zero pivot, and `try_sqrt` a negative or NaN one.
        if pivot.is_nan() || pivot <= 0.0 {
            return None;
        }
        let denom = pivot.sqrt();
        col[j] = denom;
        for x in &mut col[j + 1..] {
            *x /= denom;
        }
    }
    Some(l)
}

/// Solves `L Y = 1` in place (`x[row][col]`, the identity on entry). Column `c` starts at row
/// `c`: the rows above it are `+0` and stay so (module documentation).
fn forward_substitute(l: &[[f64; N]; N], x: &mut [[f64; N]; N]) {
    for i in 0..N {
        let mut coeff = [0.0; N];
        for c in 0..=i {
            coeff[c] = x[i][c] / l[i][i];
            x[i][c] = coeff[c];
        }
        for r in i + 1..N {
            for c in 0..=i {
                x[r][c] += -coeff[c] * l[i][r];
            }
        }
    }
}

/// Solves `Lᵀ X = Y` in place. Each dot product starts from `+0` and adds its terms from the
/// diagonal down, as nalgebra's dot of a run-time-length view does for fewer than 8 terms.
fn backward_substitute(l: &[[f64; N]; N], x: &mut [[f64; N]; N]) {
    for i in (0..N).rev() {
        let mut dot = [0.0; N];
        for k in i + 1..N {
            for c in 0..N {
                dot[c] += l[i][k] * x[k][c];
            }
        }
        for c in 0..N {
            x[i][c] = (x[i][c] - dot[c]) / l[i][i];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// nalgebra's general factorisation and inverse, the second algorithm.
    fn general(d: &Matrix6<f64>) -> Option<(Matrix6<f64>, [f64; N])> {
        let chol = d.cholesky()?;
        let diag = std::array::from_fn(|j| chol.l_dirty()[(j, j)]);
        Some((chol.inverse(), diag))
    }

    fn bits(m: &Matrix6<f64>) -> Vec<u64> {
        m.iter().map(|x| x.to_bits()).collect()
    }

    fn assert_same(d: &Matrix6<f64>) {
        match (spd_inverse6(d), general(d)) {
            (Some((inv, diag)), Some((inv_g, diag_g))) => {
                assert_eq!(bits(&inv), bits(&inv_g), "inverse of {d}");
                assert_eq!(diag.map(f64::to_bits), diag_g.map(f64::to_bits));
            }
            (None, None) => {}
            (a, b) => panic!(
                "one declined: {:?} against {:?} for {d}",
                a.is_some(),
                b.is_some()
            ),
        }
    }

    /// `A Aᵀ + ε 1`: SPD for any `A`, ill-conditioned for small `ε` and a near-singular `A`.
    fn spd(a: &[f64], eps: f64) -> Matrix6<f64> {
        let a = Matrix6::from_column_slice(a);
        a * a.transpose() + Matrix6::identity() * eps
    }

    proptest! {
        #[test]
        fn random_spd_matrices_invert_bit_for_bit_as_nalgebra_does(
            a in prop::collection::vec(-10.0f64..10.0, 36),
            log_eps in -12.0f64..2.0,
        ) {
            assert_same(&spd(&a, 10f64.powf(log_eps)));
        }

        #[test]
        fn indefinite_and_dirty_matrices_are_declined_or_inverted_as_by_nalgebra(
            a in prop::collection::vec(-10.0f64..10.0, 36),
        ) {
            // Not symmetric: the upper triangle is ignored by both; often not definite.
            assert_same(&Matrix6::from_column_slice(&a));
        }
    }

    #[test]
    fn structured_zeros_keep_their_signs() {
        // A free body's joint-space inertia at rest in world axes: block structure with exact
        // zeros (and a negative coupling, whose products are -0 in the substitutions).
        let mut d = Matrix6::zeros();
        let inertia = [15.25, 26.65, 37.0];
        for k in 0..3 {
            d[(k, k)] = inertia[k] + 240.0 * 0.6465f64.powi(2);
            d[(k + 3, k + 3)] = 240.0;
        }
        d[(0, 4)] = -240.0 * 0.6465;
        d[(4, 0)] = d[(0, 4)];
        d[(1, 3)] = 240.0 * 0.6465;
        d[(3, 1)] = d[(1, 3)];
        assert_same(&d);
        assert_same(&Matrix6::identity());
        assert_same(&-Matrix6::identity());
        assert_same(&Matrix6::zeros());
    }

    /// Infinite or NaN entries decline where nalgebra declines (the module's argument that a
    /// factor that exists has finite entries below its diagonal).
    #[test]
    fn non_finite_entries_follow_nalgebra() {
        let mut d = spd(&[0.5; 36], 1.0);
        d[(3, 1)] = f64::INFINITY;
        assert_same(&d);
        d[(3, 1)] = f64::NAN;
        assert_same(&d);
        let mut d = spd(&[0.5; 36], 1.0);
        d[(2, 2)] = f64::INFINITY;
        assert_same(&d);
        d[(5, 5)] = f64::NAN;
        assert_same(&d);
    }
}
