//! A corpus of hostile inputs (issue: reliability): each is refused with
//! exit 2 and a message naming what to change and its range, or lands with
//! finite figures. Nothing is left behind by a refused run.

mod common;

use common::touchdown;

/// The message of a refusal: `out` exited 2 (the test fails otherwise,
/// saying what it printed), its stderr.
fn refused(out: &std::process::Output) -> String {
    let err = String::from_utf8_lossy(&out.stderr).into_owned();
    assert_eq!(out.status.code(), Some(2), "{err}");
    err
}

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
    // The same leg in the 1-DOF studies: were NaN reductions and 1e301 kN
    // points with exit 0.
    (
        &["sensitivity", "--masses", "1.5,5000"],
        &["m = 1.5 kg", "2.5"],
    ),
    (
        &["pareto", "--mass", "20", "--json"],
        &["c = 120000 N s/m", "its own sweep", "2.5"],
    ),
    // Threads past any machine's: was a panic in a worker and a hang; 0
    // ran on one per core.
    (
        &[
            "batch",
            "--campaign",
            "dispersed-s2",
            "--samples",
            "2",
            "--threads",
            "100000",
        ],
        &["'100000' for '--threads", "1 <= N <= 256"],
    ),
    (
        &[
            "batch",
            "--campaign",
            "dispersed-s2",
            "--samples",
            "2",
            "--threads",
            "0",
        ],
        &["'0' for '--threads", "1 <= N <= 256"],
    ),
    // 3D inputs on the 1-DOF leg: accepted, listed as changed, ignored.
    (
        &["table", "--engine", "reduced"],
        &["--engine", "no 3D engine"],
    ),
    (
        &["table", "--soil-unloading-ratio", "3"],
        &["--soil-unloading-ratio", "not on soil", "leave it out"],
    ),
    (
        &[
            "batch",
            "--campaign",
            "dispersed-s2",
            "--samples",
            "2",
            "--engine",
            "rapier",
        ],
        &["--engine", "no 3D engine", "--model 3d"],
    ),
    (
        &[
            "land",
            "--model",
            "1dof",
            "--vehicle",
            "booster",
            "--legs",
            "6",
            "--no-rrd",
        ],
        &["--legs:", "one leg on its own"],
    ),
    (
        &[
            "land",
            "--model",
            "1dof",
            "--vehicle",
            "booster",
            "--set",
            "gear.splay_deg=10",
            "--no-rrd",
        ],
        &["gear.splay_deg", "one leg on its own"],
    ),
    (
        &[
            "land",
            "--model",
            "1dof",
            "--set",
            "ground.mu=0.2",
            "--no-rrd",
        ],
        &["ground.mu", "friction"],
    ),
    (
        &[
            "land",
            "--model",
            "1dof",
            "--set",
            "sim.engine=reduced",
            "--no-rrd",
        ],
        &["sim.engine", "3D engine"],
    ),
    // A direction with nothing to point, in 3D: ignored (1-DOF refused it).
    (
        &["land", "--slope-azimuth", "30", "--no-rrd"],
        &["--slope-azimuth", "no slope to turn", "add --slope"],
    ),
    (
        &["land", "--drift-azimuth", "30", "--no-rrd"],
        &["--drift-azimuth", "no drift to aim", "add --drift"],
    ),
    // Soil's input on the 1-DOF leg: advised a --ground-model sweep refuses.
    (
        &["sweep", "--soil-unloading-ratio", "3"],
        &[
            "--soil-unloading-ratio",
            "not on soil",
            "lands the 1-DOF leg only",
        ],
    ),
    // Inputs of laws the study commands do not land: changed nothing.
    (
        &["table", "--force-target", "1e5"],
        &["--force-target", "force-limit law", "lands mr and passive"],
    ),
    (
        &["sweep", "--c-passive", "20000"],
        &["--c-passive", "its own coefficients"],
    ),
    (
        &["sensitivity", "--zeta-sky", "0.3"],
        &["--zeta-sky", "skyhook-continuous law"],
    ),
    (
        &["validate", "--vehicle", "booster", "--legs", "6"],
        &["--legs", "one leg on its own"],
    ),
    // Two outputs on one file: the second written replaced the first.
    (
        &[
            "batch",
            "--campaign",
            "dispersed-s2",
            "--samples",
            "2",
            "--rows",
            "x.csv",
            "--arrow",
            "x.csv",
        ],
        &["--rows and --arrow are the same file"],
    ),
    (
        &[
            "land",
            "--duration",
            "1",
            "--rrd",
            "same.out",
            "--json",
            "-o",
            "./same.out",
        ],
        &["-o and --rrd are the same file", "give each its own path"],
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
        &["--legs", "is negative; allowed: 3 <= --legs <= 16"],
    ),
    (
        &["batch", "--samples", "-1"],
        &["--samples", "is negative", "1 <= --samples <= 100000000"],
    ),
    (
        &["batch", "--seed", "-1"],
        &["--seed", "is negative", "0 <= --seed"],
    ),
    (
        &["batch", "--threads", "-1"],
        &["--threads", "is negative", "1 <= N <= 256"],
    ),
    (&["batch", "--shard", "-1/4"], &["--shard", "0 <= I < N"]),
    // Past u64: was "not a whole number", then "the most is 2^64 - 1",
    // far over any flag's own range.
    (
        &["batch", "--seed", "18446744073709551616"],
        &[
            "--seed",
            "is too large",
            "0 <= --seed <= 18446744073709551615",
        ],
    ),
    (
        &[
            "batch",
            "--campaign",
            "dispersed-s2",
            "--samples",
            "18446744073709551616",
        ],
        &["--samples", "is too large", "1 <= --samples <= 100000000"],
    ),
    // Slopes: up to 45 degrees, and only where there are feet to stand on.
    (
        &["land", "--slope", "50", "--no-rrd"],
        &["--slope", "<= 45"],
    ),
    (
        &["land", "--model", "1dof", "--slope", "5", "--no-rrd"],
        &["--slope", "--model 3d"],
    ),
    // A negative number for a number flag: was "unexpected argument '-1'"
    // (only `--slope=-1` got the range).
    (
        &["land", "--slope", "-1", "--no-rrd"],
        &["--slope = -1 is out of range", "0 <= --slope <= 45"],
    ),
    (
        &["land", "--drift-azimuth", "-400", "--no-rrd"],
        &["--drift-azimuth = -400"],
    ),
    // A missing heightfield named by the flag is the working directory's:
    // was explained as relative to a scenario file.
    (
        &["land", "--heightfield", "nothere.heights.toml", "--no-rrd"],
        &[
            "--heightfield nothere.heights.toml: no such file",
            "working directory",
            "nothere.heights.toml)",
        ],
    ),
    // A command with no 3D model says so: was "land with --model 3d", a
    // flag it has not got.
    (
        &["sweep", "--drift", "1"],
        &[
            "drift_mps (--drift)",
            "`touchdown sweep` lands the 1-DOF leg only: leave it out",
        ],
    ),
    (
        &["plot", "--slope", "3", "--out", "never-made"],
        &[
            "--slope",
            "`touchdown plot` lands the 1-DOF leg only: leave the slope out",
        ],
    ),
    (
        &["sensitivity", "--ground-model", "soil"],
        &["soil", "`touchdown sensitivity` lands the 1-DOF leg only"],
    ),
    // Inputs the 1-DOF leg has no place for: were listed as changed and
    // ignored, exit 0.
    (
        &["land", "--model", "1dof", "--drift", "2", "--no-rrd"],
        &["drift_mps (--drift)", "not sideways", "--model 3d"],
    ),
    (
        &[
            "land",
            "--model",
            "1dof",
            "--drift-azimuth",
            "20",
            "--no-rrd",
        ],
        &["--drift-azimuth", "--model 3d"],
    ),
    (
        &["land", "--model", "1dof", "--mu", "0.3", "--no-rrd"],
        &["mu (--mu)", "no friction"],
    ),
    (
        &[
            "land",
            "--model",
            "1dof",
            "--tilt-azimuth",
            "30",
            "--no-rrd",
        ],
        &["--tilt-azimuth", "v0 = v cos(tilt)"],
    ),
    (
        &[
            "land",
            "--model",
            "1dof",
            "--slope-azimuth",
            "30",
            "--no-rrd",
        ],
        &["--slope-azimuth", "flat ground"],
    ),
    (
        &[
            "land",
            "--model",
            "1dof",
            "--ground-model",
            "contact",
            "--no-rrd",
        ],
        &["\"contact\"", "`series`"],
    ),
    (
        &["land", "--model", "1dof", "--engine", "reduced", "--no-rrd"],
        &["--engine", "no 3D engine"],
    ),
    // The soil's ratio off soil: was listed as changed and ignored.
    (
        &["land", "--soil-unloading-ratio", "3", "--no-rrd"],
        &["--soil-unloading-ratio", "`contact`", "--ground-model soil"],
    ),
    // The same through --set: the flat [ground] took it and ignored it.
    (
        &["land", "--set", "ground.soil_unloading_ratio=3", "--no-rrd"],
        &[
            "ground.soil_unloading_ratio is a soil ground's",
            "`contact`",
            "model = \"soil\"",
        ],
    ),
    // A duration shorter than one step: was run as one 0.1 s step.
    (
        &["land", "--dt", "0.1", "--duration", "0.06", "--no-rrd"],
        &["--duration", "duration >= dt"],
    ),
    // A direction with nothing to turn: the tilt's (as the slope's and
    // the drift's were) was accepted, listed as changed and ignored.
    (
        &[
            "land",
            "--tilt-azimuth",
            "30",
            "--duration",
            "0.5",
            "--no-rrd",
        ],
        &["--tilt-azimuth", "no tilt to aim", "--tilt"],
    ),
    // --legs on a 1-DOF-only command: advised --vehicle booster, which the
    // command then refuses too.
    (
        &["sweep", "--legs", "4"],
        &["--legs", "1-DOF leg", "touchdown land"],
    ),
    // A c_min over the c_max zeta sizes: was clamped to c_max = c_min, a
    // device that never switches landed as the MR law, exit 0. The least
    // zeta it names is c_min / c_max of the given: 0.85 x 1e5 / 42723.
    (
        &["land", "--model", "1dof", "--c-min", "1e5", "--no-rrd"],
        &[
            "the mr law runs on the MR device",
            "= 42723 N s/m",
            "--zeta) to 1.990",
            "--c-min",
        ],
    ),
    (
        &["land", "--c-min", "1e6", "--duration", "0.5", "--no-rrd"],
        &["= 42723 N s/m", "lower --c-min to 42723"],
    ),
    (
        &[
            "land", "--model", "1dof", "--zeta", "0.005", "--damper", "all", "--no-rrd",
        ],
        &["= 251.3 N s/m", "--zeta) to 0.009948"],
    ),
    // A 3D part set on a 1-DOF leg: was the gear parser's "missing field
    // `legs`".
    (
        &[
            "land",
            "--model",
            "1dof",
            "--set",
            "gear.splay_deg=20",
            "--no-rrd",
        ],
        &["--set gear.splay_deg", "has no [gear]", "1-DOF leg"],
    ),
    // The series ground's damping: was listed as changed and ignored.
    (
        &[
            "land",
            "--ground-model",
            "series",
            "--set",
            "ground.damping_ratio=0.3",
            "--no-rrd",
        ],
        &[
            "ground.damping_ratio",
            "`series`",
            "--ground-model contact or soil",
        ],
    ),
    (
        &[
            "land",
            "--model",
            "1dof",
            "--set",
            "ground.damping_ratio=0.3",
            "--no-rrd",
        ],
        &["ground.damping_ratio", "foot ground"],
    ),
    // validate on legs its bounds cannot speak for: the static check's
    // fixed 40 s failed to settle them, or RK4 at 1 ms ran past where its
    // fourth-order error describes it, and validate said "FAIL" of the
    // integrator (exit 1).
    (
        &["validate", "--leg-stiffness", "1e10"],
        &["rate x dt <= 0.1", "1414 /s", "--leg-stiffness"],
    ),
    (
        &["validate", "--c-passive", "0"],
        &["--c-passive", "never come", "50262 N s/m"],
    ),
    // An explicit c_max too fast: advised --zeta, which it overrides.
    (
        &["validate", "--c-max", "1e6"],
        &["the MR c_max on k_eff", "a lower --c-max"],
    ),
    // Inputs of laws land does not land here: listed as changed, ignored.
    (
        &["land", "--damper", "passive", "--c-min", "1e5", "--no-rrd"],
        &["--c-min", "the MR device", "lands passive"],
    ),
    (
        &["land", "--damper", "mr", "--c-passive", "2000", "--no-rrd"],
        &["--c-passive", "passive law", "lands mr"],
    ),
    // An input the landing has not got was "unknown field" of the
    // scenario's TOML; an unknown key listed the scenario's keys only.
    (
        &["land", "--set", "soil_unloading_ratio=3", "--no-rrd"],
        &[
            "--set soil_unloading_ratio",
            "has no soil_unloading_ratio",
            "--ground-model soil",
        ],
    ),
    (
        &["land", "--set", "nosuch.key=1", "--no-rrd"],
        &[
            "unknown field `nosuch`",
            "under leg., body., gear., ground., damper.",
        ],
    ),
    // Past 2^64 a count named "a whole number >= 0", not its flag's range.
    (
        &[
            "batch",
            "--campaign",
            "dispersed-s2",
            "--threads",
            "18446744073709551616",
        ],
        &["is too large", "1 <= N <= 256"],
    ),
    (
        &["land", "--legs", "99999999999999999999", "--no-rrd"],
        &["is too large", "3 <= --legs <= 16"],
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
        // Commands that land the 1-DOF leg only have no --model to advise.
        if ["sweep", "plot", "sensitivity"].contains(&args[0]) {
            assert!(
                !err.contains("--model"),
                "{args:?}: {err:?} advises a missing flag"
            );
        }
        assert!(out.stdout.is_empty(), "{args:?}: printed a report");
    }
}

