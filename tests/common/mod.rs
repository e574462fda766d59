//! What the integration tests share: the built binary, the readers of what
//! it writes (`rrd`: the rerun crate's decoder; `ipc`: the arrow crate's),
//! and, for the cross-check in `tests/readers.rs` only, the Python that
//! holds the official ones (rerun-sdk, and pyarrow with it).
#![allow(dead_code)] // each test file uses its own part

pub mod ipc;
pub mod rrd;

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// |a - b| / |b|.
pub fn rel(a: f64, b: f64) -> f64 {
    ((a - b) / b).abs()
}

/// One `kind` law of `v`'s dampers per strut of `model`, sized for it: what
/// a test stepping an engine itself hands it.
pub fn laws(
    v: &touchdown::description::Vehicle,
    model: &touchdown::model::three_d::ThreeDModel,
    kind: touchdown::damper::DamperKind,
) -> Vec<touchdown::damper::Damper> {
    (0..model.legs())
        .map(|_| v.damper.build(kind, &model.sizing))
        .collect()
}

/// Write `text` to file `name` in `dir`: its path, for a flag.
pub fn write_file(dir: &Path, name: &str, text: &str) -> String {
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path.to_string_lossy().into_owned()
}

/// A heightfield file of `f(x, y)` over a square of side `2 half` at
/// `spacing`, centred on 0, in `dir`.
pub fn heightfield(
    dir: &std::path::Path,
    name: &str,
    half: f64,
    spacing: f64,
    f: impl Fn(f64, f64) -> f64,
) -> String {
    let n = (2.0 * half / spacing).round() as usize + 1;
    let at = |i: usize| -half + i as f64 * spacing;
    let grid = touchdown::description::terrain::Heightfield {
        spacing_m: spacing,
        origin_m: Some([-half, -half]),
        heights_m: (0..n)
            .map(|j| (0..n).map(|i| f(at(i), at(j))).collect())
            .collect(),
    };
    let path = dir.join(name);
    std::fs::write(&path, toml::to_string(&grid).unwrap()).unwrap();
    path.to_string_lossy().into_owned()
}

/// Run the `touchdown` binary.
pub fn touchdown(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_touchdown"))
        .args(args)
        .output()
        .expect("runs")
}

/// Run the `touchdown` binary in folder `cwd` (for what it writes to
/// `out/` by default).
pub fn touchdown_in(cwd: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_touchdown"))
        .args(args)
        .current_dir(cwd)
        .output()
        .expect("runs")
}

/// Run it and insist that it succeeds.
pub fn ok(args: &[&str]) -> Output {
    let out = touchdown(args);
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    out
}

/// `touchdown batch --campaign dispersed-s2 --samples N -q --rows FILE`,
/// plus `extra`, insisting that it succeeds: the rows file's text.
pub fn batch_rows(rows: &Path, samples: usize, extra: &[&str]) -> String {
    let samples = samples.to_string();
    let rows_arg = rows.to_str().expect("a UTF-8 path");
    let base = [
        "batch",
        "--campaign",
        "dispersed-s2",
        "--samples",
        &samples,
        "-q",
    ];
    ok(&[&base[..], &["--rows", rows_arg], extra].concat());
    std::fs::read_to_string(rows).expect("batch wrote its rows")
}

/// $TOUCHDOWN_PYTHON, else the .venv that `.ci/run` makes.
pub fn python() -> PathBuf {
    if let Ok(p) = std::env::var("TOUCHDOWN_PYTHON") {
        return PathBuf::from(p);
    }
    let venv = Path::new(env!("CARGO_MANIFEST_DIR")).join(".venv/bin/python");
    assert!(
        venv.exists(),
        "the official Python readers are missing (only tests/readers.rs needs them): python3 -m venv .venv && .venv/bin/pip install rerun-sdk==0.36.3 (or set TOUCHDOWN_PYTHON)"
    );
    venv
}

/// Run one of the tests' Python readers on `file` and parse what it prints.
pub fn read_with_python(script: &str, file: &Path) -> serde_json::Value {
    let out = Command::new(python())
        .arg(
            Path::new(env!("CARGO_MANIFEST_DIR"))
                .join("tests")
                .join(script),
        )
        .arg(file)
        .output()
        .expect("python runs");
    assert!(
        out.status.success(),
        "{script} failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("the reader prints JSON")
}

/// The peaks a comparison of two legs looks at, by name.
pub fn leg_peaks(l: &touchdown::metrics::LegMetrics) -> [(&'static str, f64); 3] {
    [
        ("spring", l.peak_spring_n),
        ("total", l.peak_total_n),
        ("stroke", l.max_stroke_m),
    ]
}

/// Assert that leg `got` is within `tolerance` (relative) of leg `want` on
/// each peak spring force, peak total force and stroke, except those
/// `skip` names; return the largest relative difference. `context` says
/// which landing, in a failure's message.
pub fn assert_peaks_close(
    got: &touchdown::metrics::LegMetrics,
    want: &touchdown::metrics::LegMetrics,
    tolerance: f64,
    skip: impl Fn(&str) -> bool,
    context: impl std::fmt::Display,
) -> f64 {
    let mut worst: f64 = 0.0;
    for ((name, a), (_, b)) in leg_peaks(got).into_iter().zip(leg_peaks(want)) {
        if skip(name) {
            continue;
        }
        let e = rel(a, b);
        worst = worst.max(e);
        assert!(
            e <= tolerance,
            "{context}: {name} {a} vs {b}: {:.4}% > {:.4}%",
            e * 100.0,
            tolerance * 100.0
        );
    }
    worst
}
