//! The MR damper as a device: how the coefficient a law commands (after
//! the actuation lag) becomes a force. The study's device is viscous,
//! F = c s'. Real MR fluid yields: the field sets a yield force rather than
//! a viscosity. Three models of that, one file each, all driven by the
//! command u = (c - c_min) / (c_max - c_min) in [0, 1]:
//!
//! - [`Bingham`]: F = c0 s' + u f_y sgn(s'), the plastic in its simplest form;
//! - [`BoucWen`]: F = c0 s' + u (f_y / z_y) z, with Bouc-Wen's hysteretic
//!   state z (Spencer et al. 1997's simple Bouc-Wen model);
//! - [`Spencer`]: Spencer et al. (1997)'s modified Bouc-Wen model, with the
//!   parameters they identified for their prototype damper (or another
//!   damper's), scaled to the leg.
//!
//! Scaled to the landing leg: Bingham and Bouc-Wen take c0 = c_min (field
//! off) and f_y so that the field-on force at the reference touchdown speed
//! v_ref is the viscous device's, f_y + c_min v_ref = c_max v_ref; Spencer's
//! damper keeps its loop's shape (see [`Spencer::scaled`]).

mod bingham;
mod bouc_wen;
mod spencer;

pub use bingham::Bingham;
pub use bouc_wen::BoucWen;
pub use spencer::{FieldLinear, Spencer, SpencerSettings, spencer_1997};

use crate::error::{InputError, Origin};
use crate::field::{Bound, Field};
use serde::{Deserialize, Serialize};

pub const V_REF: Field = Field::new("damper.device.v_ref_mps", "", "m/s")
    .min(Bound::Open(0.0))
    .max(Bound::Closed(100.0));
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

impl DeviceKind {
    /// Every device model, the study's first.
    pub const ALL: [DeviceKind; 4] = [
        DeviceKind::Viscous,
        DeviceKind::Bingham,
        DeviceKind::BoucWen,
        DeviceKind::Spencer,
    ];
    /// The yielding ones.
    pub const YIELDING: [DeviceKind; 3] = [
        DeviceKind::Bingham,
        DeviceKind::BoucWen,
        DeviceKind::Spencer,
    ];

    /// The name the flag and the TOML file use.
    pub fn name(self) -> &'static str {
        match self {
            DeviceKind::Viscous => "viscous",
            DeviceKind::Bingham => "bingham",
            DeviceKind::BoucWen => "bouc-wen",
            DeviceKind::Spencer => "spencer",
        }
    }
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
    /// Spencer: the damper's parameters, `[damper.device.spencer]`.
    #[serde(default)]
    pub spencer: SpencerSettings,
}

impl Default for DeviceSettings {
    fn default() -> Self {
        DeviceSettings {
            model: DeviceKind::Viscous,
            v_ref_mps: Self::default_v_ref(),
            bingham_v_eps_mps: Self::default_v_eps(),
            bouc_wen_yield_stroke_m: Self::default_z_yield(),
            spencer: SpencerSettings::default(),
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
        bingham::V_EPS.check(self.bingham_v_eps_mps, origin)?;
        bouc_wen::Z_YIELD.check(self.bouc_wen_yield_stroke_m, origin)?;
        self.spencer.validate(origin)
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
            DeviceKind::BoucWen => Device::BoucWen(BoucWen::new(
                command,
                c_min,
                f_y,
                self.bouc_wen_yield_stroke_m,
            )),
            DeviceKind::Spencer => {
                Device::Spencer(Spencer::scaled(&self.spencer, c_min, c_max, self.v_ref_mps))
            }
        }
    }
}

/// The command u in [0, 1] from a coefficient in [c_min, c_max].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Command {
    pub(super) c_min: f64,
    pub(super) c_max: f64,
}