/// A 1-DOF campaign whose draws include a leg RK4 cannot step (a 1 to 2
/// kg leg on the booster's spring) and the study's figures of a 10 kg leg
/// are refused, the sample and its draw named, before anything is
/// written: they printed inf, NaN and 300-digit kN (exit 1 and 0).
#[test]
fn a_1dof_study_of_a_leg_rk4_cannot_step_is_refused() {
    let cwd = tempfile::tempdir().unwrap();
    common::write_file(
        cwd.path(),
        "light.toml",
        "name = \"light\"\nvehicle = \"booster\"\nscenario = \"S2\"\nmodel = \"1dof\"\n\
         samples = 4\nseed = 1\n[dispersions]\n\
         mass_kg = { dist = \"uniform\", min = 1.0, max = 2.0 }\n",
    );
    let out = common::touchdown_in(
        cwd.path(),
        &[
            "batch",
            "--campaign",
            "light.toml",
            "-q",
            "--rows",
            "rows.csv",
        ],
    );
    let err = refused(&out);
    for named in [
        "sample ",
        "campaign light",
        "RK4",
        "mass_kg = 1.",
        "dispersion",
    ] {
        assert!(err.contains(named), "{err:?} does not name {named}");
    }
    // Failures spread over eight chunks of samples: the first is named,
    // whatever the threads (was whichever a worker found first).
    common::write_file(
        cwd.path(),
        "spread.toml",
        "name = \"spread\"\nvehicle = \"booster\"\nscenario = \"S2\"\nmodel = \"1dof\"\n\
         samples = 2048\nseed = 7\n[dispersions]\n\
         mass_kg = { dist = \"uniform\", min = 1.0, max = 1000.0 }\n",
    );
    let refusal = |threads: &str| {
        let out = common::touchdown_in(
            cwd.path(),
            &[
                "batch",
                "--campaign",
                "spread.toml",
                "-q",
                "--threads",
                threads,
            ],
        );
        assert_eq!(out.status.code(), Some(2));
        String::from_utf8_lossy(&out.stderr).into_owned()
    };
    let first = refusal("1");
    for threads in ["2", "2", "3"] {
        assert_eq!(refusal(threads), first, "--threads {threads}");
    }
    let out = common::touchdown_in(cwd.path(), &["plot", "--mass", "10", "--out", "figs"]);
    let err = refused(&out);
    assert!(
        err.contains("c = 35000 N s/m") && err.contains("m = 10 kg"),
        "{err}"
    );
    let left: Vec<_> = std::fs::read_dir(cwd.path())
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    left.iter()
        .for_each(|f| assert!(f.to_string_lossy().ends_with(".toml"), "{f:?} left behind"));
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
    let text = common::batch_rows(&rows, 20, &[]);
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
    // A fixed seed: the same 64 cases on every run, so that CI is
    // repeatable; explore with PROPTEST_CASES and another seed here (wider
    // runs find the corners the comment below lists, and 1.6% books for a
    // 17 t leg at 52 m/s on 5e11 N/m ground and a 100 N/m strut).
    #![proptest_config(proptest::prelude::ProptestConfig {
        cases: 64,
        rng_seed: proptest::test_runner::RngSeed::Fixed(2026),
        ..proptest::prelude::ProptestConfig::default()
    })]
    /// Random vehicles, dampers and scenarios inside the documented
    /// ranges, at the default step or finer: each landing is refused with
    /// a reason (a step limit) or is a landing, every figure finite and the
    /// 3D books within 1% (`LandingRun::problems` empty), and in 3D the
    /// same figures on flat ground raised by any height on the reduced step
    /// (the legs' as a set, to 1% of the landing's largest). Masses,
    /// stiffnesses and coefficients are drawn log-uniform; 0.5 s of landing
    /// keeps a case short (400 cases measured, 64 run). Left out: bodies
    /// lighter than their feet (under 50 kg a leg against 50 kg feet: a
    /// 24 kg leg on a stiff strut at 54 deg opens the books by 1.4%),
    /// where a 4 kg body at 88 m/s opens the books by 1.3 to 2.3%, and
    /// coarser steps (at dt = 0.1 s, 1.15% for a 4 kg body at 42 m/s): the
    /// guard reports those, and `land` exits 1 (tested below). On Rapier,
    /// bodies of 100 kg a leg and up, struts of 10 kN/m and up, ground up
    /// to 3e9 N/m (190 t a leg at mu 2 opens its books by 1.6% on 9e9), at
    /// up to 20 m/s (its measured range;
    /// docs/guide/three-d.md): its strut step takes
    /// the body to move on over a step as it did over the last one, which
    /// a body not much heavier than its feet does not (10 kg a leg on stiff
    /// ground opens its books by 2%), nor one stopped in a step by its end
    /// stops on ground past 1e10 N/m (600 t at 68 m/s on a 100 N/m strut:
    /// 7%; 200 t at 20 m/s on 2e11 N/m: 2.4%): the guard reports those.
    #[test]
    fn in_range_inputs_land_or_are_refused(
        log_mass in 1.7f64..6.0,
        log_leg_k in 2.0f64..10.0,
        log_ground_k in 3.0f64..12.0,
        log_c in 0.0f64..9.0,
        velocity in 0.0f64..100.0,
        tilt in 0.0f64..60.0,
        mu in 0.0f64..2.0,
        log_dt in -4.0f64..-3.0,
        raise in -100.0f64..1e4,
    ) {
        use touchdown::damper::DamperKind;
        use touchdown::description::{EngineKind, GroundModel, Scenario, Vehicle};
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
        s.sim.duration_s = Some(0.5f64.max(s.sim.dt_s));
        for kind in [DamperKind::Mr, DamperKind::Passive] {
            let one = OneDofLanding::new(&v, &s);
            if one.check_stable(&v.damper, kind).is_ok() {
                let run = one.run(&v.damper, kind);
                proptest::prop_assert!(run.problems().is_empty(), "1-DOF {kind:?}: {:?}", run.problems());
            }
            for engine in EngineKind::ALL {
                let rapier_range =
                    log_mass >= 2.0 && log_leg_k >= 4.0 && log_ground_k <= 9.5 && velocity <= 20.0;
                if engine == EngineKind::Rapier && !rapier_range {
                    continue;
                }
                s.sim.engine = engine;
                if let Ok(model) = ThreeDModel::new(&v, &s, GroundModel::Contact, mu) {
                    let (run, _) = land(&model, &v.damper, kind);
                    proptest::prop_assert!(run.problems().is_empty(), "3D {engine} {kind:?}: {:?}", run.problems());
                }
                // The same ground raised by any height moves no figure (the
                // books' datum: issue 25, item 1): a flat grid at 0 and at
                // `raise`, wide enough for 0.5 s at 100 m/s, under the MR law.
                // On the reduced step only: Rapier in the corners of its
                // range is ill-conditioned (a 320 t leg sinking into 1.4e5
                // N/m ground at 16 m/s: strokes 2 to 4 mm moved 7% by any
                // rounding), and raising_or_lowering_the_ground_changes_no_figure
                // (tests/terrain.rs) holds it on the booster.
                if kind == DamperKind::Mr && engine == EngineKind::Reduced {
                    let on_flat = |z: f64| {
                        let mut at = s.clone();
                        at.terrain.heightfield = Some(format!("flat at {z} m"));
                        at.terrain.grid = Some(std::sync::Arc::new(
                            touchdown::description::terrain::Heightfield {
                                spacing_m: 5.0,
                                origin_m: Some([-100.0, -100.0]),
                                heights_m: vec![vec![z; 41]; 41],
                            },
                        ));
                        ThreeDModel::new(&v, &at, GroundModel::Contact, mu)
                            .map(|m| land(&m, &v.damper, kind).0)
                    };
                    if let (Ok(low), Ok(high)) = (on_flat(0.0), on_flat(raise)) {
                        proptest::prop_assert!(high.problems().is_empty(), "3D {engine} at {raise} m: {:?}", high.problems());
                        // Rounding is not translation-invariant, and where the
                        // landing is ill-conditioned it decides the answer: at
                        // 1e4 m a position carries 2e-12 m. Mirror-image legs
                        // on a slipping, stiff ground trade places as rounding
                        // breaks the tie (a 400 kg leg at mu 1.45 on 7e9 N/m
                        // ground: legs 1 and 3 at 680 and 607 N, or 607 and
                        // 680, or both 659, as the ground is 0, 100 or 10 m
                        // up), so the legs' figures are compared as sets,
                        // sorted; what is left is 0.5% of the landing's
                        // largest. A datum in the physics shows far past that
                        // (the books read 1325% before).
                        let tolerance = 1e-2;
                        // Each figure against the landing's largest (a leg
                        // barely loaded is judged on the landing's scale),
                        // and under the leg's weight or a millimetre, rounding.
                        let weight = v.leg.mass_kg * 9.81;
                        let sorted = |r: &touchdown::model::LandingRun, f: fn(&touchdown::metrics::LegMetrics) -> f64| {
                            let mut v: Vec<f64> = r.legs.iter().map(f).collect();
                            v.sort_by(f64::total_cmp);
                            v
                        };
                        type Figure = fn(&touchdown::metrics::LegMetrics) -> f64;
                        let figures: [(&str, Figure, f64); 3] = [
                            ("peak spring", |l| l.peak_spring_n, weight),
                            ("peak total", |l| l.peak_total_n, weight),
                            ("stroke", |l| l.max_stroke_m, 1e-3),
                        ];
                        for (what, f, floor) in figures {
                            let (a, b) = (sorted(&high, f), sorted(&low, f));
                            let scale = a.iter().chain(&b).map(|x| x.abs()).fold(floor, f64::max);
                            for (x, y) in a.iter().zip(&b) {
                                proptest::prop_assert!(
                                    (x - y).abs() <= tolerance * scale,
                                    "3D {engine}, ground at {raise} m: {what}s {a:?} against {b:?}"
                                );
                            }
                        }
                    }
                }
            }
        }
    }
}

