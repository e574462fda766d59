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
//!
//! At fixed normal forces this is the strictly convex quadratic programme
//!
//! ```text
//! min  1/2 l^T (W + eps I) l + w0^T l   subject to  |l_i| <= mu h N_i,
//! ```
//!
//! whose gradient is the slip (plus eps l): a foot inside its disc sticks,
//! a foot on its circle slides against its slip. It is solved by projected
//! Newton steps (feet inside their disc move freely, feet held on their
//! circle by an outward slip move only along it) with an Armijo line search
//! on the programme's own objective along the projection onto the discs,
//! which converges from any start and needs no smoothing: stick and slide
//! are exact. The normal forces' dependence on friction is an outer fixed
//! point (a few passes, each warm). Every foot is treated by the same
//! arithmetic in one linear solve and one line search: no foot is visited
//! before another, so mirror-image feet get mirror-image forces.
//!
//! A tiny compliance `eps` (slip per impulse: a millionth of the feet's own)
//! keeps W invertible when the feet hold the body in more ways than it can
//! move (four feet on a rigid body: a pair of friction forces pulling two
//! feet apart moves nothing). The impulses are then the smallest that hold;
//! a held foot creeps at eps |l|, micrometres per second at most.
//!
//! The fast path, taken first: semismooth Newton on Alart and Curnier's
//! fixed point l = P(l - r w(l)), normal forces included, from the last
//! step's answer: exact, 1 to 3 iterations. Where it has not converged in 8,
//! the projected Newton above solves the step. (Tried before it: Newton on
//! the slide equations l = -mu h N w / |w| with an active set, which took a
//! sliding direction from a vanishing slip, overshot the cones threefold and
//! cycled on 5 to 15% of the steps of the nearly level dispersed landings;
//! and a smoothed |w| in the slip velocities, robust but hundreds of
//! iterations per step.)

// Index loops here read as the formulas they compute.
#![allow(clippy::needless_range_loop)]

use nalgebra::allocator::Allocator;
use nalgebra::{
    DefaultAllocator, Dim, DimMin, Dyn, OMatrix, OVector, U1, U2, U3, U4, U5, U6, U8, U10, U12,
};

use super::linalg::cholesky_solve;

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

/// The slip a solved step leaves, against the step's largest free slip: a
/// held foot to a nanometre per second, a sliding one's direction to a
/// nanoradian. Much less is below what q's rounding can see.
const SLIP_TOLERANCE: f64 = 1e-9;

/// The fast path's Newton iterations before the fallback takes over.
const MAX_SEMISMOOTH: usize = 8;

/// Projected Newton iterations per pass, and passes over the normal forces.
const MAX_NEWTON: usize = 50;
const MAX_PASSES: usize = 20;

/// How a foot's impulse may move in a Newton step.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Freedom {
    /// Inside its disc (sticking), or on it but free to move in: both ways.
    Free,
    /// Held on its circle by an outward slip (sliding): along it only.
    OnCircle,
}

/// Workspace for the solve, kept between steps.
#[derive(Debug, Default, Clone)]
pub struct FrictionSolver {
    caps: Vec<f64>,
    gradient: Vec<f64>,
    freedom: Vec<Freedom>,
    /// The reduced Newton system and its unknowns' map to the impulses.
    reduced: Vec<f64>,
    step: Vec<f64>,
    basis: Vec<[f64; 2]>,
    owner: Vec<usize>,
    direction: Vec<f64>,
    trial: Vec<f64>,
    start: Vec<f64>,
    /// Steps that ended unconverged (none, on every landing the tests
    /// run): their impulses are still kept inside the cones.
    pub unconverged_steps: usize,
}

impl FrictionProblem<'_> {
    /// The compliance that keeps W invertible: a millionth of the largest
    /// slip per impulse.
    fn eps(&self) -> f64 {
        let n = self.w0.len();
        1e-6 * (0..n).map(|j| self.w[j * n + j]).fold(0.0, f64::max)
    }

    /// Row `j` of the slip at the impulses `l`, with the compliance:
    /// w0 + (W + eps I) l, the gradient of q.
    #[inline]
    fn slip(&self, j: usize, l: &[f64], eps: f64) -> f64 {
        let n = l.len();
        self.w0[j] + dot(&self.w[j * n..(j + 1) * n], l) + eps * l[j]
    }

    /// Foot `i`'s friction limit mu h N(l) at the impulses `l` (N s).
    #[inline]
    fn cap(&self, i: usize, l: &[f64]) -> f64 {
        let n = l.len();
        self.mu_h * (self.normal0[i] + dot(&self.g[i * n..(i + 1) * n], l)).max(0.0)
    }

    /// The step's slip scale, for tolerances (m/s; at least 1 mm/s).
    fn slip_scale(&self) -> f64 {
        self.w0.iter().fold(1e-3, |a: f64, b| a.max(b.abs()))
    }
}

