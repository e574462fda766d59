//! Models: a static description turned into something that steps a state
//! and emits samples.
//!
//! - [`one_dof`]: the study's 1-DOF leg, integrated with RK4: the reference.
//! - [`three_d`]: a rigid booster on N prismatic legs, reduced coordinates,
//!   implicit contact and friction.

pub mod one_dof;
pub mod three_d;

use crate::damper::{DamperKind, ForceLimitOutcome};
use crate::metrics::{LegMetrics, VehicleMetrics};
use serde::{Deserialize, Serialize};

/// Which model lands the vehicle.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize, clap::ValueEnum,
)]
pub enum ModelKind {
    /// The study's 1-DOF leg, RK4.
    #[default]
    #[value(name = "1dof")]
    #[serde(rename = "1dof")]
    OneDof,
    /// A rigid booster on N prismatic legs with contact and friction.
    #[value(name = "3d")]
    #[serde(rename = "3d")]
    ThreeD,
}

impl ModelKind {
    pub fn name(self) -> &'static str {
        match self {
            ModelKind::OneDof => "1dof",
            ModelKind::ThreeD => "3d",
        }
    }
}

/// The outcome of one landing with one damper law.
#[derive(Debug, Clone, PartialEq)]
pub struct LandingRun {
    pub damper: DamperKind,
    /// The law's smallest and largest coefficient (N s/m).
    pub c_min_ns_per_m: f64,
    pub c_max_ns_per_m: f64,
    /// Per-leg figures, leg 0 first.
    pub legs: Vec<LegMetrics>,
    /// 3D only: the vehicle as a whole.
    pub vehicle: Option<VehicleMetrics>,
    /// Force-limiting law only: its target, and the steps (over all legs)
    /// in which even c_min passed it.
    pub force_limit: Option<ForceLimitOutcome>,
}

impl LandingRun {
    fn max_over_legs(&self, f: impl Fn(&LegMetrics) -> f64) -> f64 {
        self.legs.iter().map(f).fold(f64::NEG_INFINITY, f64::max)
    }

    pub fn peak_spring_n(&self) -> f64 {
        self.max_over_legs(|l| l.peak_spring_n)
    }

    pub fn peak_total_n(&self) -> f64 {
        self.max_over_legs(|l| l.peak_total_n)
    }

    pub fn max_stroke_m(&self) -> f64 {
        self.max_over_legs(|l| l.max_stroke_m)
    }

    /// The vehicle has settled when its last leg has.
    pub fn settle_s(&self) -> Option<f64> {
        self.legs
            .iter()
            .map(|l| l.settle_s)
            .try_fold(f64::NEG_INFINITY, |acc, s| s.map(|s| acc.max(s)))
    }
}

/// Either model, ready to land one scenario with any law: what studies that
/// compare laws (the Pareto study) need of a model.
pub trait Lander: Sync {
    /// Land with the `kind` law of `dampers`.
    fn land(&self, dampers: &crate::damper::DamperSettings, kind: DamperKind) -> LandingRun;
    /// The weight one leg carries at rest (N).
    fn leg_weight_n(&self) -> f64;
}

impl Lander for one_dof::OneDofLanding {
    fn land(&self, dampers: &crate::damper::DamperSettings, kind: DamperKind) -> LandingRun {
        self.run(dampers, kind)
    }
    fn leg_weight_n(&self) -> f64 {
        self.model.mass_kg * self.model.gravity
    }
}

impl Lander for three_d::ThreeDModel {
    fn land(&self, dampers: &crate::damper::DamperSettings, kind: DamperKind) -> LandingRun {
        three_d::land(self, dampers, kind).0
    }
    fn leg_weight_n(&self) -> f64 {
        self.body_mass_kg * crate::units::GRAVITY / self.legs() as f64
    }
}
