//! Campaigns: the draws follow their distributions, the landings are the
//! models' own, the summary is the rows', and the bytes depend on the inputs
//! only (not on threads, shards or the order shards are merged in).

mod common;

use common::{ok, touchdown};
use std::path::Path;
use touchdown::campaign::{self, summary};
use touchdown::damper::DamperKind;
use touchdown::description::{Campaign, Distribution, LoadedCampaign};
use touchdown::model::ModelKind;
use touchdown::model::one_dof::OneDofLanding;

fn shipped() -> LoadedCampaign {
    Campaign::load("dispersed-s2").unwrap()
}

fn mean_sd(x: &[f64]) -> (f64, f64) {
    let m = x.iter().sum::<f64>() / x.len() as f64;
    let v = x.iter().map(|v| (v - m).powi(2)).sum::<f64>() / (x.len() - 1) as f64;
    (m, v.sqrt())
}

/// 20,000 draws: each input's sample mean and sd within 4 standard errors
/// of the distribution's, every value inside its bounds.
#[test]
fn draws_follow_their_distributions() {
    let c = shipped();
    let n = 20_000;
    let draws: Vec<_> = (0..n).map(|i| c.draw(i)).collect();
    let d = &c.campaign.dispersions;
    let check = |name: &str, dist: Distribution, values: Vec<f64>| {
        let (m, s) = mean_sd(&values);
        let (want_m, want_s, lo, hi) = match dist {
            Distribution::Uniform { min, max } => {
                ((min + max) / 2.0, (max - min) / 12f64.sqrt(), min, max)
            }
            Distribution::Normal { mean, sd } => (mean, sd, f64::MIN, f64::MAX),
            Distribution::TruncatedNormal { mean, sd, min, max } => {
                // The half-normal of the shipped drift: mean sd sqrt(2/pi)
                // and sd sd sqrt(1 - 2/pi), its tail past 1 m/s (3.3 sd) aside.
                assert_eq!((mean, min), (0.0, 0.0), "{name}");
                let p = 2.0 / std::f64::consts::PI;
                (sd * p.sqrt(), sd * (1.0 - p).sqrt(), min, max)
            }
        };
        let se = want_s / (n as f64).sqrt();
        assert!(
            (m - want_m).abs() < 4.0 * se,
            "{name}: mean {m} vs {want_m}"
        );
        assert!(
            (s - want_s).abs() < 0.03 * want_s,
            "{name}: sd {s} vs {want_s}"
        );
        assert!(values.iter().all(|v| (lo..=hi).contains(v)), "{name}");
    };
    check(
        "velocity",
        d.get("velocity_mps").unwrap(),
        draws.iter().map(|d| d.velocity_mps).collect(),
    );
    check(
        "tilt",
        d.get("tilt_deg").unwrap(),
        draws.iter().map(|d| d.tilt_deg).collect(),
    );
    check(
        "drift",
        d.get("drift_mps").unwrap(),
        draws.iter().map(|d| d.drift_mps).collect(),
    );
    check(
        "ground",
        d.get("ground_stiffness_n_per_m").unwrap(),
        draws.iter().map(|d| d.ground_stiffness_n_per_m).collect(),
    );
    check(
        "mass",
        d.get("mass_kg").unwrap(),
        draws.iter().map(|d| d.mass_kg).collect(),
    );
    // Inputs are independent: velocity and mass uncorrelated.
    let (mv, sv) = mean_sd(&draws.iter().map(|d| d.velocity_mps).collect::<Vec<_>>());
    let (mm, sm) = mean_sd(&draws.iter().map(|d| d.mass_kg).collect::<Vec<_>>());
    let r = draws
        .iter()
        .map(|d| (d.velocity_mps - mv) * (d.mass_kg - mm))
        .sum::<f64>()
        / ((n - 1) as f64 * sv * sm);
    assert!(r.abs() < 4.0 / (n as f64).sqrt(), "correlation {r}");
}