impl FrictionSolver {
    /// Solve `p` for the impulses `l` (2m; on entry, a warm start).
    pub fn solve(&mut self, p: &FrictionProblem, l: &mut [f64]) {
        let n = l.len();
        if n == 0 {
            return;
        }
        let eps = p.eps();
        self.start.clear();
        self.start.extend_from_slice(l);
        let m = n / 2;
        let fast = match m {
            1 => Semismooth::new(p, eps, U1, U2).solve(l),
            2 => Semismooth::new(p, eps, U2, U4).solve(l),
            3 => Semismooth::new(p, eps, U3, U6).solve(l),
            4 => Semismooth::new(p, eps, U4, U8).solve(l),
            5 => Semismooth::new(p, eps, U5, U10).solve(l),
            6 => Semismooth::new(p, eps, U6, U12).solve(l),
            _ => Semismooth::new(p, eps, Dyn(m), Dyn(n)).solve(l),
        };
        if fast {
            self.finish(p, l);
            return;
        }
        l.copy_from_slice(&self.start);
        self.projected_newton(p, eps, l);
    }

    /// The fallback: the quadratic programme by projected Newton, with the
    /// normal forces as an outer fixed point.
    fn projected_newton(&mut self, p: &FrictionProblem, eps: f64, l: &mut [f64]) {
        let m = l.len() / 2;
        self.caps.resize(m, 0.0);
        let mut converged = false;
        for pass in 0..MAX_PASSES {
            let mut moved: f64 = 0.0;
            for i in 0..m {
                let cap = p.cap(i, l);
                if pass > 0 {
                    moved = moved.max((cap - self.caps[i]).abs() / cap.max(f64::MIN_POSITIVE));
                }
                self.caps[i] = cap;
            }
            // Each pass contracts the caps' error by about mu h |g| (0.04 on
            // the booster): a part in a million is six passes from cold.
            if pass > 0 && moved < 1e-6 {
                converged = true;
                break;
            }
            project(l, &self.caps);
            if !self.minimise(p, eps, l) {
                break;
            }
        }
        if !converged {
            self.unconverged_steps += 1;
        }
        self.finish(p, l);
    }

    /// Each impulse within its own foot's final cone, exactly (the solves
    /// hold it to a part in 1e10, or the fallback's caps to 1e-6).
    fn finish(&mut self, p: &FrictionProblem, l: &mut [f64]) {
        self.caps.clear();
        self.caps.extend((0..l.len() / 2).map(|i| p.cap(i, l)));
        project(l, &self.caps);
    }

    /// q(l) = 1/2 l^T (W + eps I) l + w0^T l.
    fn objective(p: &FrictionProblem, eps: f64, l: &[f64]) -> f64 {
        let n = l.len();
        (0..n)
            .map(|j| l[j] * (0.5 * (dot(&p.w[j * n..(j + 1) * n], l) + eps * l[j]) + p.w0[j]))
            .sum()
    }

