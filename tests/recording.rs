//! Recordings, read back with the rerun crate's own decoder
//! (`common::rrd`), not with the writer that wrote them. The official
//! Python reader reads the same files in `tests/readers.rs` (run by CI).

mod common;

use common::rrd::{Recorded, read_rrd};
use common::{ok, touchdown};
use serde_json::Value;
use std::path::Path;
use std::process::Command;

fn read_back(rrd: &Path) -> Recorded {
    read_rrd(rrd)
}

/// `touchdown land ARGS --rrd FILE`: its output and the recording read back.
fn land_recorded(args: &[&str]) -> (std::process::Output, Recorded) {
    let dir = tempfile::tempdir().unwrap();
    let rrd = dir.path().join("landing.rrd");
    let out = ok(&[&["land"], args, &["--rrd", rrd.to_str().unwrap()]].concat());
    (out, read_back(&rrd))
}

#[test]
fn a_3d_recording_reads_back() {
    let (out, back) = land_recorded(&["--legs", "4", "--tilt", "10", "--json"]);
    let doc: Value = serde_json::from_slice(&out.stdout).unwrap();
    let entities = &back.entities;
    for damper in ["mr", "passive"] {
        assert!(
            entities.contains(&format!("/world/{damper}/booster")),
            "{entities:?}"
        );
        for leg in 0..4 {
            for part in ["strut", "foot", "ground_force"] {
                let path = format!("/world/{damper}/leg{leg}/{part}");
                assert!(entities.contains(&path), "missing {path}");
            }
            let path = format!("/plots/spring_force_kN/{damper}/leg{leg}");
            assert!(entities.contains(&path), "missing {path}");
        }
        assert!(entities.contains(&format!("/plots/spring_force_kN/1dof/{damper}")));
    }
    // One row per simulated sample: a landing run until decided ends at
    // its own time, each law's at 1 ms samples from t = 0.
    for (run, damper) in doc["runs"]
        .as_array()
        .unwrap()
        .iter()
        .zip(["mr", "passive"])
    {
        let end_s = run["vehicle"]["end_s"].as_f64().unwrap();
        assert!(end_s > 3.0, "{damper}: ended at {end_s} s");
        let samples = (end_s / 1e-3).round() as usize + 1;
        for path in [
            format!("/plots/spring_force_kN/{damper}/leg0"),
            format!("/world/{damper}/booster"),
            format!("/world/{damper}/leg2/strut"),
        ] {
            assert_eq!(back.rows(&path), samples, "{path}");
        }
    }
    // A logged force equals the one in the JSON output (f64 in, f64 out).
    for (run, damper) in doc["runs"]
        .as_array()
        .unwrap()
        .iter()
        .zip(["mr", "passive"])
    {
        for leg in 0..4 {
            let logged = back.series_max(&format!("/plots/spring_force_kN/{damper}/leg{leg}"));
            let reported = run["legs"][leg]["peak_spring_kn"].as_f64().unwrap();
            assert_eq!(logged, reported, "{damper} leg {leg}");
        }
    }
}

/// Each leg is drawn in its own shade of its law's colour, the same on its
/// strut, its foot and its curves, and each foot is labelled: a reader
/// tells leg 0 from leg 2 and matches a curve to its foot. The shades are
/// the style table's (`leg_shade`), the middle leg of five the law's own.
#[test]
fn the_recording_tells_the_legs_apart() {
    use touchdown::damper::DamperKind;
    use touchdown::sink::style::{law, leg_shade};
    let (_, back) = land_recorded(&["--legs", "5", "--tilt", "10", "--duration", "0.2"]);
    for kind in [DamperKind::Mr, DamperKind::Passive] {
        let damper = kind.name();
        let mut seen = Vec::new();
        for leg in 0..5 {
            let [r, g, b] = leg_shade(law(kind).rgb, leg, 5);
            let want = u32::from_be_bytes([r, g, b, 255]);
            for path in [
                format!("/world/{damper}/leg{leg}/strut"),
                format!("/world/{damper}/leg{leg}/foot"),
                format!("/plots/spring_force_kN/{damper}/leg{leg}"),
            ] {
                assert_eq!(back.colors.get(&path), Some(&vec![want]), "{path}");
            }
            let foot = format!("/world/{damper}/leg{leg}/foot");
            assert_eq!(back.labels.get(&foot), Some(&vec![format!("leg {leg}")]));
            assert!(!seen.contains(&want), "{damper} leg {leg}: a shade twice");
            seen.push(want);
        }
        let [r, g, b] = law(kind).rgb;
        assert!(seen.contains(&u32::from_be_bytes([r, g, b, 255])));
    }
}