/// A 1 kg-a-leg body (4 kg on the booster's 50 kg feet), nearly undamped,
/// on soft legs (its MR c_min at 1 N s/m, under the 17 its zeta sizes).
/// On the reduced step: these are its corners (the guard and its report
/// are the engines' shared loop's).
const LIGHT_BODY: [&str; 11] = [
    "land",
    "--engine",
    "reduced",
    "--mass",
    "1",
    "--c-passive",
    "1",
    "--leg-stiffness",
    "100",
    "--c-min",
    "1",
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

/// A one-line file of a megabyte is not quoted back whole: the message
/// names the line and column and shows an excerpt around the error.
#[test]
fn a_long_line_is_quoted_as_an_excerpt() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("long.toml");
    let line = format!("name = \"booster\" {}", "x".repeat(1_000_000));
    std::fs::write(&path, &line).unwrap();
    let out = touchdown(&["land", "--vehicle", path.to_str().unwrap(), "--no-rrd"]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{}", &err[..err.len().min(500)]);
    assert!(err.len() < 1000, "{} bytes of message", err.len());
    assert!(
        err.contains("line 1, column 18") && err.contains("excerpt") && err.contains("booster"),
        "{err}"
    );
}

/// A file named `out` where the recordings go by default is named, with
/// the ways round it; nothing is written.
#[test]
fn a_file_named_out_is_explained() {
    let cwd = tempfile::tempdir().unwrap();
    std::fs::write(cwd.path().join("out"), b"mine").unwrap();
    let out = common::touchdown_in(cwd.path(), &["land", "--model", "1dof"]);
    let err = refused(&out);
    assert!(
        err.contains("it is a file") && err.contains("--rrd PATH") && err.contains("--no-rrd"),
        "{err}"
    );
    assert_eq!(std::fs::read(cwd.path().join("out")).unwrap(), b"mine");
    assert_eq!(std::fs::read_dir(cwd.path()).unwrap().count(), 1);
}

/// What a cut-short, edited or mistaken rows file looks like to `merge`:
/// each named for what it is.
#[test]
fn merge_says_what_is_wrong_with_a_file() {
    let dir = tempfile::tempdir().unwrap();
    let rows = dir.path().join("rows.csv");
    let text = common::batch_rows(&rows, 10, &[]);
    let lines: Vec<&str> = text.lines().collect();
    let write = |name: &str, lines: &[&str]| {
        let path = dir.path().join(name);
        std::fs::write(&path, lines.join("\n") + "\n").unwrap();
        path
    };
    // The last line lost (a run stopped, a full disk): sample 9 has one of
    // its two landings.
    let cut = write("cut.csv", &lines[..lines.len() - 1]);
    // A sample index past the campaign's 10.
    let past_line = lines[lines.len() - 1].replacen(",9,", ",10,", 1);
    let past = write("past.csv", &[&lines[..], &[past_line.as_str()]].concat());
    for (path, named) in [
        (&cut, "sample 9 has 1 of its 2 landings"),
        (
            &past,
            "sample 10 is past the end of a campaign of 10 samples",
        ),
        (&dir.path().to_path_buf(), "it is a folder"),
    ] {
        let out = touchdown(&["merge", path.to_str().unwrap()]);
        let err = refused(&out);
        assert!(err.contains(named), "{err}");
    }
}

/// SIGINT while a recording is being written: the run exits as
/// interrupted (130) and leaves nothing behind.
#[cfg(target_os = "linux")]
#[test]
fn an_interrupted_run_leaves_nothing_behind() {
    let dir = tempfile::tempdir().unwrap();
    // An hour of 1-DOF landing: seconds of recording to interrupt.
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_touchdown"))
        .args(["land", "--model", "1dof", "--duration", "3600"])
        .args(["--rrd", "long.rrd"])
        .current_dir(dir.path())
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let started = std::time::Instant::now();
    let temporary = || {
        std::fs::read_dir(dir.path())
            .unwrap()
            .flatten()
            .any(|e| e.file_name().to_string_lossy().ends_with(".tmp"))
    };
    while !temporary() {
        assert!(
            started.elapsed().as_secs() < 120,
            "no temporary appeared in 2 minutes"
        );
        if let Some(status) = child.try_wait().unwrap() {
            let mut err = String::new();
            std::io::Read::read_to_string(&mut child.stderr.take().unwrap(), &mut err).unwrap();
            panic!("finished before it could be interrupted: {status}: {err}");
        }
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    let killed = std::process::Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(killed.success());
    let status = child.wait().unwrap();
    assert_eq!(status.code(), Some(130), "{status}");
    let left: Vec<_> = std::fs::read_dir(dir.path()).unwrap().flatten().collect();
    assert!(left.is_empty(), "left {left:?}");
}

/// Under an address-space limit (`ulimit -v`, 1 GiB) a long landing is
/// refused before it starts, naming the limit (issue 25, item 8: it passed
/// the check, which read only free memory, and aborted an allocation with
/// exit 134); a short one still lands.
#[cfg(target_os = "linux")]
#[test]
fn a_landing_past_the_address_space_limit_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let limited = |duration: &str| {
        under_limit(
            dir.path(),
            1_048_576,
            &format!("land --duration {duration} --no-rrd"),
        )
    };
    let long = limited("600");
    let err = refused(&long);
    assert!(
        err.contains("address-space limit, ulimit -v") && err.contains("--duration"),
        "{err}"
    );
    let short = limited("3");
    assert!(
        short.status.success(),
        "{}",
        String::from_utf8_lossy(&short.stderr)
    );
}

/// `touchdown ARGS` in `dir` under an address-space limit of `kib` KiB.
#[cfg(target_os = "linux")]
fn under_limit(dir: &std::path::Path, kib: u32, args: &str) -> std::process::Output {
    let bin = env!("CARGO_BIN_EXE_touchdown");
    std::process::Command::new("sh")
        .current_dir(dir)
        .arg("-c")
        .arg(format!("ulimit -v {kib} && exec {bin} {args}"))
        .output()
        .unwrap()
}

/// Under 400 MB of address space (`ulimit -v 400000`): what would abort
/// (exit 134, measured with the checks off) is refused, naming what to
/// change, and what fits lands. Each thread's allocator arena reserved 64
/// MB, so landings far inside the limit aborted by how their threads raced
/// (a 2 s landing of every law recorded, every time; a 16 s one of one law
/// in three runs; a campaign on 8 threads past 30,000 samples): under a
/// limit there is now one arena, and those land. A heightfield file whose
/// TOML parse would not fit (a 4096 x 4096 grid's took 4.2 GB, no check) is
/// refused too.
#[cfg(target_os = "linux")]
#[test]
fn a_recording_or_a_heightfield_past_the_address_space_limit_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let limited = |kib: u32, args: &str| under_limit(dir.path(), kib, &format!("land {args}"));
    let lands = |out: std::process::Output| {
        assert!(
            out.status.success(),
            "{:?}: {}",
            out.status,
            String::from_utf8_lossy(&out.stderr)
        )
    };
    // One law recorded aborts at 160 s with the check off, lands 120 s.
    let err = refused(&limited(400_000, "--duration 160 --rrd long.rrd"));
    assert!(
        err.contains("160001 samples") && err.contains("ulimit -v"),
        "{err}"
    );
    lands(limited(400_000, "--duration 45 --rrd long.rrd"));
    lands(limited(400_000, "--damper all --duration 2 --rrd all.rrd"));
    // A campaign's rows, gathered until written: 300,000 samples abort
    // gathering them, on 2 threads or 8; 50,000 land on 8.
    let rows = |samples: &str, threads: &str| {
        under_limit(
            dir.path(),
            400_000,
            &format!("batch --campaign dispersed-s2 --samples {samples} --threads {threads} -q"),
        )
    };
    let err = refused(&rows("300000", "2"));
    assert!(
        err.contains("600000 landings' rows") && err.contains("--shard"),
        "{err}"
    );
    lands(rows("50000", "8"));
    // Under 1 GB, 700,000 samples aborted gathering their rows (exit 134;
    // the check took 500 B a landing, fitted under 400 MB only).
    let err = refused(&under_limit(
        dir.path(),
        1_000_000,
        "batch --campaign dispersed-s2 --samples 700000 -q",
    ));
    assert!(err.contains("1400000 landings' rows"), "{err}");
    let leftovers: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .filter(|name| name.ends_with(".tmp"))
        .collect();
    assert!(leftovers.is_empty(), "{leftovers:?}");
    let row = vec!["0.1234"; 1024].join(", ");
    let rows = vec![format!("[{row}]"); 1024].join(",\n");
    common::write_file(
        dir.path(),
        "grid.heights.toml",
        &format!("spacing_m = 0.01\nheights_m = [\n{rows}\n]\n"),
    );
    common::write_file(
        dir.path(),
        "grid.toml",
        "id = \"grid\"\nname = \"grid\"\nvelocity_mps = 3.0\nsurface = \"medium\"\n\
         [terrain]\nheightfield = \"grid.heights.toml\"\n[sim]\ndt_s = 0.001\n",
    );
    let grid = limited(
        400_000,
        "--scenario grid.toml --set gear.splay_deg=25 --duration 0.1 --no-rrd",
    );
    let err = refused(&grid);
    assert!(
        err.contains("its 1048576 heights take about 315 MB") && err.contains("ulimit -v"),
        "{err}"
    );
}

