//! Two-state skyhook MR damper: full field (c_max) while the strut
//! compresses, field off (c_min) otherwise.
//!
//! With the ground inertial, the skyhook demand on the body reduces to the
//! sign of the stroke rate, which is the study's rule.

use super::{DamperKind, DamperLaw, StrutSizing, StrutState};
use crate::error::{InputError, Origin};
use crate::field::{Bound, Field, conflict, four_figures, number};
use serde::{Deserialize, Serialize};

pub const C_MIN: Field = Field::new("damper.mr.c_min_ns_per_m", "--c-min", "N s/m")
    .min(Bound::Closed(0.0))
    .max(Bound::Closed(1e9));
pub const ZETA: Field = Field::new("damper.mr.zeta", "--zeta", "fraction of critical damping")
    .min(Bound::Open(0.0))
    .max(Bound::Closed(10.0));
pub const LAG: Field = Field::new("damper.mr.lag_ms", "--mr-lag-ms", "ms")
    .min(Bound::Closed(0.0))
    .max(Bound::Closed(1000.0));
pub const C_MAX: Field = Field::new("damper.mr.c_max_ns_per_m", "--c-max", "N s/m")
    .min(Bound::Open(0.0))
    .max(Bound::Closed(1e9));

/// Which stiffness "critical damping" refers to when c_max is sized.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, clap::ValueEnum)]
pub enum CmaxBasis {
    /// c_max = zeta 2 sqrt(m k_eff): depends on the ground; reproduces the
    /// study's Table 2.
    #[default]
    #[serde(rename = "k-eff")]
    #[value(name = "k-eff")]
    KEff,
    /// c_max = zeta 2 sqrt(m k): the leg alone; the study's printed
    /// 46,556 N s/m (its erratum: Table 2 was not made with it).
    #[serde(rename = "k")]
    #[value(name = "k")]
    K,
}

impl CmaxBasis {
    pub fn name(self) -> &'static str {
        match self {
            CmaxBasis::KEff => "k-eff",
            CmaxBasis::K => "k",
        }
    }
}

/// `[damper.mr]` in a vehicle file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SkyhookSettings {
    /// Field-off coefficient (N s/m); the study's is 500.
    pub c_min_ns_per_m: f64,
    /// Field-on coefficient as a fraction of critical damping; the study's is 0.85.
    pub zeta: f64,
    #[serde(default)]
    pub cmax_basis: CmaxBasis,
    /// An explicit field-on coefficient (N s/m); overrides zeta and basis.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub c_max_ns_per_m: Option<f64>,
    /// Actuation lag of the MR fluid, the first-order time constant from
    /// commanded to delivered coefficient (ms); 0, the study's
    /// instantaneous switching, by default. Real MR fluid: 10-20 ms.
    #[serde(default)]
    pub lag_ms: f64,
}

impl SkyhookSettings {
    pub fn validate(&self, origin: &Origin) -> Result<(), InputError> {
        C_MIN.check(self.c_min_ns_per_m, origin)?;
        ZETA.check(self.zeta, origin)?;
        LAG.check(self.lag_ms, origin)?;
        if let Some(c_max) = C_MAX.check_opt(self.c_max_ns_per_m, origin)?
            && c_max < self.c_min_ns_per_m
        {
            return Err(conflict(
                origin,
                C_MAX.name(origin),
                &format!("= {c_max} is below c_min = {}", self.c_min_ns_per_m),
                "c_max >= c_min",
            ));
        }
        Ok(())
    }

    /// The device's range for a strut: field off and field on (N s/m).
    pub fn bounds(&self, strut: &StrutSizing) -> (f64, f64) {
        // A c_max below c_min (from zeta on a soft strut) would make
        // field-on softer than field-off; `check_range` refuses it where a
        // landing starts, and the clamp keeps a law built anyway a damper.
        (
            self.c_min_ns_per_m,
            self.c_max(strut).max(self.c_min_ns_per_m),
        )
    }