    /// Projected Newton on q at the current caps, from `l` (inside the
    /// discs); whether it converged.
    fn minimise(&mut self, p: &FrictionProblem, eps: f64, l: &mut [f64]) -> bool {
        let n = l.len();
        let m = n / 2;
        let w_scale = p.slip_scale();
        self.gradient.resize(n, 0.0);
        self.freedom.resize(m, Freedom::Free);
        for _ in 0..MAX_NEWTON {
            // The gradient: the slip at the step's end, plus eps l.
            for j in 0..n {
                self.gradient[j] = p.slip(j, l, eps);
            }
            // Which feet the slip holds on their circle, and the unknowns.
            self.basis.clear();
            self.owner.clear();
            let mut stationary = true;
            for i in 0..m {
                let (lx, ly) = (l[2 * i], l[2 * i + 1]);
                let (gx, gy) = (self.gradient[2 * i], self.gradient[2 * i + 1]);
                let norm = (lx * lx + ly * ly).sqrt();
                let cap = self.caps[i];
                let on_circle = cap > 0.0 && norm >= cap * (1.0 - 1e-12) && gx * lx + gy * ly < 0.0;
                if cap == 0.0 {
                    // No normal force: no friction, nothing to solve.
                    continue;
                }
                if on_circle {
                    self.freedom[i] = Freedom::OnCircle;
                    let t = [-ly / norm, lx / norm];
                    stationary &= (gx * t[0] + gy * t[1]).abs() <= SLIP_TOLERANCE * w_scale;
                    self.basis.push(t);
                    self.owner.push(i);
                } else {
                    self.freedom[i] = Freedom::Free;
                    stationary &= (gx * gx + gy * gy).sqrt() <= SLIP_TOLERANCE * w_scale;
                    self.basis.push([1.0, 0.0]);
                    self.owner.push(i);
                    self.basis.push([0.0, 1.0]);
                    self.owner.push(i);
                }
            }
            if stationary {
                return true;
            }
            // The reduced Hessian Z^T H Z: H = W + eps I, plus on a circle
            // the constraint's curvature, the outward slip over the cap.
            let k = self.basis.len();
            self.reduced.clear();
            self.reduced.resize(k * k, 0.0);
            self.step.clear();
            self.step.resize(k, 0.0);
            for a in 0..k {
                let (ia, za) = (self.owner[a], self.basis[a]);
                let ga = za[0] * self.gradient[2 * ia] + za[1] * self.gradient[2 * ia + 1];
                self.step[a] = -ga;
                for b in 0..k {
                    let (ib, zb) = (self.owner[b], self.basis[b]);
                    let mut h = 0.0;
                    for (r, zr) in za.iter().enumerate() {
                        for (c, zc) in zb.iter().enumerate() {
                            h += zr * zc * p.w[(2 * ia + r) * n + 2 * ib + c];
                        }
                    }
                    if ia == ib {
                        h += eps * (za[0] * zb[0] + za[1] * zb[1]);
                        if self.freedom[ia] == Freedom::OnCircle {
                            let (lx, ly) = (l[2 * ia], l[2 * ia + 1]);
                            let outward = -(self.gradient[2 * ia] * lx
                                + self.gradient[2 * ia + 1] * ly)
                                / (lx * lx + ly * ly).sqrt();
                            h += outward / self.caps[ia] * (za[0] * zb[0] + za[1] * zb[1]);
                        }
                    }
                    self.reduced[a * k + b] = h;
                }
            }
            if !cholesky_solve(&mut self.reduced, &mut self.step, k) {
                return false;
            }
            self.direction.clear();
            self.direction.resize(n, 0.0);
            for a in 0..k {
                let (i, z) = (self.owner[a], self.basis[a]);
                self.direction[2 * i] += self.step[a] * z[0];
                self.direction[2 * i + 1] += self.step[a] * z[1];
            }
            // Armijo along the projection arc, on q itself.
            let q0 = Self::objective(p, eps, l);
            let mut t = 1.0;
            self.trial.resize(n, 0.0);
            loop {
                for ((x, li), d) in self.trial.iter_mut().zip(l.iter()).zip(&self.direction) {
                    *x = li + t * d;
                }
                project(&mut self.trial, &self.caps);
                let decrease: f64 = self
                    .gradient
                    .iter()
                    .zip(self.trial.iter().zip(l.iter()))
                    .map(|(g, (x, li))| g * (x - li))
                    .sum();
                // Within q's rounding counts as no increase.
                let slack = 1e-14 * q0.abs();
                if Self::objective(p, eps, &self.trial) <= q0 + 1e-4 * decrease + slack || t < 1e-12
                {
                    break;
                }
                t *= 0.5;
            }
            l.copy_from_slice(&self.trial);
        }
        false
    }
}

/// The fast path: semismooth Newton on Alart and Curnier's fixed point
/// F(l) = l - P(l - r w(l)) = 0, P each foot's projection onto its disc
/// (radius mu h N(l)), r per foot the inverse of its own slip per impulse.
/// A foot sticks where sigma = l - r w is inside its disc and slides toward
/// -sigma otherwise: the mode never hangs on the direction of a vanishing
/// slip. From the last step's impulses, with a backtracking line search on
/// |F|. In nalgebra's matrices, sized at compile time for up to six feet in
/// contact (`M` feet, `N = 2M` unknowns) and at run time beyond: the fixed
/// sizes let every product unroll (a third of a landing's instructions
/// were this solve's loops over run-time lengths).
struct Semismooth<M: Dim, N: Dim>
where
    DefaultAllocator: Allocator<M> + Allocator<N> + Allocator<N, N> + Allocator<M, N>,
{
    /// W + eps I: the slip per impulse with the compliance.
    w: OMatrix<f64, N, N>,
    w0: OVector<f64, N>,
    g: OMatrix<f64, M, N>,
    normal0: OVector<f64, M>,
    mu_h: f64,
    /// Per foot, the inverse of its own mean slip per impulse.
    r: OVector<f64, M>,
    /// At the last `fixed_point`'s impulses: the slips, caps and F.
    slip: OVector<f64, N>,
    caps: OVector<f64, M>,
    residual: OVector<f64, N>,
}

