//! One landing, one set of figures: the same landing reported through
//! `land`, a `batch` row and `pareto` gives the same numbers, because each
//! figure (settle time, bottoming, peak deceleration) is defined once, on
//! the landing (`LandingRun`), and every command reports it from there.

mod common;

use common::ok;

fn json(args: &[&str]) -> serde_json::Value {
    serde_json::from_slice(&ok(args).stdout).expect("JSON")
}

/// `a` equals `b` to the last bits a kN or cm conversion leaves.
fn same(what: &str, a: f64, b: f64) {
    assert!(
        (a - b).abs() <= 1e-12 * b.abs().max(1e-300),
        "{what}: {a} against {b}"
    );
}

#[test]
fn a_batch_row_is_the_landing_land_reports() {
    let dir = tempfile::tempdir().unwrap();
    for model in ["1dof", "3d"] {
        let rows = dir.path().join(format!("{model}.csv"));
        common::batch_rows(&rows, 2, &["--model", model]);
        let mut reader = csv::Reader::from_path(&rows).unwrap();
        let header = reader.headers().unwrap().clone();
        for record in reader.records() {
            let record = record.unwrap();
            let cell = |name: &str| &record[header.iter().position(|h| h == name).unwrap()];
            let flags = [
                ("--velocity", "velocity_mps"),
                ("--tilt", "tilt_deg"),
                ("--tilt-azimuth", "tilt_azimuth_deg"),
                ("--drift", "drift_mps"),
                ("--drift-azimuth", "drift_azimuth_deg"),
                ("--ground-stiffness", "ground_stiffness_n_per_m"),
                ("--mu", "mu"),
                ("--mass", "mass_kg"),
            ];
            let mut args = vec![
                "land",
                "--vehicle",
                "booster",
                "--scenario",
                "S2",
                "--model",
                model,
                "--damper",
                cell("damper"),
                "--no-rrd",
                "--json",
            ];
            // The 1-DOF leg is refused the sideways inputs it has no place
            // for; the campaign draws them all the same, for its 3D twin.
            let sideways = ["--tilt-azimuth", "--drift", "--drift-azimuth", "--mu"];
            for (flag, column) in flags {
                if model == "3d" || !sideways.contains(&flag) {
                    args.extend([flag, cell(column)]);
                }
            }
            let doc = json(&args);
            let run = &doc["runs"][0];
            let number = |name: &str| cell(name).parse::<f64>().unwrap();
            let what = format!("{model} sample {} {}", cell("sample"), cell("damper"));
            same(
                &format!("{what} peak spring"),
                run["peak_spring_kn"].as_f64().unwrap() * 1e3,
                number("peak_spring_n"),
            );
            same(
                &format!("{what} peak total"),
                run["peak_total_kn"].as_f64().unwrap() * 1e3,
                number("peak_total_n"),
            );
            same(
                &format!("{what} stroke"),
                run["max_disp_cm"].as_f64().unwrap() / 1e2,
                number("max_stroke_m"),
            );
            // Empty in the row where the JSON has null.
            let settle = run["settle_s"].as_f64().map(|s| s.to_string());
            assert_eq!(settle.as_deref().unwrap_or(""), cell("settle_s"), "{what}");
            // Both say whether it bottomed out: the booster has a gear, in
            // 1-DOF as in 3D.
            assert_eq!(
                run["bottomed_out"]
                    .as_bool()
                    .map(|b| b.to_string())
                    .as_deref(),
                Some(cell("bottomed_out")),
                "{what}"
            );
            if model == "3d" {
                same(
                    &format!("{what} peak deceleration"),
                    run["vehicle"]["peak_decel_g"].as_f64().unwrap(),
                    number("peak_decel_g"),
                );
            }
        }
    }
}

#[test]
fn a_pareto_law_is_the_landing_land_reports() {
    let dir = tempfile::tempdir().unwrap();
    let svg = dir.path().join("front.svg");
    let front = json(&["pareto", "--json", "--svg", svg.to_str().unwrap()]);
    let land = json(&[
        "land", "--model", "1dof", "--damper", "mr", "--json", "--no-rrd",
    ]);
    let point = &front["laws"]
        .as_array()
        .unwrap()
        .iter()
        .find(|l| l["law"] == "mr")
        .unwrap()["point"];
    let run = &land["runs"][0];
    for key in ["peak_spring_kn", "peak_total_kn", "max_disp_cm"] {
        same(
            key,
            point[key].as_f64().unwrap(),
            run[key].as_f64().unwrap(),
        );
    }
}
