//! The crushable absorber against closed forms: a strut that crushes at a
//! constant load F stops a mass m landing at v in s = m v^2 / (2 (F - m g));
//! its books close with the crushing in them; the crushed stroke stays for
//! the next landing. On both engines.

mod common;

use common::rel;
use touchdown::damper::DamperKind;
use touchdown::damper::crush::CrushSettings;
use touchdown::description::{EngineKind, Scenario, Vehicle};
use touchdown::model::three_d::{Frame, ThreeDModel, land};
use touchdown::units::GRAVITY;

/// The paper leg (four vertical struts, 5 t each) on honeycomb crushing
/// at `stages`, on the series ground made rigid (1e12 N/m), at 3 m/s.
fn drop(engine: EngineKind, crush: CrushSettings) -> (ThreeDModel, Vehicle) {
    let mut v = Vehicle::load("paper-leg").unwrap();
    v.damper.crush = Some(crush);
    let mut s = Scenario::nominal();
    s.surface = None;
    s.ground_stiffness_n_per_m = Some(1e12);
    s.sim.engine = engine;
    s.sim.duration_s = Some(1.0);
    (ThreeDModel::resolved(&v, &s).unwrap(), v)
}

fn honeycomb(stages: &[[f64; 2]], friction: f64, crushed_m: f64) -> CrushSettings {
    CrushSettings {
        compression: stages.to_vec(),
        tension: vec![],
        // Stiff, so the elastic ramp is 0.1 mm of the stroke.
        elastic_n_per_m: Some(1e9),
        bearing_friction: friction,
        crushed_m,
    }
}

fn max_stroke(frames: &[Frame]) -> f64 {
    frames
        .iter()
        .flat_map(|f| f.legs.iter().map(|l| l.state.stroke))
        .fold(0.0, f64::max)
}

const M: f64 = 5000.0;
const V: f64 = 3.0;

/// One stage at F = 100 kN: each strut strokes m v^2 / (2 (F - m g)),
/// 0.442 m, within 1%, and keeps that crush while the body rides on it
/// (its weight, 49 kN, is under F); the honeycomb absorbed F times the
/// crush of every strut, and the books close.
#[test]
fn one_stage_stops_the_leg_in_closed_form() {
    let f = 100e3;
    let want = M * V * V / (2.0 * (f - M * GRAVITY));
    for engine in EngineKind::ALL {
        let (model, v) = drop(engine, honeycomb(&[[1.0, f]], 0.0, 0.0));
        let (run, frames) = land(&model, &v.damper, DamperKind::Crush);
        assert!(run.problems().is_empty(), "{engine}: {:?}", run.problems());
        let stroke = max_stroke(&frames);
        assert!(rel(stroke, want) < 0.01, "{engine}: {stroke} m vs {want} m");
        let last = frames.last().unwrap();
        for l in &last.legs {
            let crushed = l.crushed_m.unwrap();
            assert!(rel(crushed, want) < 0.01, "{engine}: crushed {crushed} m");
        }
        // Stopped, the body rides the honeycomb's elastic rate (undamped
        // without bearing friction) under F: the crush stays as it is.
        let half = &frames[frames.len() / 2..];
        for frame in half {
            for (l, end) in frame.legs.iter().zip(&last.legs) {
                assert_eq!(l.crushed_m, end.crushed_m, "{engine} at {} s", frame.t_s);
                assert!(
                    l.force.total_n() <= f * (1.0 + 1e-9),
                    "{engine}: {:?}",
                    l.force
                );
            }
        }
        let absorbed = run.vehicle.as_ref().unwrap().energy.damper_j;
        let crushed: f64 = last.legs.iter().map(|l| l.crushed_m.unwrap()).sum();
        assert!(
            rel(absorbed, f * crushed) < 0.01,
            "{engine}: absorbed {absorbed} J vs F x crush {} J",
            f * crushed
        );
    }
}