/// Every row is the 1-DOF model's own landing of the drawn inputs: the
/// same figures as landing that scenario directly.
#[test]
fn rows_are_the_models_landings() {
    let c = shipped();
    let rows = campaign::run(&c, 0..5, &|_| {}).unwrap();
    assert_eq!(rows.len(), 10);
    for r in &rows {
        let (v, s) = c.apply(&c.draw(r.sample));
        assert_eq!(s.velocity_mps, r.velocity_mps);
        let direct = OneDofLanding::new(&v, &s).run(&v.damper, r.damper);
        assert_eq!(r.peak_spring_n, direct.peak_spring_n());
        assert_eq!(r.peak_total_n, direct.peak_total_n());
        assert_eq!(r.max_stroke_m, direct.max_stroke_m());
    }
    assert_eq!(
        rows.iter().map(|r| r.damper).take(2).collect::<Vec<_>>(),
        [DamperKind::Mr, DamperKind::Passive]
    );
}

/// A campaign that disperses nothing lands the base scenario every time:
/// the study's S2 (Table 2: MR 55.1 kN spring, passive 91.1 kN).
#[test]
fn undispersed_campaign_is_the_base_scenario() {
    let mut c = shipped();
    c.campaign.dispersions = Default::default();
    c.campaign.samples = 3;
    let rows = campaign::run(&c, 0..3, &|_| {}).unwrap();
    let s = summary::summarise(&rows).unwrap();
    let (mr, passive) = (&s.dampers[0], &s.dampers[1]);
    assert_eq!(mr.peak_spring_n.p50, mr.peak_spring_n.max);
    assert!((mr.peak_spring_n.max / 1e3 - 55.1).abs() < 0.05, "{mr:?}");
    assert!((passive.peak_spring_n.max / 1e3 - 91.1).abs() < 0.05);
}

/// The summary is the rows': p50 and max of the peak spring force, and the
/// settling share, recomputed here from the rows.
#[test]
fn summary_is_computed_from_the_rows() {
    let c = shipped();
    let rows = campaign::run(&c, 0..201, &|_| {}).unwrap();
    let s = summary::summarise(&rows).unwrap();
    for d in &s.dampers {
        let mut v: Vec<f64> = rows
            .iter()
            .filter(|r| r.damper == d.damper)
            .map(|r| r.peak_spring_n)
            .collect();
        assert_eq!(v.len(), 201);
        v.sort_by(f64::total_cmp);
        assert_eq!(d.peak_spring_n.p50, v[100]);
        assert_eq!(d.peak_spring_n.max, v[200]);
        // p90 of 201 values: exactly the 181st.
        assert_eq!(d.peak_spring_n.p90, v[180]);
        let settled = rows
            .iter()
            .filter(|r| r.damper == d.damper && r.settle_s.is_some())
            .count();
        assert_eq!(d.p_settled, settled as f64 / 201.0);
    }
    assert_eq!(s.model, ModelKind::OneDof);
    assert_eq!(s.landed_samples, 201);
}

fn read(p: &Path) -> String {
    std::fs::read_to_string(p).unwrap()
}

