//! The landing-stability envelope against independent truth: a symmetric
//! vehicle's envelope over tilt azimuth repeats every 360/N degrees; the
//! edge found by bisection lies between an upright and a tipped landing,
//! inside the grid's bracket; the bytes do not depend on the thread count
//! or on sharding.

mod common;

use common::{ok, rel, touchdown};
use std::path::Path;
use touchdown::description::envelope::Envelope;
use touchdown::study::envelope::{self, EnvelopeReport};

/// An envelope file over tilt azimuth (0 to 360 at 15) x tilt (6 and 14
/// deg) for the booster on `legs` legs, in `dir`.
fn azimuth_envelope(dir: &Path, legs: usize, engine: &str) -> String {
    let booster = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/vehicles/booster.toml"
    ))
    .unwrap()
    .replace("legs = 4 ", &format!("legs = {legs} "));
    std::fs::write(dir.join("vehicle.toml"), booster).unwrap();
    let text = format!(
        r#"name = "azimuth"
vehicle = "vehicle.toml"
engine = "{engine}"
dampers = ["mr"]
[x]
input = "tilt_azimuth_deg"
from = 0.0
to = 360.0
steps = 25
[y]
input = "tilt_deg"
from = 6.0
to = 14.0
steps = 2
[boundary]
along = "y"
iterations = 0
"#
    );
    common::write_file(dir, &format!("azimuth-{legs}-{engine}.toml"), &text)
}

/// Every 360/N degrees of tilt azimuth the booster on N legs lands the
/// same: its legs are where they were, renumbered, so every figure (the
/// largest over the legs, or the body's) repeats, to 1e-7: the legs' places
/// come from cos and sin of other angles, and the friction solve settles
/// within its tolerance from another rounding.
#[test]
fn a_symmetric_envelope_repeats_every_360_over_n_degrees() {
    let dir = tempfile::tempdir().unwrap();
    // The reduced step to 1e-7; Rapier to 1e-4 (measured 2e-5: its solver
    // visits the joints in the legs' order, which the azimuth turns).
    for (engine, bound, legs) in [
        ("reduced", 1e-7, 3usize),
        ("reduced", 1e-7, 4),
        ("rapier", 1e-4, 3),
        ("rapier", 1e-4, 4),
    ] {
        let e = Envelope::load(&azimuth_envelope(dir.path(), legs, engine)).unwrap();
        assert_eq!(e.vehicle.gear.as_ref().unwrap().legs(), legs);
        let lines = e.envelope.axes().1.steps;
        let rows = envelope::run(&e, 0..lines, &|_| {}).unwrap();
        let r = EnvelopeReport::new(&e, &rows);
        // Every cell's outcome is counted, and the tipped ones are the
        // cells not upright (every one here is a landing).
        for c in &r.upright {
            let o = c.outcomes;
            assert_eq!(
                o.upright + o.tipping + o.tipped + o.moving,
                c.cells,
                "{c:?}"
            );
            assert_eq!(o.tipped, c.cells - c.upright, "{c:?}");
        }
        let period = 24 / legs; // grid steps of 15 degrees in 360 / N
        let mut compared = 0;
        let mut worst: f64 = 0.0;
        for j in 0..2 {
            for i in 0..25 - period {
                let kind = e.envelope.dampers[0];
                let (a, b) = (
                    r.cell(kind, i, j).unwrap(),
                    r.cell(kind, i + period, j).unwrap(),
                );
                let context = format!("{legs} legs, tilt {} at {} and {} deg", a.y, a.x, b.x);
                assert_eq!(a.upright, b.upright, "{context}");
                for (what, p, q) in [
                    ("tilt", a.max_tilt_deg, b.max_tilt_deg),
                    ("spring", a.peak_spring_n, b.peak_spring_n),
                    ("total", a.peak_total_n, b.peak_total_n),
                    ("decel", a.peak_decel_g, b.peak_decel_g),
                ] {
                    worst = worst.max(rel(p, q));
                    assert!(rel(p, q) < bound, "{engine} {context}: {what} {p} vs {q}");
                }
                compared += 1;
            }
        }
        assert_eq!(compared, 2 * (25 - period));
        eprintln!("{engine}, {legs} legs: figures repeat to {worst:.1e}");
        // Not the same everywhere: a leg down first loads it more than a
        // pair down together, so the figures do vary with azimuth.
        let kind = e.envelope.dampers[0];
        let (on_leg, between) = (
            r.cell(kind, 0, 1).unwrap(),
            r.cell(kind, period / 2, 1).unwrap(),
        );
        assert!(rel(on_leg.peak_spring_n, between.peak_spring_n) > 1e-3);
    }
}

