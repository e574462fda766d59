//! Coulomb friction of every foot in contact, solved together.
//!
//! Over one step, each foot in contact gets a friction impulse `l_i` in the
//! ground's tangent plane (N s). Its slip velocity at the step's end is
//! affine in all the feet's impulses, `w = w0 + W l` (the feet are coupled
//! through the body), and so is its normal force, `N = N0 + G l` (a radial
//! push on a splayed leg also loads the ground). Coulomb's law with the
//! maximum-dissipation rule asks, for each foot, either
//!
//! - stick: `w_i = 0` and `|l_i| <= mu h N_i`, or
//! - slide: `l_i = -mu h N_i w_i / |w_i|`,
//!
//! a circular cone: the resultant never passes mu N, in any direction.
//! The equations are solved for all feet at once by Newton's method with an
//! active set (which feet stick), from the last step's answer. Every foot is
//! treated by the same arithmetic in one linear solve: no foot is visited
//! before another, so mirror-image feet get mirror-image forces.
//!
//! A tiny compliance `eps` (slip per impulse: a millionth of the feet's own,
//! so a held foot creeps at nanometres per second) keeps the stick equations
//! solvable when the feet hold the body in more ways than it can move (four
//! feet on a rigid body: a pair of friction forces pulling two feet apart
//! moves nothing). The impulses are then the smallest that hold. With a
//! thousand times less, the solve turned rounding in the slip into large
//! self-cancelling friction pairs that sat on the cone.

use super::linalg::lu_solve;

/// Whether a foot sticks or slides.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Slip {
    #[default]
    Stick,
    Slide,
}

/// One step's friction problem for `m` feet in contact (2m unknowns).
pub struct FrictionProblem<'a> {
    /// Slip velocity per unit impulse, 2m x 2m row-major (m/s per N s).
    pub w: &'a [f64],
    /// Slip velocity with no friction (m/s), 2m.
    pub w0: &'a [f64],
    /// Normal force with no friction (N), m.
    pub normal0: &'a [f64],
    /// Normal force per unit friction impulse (N per N s), m x 2m.
    pub g: &'a [f64],
    /// mu h: impulse per newton of normal force at the limit (s).
    pub mu_h: f64,
}

/// Newton iterations before a step gives up (it has not, on any landing
/// tested: they converge in 2 to 6).
const MAX_ITERATIONS: usize = 60;

/// Workspace for the Newton iterations, kept between steps.
#[derive(Debug, Default, Clone)]
pub struct FrictionSolver {
    jacobian: Vec<f64>,
    residual: Vec<f64>,
    slip: Vec<f64>,
    normal: Vec<f64>,
    /// Steps that ended unconverged (projected onto the cone).
    pub unconverged_steps: usize,
}

impl FrictionSolver {
    /// Solve `p` for the impulses `l` (2m, warm start on entry) and the
    /// feet's `modes` (m, warm start on entry).
    pub fn solve(&mut self, p: &FrictionProblem, l: &mut [f64], modes: &mut [Slip]) {
        let m = modes.len();
        let n = 2 * m;
        if m == 0 {
            return;
        }
        let scale = (0..n).map(|j| p.w[j * n + j]).fold(0.0, f64::max);
        let eps = 1e-6 * scale;
        self.jacobian.resize(n * n, 0.0);
        self.residual.resize(n, 0.0);
        self.slip.resize(n, 0.0);
        self.normal.resize(m, 0.0);
        let w_scale = p.w0.iter().fold(1e-3, |a: f64, b| a.max(b.abs()));
        for _ in 0..MAX_ITERATIONS {
            self.evaluate(p, l);
            let mut changed = false;
            for (i, mode) in modes.iter_mut().enumerate() {
                let (lx, ly) = (l[2 * i], l[2 * i + 1]);
                let (wx, wy) = (self.slip[2 * i], self.slip[2 * i + 1]);
                let cap = p.mu_h * self.normal[i];
                let next = match *mode {
                    Slip::Stick if lx.hypot(ly) > cap * (1.0 + 1e-12) => Slip::Slide,
                    Slip::Slide if wx.hypot(wy) < 1e-14 * w_scale || wx * lx + wy * ly > 0.0 => {
                        Slip::Stick
                    }
                    same => same,
                };
                changed |= next != *mode;
                *mode = next;
            }
            let converged = self.linearise(p, l, modes, eps, w_scale);
            if converged && !changed {
                return;
            }
            for r in self.residual.iter_mut() {
                *r = -*r;
            }
            if !lu_solve(&mut self.jacobian, &mut self.residual, n) {
                break;
            }
            for (x, d) in l.iter_mut().zip(&self.residual) {
                *x += d;
            }
        }
        // Not converged: keep the impulses inside their cones.
        self.unconverged_steps += 1;
        self.evaluate(p, l);
        for i in 0..m {
            let cap = p.mu_h * self.normal[i];
            let norm = l[2 * i].hypot(l[2 * i + 1]);
            if norm > cap {
                let f = cap / norm;
                l[2 * i] *= f;
                l[2 * i + 1] *= f;
            }
        }
    }

