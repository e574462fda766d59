//! The MR damper as a device: how the coefficient a law commands (after
//! the actuation lag) becomes a force. The study's device is viscous,
//! F = c s'. Real MR fluid yields: the field sets a yield force rather than
//! a viscosity. Two models of that, both driven by the command
//! u = (c - c_min) / (c_max - c_min) in [0, 1]:
//!
//! - [`Bingham`]: F = c0 s' + u f_y sgn(s'), the plastic in its simplest form;
//! - [`BoucWen`]: F = c0 s' + u (f_y / z_y) z, with the hysteretic state z
//!   of Bouc-Wen (Spencer et al. 1997's simple Bouc-Wen model),
//!   dz/dt = A s' - beta |s'| z |z|^(n-1) - gamma s' |z|^n.
//!
//! Scaled to the landing leg: c0 = c_min (field off), and f_y so that the
//! field-on force at the reference touchdown speed v_ref is the viscous
//! device's, f_y + c_min v_ref = c_max v_ref. Bouc-Wen's z saturates at
//! z_y = (A / (beta + gamma))^(1/n) (A = 1, beta = gamma = 1 / (2 z_y^2),
//! n = 2): its yield force u f_y is reached after a stroke of a few z_y, and
//! as z_y -> 0 it tends to Bingham.

use crate::description::field::{Bound, Field};
use crate::error::{InputError, Origin};
use serde::{Deserialize, Serialize};

pub const V_EPS: Field =
    Field::new("damper.device.bingham_v_eps_mps", "", "m/s").min(Bound::Open(0.0));
pub const V_REF: Field = Field::new("damper.device.v_ref_mps", "", "m/s").min(Bound::Open(0.0));
pub const Z_YIELD: Field =
    Field::new("damper.device.bouc_wen_yield_stroke_m", "", "m").min(Bound::Open(0.0));

/// Which device model the MR laws drive.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "kebab-case")]
pub enum DeviceKind {
    /// F = c s': the study's.
    #[default]
    Viscous,
    /// Bingham plastic: yield force plus viscous c0.
    Bingham,
    /// Bouc-Wen hysteresis plus viscous c0.
    BoucWen,
}

/// `[damper.device]` in a vehicle file (optional).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DeviceSettings {
    #[serde(default)]
    pub model: DeviceKind,
    /// Touchdown speed at which the yielding devices match the viscous
    /// one's field-on force (m/s).
    #[serde(default = "DeviceSettings::default_v_ref")]
    pub v_ref_mps: f64,
    /// Bingham: the stroke rate below which sgn(s') is smoothed to s'/v_eps,
    /// so that the yield force is continuous for the integrator (m/s).
    #[serde(default = "DeviceSettings::default_v_eps")]
    pub bingham_v_eps_mps: f64,
    /// Bouc-Wen: the hysteretic state's saturation z_y (m).
    #[serde(default = "DeviceSettings::default_z_yield")]
    pub bouc_wen_yield_stroke_m: f64,
}

impl Default for DeviceSettings {
    fn default() -> Self {
        DeviceSettings {
            model: DeviceKind::Viscous,
            v_ref_mps: Self::default_v_ref(),
            bingham_v_eps_mps: Self::default_v_eps(),
            bouc_wen_yield_stroke_m: Self::default_z_yield(),
        }
    }
}

impl DeviceSettings {
    fn default_v_ref() -> f64 {
        3.0
    }
    fn default_v_eps() -> f64 {
        0.02
    }
    fn default_z_yield() -> f64 {
        0.005
    }

    pub fn validate(&self, origin: &Origin) -> Result<(), InputError> {
        V_REF.check(self.v_ref_mps, origin)?;
        V_EPS.check(self.bingham_v_eps_mps, origin)?;
        Z_YIELD.check(self.bouc_wen_yield_stroke_m, origin)?;
        Ok(())
    }

