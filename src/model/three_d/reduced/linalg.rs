//! The small linear algebra of one 3D step, allocation-free after the first
//! step.
//!
//! The landing's generalised velocity is the body's (v, w: six numbers)
//! followed by one stroke rate per leg. Every force the step treats
//! implicitly (strut, end stops, ground normal, friction) couples a leg only
//! with the body and with itself, so the step's matrix is *block-arrow*: a
//! dense 6x6 body block, a 6-vector per leg coupling it to the body, and one
//! number per leg on the diagonal. [`ArrowSystem`] eliminates the legs (a
//! Schur complement onto the body), factors the 6x6 by Cholesky and
//! back-substitutes: O(legs) per solve, and every leg is treated by the same
//! arithmetic, in no order that favours one over another.

// Index loops here read as the formulas they compute (L[i][k] z[k]).
#![allow(clippy::needless_range_loop)]

use nalgebra::{Cholesky, Matrix6, U6, Vector6};

/// A row of a Jacobian: the coefficients of the body's six velocities and
/// of one leg's stroke rate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Row {
    pub body: [f64; 6],
    pub leg: usize,
    pub stroke: f64,
}

impl Row {
    /// This row times the generalised velocity `u`.
    #[inline]
    pub fn dot(&self, u: &[f64]) -> f64 {
        let mut sum = self.stroke * u[6 + self.leg];
        for (a, b) in self.body.iter().zip(u) {
            sum += a * b;
        }
        sum
    }
}

/// A symmetric positive-definite block-arrow matrix and a right-hand side.
#[derive(Debug, Clone)]
pub struct ArrowSystem {
    body: [[f64; 6]; 6],
    coupling: Vec<[f64; 6]>,
    diagonal: Vec<f64>,
    /// nalgebra's fixed-size Cholesky of the body's Schur complement.
    factor: Cholesky<f64, U6>,
}

impl ArrowSystem {
    pub fn new(legs: usize) -> Self {
        ArrowSystem {
            body: [[0.0; 6]; 6],
            coupling: vec![[0.0; 6]; legs],
            diagonal: vec![0.0; legs],
            factor: Cholesky::new_unchecked(Matrix6::identity()),
        }
    }

    pub fn clear(&mut self) {
        self.body = [[0.0; 6]; 6];
        self.coupling.iter_mut().for_each(|c| *c = [0.0; 6]);
        self.diagonal.iter_mut().for_each(|d| *d = 0.0);
    }

    /// Add `a` to the body block.
    pub fn add_body(&mut self, a: &[[f64; 6]; 6]) {
        for (row, add) in self.body.iter_mut().zip(a) {
            for (x, y) in row.iter_mut().zip(add) {
                *x += y;
            }
        }
    }

    /// Add leg `i`'s coupling to the body.
    pub fn add_coupling(&mut self, i: usize, c: &[f64; 6]) {
        for (x, y) in self.coupling[i].iter_mut().zip(c) {
            *x += y;
        }
    }

    /// Add `alpha` to leg `i`'s diagonal entry.
    pub fn add_stroke(&mut self, i: usize, alpha: f64) {
        self.diagonal[i] += alpha;
    }

    /// Add `alpha r r^T`.
    pub fn add_outer(&mut self, r: &Row, alpha: f64) {
        for (j, row) in self.body.iter_mut().enumerate() {
            let s = alpha * r.body[j];
            for (x, b) in row.iter_mut().zip(&r.body) {
                *x += s * b;
            }
        }
        let s = alpha * r.stroke;
        for (c, b) in self.coupling[r.leg].iter_mut().zip(&r.body) {
            *c += s * b;
        }
        self.diagonal[r.leg] += s * r.stroke;
    }

    /// Factor the matrix: eliminate the legs onto the body and Cholesky the
    /// 6x6 that is left.
    pub fn factor(&mut self) {
        let mut s = self.body;
        for (c, d) in self.coupling.iter().zip(&self.diagonal) {
            for j in 0..6 {
                let cj = c[j] / d;
                for k in 0..=j {
                    s[j][k] -= cj * c[k];
                }
            }
        }
        let schur = Matrix6::from_fn(|i, j| if j <= i { s[i][j] } else { s[j][i] });
        self.factor = Cholesky::new(schur).expect("the step's matrix is positive definite");
    }

    /// Solve the factored system in place: `x` holds the right-hand side on
    /// entry and the solution on return.
    pub fn solve(&self, x: &mut [f64]) {
        let (body, strokes) = x.split_at_mut(6);
        // Body right-hand side less the legs' share.
        for ((c, d), r) in self.coupling.iter().zip(&self.diagonal).zip(strokes.iter()) {
            let f = r / d;
            for (b, cj) in body.iter_mut().zip(c) {
                *b -= cj * f;
            }
        }
        let mut v = Vector6::from_column_slice(body);
        self.factor.solve_mut(&mut v);
        body.copy_from_slice(v.as_slice());
        for ((c, d), r) in self.coupling.iter().zip(&self.diagonal).zip(strokes) {
            let mut dot = 0.0;
            for (cj, b) in c.iter().zip(body.iter()) {
                dot += cj * b;
            }
            *r = (*r - dot) / d;
        }
    }