/// Shards of one name, seed and size landed from another vehicle or with
/// other laws are not one run (they merged with exit 0, into one summary
/// of two vehicles): merge refuses them, naming the setups; the shards of
/// one run still merge.
#[test]
fn shards_of_another_setup_do_not_merge() {
    let dir = tempfile::tempdir().unwrap();
    let p = |name: &str| dir.path().join(name).to_str().unwrap().to_string();
    let shipped = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/campaigns/dispersed-s2.toml"
    ))
    .unwrap();
    let other = shipped.replace("vehicle = \"booster\"", "vehicle = \"paper-leg\"");
    assert_ne!(other, shipped);
    std::fs::write(p("dispersed-s2.toml"), other).unwrap();
    let shard = |campaign: &str, i: &str, extra: &[&str], rows: &str| {
        let args = [
            "batch",
            "--campaign",
            campaign,
            "--samples",
            "8",
            "--shard",
            i,
            "-q",
        ];
        ok(&[&args[..], extra, &["--rows", &p(rows)]].concat());
    };
    shard("dispersed-s2", "0/2", &[], "a.csv");
    shard(&p("dispersed-s2.toml"), "1/2", &[], "other-vehicle.csv");
    shard("dispersed-s2", "1/2", &["--damper", "mr"], "other-laws.csv");
    shard("dispersed-s2", "1/2", &[], "b.csv");
    for odd in ["other-vehicle.csv", "other-laws.csv"] {
        let out = touchdown(&["merge", &p("a.csv"), &p(odd)]);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{odd}: {err}");
        assert!(
            err.contains("another setup of campaign `dispersed-s2`"),
            "{odd}: {err}"
        );
    }
    ok(&["merge", &p("a.csv"), &p("b.csv")]);
}

/// One thread or two, the same rows; four shards merged (in any order) give
/// the rows and the summary of the unsharded run, byte for byte.
#[test]
fn shards_merge_to_the_unsharded_run_byte_for_byte() {
    let dir = tempfile::tempdir().unwrap();
    let p = |name: &str| dir.path().join(name).to_str().unwrap().to_string();
    let base = [
        "batch",
        "--campaign",
        "dispersed-s2",
        "--samples",
        "403",
        "--seed",
        "7",
        "-q",
        "--json",
    ];
    let whole = ok(&[&base[..], &["--rows", &p("all.csv"), "--threads", "1"]].concat());
    ok(&[&base[..], &["--rows", &p("all2.csv"), "--threads", "2"]].concat());
    assert_eq!(
        read(&dir.path().join("all.csv")),
        read(&dir.path().join("all2.csv"))
    );
    for i in 0..4 {
        let shard = format!("{i}/4");
        ok(&[
            &base[..],
            &["--shard", &shard, "--rows", &p(&format!("s{i}.csv"))],
        ]
        .concat());
    }
    let merged = ok(&[
        "merge",
        &p("s2.csv"),
        &p("s0.csv"),
        &p("s3.csv"),
        &p("s1.csv"),
        "--rows",
        &p("merged.csv"),
        "--json",
    ]);
    assert_eq!(
        read(&dir.path().join("merged.csv")),
        read(&dir.path().join("all.csv"))
    );
    assert_eq!(merged.stdout, whole.stdout);
    let rows = read(&dir.path().join("all.csv"));
    assert_eq!(rows.lines().count(), 1 + 2 * 403);
    // A missing shard, or one given twice, is an error that says so.
    let missing = touchdown(&["merge", &p("s0.csv"), &p("s1.csv"), &p("s3.csv")]);
    assert_eq!(missing.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&missing.stderr).contains("missing"));
    let twice = touchdown(&["merge", &p("s0.csv"), &p("s0.csv"), &p("s1.csv")]);
    assert_eq!(twice.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&twice.stderr).contains("twice"));
    // One row repeated is a repeat of one of the two laws, not a third.
    let mut lines: Vec<&str> = rows.lines().collect();
    lines.insert(2, lines[1]);
    std::fs::write(dir.path().join("repeated.csv"), lines.join("\n") + "\n").unwrap();
    let repeated = touchdown(&["merge", &p("repeated.csv")]);
    let err = String::from_utf8_lossy(&repeated.stderr);
    assert_eq!(repeated.status.code(), Some(2), "{err}");
    assert!(
        err.contains("sample 0 comes more than once (3 rows for 2 laws)"),
        "{err}"
    );
    // Another seed's shard does not belong.
    ok(&[
        &base[..6],
        &["9", "-q", "--shard", "3/4", "--rows", &p("other.csv")],
    ]
    .concat());
    let mixed = touchdown(&[
        "merge",
        &p("s0.csv"),
        &p("s1.csv"),
        &p("s2.csv"),
        &p("other.csv"),
    ]);
    assert_eq!(mixed.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&mixed.stderr).contains("seed 9"));
}

