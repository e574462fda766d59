//! The command line as a user meets it: outputs, the JSON contract, and
//! bad input (exit code 2, a message that names the field).

mod common;

use common::touchdown;
use serde_json::Value;
use std::path::Path;
use std::process::Output;

fn json(args: &[&str]) -> Value {
    let out = touchdown(args);
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("one JSON document")
}

fn stderr(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

/// Each bad input exits with 2 and says which field, in the user's words.
#[test]
fn bad_input_exits_2_naming_the_field() {
    let dir = tempfile::tempdir().unwrap();
    let file = |name: &str, text: &str| {
        let p = dir.path().join(name);
        std::fs::write(&p, text).unwrap();
        p.to_str().unwrap().to_string()
    };
    let vehicle = std::fs::read_to_string("vehicles/study-leg.toml").unwrap();
    let unknown_key = file(
        "unknown.toml",
        "id = \"X\"\nvelocity = 3.0\nsurface = \"medium\"\n",
    );
    let wrong_unit = file(
        "units.toml",
        "id = \"X\"\nvelocity_kmh = 10.8\nsurface = \"medium\"\n",
    );
    let string_value = file(
        "string.toml",
        "id = \"X\"\nvelocity_mps = \"3 m/s\"\nsurface = \"medium\"\n",
    );
    let nan = file(
        "nan.toml",
        "id = \"X\"\nvelocity_mps = nan\nsurface = \"medium\"\n",
    );
    let tilt = file(
        "tilt.toml",
        "id = \"X\"\nvelocity_mps = 3.0\ntilt_deg = 95.0\nsurface = \"medium\"\n",
    );
    let no_ground = file("noground.toml", "id = \"X\"\nvelocity_mps = 3.0\n");
    let neg_mass = file(
        "negmass.toml",
        &vehicle.replace("mass_kg = 5000.0", "mass_kg = -5000.0"),
    );
    let zero_k = file(
        "zerok.toml",
        &vehicle.replace("stiffness_n_per_m = 150000.0", "stiffness_n_per_m = 0.0"),
    );
    let missing = file("missing.toml", &vehicle.replace("c_ns_per_m = 15000.0", ""));
    let booster = std::fs::read_to_string("vehicles/booster.toml").unwrap();
    let no_stroke = file(
        "nostroke.toml",
        &booster.replace("stroke_limit_m = 1.5", "stroke_limit_m = 0.0"),
    );
    let two_legs = file("twolegs.toml", &booster.replace("legs = 4 ", "legs = 2 "));
    let big_feet = file(
        "bigfeet.toml",
        &booster.replace("foot_radius_m = 0.3", "foot_radius_m = 2.9"),
    );
    let no_splay = file("nosplay.toml", &booster.replace("splay_deg = 30.0", ""));
    let no_gear = file("nogear.toml", &booster.replace("[gear]", "[gearbox]"));
    let spencer = |name: &str, table: &str| {
        file(
            name,
            &format!(
                "{vehicle}\n[damper.device]\nmodel = \"spencer\"\n\n[damper.device.spencer]\n{table}\n"
            ),
        )
    };
    let spencer_c1 = spencer("spencer-c1.toml", "c1a_ns_per_m = -28300.0");
    let spencer_key = spencer("spencer-key.toml", "c2a_ns_per_m = 1.0");
    let spencer_shape = spencer(
        "spencer-shape.toml",
        "gamma_per_m2 = 0.0\nbeta_per_m2 = 0.0",
    );
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (vec!["land", "--mass", "-5000"], "--mass"),
        (vec!["land", "--mass", "0"], "--mass"),
        (vec!["land", "--velocity", "NaN"], "--velocity"),
        (vec!["land", "--velocity", "-1"], "--velocity"),
        (vec!["land", "--tilt", "90"], "--tilt"),
        (vec!["land", "--tilt", "-5"], "--tilt"),
        (
            vec!["land", "--ground-stiffness", "0"],
            "--ground-stiffness",
        ),
        (vec!["land", "--leg-stiffness", "-1"], "--leg-stiffness"),
        (vec!["land", "--c-passive", "-1"], "--c-passive"),
        (vec!["land", "--zeta", "0"], "--zeta"),
        (vec!["land", "--c-max", "100"], "--c-max"),
        (vec!["land", "--dt", "0"], "--dt"),
        (vec!["land", "--duration", "inf"], "--duration"),
        (vec!["land", "--ground", "mud"], "--ground"),
        (vec!["land", "--damper", "spring"], "--damper"),
        (vec!["land", "--scenario", "S10"], "S10"),
        (
            vec!["land", "--scenario", &unknown_key],
            "unknown field `velocity`",
        ),
        (
            vec!["land", "--scenario", &wrong_unit],
            "unknown field `velocity_kmh`",
        ),
        (vec!["land", "--scenario", &string_value], "velocity_mps"),
        (vec!["land", "--scenario", &nan], "velocity_mps = NaN"),
        (vec!["land", "--scenario", &tilt], "tilt_deg = 95"),
        (vec!["land", "--scenario", &no_ground], "surface is missing"),
        (vec!["land", "--vehicle", &neg_mass], "leg.mass_kg = -5000"),
        (
            vec!["land", "--vehicle", &zero_k],
            "leg.stiffness_n_per_m = 0",
        ),
        (
            vec!["land", "--vehicle", &missing],
            "missing field `c_ns_per_m`",
        ),
        (
            vec!["land", "--vehicle", "no/such/vehicle.toml"],
            "no vehicle named",
        ),
        (
            vec!["land", "--vehicle", &no_stroke],
            "gear.stroke_limit_m = 0",
        ),
        (vec!["land", "--vehicle", &two_legs], "gear.legs = 2"),
        (vec!["land", "--vehicle", &big_feet], "the feet overlap"),
        (
            vec!["land", "--vehicle", &no_splay],
            "missing field `splay_deg`",
        ),
        (
            vec!["land", "--vehicle", &no_gear],
            "unknown field `gearbox`",
        ),
        (
            vec!["land", "--model", "1dof", "--vehicle", &spencer_c1],
            "damper.device.spencer.c1a_ns_per_m = -28300 is out of range; allowed: finite number, 0 < damper.device.spencer.c1a_ns_per_m <= 1e9 (N s/m)",
        ),
        (
            vec!["land", "--model", "1dof", "--vehicle", &spencer_key],
            "unknown field `c2a_ns_per_m`",
        ),
        (
            vec!["land", "--model", "1dof", "--vehicle", &spencer_shape],
            "gamma_per_m2 + beta_per_m2 > 0",
        ),
        (vec!["land", "--legs", "2"], "--legs = 2"),
        (vec!["land", "--legs", "40"], "3 <= --legs <= 16"),
        (vec!["land", "--mu", "-0.1"], "--mu = -0.1"),
        (
            vec!["land", "--tilt-azimuth", "nan"],
            "--tilt-azimuth = NaN",
        ),
        (vec!["land", "--vehicle", "study-leg"], "it is a 1-DOF leg"),
        (
            vec![
                "land",
                "--model",
                "1dof",
                "--vehicle",
                "study-leg",
                "--legs",
                "4",
            ],
            "--legs is a 3D vehicle's leg count",
        ),
        (
            vec!["sweep", "--coefficients", "15000,-1"],
            "--coefficients",
        ),
        (vec!["sensitivity", "--masses", "0"], "--masses"),
        (
            vec!["sensitivity", "--stiffnesses", "1e5,nan"],
            "--stiffnesses",
        ),
        (
            vec!["table", "--json", "-o", "no/such/folder/t.json"],
            "cannot write no/such/folder/t.json",
        ),
    ];
    for (args, needle) in cases {
        let out = touchdown(&args);
        let err = stderr(&out);
        assert_eq!(out.status.code(), Some(2), "{args:?} should exit 2: {err}");
        assert!(
            err.contains(needle),
            "{args:?}: expected `{needle}` in: {err}"
        );
        assert!(out.stdout.is_empty(), "{args:?} printed a result anyway");
    }
    // Errors name the file and give the allowed range.
    let out = touchdown(&["land", "--scenario", &tilt]);
    let err = stderr(&out);
    assert!(
        err.contains("tilt.toml") && err.contains("0 <= tilt_deg < 90 (deg)"),
        "{err}"
    );
}

