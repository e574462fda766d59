//! The Pareto study: its fronts are what a front is, the peak-minimising
//! target is the lowest the force limit holds, and the study's open
//! question gets its answer on the nominal scenario.

mod common;

use common::ok;
use touchdown::damper::DamperKind;
use touchdown::description::{Scenario, Vehicle};
use touchdown::model::one_dof::OneDofLanding;
use touchdown::study::pareto::{Point, lowest_target, pareto};

fn nominal() -> touchdown::study::pareto::Pareto {
    let v = Vehicle::study_leg();
    pareto(
        &OneDofLanding::new(&v, &Scenario::nominal()),
        &v.damper,
        1.5,
    )
}

/// No front point dominates another, and every swept point is on the
/// front or dominated by a point of it.
#[test]
fn the_passive_front_is_non_dominated_and_covers_the_sweep() {
    let p = nominal();
    let f = &p.passive_front;
    assert!(f.len() >= 10, "{} front points", f.len());
    for a in f {
        assert!(!f.iter().any(|b| b.dominates(a)), "{a:?} is dominated");
    }
    let on_or_under = |q: &Point| {
        f.iter().any(|a| {
            a.dominates(q)
                || (a.peak_spring_n == q.peak_spring_n && a.peak_total_n == q.peak_total_n)
        })
    };
    assert!(p.passive.iter().all(on_or_under));
    // The best passive damper is the sweep's lowest total force, and on the front.
    let lowest = p
        .passive
        .iter()
        .map(|q| q.peak_total_n)
        .fold(f64::INFINITY, f64::min);
    assert_eq!(p.best_passive.peak_total_n, lowest);
    assert!(on_or_under(&p.best_passive));
}

/// The peak-minimising target is held, and 1% under it is not.
#[test]
fn the_lowest_target_is_the_lowest_held() {
    let v = Vehicle::study_leg();
    for s in Scenario::study_scenarios() {
        let landing = OneDofLanding::new(&v, &s);
        let t = lowest_target(&landing, &v.damper, 1.5).expect("some target holds");
        let land = |target: f64| {
            let mut d = v.damper.clone();
            d.force_limit.target_n = target;
            landing.run(&d, DamperKind::ForceLimit)
        };
        let at = land(t);
        assert_eq!(at.force_limit.unwrap().infeasible_steps, 0, "{}", s.id);
        assert!(
            at.peak_total_n() <= t && at.max_stroke_m() <= 1.5,
            "{}",
            s.id
        );
        assert!(
            land(0.99 * t).force_limit.unwrap().infeasible_steps > 0,
            "{}",
            s.id
        );
        // Flat-topped: at the optimum the spring carries the whole peak.
        assert!(at.peak_spring_n() > 0.98 * at.peak_total_n(), "{}", s.id);
    }
}

/// The force limit's front holds every target, lies on or under the
/// passive front, and on S2 beats the best passive damper on both metrics
/// at once: the study's open question, answered yes.
#[test]
fn a_force_limit_beats_the_best_passive_damper_on_s2() {
    let p = nominal();
    for q in &p.force_limit_front {
        assert!(q.peak_total_n <= q.parameter, "{q:?}");
        assert!(
            !p.passive.iter().any(|c| c.dominates(q)),
            "{q:?} is beaten by a passive c"
        );
    }
    let winner = p
        .verdicts
        .iter()
        .find(|v| v.beats_best_passive)
        .expect("a law beats the best passive damper");
    assert_eq!(winner.point.kind, DamperKind::ForceLimit);
    assert!(winner.point.peak_spring_n < p.best_passive.peak_spring_n);
    assert!(winner.point.peak_total_n < p.best_passive.peak_total_n);
    // The two-state skyhook does not: its touchdown spike is above.
    let mr = p.verdicts.iter().find(|v| v.name == "mr").unwrap();
    assert!(!mr.beats_best_passive && mr.beaten_by.is_empty());
}

#[test]
fn pareto_command_writes_its_plot_and_json() {
    let dir = tempfile::tempdir().unwrap();
    let svg = dir.path().join("p.svg");
    let out = ok(&[
        "pareto",
        "--svg",
        svg.to_str().unwrap(),
        "--json",
        "-s",
        "S5",
    ]);
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert!(v["passive_front"].as_array().unwrap().len() >= 10);
    assert!(
        v["laws"]
            .as_array()
            .unwrap()
            .iter()
            .any(|l| l["law"] == "peak-min")
    );
    assert!(v["semi_active_beats_best_passive"].is_boolean());
    assert!(std::fs::read_to_string(&svg).unwrap().starts_with("<svg"));
}

/// The peak-minimising law's closed-form flat-top target lands each
/// scenario within 0.5% of the lowest target the bisection finds.
#[test]
fn the_peak_minimising_law_reaches_the_lowest_target() {
    let v = Vehicle::study_leg();
    for s in Scenario::study_scenarios() {
        let landing = OneDofLanding::new(&v, &s);
        let lowest = lowest_target(&landing, &v.damper, 1.5).unwrap();
        let run = landing.run(&v.damper, DamperKind::PeakMin);
        let peak = run.peak_total_n();
        assert_eq!(run.force_limit.unwrap().infeasible_steps, 0, "{}", s.id);
        assert!(
            (peak / lowest - 1.0).abs() < 5e-3,
            "{}: peak-min {peak} vs lowest target {lowest}",
            s.id
        );
    }
}