/// The shipped slope-drift envelope: each edge point's bracket is an
/// upright and a tipped landing of the same line and law, 1/2^iterations of
/// a cell wide, inside the two neighbouring grid cells that differ.
#[test]
fn the_bisected_edge_lies_between_an_upright_and_a_tipped_landing() {
    let e = Envelope::load("slope-drift").unwrap();
    let lines = e.envelope.axes().1.steps;
    let rows = envelope::run(&e, 0..lines, &|_| {}).unwrap();
    let r = EnvelopeReport::new(&e, &rows);
    let (x, iterations) = (&e.envelope.x, e.envelope.boundary.iterations);
    let cell = (x.to - x.from) / (x.steps - 1) as f64;
    assert!(!r.edge.is_empty());
    for p in &r.edge {
        let at = |v: f64| {
            rows.iter()
                .find(|row| row.damper == p.damper && row.line == p.line && row.x == v)
                .unwrap()
        };
        let (below, above) = (at(p.from), at(p.to));
        assert_ne!(below.upright, above.upright, "{p:?}");
        assert_eq!(below.upright, p.upright_below);
        assert!(
            ((p.to - p.from) - cell / (1u64 << iterations) as f64).abs() < 1e-9,
            "{p:?}"
        );
        let i = ((p.from - x.from) / cell).floor() as usize;
        let (lo, hi) = (
            r.cell(p.damper, i, p.line).unwrap(),
            r.cell(p.damper, i + 1, p.line).unwrap(),
        );
        assert!(lo.x <= p.from && p.to <= hi.x, "{p:?}");
        assert_ne!(lo.upright, hi.upright, "{p:?}");
        // The tipped side tipped: not a problem, a tip-over.
        let tipped = if below.upright { above } else { below };
        assert!(
            tipped.tipped_over && tipped.problems.is_none(),
            "{tipped:?}"
        );
    }
    // Flat ground and no drift stand, with both laws.
    for &kind in &e.envelope.dampers {
        assert!(r.cell(kind, 0, 0).unwrap().upright);
    }
}

/// The same bytes with 1 and 2 threads, and from two shards merged.
#[test]
fn same_bytes_for_one_and_two_threads_and_for_merged_shards() {
    let dir = tempfile::tempdir().unwrap();
    let out = |name: &str| dir.path().join(name).to_string_lossy().into_owned();
    let run = |extra: &[&str], rows: &str| {
        let mut args = vec!["envelope", "--envelope", "slope-drift", "-q", "--json"];
        args.extend_from_slice(extra);
        args.extend_from_slice(&["--rows", rows]);
        ok(&args).stdout
    };
    let one = run(
        &["--threads", "1", "--plot", &out("plots1")],
        &out("one.csv"),
    );
    let two = run(
        &["--threads", "2", "--plot", &out("plots2")],
        &out("two.csv"),
    );
    assert_eq!(one, two);
    let read = |name: &str| std::fs::read(out(name)).unwrap();
    assert_eq!(read("one.csv"), read("two.csv"));
    // The heat maps: one per figure, the same bytes, each cell a square and
    // each edge point a dot (the JSON's edge, all laws).
    let report: serde_json::Value = serde_json::from_slice(&one).unwrap();
    let (cells, edge) = (
        report["cells"].as_array().unwrap().len(),
        report["edge"].as_array().unwrap().len(),
    );
    assert_eq!(cells, 13 * 5 * 2);
    // The engine at the top, as `land`'s scenario has it (was only in the
    // cells), and the cells' own.
    assert_eq!(report["engine"], "rapier");
    assert!(
        report["cells"]
            .as_array()
            .unwrap()
            .iter()
            .all(|c| c["engine"] == "rapier")
    );
    // Each cell's problems are a list, as `land`'s JSON has them (was null
    // for a landing, a joined string for the rest): empty here.
    for cell in report["cells"].as_array().unwrap() {
        assert_eq!(cell["problems"], serde_json::json!([]), "{cell}");
    }
    for figure in ["tilt", "spring", "total", "decel"] {
        let name = format!("envelope-slope-drift-{figure}.svg");
        let svg = read(&format!("plots1/{name}"));
        assert_eq!(svg, read(&format!("plots2/{name}")), "{name}");
        let svg = String::from_utf8(svg).unwrap();
        assert!(svg.starts_with("<svg"), "{name}");
        assert_eq!(svg.matches("<circle").count(), edge, "{name}");
        assert!(svg.matches("<rect").count() > cells, "{name}");
    }
    run(&["--shard", "1/2"], &out("b.csv"));
    run(&["--shard", "0/2"], &out("a.csv"));
    let merged = run(
        &["--merge", &out("b.csv"), &out("a.csv")],
        &out("merged.csv"),
    );
    assert_eq!(merged, one);
    assert_eq!(read("merged.csv"), read("one.csv"));
    // A shard missing is named.
    let part = touchdown(&[
        "envelope",
        "--envelope",
        "slope-drift",
        "--merge",
        &out("a.csv"),
    ]);
    let err = String::from_utf8_lossy(&part.stderr);
    assert_eq!(part.status.code(), Some(2), "{err}");
    assert!(err.contains("no file has line 2"), "{err}");
}

