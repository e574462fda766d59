//! Bingham plastic: F = c0 s' + u f_y sgn(s'), the yielding MR fluid in its
//! simplest form. sgn is smoothed to s' / sqrt(s'^2 + v_eps^2) so that RK4
//! sees a continuous force.

use super::{Command, DeviceModel};
use crate::description::field::{Bound, Field};

pub const V_EPS: Field =
    Field::new("damper.device.bingham_v_eps_mps", "", "m/s").min(Bound::Open(0.0));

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
    /// The yield force u f_y under coefficient `c` (N).
    #[inline]
    pub fn yield_force(&self, c: f64) -> f64 {
        self.command.u(c) * self.f_y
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