/// The 3D land command: per-leg figures in the contract's shape, with the
/// 3D extras, and the vehicle's figures.
#[test]
fn land_3d_json() {
    let doc = json(&["land", "--legs", "4", "--tilt", "10", "--json"]);
    assert_eq!(doc["model"], "3d");
    assert_eq!(doc["scenario"]["legs"], 4);
    assert_eq!(doc["scenario"]["ground_model"], "contact");
    for run in doc["runs"].as_array().unwrap() {
        let legs = run["legs"].as_array().unwrap();
        assert_eq!(legs.len(), 4);
        for key in [
            "peak_spring_kn",
            "peak_total_kn",
            "max_stroke_cm",
            "peak_side_load_kn",
            "peak_ground_normal_kn",
        ] {
            let max = legs
                .iter()
                .map(|l| l[key].as_f64().unwrap())
                .fold(f64::MIN, f64::max);
            let run_key = if key == "max_stroke_cm" {
                "max_disp_cm"
            } else {
                key
            };
            assert_eq!(
                run[run_key].as_f64().unwrap(),
                max,
                "{key}: runs carry the maxima over legs"
            );
        }
        assert_eq!(legs[0]["touchdown_s"], 0.0, "leg 0 is down first");
        let v = &run["vehicle"];
        for key in [
            "peak_decel_g",
            "final_tilt_deg",
            "slide_m",
            "energy_residual_pct",
        ] {
            assert!(v[key].is_f64(), "{key}");
        }
        assert_eq!(v["tipped_over"], false);
    }
    let text =
        String::from_utf8(touchdown(&["land", "--legs", "3", "--tilt", "40"]).stdout).unwrap();
    assert!(
        text.contains("tipped over") && text.contains("yes, at"),
        "{text}"
    );
    // Run on until it lies on its hull: when the hull came down, to the
    // millisecond, and its peak push.
    let args = [
        "land",
        "--tilt",
        "40",
        "--duration",
        "6",
        "--damper",
        "mr",
        "--no-rrd",
    ];
    let text = String::from_utf8(touchdown(&args).stdout).unwrap();
    let hull = text
        .lines()
        .find(|l| l.starts_with("hull on the ground (s)"))
        .expect("a hull row");
    let reading = hull.trim_start_matches("hull on the ground (s)").trim();
    let (at, peak) = reading.split_once(", peak ").expect("time and peak");
    assert!(
        at.parse::<f64>().is_ok_and(|t| t > 0.0)
            && at.split('.').nth(1).is_some_and(|d| d.len() == 3),
        "{hull}"
    );
    assert!(
        peak.strip_suffix(" kN")
            .is_some_and(|f| f.parse::<f64>().is_ok_and(|f| f > 0.0)),
        "{hull}"
    );
}