/// The first line `touchdown ARGS` writes on stderr, the run then stopped
/// (long work says how long before it starts).
fn first_stderr_line(args: &[&str]) -> String {
    use std::io::BufRead;
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_touchdown"))
        .args(args)
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let mut line = String::new();
    std::io::BufReader::new(child.stderr.take().unwrap())
        .read_line(&mut line)
        .unwrap();
    child.kill().unwrap();
    child.wait().unwrap();
    line
}

/// Long work says how long before it starts, on stderr even with -q
/// (issue 25, item 9: a 10^8-sample batch started silently); short work
/// says nothing.
#[test]
fn long_work_says_how_long_first() {
    let line = first_stderr_line(&[
        "batch",
        "--campaign",
        "dispersed-s2",
        "--samples",
        "100000000",
        "-q",
        "--rows",
        "/dev/null",
        "--threads",
        "2",
    ]);
    // 2 x 10^8 landings of 3,000 steps at ~10 ns: about 50 min on 2.
    assert!(
        line.starts_with("batch dispersed-s2: 200000000 landings, about ")
            && line.contains("on 2 threads")
            && line.contains("--shard"),
        "{line}"
    );
    // A long landing past its touchdown: its steps at rest cost about
    // twice a landing's (600 s of both laws took 11.5 to 20 s, and said
    // nothing).
    let line = first_stderr_line(&["land", "--duration", "600", "--no-rrd"]);
    assert!(line.starts_with("land: 2 landings, about "), "{line}");
    let short = touchdown(&[
        "batch",
        "--campaign",
        "dispersed-s2",
        "--samples",
        "50",
        "-q",
    ]);
    assert!(
        short.status.success() && short.stderr.is_empty(),
        "{}",
        String::from_utf8_lossy(&short.stderr)
    );
}