impl<M: Dim, N: Dim + DimMin<N, Output = N>> Semismooth<M, N>
where
    DefaultAllocator: Allocator<M> + Allocator<N> + Allocator<N, N> + Allocator<M, N>,
{
    fn new(p: &FrictionProblem, eps: f64, m: M, n: N) -> Self {
        let size = n.value();
        let mut w = OMatrix::from_row_slice_generic(n, n, p.w);
        for j in 0..size {
            w[(j, j)] += eps;
        }
        let r = OVector::from_fn_generic(m, U1, |i, _| {
            2.0 / (p.w[2 * i * size + 2 * i] + p.w[(2 * i + 1) * size + 2 * i + 1] + 2.0 * eps)
        });
        Semismooth {
            w,
            w0: OVector::from_column_slice_generic(n, U1, p.w0),
            g: OMatrix::from_row_slice_generic(m, n, p.g),
            normal0: OVector::from_column_slice_generic(m, U1, p.normal0),
            mu_h: p.mu_h,
            r,
            slip: OVector::zeros_generic(n, U1),
            caps: OVector::zeros_generic(m, U1),
            residual: OVector::zeros_generic(n, U1),
        }
    }

    /// From the impulses in `l` (the warm start); `l` holds the answer
    /// when it converged (whether it did).
    fn solve(&mut self, l: &mut [f64]) -> bool {
        let (m, n) = self.g.shape_generic();
        let mut x = OVector::from_column_slice_generic(n, U1, l);
        let w_scale = self.w0.iter().fold(1e-3, |a: f64, b| a.max(b.abs()));
        let mut norm = self.fixed_point(&x);
        let mut start = OVector::zeros_generic(n, U1);
        let mut step = OVector::zeros_generic(n, U1);
        let mut converged = self.converged(w_scale);
        for _ in 0..MAX_SEMISMOOTH {
            if converged {
                break;
            }
            step.copy_from(&self.residual);
            step.neg_mut();
            if !self.jacobian(&x, m).lu().solve_mut(&mut step)
                || !step.iter().all(|d| d.is_finite())
            {
                return false;
            }
            start.copy_from(&x);
            let mut t = 1.0;
            loop {
                x.copy_from(&start);
                x.axpy(t, &step, 1.0);
                let next = self.fixed_point(&x);
                if next <= (1.0 - 1e-4 * t) * norm || t < 1e-3 {
                    norm = next;
                    break;
                }
                t *= 0.5;
            }
            converged = self.converged(w_scale);
        }
        l.copy_from_slice(x.as_slice());
        converged
    }

    /// F(l) into `residual` (and the slips and caps at l); |F|.
    fn fixed_point(&mut self, l: &OVector<f64, N>) -> f64 {
        self.slip.copy_from(&self.w0);
        self.slip.gemv(1.0, &self.w, l, 1.0);
        self.caps.copy_from(&self.normal0);
        self.caps.gemv(1.0, &self.g, l, 1.0);
        let mut sum = 0.0;
        for i in 0..self.caps.len() {
            let cap = self.mu_h * self.caps[i].max(0.0);
            self.caps[i] = cap;
            let r = self.r[i];
            let sigma = [
                l[2 * i] - r * self.slip[2 * i],
                l[2 * i + 1] - r * self.slip[2 * i + 1],
            ];
            let s = (sigma[0] * sigma[0] + sigma[1] * sigma[1]).sqrt();
            let f = if s > cap { cap / s } else { 1.0 };
            for a in 0..2 {
                let fa = l[2 * i + a] - f * sigma[a];
                self.residual[2 * i + a] = fa;
                sum += fa * fa;
            }
        }
        sum.sqrt()
    }

    /// Whether F(l) is solved: F is r w on a held foot, so its slip to
    /// SLIP_TOLERANCE of the step's scale; on a sliding foot, its impulse
    /// to that plus a part in 1e10 of its cap.
    fn converged(&self, w_scale: f64) -> bool {
        (0..self.caps.len()).all(|i| {
            let f = (self.residual[2 * i].powi(2) + self.residual[2 * i + 1].powi(2)).sqrt();
            f <= SLIP_TOLERANCE * w_scale * self.r[i] + 1e-10 * self.caps[i]
        })
    }

    /// dF/dl at l (after `fixed_point` at the same l).
    fn jacobian(&self, l: &OVector<f64, N>, m: M) -> OMatrix<f64, N, N> {
        // Held: F = l - sigma = r (W + eps I) l + r w0.
        let mut jac = self.w.clone();
        for i in 0..m.value() {
            let r = self.r[i];
            jac.row_mut(2 * i).scale_mut(r);
            jac.row_mut(2 * i + 1).scale_mut(r);
            let cap = self.caps[i];
            let sigma = [
                l[2 * i] - r * self.slip[2 * i],
                l[2 * i + 1] - r * self.slip[2 * i + 1],
            ];
            let s = (sigma[0] * sigma[0] + sigma[1] * sigma[1]).sqrt();
            if s <= cap {
                continue;
            }
            // Sliding: F = l - cap sigma / |sigma|, and d sigma = dl - (r w
            // rows) dl: dF = dl - (cap / s) (I - h h^T) d sigma - h dcap.
            let hat = [sigma[0] / s, sigma[1] / s];
            let f = cap / s;
            let p2 = [
                [1.0 - hat[0] * hat[0], -hat[0] * hat[1]],
                [-hat[1] * hat[0], 1.0 - hat[1] * hat[1]],
            ];
            // The cap follows the normal force while the foot is loaded.
            let loaded = cap > 0.0;
            for k in 0..jac.ncols() {
                // d sigma_b / dl_k = delta - r (W + eps I)_bk = delta - jac_bk.
                let eye = |a: usize| if k == 2 * i + a { 1.0 } else { 0.0 };
                let ds = [eye(0) - jac[(2 * i, k)], eye(1) - jac[(2 * i + 1, k)]];
                let dcap = if loaded {
                    self.mu_h * self.g[(i, k)]
                } else {
                    0.0
                };
                for a in 0..2 {
                    jac[(2 * i + a, k)] =
                        eye(a) - f * (p2[a][0] * ds[0] + p2[a][1] * ds[1]) - hat[a] * dcap;
                }
            }
        }
        jac
    }
}