#[test]
fn land_json_contract() {
    let doc = json(&["land", "--model", "1dof", "--scenario", "S2", "--json"]);
    assert_eq!(doc["model"], "1dof");
    assert_eq!(doc["scenario"]["id"], "S2");
    assert_eq!(doc["scenario"]["ground_stiffness_n_per_m"], 800000.0);
    assert_eq!(doc["scenario"]["mr_device"], "viscous");
    assert_eq!(doc["scenario"]["mr_lag_ms"], 0.0);
    let runs = doc["runs"].as_array().unwrap();
    assert_eq!(runs.len(), 2);
    assert_eq!(runs[0]["damper"], "mr");
    assert_eq!(runs[1]["damper"], "passive");
    for run in runs {
        for key in [
            "c_max_ns_per_m",
            "peak_spring_kn",
            "peak_total_kn",
            "max_disp_cm",
        ] {
            assert!(run[key].is_f64(), "{key}");
        }
        assert!(run["settle_s"].is_f64() || run["settle_s"].is_null());
        let legs = run["legs"].as_array().unwrap();
        assert_eq!(legs.len(), 1);
        assert_eq!(legs[0]["leg"], 0);
        assert_eq!(legs[0]["peak_spring_kn"], run["peak_spring_kn"]);
        assert_eq!(legs[0]["max_stroke_cm"], run["max_disp_cm"]);
    }
    // Full precision, and the study's numbers: 55.1 kN / 128.2 kN / 43.6 cm.
    let mr = &runs[0];
    assert!((mr["peak_spring_kn"].as_f64().unwrap() - 55.088).abs() < 1e-3);
    assert!((mr["peak_total_kn"].as_f64().unwrap() - 128.169).abs() < 1e-3);
    assert!((mr["max_disp_cm"].as_f64().unwrap() - 43.611).abs() < 1e-3);
    assert!(
        runs[1]["settle_s"].is_null(),
        "passive does not settle in 3 s"
    );
    // Stable keys: with one law there are no reductions, and the key says
    // so (it was left out).
    let one = json(&[
        "land", "--model", "1dof", "--damper", "mr", "--json", "--no-rrd",
    ]);
    assert!(one.as_object().unwrap().contains_key("reductions"), "{one}");
    assert!(one["reductions"].is_null());
    assert!(doc["reductions"].is_object());
}