/// A run's outputs land together or not at all (issue 25, item 8): a plot
/// that cannot be written took the rows file and the first SVG with it
/// before; and the plot folder is made only when its plots are ready, so an
/// interrupted envelope leaves no empty folder.
#[test]
fn a_failing_or_interrupted_plot_leaves_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let envelope = common::write_file(
        dir.path(),
        "small.toml",
        "name = \"small\"\nvehicle = \"booster\"\nscenario = \"S2\"\ndampers = [\"mr\"]\n\
         duration_s = 1.0\nengine = \"reduced\"\n\
         [x]\ninput = \"slope_deg\"\nfrom = 0.0\nto = 10.0\nsteps = 2\n\
         [y]\ninput = \"drift_mps\"\nfrom = 0.0\nto = 1.0\nsteps = 2\n\
         [boundary]\nalong = \"x\"\niterations = 1\n",
    );
    // The second of the four maps cannot be written: a folder has its name.
    let plots = dir.path().join("plots");
    std::fs::create_dir_all(plots.join("envelope-small-spring.svg")).unwrap();
    let rows = dir.path().join("rows.csv");
    let out = touchdown(&[
        "envelope",
        "--envelope",
        &envelope,
        "--rows",
        rows.to_str().unwrap(),
        "--plot",
        plots.to_str().unwrap(),
        "-q",
    ]);
    assert_eq!(
        out.status.code(),
        Some(2),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(!rows.exists(), "the rows file was left");
    let left: Vec<_> = std::fs::read_dir(&plots)
        .unwrap()
        .flatten()
        .map(|e| e.file_name())
        .collect();
    assert_eq!(left, ["envelope-small-spring.svg"], "plots left");
    // A campaign's rows and Arrow file: both or neither.
    std::fs::create_dir(dir.path().join("taken.arrow")).unwrap();
    let out = touchdown(&[
        "batch",
        "--campaign",
        "dispersed-s2",
        "--samples",
        "4",
        "-q",
        "--rows",
        rows.to_str().unwrap(),
        "--arrow",
        dir.path().join("taken.arrow").to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(!rows.exists(), "the rows file was left");

    // Interrupted while landing: no plot folder made yet, nothing left.
    let work = tempfile::tempdir().unwrap();
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_touchdown"))
        .args(["envelope", "--envelope", "slope-drift", "--threads", "1"])
        .args(["--plot", "maps/today", "--rows", "rows.csv", "-q"])
        .current_dir(work.path())
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    std::thread::sleep(std::time::Duration::from_millis(1500));
    assert!(
        child.try_wait().unwrap().is_none(),
        "the envelope finished in 1.5 s"
    );
    assert!(
        !work.path().join("maps").exists(),
        "the plot folder was made before its plots"
    );
    std::process::Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert_eq!(child.wait().unwrap().code(), Some(130));
    let left: Vec<_> = std::fs::read_dir(work.path()).unwrap().flatten().collect();
    assert!(left.is_empty(), "left {left:?}");
}

/// A disk that fills while an output is written (a 64 KiB tmpfs; mounting
/// one needs root, which CI has): the error says so, and nothing is left.
#[cfg(target_os = "linux")]
#[test]
fn a_full_disk_says_so_and_leaves_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let disk = dir.path().join("disk");
    std::fs::create_dir(&disk).unwrap();
    let mounted = std::process::Command::new("mount")
        .args(["-t", "tmpfs", "-o", "size=64k", "tmpfs"])
        .arg(&disk)
        .output();
    if !mounted.is_ok_and(|o| o.status.success()) {
        eprintln!("skipped: mounting a tmpfs needs root");
        return;
    }
    let recording = disk.join("x.rrd");
    let table = disk.join("x.csv");
    let runs = [
        touchdown(&["land", "--rrd", recording.to_str().unwrap()]),
        touchdown(&["land", "--no-rrd", "--csv", "-o", table.to_str().unwrap()]),
    ];
    let left = std::fs::read_dir(&disk).unwrap().count();
    let _ = std::process::Command::new("umount").arg(&disk).status();
    for out in runs {
        let err = refused(&out);
        assert!(err.contains("No space left on device"), "{err}");
    }
    assert_eq!(left, 0, "left files on the full disk");
}

/// A landing whose samples would not fit in memory is refused before it
/// starts, saying how much it needs (an hour at 0.1 ms: 36 million frames
/// of two landings, tens of GB).
#[test]
fn a_landing_too_long_for_memory_is_refused() {
    let out = touchdown(&["land", "--dt", "1e-4", "--duration", "3600", "--no-rrd"]);
    let err = refused(&out);
    assert!(
        err.contains("36000001 samples") && err.contains("GB of memory") && err.contains("free"),
        "{err}"
    );
}

/// At 20 m/s no force stops the study's leg in 1.5 m: the
/// peak-minimising law says its stroke ran past the limit, never that it
/// held the target it chased up.
#[test]
fn peak_min_says_when_its_stroke_limit_cannot_hold() {
    let out = touchdown(&[
        "land",
        "--model",
        "1dof",
        "--damper",
        "peak-min",
        "--velocity",
        "20",
        "--no-rrd",
    ]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        text.contains("past its 150.0 cm limit") && !text.contains("at or under"),
        "{text}"
    );
    // At the shipped speed it holds: the stroke within the limit.
    let out = touchdown(&[
        "land", "--model", "1dof", "--damper", "peak-min", "--no-rrd", "--json",
    ]);
    let doc: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let run = &doc["runs"][0];
    assert_eq!(run["stroke_limit_cm"].as_f64(), Some(150.0));
    assert!(run["max_disp_cm"].as_f64().unwrap() <= 150.0, "{run}");
}

/// A campaign of landings the step cannot resolve (the light body of the
/// guard test above, dispersed a little): each such row says why, the
/// summary lists the samples and leaves them out of its figures, and
/// `batch` and `merge` exit 1 as `land` does.
#[test]
fn a_campaign_says_which_samples_are_not_landings() {
    let dir = tempfile::tempdir().unwrap();
    let booster = std::fs::read_to_string(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("vehicles/booster.toml"),
    )
    .unwrap()
    .replace("mass_kg = 5000.0", "mass_kg = 1.0")
    .replace("stiffness_n_per_m = 150000.0", "stiffness_n_per_m = 100.0")
    .replace("c_ns_per_m = 15000.0", "c_ns_per_m = 1.0");
    std::fs::write(dir.path().join("light.toml"), booster).unwrap();
    let campaign = dir.path().join("light-campaign.toml");
    std::fs::write(
        &campaign,
        r#"name = "light"
description = "a 4 kg body on 50 kg feet at 88 m/s"
vehicle = "light.toml"
scenario = "S2"
dampers = ["passive"]
model = "3d"
engine = "reduced"
samples = 4
seed = 1

[dispersions]
velocity_mps = { dist = "uniform", min = 88.5, max = 88.6 }
tilt_deg = { dist = "uniform", min = 42.8, max = 42.9 }
tilt_azimuth_deg = { dist = "uniform", min = 0.0, max = 0.001 }
ground_stiffness_n_per_m = { dist = "uniform", min = 3.12e6, max = 3.14e6 }
mu = { dist = "uniform", min = 0.0, max = 0.0001 }
mass_kg = { dist = "uniform", min = 1.0, max = 1.0001 }
"#,
    )
    .unwrap();
    let rows = dir.path().join("rows.csv");
    let out = touchdown(&[
        "batch",
        "--campaign",
        campaign.to_str().unwrap(),
        "-q",
        "--json",
        "--rows",
        rows.to_str().unwrap(),
    ]);
    assert_eq!(
        out.status.code(),
        Some(1),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let doc: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let failed: Vec<u64> = doc["dampers"][0]["not_landings"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_u64().unwrap())
        .collect();
    assert!(!failed.is_empty(), "{doc}");
    let landed = doc["dampers"][0]["landings"].as_u64().unwrap();
    assert_eq!(landed + failed.len() as u64, 4, "{doc}");
    // The rows say why, in their own column.
    let mut reader = csv::Reader::from_path(&rows).unwrap();
    let headers = reader.headers().unwrap().clone();
    let at = |name: &str| headers.iter().position(|h| h == name).unwrap();
    let (column, sample_column) = (at("problems"), at("sample"));
    for record in reader.records() {
        let record = record.unwrap();
        let sample: u64 = record[sample_column].parse().unwrap();
        assert_eq!(
            record[column].contains("energy books are off"),
            failed.contains(&sample),
            "{record:?}"
        );
    }
    let out = touchdown(&["merge", rows.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stdout).contains("NOT A LANDING: passive:"));
}

/// `--velocity-frame vertical` is honoured by the 1-DOF leg, not ignored:
/// straight down at v, its v0 is v whatever the tilt, so a tilted landing
/// is the upright one to the bit; in the body frame the tilt takes v0 to
/// v cos(tilt).
#[test]
fn the_1dof_leg_lands_straight_down_in_the_vertical_frame() {
    let land = |extra: &[&str]| -> serde_json::Value {
        let out = common::ok(&[&["land", "--model", "1dof", "--json", "--no-rrd"], extra].concat());
        serde_json::from_slice(&out.stdout).unwrap()
    };
    let upright = land(&[]);
    let vertical = land(&["--tilt", "20", "--velocity-frame", "vertical"]);
    let body = land(&["--tilt", "20"]);
    let v0 = |doc: &serde_json::Value| doc["scenario"]["vertical_velocity_mps"].as_f64().unwrap();
    assert_eq!(v0(&vertical), 3.0);
    assert_eq!(v0(&body), 3.0 * 20f64.to_radians().cos());
    assert_eq!(vertical["runs"], upright["runs"]);
    assert_ne!(body["runs"], upright["runs"]);
}

/// An envelope axis over an input no landing of its grid uses is refused,
/// naming the axis and why: a drift direction with no drift anywhere, the
/// soil's ratio on the contact ground; with the drift on the other axis,
/// its direction is used and the file loads.
#[test]
fn an_envelope_axis_no_landing_uses_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    common::write_file(
        dir.path(),
        "series.toml",
        "id = \"S2s\"\nname = \"series\"\nvelocity_mps = 3.0\ntilt_deg = 0.0\n\
         surface = \"medium\"\nground_model = \"series\"\n[sim]\ndt_s = 0.001\n",
    );
    let file = |name: &str, x: &str, y: &str, dampers: &str, scenario: &str| {
        let text = format!(
            "name = \"unused\"\nvehicle = \"booster\"\nscenario = \"{scenario}\"\n\
             dampers = [{dampers}]\n\
             [x]\ninput = \"{x}\"\nfrom = 0.0\nto = 60.0\nsteps = 2\n\
             [y]\ninput = \"{y}\"\nfrom = 1.0\nto = 2.0\nsteps = 2\n"
        );
        common::write_file(dir.path(), name, &text)
    };
    use touchdown::description::envelope::Envelope;
    let (mr, passive) = ("\"mr\"", "\"passive\"");
    for (x, y, dampers, scenario, why) in [
        (
            "drift_azimuth_deg",
            "mu",
            mr,
            "S2",
            "the drift is 0 in every cell",
        ),
        (
            "tilt_azimuth_deg",
            "mu",
            mr,
            "S2",
            "the tilt is 0 in every cell",
        ),
        (
            "slope_azimuth_deg",
            "mu",
            mr,
            "S2",
            "the slope is 0 in every cell",
        ),
        (
            "tilt_deg",
            "soil_unloading_ratio",
            mr,
            "S2",
            "the ground is not soil",
        ),
        // A law's setting with the law not landed, the series ground's
        // damping: were grids of identical cells.
        (
            "tilt_deg",
            "damper.mr.zeta",
            passive,
            "S2",
            "no law of the grid runs on the MR device",
        ),
        (
            "tilt_deg",
            "damper.passive.c_ns_per_m",
            "\"mr\", \"force-limit\"",
            "S2",
            "no law of the grid is the passive damper",
        ),
        (
            "tilt_deg",
            "ground.damping_ratio",
            mr,
            "series.toml",
            "the series ground",
        ),
    ] {
        let path = file(&format!("{x}-{y}.toml"), x, y, dampers, scenario);
        let err = Envelope::load(&path).err().unwrap().to_string();
        let unused = if x.ends_with("azimuth_deg") { x } else { y };
        assert!(
            err.contains(why) && err.contains(&format!("is {unused}")),
            "{x}, {y}: {err}"
        );
        let out = touchdown(&["envelope", "--envelope", &path, "-q"]);
        assert_eq!(out.status.code(), Some(2), "{x}, {y}");
    }
    let used = [
        ("drift_azimuth_deg", "drift_mps", mr),
        ("tilt_deg", "damper.mr.zeta", "\"passive\", \"force-limit\""),
        ("tilt_deg", "damper.passive.c_ns_per_m", passive),
    ];
    for (x, y, dampers) in used {
        Envelope::load(&file(&format!("used-{y}.toml"), x, y, dampers, "S2")).unwrap();
    }
}

/// A cell whose zeta sizes the MR device's field-on below its field-off is
/// refused at load, the cell named (was landed as a device that never
/// switches, under the MR law's name).
#[test]
fn an_envelope_cell_with_c_max_below_c_min_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let path = common::write_file(
        dir.path(),
        "zeta.toml",
        "name = \"zeta\"\nvehicle = \"booster\"\ndampers = [\"passive\", \"mr\"]\n\
         [x]\ninput = \"damper.mr.zeta\"\nfrom = 0.001\nto = 0.85\nsteps = 3\n\
         [y]\ninput = \"slope_deg\"\nfrom = 0.0\nto = 5.0\nsteps = 2\n",
    );
    let err = touchdown::description::envelope::Envelope::load(&path)
        .err()
        .unwrap()
        .to_string();
    assert!(
        err.contains("damper.mr.zeta = 0.001, slope_deg = 0")
            && err.contains("c_max = zeta 2 sqrt(m k_eff) = 0.001")
            && err.contains("below its field-off"),
        "{err}"
    );
}