    /// The row `r` projected for products through the inverse: its body
    /// part with its own leg eliminated, through the Cholesky factor,
    /// z = L^-1 (b - c_leg t / d_leg).
    pub fn project(&self, r: &Row) -> Projected {
        let c = &self.coupling[r.leg];
        let d = self.diagonal[r.leg];
        let f = r.stroke / d;
        let mut z = Vector6::from_fn(|i, _| r.body[i] - c[i] * f);
        self.factor.l_dirty().solve_lower_triangular_mut(&mut z);
        let z: [f64; 6] = z.into();
        Projected {
            z,
            leg: r.leg,
            stroke_over_root_d: r.stroke / d.sqrt(),
        }
    }

    /// Add `alpha r` to a right-hand side.
    pub fn add_row_to(rhs: &mut [f64], r: &Row, alpha: f64) {
        for (x, b) in rhs.iter_mut().zip(&r.body) {
            *x += alpha * b;
        }
        rhs[6 + r.leg] += alpha * r.stroke;
    }
}

/// A row ready for products r A^-1 r' (see [`ArrowSystem::project`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Projected {
    z: [f64; 6],
    leg: usize,
    stroke_over_root_d: f64,
}

impl Projected {
    /// r A^-1 r': through the body, z . z', and through a shared leg,
    /// t t' / d.
    #[inline]
    pub fn through_inverse(&self, other: &Projected) -> f64 {
        let mut sum = 0.0;
        for (a, b) in self.z.iter().zip(&other.z) {
            sum += a * b;
        }
        if self.leg == other.leg {
            sum += self.stroke_over_root_d * other.stroke_over_root_d;
        }
        sum
    }
}

/// Solve the dense symmetric positive-definite n x n system `a x = b` in
/// place by Cholesky (`a` row-major, destroyed; `b` becomes x). Returns
/// false when the matrix is not positive definite.
pub fn cholesky_solve(a: &mut [f64], b: &mut [f64], n: usize) -> bool {
    for j in 0..n {
        let mut d = a[j * n + j];
        for k in 0..j {
            d -= a[j * n + k] * a[j * n + k];
        }
        if d <= 0.0 || !d.is_finite() {
            return false;
        }
        let d = d.sqrt();
        a[j * n + j] = d;
        for i in j + 1..n {
            let mut sum = a[i * n + j];
            for k in 0..j {
                sum -= a[i * n + k] * a[j * n + k];
            }
            a[i * n + j] = sum / d;
        }
    }
    for i in 0..n {
        let mut sum = b[i];
        for k in 0..i {
            sum -= a[i * n + k] * b[k];
        }
        b[i] = sum / a[i * n + i];
    }
    for i in (0..n).rev() {
        let mut sum = b[i];
        for k in i + 1..n {
            sum -= a[k * n + i] * b[k];
        }
        b[i] = sum / a[i * n + i];
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The arrow solve against a dense solve of the same matrix, and the
    /// projected products r A^-1 r' against the solve.
    #[test]
    fn arrow_solve_matches_dense() {
        let legs = 3;
        let n = 6 + legs;
        let mut sys = ArrowSystem::new(legs);
        let mut dense = vec![0.0; n * n];
        let mut body = [[0.0; 6]; 6];
        for (i, row) in body.iter_mut().enumerate() {
            row[i] = 10.0 + i as f64;
        }
        sys.add_body(&body);
        for i in 0..6 {
            dense[i * n + i] += body[i][i];
        }
        for leg in 0..legs {
            sys.add_stroke(leg, 2.0 + leg as f64);
            dense[(6 + leg) * n + 6 + leg] += 2.0 + leg as f64;
            let r = Row {
                body: [0.3, -0.2, 0.5, 0.1 * leg as f64, 0.7, -0.4],
                leg,
                stroke: -0.8,
            };
            sys.add_outer(&r, 3.0);
            let mut full = vec![0.0; n];
            full[..6].copy_from_slice(&r.body);
            full[6 + leg] = r.stroke;
            for i in 0..n {
                for j in 0..n {
                    dense[i * n + j] += 3.0 * full[i] * full[j];
                }
            }
        }
        sys.factor();
        let rhs: Vec<f64> = (0..n).map(|i| (i as f64 * 0.37).sin()).collect();
        let mut x = rhs.clone();
        sys.solve(&mut x);
        let y = nalgebra::DMatrix::from_row_slice(n, n, &dense)
            .lu()
            .solve(&nalgebra::DVector::from_vec(rhs))
            .expect("the dense matrix is invertible");
        for (a, b) in x.iter().zip(&y) {
            assert!((a - b).abs() < 1e-12, "{a} vs {b}");
        }
        let rows = [0, 1, 2].map(|leg| Row {
            body: [0.1, 0.2 * leg as f64, -0.3, 0.4, 0.0, 0.5],
            leg,
            stroke: 0.7 + leg as f64,
        });
        for a in &rows {
            for b in &rows {
                let mut y = vec![0.0; n];
                ArrowSystem::add_row_to(&mut y, b, 1.0);
                sys.solve(&mut y);
                let want = a.dot(&y);
                let got = sys.project(a).through_inverse(&sys.project(b));
                assert!(
                    (got - want).abs() < 1e-12 * want.abs().max(1.0),
                    "{got} vs {want}"
                );
            }
        }
    }
}