impl Command {
    #[inline]
    pub(super) fn u(&self, c: f64) -> f64 {
        if self.c_max > self.c_min {
            ((c - self.c_min) / (self.c_max - self.c_min)).clamp(0.0, 1.0)
        } else {
            0.0
        }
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

/// A device's internal state as RK4's stages carry it.
pub trait StageState: Copy {
    /// This state moved on by `h` at `rate` (an Euler stage).
    fn plus(self, h: f64, rate: Self) -> Self;
    /// RK4's update from the four stage rates.
    fn rk4(self, h: f64, k: [Self; 4]) -> Self;
}

/// No state (Bingham).
impl StageState for () {
    #[inline(always)]
    fn plus(self, _: f64, _: ()) {}
    #[inline(always)]
    fn rk4(self, _: f64, _: [(); 4]) {}
}

/// One number (Bouc-Wen's z).
impl StageState for f64 {
    #[inline(always)]
    fn plus(self, h: f64, rate: f64) -> f64 {
        self + h * rate
    }
    #[inline(always)]
    fn rk4(self, h: f64, k: [f64; 4]) -> f64 {
        self + h / 6.0 * (k[0] + 2.0 * k[1] + 2.0 * k[2] + k[3])
    }
}

impl StageState for DeviceState {
    #[inline(always)]
    fn plus(self, h: f64, rate: Self) -> Self {
        DeviceState {
            z: self.z + h * rate.z,
            stretch: self.stretch + h * rate.stretch,
            field: self.field + h * rate.field,
        }
    }
    #[inline(always)]
    fn rk4(self, h: f64, k: [Self; 4]) -> Self {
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

/// One device model's dynamics, with its own state type, so that an
/// integrator stepping it is compiled for it (no dispatch in the stages,
/// no state it does not have).
pub trait DeviceModel {
    type State: StageState;
    /// The force (N), positive resisting compression, and the state's rate,
    /// under the coefficient `c` at stroke rate `v`.
    fn force(&self, c: f64, v: f64, s: &Self::State) -> (f64, Self::State);
}

/// A damper device.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Device {
    Viscous,
    Bingham(Bingham),
    BoucWen(BoucWen),
    Spencer(Spencer),
    /// The crush law's honeycomb: its force is the strut's elastic-plastic
    /// one (the engines take it in place of the leg's spring) plus its
    /// bearings' friction.
    Crush(crate::damper::crush::Crush),
}

impl Device {
    /// Physics steps per sample step the 3D model takes with this device,
    /// against the viscous one's ([`DeviceKind::physics_steps_3d`]; the
    /// honeycomb's elastic rate asks the 3D model for steps of its own).
    pub fn physics_steps_3d(&self) -> usize {
        match self {
            Device::Viscous | Device::Crush(_) => 1,
            Device::Bingham(_) => DeviceKind::Bingham.physics_steps_3d(),
            Device::BoucWen(_) => DeviceKind::BoucWen.physics_steps_3d(),
            Device::Spencer(_) => DeviceKind::Spencer.physics_steps_3d(),
        }
    }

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
            Device::Bingham(b) => (DeviceModel::force(b, c, v, &()).0, DeviceState::default()),
            Device::BoucWen(w) => {
                let (force, z) = DeviceModel::force(w, c, v, &s.z);
                (
                    force,
                    DeviceState {
                        z,
                        ..Default::default()
                    },
                )
            }
            Device::Spencer(p) => DeviceModel::force(p, c, v, s),
            // Its force is the strut's, which the engine holds.
            Device::Crush(_) => (0.0, *s),
        }
    }

    /// The state after `h` at a stroke rate `v` and coefficient `c` held
    /// through it: RK4, in as many substeps as the device's own rate needs
    /// (the 3D model steps its hysteretic devices so).
    pub fn advance(&self, c: f64, v: f64, s: DeviceState, h: f64) -> DeviceState {
        let n = substeps(h, self.rate(f64::INFINITY, v));
        self.driven(c, s, h, n, |_| v)
    }

    /// The state after `span` under the coefficient `c` held and a stroke
    /// rate prescribed over it, `rate_at(tau)` for tau in [0, span]: RK4 in
    /// `n` substeps, each stage at its own time (a test rig's stroke, a
    /// measured record).
    pub fn driven(
        &self,
        c: f64,
        s: DeviceState,
        span: f64,
        n: usize,
        rate_at: impl Fn(f64) -> f64,
    ) -> DeviceState {
        let h = span / n as f64;
        let f = |tau: f64, s: DeviceState| self.force(c, rate_at(tau), &s).1;
        let mut s = s;
        for j in 0..n {
            let tau = j as f64 * h;
            let k1 = f(tau, s);
            let k2 = f(tau + 0.5 * h, s.plus(0.5 * h, k1));
            let k3 = f(tau + 0.5 * h, s.plus(0.5 * h, k2));
            let k4 = f(tau + h, s.plus(h, k3));
            s = s.rk4(h, [k1, k2, k3, k4]);
        }
        s
    }

    /// The fastest rate of the device's own dynamics on a mass `m` moving
    /// at up to `v` (1/s): what the integrator's step must resolve.
    pub fn rate(&self, m: f64, v: f64) -> f64 {
        match self {
            Device::Viscous => 0.0,
            Device::Bingham(b) => b.rate(m),
            Device::BoucWen(w) => w.rate(m, v),
            Device::Spencer(p) => p.rate(m, v),
            Device::Crush(_) => 0.0,
        }
    }
}

/// A damper force as an implicit step uses it: the force at the step's
/// start stroke rate, and its slope in that rate, so that the step applies
/// `force_n + slope_ns_per_m (v_end - v_start)`, the force at the rate the
/// step ends with (to first order).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ImplicitForce {
    pub force_n: f64,
    pub slope_ns_per_m: f64,
}

