//! The little linear algebra the predictors need, all on faer.

use faer::{Mat, Side};

/// Relative rank tolerance of [`basic_solution`]: MATLAB's backslash treats R's diagonal
/// entries below `max(m, n) * eps * |R[0, 0]|` as zero, and so do we.
pub const RANK_TOL_FACTOR: f64 = f64::EPSILON;

/// The basic solution of `a x = b` (any shape), as MATLAB's backslash computes it: a
/// column-pivoted QR factorisation `a P^T = Q R`, the leading `rank` pivoted unknowns solved
/// from R's triangle, the others set to zero. For an overdetermined full-rank system this is
/// the least-squares solution; for an underdetermined one it is *not* the minimum-norm one.
pub fn basic_solution(a: &Mat<f64>, b: &[f64]) -> Vec<f64> {
    let (m, n) = (a.nrows(), a.ncols());
    let qr = a.col_piv_qr();
    let r = qr.R();
    let q = qr.compute_thin_Q();
    let k = m.min(n);
    let tol = (m.max(n) as f64) * RANK_TOL_FACTOR * r[(0, 0)].abs();
    let rank = (0..k).take_while(|&i| r[(i, i)].abs() > tol).count();
    // y = Q^T b, restricted to the first `rank` components.
    let mut y: Vec<f64> = (0..rank)
        .map(|i| (0..m).map(|row| q[(row, i)] * b[row]).sum())
        .collect();
    for i in (0..rank).rev() {
        let s: f64 = ((i + 1)..rank).map(|j| r[(i, j)] * y[j]).sum();
        y[i] = (y[i] - s) / r[(i, i)];
    }
    let (fwd, _) = qr.P().arrays();
    let mut x = vec![0.0; n];
    for (i, &yi) in y.iter().enumerate() {
        x[fwd[i]] = yi;
    }
    x
}

/// Solves the symmetric positive definite system `a x = b` by Cholesky; `None` if `a` is not
/// numerically positive definite.
pub fn spd_solve(a: &Mat<f64>, b: &[f64]) -> Option<Vec<f64>> {
    let llt = a.llt(Side::Lower).ok()?;
    let rhs = Mat::from_fn(b.len(), 1, |i, _| b[i]);
    let x = faer::linalg::solvers::Solve::solve(&llt, &rhs);
    let out: Vec<f64> = (0..b.len()).map(|i| x[(i, 0)]).collect();
    out.iter().all(|v| v.is_finite()).then_some(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn basic_solution_solves_a_square_system() {
        let a = Mat::from_fn(3, 3, |i, j| {
            [[4.0, 1.0, 0.5], [1.0, 3.0, 0.2], [0.5, 0.2, 2.0]][i][j]
        });
        let x = basic_solution(&a, &[1.0, 2.0, 3.0]);
        for i in 0..3 {
            let ax: f64 = (0..3).map(|j| a[(i, j)] * x[j]).sum();
            assert!((ax - [1.0, 2.0, 3.0][i]).abs() < 1e-12);
        }
    }

    #[test]
    fn basic_solution_of_an_underdetermined_system_has_a_zero() {
        // Two equations, three unknowns: one unknown is set to zero, the equations hold.
        let a = Mat::from_fn(2, 3, |i, j| [[1.0, 0.5, 1.0], [0.5, 1.0, 1.0]][i][j]);
        let x = basic_solution(&a, &[2.0, 1.0]);
        assert_eq!(x.iter().filter(|v| **v == 0.0).count(), 1, "{x:?}");
        for i in 0..2 {
            let ax: f64 = (0..3).map(|j| a[(i, j)] * x[j]).sum();
            assert!((ax - [2.0, 1.0][i]).abs() < 1e-12);
        }
    }

    #[test]
    fn basic_solution_of_a_rank_deficient_system_stays_bounded() {
        // Columns 0 - 1 = column 2: rank 2.
        let a = Mat::from_fn(3, 3, |i, j| {
            let x0 = 0.3 + 0.6 * i as f64;
            [x0 + 0.6, x0, 1.0][j] * if j == 2 { 0.6 } else { 1.0 }
        });
        let x = basic_solution(&a, &[2.1, 2.7, 3.3]);
        assert!(x.iter().all(|v| v.abs() < 1e6), "{x:?}");
    }

    #[test]
    fn spd_solve_solves() {
        let a = Mat::from_fn(2, 2, |i, j| [[2.0, 0.5], [0.5, 1.0]][i][j]);
        let x = spd_solve(&a, &[1.0, 1.0]).unwrap();
        assert!((2.0 * x[0] + 0.5 * x[1] - 1.0).abs() < 1e-12);
    }
}