#[test]
fn flags_override_the_scenario_and_say_so() {
    let doc = json(&[
        "land",
        "--model",
        "1dof",
        "--scenario",
        "S2",
        "--velocity",
        "6",
        "--damper",
        "passive",
        "--json",
    ]);
    assert_eq!(
        doc["scenario"]["overrides"],
        serde_json::json!(["velocity"])
    );
    let s3 = json(&[
        "land",
        "--model",
        "1dof",
        "--scenario",
        "S3",
        "--damper",
        "passive",
        "--json",
    ]);
    assert_eq!(doc["runs"], s3["runs"], "S2 at 6 m/s is S3");
    let custom = json(&[
        "land",
        "--model",
        "1dof",
        "--ground-stiffness",
        "2e6",
        "--json",
    ]);
    let s4 = json(&["land", "--model", "1dof", "--scenario", "S4", "--json"]);
    assert_eq!(custom["runs"], s4["runs"], "S2 on 2e6 N/m is S4");
    // The MR device and lag are said too, on the terminal and in JSON.
    let args = [
        "land",
        "--model",
        "1dof",
        "--mr-device",
        "spencer",
        "--mr-lag-ms",
        "15",
        "--no-rrd",
    ];
    let text = String::from_utf8(touchdown(&args).stdout).unwrap();
    assert!(text.contains("MR device spencer, MR lag 15 ms"), "{text}");
    let doc = json(&[&args[..], &["--json"]].concat());
    assert_eq!(doc["scenario"]["mr_device"], "spencer");
    assert_eq!(doc["scenario"]["mr_lag_ms"], 15.0);
    assert_eq!(custom["scenario"]["ground"], "custom");
}

