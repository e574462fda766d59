//! The study's validation checks meet the study's bounds. The bounds are
//! written here, not taken from the module, so that loosening one there
//! fails here.

use touchdown::description::{Scenario, Vehicle};
use touchdown::study::validation::{
    convergence, energy, static_equilibrium, undamped, underdamped, validate,
};

#[test]
fn undamped_free_vibration_within_1e_11_m() {
    let c = undamped(&Vehicle::study_leg(), 1e-3);
    assert!(c.error < 1e-11, "{c:?}");
    assert!(c.error > 0.0, "a real comparison has rounding error: {c:?}");
}

#[test]
fn energy_conserved_within_1e_12() {
    let c = energy(&Vehicle::study_leg(), 1e-3);
    assert!(c.error < 1e-12, "{c:?}");
}

#[test]
fn underdamped_free_vibration_within_1e_11_m() {
    let c = underdamped(&Vehicle::study_leg(), 1e-3);
    assert!(c.error < 1e-11, "{c:?}");
}

#[test]
fn static_equilibrium_within_1e_9_m() {
    let c = static_equilibrium(&Vehicle::study_leg(), &Scenario::nominal());
    assert!(c.error < 1e-9, "{c:?}");
}

#[test]
fn peaks_converge_within_half_a_percent() {
    let c = convergence(&Vehicle::study_leg(), &Scenario::nominal());
    assert!(c.error < 5e-3, "{c:?}");
}

/// The checks can fail: at a 20 ms step RK4 misses the closed forms by far
/// more than the bounds.
#[test]
fn checks_fail_at_a_coarse_step() {
    let v = Vehicle::study_leg();
    assert!(!undamped(&v, 20e-3).pass);
    assert!(!energy(&v, 20e-3).pass);
    assert!(!underdamped(&v, 20e-3).pass);
}

#[test]
fn validate_runs_all_eight() {
    let checks = validate(&Vehicle::study_leg(), &Scenario::nominal());
    let names: Vec<_> = checks.iter().map(|c| c.name).collect();
    assert_eq!(
        names,
        [
            "undamped",
            "energy",
            "underdamped",
            "static",
            "convergence",
            "bouc-wen",
            "spencer",
            "measured"
        ]
    );
    assert!(checks.iter().all(|c| c.pass));
}
