//! CSV: one flat row per scenario, point or sample, SI or the unit in the
//! column name.

use crate::campaign::LandingRow;
use crate::campaign::summary::CampaignSummary;
use crate::damper::DamperKind;
use crate::model::three_d::Frame;
use crate::report::{ParetoReport, SensitivityReport, SweepReport, TableReport};
use crate::trace::Trace;
use serde::Serialize;

fn to_csv<R: Serialize>(rows: impl IntoIterator<Item = R>) -> String {
    let mut w = ::csv::Writer::from_writer(Vec::new());
    for r in rows {
        w.serialize(r).expect("rows serialise");
    }
    String::from_utf8(w.into_inner().expect("in-memory writer")).expect("csv is UTF-8")
}

pub fn table(report: &TableReport) -> String {
    super::columns::csv(&super::columns::TABLE_2, &report.scenarios)
}

/// `validate --csv`: one row per check (name, what, error, bound, unit,
/// pass), as `--json` lists them.
pub fn validate(report: &crate::report::ValidateReport) -> String {
    to_csv(&report.checks)
}

/// A sweep's row: a passive point (c_min = c_max = its c) or the MR law.
#[derive(Serialize)]
struct SweepCsvRow {
    damper: DamperKind,
    c_min_ns_per_m: f64,
    c_max_ns_per_m: f64,
    peak_spring_kn: f64,
    peak_total_kn: f64,
    max_disp_cm: f64,
}

/// The passive points, then the MR law the terminal and the JSON give
/// beside them.
pub fn sweep(report: &SweepReport) -> String {
    let passive = report.points.iter().map(|p| SweepCsvRow {
        damper: DamperKind::Passive,
        c_min_ns_per_m: p.c_ns_per_m,
        c_max_ns_per_m: p.c_ns_per_m,
        peak_spring_kn: p.peak_spring_kn,
        peak_total_kn: p.peak_total_kn,
        max_disp_cm: p.max_disp_cm,
    });
    let mr = &report.mr;
    to_csv(passive.chain(std::iter::once(SweepCsvRow {
        damper: mr.damper,
        c_min_ns_per_m: mr.c_min_ns_per_m,
        c_max_ns_per_m: mr.c_max_ns_per_m,
        peak_spring_kn: mr.peak_spring_kn,
        peak_total_kn: mr.peak_total_kn,
        max_disp_cm: mr.max_disp_cm,
    })))
}

#[derive(Serialize)]
struct SensitivityCsvRow {
    parameter: &'static str,
    value: f64,
    c_max_ns_per_m: f64,
    spring_reduction_pct: f64,
    total_reduction_pct: f64,
    disp_reduction_pct: f64,
}

pub fn sensitivity(report: &SensitivityReport) -> String {
    let mass = report
        .mass
        .iter()
        .map(|p| ("mass_kg", p.mass_kg, p.c_max_ns_per_m, p.reductions));
    let stiffness = report.stiffness.iter().map(|p| {
        (
            "leg_stiffness_n_per_m",
            p.leg_stiffness_n_per_m,
            p.c_max_ns_per_m,
            p.reductions,
        )
    });
    to_csv(
        mass.chain(stiffness)
            .map(|(parameter, value, c_max, r)| SensitivityCsvRow {
                parameter,
                value,
                c_max_ns_per_m: c_max,
                spring_reduction_pct: r.spring_reduction_pct,
                total_reduction_pct: r.total_reduction_pct,
                disp_reduction_pct: r.disp_reduction_pct,
            }),
    )
}

#[derive(Serialize)]
struct TraceCsvRow<'a> {
    damper: &'a str,
    t_s: f64,
    stroke_m: f64,
    stroke_rate_mps: f64,
    c_ns_per_m: f64,
    spring_n: f64,
    total_n: f64,
}

/// Time histories, one row per sample, the runs one after the other.
pub fn traces<'a>(runs: impl IntoIterator<Item = (&'a str, &'a Trace)>) -> String {
    to_csv(runs.into_iter().flat_map(|(damper, trace)| {
        trace.samples.iter().map(move |s| TraceCsvRow {
            damper,
            t_s: s.t_s,
            stroke_m: s.stroke_m,
            stroke_rate_mps: s.stroke_rate_mps,
            c_ns_per_m: s.c_ns_per_m,
            spring_n: s.spring_n,
            total_n: s.total_n,
        })
    }))
}