/// Bad campaign files and flags exit 2, name the field and leave nothing.
#[test]
fn bad_campaigns_exit_2_naming_the_field() {
    let dir = tempfile::tempdir().unwrap();
    let shipped = std::fs::read_to_string("campaigns/dispersed-s2.toml").unwrap();
    let cases = [
        ("samples = 10000", "samples = 0", "samples"),
        (
            "seed = 2026",
            "seed = 2026\nseeds = 1",
            "unknown field `seeds`",
        ),
        (
            "mean = 3.0, sd = 0.3",
            "mean = 3.0, sd = 1.0",
            "dispersions.velocity_mps is a normal distribution",
        ),
        (
            "min = 0.0, max = 5.0",
            "min = 0.0, max = 95.0",
            "dispersions.tilt_deg.max",
        ),
        ("sd = 250.0", "sd = -1.0", "dispersions.mass_kg.sd"),
        (
            "sd = 0.3, min = 0.0, max = 1.0",
            "sd = 0.3, min = 2.0, max = 3.0",
            "dispersions.drift_mps keeps only",
        ),
        (
            "dist = \"uniform\", min = 0.3",
            "dist = \"uniformly\", min = 0.3",
            "uniformly",
        ),
        (
            "vehicle = \"booster\"",
            "vehicle = \"no-such.toml\"",
            "no vehicle named",
        ),
        ("[\"mr\", \"passive\"]", "[\"mr\", \"mr\"]", "dampers"),
        // A dotted input name unquoted is tables inside tables to TOML
        // (serde said "missing field `dist`" of `damper`).
        (
            "mu = { dist",
            "damper.mr.zeta = { dist = \"uniform\", min = 0.2, max = 0.4 }\nmu = { dist",
            "quote the input's name: \"damper.mr.zeta\" = { dist",
        ),
    ];
    for (from, to, says) in cases {
        assert!(shipped.contains(from), "{from}");
        let path = dir.path().join("bad.toml");
        std::fs::write(&path, shipped.replacen(from, to, 1)).unwrap();
        let rows = dir.path().join("rows.csv");
        let out = touchdown(&[
            "batch",
            "--campaign",
            path.to_str().unwrap(),
            "--rows",
            rows.to_str().unwrap(),
        ]);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{to}: {err}");
        assert!(err.contains(says), "{to}: {err}");
        assert!(!rows.exists());
    }
    for (args, says) in [
        (vec!["--samples", "0"], "--samples"),
        (vec!["--shard", "4/4"], "out of range"),
        (vec!["--rows", "/no/such/dir/rows.csv"], "does not exist"),
        (vec!["--campaign", "nope"], "no campaign named `nope`"),
    ] {
        let mut all = vec!["batch", "-q"];
        if args[0] != "--campaign" {
            all.extend(["--campaign", "dispersed-s2"]);
        }
        all.extend(args);
        let out = touchdown(&all);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{all:?}: {err}");
        assert!(err.contains(says), "{all:?}: {err}");
    }
}

/// A small 3D campaign: every landing reports its tip-over and bottoming,
/// and the same seed gives the same bytes.
#[test]
fn three_d_campaign_reports_vehicle_outcomes() {
    let mut c = shipped();
    c.campaign.model = ModelKind::ThreeD;
    c.scenario.sim.duration_s = Some(1.0);
    let rows = campaign::run(&c, 0..2, &|_| {}).unwrap();
    assert_eq!(rows.len(), 4);
    for r in &rows {
        assert_eq!(r.tipped_over, Some(false), "{r:?}");
        assert_eq!(r.bottomed_out, Some(false), "{r:?}");
        assert!(r.peak_decel_g > 0.5 && r.peak_decel_g < 5.0, "{r:?}");
    }
    assert_eq!(rows, campaign::run(&c, 0..2, &|_| {}).unwrap());
}