/// Bad envelope files say what is wrong, exit 2.
#[test]
fn bad_envelope_files_are_named() {
    let dir = tempfile::tempdir().unwrap();
    let shipped = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/envelopes/slope-drift.toml"
    ))
    .unwrap();
    for (edit, want) in [
        (("steps = 13 ", "steps = 0 "), "x.steps = 0 is out of range"),
        (
            ("to = 12.0", "to = 50.0"),
            "x.to (of slope_deg) = 50 is out of range",
        ),
        (
            ("input = \"drift_mps\"", "input = \"slope_deg\""),
            "y.input is x.input again",
        ),
        (
            ("iterations = 6 ", "iterations = 6\nbisect = 3 "),
            "unknown field `bisect`",
        ),
        (
            ("input = \"slope_deg\"", "input = \"colour\""),
            "unknown variant `colour`",
        ),
    ] {
        let path = dir.path().join("bad.toml");
        assert!(shipped.contains(edit.0), "{edit:?}");
        std::fs::write(&path, shipped.replacen(edit.0, edit.1, 1)).unwrap();
        let out = touchdown(&["envelope", "--envelope", path.to_str().unwrap()]);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{err}");
        assert!(err.contains(want), "{want}: {err}");
    }
}

/// The gear is an input too: on an 8-degree slope, set down at 0.1 m/s, the
/// shipped booster (hips 1.83 m out) tips over and the same booster with
/// its hips 5 m out stands (the guide's table, as an envelope); a grid
/// that makes the gear impossible is refused before it lands.
#[test]
fn a_wider_stance_stands_where_the_shipped_one_tips() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("slope8.toml"),
        "id = \"slope8\"\nvelocity_mps = 0.1\nsurface = \"medium\"\nslope_deg = 8.0\n\
         [sim]\nduration_s = 10.0\n",
    )
    .unwrap();
    let file = dir.path().join("stance.toml");
    let envelope = |vehicle: &str, from: f64| {
        format!(
            "name = \"stance\"\nvehicle = \"{vehicle}\"\nscenario = \"slope8.toml\"\n\
             dampers = [\"passive\"]\n\
             [x]\ninput = \"hip_radius_m\"\nfrom = {from:?}\nto = 5.0\nsteps = 2\n\
             [y]\ninput = \"mu\"\nfrom = 0.6\nto = 0.6\nsteps = 1\n"
        )
    };
    std::fs::write(&file, envelope("booster", 1.83)).unwrap();
    let e = Envelope::load(file.to_str().unwrap()).unwrap();
    let rows = envelope::run(&e, 0..1, &|_| {}).unwrap();
    let r = EnvelopeReport::new(&e, &rows);
    let kind = touchdown::damper::DamperKind::Passive;
    let (narrow, wide) = (r.cell(kind, 0, 0).unwrap(), r.cell(kind, 1, 0).unwrap());
    assert!(narrow.tipped_over && !narrow.upright, "{narrow:?}");
    assert!(wide.upright && wide.max_tilt_deg < 20.0, "{wide:?}");
    assert_eq!(r.edge.len(), 1);
    assert!(1.83 < r.edge[0].at && r.edge[0].at < 5.0, "{:?}", r.edge);
    // The paper leg's struts are vertical: hips at 0 m put every foot in
    // one place.
    std::fs::write(&file, envelope("paper-leg", 0.0)).unwrap();
    let out = touchdown(&["envelope", "--envelope", file.to_str().unwrap()]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.contains("hip_radius_m = 0, mu = 0.6 on the grid") && err.contains("feet overlap"),
        "{err}"
    );
}