    /// Slip velocities and normal forces at the impulses `l`.
    fn evaluate(&mut self, p: &FrictionProblem, l: &[f64]) {
        let n = l.len();
        for (j, w) in self.slip.iter_mut().enumerate() {
            *w = p.w0[j] + dot(&p.w[j * n..(j + 1) * n], l);
        }
        for (i, f) in self.normal.iter_mut().enumerate() {
            *f = (p.normal0[i] + dot(&p.g[i * n..(i + 1) * n], l)).max(0.0);
        }
    }

    /// The residual and its Jacobian at `l` under `modes`; whether the
    /// residual is within tolerance.
    fn linearise(
        &mut self,
        p: &FrictionProblem,
        l: &[f64],
        modes: &[Slip],
        eps: f64,
        w_scale: f64,
    ) -> bool {
        let n = l.len();
        let mut converged = true;
        self.jacobian.iter_mut().for_each(|x| *x = 0.0);
        for (i, mode) in modes.iter().enumerate() {
            let rows = [2 * i, 2 * i + 1];
            match mode {
                Slip::Stick => {
                    for r in rows {
                        self.residual[r] = self.slip[r] + eps * l[r];
                        self.jacobian[r * n..(r + 1) * n].copy_from_slice(&p.w[r * n..(r + 1) * n]);
                        self.jacobian[r * n + r] += eps;
                    }
                    let res = self.residual[rows[0]].hypot(self.residual[rows[1]]);
                    converged &= res <= 1e-13 * w_scale;
                }
                Slip::Slide => {
                    let (wx, wy) = (self.slip[rows[0]], self.slip[rows[1]]);
                    let speed = wx.hypot(wy);
                    let dir = [wx / speed, wy / speed];
                    let cap = p.mu_h * self.normal[i];
                    let loaded = p.normal0[i] + dot(&p.g[i * n..(i + 1) * n], l) > 0.0;
                    for (a, r) in rows.into_iter().enumerate() {
                        self.residual[r] = l[r] + cap * dir[a];
                        let row = &mut self.jacobian[r * n..(r + 1) * n];
                        row[r] += 1.0;
                        if loaded {
                            for (x, g) in row.iter_mut().zip(&p.g[i * n..(i + 1) * n]) {
                                *x += p.mu_h * dir[a] * g;
                            }
                        }
                        // d(w/|w|)/dw = (I - d d^T) / |w|, through dw/dl = W.
                        for (b, rb) in rows.into_iter().enumerate() {
                            let proj = (if a == b { 1.0 } else { 0.0 }) - dir[a] * dir[b];
                            let f = cap * proj / speed;
                            if f != 0.0 {
                                for (x, w) in row.iter_mut().zip(&p.w[rb * n..(rb + 1) * n]) {
                                    *x += f * w;
                                }
                            }
                        }
                    }
                    let res = self.residual[rows[0]].hypot(self.residual[rows[1]]);
                    converged &= res <= 1e-12 * cap.max(f64::MIN_POSITIVE);
                }
            }
        }
        converged
    }
}

#[inline]
fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn one_foot(w0: [f64; 2], normal: f64) -> ([f64; 2], Slip) {
        // A foot of 100 kg on its own: slip = w0 + l / 100.
        let w = [0.01, 0.0, 0.0, 0.01];
        let g = [0.0, 0.0];
        let p = FrictionProblem {
            w: &w,
            w0: &w0,
            normal0: &[normal],
            g: &g,
            mu_h: 0.5 * 1e-3,
        };
        let mut l = [0.0; 2];
        let mut modes = [Slip::Stick];
        let mut solver = FrictionSolver::default();
        solver.solve(&p, &mut l, &mut modes);
        assert_eq!(solver.unconverged_steps, 0);
        (l, modes[0])
    }

    /// Below the limit the foot is held: the impulse stops it exactly.
    #[test]
    fn a_slow_foot_sticks() {
        // Stopping 100 kg at 0.001 m/s takes 0.1 N s; the limit is 0.5 N s.
        let (l, mode) = one_foot([0.001, 0.0], 1000.0);
        assert_eq!(mode, Slip::Stick);
        assert!((l[0] + 0.1).abs() < 1e-9 && l[1].abs() < 1e-12, "{l:?}");
    }

    /// Above it, the foot slides with the impulse on the circle, against
    /// the slip, in any direction (not a square: at 45 degrees the
    /// resultant is mu h N, not sqrt(2) times it).
    #[test]
    fn a_fast_foot_slides_on_the_circle() {
        for angle in [0.0f64, 0.3, std::f64::consts::FRAC_PI_4, 2.0] {
            let (l, mode) = one_foot([angle.cos(), angle.sin()], 1000.0);
            assert_eq!(mode, Slip::Slide);
            let norm = l[0].hypot(l[1]);
            assert!((norm - 0.5).abs() < 1e-12, "{angle}: {norm}");
            assert!((l[0] / norm + angle.cos()).abs() < 1e-9);
        }
    }
}
