//! Every numeric input by its key (`description::inputs::INPUTS`), walked
//! through each place that reaches inputs by key: `--set KEY=VALUE` on the
//! command line, an envelope's axis, a campaign's dispersion and its rows'
//! columns. Nothing here names an input: a new one in the registry is
//! walked as it is added.

use clap::Parser;
use touchdown::cli::{Cli, Command};
use touchdown::description::Scenario;
use touchdown::description::Vehicle;
use touchdown::description::envelope::Envelope;
use touchdown::description::inputs::{INPUTS, Input};

mod common;

/// An input on the booster at S2 (on soil where the input is soil's): its
/// value there, and another in its range.
struct Walk {
    soil: bool,
    now: f64,
    value: f64,
}

fn walk(input: &Input) -> Walk {
    let v = Vehicle::load("booster").unwrap();
    let mut s = Scenario::load("S2").unwrap();
    let soil = input.get(&v, &s).is_none();
    if soil {
        s.ground_model = Some(touchdown::description::GroundModel::Soil);
    }
    let now = input
        .get(&v, &s)
        .unwrap_or_else(|| panic!("{} has no value on the booster", input.key));
    let value = other_value(input, now);
    Walk { soil, now, value }
}

/// S2 on soil, written in `dir`: its path.
fn soil_scenario(dir: &std::path::Path) -> String {
    let s2 = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios/S2.toml"));
    let text = s2
        .unwrap()
        .replace("[sim]", "ground_model = \"soil\"\n\n[sim]");
    common::write_file(dir, "soil.toml", &text)
}

/// A value in the input's range other than the booster's.
fn other_value(input: &Input, now: f64) -> f64 {
    [now * 1.05, now * 0.95, now + 2.0, now + 0.5, now - 0.5]
        .into_iter()
        .find(|&x| {
            x != now
                && input
                    .field
                    .check(x, &touchdown::error::Origin::CommandLine)
                    .is_ok()
        })
        .unwrap_or_else(|| panic!("no value near {now} for {}", input.key))
}

#[test]
fn every_input_is_set_by_its_toml_key_on_the_command_line() {
    for input in INPUTS {
        let Walk { soil, value, .. } = walk(input);
        let set = format!("{}={value}", input.field.key);
        let mut argv = vec![
            "touchdown",
            "land",
            "--set",
            &set,
            "--duration",
            "0.01",
            "--no-rrd",
        ];
        if soil {
            argv.extend(["--ground-model", "soil"]);
        }
        let cli = Cli::try_parse_from(&argv).unwrap();
        let Command::Land(args) = cli.command else {
            unreachable!()
        };
        let (s, v, changed) =
            touchdown::cli::args::landing(&args.scenario, &args.vehicle, args.model)
                .unwrap_or_else(|e| panic!("{set}: {e}"));
        assert_eq!(input.get(&v, &s), Some(value), "{set}");
        assert!(
            changed.iter().any(|c| c == input.field.key),
            "{set}: {changed:?}"
        );
    }
}

#[test]
fn every_input_is_an_envelope_axis() {
    let dir = tempfile::tempdir().unwrap();
    let soil = soil_scenario(dir.path());
    for input in INPUTS {
        let Walk {
            soil: on_soil,
            now,
            value,
        } = walk(input);
        // The other axis gives the directions a magnitude to turn.
        let y = match input.key {
            "velocity_mps" => "mu",
            _ => "velocity_mps",
        };
        let y = match input.key {
            "tilt_azimuth_deg" => "tilt_deg",
            "drift_azimuth_deg" => "drift_mps",
            "slope_azimuth_deg" => "slope_deg",
            _ => y,
        };
        let scenario = if on_soil { soil.as_str() } else { "S2" };
        let text = format!(
            "name = \"walk\"\nvehicle = \"booster\"\nscenario = '{scenario}'\ndampers = [\"mr\", \"passive\"]\n\
             [x]\ninput = \"{}\"\nfrom = {now:?}\nto = {value:?}\nsteps = 2\n\
             [y]\ninput = \"{y}\"\nfrom = 0.5\nto = 2.0\nsteps = 2\n",
            input.key
        );
        let path = common::write_file(dir.path(), "walk.toml", &text);
        let loaded = Envelope::load(&path).unwrap_or_else(|e| panic!("{}: {e}", input.key));
        assert_eq!(loaded.envelope.x.input.key(), input.key);
        for x in [now, value] {
            let (v, s) = loaded.at(x, 1.0);
            assert_eq!(input.get(&v, &s), Some(x), "{}", input.key);
        }
    }
}

/// A campaign over `key` from `lo` to `hi`, landed on `scenario`.
fn campaign_over(dir: &std::path::Path, key: &str, lo: f64, hi: f64, scenario: &str) -> String {
    let (lo, hi) = if lo <= hi { (lo, hi) } else { (hi, lo) };
    common::write_file(
        dir,
        "walk-campaign.toml",
        &format!(
            "name = \"walk\"\nvehicle = \"booster\"\nscenario = '{scenario}'\n\
             dampers = [\"mr\"]\nmodel = \"1dof\"\nsamples = 6\nseed = 7\n\
             [dispersions]\n\"{key}\" = {{ dist = \"uniform\", min = {lo:?}, max = {hi:?} }}\n"
        ),
    )
}

