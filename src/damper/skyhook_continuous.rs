//! Continuous skyhook on the MR damper: the damper delivers as much of the
//! skyhook force c_sky v_body as it can, c = c_sky v_body / v_stroke clipped
//! to the device's [c_min, c_max]. Like the study's two-state law it damps
//! only while the strut compresses and the body moves toward the ground;
//! otherwise (rebound, or a skyhook force the damper would have to push
//! for) it gives c_min.
//!
//! On the 1-DOF leg the ground is inertial and v_body = v_stroke, so the
//! law is c_sky while compressing and c_min otherwise: a two-state skyhook
//! of a softer field-on coefficient. In 3D the foot's own motion separates
//! the two rates and the law varies c continuously.

use super::{DamperKind, DamperLaw, SkyhookSettings, StrutSizing, StrutState};
use crate::error::{InputError, Origin};
use crate::field::{Bound, Field};
use serde::{Deserialize, Serialize};

pub const ZETA_SKY: Field = Field::new(
    "damper.skyhook_continuous.zeta_sky",
    "--zeta-sky",
    "fraction of critical damping",
)
.min(Bound::Open(0.0))
.max(Bound::Closed(10.0));

/// `[damper.skyhook_continuous]` in a vehicle file (optional).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ContinuousSkyhookSettings {
    /// Skyhook coefficient as a fraction of critical damping (on the MR
    /// law's c_max basis); default 0.5.
    #[serde(default = "ContinuousSkyhookSettings::default_zeta")]
    pub zeta_sky: f64,
}

impl Default for ContinuousSkyhookSettings {
    fn default() -> Self {
        ContinuousSkyhookSettings {
            zeta_sky: Self::default_zeta(),
        }
    }
}

impl ContinuousSkyhookSettings {
    fn default_zeta() -> f64 {
        0.5
    }

    pub fn validate(&self, origin: &Origin) -> Result<(), InputError> {
        ZETA_SKY.check(self.zeta_sky, origin).map(drop)
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContinuousSkyhook {
    c_sky: f64,
    c_min: f64,
    c_max: f64,
}

impl ContinuousSkyhook {
    /// The skyhook law on the MR device `mr` (its c_min and c_max).
    pub fn new(
        settings: &ContinuousSkyhookSettings,
        mr: &SkyhookSettings,
        strut: &StrutSizing,
    ) -> Self {
        let (c_min, c_max) = mr.bounds(strut);
        ContinuousSkyhook {
            c_sky: mr.fraction_of_critical(settings.zeta_sky, strut),
            c_min,
            c_max,
        }
    }
}

impl DamperLaw for ContinuousSkyhook {
    fn kind(&self) -> DamperKind {
        DamperKind::SkyhookContinuous
    }
    #[inline(always)]
    fn coefficient(&mut self, strut: &StrutState) -> f64 {
        let (body, stroke) = (strut.body_rate, strut.stroke_rate);
        if stroke > 0.0 && body > 0.0 {
            // The ratio first: exactly 1 when the rates agree (1-DOF), so c
            // is then exactly c_sky and the 1-DOF step map applies.
            (self.c_sky * (body / stroke)).clamp(self.c_min, self.c_max)
        } else {
            self.c_min
        }
    }
    fn bounds(&self) -> (f64, f64) {
        (self.c_min, self.c_max)
    }
}
