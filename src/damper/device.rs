//! The MR damper as a device: how the coefficient a law commands (after
//! the actuation lag) becomes a force. The study's device is viscous,
//! F = c s'. Real MR fluid yields: the field sets a yield force rather than
//! a viscosity. Two models of that, both driven by the command
//! u = (c - c_min) / (c_max - c_min) in [0, 1]:
//!
//! - [`Bingham`]: F = c0 s' + u f_y sgn(s'), the plastic in its simplest form;
//! - [`BoucWen`]: F = c0 s' + u (f_y / z_y) z, with the hysteretic state z
//!   of Bouc-Wen (Spencer et al. 1997's simple Bouc-Wen model),
//!   dz/dt = A s' - beta |s'| z |z|^(n-1) - gamma s' |z|^n;
//! - [`Spencer`]: Spencer et al. (1997)'s modified Bouc-Wen model, with the
//!   parameters they identified for their prototype damper, scaled to the
//!   leg (see [`Spencer`]).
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
    /// Spencer et al. (1997)'s modified Bouc-Wen model of a measured damper.
    Spencer,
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
            DeviceKind::Spencer => Device::Spencer(Spencer::scaled(command, c_max, self.v_ref_mps)),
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

impl Bingham {
    /// The yield force u f_y under coefficient `c` (N).
    pub fn yield_force(&self, c: f64) -> f64 {
        self.command.u(c) * self.f_y
    }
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
    /// dz/dt at stroke rate `v` (n = 2).
    #[inline]
    pub fn z_rate(&self, v: f64, z: f64) -> f64 {
        self.a * v - self.beta * v.abs() * z * z.abs() - self.gamma * v * z * z
    }
}

/// Spencer et al. (1997), "Phenomenological model of a magnetorheological
/// damper", ASCE J. Eng. Mech. 123(3): the parameters they identified for
/// their prototype (SI units; V is the coil voltage, 0 to 2.25 V in their
/// tests).
pub mod spencer_1997 {
    pub const C0A: f64 = 21.0e2; // N s/m
    pub const C0B: f64 = 3.50e2; // N s/(m V)
    pub const K0: f64 = 46.9e2; // N/m
    pub const C1A: f64 = 283.0e2; // N s/m
    pub const C1B: f64 = 2.95e2; // N s/(m V)
    pub const ALPHA_A: f64 = 140.0e2; // N/m
    pub const ALPHA_B: f64 = 695.0e2; // N/(m V)
    pub const GAMMA: f64 = 363.0e4; // 1/m^2
    pub const BETA: f64 = 363.0e4; // 1/m^2
    pub const A: f64 = 301.0;
    pub const ETA: f64 = 190.0; // 1/s
    /// The largest voltage of their tests: the command u = 1.
    pub const V_MAX: f64 = 2.25;
    /// Their test stroke: 2.5 Hz sinusoid of amplitude 1.5 cm.
    pub const TEST_HZ: f64 = 2.5;
    pub const TEST_AMPLITUDE_M: f64 = 0.015;
}

/// A parameter that varies with the field: `off + per_field * field`, the
/// field in [0, 1] (Spencer's a + b V with V = field x V_max).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FieldLinear {
    pub off: f64,
    pub per_field: f64,
}

impl FieldLinear {
    #[inline]
    pub fn at(&self, field: f64) -> f64 {
        self.off + self.per_field * field
    }
}

