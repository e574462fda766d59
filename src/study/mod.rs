//! The study's analyses, each a function from descriptions to figures:
//! Table 2, the passive-coefficient sweep, mass and stiffness sensitivity,
//! and the integrator's validation against closed forms.

pub mod envelope;
pub mod loops;
pub mod measured;
pub mod pareto;
pub mod sensitivity;
pub mod sweep;
pub mod table;
pub mod validation;

use crate::damper::DamperKind;
use crate::description::{Scenario, Vehicle};
use crate::model::LandingRun;
use crate::model::one_dof::OneDofLanding;
use crate::units::reduction_pct;

/// One scenario landed with both laws, and the MR law's reductions.
#[derive(Debug, Clone, PartialEq)]
pub struct Comparison {
    pub mr: LandingRun,
    pub passive: LandingRun,
}

impl Comparison {
    /// Land `scenario` on `vehicle` with the MR and the passive law (1-DOF).
    pub fn one_dof(vehicle: &Vehicle, scenario: &Scenario) -> Self {
        let landing = OneDofLanding::new(vehicle, scenario);
        Comparison {
            mr: landing.run(&vehicle.damper, DamperKind::Mr),
            passive: landing.run(&vehicle.damper, DamperKind::Passive),
        }
    }

    pub fn spring_reduction_pct(&self) -> f64 {
        reduction_pct(self.passive.peak_spring_n(), self.mr.peak_spring_n())
    }

    pub fn total_reduction_pct(&self) -> f64 {
        reduction_pct(self.passive.peak_total_n(), self.mr.peak_total_n())
    }

    pub fn disp_reduction_pct(&self) -> f64 {
        reduction_pct(self.passive.max_stroke_m(), self.mr.max_stroke_m())
    }
}
