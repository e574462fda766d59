//! The peak-minimising law: the force limit at the lowest target a leg can
//! be held to. For a leg of mass m on a spring k landing at v0, the lowest
//! peak strut force is a flat top: the force F* from touchdown on, until
//! the spring alone carries it at the bottom of the stroke, k x* = F*.
//! Energy, (F* - m g) x* = m v0^2 / 2, gives
//! x* = (m g + sqrt((m g)^2 + 2 k m v0^2)) / (2 k) and F* = k x*; a stroke
//! limit below x* raises it to F* = m g + m v0^2 / (2 x_limit).
//! (With the device's range the force cannot always be flat, so the target
//! is a hair above F*; `touchdown pareto` finds the exact lowest target by
//! bisection, and a test holds the two together.)
//!
//! The law needs no scenario: at every compressing step it solves the same
//! balance from where the strut is, (k x* - m g)(x* - x) = m v^2 / 2, and
//! raises its target when that asks more (in 1-DOF the touchdown estimate
//! already holds; in 3D a strut's rate builds up over the foot's impact,
//! and the target follows it up).

use super::{
    DamperKind, DamperLaw, Device, ForceLimit, ForceLimitOutcome, ForceLimitSettings,
    SkyhookSettings, StrutSizing, StrutState,
};
use crate::error::{InputError, Origin};
use crate::field::{Bound, Field};
use serde::{Deserialize, Serialize};

pub const STROKE_LIMIT: Field = Field::new("damper.peak_min.stroke_limit_m", "", "m")
    .min(Bound::Open(0.0))
    .max(Bound::Closed(100.0));

/// How far above the flat-top optimum the target sits: the device's
/// c_max and the held-per-step coefficient cannot hold the force exactly flat.
const HEADROOM: f64 = 1.002;

/// `[damper.peak_min]` in a vehicle file (optional).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PeakMinSettings {
    /// Largest stroke the law may use (m); default 1.5 (the booster's).
    #[serde(default = "PeakMinSettings::default_stroke_limit")]
    pub stroke_limit_m: f64,
}

impl Default for PeakMinSettings {
    fn default() -> Self {
        PeakMinSettings {
            stroke_limit_m: Self::default_stroke_limit(),
        }
    }
}

impl PeakMinSettings {
    fn default_stroke_limit() -> f64 {
        1.5
    }

    pub fn validate(&self, origin: &Origin) -> Result<(), InputError> {
        STROKE_LIMIT.check(self.stroke_limit_m, origin).map(drop)
    }

    /// The flat-top optimum F* (N) for a leg of mass `m` on spring `k`
    /// at stroke `x` and rate `v` under gravity `g`, within this stroke
    /// limit: the root x* of (k x* - m g)(x* - x) = m v^2 / 2 above x,
    /// F* = k x*.
    pub fn flat_top(&self, m: f64, g: f64, k: f64, x: f64, v: f64) -> f64 {
        let w = m * g;
        let b = k * x + w;
        let end = (b
            + (b * b - 4.0 * k * (w * x - 0.5 * m * v * v))
                .max(0.0)
                .sqrt())
            / (2.0 * k);
        if end <= self.stroke_limit_m {
            k * end
        } else {
            // The stroke limit binds: a constant force that stops the leg there.
            w + 0.5 * m * v * v / (self.stroke_limit_m - x).max(1e-6)
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PeakMin {
    settings: PeakMinSettings,
    mr: (f64, f64),
    strut: StrutSizing,
    /// The force limit, once v0 is known.
    limit: Option<ForceLimit>,
    /// The device the force limit predicts on.
    device: Device,
}

impl PeakMin {
    pub fn new(settings: &PeakMinSettings, mr: &SkyhookSettings, strut: &StrutSizing) -> Self {
        PeakMin {
            settings: *settings,
            mr: mr.bounds(strut),
            strut: *strut,
            limit: None,
            device: Device::Viscous,
        }
    }

    /// The law on `device` (see [`ForceLimit::on_device`]).
    pub fn on_device(mut self, device: &Device) -> Self {
        self.device = *device;
        self
    }
}

impl DamperLaw for PeakMin {
    fn kind(&self) -> DamperKind {
        DamperKind::PeakMin
    }
    fn coefficient(&mut self, s: &StrutState) -> f64 {
        if s.stroke_rate > 0.0 {
            let target = HEADROOM
                * self.settings.flat_top(
                    self.strut.mass_kg,
                    self.strut.gravity_m_per_s2,
                    self.strut.spring_n_per_m,
                    s.stroke.max(0.0),
                    s.stroke_rate,
                );
            match &mut self.limit {
                Some(l) => l.raise_target(target),
                None => {
                    self.limit = Some(
                        ForceLimit::with_range(
                            &ForceLimitSettings { target_n: target },
                            self.mr,
                            &self.strut,
                        )
                        .on_device(&self.device),
                    )
                }
            }
        }
        match &mut self.limit {
            Some(l) => l.coefficient(s),
            None => self.mr.0,
        }
    }
    fn bounds(&self) -> (f64, f64) {
        self.mr
    }
    fn force_limit(&self) -> Option<ForceLimitOutcome> {
        self.limit
            .and_then(|l| l.force_limit())
            .map(|o| ForceLimitOutcome {
                stroke_limit_m: Some(self.settings.stroke_limit_m),
                ..o
            })
    }
}
