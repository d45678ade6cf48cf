//! Constant matrices of the runtime in compressed-row form: a product visits the non-zeros
//! only (a system file's A, B, E, C are mostly zeros), in a fixed order, so every run of the
//! same system gives the same bits.

use nalgebra::DMatrix;

#[derive(Debug, Clone, PartialEq)]
pub struct Sparse {
    rows: usize,
    cols: usize,
    start: Vec<u32>,
    col: Vec<u32>,
    val: Vec<f64>,
}

impl Sparse {
    pub fn from_dense(m: &DMatrix<f64>) -> Self {
        let mut start = Vec::with_capacity(m.nrows() + 1);
        let mut col = Vec::new();
        let mut val = Vec::new();
        start.push(0);
        for i in 0..m.nrows() {
            for j in 0..m.ncols() {
                if m[(i, j)] != 0.0 {
                    col.push(j as u32);
                    val.push(m[(i, j)]);
                }
            }
            start.push(col.len() as u32);
        }
        Self {
            rows: m.nrows(),
            cols: m.ncols(),
            start,
            col,
            val,
        }
    }

    pub fn rows(&self) -> usize {
        self.rows
    }

    pub fn cols(&self) -> usize {
        self.cols
    }

    /// Row i's product with x.
    #[inline]
    pub fn row_dot(&self, i: usize, x: &[f64]) -> f64 {
        let (a, b) = (self.start[i] as usize, self.start[i + 1] as usize);
        let mut s = 0.0;
        for k in a..b {
            s += self.val[k] * x[self.col[k] as usize];
        }
        s
    }

    /// y ← y + M x.
    #[inline]
    pub fn mul_add(&self, x: &[f64], y: &mut [f64]) {
        for (i, yi) in y[..self.rows].iter_mut().enumerate() {
            *yi += self.row_dot(i, x);
        }
    }

    /// y ← M x.
    #[inline]
    pub fn mul(&self, x: &[f64], y: &mut [f64]) {
        for (i, yi) in y[..self.rows].iter_mut().enumerate() {
            *yi = self.row_dot(i, x);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn products_equal_the_dense_ones() {
        let m = DMatrix::from_row_slice(
            3,
            4,
            &[0.0, 1.5, 0.0, -2.0, 0.0, 0.0, 0.0, 0.0, 3.0, 0.0, 4.0, 0.5],
        );
        let s = Sparse::from_dense(&m);
        let x = [1.0, -2.0, 0.25, 3.0];
        let mut y = [0.0; 3];
        s.mul(&x, &mut y);
        let dense = &m * nalgebra::DVector::from_column_slice(&x);
        assert_eq!(y.as_slice(), dense.as_slice());
        s.mul_add(&x, &mut y);
        assert_eq!(y[2], 2.0 * dense[2]);
    }
}