/// Spencer et al. (1997)'s modified Bouc-Wen damper. A Bouc-Wen element
/// and the dashpot c0 and spring k0 in parallel across the stretch
/// w = x - y, in series with the dashpot c1 across y (their k1 accumulator
/// is left out: the strut's spring is the leg's own):
///
/// - dw/dt = (c1 s' - alpha z - k0 w) / (c0 + c1)
/// - dz/dt = A w' - gamma |w'| z |z| - beta w' z^2          (n = 2)
/// - d(field)/dt = eta (u - field)                          (the coil's lag)
/// - F = c1 (alpha z + c0 s' + k0 w) / (c0 + c1)           (= c1 dy/dt)
///
/// with alpha, c0, c1 linear in the field. Scaled to the leg, keeping the
/// published loop's shape: lengths by L = v_ref / v_test (v_test = 2 pi f X0
/// = 0.236 m/s, the peak rate of their test stroke), so that a touchdown at
/// v_ref sits where their test did, and forces by S, so that the full-field
/// post-yield force at v_ref, c1/(c0+c1) (alpha z_s + c0 v), equals the
/// viscous device's c_max v_ref. Dashpots and stiffnesses scale by S / L,
/// beta and gamma by 1 / L^2; A and eta are kept. The field-off force is
/// then the prototype's share of the field-on one (a third at v_ref), not
/// c_min's: c_min plays no part.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Spencer {
    command: Command,
    pub c0: FieldLinear,
    pub c1: FieldLinear,
    pub alpha: FieldLinear,
    pub k0: f64,
    pub a: f64,
    pub beta: f64,
    pub gamma: f64,
    /// The coil's rate eta (1/s).
    pub field_rate: f64,
}

impl Spencer {
    /// The published prototype, unscaled (L = S = 1), for commands in
    /// [c_min, c_max].
    pub fn prototype(c_min: f64, c_max: f64) -> Self {
        use spencer_1997 as p;
        Spencer {
            command: Command { c_min, c_max },
            c0: FieldLinear {
                off: p::C0A,
                per_field: p::C0B * p::V_MAX,
            },
            c1: FieldLinear {
                off: p::C1A,
                per_field: p::C1B * p::V_MAX,
            },
            alpha: FieldLinear {
                off: p::ALPHA_A,
                per_field: p::ALPHA_B * p::V_MAX,
            },
            k0: p::K0,
            a: p::A,
            beta: p::BETA,
            gamma: p::GAMMA,
            field_rate: p::ETA,
        }
    }

    fn scaled(command: Command, c_max: f64, v_ref: f64) -> Self {
        use spencer_1997 as p;
        let proto = Spencer::prototype(command.c_min, command.c_max);
        let v_test = 2.0 * std::f64::consts::PI * p::TEST_HZ * p::TEST_AMPLITUDE_M;
        let length = v_ref / v_test;
        let force = c_max * v_ref / proto.post_yield_force(1.0, v_test);
        let per_rate = force / length;
        let scale = |q: FieldLinear| FieldLinear {
            off: q.off * per_rate,
            per_field: q.per_field * per_rate,
        };
        Spencer {
            command,
            c0: scale(proto.c0),
            c1: scale(proto.c1),
            alpha: scale(proto.alpha),
            k0: proto.k0 * per_rate,
            beta: proto.beta / (length * length),
            gamma: proto.gamma / (length * length),
            ..proto
        }
    }

    /// z's saturation (A / (beta + gamma))^(1/2) (m).
    pub fn z_saturated(&self) -> f64 {
        (self.a / (self.beta + self.gamma)).sqrt()
    }

    /// The force with z saturated and the spring k0 slack, at stroke rate
    /// `v` under a steady `field`: the loop's high-rate asymptote (N).
    pub fn post_yield_force(&self, field: f64, v: f64) -> f64 {
        let (c0, c1) = (self.c0.at(field), self.c1.at(field));
        c1 / (c0 + c1) * (self.alpha.at(field) * self.z_saturated() * v.signum() + c0 * v)
    }

    /// The force and the state's rate, at stroke rate `v` under command `u`.
    #[inline]
    fn force(&self, u: f64, v: f64, s: &DeviceState) -> (f64, DeviceState) {
        let field = s.field;
        let (c0, c1, alpha) = (self.c0.at(field), self.c1.at(field), self.alpha.at(field));
        let inv = 1.0 / (c0 + c1);
        let elastic = alpha * s.z + self.k0 * s.stretch;
        let stretch_rate = (c1 * v - elastic) * inv;
        let z_rate = self.a * stretch_rate
            - self.gamma * stretch_rate.abs() * s.z * s.z.abs()
            - self.beta * stretch_rate * s.z * s.z;
        let force = c1 * (elastic + c0 * v) * inv;
        (
            force,
            DeviceState {
                z: z_rate,
                stretch: stretch_rate,
                field: self.field_rate * (u - field),
            },
        )
    }
}

