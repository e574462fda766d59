//! Bouc-Wen hysteresis (Spencer et al. 1997's simple Bouc-Wen model):
//! F = c0 s' + u alpha z, with the hysteretic displacement z,
//! dz/dt = A s' - beta |s'| z |z|^(n-1) - gamma s' |z|^n (n = 2). With
//! A = 1 and beta = gamma = 1 / (2 z_y^2), z saturates at z_y and the yield
//! force u alpha z_y = u f_y is reached after a stroke of a few z_y: as
//! z_y -> 0 the model tends to Bingham.

use super::{Command, DeviceModel};
use crate::field::{Bound, Field};

pub const Z_YIELD: Field = Field::new("damper.device.bouc_wen_yield_stroke_m", "", "m")
    .min(Bound::Open(0.0))
    .max(Bound::Closed(1.0));

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BoucWen {
    pub(super) command: Command,
    /// Field-off viscosity (N s/m).
    pub c0: f64,
    /// Field-on hysteretic stiffness f_y / z_y (N/m).
    pub alpha: f64,
    pub a: f64,
    pub beta: f64,
    pub gamma: f64,
    /// z's saturation (m).
    pub z_y: f64,
}

impl BoucWen {
    /// The device of yield force `f_y` and saturation `z_y`.
    pub(super) fn new(command: Command, c0: f64, f_y: f64, z_y: f64) -> Self {
        BoucWen {
            command,
            c0,
            alpha: f_y / z_y,
            a: 1.0,
            beta: 0.5 / (z_y * z_y),
            gamma: 0.5 / (z_y * z_y),
            z_y,
        }
    }

    /// dz/dt at stroke rate `v` (n = 2).
    #[inline]
    pub fn z_rate(&self, v: f64, z: f64) -> f64 {
        self.a * v - self.beta * v.abs() * z * z.abs() - self.gamma * v * z * z
    }

    /// dz/dt's own rate near saturation at stroke rate `v`, and the yield
    /// element's stiffness on a mass `m` (1/s).
    pub(super) fn rate(&self, m: f64, v: f64) -> f64 {
        (2.0 * (self.beta + self.gamma) * v.abs() * self.z_y).max((self.alpha * self.a / m).sqrt())
    }
}

impl DeviceModel for BoucWen {
    /// z (m).
    type State = f64;
    #[inline]
    fn force(&self, c: f64, v: f64, z: &f64) -> (f64, f64) {
        let u = self.command.u(c);
        (self.c0 * v + u * self.alpha * z, self.z_rate(v, *z))
    }
}
