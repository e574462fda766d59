//! A corpus of hostile inputs (issue: reliability): each is refused with
//! exit 2 and a message naming what to change and its range, or lands with
//! finite figures. Nothing is left behind by a refused run.

mod common;

use common::touchdown;

/// (arguments, what the message must name).
const REFUSED: &[(&[&str], &[&str])] = &[
    // 1-DOF RK4 past its stability limit: was 2.9e302 kN, exit 0.
    (
        &["land", "--model", "1dof", "--c-passive", "1e8", "--no-rrd"],
        &["--c-passive", "--dt", "2.5"],
    ),
    (
        &["land", "--model", "1dof", "--c-max", "3e7", "--no-rrd"],
        &["--c-max", "2.5"],
    ),
    (
        &["sweep", "--coefficients", "1e308"],
        &["--coefficients", "<= 1e9"],
    ),
    (
        &["sweep", "--coefficients", "5e8", "--dt", "0.01"],
        &["--c-passive", "2.5"],
    ),
    // A 3D strut whose foot mode needs too many steps: was a hang.
    (
        &[
            "land",
            "--leg-stiffness",
            "1e10",
            "--dt",
            "0.01",
            "--no-rrd",
        ],
        &["leg.stiffness_n_per_m", "gear.foot_mass_kg", "at most 100"],
    ),
    // Finite values no landing leg has: were null figures with exit 0.
    (
        &["land", "--leg-stiffness", "1e308", "--no-rrd"],
        &["--leg-stiffness", "<= 1e10"],
    ),
    (
        &["land", "--mass", "1e308", "--no-rrd"],
        &["--mass", "<= 1e6"],
    ),
    (
        &["land", "--ground-stiffness", "1e308", "--no-rrd"],
        &["--ground-stiffness", "<= 1e12"],
    ),
    (
        &["land", "--c-max", "1e308", "--no-rrd"],
        &["--c-max", "<= 1e9"],
    ),
    (
        &["sensitivity", "--masses", "1e308"],
        &["--masses", "<= 1e6"],
    ),
    // Negative counts: were "unexpected argument '-1'".
    (
        &["land", "--legs", "-1", "--no-rrd"],
        &["--legs", "whole number >= 0"],
    ),
    (
        &["batch", "--samples", "-1"],
        &["--samples", "whole number >= 0"],
    ),
    (&["batch", "--seed", "-1"], &["--seed", "whole number >= 0"]),
    (
        &["batch", "--threads", "-1"],
        &["--threads", "whole number >= 0"],
    ),
    (&["batch", "--shard", "-1/4"], &["--shard", "0 <= I < N"]),
    // A duration shorter than one step: was run as one 0.1 s step.
    (
        &["land", "--dt", "0.1", "--duration", "0.06", "--no-rrd"],
        &["--duration", "duration >= dt"],
    ),
];