/// The Arrow file holds the CSV's rows, typed, as pyarrow reads them; and
/// merged shards give the unsharded file's bytes.
#[test]
fn arrow_rows_are_the_csv_rows() {
    let dir = tempfile::tempdir().unwrap();
    let p = |name: &str| dir.path().join(name).to_str().unwrap().to_string();
    let base = [
        "batch",
        "--campaign",
        "dispersed-s2",
        "--samples",
        "61",
        "-q",
    ];
    ok(&[
        &base[..],
        &["--rows", &p("all.csv"), "--arrow", &p("all.arrow")],
    ]
    .concat());
    for i in 0..2 {
        let shard = format!("{i}/2");
        ok(&[
            &base[..],
            &["--shard", &shard, "--rows", &p(&format!("s{i}.csv"))],
        ]
        .concat());
    }
    ok(&[
        "merge",
        &p("s1.csv"),
        &p("s0.csv"),
        "--arrow",
        &p("merged.arrow"),
    ]);
    assert_eq!(
        std::fs::read(p("all.arrow")).unwrap(),
        std::fs::read(p("merged.arrow")).unwrap()
    );
    let table = common::ipc::read_arrow(Path::new(&p("all.arrow")));
    let rows = campaign::shard::read_rows(Path::new(&p("all.csv"))).unwrap();
    assert_eq!(table["rows"], rows.len());
    assert_eq!(table["types"]["sample"], "uint64");
    assert_eq!(table["types"]["tipped_over"], "bool");
    let col = |name: &str| table["columns"][name].as_array().unwrap().clone();
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-15 * b.abs();
    for (i, r) in rows.iter().enumerate() {
        assert_eq!(col("sample")[i], r.sample);
        assert_eq!(col("damper")[i], r.damper.name());
        assert!(close(
            col("peak_spring_n")[i].as_f64().unwrap(),
            r.peak_spring_n
        ));
        assert!(close(col("mass_kg")[i].as_f64().unwrap(), r.mass_kg));
        assert!(col("tipped_over")[i].is_null(), "1-DOF cannot tip over");
        match (col("settle_s")[i].as_f64(), r.settle_s) {
            (Some(a), Some(b)) => assert!(close(a, b)),
            (None, None) => {}
            other => panic!("row {i}: settle_s {other:?}"),
        }
    }
}

/// Every law on the leg's spring (and a lagged, hysteretic MR device) runs in a campaign, each
/// sample once per law, in the campaign's order.
#[test]
fn campaigns_take_every_law() {
    let mut c = shipped();
    c.campaign.dampers = DamperKind::ON_SPRING.to_vec();
    c.vehicle.damper.mr.lag_ms = 15.0;
    c.vehicle.damper.device.model = touchdown::damper::DeviceKind::BoucWen;
    let rows = campaign::run(&c, 0..6, &|_| {}).unwrap();
    assert_eq!(rows.len(), 6 * DamperKind::ON_SPRING.len());
    for (i, r) in rows.iter().enumerate() {
        assert_eq!(
            r.damper,
            DamperKind::ON_SPRING[i % DamperKind::ON_SPRING.len()]
        );
        assert!(r.peak_total_n > 0.0 && r.max_stroke_m > 0.0, "{r:?}");
    }
    let s = summary::summarise(&rows).unwrap();
    assert_eq!(s.dampers.len(), DamperKind::ON_SPRING.len());
}