#[test]
fn every_input_is_a_dispersion() {
    let dir = tempfile::tempdir().unwrap();
    let soil = soil_scenario(dir.path());
    for input in INPUTS {
        let Walk {
            soil: on_soil,
            now,
            value,
        } = walk(input);
        let path = campaign_over(
            dir.path(),
            input.key,
            now,
            value,
            if on_soil { &soil } else { "S2" },
        );
        let c = touchdown::description::Campaign::load(&path)
            .unwrap_or_else(|e| panic!("{}: {e}", input.key));
        let (lo, hi) = (now.min(value), now.max(value));
        let mut drawn = Vec::new();
        for i in 0..6 {
            let (v, s) = c.apply(&c.draw(i));
            let x = input.get(&v, &s).unwrap();
            assert!(
                (lo..=hi).contains(&x),
                "{}: {x} outside [{lo}, {hi}]",
                input.key
            );
            drawn.push(x);
        }
        // Drawn, not the base value six times over.
        assert!(
            drawn.iter().any(|&x| x != drawn[0]),
            "{}: {drawn:?}",
            input.key
        );
    }
}

/// An input beyond the ten every row carries is a column of its own: in
/// the CSV and the Arrow file, read back by `merge` as it was written.
#[test]
fn a_dispersed_input_is_a_column_of_the_rows() {
    let dir = tempfile::tempdir().unwrap();
    let path = common::write_file(
        dir.path(),
        "two.toml",
        "name = \"two\"\nvehicle = \"booster\"\ndampers = [\"mr\", \"passive\"]\n\
         model = \"1dof\"\nsamples = 6\nseed = 7\n[dispersions]\n\
         velocity_mps = { dist = \"uniform\", min = 2.0, max = 4.0 }\n\
         \"damper.mr.zeta\" = { dist = \"uniform\", min = 0.3, max = 0.9 }\n\
         splay_deg = { dist = \"uniform\", min = 10.0, max = 20.0 }\n",
    );
    let c = touchdown::description::Campaign::load(&path).unwrap();
    let rows = dir.path().join("rows.csv");
    let arrow = dir.path().join("rows.arrow");
    common::ok(&[
        "batch",
        "--campaign",
        &path,
        "--rows",
        rows.to_str().unwrap(),
        "--arrow",
        arrow.to_str().unwrap(),
        "-q",
    ]);
    let text = std::fs::read_to_string(&rows).unwrap();
    let header: Vec<&str> = text.lines().next().unwrap().split(',').collect();
    // The registry's order: splay before the damper's zeta.
    assert_eq!(header[header.len() - 2..], ["splay_deg", "damper.mr.zeta"]);
    let read = touchdown::campaign::shard::read_rows(&rows).unwrap();
    assert_eq!(read.len(), 12);
    for row in &read {
        let draw = c.draw(row.sample);
        let want: Vec<(&str, f64)> = draw.others.iter().map(|&(i, x)| (i.key, x)).collect();
        assert_eq!(row.inputs, want);
        assert_eq!(row.velocity_mps, draw.velocity_mps);
    }
    // Shards merge to the whole file, columns and all.
    let mut shards = Vec::new();
    for shard in ["0/2", "1/2"] {
        let out = dir.path().join(format!("shard-{}.csv", &shard[..1]));
        common::ok(&[
            "batch",
            "--campaign",
            &path,
            "--shard",
            shard,
            "--rows",
            out.to_str().unwrap(),
            "-q",
        ]);
        shards.push(out.to_string_lossy().into_owned());
    }
    let merged = dir.path().join("merged.csv");
    common::ok(&[
        "merge",
        &shards[0],
        &shards[1],
        "--rows",
        merged.to_str().unwrap(),
    ]);
    assert_eq!(std::fs::read_to_string(&merged).unwrap(), text);
    let table = common::ipc::read_arrow(&arrow);
    for key in ["splay_deg", "damper.mr.zeta"] {
        assert_eq!(table["types"][key], "double", "{key}");
        let want: Vec<serde_json::Value> = read
            .iter()
            .map(|r| serde_json::json!(r.inputs.iter().find(|(k, _)| *k == key).unwrap().1))
            .collect();
        assert_eq!(
            table["columns"][key],
            serde_json::Value::Array(want),
            "{key}"
        );
    }
}

/// Shards that disperse different inputs are not one run: merge refuses
/// them, naming both lists.
#[test]
fn shards_of_other_dispersions_do_not_merge() {
    let dir = tempfile::tempdir().unwrap();
    let mut files = Vec::new();
    for (i, extra) in [
        "",
        "splay_deg = { dist = \"uniform\", min = 10.0, max = 20.0 }\n",
    ]
    .into_iter()
    .enumerate()
    {
        let path = common::write_file(
            dir.path(),
            &format!("c{i}.toml"),
            &format!(
                "name = \"same\"\nvehicle = \"booster\"\ndampers = [\"mr\"]\nmodel = \"1dof\"\n\
                 samples = 4\nseed = 7\n[dispersions]\n\
                 velocity_mps = {{ dist = \"uniform\", min = 2.0, max = 4.0 }}\n{extra}"
            ),
        );
        let rows = dir.path().join(format!("rows{i}.csv"));
        let shard = format!("{i}/2");
        common::ok(&[
            "batch",
            "--campaign",
            &path,
            "--shard",
            &shard,
            "--rows",
            rows.to_str().unwrap(),
            "-q",
        ]);
        files.push(rows.to_string_lossy().into_owned());
    }
    let out = common::touchdown(&["merge", &files[0], &files[1]]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.contains("disperses other inputs (splay_deg)") && err.contains("none beyond the ten"),
        "{err}"
    );
}
