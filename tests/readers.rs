//! The tests' own readers against the official ones: the rerun crate's
//! decoder against the Python `rerun-sdk` of the same version, the arrow
//! crate's IPC reader against pyarrow, on the same files. They need the
//! Python readers, so they are `#[ignore]`d: `.ci/run` installs them and
//! runs these with `cargo test --release -- --ignored`.

mod common;

use common::{ok, read_with_python};
use serde_json::Value;

#[test]
#[ignore = "needs the Python readers (.ci/run installs them)"]
fn rerun_sdk_reads_what_the_rust_decoder_reads() {
    let dir = tempfile::tempdir().unwrap();
    for (name, args) in [
        ("3d", &["land", "--legs", "4", "--tilt", "10"][..]),
        ("1dof", &["land", "--model", "1dof", "--damper", "all"][..]),
        (
            "terrain",
            &[
                "land",
                "--scenario",
                "scenarios/terrain/crater-rim.toml",
                "--duration",
                "0.5",
            ][..],
        ),
    ] {
        let rrd = dir.path().join(format!("{name}.rrd"));
        ok(&[args, &["--rrd", rrd.to_str().unwrap()]].concat());
        let rust = common::rrd::read_rrd(&rrd);
        let python = read_with_python("rrd_read.py", &rrd);
        let entities: Vec<&str> = python["entities"]
            .as_array()
            .unwrap()
            .iter()
            .map(|e| e.as_str().unwrap())
            .collect();
        let ours: Vec<&str> = rust.entities.iter().map(String::as_str).collect();
        assert_eq!(ours, entities, "{name}: entities");
        let rows = python["rows"].as_object().unwrap();
        assert_eq!(rows.len(), rust.rows.len(), "{name}: timed entities");
        for (path, n) in rows {
            assert_eq!(
                Some(rust.rows(path)),
                n.as_u64().map(|n| n as usize),
                "{name} {path}"
            );
        }
        let series = python["series"].as_object().unwrap();
        assert_eq!(series.len(), rust.series.len(), "{name}: series");
        for (path, values) in series {
            let values: Vec<f64> = values
                .as_array()
                .unwrap()
                .iter()
                .map(|v| v.as_f64().unwrap())
                .collect();
            assert_eq!(rust.series[path], values, "{name} {path}");
        }
    }
}

#[test]
#[ignore = "needs the Python readers (.ci/run installs them)"]
fn pyarrow_reads_what_the_arrow_crate_reads() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("rows.arrow");
    ok(&[
        "batch",
        "--campaign",
        "dispersed-s2",
        "--samples",
        "40",
        "-q",
        "--arrow",
        file.to_str().unwrap(),
    ]);
    let rust = common::ipc::read_arrow(&file);
    let python: Value = read_with_python("arrow_read.py", &file);
    assert_eq!(rust["rows"], 80);
    assert_eq!(rust, python);
}
