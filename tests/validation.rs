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

/// The free-vibration bounds are RK4's own leading error with a 1.25
/// margin: on the study's leg they come to 1e-11 m and 1e-12 as the study
/// holds them. The undamped errors are that term, computed here, to 10% on
/// any leg: x0 wn T (wn h)^4 / 120 for the motion (the last peak's sine a
/// little short of 1), wn T (wn h)^5 / 72 for the energy. The damped ones
/// pass, over half their bound where the term is far above rounding.
#[test]
fn the_bounds_are_rk4s_leading_error_on_any_leg() {
    let study = Vehicle::study_leg();
    assert!(undamped(&study, 1e-3).bound < 1.04e-11);
    assert!(energy(&study, 1e-3).bound < 1.4e-12);
    let (h, t, x0) = (1e-3, 2.0, 0.1);
    for (mass, k, c) in [
        (5000.0, 150e3, 15e3),
        (300.0, 150e3, 15e3),
        (5000.0, 1e6, 15e3),
        (5000.0, 150e3, 1e5),
    ] {
        let mut v = Vehicle::study_leg();
        v.leg.mass_kg = mass;
        v.leg.stiffness_n_per_m = k;
        v.damper.passive.c_ns_per_m = c;
        let wn = f64::sqrt(k / mass);
        let (motion, orbit) = (undamped(&v, h), energy(&v, h));
        let leading_motion = x0 * wn * t * (wn * h).powi(4) / 120.0;
        let leading_energy = wn * t * (wn * h).powi(5) / 72.0;
        for (check, leading) in [(&motion, leading_motion), (&orbit, leading_energy)] {
            let ratio = check.error / leading;
            assert!(
                check.pass && (0.9..1.05).contains(&ratio),
                "m {mass}, k {k}: {check:?} (error / leading term {ratio})"
            );
        }
        let damped = underdamped(&v, h);
        assert!(damped.pass, "m {mass}, k {k}, c {c}: {damped:?}");
        if mass < 5000.0 || k > 150e3 {
            assert!(damped.error > 0.5 * damped.bound, "{damped:?}");
        }
    }
}

/// Legs the fixed 40 s and 1e-11 m failed though RK4 steps them as well as
/// it can (a weak passive damper, a heavy leg, one at critical damping or
/// past it): every check passes, each free vibration within its bound and
/// the static check settled to 1e-9 m.
#[test]
fn validate_passes_on_legs_it_accepts() {
    // A 100 N/m leg settles 490 m down: its static error is the steps'
    // rounding at that scale (7e-9 m against the fixed 1e-9).
    for (mass, c, k) in [
        (5000.0, 1000.0, 150e3),
        (1e6, 15e3, 150e3),
        (5000.0, 54772.3, 150e3),
        (5000.0, 2e5, 150e3),
        (5000.0, 15e3, 100.0),
        (1e6, 15e3, 1e3),
    ] {
        let mut v = Vehicle::study_leg();
        v.leg.mass_kg = mass;
        v.leg.stiffness_n_per_m = k;
        v.damper.passive.c_ns_per_m = c;
        touchdown::study::validation::check_leg(&v, &Scenario::nominal()).unwrap();
        let failed: Vec<_> = validate(&v, &Scenario::nominal())
            .into_iter()
            .filter(|c| !c.pass)
            .collect();
        assert!(failed.is_empty(), "m {mass}, c {c}, k {k}: {failed:?}");
    }
}