/// A flag that sets what the inputs already hold changes nothing: not
/// named among the changes, no hash in the recording's name (`--legs 4` on
/// the four-legged booster, `--ground medium` on S2's medium ground); one
/// that does change something is named.
#[test]
fn a_flag_equal_to_the_input_is_no_change() {
    let same = json(&[
        "land", "--legs", "4", "--ground", "medium", "--tilt", "0", "--no-rrd", "--json",
    ]);
    assert_eq!(same["scenario"]["overrides"], serde_json::json!([]));
    let changed = json(&[
        "land", "--legs", "3", "--ground", "hard", "--no-rrd", "--json",
    ]);
    assert_eq!(
        changed["scenario"]["overrides"],
        serde_json::json!(["ground", "legs"])
    );
    let cwd = tempfile::tempdir().unwrap();
    let out = common::touchdown_in(
        cwd.path(),
        &["land", "--legs", "4", "--duration", "0.1", "--dt", "0.001"],
    );
    assert!(out.status.success(), "{}", stderr(&out));
    // S2's own duration is 3 s: 0.1 is a change, and hashes the name.
    let names: Vec<String> = std::fs::read_dir(cwd.path().join("out"))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert_eq!(names.len(), 1);
    assert!(
        names[0].starts_with("S2-3d-rapier-") && names[0].ends_with(".rrd"),
        "{names:?}"
    );
    let out = common::touchdown_in(
        cwd.path(),
        &["land", "--legs", "4", "--dt", "0.001", "--scenario", "S1"],
    );
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(
        cwd.path().join("out/S1-3d-rapier.rrd").is_file(),
        "no hash for no change"
    );
}

/// `touchdown --help` ends with example command lines, each of which runs
/// as printed; `land --help` groups its flags under headings.
#[test]
fn help_shows_examples_that_run_and_headings() {
    let top = String::from_utf8(touchdown(&["--help"]).stdout).unwrap();
    let examples = top.split("Examples:").nth(1).expect("an Examples section");
    let commands: Vec<Vec<&str>> = examples
        .lines()
        .filter_map(|l| l.trim_start().strip_prefix("touchdown "))
        .map(|l| {
            // The command ends where its explanation starts: two spaces.
            let command = l.split("  ").next().unwrap();
            command.split_whitespace().collect()
        })
        .collect();
    assert_eq!(commands.len(), 4, "{examples}");
    assert!(examples.contains("touchdown land --legs 4 --tilt 10"));
    let cwd = tempfile::tempdir().unwrap();
    for args in &commands {
        let out = common::touchdown_in(cwd.path(), args);
        assert!(out.status.success(), "{args:?}: {}", stderr(&out));
    }
    let land = String::from_utf8(touchdown(&["land", "--help"]).stdout).unwrap();
    let headings: Vec<&str> = land
        .lines()
        .filter(|l| l.ends_with(':') && !l.starts_with(' '))
        .collect();
    assert_eq!(
        headings,
        [
            "Options:",
            "Scenario:",
            "3D:",
            "Time:",
            "Vehicle:",
            "Dampers:",
            "Output:",
            "Recording:"
        ]
    );
}

#[test]
fn table_json_and_csv() {
    let doc = json(&["table", "--json"]);
    let rows = doc["scenarios"].as_array().unwrap();
    assert_eq!(rows.len(), 9);
    for row in rows {
        for key in [
            "id",
            "velocity_mps",
            "tilt_deg",
            "ground_stiffness_n_per_m",
            "spring_reduction_pct",
            "total_reduction_pct",
            "disp_reduction_pct",
        ] {
            assert!(!row[key].is_null(), "{key}");
        }
        assert!(row["mr"]["peak_total_kn"].is_f64() && row["passive"]["peak_total_kn"].is_f64());
        assert!(row["study_max_deviation"].as_f64().unwrap() < 0.06);
    }
    // The table's S2 is the land command's S2.
    let land = json(&[
        "land",
        "--model",
        "1dof",
        "--vehicle",
        "study-leg",
        "--json",
    ]);
    assert_eq!(rows[1]["mr"], land["runs"][0]);
    let csv = touchdown(&["table", "--csv"]);
    let text = String::from_utf8(csv.stdout).unwrap();
    let mut lines = text.lines();
    assert!(
        lines
            .next()
            .unwrap()
            .starts_with("id,velocity_mps,tilt_deg,ground_stiffness_n_per_m,")
    );
    assert_eq!(lines.count(), 9);
}

