//! The control laws beyond the study: each stays inside the MR device's
//! semi-active limits, the continuous skyhook reduces to the two-state one
//! where theory says it must, and the force limit holds its target or says
//! it cannot.

mod common;

use common::rel;
use proptest::prelude::*;
use touchdown::damper::{Damper, DamperKind, DamperLaw, DamperSettings, StrutSizing, StrutState};
use touchdown::description::{GroundModel, Scenario, Vehicle};
use touchdown::model::one_dof::OneDofLanding;
use touchdown::model::three_d::{ThreeDModel, land};
use touchdown::trace::{LegSample, Observer};

fn sizing(mass: f64, k: f64, kg: f64) -> StrutSizing {
    let k_eff = k * kg / (k + kg);
    StrutSizing {
        mass_kg: mass,
        stiffness_n_per_m: k,
        effective_stiffness_n_per_m: k_eff,
        spring_n_per_m: k_eff,
        dt_s: 1e-3,
        gravity_m_per_s2: 9.81,
    }
}

/// Watches every sample's coefficient.
struct Bounds {
    lo: f64,
    hi: f64,
    seen: usize,
}

impl Observer for Bounds {
    fn observe(&mut self, s: &LegSample) {
        assert!(
            s.c_ns_per_m >= self.lo && s.c_ns_per_m <= self.hi,
            "c = {} outside [{}, {}] at t = {}",
            s.c_ns_per_m,
            self.lo,
            self.hi,
            s.t_s
        );
        self.seen += 1;
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    /// Any state, any device: c_min <= c <= c_max and c >= 0 (the damper
    /// only ever takes energy out: its power c s'^2 is never negative).
    #[test]
    fn every_law_keeps_c_in_its_bounds(
        stroke in -0.5f64..2.0,
        stroke_rate in -8.0f64..8.0,
        body_rate in -8.0f64..8.0,
        c_min in 0.0f64..5_000.0,
        zeta in 0.05f64..2.0,
        zeta_sky in 0.05f64..2.0,
        target in 1e3f64..5e5,
        mass in 500.0f64..20_000.0,
    ) {
        let mut settings = Vehicle::study_leg().damper;
        settings.mr.c_min_ns_per_m = c_min;
        settings.mr.zeta = zeta;
        settings.skyhook_continuous.zeta_sky = zeta_sky;
        settings.force_limit.target_n = target;
        let strut = sizing(mass, 150_000.0, 8e5);
        let state = StrutState { stroke, stroke_rate, body_rate };
        for kind in DamperKind::ON_SPRING {
            let mut law: Damper = settings.build(kind, &strut);
            let (lo, hi) = law.bounds();
            let c = law.coefficient(&state);
            prop_assert!(c >= lo && c <= hi && c >= 0.0, "{kind:?}: c = {c} outside [{lo}, {hi}]");
        }
    }

    /// Whole landings, every sample: the coefficient stays in bounds.
    #[test]
    fn landings_keep_c_in_bounds(
        velocity in 0.5f64..7.0,
        kg in 1e5f64..5e6,
        target in 4e4f64..3e5,
    ) {
        let mut v = Vehicle::study_leg();
        v.damper.force_limit.target_n = target;
        let mut s = Scenario::nominal();
        s.velocity_mps = velocity;
        s.surface = None;
        s.ground_stiffness_n_per_m = Some(kg);
        let landing = OneDofLanding::new(&v, &s);
        for kind in DamperKind::ON_SPRING {
            let (lo, hi) = v.damper.build(kind, &landing.sizing).bounds();
            let mut watch = Bounds { lo, hi, seen: 0 };
            landing.run_observed(&v.damper, kind, &mut watch);
            prop_assert_eq!(watch.seen, landing.model.steps + 1);
        }
    }
}

/// On the 1-DOF leg the body's rate is the stroke rate, so the continuous
/// skyhook is a two-state skyhook with c_max = c_sky: the same landing to
/// the bit.
#[test]
fn continuous_skyhook_on_an_inertial_ground_is_two_state() {
    for s in Scenario::study_scenarios() {
        let v = Vehicle::study_leg();
        let landing = OneDofLanding::new(&v, &s);
        let c_sky = v
            .damper
            .mr
            .fraction_of_critical(v.damper.skyhook_continuous.zeta_sky, &landing.sizing);
        let mut two_state: DamperSettings = v.damper.clone();
        two_state.mr.c_max_ns_per_m = Some(c_sky);
        let a = landing.run(&v.damper, DamperKind::SkyhookContinuous);
        let b = landing.run(&two_state, DamperKind::Mr);
        assert_eq!(a.legs, b.legs, "{}", s.id);
    }
}

/// In 3D the foot moves: the body's rate and the stroke rate part, and the
/// continuous law commands coefficients between its bounds.
#[test]
fn continuous_skyhook_in_3d_varies_c() {
    let v = Vehicle::load("booster").unwrap();
    let model = ThreeDModel::new(&v, &Scenario::nominal(), GroundModel::Contact, 0.6).unwrap();
    let (run, frames) = land(&model, &v.damper, DamperKind::SkyhookContinuous);
    let (lo, hi) = (run.c_min_ns_per_m, run.c_max_ns_per_m);
    let between = frames
        .iter()
        .flat_map(|f| &f.legs)
        .filter(|l| l.force.c_ns_per_m > lo * 1.01 && l.force.c_ns_per_m < hi * 0.99)
        .count();
    assert!(between > 100, "only {between} samples between the bounds");
}

/// For S1..S9: the force-limiting law keeps the peak total force at or
/// under its target, or reports the target infeasible; and it is
/// infeasible exactly when the peak passes the target. On the viscous
/// device and on the Bingham one, whose force the law predicts as it is.
#[test]
fn force_limit_holds_its_target_or_says_it_cannot() {
    use touchdown::damper::DeviceKind;
    for device in [DeviceKind::Viscous, DeviceKind::Bingham] {
        let mut feasible = 0;
        for target in [90e3, 120e3, 160e3, 250e3] {
            for s in Scenario::study_scenarios() {
                let mut v = Vehicle::study_leg();
                v.damper.device.model = device;
                v.damper.force_limit.target_n = target;
                let run = OneDofLanding::new(&v, &s).run(&v.damper, DamperKind::ForceLimit);
                let outcome = run.force_limit.expect("the force limit reports");
                assert_eq!(outcome.target_n, target);
                let peak = run.peak_total_n();
                let case = format!("{device:?} {} at {target}", s.id);
                if outcome.infeasible_steps == 0 {
                    assert!(peak <= target, "{case}: peak {peak}");
                    feasible += 1;
                } else {
                    assert!(peak > target, "{case}: said infeasible at {peak}");
                    // What made it so: the spring alone passed the target.
                    assert!(run.peak_spring_n() > target * 0.99, "{case}");
                }
                // Below the target it is the two-state skyhook's stroke, or more.
                let mr = OneDofLanding::new(&v, &s).run(&v.damper, DamperKind::Mr);
                assert!(run.max_stroke_m() >= mr.max_stroke_m() - 1e-9, "{case}");
            }
        }
        // Both outcomes occur (the 6 m/s landings cannot be held to 90 kN).
        assert!(
            feasible > 0 && feasible < 36,
            "{device:?}: {feasible} of 36 feasible"
        );
    }
}

/// A target is feasible exactly when it is above the flat-top optimum F*
/// (the closed form of the peak-minimising law), to the device's 1%.
#[test]
fn force_limit_feasibility_is_the_flat_top_bound() {
    use touchdown::damper::PeakMinSettings;
    for s in Scenario::study_scenarios() {
        let v = Vehicle::study_leg();
        let landing = OneDofLanding::new(&v, &s);
        let f_star = PeakMinSettings::default().flat_top(
            landing.model.mass_kg,
            landing.model.gravity,
            landing.model.stiffness_n_per_m,
            0.0,
            landing.initial.v,
        );
        for ratio in [0.9, 0.97, 1.01, 1.1, 1.5] {
            let mut d = v.damper.clone();
            d.force_limit.target_n = ratio * f_star;
            let run = landing.run(&d, DamperKind::ForceLimit);
            let held = run.force_limit.unwrap().infeasible_steps == 0;
            assert_eq!(held, ratio > 1.0, "{} at {ratio} F* = {f_star}", s.id);
        }
    }
}

fn with_lag(lag_ms: f64) -> Vehicle {
    let mut v = Vehicle::study_leg();
    v.damper.mr.lag_ms = lag_ms;
    v
}

/// A lag of 1e-5 ms is the study's instantaneous switching: every law on
/// the MR device lands S1..S9 within 0.1% of its unlagged self.
#[test]
fn a_vanishing_lag_is_instantaneous_switching() {
    let (now, fast) = (with_lag(0.0), with_lag(1e-5));
    for s in Scenario::study_scenarios() {
        for kind in [
            DamperKind::Mr,
            DamperKind::SkyhookContinuous,
            DamperKind::ForceLimit,
        ] {
            let a = OneDofLanding::new(&now, &s).run(&now.damper, kind);
            let b = OneDofLanding::new(&fast, &s).run(&fast.damper, kind);
            for (what, x, y) in [
                ("spring", a.peak_spring_n(), b.peak_spring_n()),
                ("total", a.peak_total_n(), b.peak_total_n()),
                ("stroke", a.max_stroke_m(), b.max_stroke_m()),
            ] {
                assert!(rel(y, x) < 1e-3, "{} {kind:?} {what}: {x} vs {y}", s.id);
            }
        }
    }
    // The same in 3D.
    let booster = |lag: f64| {
        let mut v = Vehicle::load("booster").unwrap();
        v.damper.mr.lag_ms = lag;
        v
    };
    let (a, b) = (booster(0.0), booster(1e-5));
    let s = Scenario::nominal();
    let run = |v: &Vehicle| {
        let m = ThreeDModel::new(v, &s, GroundModel::Contact, 0.6).unwrap();
        land(&m, &v.damper, DamperKind::Mr).0
    };
    let (x, y) = (run(&a), run(&b));
    assert!(rel(y.peak_total_n(), x.peak_total_n()) < 1e-3);
    assert!(rel(y.peak_spring_n(), x.peak_spring_n()) < 1e-3);
}

/// Real MR fluid (15 ms) cannot switch on at touchdown: the two-state
/// skyhook's touchdown spike c_max v0 (S2..S9; S1's peak comes later) is
/// lower, the spring force and stroke higher.
#[test]
fn a_15_ms_lag_lowers_the_touchdown_spike() {
    let (now, lagged) = (with_lag(0.0), with_lag(15.0));
    for s in Scenario::study_scenarios().into_iter().skip(1) {
        let a = OneDofLanding::new(&now, &s).run(&now.damper, DamperKind::Mr);
        let b = OneDofLanding::new(&lagged, &s).run(&lagged.damper, DamperKind::Mr);
        let drop = 1.0 - b.peak_total_n() / a.peak_total_n();
        eprintln!(
            "{}: spike {:.1} -> {:.1} kN ({:.1}% lower), spring {:.1} -> {:.1} kN",
            s.id,
            a.peak_total_n() / 1e3,
            b.peak_total_n() / 1e3,
            100.0 * drop,
            a.peak_spring_n() / 1e3,
            b.peak_spring_n() / 1e3
        );
        assert!(drop > 0.0, "{}: {drop}", s.id);
        assert!(b.peak_spring_n() > a.peak_spring_n());
        assert!(b.max_stroke_m() > a.max_stroke_m());
    }
}

/// The lag is integrated exactly: halving dt moves the lagged peaks by
/// less than 0.5%.
#[test]
fn lagged_landings_converge_in_dt() {
    let v = with_lag(15.0);
    for s in Scenario::study_scenarios() {
        let mut fine = s.clone();
        fine.sim.dt_s = s.sim.dt_s / 2.0;
        for kind in [DamperKind::Mr, DamperKind::SkyhookContinuous] {
            let a = OneDofLanding::new(&v, &s).run(&v.damper, kind);
            let b = OneDofLanding::new(&v, &fine).run(&v.damper, kind);
            assert!(
                rel(a.peak_total_n(), b.peak_total_n()) < 5e-3,
                "{} {kind:?}",
                s.id
            );
            assert!(
                rel(a.peak_spring_n(), b.peak_spring_n()) < 5e-3,
                "{} {kind:?}",
                s.id
            );
        }
    }
}
