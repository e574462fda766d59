//! Bingham plastic: F = c0 s' + u f_y sgn(s'), the yielding MR fluid in its
//! simplest form. sgn is smoothed to s' / sqrt(s'^2 + v_eps^2) so that RK4
//! sees a continuous force.

use super::{Command, DeviceModel};
use crate::field::{Bound, Field};

pub const V_EPS: Field = Field::new("damper.device.bingham_v_eps_mps", "", "m/s")
    .min(Bound::Open(0.0))
    .max(Bound::Closed(10.0));

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bingham {
    pub(super) command: Command,
    /// Field-off viscosity (N s/m).
    pub c0: f64,
    /// Field-on yield force (N).
    pub f_y: f64,
    /// Rate below which sgn is smoothed (m/s).
    pub v_eps: f64,
}

impl Bingham {
    /// A yield force `f_y` and nothing else: Coulomb friction, smoothed
    /// within `v_eps` (a crushable strut's bearings).
    pub fn yielding(f_y: f64, v_eps: f64) -> Self {
        Bingham {
            command: Command {
                c_min: 0.0,
                c_max: 1.0,
            },
            c0: 0.0,
            f_y,
            v_eps,
        }
    }

    /// The yield force u f_y under coefficient `c` (N).
    #[inline]
    pub fn yield_force(&self, c: f64) -> f64 {
        self.command.u(c) * self.f_y
    }

    /// The force as an implicit step takes it, on the piece of the force
    /// that the rate `guess` lies on, from the step's start rate `v`.
    ///
    /// The 3D step smooths sgn piecewise linearly, min(|s'| / v_eps, 1),
    /// rather than with the square root the 1-DOF leg's RK4 uses: on each
    /// piece the force is linear in the rate, so the step can solve it
    /// exactly, finding the piece by an active set. The two smoothings
    /// differ only while the strut creeps slower than v_eps.
    #[inline]
    pub fn implicit(&self, c: f64, v: f64, guess: f64) -> super::ImplicitForce {
        let y = self.yield_force(c);
        if self.piece(guess) == 0 {
            let slope = self.c0 + y / self.v_eps;
            super::ImplicitForce {
                force_n: slope * v,
                slope_ns_per_m: slope,
            }
        } else {
            super::ImplicitForce {
                force_n: self.c0 * v + y * guess.signum(),
                slope_ns_per_m: self.c0,
            }
        }
    }

    /// Which piece of the 3D force a rate lies on: -1, 0 (within v_eps), 1.
    #[inline]
    pub fn piece(&self, v: f64) -> i8 {
        if v.abs() <= self.v_eps {
            0
        } else if v > 0.0 {
            1
        } else {
            -1
        }
    }

    /// The smoothed yield force's slope at rest on a mass `m` (1/s).
    pub(super) fn rate(&self, m: f64) -> f64 {
        self.f_y / (self.v_eps * m)
    }
}

impl DeviceModel for Bingham {
    type State = ();
    #[inline]
    fn force(&self, c: f64, v: f64, _: &()) -> (f64, ()) {
        // sqrt, not hypot: a third less time, and no rate here comes near
        // overflowing.
        let smooth = v / (v * v + self.v_eps * self.v_eps).sqrt();
        (self.c0 * v + self.yield_force(c) * smooth, ())
    }
}
