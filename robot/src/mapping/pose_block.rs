//! Matrices and vectors over a pose's unknowns, `[x, y, z (m), rotation vector (rad)]`,
//! restricted to those a [`Dof`] estimates: the registration's information, the mapper's
//! prior and their inverses all live here, so that one rule says what "planar" leaves out.

use nalgebra::{DMatrix, Matrix6, SymmetricEigen, Vector6};

use super::Dof;

/// The block of `m` over the unknowns `dof` estimates.
pub fn block(m: &Matrix6<f64>, dof: Dof) -> DMatrix<f64> {
    let unknowns = dof.unknowns();
    DMatrix::from_fn(unknowns.len(), unknowns.len(), |a, b| {
        m[(unknowns[a], unknowns[b])]
    })
}

/// `block` (over the unknowns of `dof`) back in a 6 x 6 matrix, zero elsewhere.
fn embed(block: &DMatrix<f64>, dof: Dof) -> Matrix6<f64> {
    let unknowns = dof.unknowns();
    let mut out = Matrix6::zeros();
    for (a, &i) in unknowns.iter().enumerate() {
        for (b, &j) in unknowns.iter().enumerate() {
            out[(i, j)] = block[(a, b)];
        }
    }
    out
}

/// The inverse of `m` over the unknowns of `dof` (zero elsewhere), or `None` if that block
/// is singular or the inverse not finite.
pub fn inverse(m: &Matrix6<f64>, dof: Dof) -> Option<Matrix6<f64>> {
    let out = embed(&block(m, dof).try_inverse()?, dof);
    out.iter().all(|c| c.is_finite()).then_some(out)
}

/// The pseudo-inverse of symmetric `m` over the unknowns of `dof`: directions whose
/// eigenvalue is not above `relative_floor` times the largest get none. `None` for a
/// non-finite `m` or a failed decomposition.
pub fn pseudo_inverse(m: &Matrix6<f64>, dof: Dof, relative_floor: f64) -> Option<Matrix6<f64>> {
    let block = block(m, dof);
    if !block.iter().all(|c| c.is_finite()) {
        return None;
    }
    let eigen = SymmetricEigen::try_new(block, f64::EPSILON, 1000)?;
    let largest = eigen.eigenvalues.max();
    let size = eigen.eigenvalues.len();
    let mut out = DMatrix::zeros(size, size);
    for (k, &value) in eigen.eigenvalues.iter().enumerate() {
        if value.is_nan() || value <= largest * relative_floor {
            continue;
        }
        let v = eigen.eigenvectors.column(k);
        out += v * v.transpose() / value;
    }
    Some(embed(&out, dof))
}

/// Weakest over strongest eigenvalue of symmetric `m` over the unknowns of `dof`, in
/// [0, 1] (0 when the largest is not positive); `None` for a non-finite `m` or a failed
/// decomposition.
pub fn eigenvalue_ratio(m: &Matrix6<f64>, dof: Dof) -> Option<f64> {
    let block = block(m, dof);
    if !block.iter().all(|c| c.is_finite()) {
        return None;
    }
    let eigen = SymmetricEigen::try_new(block, f64::EPSILON, 1000)?;
    let (largest, smallest) = (eigen.eigenvalues.max(), eigen.eigenvalues.min());
    Some(if largest > 0.0 {
        (smallest / largest).max(0.0)
    } else {
        0.0
    })
}

/// `v' m v`: for an information matrix, the inverse variance along unit `v`, other
/// directions held.
pub fn quadratic_form(m: &Matrix6<f64>, v: &Vector6<f64>) -> f64 {
    v.dot(&(m * v))
}

/// `v` with the unknowns `dof` does not estimate set to zero.
pub fn mask(mut v: Vector6<f64>, dof: Dof) -> Vector6<f64> {
    for i in dof.fixed() {
        v[*i] = 0.0;
    }
    v
}

/// `m` with the rows and columns `dof` does not estimate set to zero.
pub fn mask_matrix(mut m: Matrix6<f64>, dof: Dof) -> Matrix6<f64> {
    for &i in dof.fixed() {
        m.row_mut(i).fill(0.0);
        m.column_mut(i).fill(0.0);
    }
    m
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn planar_blocks_leave_out_z_roll_and_pitch_and_invert_what_is_left() {
        let m = Matrix6::from_diagonal(&Vector6::new(4.0, 16.0, 7.0, 7.0, 7.0, 100.0));
        let inverted = inverse(&m, Dof::Planar).unwrap_or_else(|| panic!("singular"));
        assert_eq!(
            inverted.diagonal(),
            Vector6::new(0.25, 0.0625, 0.0, 0.0, 0.0, 0.01)
        );
        // A direction without information gets none in the pseudo-inverse.
        let degenerate = Matrix6::from_diagonal(&Vector6::new(4.0, 0.0, 0.0, 0.0, 0.0, 1.0));
        let pseudo = pseudo_inverse(&degenerate, Dof::Planar, 1e-9)
            .unwrap_or_else(|| panic!("no decomposition"));
        let diagonal = pseudo.diagonal();
        assert!((diagonal - Vector6::new(0.25, 0.0, 0.0, 0.0, 0.0, 1.0)).norm() < 1e-12);
        assert_eq!(eigenvalue_ratio(&degenerate, Dof::Planar), Some(0.0));
        assert_eq!(eigenvalue_ratio(&m, Dof::Planar), Some(0.04));
        assert!(inverse(&degenerate, Dof::Planar).is_none());
    }
}