/// An unknown envelope input is answered with every name it could be (was
/// cut off at 160 characters, the names past `g...` lost); a long unknown
/// name is still cut.
#[test]
fn an_unknown_envelope_input_lists_every_allowed_name() {
    let every = [
        "velocity_mps",
        "tilt_deg",
        "tilt_azimuth_deg",
        "drift_mps",
        "drift_azimuth_deg",
        "slope_deg",
        "slope_azimuth_deg",
        "ground_stiffness_n_per_m",
        "mu",
        "mass_kg",
        "soil_unloading_ratio",
        "leg_stiffness_n_per_m",
        "hip_radius_m",
        "splay_deg",
        "com_height_m",
    ];
    let dir = tempfile::tempdir().unwrap();
    for (wrong, quoted) in [
        ("slopee", "`slopee`"),
        (&*"s".repeat(5000), "more characters"),
    ] {
        let text = format!(
            "name = \"typo\"\nvehicle = \"booster\"\ndampers = [\"mr\"]\n\
             [x]\ninput = \"{wrong}\"\nfrom = 0.0\nto = 6.0\nsteps = 2\n\
             [y]\ninput = \"mu\"\nfrom = 0.2\nto = 0.6\nsteps = 2\n"
        );
        let path = common::write_file(dir.path(), "typo.toml", &text);
        let out = touchdown(&["envelope", "--envelope", &path, "-q"]);
        let err = refused(&out);
        assert!(err.contains(quoted) && err.len() < 2000, "{err}");
        for input in every {
            assert!(err.contains(&format!("`{input}`")), "{err} lacks {input}");
        }
    }
}

