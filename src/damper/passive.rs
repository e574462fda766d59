//! Passive damper: one fixed coefficient, whatever the strut does.

use super::{DamperKind, DamperLaw, StrutState};
use crate::error::{InputError, Origin};
use crate::field::{Bound, Field};
use serde::{Deserialize, Serialize};

pub const C_PASSIVE: Field = Field::new("damper.passive.c_ns_per_m", "--c-passive", "N s/m")
    .min(Bound::Closed(0.0))
    .max(Bound::Closed(1e9));

/// `[damper.passive]` in a vehicle file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PassiveSettings {
    /// Damping coefficient (N s/m); the study's is 15,000.
    pub c_ns_per_m: f64,
}

impl PassiveSettings {
    pub fn validate(&self, origin: &Origin) -> Result<(), InputError> {
        C_PASSIVE.check(self.c_ns_per_m, origin).map(drop)
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Passive {
    c: f64,
}

impl Passive {
    pub fn new(settings: &PassiveSettings) -> Self {
        Passive {
            c: settings.c_ns_per_m,
        }
    }
}

impl DamperLaw for Passive {
    fn kind(&self) -> DamperKind {
        DamperKind::Passive
    }
    #[inline(always)]
    fn coefficient(&mut self, _strut: &StrutState) -> f64 {
        self.c
    }
    fn bounds(&self) -> (f64, f64) {
        (self.c, self.c)
    }
}