#[test]
fn sweep_is_u_shaped_in_total_force() {
    let doc = json(&["sweep", "--json"]);
    let points = doc["points"].as_array().unwrap();
    let c: Vec<f64> = points
        .iter()
        .map(|p| p["c_ns_per_m"].as_f64().unwrap())
        .collect();
    assert_eq!(c, [500.0, 5000.0, 15000.0, 25000.0, 35000.0, 46556.0]);
    let total: Vec<f64> = points
        .iter()
        .map(|p| p["peak_total_kn"].as_f64().unwrap())
        .collect();
    let spring: Vec<f64> = points
        .iter()
        .map(|p| p["peak_spring_kn"].as_f64().unwrap())
        .collect();
    // Spring force falls with c; total force falls, then rises (U-shaped).
    assert!(spring.windows(2).all(|w| w[1] < w[0]), "{spring:?}");
    let min = total.iter().cloned().fold(f64::INFINITY, f64::min);
    assert!(min < total[0] && min < total[5], "{total:?}");
    // c = 15,000 is the study's passive damper: Table 2's S2 passive figures.
    assert!((spring[2] - 91.1).abs() < 0.06 && (total[2] - 99.8).abs() < 0.06);
    assert!((doc["mr"]["peak_total_kn"].as_f64().unwrap() - 128.2).abs() < 0.06);
    // The CSV has the same points and the MR law beside them (it left the
    // MR point out): Table 2's S2 MR figures, c_max the study's 42,723.
    let out = touchdown(&["sweep", "--csv"]);
    let text = String::from_utf8(out.stdout).unwrap();
    let mut lines = text.lines();
    assert_eq!(
        lines.next(),
        Some("damper,c_min_ns_per_m,c_max_ns_per_m,peak_spring_kn,peak_total_kn,max_disp_cm")
    );
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert_eq!(rows.len(), 7);
    assert!(rows[..6].iter().all(|r| r[0] == "passive" && r[1] == r[2]));
    let mr = &rows[6];
    let figure = |i: usize| mr[i].parse::<f64>().unwrap();
    assert_eq!((mr[0], figure(1)), ("mr", 500.0));
    assert_eq!(figure(2).round(), 42723.0);
    assert!((figure(3) - 55.1).abs() < 0.06 && (figure(5) - 43.6).abs() < 0.06);
}

#[test]
fn sensitivity_covers_both_ends() {
    let doc = json(&["sensitivity", "--json"]);
    let mass: Vec<f64> = doc["mass"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| p["mass_kg"].as_f64().unwrap())
        .collect();
    let k: Vec<f64> = doc["stiffness"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| p["leg_stiffness_n_per_m"].as_f64().unwrap())
        .collect();
    assert_eq!((mass[0], *mass.last().unwrap()), (3000.0, 8000.0));
    assert_eq!((k[0], *k.last().unwrap()), (75000.0, 300000.0));
    for p in doc["mass"]
        .as_array()
        .unwrap()
        .iter()
        .chain(doc["stiffness"].as_array().unwrap())
    {
        assert!(p["spring_reduction_pct"].is_f64() && p["total_reduction_pct"].is_f64());
    }
    // At the nominal point (5,000 kg, 150 kN/m) both lists give Table 2's S2 reduction.
    let nominal = &doc["mass"][2];
    assert_eq!(nominal["mass_kg"], 5000.0);
    assert_eq!(
        nominal["spring_reduction_pct"],
        doc["stiffness"][2]["spring_reduction_pct"]
    );
    assert!(
        (nominal["spring_reduction_pct"].as_f64().unwrap() - (91.1 - 55.1) / 91.1 * 100.0).abs()
            < 0.1
    );
    // c_max follows the mass: sqrt(m) scaling.
    let c = |i: usize| doc["mass"][i]["c_max_ns_per_m"].as_f64().unwrap();
    assert!((c(5) / c(0) - (8000.0f64 / 3000.0).sqrt()).abs() < 1e-12);
}