/// An envelope lands no cell `land` would refuse (issue 25, item 5): splay
/// 0 alone and hip radius 0 alone each make a gear, the corner of the two
/// puts every foot at one point, and the file is refused, exit 2, naming
/// the cell; the same grid without that corner loads.
#[test]
fn an_envelope_cell_land_would_refuse_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let file = |hip_from: f64| {
        let text = format!(
            "name = \"stance\"\nvehicle = \"booster\"\ndampers = [\"mr\"]\n\
             [x]\ninput = \"splay_deg\"\nfrom = 0.0\nto = 30.0\nsteps = 2\n\
             [y]\ninput = \"hip_radius_m\"\nfrom = {hip_from:?}\nto = 2.0\nsteps = 2\n"
        );
        common::write_file(dir.path(), &format!("stance-{hip_from}.toml"), &text)
    };
    let out = touchdown(&["envelope", "--envelope", &file(0.0), "-q"]);
    let err = refused(&out);
    assert!(
        err.contains("splay_deg = 0, hip_radius_m = 0") && err.contains("feet overlap"),
        "{err}"
    );
    assert!(out.stdout.is_empty());
    touchdown::description::envelope::Envelope::load(&file(1.0)).unwrap();
}

/// Grids that say what they land (issue 25, item 7): one step with `to`
/// apart from `from`, and `from = to` over several steps, are refused
/// naming the axis; `envelope --csv` with no edge prints its header; a
/// heightfield's origin of three numbers is refused, not cut to two.
#[test]
fn grids_say_what_they_land() {
    let dir = tempfile::tempdir().unwrap();
    let envelope = |name: &str, x: &str| {
        let text = format!(
            "name = \"grid\"\nvehicle = \"booster\"\nengine = \"reduced\"\n\
             dampers = [\"mr\"]\nduration_s = 0.2\n\
             [x]\ninput = \"tilt_deg\"\n{x}\n\
             [y]\ninput = \"mu\"\nfrom = 0.5\nto = 0.6\nsteps = 2\n"
        );
        common::write_file(dir.path(), name, &text)
    };
    for (name, x, says) in [
        (
            "one.toml",
            "from = 0.0\nto = 2.0\nsteps = 1",
            "lands x.from alone",
        ),
        (
            "flat.toml",
            "from = 2.0\nto = 2.0\nsteps = 3",
            "3 times (from = to)",
        ),
    ] {
        let out = touchdown(&["envelope", "--envelope", &envelope(name, x), "-q"]);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{name}: {err}");
        assert!(
            err.contains("x.steps") && err.contains(says),
            "{name}: {err}"
        );
    }
    let upright = envelope("upright.toml", "from = 0.0\nto = 2.0\nsteps = 2");
    let out = common::ok(&["envelope", "--envelope", &upright, "-q", "--csv"]);
    assert_eq!(
        String::from_utf8_lossy(&out.stdout),
        "damper,line,across,from,to,at,upright_below\n"
    );
    let grid =
        "spacing_m = 1.0\norigin_m = [0.0, 0.0, 5.0]\nheights_m = [[0.0, 0.0], [0.0, 0.0]]\n";
    common::write_file(dir.path(), "grid.toml", grid);
    let on_grid = "id = \"g\"\nvelocity_mps = 3.0\nsurface = \"medium\"\n\
                   [terrain]\nheightfield = \"grid.toml\"\n";
    let scenario = common::write_file(dir.path(), "on-grid.toml", on_grid);
    let out = touchdown(&["land", "--scenario", &scenario, "--no-rrd"]);
    let err = refused(&out);
    assert!(err.contains("origin_m has 3 numbers"), "{err}");
}