impl ImplicitForce {
    /// The force the step applied, once it knows the rate it ended with.
    #[inline]
    pub fn at(&self, v_start: f64, v_end: f64) -> f64 {
        self.force_n + self.slope_ns_per_m * (v_end - v_start)
    }
}

impl Device {
    /// The device over one step of `h` of the 3D model, under the
    /// coefficient `c` held through it, from stroke rate `v` and state `s`:
    /// the force to apply and the state after the step. `guess` is the
    /// rate the step is expected to end with.
    ///
    /// The viscous and Bingham devices are functions of the rate and are
    /// solved implicitly (their slope joins the step's matrix), so a stiff
    /// coefficient on a light foot stays stable; Bingham's, on the piece of
    /// its force that `guess` lies on (see [`Bingham::implicit`]). The
    /// hysteretic ones carry a state: their force is the one at the step's
    /// middle, from the rate at its start, held through the step.
    pub fn step_force(
        &self,
        c: f64,
        v: f64,
        s: DeviceState,
        h: f64,
        guess: f64,
    ) -> (ImplicitForce, DeviceState) {
        match self {
            Device::Viscous => (
                ImplicitForce {
                    force_n: c * v,
                    slope_ns_per_m: c,
                },
                s,
            ),
            Device::Bingham(b) => (b.implicit(c, v, guess), s),
            // The engine solves the bearings' friction with the strut's
            // force it knows ([`crate::damper::crush::Crush::bearing`]).
            Device::Crush(_) => (ImplicitForce::default(), s),
            Device::BoucWen(_) | Device::Spencer(_) => {
                let mid = self.advance(c, v, s, 0.5 * h);
                (
                    ImplicitForce {
                        force_n: self.force(c, v, &mid).0,
                        slope_ns_per_m: 0.0,
                    },
                    self.advance(c, v, s, h),
                )
            }
        }
    }

    /// Whether the force [`step_force`](Self::step_force) linearised about
    /// `guess` also holds at the rate `end` the step ended with.
    #[inline]
    pub fn holds_at(&self, guess: f64, end: f64) -> bool {
        match self {
            Device::Bingham(b) => b.piece(guess) == b.piece(end),
            Device::Crush(c) => {
                let bearing = c.bearing(1.0);
                bearing.piece(guess) == bearing.piece(end)
            }
            _ => true,
        }
    }
}

impl DeviceKind {
    /// Physics steps per sample step the 3D model takes with this device,
    /// against the viscous one's: Bouc-Wen's stiff element (f_y / z_y) is
    /// applied explicitly, and Bingham's yield force switches pieces as
    /// the strut locks and unlocks; each needs a quarter of the step (at
    /// two, the booster's tilted Bingham landing misses 2% on leg 0's peak
    /// and 1.7% in the energy books; at four, 0.1% and 0.2%; Bouc-Wen's
    /// paper-leg S1 is 1.0% off the 1-DOF leg at two, 0.5% at four).
    pub fn physics_steps_3d(self) -> usize {
        match self {
            DeviceKind::BoucWen | DeviceKind::Bingham => 4,
            DeviceKind::Viscous | DeviceKind::Spencer => 1,
        }
    }
}

/// Substeps of `h` that keep `rate` x substep under 0.5 (RK4 is stable to
/// 2.8 on the real axis).
pub fn substeps(h: f64, rate: f64) -> usize {
    ((h * rate / 0.5).ceil() as usize).max(1)
}
