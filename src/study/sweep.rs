//! The study's passive-coefficient sweep: peak forces against c under one
//! scenario, with the MR law's point for comparison. The peak total force
//! is U-shaped in c: too little damping lets the spring force grow, too
//! much makes the touchdown spike c v0.

use crate::damper::DamperKind;
use crate::description::{Scenario, Vehicle};
use crate::model::LandingRun;
use crate::model::one_dof::OneDofLanding;

/// The study's six coefficients (N s/m); the last is its printed c_max.
pub const STUDY_COEFFICIENTS: [f64; 6] = [500.0, 5_000.0, 15_000.0, 25_000.0, 35_000.0, 46_556.0];

#[derive(Debug, Clone, PartialEq)]
pub struct SweepPoint {
    pub c_ns_per_m: f64,
    pub run: LandingRun,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Sweep {
    pub points: Vec<SweepPoint>,
    pub mr: LandingRun,
}

pub fn sweep(vehicle: &Vehicle, scenario: &Scenario, coefficients: &[f64]) -> Sweep {
    let landing = OneDofLanding::new(vehicle, scenario);
    let points = coefficients
        .iter()
        .map(|&c| {
            let mut dampers = vehicle.damper.clone();
            dampers.passive.c_ns_per_m = c;
            SweepPoint {
                c_ns_per_m: c,
                run: landing.run(&dampers, DamperKind::Passive),
            }
        })
        .collect();
    Sweep {
        points,
        mr: landing.run(&vehicle.damper, DamperKind::Mr),
    }
}