#[test]
fn validate_passes_and_reports_each_check() {
    let out = touchdown(&["validate", "--json"]);
    assert_eq!(out.status.code(), Some(0));
    let doc: Value = serde_json::from_slice(&out.stdout).unwrap();
    let checks = doc["checks"].as_array().unwrap();
    assert_eq!(checks.len(), 8);
    for c in checks {
        assert!(c["name"].is_string() && c["error"].is_f64() && c["bound"].is_f64());
        assert_eq!(c["pass"], true, "{c}");
    }
    // --csv, which its help lists (it was refused): the same checks, a row
    // each, the JSON's numbers.
    let out = touchdown(&["validate", "--csv"]);
    assert_eq!(out.status.code(), Some(0));
    let text = String::from_utf8(out.stdout).unwrap();
    let mut rows = csv::Reader::from_reader(text.as_bytes());
    assert_eq!(
        rows.headers().unwrap().iter().collect::<Vec<_>>(),
        ["name", "what", "error", "bound", "unit", "pass"]
    );
    let records: Vec<_> = rows.records().map(Result::unwrap).collect();
    assert_eq!(records.len(), checks.len());
    for (r, c) in records.iter().zip(checks) {
        assert_eq!(r[0], *c["name"].as_str().unwrap());
        assert_eq!(r[2].parse::<f64>().unwrap(), c["error"].as_f64().unwrap());
        assert_eq!(&r[5], "true");
    }
}

#[test]
fn same_command_same_bytes() {
    for args in [
        &["land", "--json"][..],
        &["table", "--json"],
        &["land", "--csv"],
    ] {
        let a = touchdown(args).stdout;
        let b = touchdown(args).stdout;
        assert!(!a.is_empty());
        assert_eq!(a, b, "{args:?}");
    }
}

#[test]
fn output_file_is_written_whole() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("table.csv");
    let out = touchdown(&["table", "--csv", "-o", path.to_str().unwrap()]);
    assert!(out.status.success() && out.stdout.is_empty());
    let written = std::fs::read(&path).unwrap();
    assert_eq!(written, touchdown(&["table", "--csv"]).stdout);
    // A path that is a folder fails and leaves the folder as it was.
    let out = touchdown(&["land", "-o", dir.path().to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    let names: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(names, [Path::new("table.csv").as_os_str()]);
}

#[test]
fn land_csv_has_every_sample_of_both_runs() {
    let out = touchdown(&["land", "--model", "1dof", "--csv", "--duration", "0.5"]);
    let text = String::from_utf8(out.stdout).unwrap();
    let mut lines = text.lines();
    assert_eq!(
        lines.next().unwrap(),
        "damper,t_s,stroke_m,stroke_rate_mps,c_ns_per_m,spring_n,total_n"
    );
    assert_eq!(lines.count(), 2 * 501);
}

/// `--set KEY=VALUE` reaches any input by its TOML key, read as a file is:
/// the value a file holds lands the same landing, a key set by its flag's
/// value lands as the flag does, and a value out of range or a line that
/// is not KEY=VALUE exits 2 naming the key and what is allowed.
#[test]
fn set_reaches_any_input_by_its_key() {
    let runs = |args: &[&str]| {
        let out = common::ok(&[&["land", "--json", "--no-rrd", "--tilt", "10"], args].concat());
        let doc: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        doc["runs"].clone()
    };
    assert_eq!(runs(&[]), runs(&["--set", "body.com_height_m=6.0"]));
    assert_eq!(
        runs(&["--velocity", "2.5"]),
        runs(&["--set", "velocity_mps=2.5"])
    );
    assert_ne!(runs(&[]), runs(&["--set", "gear.splay_deg=25"]));
    let out = touchdown(&["land", "--set", "body.com_height_m=5000"]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.contains("--set body.com_height_m") && err.contains("<= 1000"),
        "{err}"
    );
    let out = touchdown(&["land", "--set", "gravity"]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("expected KEY=VALUE"), "{err}");
}