/// A 3D campaign can disperse the ground's slope: its draws land on the
/// slopes they name (each row's, inside the distribution's range), the
/// other inputs draw as they do without it (the slope draws last), and
/// the 1-DOF model refuses it.
#[test]
fn a_3d_campaign_disperses_the_slope() {
    use touchdown::description::Distribution;
    let plain = shipped();
    let mut sloped = shipped();
    sloped.campaign.model = touchdown::model::ModelKind::ThreeD;
    sloped
        .campaign
        .dispersions
        .set("slope_deg", Distribution::Uniform { min: 0.0, max: 8.0 });
    sloped.campaign.dispersions.set(
        "slope_azimuth_deg",
        Distribution::Uniform {
            min: 0.0,
            max: 360.0,
        },
    );
    for i in 0..50 {
        let (a, b) = (plain.draw(i), sloped.draw(i));
        assert_eq!(
            (a.velocity_mps, a.mass_kg, a.mu),
            (b.velocity_mps, b.mass_kg, b.mu)
        );
        assert_eq!((a.slope_deg, a.slope_azimuth_deg), (0.0, 0.0));
        assert!((0.0..=8.0).contains(&b.slope_deg), "{b:?}");
    }
    let rows = campaign::run(&sloped, 0..3, &|_| {}).unwrap();
    for r in &rows {
        let d = sloped.draw(r.sample);
        assert_eq!(
            (r.slope_deg, r.slope_azimuth_deg),
            (d.slope_deg, d.slope_azimuth_deg)
        );
        // The same landing as `land` on that slope gives.
        let (v, s) = sloped.apply(&d);
        assert_eq!(s.slope_deg, d.slope_deg);
        let model = touchdown::model::three_d::ThreeDModel::resolved(&v, &s).unwrap();
        let run = touchdown::model::three_d::land(&model, &v.damper, r.damper).0;
        assert_eq!(run.peak_spring_n(), r.peak_spring_n);
    }
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("sloped.toml");
    let text = std::fs::read_to_string("campaigns/dispersed-s2.toml").unwrap()
        + "slope_deg = { dist = \"uniform\", min = 0.0, max = 8.0 }\n";
    std::fs::write(&file, text).unwrap();
    let batch = |extra: &[&str]| {
        let path = file.to_str().unwrap();
        touchdown(&[&["batch", "--campaign", path, "--samples", "2"], extra].concat())
    };
    let out = batch(&[]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.contains("dispersions.slope_deg: the 1-DOF leg"),
        "{err}"
    );
    let out = batch(&["--model", "3d", "-q"]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{err}");
    let summary = String::from_utf8_lossy(&out.stdout);
    assert!(summary.contains("slope_deg (uniform)"), "{summary}");
}

/// Files a campaign names are found beside it, not in the working folder.
#[test]
fn campaign_files_are_found_beside_the_campaign() {
    let dir = tempfile::tempdir().unwrap();
    let mut vehicle = std::fs::read_to_string("vehicles/study-leg.toml").unwrap();
    vehicle = vehicle.replace("mass_kg = 5000.0", "mass_kg = 4000.0");
    std::fs::write(dir.path().join("light-leg.toml"), vehicle).unwrap();
    std::fs::write(
        dir.path().join("c.toml"),
        "name = \"beside\"\nvehicle = \"light-leg.toml\"\nsamples = 2\nseed = 1\n",
    )
    .unwrap();
    let c = Campaign::load(dir.path().join("c.toml").to_str().unwrap()).unwrap();
    assert_eq!(c.vehicle.leg.mass_kg, 4000.0);
    assert_eq!(c.scenario.id, "S2");
    assert_eq!(c.campaign.dampers, [DamperKind::Mr, DamperKind::Passive]);
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig::with_cases(64))]

    /// Whatever distribution a campaign file gives, if it validates, every
    /// draw lies in its input's allowed range (here the tilt, 0 <= tilt < 90).
    #[test]
    fn valid_dispersions_draw_inside_their_range(
        kind in 0usize..3,
        a in -20.0f64..100.0,
        b in 0.01f64..60.0,
        seed in 0u64..1000,
    ) {
        let dist = match kind {
            0 => Distribution::Uniform { min: a, max: a + b },
            1 => Distribution::Normal { mean: a, sd: b / 10.0 },
            _ => Distribution::TruncatedNormal { mean: a, sd: b, min: a.max(0.0), max: (a + b).min(89.0) },
        };
        let mut c = shipped();
        c.campaign.seed = seed;
        c.campaign.dispersions = Default::default();
        c.campaign.dispersions.set("tilt_deg", dist);
        let origin = touchdown::error::Origin::File("p.toml".into());
        if c.campaign.validate(&origin).is_ok() {
            for i in 0..50 {
                let t = c.draw(i).tilt_deg;
                proptest::prop_assert!((0.0..90.0).contains(&t), "{dist:?}: {t}");
            }
        }
    }
}