/// A merge joins only the shards of one envelope's setup (issue 25, item
/// 3): a shard of a wider grid, of another y input, run with other
/// iterations or from another base scenario is refused with exit 2, naming the
/// file, though its envelope's name and lines fit; the run's own shards
/// merge; rows from before the setup column are refused, not trusted.
#[test]
fn a_merge_joins_only_the_shards_of_one_setup() {
    let dir = tempfile::tempdir().unwrap();
    let write = |name: &str, x_to: f64, y_input: &str, iterations: usize, scenario: &str| {
        let text = format!(
            r#"name = "small"
scenario = "{scenario}"
vehicle = "booster"
engine = "reduced"
dampers = ["mr"]
duration_s = 0.2
[x]
input = "tilt_deg"
from = 0.0
to = {x_to}
steps = 2
[y]
input = "{y_input}"
from = 0.0
to = 1.0
steps = 2
[boundary]
along = "x"
iterations = {iterations}
"#
        );
        common::write_file(dir.path(), name, &text)
    };
    let base = write("base.toml", 10.0, "drift_mps", 1, "S2");
    let rows = |file: &str, shard: &str| {
        let out = dir
            .path()
            .join(format!("{file}-{shard}.csv").replace('/', "of"));
        let rows = out.to_string_lossy().into_owned();
        ok(&[
            "envelope",
            "--envelope",
            file,
            "--shard",
            shard,
            "-q",
            "--rows",
            &rows,
        ]);
        rows
    };
    let mine = rows(&base, "1/2");
    let merge = |other: &str| {
        touchdown(&[
            "envelope",
            "--envelope",
            &base,
            "-q",
            "--merge",
            other,
            &mine,
        ])
    };
    let own_rows = rows(&base, "0/2");
    let own = merge(&own_rows);
    assert!(
        own.status.success(),
        "{}",
        String::from_utf8_lossy(&own.stderr)
    );
    // A shard's rows given twice are named so, not a cut-short file.
    let text = std::fs::read_to_string(&own_rows).unwrap();
    let body: String = text.lines().skip(1).map(|l| format!("{l}\n")).collect();
    let doubled = common::write_file(dir.path(), "doubled.csv", &(text + &body));
    let out = merge(&doubled);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("rows given twice"), "{err}");
    for (name, x_to, y_input, iterations, scenario) in [
        ("wider.toml", 14.0, "drift_mps", 1, "S2"),
        ("other-y.toml", 10.0, "mu", 1, "S2"),
        ("iterations.toml", 10.0, "drift_mps", 2, "S2"),
        ("scenario.toml", 10.0, "drift_mps", 1, "S3"),
    ] {
        let other = rows(&write(name, x_to, y_input, iterations, scenario), "0/2");
        let out = merge(&other);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{name}: {err}");
        assert!(
            err.contains(&other) && err.contains("another setup"),
            "{name}: {err}"
        );
    }
    // An earlier touchdown's rows: the setup column gone.
    let first = rows(&base, "0/2");
    let text = std::fs::read_to_string(&first).unwrap();
    let setup = text
        .lines()
        .next()
        .unwrap()
        .split(',')
        .position(|c| c == "setup")
        .unwrap();
    let old: String = text
        .lines()
        .map(|l| {
            let mut cells: Vec<&str> = l.split(',').collect();
            cells.remove(setup);
            cells.join(",") + "\n"
        })
        .collect();
    std::fs::write(&first, old).unwrap();
    let out = merge(&first);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("carry no setup"), "{err}");
}