#[test]
fn hostile_inputs_are_refused_naming_what_to_change() {
    for (args, named) in REFUSED {
        let out = touchdown(args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        for n in *named {
            assert!(err.contains(n), "{args:?}: {err:?} does not name {n}");
        }
        assert!(out.stdout.is_empty(), "{args:?}: printed a report");
    }
}

/// Just inside the 1-DOF step's limit (dt |lambda| = 2.0) the landing is
/// right: the passive spike c v0 of a 1e7 N s/m damper at 3 m/s, 30,000 kN.
#[test]
fn a_stiff_damper_inside_the_limit_lands_right() {
    let out = touchdown(&[
        "land",
        "--model",
        "1dof",
        "--damper",
        "passive",
        "--c-passive",
        "1e7",
        "--json",
        "--no-rrd",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let doc: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let total = doc["runs"][0]["peak_total_kn"].as_f64().unwrap();
    assert!((total - 30_000.0).abs() < 1e-6 * 30_000.0, "{total}");
}

/// A `land` whose `-o` cannot be written fails before it lands: no
/// recording under out/, nothing at all in the folder it ran in.
#[test]
fn a_refused_output_leaves_no_recording() {
    let cwd = tempfile::tempdir().unwrap();
    let out = common::touchdown_in(cwd.path(), &["land", "--json", "-o", "nodir/x.json"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("nodir"));
    assert_eq!(
        std::fs::read_dir(cwd.path()).unwrap().count(),
        0,
        "left something"
    );
}

/// `merge` checks each row as a fresh landing's inputs are checked, and
/// its figures finite: an edited row is refused naming the file, the row
/// and the column, never summarised into a null.
#[test]
fn merge_refuses_rows_no_landing_gives() {
    let dir = tempfile::tempdir().unwrap();
    let rows = dir.path().join("rows.csv");
    let ok = touchdown(&[
        "batch",
        "--campaign",
        "dispersed-s2",
        "--samples",
        "20",
        "-q",
        "--rows",
        rows.to_str().unwrap(),
    ]);
    assert!(
        ok.status.success(),
        "{}",
        String::from_utf8_lossy(&ok.stderr)
    );
    let text = std::fs::read_to_string(&rows).unwrap();
    let header: Vec<&str> = text.lines().next().unwrap().split(',').collect();
    let column = |name: &str| header.iter().position(|h| *h == name).unwrap();
    // Row 3 of the file (the header is line 0) with one cell replaced.
    let edited = |name: &str, value: &str| {
        let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
        let mut cells: Vec<String> = lines[3].split(',').map(str::to_string).collect();
        cells[column(name)] = value.to_string();
        lines[3] = cells.join(",");
        let path = dir.path().join(format!("{name}.csv"));
        std::fs::write(&path, lines.join("\n") + "\n").unwrap();
        path
    };
    for (name, value, named) in [
        ("peak_spring_n", "NaN", "not a finite number"),
        ("peak_total_n", "inf", "not a finite number"),
        ("max_stroke_m", "-5", "out of range"),
        ("velocity_mps", "-1e308", "out of range"),
        ("damper", "skyhook-continuous", "same laws"),
    ] {
        let path = edited(name, value);
        let out = touchdown(&["merge", path.to_str().unwrap()]);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{name} = {value}: {err}");
        assert!(err.contains(named), "{name} = {value}: {err}");
        if name != "damper" {
            assert!(err.contains("row 3") && err.contains(name), "{err}");
        }
    }
    // The file as written merges.
    let out = touchdown(&["merge", rows.to_str().unwrap()]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig::with_cases(64))]
    /// Random vehicles, dampers and scenarios inside the documented
    /// ranges, at the default step or finer: each landing is refused with
    /// a reason (a step limit) or is a landing, every figure finite and the
    /// 3D books within 1% (`LandingRun::problems` empty). Masses,
    /// stiffnesses and coefficients are drawn log-uniform; 0.5 s of landing
    /// keeps a case short (400 cases measured, 64 run). Left out: bodies
    /// lighter than their feet (under 10 kg a leg against 50 kg feet),
    /// where a 4 kg body at 88 m/s opens the books by 1.3 to 2.3%, and
    /// coarser steps (at dt = 0.1 s, 1.15% for a 4 kg body at 42 m/s): the
    /// guard reports those, and `land` exits 1 (tested below).
    #[test]
    fn in_range_inputs_land_or_are_refused(
        log_mass in 1.0f64..6.0,
        log_leg_k in 2.0f64..10.0,
        log_ground_k in 3.0f64..12.0,
        log_c in 0.0f64..9.0,
        velocity in 0.0f64..100.0,
        tilt in 0.0f64..60.0,
        mu in 0.0f64..2.0,
        log_dt in -4.0f64..-3.0,
    ) {
        use touchdown::damper::DamperKind;
        use touchdown::description::{GroundModel, Scenario, Vehicle};
        use touchdown::model::one_dof::OneDofLanding;
        use touchdown::model::three_d::{ThreeDModel, land};
        let mut v = Vehicle::load("booster").unwrap();
        v.leg.mass_kg = 10f64.powf(log_mass);
        v.leg.stiffness_n_per_m = 10f64.powf(log_leg_k);
        v.damper.passive.c_ns_per_m = 10f64.powf(log_c);
        let mut s = Scenario::nominal();
        s.surface = None;
        s.ground_stiffness_n_per_m = Some(10f64.powf(log_ground_k));
        s.velocity_mps = velocity;
        s.tilt_deg = tilt;
        s.sim.dt_s = 10f64.powf(log_dt);
        s.sim.duration_s = 0.5f64.max(s.sim.dt_s);
        for kind in [DamperKind::Mr, DamperKind::Passive] {
            let one = OneDofLanding::new(&v, &s);
            if one.check_stable(&v.damper, kind).is_ok() {
                let run = one.run(&v.damper, kind);
                proptest::prop_assert!(run.problems().is_empty(), "1-DOF {kind:?}: {:?}", run.problems());
            }
            if let Ok(model) = ThreeDModel::new(&v, &s, GroundModel::Contact, mu) {
                let (run, _) = land(&model, &v.damper, kind);
                proptest::prop_assert!(run.problems().is_empty(), "3D {kind:?}: {:?}", run.problems());
            }
        }
    }
}

/// A 1 kg-a-leg body (4 kg on the booster's 50 kg feet), nearly undamped,
/// on soft legs.
const LIGHT_BODY: [&str; 7] = [
    "land",
    "--mass",
    "1",
    "--c-passive",
    "1",
    "--leg-stiffness",
    "100",
];

/// A landing the step cannot resolve (a 4 kg body on 50 kg feet at 88 m/s,
/// a corner the ranges allow) is not printed as a landing: its books are
/// off by more than 1%, the report says NOT A LANDING and why, the JSON
/// run lists the problem, and `land` exits 1 as a failed validation does.
#[test]
fn a_landing_the_step_cannot_resolve_says_so_and_exits_1() {
    let args = [
        &LIGHT_BODY[..],
        &[
            "--ground-stiffness",
            "3.13e6",
            "--velocity",
            "88.56",
            "--tilt",
            "42.87",
            "--mu",
            "0",
            "--no-rrd",
        ],
    ]
    .concat();
    let out = touchdown(&args);
    assert_eq!(
        out.status.code(),
        Some(1),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains("NOT A LANDING: mr: the energy books are off by"),
        "{text}"
    );
    let out = touchdown(&[&args[..], &["--json"]].concat());
    assert_eq!(out.status.code(), Some(1));
    let doc: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    for run in doc["runs"].as_array().unwrap() {
        let problems = run["problems"].as_array().unwrap();
        assert!(
            problems.len() == 1 && problems[0].as_str().unwrap().contains("bound 1%"),
            "{run}"
        );
    }
    // The same vehicle at the shipped booster's speed is a landing.
    let out = touchdown(&[&LIGHT_BODY[..], &["--no-rrd", "--json"]].concat());
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stdout)
    );
}