/// A 3D campaign counts its landings' outcomes: each row says how its
/// landing ended, and the summary's share upright is the rows' (3D only:
/// the 1-DOF rows leave it empty and the share is null).
#[test]
fn a_3d_campaign_counts_its_outcomes() {
    let dir = tempfile::tempdir().unwrap();
    let rows = dir.path().join("rows.csv");
    let out = ok(&[
        "batch",
        "--campaign",
        "dispersed-s2",
        "--model",
        "3d",
        "--samples",
        "6",
        "-q",
        "--json",
        "--rows",
        rows.to_str().unwrap(),
    ]);
    let doc: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let mut reader = csv::Reader::from_path(&rows).unwrap();
    let headers = reader.headers().unwrap().clone();
    let at = |name: &str| headers.iter().position(|h| h == name).unwrap();
    let (law, outcome) = (at("damper"), at("outcome"));
    let records: Vec<csv::StringRecord> = reader.records().map(|r| r.unwrap()).collect();
    for d in doc["dampers"].as_array().unwrap() {
        let name = d["damper"].as_str().unwrap();
        let mine: Vec<_> = records.iter().filter(|r| &r[law] == name).collect();
        assert!(
            mine.iter()
                .all(|r| ["upright", "tipping", "tipped", "moving"].contains(&&r[outcome]))
        );
        let upright = mine.iter().filter(|r| &r[outcome] == "upright").count();
        let share = d["p_upright"].as_f64().unwrap();
        assert!(
            (share - upright as f64 / mine.len() as f64).abs() < 1e-12,
            "{name}: {share}"
        );
    }
    let out = ok(&[
        "batch",
        "--campaign",
        "dispersed-s2",
        "--samples",
        "4",
        "-q",
        "--json",
    ]);
    let doc: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert!(doc["dampers"][0]["p_upright"].is_null(), "{doc}");
}

/// A zeta dispersion reaching below the least zeta that sizes the MR
/// device's field-on over its field-off (0.009948 on the booster's leg, as
/// `land` says) is refused whatever the samples draw: three samples of
/// [0.005, 0.5] draw none under it (and landed, exit 0), 3000 would. Its
/// min at 0.01 lands.
#[test]
fn a_dispersion_reaching_a_leg_land_refuses_is_refused_at_any_sample_count() {
    let dir = tempfile::tempdir().unwrap();
    let campaign = |min: f64| {
        common::write_file(
            dir.path(),
            "zeta.toml",
            &format!(
                "name = \"zeta\"\nvehicle = \"booster\"\nscenario = \"S2\"\n\
                 dampers = [\"mr\"]\nsamples = 3\nseed = 7\n[dispersions]\n\
                 \"damper.mr.zeta\" = {{ dist = \"uniform\", min = {min:?}, max = 0.5 }}\n"
            ),
        )
    };
    for model in ["1dof", "3d"] {
        let low = campaign(0.005);
        let out = touchdown(&["batch", "--campaign", &low, "--model", model, "-q"]);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{model}: {err}");
        assert!(
            err.contains("damper.mr.zeta = 0.005 (each at an end of its draws)")
                && err.contains("to 0.009948 or more"),
            "{model}: {err}"
        );
        let enough = campaign(0.01);
        ok(&["batch", "--campaign", &enough, "--model", model, "-q"]);
    }
}