#[derive(Serialize)]
struct FrameCsvRow<'a> {
    damper: &'a str,
    t_s: f64,
    leg: usize,
    stroke_m: f64,
    stroke_rate_mps: f64,
    c_ns_per_m: f64,
    spring_n: f64,
    total_n: f64,
    ground_normal_n: f64,
    side_load_n: f64,
    foot_x_m: f64,
    foot_y_m: f64,
    foot_z_m: f64,
    com_z_m: f64,
    com_vz_mps: f64,
    tilt_deg: f64,
}

/// A mechanism gear's time histories: one row per strut per sample.
#[derive(Serialize)]
struct StrutCsvRow<'a> {
    damper: &'a str,
    t_s: f64,
    leg: usize,
    strut: &'static str,
    stroke_m: f64,
    c_ns_per_m: f64,
    spring_n: f64,
    total_n: f64,
    end_stop_n: f64,
    /// A honeycomb's crush so far in compression and in tension (m).
    crushed_m: Option<f64>,
    crushed_in_tension_m: Option<f64>,
    absorbed_j: f64,
    /// The leg's pad: the ground's push on it, and where it is (m).
    ground_normal_n: f64,
    pad_x_m: f64,
    pad_y_m: f64,
    pad_z_m: f64,
    com_z_m: f64,
    com_vz_mps: f64,
    tilt_deg: f64,
}

/// 3D time histories, the runs one after the other: one row per leg per
/// sample, or on a mechanism gear one per strut per sample.
pub fn frames<'a>(runs: impl IntoIterator<Item = (&'a str, &'a Vec<Frame>)>) -> String {
    let runs: Vec<_> = runs.into_iter().collect();
    if runs
        .iter()
        .any(|(_, f)| f.first().is_some_and(|f| !f.members.is_empty()))
    {
        return to_csv(runs.into_iter().flat_map(|(damper, frames)| {
            frames.iter().flat_map(move |f| {
                let tilt = f.tilt_deg();
                f.members.iter().map(move |m| {
                    let pad = &f.legs[m.leg];
                    StrutCsvRow {
                        damper,
                        t_s: f.t_s,
                        leg: m.leg,
                        strut: m.member.name(),
                        stroke_m: m.stroke_m,
                        c_ns_per_m: m.force.c_ns_per_m,
                        spring_n: m.force.spring_n,
                        total_n: m.force.total_n(),
                        end_stop_n: m.force.end_stop_n,
                        crushed_m: m.crushed_m.map(|[c, _]| c),
                        crushed_in_tension_m: m.crushed_m.map(|[_, t]| t),
                        absorbed_j: m.absorbed_j,
                        ground_normal_n: pad.ground_normal_n,
                        pad_x_m: pad.foot.x,
                        pad_y_m: pad.foot.y,
                        pad_z_m: pad.foot.z,
                        com_z_m: f.com.z,
                        com_vz_mps: f.com_velocity.z,
                        tilt_deg: tilt,
                    }
                })
            })
        }));
    }
    to_csv(runs.into_iter().flat_map(|(damper, frames)| {
        frames.iter().flat_map(move |f| {
            let tilt = f.tilt_deg();
            f.legs.iter().enumerate().map(move |(leg, l)| FrameCsvRow {
                damper,
                t_s: f.t_s,
                leg,
                stroke_m: l.state.stroke,
                stroke_rate_mps: l.state.stroke_rate,
                c_ns_per_m: l.force.c_ns_per_m,
                spring_n: l.force.spring_n,
                total_n: l.force.total_n(),
                ground_normal_n: l.ground_normal_n,
                side_load_n: l.side_load_n,
                foot_x_m: l.foot.x,
                foot_y_m: l.foot.y,
                foot_z_m: l.foot.z,
                com_z_m: f.com.z,
                com_vz_mps: f.com_velocity.z,
                tilt_deg: tilt,
            })
        })
    }))
}