/// A device's internal state (all zero for the viscous and Bingham ones).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct DeviceState {
    /// Bouc-Wen's hysteretic displacement z (m).
    pub z: f64,
    /// Spencer: the stretch x - y across the Bouc-Wen element (m).
    pub stretch: f64,
    /// Spencer: the field the coil has reached, 0 to 1 of full.
    pub field: f64,
}

impl DeviceState {
    /// This state moved on by `h` at `rate` (an Euler stage).
    #[inline(always)]
    pub fn plus(self, h: f64, rate: DeviceState) -> Self {
        DeviceState {
            z: self.z + h * rate.z,
            stretch: self.stretch + h * rate.stretch,
            field: self.field + h * rate.field,
        }
    }

    /// RK4's update from the four stage rates.
    #[inline(always)]
    pub fn rk4(self, h: f64, k: [DeviceState; 4]) -> Self {
        let combine = |f: fn(&DeviceState) -> f64, x: f64| {
            x + h / 6.0 * (f(&k[0]) + 2.0 * f(&k[1]) + 2.0 * f(&k[2]) + f(&k[3]))
        };
        DeviceState {
            z: combine(|s| s.z, self.z),
            stretch: combine(|s| s.stretch, self.stretch),
            field: combine(|s| s.field, self.field),
        }
    }
}

/// A damper device.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Device {
    Viscous,
    Bingham(Bingham),
    BoucWen(BoucWen),
    Spencer(Spencer),
}

impl Device {
    #[inline(always)]
    pub fn is_viscous(&self) -> bool {
        matches!(self, Device::Viscous)
    }

    /// The damper force (N), positive resisting compression, and the
    /// state's rate, for the coefficient `c` held this step, stroke rate
    /// `v` and internal state `s`.
    #[inline]
    pub fn force(&self, c: f64, v: f64, s: &DeviceState) -> (f64, DeviceState) {
        match self {
            Device::Viscous => (c * v, DeviceState::default()),
            Device::Bingham(b) => {
                let u = b.command.u(c);
                // sqrt, not hypot: a third less time, and no rate here comes near
                // overflowing.
                let smooth = v / (v * v + b.v_eps * b.v_eps).sqrt();
                (b.c0 * v + u * b.f_y * smooth, DeviceState::default())
            }
            Device::BoucWen(w) => {
                let u = w.command.u(c);
                let rate = DeviceState {
                    z: w.z_rate(v, s.z),
                    ..Default::default()
                };
                (w.c0 * v + u * w.alpha * s.z, rate)
            }
            Device::Spencer(p) => p.force(p.command.u(c), v, s),
        }
    }

    /// The state after `h` at a stroke rate `v` and coefficient `c` held
    /// through it: RK4, in as many substeps as the device's own rate needs
    /// (the 3D model, whose bodies move in Rapier, steps the device so).
    pub fn advance(&self, c: f64, v: f64, s: DeviceState, h: f64) -> DeviceState {
        let n = substeps(h, self.rate(f64::INFINITY, v));
        let h = h / n as f64;
        let rate = |s: DeviceState| self.force(c, v, &s).1;
        let mut s = s;
        for _ in 0..n {
            let k1 = rate(s);
            let k2 = rate(s.plus(0.5 * h, k1));
            let k3 = rate(s.plus(0.5 * h, k2));
            let k4 = rate(s.plus(h, k3));
            s = s.rk4(h, [k1, k2, k3, k4]);
        }
        s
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
            // The same two for the full field, and z's pull through the
            // stretch, A alpha / (c0 + c1).
            Device::Spencer(p) => {
                let (c0, c1, alpha) = (p.c0.at(1.0), p.c1.at(1.0), p.alpha.at(1.0));
                let through_stretch = p.a * alpha / (c0 + c1);
                (2.0 * (p.beta + p.gamma) * v.abs() * p.z_saturated())
                    .max((alpha * p.a / m).sqrt())
                    .max(through_stretch)
            }
        }
    }
}

/// Substeps of `h` that keep `rate` x substep under 0.5 (RK4 is stable to
/// 2.8 on the real axis).
pub fn substeps(h: f64, rate: f64) -> usize {
    ((h * rate / 0.5).ceil() as usize).max(1)
}