/// Each foot's impulse into its disc.
fn project(l: &mut [f64], caps: &[f64]) {
    for (i, cap) in caps.iter().enumerate() {
        let norm = (l[2 * i] * l[2 * i] + l[2 * i + 1] * l[2 * i + 1]).sqrt();
        if norm > *cap {
            let f = if norm > 0.0 { cap / norm } else { 0.0 };
            l[2 * i] *= f;
            l[2 * i + 1] *= f;
        }
    }
}

#[inline]
fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn one_foot(w0: [f64; 2], normal: f64) -> [f64; 2] {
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
        let mut solver = FrictionSolver::default();
        solver.solve(&p, &mut l);
        assert_eq!(solver.unconverged_steps, 0);
        l
    }

    /// Below the limit the foot is held: the impulse stops it, to the
    /// solver's compliance (a millionth).
    #[test]
    fn a_slow_foot_sticks() {
        // Stopping 100 kg at 0.001 m/s takes 0.1 N s; the limit is 0.5 N s.
        let l = one_foot([0.001, 0.0], 1000.0);
        assert!(
            (l[0] + 0.1).abs() < 0.1 * 2e-6 && l[1].abs() < 1e-12,
            "{l:?}"
        );
    }

    /// Above it, the foot slides with the impulse on the circle, against
    /// the slip, in any direction (not a square: at 45 degrees the
    /// resultant is mu h N, not sqrt(2) times it).
    #[test]
    fn a_fast_foot_slides_on_the_circle() {
        for angle in [0.0f64, 0.3, std::f64::consts::FRAC_PI_4, 2.0] {
            let l = one_foot([angle.cos(), angle.sin()], 1000.0);
            let norm = l[0].hypot(l[1]);
            assert!((norm - 0.5).abs() < 1e-12, "{angle}: {norm}");
            assert!((l[0] / norm + angle.cos()).abs() < 1e-9);
        }
    }
}