/// A landing on terrain records the ground it stood on, under each law's
/// landing: the heightfield as a mesh of its grid points, the rocks as
/// caps, a slope as its plane; flat ground stays the one shared plane.
#[test]
fn terrain_is_recorded_under_each_landing() {
    let root = env!("CARGO_MANIFEST_DIR");
    let crater = format!("{root}/scenarios/terrain/crater-rim.toml");
    let rock = format!("{root}/scenarios/terrain/rock-under-leg-2.toml");
    let (_, back) = land_recorded(&["--scenario", &crater, "--duration", "0.2"]);
    for damper in ["mr", "passive"] {
        let mesh = &back.statics[&format!("/world/{damper}/terrain/ground")];
        assert_eq!(mesh["Mesh3D:vertex_positions"], 65 * 65, "{mesh:?}");
        assert_eq!(mesh["Mesh3D:triangle_indices"], 2 * 64 * 64, "{mesh:?}");
    }
    assert!(!back.entities.contains("/world/ground"));
    let (_, back) = land_recorded(&["--scenario", &rock, "--duration", "0.2"]);
    let rocks = &back.statics["/world/mr/terrain/rocks"];
    assert_eq!(rocks["Ellipsoids3D:centers"], 1, "{rocks:?}");
    let plane = &back.statics["/world/passive/terrain/ground"];
    assert_eq!(plane["Mesh3D:vertex_positions"], 4, "{plane:?}");
    let (_, back) = land_recorded(&["--slope", "8", "--duration", "0.2"]);
    assert_eq!(
        back.statics["/world/mr/terrain/ground"]["Mesh3D:triangle_indices"],
        2
    );
    let (_, back) = land_recorded(&["--duration", "0.2"]);
    assert!(back.entities.contains("/world/ground"));
    assert!(!back.entities.iter().any(|e| e.contains("terrain")));
}

#[test]
fn a_1dof_recording_reads_back() {
    let dir = tempfile::tempdir().unwrap();
    let rrd = dir.path().join("one_dof.rrd");
    let out = ok(&[
        "land",
        "--model",
        "1dof",
        "--rrd",
        rrd.to_str().unwrap(),
        "--json",
    ]);
    let doc: Value = serde_json::from_slice(&out.stdout).unwrap();
    let back = read_back(&rrd);
    let total = &back.series["/plots/total_force_kN/1dof/mr"];
    assert_eq!(total.len(), 3001);
    let peak = total.iter().map(|v| v.abs()).fold(0.0, f64::max);
    assert_eq!(peak, doc["runs"][0]["peak_total_kn"].as_f64().unwrap());
}

/// A run that cannot write its recording says why, exits 2 and leaves no
/// file, finished or partial.
#[test]
fn an_unwritable_recording_leaves_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let missing = dir.path().join("no/such/folder/x.rrd");
    let out = touchdown(&["land", "--rrd", missing.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("does not exist"));
    let into_dir = touchdown(&["land", "--rrd", dir.path().to_str().unwrap()]);
    assert_eq!(into_dir.status.code(), Some(2));
    assert_eq!(
        std::fs::read_dir(dir.path()).unwrap().count(),
        0,
        "nothing left behind"
    );
}

/// `table --rrd` records every landing of Table 2, `sweep --rrd` every
/// coefficient; the logged peaks are the printed ones.
#[test]
fn table_and_sweep_record_their_landings() {
    let dir = tempfile::tempdir().unwrap();
    let rrd = dir.path().join("table.rrd");
    let out = ok(&["table", "--rrd", rrd.to_str().unwrap(), "--json"]);
    let doc: Value = serde_json::from_slice(&out.stdout).unwrap();
    let back = read_back(&rrd);
    for row in doc["scenarios"].as_array().unwrap() {
        let id = row["id"].as_str().unwrap();
        for damper in ["mr", "passive"] {
            let logged = back.series_max(&format!("/plots/spring_force_kN/{id}/{damper}"));
            let printed = row[damper]["peak_spring_kn"].as_f64().unwrap();
            assert!(
                (logged - printed).abs() <= 1e-9 * printed,
                "{id} {damper}: {logged} vs {printed}"
            );
        }
    }
    let rrd = dir.path().join("sweep.rrd");
    ok(&["sweep", "--rrd", rrd.to_str().unwrap(), "--json"]);
    let back = read_back(&rrd);
    for c in ["500", "5000", "15000", "25000", "35000", "46556"] {
        assert_eq!(
            back.rows(&format!("/plots/total_force_kN/passive/c{c}")),
            3001,
            "c = {c}"
        );
    }
    assert_eq!(back.rows("/plots/total_force_kN/mr"), 3001);
}