    /// The device for an MR damper of range [c_min, c_max].
    pub fn build(&self, c_min: f64, c_max: f64) -> Device {
        let command = Command { c_min, c_max };
        let f_y = (c_max - c_min) * self.v_ref_mps;
        match self.model {
            DeviceKind::Viscous => Device::Viscous,
            DeviceKind::Bingham => Device::Bingham(Bingham {
                command,
                c0: c_min,
                f_y,
                v_eps: self.bingham_v_eps_mps,
            }),
            DeviceKind::BoucWen => {
                let z_y = self.bouc_wen_yield_stroke_m;
                Device::BoucWen(BoucWen {
                    command,
                    c0: c_min,
                    alpha: f_y / z_y,
                    a: 1.0,
                    beta: 0.5 / (z_y * z_y),
                    gamma: 0.5 / (z_y * z_y),
                    z_y,
                })
            }
        }
    }
}

/// The command u in [0, 1] from a coefficient in [c_min, c_max].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Command {
    c_min: f64,
    c_max: f64,
}

impl Command {
    #[inline]
    fn u(&self, c: f64) -> f64 {
        if self.c_max > self.c_min {
            ((c - self.c_min) / (self.c_max - self.c_min)).clamp(0.0, 1.0)
        } else {
            0.0
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bingham {
    command: Command,
    pub c0: f64,
    /// Field-on yield force (N).
    pub f_y: f64,
    pub v_eps: f64,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BoucWen {
    command: Command,
    pub c0: f64,
    /// Field-on hysteretic stiffness f_y / z_y (N/m).
    pub alpha: f64,
    pub a: f64,
    pub beta: f64,
    pub gamma: f64,
    pub z_y: f64,
}

impl BoucWen {
    /// z after `h` at a stroke rate `v` held through it (one RK4 step; the
    /// 3D model's physics steps are short enough for it).
    pub fn advance(&self, z: f64, v: f64, h: f64) -> f64 {
        let k1 = self.z_rate(v, z);
        let k2 = self.z_rate(v, z + 0.5 * h * k1);
        let k3 = self.z_rate(v, z + 0.5 * h * k2);
        let k4 = self.z_rate(v, z + h * k3);
        z + h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
    }

    /// dz/dt at stroke rate `v` (n = 2).
    #[inline]
    pub fn z_rate(&self, v: f64, z: f64) -> f64 {
        self.a * v - self.beta * v.abs() * z * z.abs() - self.gamma * v * z * z
    }
}

/// A damper device.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Device {
    Viscous,
    Bingham(Bingham),
    BoucWen(BoucWen),
}

impl Device {
    #[inline(always)]
    pub fn is_viscous(&self) -> bool {
        matches!(self, Device::Viscous)
    }

    /// The damper force (N), positive resisting compression, and dz/dt, for
    /// the coefficient `c` held this step, stroke rate `v` and hysteretic
    /// state `z`.
    #[inline]
    pub fn force(&self, c: f64, v: f64, z: f64) -> (f64, f64) {
        match self {
            Device::Viscous => (c * v, 0.0),
            Device::Bingham(b) => {
                let u = b.command.u(c);
                // sqrt, not hypot: a third less time, and no rate here comes near
                // overflowing.
                let smooth = v / (v * v + b.v_eps * b.v_eps).sqrt();
                (b.c0 * v + u * b.f_y * smooth, 0.0)
            }
            Device::BoucWen(w) => {
                let u = w.command.u(c);
                (w.c0 * v + u * w.alpha * z, w.z_rate(v, z))
            }
        }
    }

    /// The fastest rate of the device's own dynamics on a mass `m` moving
    /// at up to `v` (1/s): what the integrator's step must resolve.
    pub fn rate(&self, m: f64, v: f64) -> f64 {
        match self {
            Device::Viscous => 0.0,
            Device::Bingham(b) => b.f_y / (b.v_eps * m),
            // dz/dt's own rate near saturation, and the yield element's
            // stiffness on the mass.
            Device::BoucWen(w) => {
                (2.0 * (w.beta + w.gamma) * v.abs() * w.z_y).max((w.alpha * w.a / m).sqrt())
            }
        }
    }
}