    /// Refuse a field-on coefficient, sized from zeta on this strut, below
    /// the field-off one: the field can only add damping, and clamping it
    /// would land a device that never switches under the name of the MR law.
    /// (An explicit c_max is held against c_min by `validate`.)
    pub fn check_range(&self, strut: &StrutSizing) -> Result<(), String> {
        let c_max = self.c_max(strut);
        if self.c_max_ns_per_m.is_some() || c_max >= self.c_min_ns_per_m {
            return Ok(());
        }
        let (basis, k) = match self.cmax_basis {
            CmaxBasis::KEff => ("k_eff", strut.effective_stiffness_n_per_m),
            CmaxBasis::K => ("k", strut.stiffness_n_per_m),
        };
        // zeta scales c_max: the least that reaches c_min, if in range.
        let zeta = self.zeta * self.c_min_ns_per_m / c_max;
        let raise = if ZETA.check(zeta, &Origin::CommandLine).is_ok() {
            format!(
                "raise damper.mr.zeta (--zeta) to {} or more, ",
                four_figures(zeta, f64::ceil)
            )
        } else {
            String::new()
        };
        Err(format!(
            "its field-on c_max = zeta 2 sqrt(m {basis}) = {} x 2 sqrt({} kg x {} N/m) = {} N s/m \
             on this leg is below its field-off damper.mr.c_min_ns_per_m (--c-min) = {} N s/m: \
             the field can only add damping. To land it, {raise}lower --c-min to {} or less, or \
             give c_max itself (damper.mr.c_max_ns_per_m, --c-max)",
            self.zeta,
            four_figures(strut.mass_kg, f64::round),
            four_figures(k, f64::round),
            four_figures(c_max, f64::floor),
            number(self.c_min_ns_per_m),
            four_figures(c_max, f64::floor),
        ))
    }

    /// The field-on coefficient for a strut (N s/m).
    pub fn c_max(&self, strut: &StrutSizing) -> f64 {
        self.c_max_ns_per_m
            .unwrap_or_else(|| self.fraction_of_critical(self.zeta, strut))
    }

    /// `zeta` of critical damping 2 sqrt(m k) for a strut, k on this
    /// device's basis (N s/m).
    pub fn fraction_of_critical(&self, zeta: f64, strut: &StrutSizing) -> f64 {
        let k = match self.cmax_basis {
            CmaxBasis::KEff => strut.effective_stiffness_n_per_m,
            CmaxBasis::K => strut.stiffness_n_per_m,
        };
        zeta * 2.0 * (strut.mass_kg * k).sqrt()
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SkyhookMr {
    c_min: f64,
    c_max: f64,
}

impl SkyhookMr {
    pub fn new(settings: &SkyhookSettings, strut: &StrutSizing) -> Self {
        let (c_min, c_max) = settings.bounds(strut);
        SkyhookMr { c_min, c_max }
    }
}

impl DamperLaw for SkyhookMr {
    fn kind(&self) -> DamperKind {
        DamperKind::Mr
    }
    #[inline(always)]
    fn coefficient(&mut self, strut: &StrutState) -> f64 {
        if strut.stroke_rate > 0.0 {
            self.c_max
        } else {
            self.c_min
        }
    }
    fn bounds(&self) -> (f64, f64) {
        (self.c_min, self.c_max)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn study() -> SkyhookSettings {
        SkyhookSettings {
            c_min_ns_per_m: 500.0,
            zeta: 0.85,
            cmax_basis: CmaxBasis::K,
            c_max_ns_per_m: None,
            lag_ms: 0.0,
        }
    }

    #[test]
    fn k_basis_gives_the_studys_printed_c_max() {
        let strut = StrutSizing {
            mass_kg: 5000.0,
            stiffness_n_per_m: 150_000.0,
            effective_stiffness_n_per_m: 126_315.8,
            spring_n_per_m: 126_315.8,
            dt_s: 1e-3,
            gravity_m_per_s2: 9.81,
        };
        // The study prints 46,556 N s/m = 0.85 * 2 sqrt(5000 * 150000).
        assert!((study().c_max(&strut) - 46_556.0).abs() < 0.5);
        let law = SkyhookMr::new(&study(), &strut);
        let mut law2 = law;
        assert_eq!(
            law2.coefficient(&StrutState {
                stroke: 0.1,
                stroke_rate: 0.2,
                body_rate: 0.2,
            }),
            law.bounds().1
        );
        assert_eq!(
            law2.coefficient(&StrutState {
                stroke: 0.1,
                stroke_rate: 0.0,
                body_rate: 0.0,
            }),
            500.0
        );
    }
}