/// --spawn with no viewer to start says how to get one, and exits 2.
#[test]
fn spawn_without_a_viewer_says_how_to_get_one() {
    let empty = tempfile::tempdir().unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_touchdown"))
        .args(["land", "--spawn", "--duration", "0.1"])
        .env("PATH", empty.path())
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("cannot start or reach a Rerun viewer")
            && err.contains("pip install rerun-sdk==0.36.3"),
        "{err}"
    );
}

/// By default `land` records to out/<scenario>-<model>.rrd, creating out/,
/// and says so on stderr (stdout stays the report).
#[test]
fn land_records_by_default_under_out() {
    let cwd = tempfile::tempdir().unwrap();
    let out = common::touchdown_in(cwd.path(), &["land", "--scenario", "S1", "--json"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let rrd = cwd.path().join("out/S1-3d-rapier.rrd");
    assert!(rrd.is_file(), "no {}", rrd.display());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("out/S1-3d-rapier.rrd") && err.contains("rerun out/S1-3d-rapier.rrd"),
        "{err}"
    );
    serde_json::from_slice::<Value>(&out.stdout).expect("stdout is the JSON report alone");
    let entries: Vec<_> = std::fs::read_dir(cwd.path().join("out")).unwrap().collect();
    assert_eq!(entries.len(), 1, "only the recording, no temporary left");
}

/// Every law, and the MR actuation lag, records: each law's series are in
/// the file under its own name.
#[test]
fn every_law_records() {
    let dir = tempfile::tempdir().unwrap();
    let rrd = dir.path().join("laws.rrd");
    ok(&[
        "land",
        "--model",
        "1dof",
        "--damper",
        "all",
        "--mr-lag-ms",
        "15",
        "--rrd",
        rrd.to_str().unwrap(),
    ]);
    let entities = read_back(&rrd).entities;
    for law in [
        "mr",
        "passive",
        "skyhook-continuous",
        "force-limit",
        "peak-min",
    ] {
        assert!(
            entities.iter().any(|e| e.ends_with(&format!("/{law}"))),
            "{law} missing from {entities:?}"
        );
    }
}

/// Every MR device records in both models: the logged total strut force
/// peaks where the JSON report says it does (3D: each leg; 1-DOF: the leg).
#[test]
fn every_device_records_in_both_models() {
    let dir = tempfile::tempdir().unwrap();
    for model in ["3d", "1dof"] {
        for device in ["bingham", "bouc-wen", "spencer"] {
            let rrd = dir.path().join(format!("{model}-{device}.rrd"));
            let out = ok(&[
                "land",
                "--model",
                model,
                "--mr-device",
                device,
                "--damper",
                "mr",
                "--rrd",
                rrd.to_str().unwrap(),
                "--json",
            ]);
            let doc: Value = serde_json::from_slice(&out.stdout).unwrap();
            let back = read_back(&rrd);
            let legs = doc["runs"][0]["legs"].as_array().unwrap();
            assert_eq!(legs.len(), if model == "3d" { 4 } else { 1 });
            for (i, leg) in legs.iter().enumerate() {
                let path = match model {
                    "3d" => format!("/plots/total_force_kN/mr/leg{i}"),
                    _ => "/plots/total_force_kN/1dof/mr".to_string(),
                };
                let logged = back.series_max(&path);
                let reported = leg["peak_total_kn"].as_f64().unwrap();
                assert!(
                    (logged - reported).abs() < 1e-9 * reported,
                    "{model} {device} leg {i}: logged {logged} vs reported {reported} kN"
                );
            }
        }
    }
}

/// The first view a 3D recording opens with: the scene, and per law its
/// legs' spring, total and ground forces, the spring and total beside the
/// 1-DOF run of the same law; no force view draws more than five series
/// (four legs and the reference), so its legend stays small, and the
/// legend sits top right, clear of the touchdown peaks.
#[test]
fn the_blueprint_shows_each_law_beside_its_1dof_run() {
    let (_, back) = land_recorded(&["--legs", "4", "--tilt", "10"]);
    let views = back.views();
    let scene = &views["Landing (m)"];
    assert_eq!(
        (scene.class.as_str(), scene.origin.as_str()),
        ("3D", "/world")
    );
    for damper in ["mr", "passive"] {
        for (title, quantity, reference) in [
            ("Spring force k s (kN)", "spring_force_kN", true),
            ("Total strut force (kN)", "total_force_kN", true),
            ("Ground normal force (kN)", "ground_normal_kN", false),
        ] {
            let name = format!("{title}: {damper}");
            let view = views
                .get(&name)
                .unwrap_or_else(|| panic!("no view {name}: {views:?}"));
            assert_eq!(view.class, "TimeSeries");
            assert_eq!(view.origin, format!("/plots/{quantity}/{damper}"));
            let one_dof = format!("/plots/{quantity}/1dof/{damper}");
            assert_eq!(
                view.contents.contains(&format!("+ {one_dof}")),
                reference,
                "{name}"
            );
            // What the view draws: the series under its origin, and the
            // reference it adds.
            let drawn: Vec<&String> = back
                .series
                .keys()
                .filter(|e| {
                    e.starts_with(&format!("{}/", view.origin)) || (reference && **e == one_dof)
                })
                .collect();
            assert_eq!(drawn.len(), 4 + usize::from(reference), "{name}: {drawn:?}");
            // Its legend in the top right corner (Corner2D::RightTop), away
            // from the peaks of the first half second.
            assert_eq!(view.legend_corner.as_deref(), Some("2"), "{name}");
        }
    }
}

/// A booster that tips over and lies on its hull (Rapier): the recording's
/// hull series peaks at the ground's push the report gives; on the reduced
/// step, which does not model the hull, the series stays at zero.
#[test]
fn the_recording_shows_the_hull_on_the_ground() {
    for (engine, lies) in [("rapier", true), ("reduced", false)] {
        let (out, back) = land_recorded(&[
            "--tilt",
            "40",
            "--duration",
            "6",
            "--damper",
            "passive",
            "--engine",
            engine,
            "--json",
        ]);
        let doc: Value = serde_json::from_slice(&out.stdout).unwrap();
        let logged = back.series_max("/plots/vehicle/hull_ground_kN/passive");
        let vehicle = &doc["runs"][0]["vehicle"];
        match vehicle["hull_peak_force_kn"].as_f64() {
            Some(reported) if lies => {
                assert!(
                    (logged - reported).abs() < 1e-9 * reported,
                    "{logged} vs {reported}"
                );
            }
            None if !lies => {
                assert_eq!(logged, 0.0);
                assert_eq!(vehicle["hull_modelled"], false);
            }
            other => panic!("{engine}: hull peak {other:?}"),
        }
    }
}

/// The same command records the same landing (issue 25, item 11): two
/// `land --rrd` runs hold the same entities, rows, series and statics, and
/// the same views, read back with Rerun's own decoder, under the same
/// recording and blueprint ids (the blueprint's was random, each run's
/// own) and with no wall-clock `log_time`, the blueprint's included (it
/// had one). Their bytes still differ: Rerun's chunk and row ids are
/// time-based (TUIDs) and its blueprint's view and container ids random,
/// which its API does not let a writer fix (the guide says so).
#[test]
fn the_same_command_records_the_same_landing() {
    let (_, a) = land_recorded(&["--legs", "3", "--duration", "0.3"]);
    let (_, b) = land_recorded(&["--legs", "3", "--duration", "0.3"]);
    assert!(a.rows("/world/mr/booster") > 0);
    assert_eq!(a.entities, b.entities);
    assert_eq!(a.rows, b.rows);
    assert_eq!(a.series, b.series);
    assert_eq!(a.statics, b.statics);
    assert_eq!(a.views(), b.views());
    assert_eq!(a.stores, b.stores);
    assert_eq!(a.stores.len(), 2, "{:?}", a.stores);
    assert!(!a.timelines.contains("log_time"), "{:?}", a.timelines);
    assert!(a.timelines.contains("blueprint") && a.timelines.contains("sim_time"));
}

/// A mechanism gear's recording draws every strut between its two ends
/// (the primary is the leg's own line) and plots each strut's force, its
/// peak the one the JSON reports.
#[test]
fn a_cantilever_recording_draws_and_plots_every_strut() {
    let (out, back) = land_recorded(&[
        "--vehicle",
        "lm",
        "--scenario",
        "LM-VH",
        "--damper",
        "crush",
        "--duration",
        "1",
        "--json",
    ]);
    let doc: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let samples = 1001;
    for leg in 0..4 {
        for name in ["secondary-a", "secondary-b"] {
            let path = format!("/world/crush/leg{leg}/{name}");
            assert_eq!(back.rows(&path), samples, "{path}");
        }
        assert!(
            !back
                .entities
                .contains(&format!("/world/crush/leg{leg}/primary"))
        );
    }
    for strut in doc["runs"][0]["struts"].as_array().unwrap() {
        let (leg, name) = (
            strut["leg"].as_u64().unwrap(),
            strut["strut"].as_str().unwrap(),
        );
        let peak = strut["peak_force_kn"].as_f64().unwrap();
        let path = format!("/plots/strut_force_kN/crush/leg{leg}/{name}");
        assert_eq!(back.rows(&path), samples, "{path}");
        if peak > 0.0 {
            assert_eq!(back.series_max(&path), peak, "{path}");
        }
    }
}