/// Two stages, 100 kN for 0.3 m then 150 kN: the leg passes into the
/// second and stops where the energy is spent, s = (m v^2 / 2 - 0.3 (F1 -
/// F2)) / (F2 - m g); bearing friction of 20% adds a fifth to each load
/// while the strut strokes.
#[test]
fn stages_and_bearing_friction_add_up() {
    let (f1, f2, first) = (100e3, 150e3, 0.3);
    for (friction, scale) in [(0.0, 1.0), (0.2, 1.2)] {
        let (g1, g2) = (f1 * scale, f2 * scale);
        let want = (0.5 * M * V * V - first * (g1 - g2)) / (g2 - M * GRAVITY);
        let want = if want > first {
            want
        } else {
            M * V * V / (2.0 * (g1 - M * GRAVITY))
        };
        for engine in EngineKind::ALL {
            let (model, v) = drop(engine, honeycomb(&[[first, f1], [1.0, f2]], friction, 0.0));
            let (run, frames) = land(&model, &v.damper, DamperKind::Crush);
            assert!(run.problems().is_empty(), "{engine}: {:?}", run.problems());
            let stroke = max_stroke(&frames);
            assert!(
                rel(stroke, want) < 0.01,
                "{engine}, friction {friction}: {stroke} m vs {want} m"
            );
        }
    }
}

/// The crushed stroke stays: landing again on the struts the first
/// landing crushed, the leg falls free through the crushed 0.442 m (no
/// spring holds it) and crushes on from there at the speed it has then,
/// sqrt(v^2 + 2 g c1): the two crushes add as one landing's would not.
#[test]
fn a_second_landing_starts_from_the_crushed_stroke() {
    let f = 100e3;
    for engine in EngineKind::ALL {
        let (model, v) = drop(engine, honeycomb(&[[2.0, f]], 0.0, 0.0));
        let (_, frames) = land(&model, &v.damper, DamperKind::Crush);
        let c1 = frames.last().unwrap().legs[0].crushed_m.unwrap();
        let (model, v) = drop(engine, honeycomb(&[[2.0, f]], 0.0, c1));
        let (run, frames) = land(&model, &v.damper, DamperKind::Crush);
        assert!(run.problems().is_empty(), "{engine}: {:?}", run.problems());
        let v2 = V * V + 2.0 * GRAVITY * c1;
        let more = M * v2 / (2.0 * (f - M * GRAVITY));
        let stroke = max_stroke(&frames);
        assert!(
            rel(stroke, c1 + more) < 0.01,
            "{engine}: {stroke} m vs {c1} + {more} m"
        );
        let c2 = frames.last().unwrap().legs[0].crushed_m.unwrap();
        assert!(rel(c2, c1 + more) < 0.01, "{engine}: crushed {c2} m");
    }
}

/// From the command line: a vehicle file with a `[damper.crush]` table
/// (examples/booster-honeycomb.toml) lands under `--damper crush` beside
/// the passive law; the JSON carries
/// each strut's crush and what is left of its stages (the table's stroke
/// less the crush), the books close. Without the table, or on the 1-DOF
/// leg, the law is refused (exit 2) saying why and what to do.
#[test]
fn the_command_line_lands_on_honeycomb_and_refuses_it_where_it_cannot() {
    let dir = tempfile::tempdir().unwrap();
    // The README's example vehicle: the booster with a two-stage table.
    let file = "examples/booster-honeycomb.toml".to_string();
    let out = common::ok(&[
        "land",
        "--vehicle",
        &file,
        "--damper",
        "crush,passive",
        "--json",
        "--no-rrd",
    ]);
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let crush = &v["runs"][0];
    assert_eq!(crush["damper"], "crush");
    for leg in crush["legs"].as_array().unwrap() {
        let (crushed, left) = (
            leg["crushed_cm"].as_f64().unwrap(),
            leg["crush_left_cm"].as_f64().unwrap(),
        );
        assert!(
            crushed > 0.0 && (crushed + left - 130.0).abs() < 1e-9,
            "{leg}"
        );
        // Under the second stage's load, bearing friction on top.
        assert!(
            leg["peak_spring_kn"].as_f64().unwrap() <= 90.0 + 1e-6,
            "{leg}"
        );
    }
    assert!(v["runs"][1]["legs"][0].get("crushed_cm").is_none());
    // The recording plots each crushable strut's crush, ending where the
    // JSON says; the passive legs have no such curve.
    let rrd = dir.path().join("honeycomb.rrd");
    common::ok(&[
        "land",
        "--vehicle",
        &file,
        "--damper",
        "crush,passive",
        "--rrd",
        rrd.to_str().unwrap(),
    ]);
    let back = common::rrd::read_rrd(&rrd);
    for leg in 0..4 {
        let curve = &back.series[&format!("/plots/crushed_m/crush/leg{leg}")];
        let last = 100.0 * curve.last().unwrap();
        let reported = crush["legs"][leg]["crushed_cm"].as_f64().unwrap();
        assert!(
            (last - reported).abs() < 1e-9,
            "leg {leg}: {last} vs {reported} cm"
        );
        assert!(
            !back
                .entities
                .contains(&format!("/plots/crushed_m/passive/leg{leg}"))
        );
    }
    for (args, says) in [
        (
            vec!["land", "--damper", "crush", "--no-rrd"],
            "[damper.crush]",
        ),
        (
            vec![
                "land",
                "--model",
                "1dof",
                "--vehicle",
                &file,
                "--damper",
                "crush",
            ],
            "--model 3d",
        ),
    ] {
        let out = common::touchdown(&args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(says), "{args:?}: {err}");
    }
}

