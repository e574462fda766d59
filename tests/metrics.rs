//! Metric definitions on cases that can be computed by hand.

use proptest::prelude::*;
use touchdown::damper::DamperKind;
use touchdown::description::{Scenario, Vehicle};
use touchdown::model::one_dof::{Integrator, OneDofLanding};
use touchdown::units::GRAVITY;

/// For the MR damper the peak total force is the touchdown spike c_max v0
/// (at x = 0 the whole force is damping, and c_max is chosen there),
/// whenever the force falls from touchdown on: dF/dt(0) = k v0 + c_max a0 < 0
/// with a0 = g - c_max v0 / m. That holds for S2..S9. In S1 (1.5 m/s) the
/// force still rises after touchdown, and the study's 66.6 kN is above the
/// 64.1 kN spike.
#[test]
fn mr_peak_total_is_the_touchdown_spike() {
    let vehicle = Vehicle::study_leg();
    for s in Scenario::study_scenarios() {
        let run = OneDofLanding::new(&vehicle, &s).run(&vehicle.damper, DamperKind::Mr);
        let v0 = s.vertical_velocity_mps();
        // c_max = 0.85 * 2 sqrt(m k_eff), by hand for the ground of s.
        let kg = s.ground_stiffness_n_per_m();
        let k_eff = 150_000.0 * kg / (150_000.0 + kg);
        let c_max = 0.85 * 2.0 * (5000.0 * k_eff).sqrt();
        assert!((run.c_max_ns_per_m - c_max).abs() < 1e-9);
        let spike = c_max * v0;
        let falling = k_eff * v0 + c_max * (GRAVITY - c_max * v0 / 5000.0) < 0.0;
        assert_eq!(falling, s.id != "S1", "{}", s.id);
        if falling {
            assert!(
                (run.peak_total_n() - spike).abs() <= 1e-9 * spike,
                "{}: {} vs {spike}",
                s.id,
                run.peak_total_n()
            );
        } else {
            assert!(run.peak_total_n() > spike + 1e3, "{}", s.id);
        }
    }
}

/// With no damping, the leg swings about m g / k_eff with amplitude
/// sqrt(x_s^2 + (v0 / wn)^2): the peak stroke and spring force in closed form.
#[test]
fn undamped_landing_peak_in_closed_form() {
    let mut vehicle = Vehicle::study_leg();
    vehicle.damper.passive.c_ns_per_m = 0.0;
    let scenario = Scenario::nominal();
    let landing = OneDofLanding::new(&vehicle, &scenario);
    let run = landing.run(&vehicle.damper, DamperKind::Passive);
    let k_eff = 150_000.0 * 800_000.0 / 950_000.0;
    let xs = 5000.0 * GRAVITY / k_eff;
    let wn = (k_eff / 5000.0f64).sqrt();
    let x_max = xs + (xs * xs + (3.0 / wn).powi(2)).sqrt();
    // Sampled every 1 ms, the peak is missed by at most wn^2 x_max dt^2 / 8.
    let sampling = wn * wn * x_max * 1e-6 / 8.0;
    let got = run.max_stroke_m();
    assert!(
        got <= x_max + 1e-12 && got >= x_max - sampling - 1e-12,
        "{got} vs {x_max}"
    );
    assert!((run.peak_spring_n() - k_eff * got).abs() < 1e-9);
    // Undamped, the total force is the spring force.
    assert!((run.peak_total_n() - run.peak_spring_n()).abs() < 1e-6);
    assert_eq!(run.settle_s(), None);
}

/// A leg that lands at rest at its static stroke is settled at t = 0.
#[test]
fn settled_from_the_start_at_equilibrium() {
    let vehicle = Vehicle::study_leg();
    let mut s = Scenario::nominal();
    s.velocity_mps = 0.0;
    let mut landing = OneDofLanding::new(&vehicle, &s);
    landing.initial.x = landing.model.static_stroke_m();
    let run = landing.run(&vehicle.damper, DamperKind::Passive);
    assert_eq!(run.settle_s(), Some(0.0));
    let w = 5000.0 * GRAVITY;
    assert!((run.peak_spring_n() - w).abs() < 1e-6 * w);
}

/// The settlement time obeys its definition: the first sample within
/// 0.01 m/s and 1 mm of static.
#[test]
fn settle_time_is_the_first_sample_that_meets_both_bounds() {
    let vehicle = Vehicle::study_leg();
    let landing = OneDofLanding::new(&vehicle, &Scenario::nominal());
    let (run, trace) = landing.run_traced(&vehicle.damper, DamperKind::Mr);
    let xs = landing.model.static_stroke_m();
    let first = trace
        .samples
        .iter()
        .find(|s| s.stroke_rate_mps.abs() < 0.01 && (s.stroke_m - xs).abs() < 0.001)
        .map(|s| s.t_s);
    assert!(first.is_some());
    assert_eq!(run.settle_s(), first);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]
    /// The step map is RK4 to rounding, on random landings, including ones
    /// that bounce off the ground (the contact clamp).
    #[test]
    fn step_map_equals_stages(
        v in 0.0f64..40.0,
        kg in 5e4f64..5e6,
        mass in 500.0f64..20_000.0,
        dt in 1e-4f64..4e-3,
        mr in any::<bool>(),
    ) {
        let mut vehicle = Vehicle::study_leg();
        vehicle.leg.mass_kg = mass;
        let mut s = Scenario::nominal();
        s.velocity_mps = v;
        s.surface = None;
        s.ground_stiffness_n_per_m = Some(kg);
        s.sim.dt_s = dt;
        s.sim.duration_s = Some(1.0);
        let kind = if mr { DamperKind::Mr } else { DamperKind::Passive };
        let mut fast = OneDofLanding::new(&vehicle, &s);
        fast.model.integrator = Integrator::StepMap;
        let mut reference = fast;
        reference.model.integrator = Integrator::Stages;
        let (a, ta) = fast.run_traced(&vehicle.damper, kind);
        let (b, tb) = reference.run_traced(&vehicle.damper, kind);
        for (p, q) in ta.samples.iter().zip(&tb.samples) {
            prop_assert!((p.stroke_m - q.stroke_m).abs() <= 1e-10 * (1.0 + q.stroke_m.abs()));
        }
        prop_assert!((a.peak_total_n() - b.peak_total_n()).abs() <= 1e-8 * b.peak_total_n().max(1.0));
    }
}