/// A campaign's dispersed inputs its model does not land: a 3D campaign
/// turning a direction whose magnitude is 0 in every sample is refused (it
/// landed every sample alike, the input listed as dispersed); a 1-DOF one
/// draws the 3D inputs, so that sample i is one draw on both models, and
/// says which the 1-DOF leg does not read (it listed them as dispersed).
#[test]
fn a_campaign_says_what_its_model_does_not_land() {
    let dir = tempfile::tempdir().unwrap();
    let path = common::write_file(
        dir.path(),
        "turn.toml",
        "name = \"turn\"\nvehicle = \"booster\"\nscenario = \"S2\"\nmodel = \"3d\"\n\
         samples = 2\nseed = 1\n[dispersions]\n\
         slope_azimuth_deg = { dist = \"uniform\", min = 0.0, max = 90.0 }\n",
    );
    let out = touchdown(&["batch", "--campaign", &path, "-q"]);
    let err = refused(&out);
    assert!(
        err.contains("dispersions.slope_azimuth_deg")
            && err.contains("slope_deg is 0 in every sample"),
        "{err}"
    );
    // Its magnitude dispersed over [0, 0] only, and a law's setting no law
    // of the campaign reads: landed alike, listed as dispersed.
    for (name, text, why) in [
        (
            "zero.toml",
            "name = \"zero\"\nvehicle = \"booster\"\nscenario = \"S2\"\nmodel = \"3d\"\n\
             samples = 2\nseed = 1\n[dispersions]\n\
             tilt_deg = { dist = \"uniform\", min = 0.0, max = 0.0 }\n\
             tilt_azimuth_deg = { dist = \"uniform\", min = 0.0, max = 90.0 }\n",
            "tilt_deg is 0 in every sample",
        ),
        (
            "zeta.toml",
            "name = \"zeta\"\nvehicle = \"booster\"\nscenario = \"S2\"\nmodel = \"1dof\"\n\
             dampers = [\"passive\"]\nsamples = 2\nseed = 1\n[dispersions]\n\
             \"damper.mr.zeta\" = { dist = \"uniform\", min = 0.3, max = 0.9 }\n",
            "no law of the campaign reads it (it lands passive)",
        ),
    ] {
        let path = common::write_file(dir.path(), name, text);
        let out = touchdown(&["batch", "--campaign", &path, "-q"]);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{name}: {err}");
        assert!(err.contains(why), "{name}: {err}");
    }
    // A 1-DOF vehicle's campaign: --model 3d cannot land what it leaves.
    let path = common::write_file(
        dir.path(),
        "leg.toml",
        "name = \"leg\"\nvehicle = \"study-leg\"\nscenario = \"S2\"\nmodel = \"1dof\"\n\
         samples = 2\nseed = 1\n[dispersions]\nmu = { dist = \"uniform\", min = 0.3, max = 0.9 }\n",
    );
    let out = touchdown(&["batch", "--campaign", &path]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains("not read by the 1-DOF leg: mu") && text.contains("a 3D vehicle lands them"),
        "{text}"
    );
    let out = touchdown(&["batch", "--campaign", "dispersed-s2", "--samples", "4"]);
    assert_eq!(out.status.code(), Some(0));
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains(
            "not read by the 1-DOF leg: tilt_azimuth_deg, drift_mps, drift_azimuth_deg, mu"
        ),
        "{text}"
    );
    let out = touchdown(&[
        "batch",
        "--campaign",
        "dispersed-s2",
        "--samples",
        "2",
        "--model",
        "3d",
        "--engine",
        "reduced",
        "-q",
    ]);
    assert_eq!(out.status.code(), Some(0));
    assert!(!String::from_utf8_lossy(&out.stdout).contains("not read"));
    // An output under a file, as if a folder: was "folder ... does not
    // exist".
    let file = common::write_file(dir.path(), "afile", "");
    let out = touchdown(&[
        "batch",
        "--campaign",
        "dispersed-s2",
        "--samples",
        "2",
        "--arrow",
        &format!("{file}/x.arrow"),
    ]);
    let err = refused(&out);
    assert!(err.contains("is a file, not a folder"), "{err}");
}
