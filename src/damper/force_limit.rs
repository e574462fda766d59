//! Force-limiting law on the MR damper: as much damping as the device has
//! (c_max) while the strut compresses, but never so much that the strut
//! force k s + c s_dot passes a target: the touchdown spike c_max v0 of the
//! two-state skyhook is cut to the target.
//!
//! The coefficient is held through a step (the study's rule), and the force
//! counts both where the step starts (k s + c s') and where it ends. The
//! end the law predicts with one explicit Euler step of the leg it was
//! sized for (m, k, dt): F(c) = k (s + h s') + c (s' + h (g - (k s + c s') / m)),
//! concave in c. It takes the largest c in [c_min, c_max] that keeps both
//! at or under the target. When even c_min passes it (the spring alone is
//! there) the target cannot be held: the law counts such steps, and the
//! run reports the target infeasible. On a Bingham device it predicts the
//! device's own force, c0 s' + u f_y sgn(s'), the same way.

use super::device::{Bingham, DeviceModel};
use super::{
    DamperKind, DamperLaw, Device, ForceLimitOutcome, SkyhookSettings, StrutSizing, StrutState,
};
use crate::error::{InputError, Origin};
use crate::field::{Bound, Field};
use serde::{Deserialize, Serialize};

pub const TARGET: Field = Field::new("damper.force_limit.target_n", "--force-target", "N")
    .min(Bound::Open(0.0))
    .max(Bound::Closed(1e10));

/// Share of the target the prediction aims under: the explicit step's own
/// error at 1 ms is a few newtons in 1e5; this keeps the sampled force at
/// or under the target itself.
const MARGIN: f64 = 1e-3;

/// `[damper.force_limit]` in a vehicle file (optional).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ForceLimitSettings {
    /// Largest strut force the law allows (N); default 120 kN (the study's
    /// nominal MR spike is 128 kN, its passive peak 100 kN).
    #[serde(default = "ForceLimitSettings::default_target")]
    pub target_n: f64,
}

impl Default for ForceLimitSettings {
    fn default() -> Self {
        ForceLimitSettings {
            target_n: Self::default_target(),
        }
    }
}

impl ForceLimitSettings {
    fn default_target() -> f64 {
        120_000.0
    }

    pub fn validate(&self, origin: &Origin) -> Result<(), InputError> {
        TARGET.check(self.target_n, origin).map(drop)
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ForceLimit {
    target: f64,
    c_min: f64,
    c_max: f64,
    mass: f64,
    gravity: f64,
    spring: f64,
    h: f64,
    /// Steps in which even c_min would pass the target.
    saturated_steps: usize,
    /// A Bingham device, whose force the law can predict as it is; on the
    /// viscous device and the hysteretic ones (whose force depends on a
    /// state the law does not see) it predicts c s'.
    bingham: Option<Bingham>,
}

impl ForceLimit {
    pub fn new(settings: &ForceLimitSettings, mr: &SkyhookSettings, strut: &StrutSizing) -> Self {
        Self::with_range(settings, mr.bounds(strut), strut)
    }

    /// The law on a device of range (c_min, c_max).
    pub fn with_range(
        settings: &ForceLimitSettings,
        (c_min, c_max): (f64, f64),
        strut: &StrutSizing,
    ) -> Self {
        ForceLimit {
            target: settings.target_n,
            c_min,
            c_max,
            mass: strut.mass_kg,
            gravity: strut.gravity_m_per_s2,
            spring: strut.spring_n_per_m,
            h: strut.dt_s,
            saturated_steps: 0,
            bingham: None,
        }
    }

    /// The law on `device`: it predicts a Bingham device's own force.
    pub fn on_device(mut self, device: &Device) -> Self {
        self.bingham = match device {
            Device::Bingham(b) => Some(*b),
            _ => None,
        };
        self
    }

    /// On a Bingham device: the largest c in [c_min, c_max] whose force
    /// k s + c0 s' + u f_y sgn(s') stays at or under `limit` now and at the
    /// step's predicted end (bisection: the force grows with c).
    fn on_bingham(&mut self, b: &Bingham, s: &StrutState, limit: f64) -> f64 {
        let (x, v, h, m, k) = (s.stroke, s.stroke_rate, self.h, self.mass, self.spring);
        let force = |c: f64, v: f64| b.force(c, v, &()).0;
        let holds = |c: f64| {
            let now = k * x + force(c, v);
            let v_end = v + h * (self.gravity - now / m);
            now <= limit && k * (x + h * v) + force(c, v_end) <= limit
        };
        if holds(self.c_max) {
            return self.c_max;
        }
        if !holds(self.c_min) {
            self.saturated_steps += 1;
            return self.c_min;
        }
        let (mut lo, mut hi) = (self.c_min, self.c_max);
        for _ in 0..60 {
            let mid = 0.5 * (lo + hi);
            if holds(mid) {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        lo
    }

    /// Raise the target to `target` if that is higher.
    pub fn raise_target(&mut self, target: f64) {
        self.target = self.target.max(target);
    }

    /// The predicted strut force at the end of a step under `c`.
    fn predicted(&self, s: &StrutState, c: f64) -> f64 {
        let (x, v, h) = (s.stroke, s.stroke_rate, self.h);
        let a = self.gravity - (self.spring * x + c * v) / self.mass;
        self.spring * (x + h * v) + c * (v + h * a)
    }
}

impl DamperLaw for ForceLimit {
    fn kind(&self) -> DamperKind {
        DamperKind::ForceLimit
    }
    fn coefficient(&mut self, s: &StrutState) -> f64 {
        if s.stroke_rate <= 0.0 {
            return self.c_min;
        }
        let limit = self.target * (1.0 - MARGIN);
        if let Some(b) = self.bingham {
            return self.on_bingham(&b, s, limit);
        }
        // The force now, k s + c s', is at the target at this c.
        let now = (limit - self.spring * s.stroke) / s.stroke_rate;
        let c_max = self.c_max.min(now);
        if c_max >= self.c_min && self.predicted(s, c_max) <= limit {
            return c_max;
        }
        if c_max < self.c_min || self.predicted(s, self.c_min) > limit {
            self.saturated_steps += 1;
            return self.c_min;
        }
        // F(c) = A + B c - C c^2 (C > 0 while compressing): the smaller
        // root of F = limit is where F first reaches it as c grows.
        let (x, v, h, m, k) = (s.stroke, s.stroke_rate, self.h, self.mass, self.spring);
        let a0 = k * (x + h * v);
        let b = v + h * (self.gravity - k * x / m);
        let c2 = h * v / m;
        let disc = (b * b - 4.0 * c2 * (limit - a0)).max(0.0);
        let c = (b - disc.sqrt()) / (2.0 * c2);
        c.clamp(self.c_min, c_max)
    }
    fn bounds(&self) -> (f64, f64) {
        (self.c_min, self.c_max)
    }
    fn force_limit(&self) -> Option<ForceLimitOutcome> {
        Some(ForceLimitOutcome {
            target_n: self.target,
            infeasible_steps: self.saturated_steps,
            stroke_limit_m: None,
        })
    }
}
