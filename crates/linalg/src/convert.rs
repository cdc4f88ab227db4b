//! Conversions between glam's 3-D types, row-major arrays (robot files, JSON output) and faer.

use crate::{DAffine3, DMat3, DMat4, DVec3, MatMut, MatRef};

/// Builds a 3×3 matrix from its rows (`rows[r][c]` is row r, column c).
#[must_use]
pub fn mat3_from_rows(rows: &[[f64; 3]; 3]) -> DMat3 {
    DMat3::from_cols_array_2d(rows).transpose()
}

/// The rows of a 3×3 matrix (`out[r][c]`).
#[must_use]
pub fn mat3_to_rows(m: &DMat3) -> [[f64; 3]; 3] {
    m.transpose().to_cols_array_2d()
}

/// The 4×4 homogeneous matrix of a rigid transform, as rows (`out[r][c]`, last row 0 0 0 1).
#[must_use]
pub fn affine_to_rows(t: &DAffine3) -> [[f64; 4]; 4] {
    affine_to_mat4(t).transpose().to_cols_array_2d()
}

/// A dense matrix into `out` row by row (`out[r * ncols + c] = m[(r, c)]`; numpy's C order),
/// `out` holding exactly its `nrows · ncols` values.
pub fn mat_to_rows(m: MatRef<'_>, out: &mut [f64]) {
    debug_assert_eq!(out.len(), m.nrows() * m.ncols());
    let cols = m.ncols();
    for (r, row) in out.chunks_exact_mut(cols.max(1)).enumerate() {
        for (c, x) in row.iter_mut().enumerate() {
            *x = m[(r, c)];
        }
    }
}

/// The 4×4 homogeneous glam matrix of a rigid transform.
#[must_use]
pub fn affine_to_mat4(t: &DAffine3) -> DMat4 {
    DMat4::from(*t)
}

/// A transform from the rows of a 4×4 homogeneous matrix. The last row is not inspected:
/// validating it is the caller's job (dh-model does it for robot files).
#[must_use]
pub fn rows_to_affine(rows: &[[f64; 4]; 4]) -> DAffine3 {
    let r = mat3_from_rows(&[
        [rows[0][0], rows[0][1], rows[0][2]],
        [rows[1][0], rows[1][1], rows[1][2]],
        [rows[2][0], rows[2][1], rows[2][2]],
    ]);
    DAffine3::from_mat3_translation(r, DVec3::new(rows[0][3], rows[1][3], rows[2][3]))
}

/// Writes the 3×3 matrix `m` into the block of `dst` whose top-left entry is `(row, col)`.
///
/// # Panics
/// If the block does not fit in `dst` (a programming error, not user input).
pub fn write_mat3(dst: &mut MatMut<'_>, row: usize, col: usize, m: &DMat3) {
    for c in 0..3 {
        let v = m.col(c);
        dst[(row, col + c)] = v.x;
        dst[(row + 1, col + c)] = v.y;
        dst[(row + 2, col + c)] = v.z;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rows_round_trip() {
        let rows = [[1.0, 2.0, 3.0], [4.0, 5.0, 6.0], [7.0, 8.0, 9.0]];
        let m = mat3_from_rows(&rows);
        assert_eq!(m.x_axis, DVec3::new(1.0, 4.0, 7.0));
        assert_eq!(mat3_to_rows(&m), rows);
        let t = DAffine3::from_mat3_translation(m, DVec3::new(10.0, 11.0, 12.0));
        let r4 = affine_to_rows(&t);
        assert_eq!(r4[0], [1.0, 2.0, 3.0, 10.0]);
        assert_eq!(r4[3], [0.0, 0.0, 0.0, 1.0]);
        assert_eq!(rows_to_affine(&r4), t);
    }

    #[test]
    fn write_block() {
        let mut a = crate::Mat::zeros(4, 5);
        write_mat3(&mut a.as_mut(), 1, 2, &mat3_from_rows(&[[1.0, 2.0, 3.0], [4.0, 5.0, 6.0], [7.0, 8.0, 9.0]]));
        assert_eq!(a[(1, 2)], 1.0);
        assert_eq!(a[(1, 4)], 3.0);
        assert_eq!(a[(3, 2)], 7.0);
        assert_eq!(a[(0, 0)], 0.0);
    }

    #[test]
    fn a_matrix_to_rows_in_c_order() {
        // 2 × 3, not square: row r of the output is row r of the matrix
        let m = crate::Mat::from_fn(2, 3, |r, c| (10 * r + c) as f64);
        let mut out = [0.0; 6];
        mat_to_rows(m.as_ref(), &mut out);
        assert_eq!(out, [0.0, 1.0, 2.0, 10.0, 11.0, 12.0]);
    }
}
