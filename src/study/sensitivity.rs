//! Sensitivity of the MR law's advantage to the carried mass (at fixed leg
//! stiffness) and to the leg stiffness (at fixed mass). The MR law's c_max
//! follows the varied parameter, since it is sized from m and k; the
//! passive c stays fixed.

use super::Comparison;
use crate::description::{Scenario, Vehicle};

/// The default masses (kg): 3,000 to 8,000, both ends included.
pub const DEFAULT_MASSES: [f64; 6] = [3_000.0, 4_000.0, 5_000.0, 6_000.0, 7_000.0, 8_000.0];
/// The default leg stiffnesses (N/m): 75,000 to 300,000, both ends included.
pub const DEFAULT_STIFFNESSES: [f64; 6] = [
    75_000.0, 100_000.0, 150_000.0, 200_000.0, 250_000.0, 300_000.0,
];

#[derive(Debug, Clone, PartialEq)]
pub struct SensitivityPoint {
    /// The varied parameter's value (kg or N/m).
    pub value: f64,
    pub comparison: Comparison,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Sensitivity {
    pub mass: Vec<SensitivityPoint>,
    pub stiffness: Vec<SensitivityPoint>,
}

pub fn sensitivity(
    vehicle: &Vehicle,
    scenario: &Scenario,
    masses: &[f64],
    stiffnesses: &[f64],
) -> Sensitivity {
    let vary = |values: &[f64], set: fn(&mut Vehicle, f64)| {
        values
            .iter()
            .map(|&value| {
                let mut v = vehicle.clone();
                set(&mut v, value);
                SensitivityPoint {
                    value,
                    comparison: Comparison::one_dof(&v, scenario),
                }
            })
            .collect()
    };
    Sensitivity {
        mass: vary(masses, |v, m| v.leg.mass_kg = m),
        stiffness: vary(stiffnesses, |v, k| v.leg.stiffness_n_per_m = k),
    }
}