/// A campaign's rows, one per landing, SI, in sample order; the other
/// dispersed inputs (a row's `inputs`) in columns of their own at the end.
pub fn campaign_rows(rows: &[LandingRow]) -> String {
    let keys: Vec<&str> = rows
        .first()
        .map_or(Vec::new(), |r| r.inputs.iter().map(|&(k, _)| k).collect());
    let fixed = to_csv(rows);
    if keys.is_empty() {
        return fixed;
    }
    // Each record read back (the fixed part, quoted as csv quotes it) and
    // extended; the values as csv writes a float (ryu, as serde_json).
    let mut read = ::csv::Reader::from_reader(fixed.as_bytes());
    let mut w = ::csv::Writer::from_writer(Vec::new());
    let mut header = read.headers().expect("rows just written").clone();
    header.extend(&keys);
    w.write_record(&header).expect("in-memory writer");
    for (record, row) in read.records().zip(rows) {
        let mut record = record.expect("rows just written");
        for (_, x) in &row.inputs {
            record.push_field(&serde_json::to_string(x).expect("a finite input"));
        }
        w.write_record(&record).expect("in-memory writer");
    }
    String::from_utf8(w.into_inner().expect("in-memory writer")).expect("csv is UTF-8")
}

#[derive(Serialize)]
struct SummaryCsvRow<'a> {
    damper: &'a str,
    figure: &'a str,
    mean: Option<f64>,
    p50: Option<f64>,
    p90: Option<f64>,
    p99: Option<f64>,
    max: Option<f64>,
}

/// A campaign summary: one row per law and figure, SI; then the
/// probabilities, as the mean of their 0/1 outcome (empty where the model
/// cannot tell).
pub fn campaign_summary(s: &CampaignSummary) -> String {
    let mut rows = Vec::new();
    for d in &s.dampers {
        for (figure, spread) in d.figures() {
            rows.push(SummaryCsvRow {
                damper: d.damper.name(),
                figure,
                mean: Some(spread.mean),
                p50: Some(spread.p50),
                p90: Some(spread.p90),
                p99: Some(spread.p99),
                max: Some(spread.max),
            });
        }
        for (figure, share) in d.shares() {
            rows.push(SummaryCsvRow {
                damper: d.damper.name(),
                figure,
                mean: share,
                p50: None,
                p90: None,
                p99: None,
                max: None,
            });
        }
    }
    to_csv(rows)
}

#[derive(Serialize)]
struct ParetoCsvRow<'a> {
    set: &'a str,
    damper: &'a str,
    parameter: f64,
    peak_spring_kn: f64,
    peak_total_kn: f64,
    max_disp_cm: f64,
}

/// Every point of the Pareto study, tagged with its set: `passive` (the
/// sweep), `passive-front`, `force-limit-front`, or the law's name.
pub fn pareto(r: &ParetoReport) -> String {
    let sets = [
        ("passive", &r.passive),
        ("passive-front", &r.passive_front),
        ("force-limit-front", &r.force_limit_front),
    ];
    let rows = sets
        .into_iter()
        .flat_map(|(set, points)| points.iter().map(move |p| (set, p)))
        .chain(r.laws.iter().map(|v| (v.law.as_str(), &v.point)))
        .map(|(set, p)| ParetoCsvRow {
            set,
            damper: p.damper.name(),
            parameter: p.parameter,
            peak_spring_kn: p.peak_spring_kn,
            peak_total_kn: p.peak_total_kn,
            max_disp_cm: p.max_disp_cm,
        });
    to_csv(rows)
}

/// An envelope's landings, one row each (cells and probes), SI.
pub fn envelope_rows(rows: &[crate::study::envelope::EnvelopeRow]) -> String {
    to_csv(rows)
}

/// An envelope's edge, one row per bracket.
pub fn envelope_edge(r: &crate::study::envelope::EnvelopeReport) -> String {
    if !r.edge.is_empty() {
        return to_csv(&r.edge);
    }
    // No bracket (every landing upright, or none): the header alone, so a
    // script reads an empty table, not an empty file.
    let none = crate::study::envelope::EdgePoint {
        damper: crate::damper::DamperKind::Mr,
        line: 0,
        across: 0.0,
        from: 0.0,
        to: 0.0,
        at: 0.0,
        upright_below: false,
    };
    let table = to_csv([none]);
    table
        .lines()
        .next()
        .map(|h| format!("{h}\n"))
        .unwrap_or_default()
}