/// A 3D campaign lands the crush law beside the passive one: each crush
/// row carries the most any strut crushed (within its stroke), the passive
/// rows leave it empty; with a nozzle on the body every row carries its
/// least clearance, under the base's. The rows read back (merge, plot)
/// take both columns.
#[test]
fn campaign_rows_carry_the_crush() {
    use touchdown::campaign;
    use touchdown::description::Campaign;
    use touchdown::model::ModelKind;
    let mut c = Campaign::load("dispersed-s2").unwrap();
    c.campaign.model = ModelKind::ThreeD;
    c.campaign.dampers = vec![DamperKind::Crush, DamperKind::Passive];
    c.vehicle.damper.crush = Some(honeycomb(&[[0.3, 60e3], [1.0, 90e3]], 0.15, 0.0));
    c.vehicle.body.as_mut().unwrap().nozzle = Some(touchdown::description::vehicle::Nozzle {
        exit_radius_m: 1.2,
        exit_below_m: 1.0,
    });
    let rows = campaign::run(&c, 0..3, &|_| {}).unwrap();
    assert_eq!(rows.len(), 6);
    for r in &rows {
        match r.damper {
            DamperKind::Crush => {
                let crushed = r.max_crushed_m.unwrap();
                assert!(crushed > 0.0 && crushed <= r.max_stroke_m, "{r:?}");
            }
            _ => assert_eq!(r.max_crushed_m, None),
        }
        assert!(r.is_landing(), "{r:?}");
        let nozzle = r.min_nozzle_clearance_m.unwrap();
        assert!(nozzle > 0.0 && nozzle < 3.2, "{r:?}");
    }
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("rows.csv");
    std::fs::write(&file, touchdown::sink::csv::campaign_rows(&rows)).unwrap();
    let back = touchdown::campaign::shard::read_rows(&file).unwrap();
    assert_eq!(back, rows);
    // The summary spreads them where a law's landings have them: the crush
    // law's most crushed is its rows' most, the passive law has none; the
    // nozzle's least clearance and how often it met the ground, for both.
    let summary = touchdown::campaign::summary::summarise(&rows).unwrap();
    for d in &summary.dampers {
        let of = |f: fn(&touchdown::campaign::LandingRow) -> Option<f64>| -> Vec<f64> {
            rows.iter()
                .filter(|r| r.damper == d.damper)
                .filter_map(f)
                .collect()
        };
        let crushed = of(|r| r.max_crushed_m);
        match d.damper {
            DamperKind::Crush => {
                let most = crushed.iter().copied().fold(0.0, f64::max);
                assert_eq!(d.max_crushed_m.unwrap().max, most);
            }
            _ => assert!(d.max_crushed_m.is_none() && crushed.is_empty()),
        }
        let clearances = of(|r| r.min_nozzle_clearance_m);
        let spread = d.min_nozzle_clearance_m.unwrap();
        let mean = clearances.iter().sum::<f64>() / clearances.len() as f64;
        assert_eq!(
            spread.max,
            clearances.iter().copied().fold(f64::MIN, f64::max)
        );
        assert!((spread.mean - mean).abs() < 1e-12, "{spread:?} vs {mean}");
        assert_eq!(d.p_nozzle_contact, Some(0.0));
    }
}
