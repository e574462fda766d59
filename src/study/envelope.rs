//! The landing-stability envelope: a grid over two inputs, each cell landed
//! in 3D with each law, and the edge of the region where the vehicle stays
//! upright refined by bisection along one axis.
//!
//! The grid is walked in lines: one line per value of the other axis, each
//! line's cells along the bisection axis. A line and a law are one task
//! (its cells, then the bisection of every bracket between neighbouring
//! cells that differ), tasks run over the cores with rayon, and the rows
//! come back in (line, law, position) order: the bytes depend only on the
//! inputs, not on the thread count. Shards take whole lines, so merging
//! their rows gives exactly one run's rows.
//!
//! The edge is read from the rows alone (grid cells and bisection probes
//! alike): between two neighbouring landings of a line that differ, upright
//! and not. A landing that is not one (its `problems`) counts as not upright.

use crate::damper::DamperKind;
use crate::description::EngineKind;
use crate::description::envelope::{Along, Axis, LoadedEnvelope};
use crate::error::Error;
use crate::model::three_d::stability::Outcome;
use crate::model::three_d::{self, ThreeDModel};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::collections::HashMap;
use std::ops::Range;

/// One landing of an envelope: where on the grid, with which law, and its
/// figures.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EnvelopeRow {
    pub envelope: String,
    /// The engine that landed it; rows written before the column were the
    /// reduced step's, the only engine then.
    #[serde(default = "EnvelopeRow::earlier_engine")]
    pub engine: EngineKind,
    /// The setup the row was landed in ([`setup_digest`]); empty in rows
    /// written before the column.
    #[serde(default)]
    pub setup: String,
    pub damper: DamperKind,
    /// False: a grid cell; true: a landing of the bisection, between cells.
    pub probe: bool,
    /// The line: the index along the axis the edge is not refined along.
    pub line: usize,
    pub x: f64,
    pub y: f64,
    /// Landed, and did not tip over.
    pub upright: bool,
    pub tipped_over: bool,
    pub bottomed_out: bool,
    /// How the landing ended at the end of its run (upright, tipping,
    /// tipped, moving); empty in rows written before the column.
    #[serde(default)]
    pub outcome: Option<Outcome>,
    /// Largest tilt of the body axis from the vertical (deg).
    pub max_tilt_deg: f64,
    /// Peak strut spring force, the largest over the legs (N).
    pub peak_spring_n: f64,
    /// Peak total strut force, the largest over the legs (N).
    pub peak_total_n: f64,
    /// Peak upward acceleration of the centre of mass (g).
    pub peak_decel_g: f64,
    /// Why this is not a landing, joined by "; " (a CSV column holds no
    /// list; the JSON lists them); empty when it is one.
    #[serde(default)]
    pub problems: Option<String>,
}

impl EnvelopeRow {
    fn earlier_engine() -> EngineKind {
        EngineKind::Reduced
    }

    /// Its position along the bisection axis.
    pub fn along(&self, along: Along) -> f64 {
        match along {
            Along::X => self.x,
            Along::Y => self.y,
        }
    }

    /// Its position across it.
    pub fn across(&self, along: Along) -> f64 {
        match along {
            Along::X => self.y,
            Along::Y => self.x,
        }
    }
}

/// A stretch of the upright region's edge: between two neighbouring
/// landings of one line, one upright and one not.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct EdgePoint {
    pub damper: DamperKind,
    pub line: usize,
    /// The line's value of the other axis.
    pub across: f64,
    /// The two landings' positions along the bisection axis, lower first.
    pub from: f64,
    pub to: f64,
    /// The edge's estimate: the bracket's middle.
    pub at: f64,
    /// Whether the lower end is the upright one.
    pub upright_below: bool,
}

/// The grid as a task list: lines (shard's share) x laws.
fn tasks(e: &LoadedEnvelope, lines: Range<usize>) -> Vec<(usize, DamperKind)> {
    lines
        .flat_map(|line| e.envelope.dampers.iter().map(move |&k| (line, k)))
        .collect()
}

/// How many (line, law) tasks the lines in `lines` are.
pub fn task_count(e: &LoadedEnvelope, lines: Range<usize>) -> usize {
    lines.len() * e.envelope.dampers.len()
}

/// About how many landings [`run`] lands for `lines`: each task's cells
/// along the line and one edge's bisection probes (a line with several
/// edges lands more); for saying how long before it starts.
pub fn landing_count(e: &LoadedEnvelope, lines: Range<usize>) -> usize {
    let (along, _) = e.envelope.axes();
    task_count(e, lines) * (along.steps + e.envelope.boundary.iterations)
}

/// Land the lines in `lines` (a shard's share, or all), calling
/// `progress(1)` as each (line, law) finishes.
pub fn run(
    e: &LoadedEnvelope,
    lines: Range<usize>,
    progress: &(dyn Fn(usize) + Sync),
) -> Result<Vec<EnvelopeRow>, Error> {
    let setup = setup_digest(e);
    let rows: Vec<Vec<EnvelopeRow>> = tasks(e, lines)
        .into_par_iter()
        .map(|(line, kind)| {
            let rows = land_line(e, line, kind);
            progress(1);
            rows
        })
        .collect::<Result<_, _>>()?;
    let mut rows: Vec<EnvelopeRow> = rows.into_iter().flatten().collect();
    for row in &mut rows {
        row.setup.clone_from(&setup);
    }
    Ok(rows)
}

/// What an envelope's rows were landed in, as 16 hex digits of SHA-256:
/// the envelope (its grid, inputs, laws and bisection), the vehicle and
/// the scenario as resolved (the flags' changes in them, the engine) and
/// the heightfield's heights. Shards merge only with one setup's rows.
pub fn setup_digest(e: &LoadedEnvelope) -> String {
    crate::description::setup_digest(&(&e.envelope, &e.vehicle, &e.scenario), &e.scenario)
}

/// One line with one law: its cells, then each bracket between cells that
/// differ halved `iterations` times; its rows in order along the line.
pub fn land_line(
    e: &LoadedEnvelope,
    line: usize,
    kind: DamperKind,
) -> Result<Vec<EnvelopeRow>, Error> {
    let env = &e.envelope;
    let (along_axis, across_axis) = env.axes();
    let across = across_axis.at(line);
    let land = |a: f64, probe: bool| land_at(e, line, kind, a, across, probe);
    let cells = (0..along_axis.steps)
        .map(|i| land(along_axis.at(i), false))
        .collect::<Result<Vec<_>, _>>()?;
    let along = env.boundary.along;
    let mut rows = cells.clone();
    for pair in cells.windows(2) {
        let (mut lo, mut hi) = (pair[0].clone(), pair[1].clone());
        if !brackets_edge(&lo, &hi) {
            continue;
        }
        for _ in 0..env.boundary.iterations {
            let mid = 0.5 * (lo.along(along) + hi.along(along));
            let probe = land(mid, true)?;
            rows.push(probe.clone());
            // A probe the step cannot resolve ends the bracket: no edge
            // is drawn beside it (`edge`).
            if probe.problems.is_some() {
                break;
            }
            if probe.upright == lo.upright {
                lo = probe;
            } else {
                hi = probe;
            }
        }
    }
    rows.sort_by(|a, b| a.along(along).total_cmp(&b.along(along)));
    Ok(rows)
}

/// The landing at `a` along the bisection axis and `across` it.
fn land_at(
    e: &LoadedEnvelope,
    line: usize,
    kind: DamperKind,
    a: f64,
    across: f64,
    probe: bool,
) -> Result<EnvelopeRow, Error> {
    let (x, y) = match e.envelope.boundary.along {
        Along::X => (a, across),
        Along::Y => (across, a),
    };
    let (vehicle, scenario) = e.at(x, y);
    let model = ThreeDModel::resolved(&vehicle, &scenario)?;
    let (run, _) = three_d::land(&model, &vehicle.damper, kind);
    let v = run
        .vehicle
        .as_ref()
        .expect("a 3D landing has vehicle figures");
    let problems = Some(run.problems().join(PROBLEMS_JOINED_BY)).filter(|p| !p.is_empty());
    Ok(EnvelopeRow {
        envelope: e.envelope.name.clone(),
        engine: model.engine,
        // Set for the whole run, once (`run`).
        setup: String::new(),
        damper: kind,
        probe,
        line,
        x,
        y,
        upright: problems.is_none() && !v.tipped_over,
        tipped_over: v.tipped_over,
        bottomed_out: run.bottomed_out().unwrap_or(false),
        outcome: Some(v.outcome),
        max_tilt_deg: v.max_tilt_deg,
        peak_spring_n: run.peak_spring_n(),
        peak_total_n: run.peak_total_n(),
        peak_decel_g: v.peak_decel_g,
        problems,
    })
}

/// Whether two neighbouring landings on a line bracket the upright
/// region's edge: one upright, one tipped, both landings (a run the step
/// could not resolve is not upright, but no tip-over either).
fn brackets_edge(a: &EnvelopeRow, b: &EnvelopeRow) -> bool {
    a.upright != b.upright && a.problems.is_none() && b.problems.is_none()
}

/// Neighbouring rows on a line of which one is upright and the other is
/// not a landing: where an edge would be drawn from a run that says
/// nothing about tipping.
pub fn unresolved_brackets(rows: &[EnvelopeRow]) -> usize {
    rows.windows(2)
        .filter(|p| {
            let (a, b) = (&p[0], &p[1]);
            a.line == b.line
                && a.damper == b.damper
                && a.upright != b.upright
                && !brackets_edge(a, b)
        })
        .count()
}

/// The edge, from the rows: in each line and law, between neighbouring
/// landings (in order along the line) of which one is upright and the
/// other tipped, both landings.
pub fn edge(rows: &[EnvelopeRow], along: Along, across_axis: &Axis) -> Vec<EdgePoint> {
    let mut points = Vec::new();
    for pair in rows.windows(2) {
        let (a, b) = (&pair[0], &pair[1]);
        if a.line != b.line || a.damper != b.damper || !brackets_edge(a, b) {
            continue;
        }
        let (from, to) = (a.along(along), b.along(along));
        points.push(EdgePoint {
            damper: a.damper,
            line: a.line,
            across: across_axis.at(a.line),
            from,
            to,
            at: 0.5 * (from + to),
            upright_below: a.upright,
        });
    }
    points
}

/// Per law, how many of the grid's cells it kept upright.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct UprightCount {
    pub damper: DamperKind,
    pub upright: usize,
    pub cells: usize,
    /// The cells by how they ended at the end of their run: standing still
    /// (`upright` above counts every cell that did not tip past 60 deg,
    /// still moving or not), tipping, tipped, moving.
    pub outcomes: OutcomeCounts,
}

/// Cells by outcome.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct OutcomeCounts {
    pub upright: usize,
    pub tipping: usize,
    pub tipped: usize,
    pub moving: usize,
}

impl OutcomeCounts {
    fn of<'a>(rows: impl Iterator<Item = &'a EnvelopeRow>) -> OutcomeCounts {
        let mut c = OutcomeCounts::default();
        for r in rows {
            match r.outcome {
                Some(Outcome::Upright) => c.upright += 1,
                Some(Outcome::Tipping) => c.tipping += 1,
                Some(Outcome::Tipped) => c.tipped += 1,
                Some(Outcome::Moving) => c.moving += 1,
                None => {}
            }
        }
        c
    }
}

/// The envelope's report: its grid, its cells, its edge, and per law how
/// much of the grid stayed upright.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct EnvelopeReport {
    pub envelope: String,
    pub description: String,
    pub vehicle: String,
    pub scenario: String,
    /// The 3D engine every cell landed on (each cell says so too).
    pub engine: EngineKind,
    pub x: Axis,
    pub y: Axis,
    pub along: Along,
    pub iterations: usize,
    pub dampers: Vec<DamperKind>,
    pub upright: Vec<UprightCount>,
    pub edge: Vec<EdgePoint>,
    /// Neighbours on a line, one upright and one not a landing: no edge is
    /// drawn there ([`unresolved_brackets`]).
    pub unresolved_brackets: usize,
    /// Bisection landings, beside the grid's.
    pub probes: usize,
    /// Every landing, as the rows file has it but for `problems`: a list,
    /// as `land`'s JSON has it (empty for a landing).
    #[serde(serialize_with = "cells_listing_problems")]
    pub cells: Vec<EnvelopeRow>,
    /// Where each (law, x index, y index) cell is in `cells`.
    #[serde(skip)]
    index: HashMap<(DamperKind, usize, usize), usize>,
}

/// A cell in the JSON: an [`EnvelopeRow`] with its problems listed.
#[derive(Serialize)]
struct JsonCell<'a> {
    envelope: &'a str,
    engine: EngineKind,
    setup: &'a str,
    damper: DamperKind,
    probe: bool,
    line: usize,
    x: f64,
    y: f64,
    upright: bool,
    tipped_over: bool,
    bottomed_out: bool,
    outcome: Option<Outcome>,
    max_tilt_deg: f64,
    peak_spring_n: f64,
    peak_total_n: f64,
    peak_decel_g: f64,
    problems: Vec<&'a str>,
}

impl<'a> From<&'a EnvelopeRow> for JsonCell<'a> {
    fn from(row: &'a EnvelopeRow) -> Self {
        // Every field named: a new one must be placed here too.
        let EnvelopeRow {
            envelope,
            engine,
            setup,
            damper,
            probe,
            line,
            x,
            y,
            upright,
            tipped_over,
            bottomed_out,
            outcome,
            max_tilt_deg,
            peak_spring_n,
            peak_total_n,
            peak_decel_g,
            problems,
        } = row;
        JsonCell {
            envelope,
            engine: *engine,
            setup,
            damper: *damper,
            probe: *probe,
            line: *line,
            x: *x,
            y: *y,
            upright: *upright,
            tipped_over: *tipped_over,
            bottomed_out: *bottomed_out,
            outcome: *outcome,
            max_tilt_deg: *max_tilt_deg,
            peak_spring_n: *peak_spring_n,
            peak_total_n: *peak_total_n,
            peak_decel_g: *peak_decel_g,
            problems: problems
                .as_deref()
                .map_or_else(Vec::new, |p| p.split(PROBLEMS_JOINED_BY).collect()),
        }
    }
}

fn cells_listing_problems<S: serde::Serializer>(
    cells: &[EnvelopeRow],
    s: S,
) -> Result<S::Ok, S::Error> {
    s.collect_seq(cells.iter().map(JsonCell::from))
}

/// How a row's problems are joined in its one column.
const PROBLEMS_JOINED_BY: &str = "; ";

impl EnvelopeReport {
    /// The report of `rows`: every line's, from one run or merged shards.
    pub fn new(e: &LoadedEnvelope, rows: &[EnvelopeRow]) -> EnvelopeReport {
        let env = &e.envelope;
        let (_, across_axis) = env.axes();
        let cells: Vec<EnvelopeRow> = rows.iter().filter(|r| !r.probe).cloned().collect();
        let upright = env
            .dampers
            .iter()
            .map(|&damper| {
                let mine = cells.iter().filter(|r| r.damper == damper);
                UprightCount {
                    damper,
                    upright: mine.clone().filter(|r| r.upright).count(),
                    outcomes: OutcomeCounts::of(mine.clone()),
                    cells: mine.count(),
                }
            })
            .collect();
        // A cell's grid indices from its values: they are the axes' own.
        let positions = |a: &Axis| -> HashMap<u64, usize> {
            (0..a.steps).map(|i| (a.at(i).to_bits(), i)).collect()
        };
        let (xs, ys) = (positions(&env.x), positions(&env.y));
        let index = cells
            .iter()
            .enumerate()
            .filter_map(|(n, c)| {
                let (i, j) = (xs.get(&c.x.to_bits())?, ys.get(&c.y.to_bits())?);
                Some(((c.damper, *i, *j), n))
            })
            .collect();
        EnvelopeReport {
            envelope: env.name.clone(),
            description: env.description.clone(),
            vehicle: e.vehicle.name.clone(),
            scenario: e.scenario.id.clone(),
            engine: e.scenario.sim.engine,
            x: env.x,
            y: env.y,
            along: env.boundary.along,
            iterations: env.boundary.iterations,
            dampers: env.dampers.clone(),
            upright,
            edge: edge(rows, env.boundary.along, across_axis),
            unresolved_brackets: unresolved_brackets(rows),
            probes: rows.len() - cells.len(),
            cells,
            index,
        }
    }

    /// The cell of `damper` at grid (i, j) (x index, y index).
    pub fn cell(&self, damper: DamperKind, i: usize, j: usize) -> Option<&EnvelopeRow> {
        self.index.get(&(damper, i, j)).map(|&n| &self.cells[n])
    }
}

/// Read the rows an `envelope --rows` run wrote.
pub fn read_rows(path: &std::path::Path) -> Result<Vec<EnvelopeRow>, Error> {
    crate::rows::read_rows(path, "touchdown envelope --rows", |i, row: &EnvelopeRow| {
        let finite = [row.x, row.y, row.max_tilt_deg, row.peak_spring_n]
            .into_iter()
            .chain([row.peak_total_n, row.peak_decel_g])
            .all(f64::is_finite);
        if finite || row.problems.is_some() {
            return Ok(());
        }
        Err(Error::Usage(format!(
            "{} row {}: a figure is not a finite number, and the row names no problem: an \
             edited or corrupt file",
            path.display(),
            i + 1
        )))
    })
}

/// The rows of shards (each a file's, in any order) as one run writes
/// them: every line of `e` once, with each of its laws.
pub fn merge(
    e: &LoadedEnvelope,
    parts: Vec<(String, Vec<EnvelopeRow>)>,
) -> Result<Vec<EnvelopeRow>, Error> {
    let env = &e.envelope;
    let (along_axis, across_axis) = env.axes();
    let setup = setup_digest(e);
    let mut seen: Vec<Option<&str>> = vec![None; across_axis.steps];
    for (file, rows) in &parts {
        if let Some(r) = rows.iter().find(|r| r.envelope != env.name) {
            return Err(Error::Usage(format!(
                "{file} holds rows of envelope `{}`, not `{}`",
                r.envelope, env.name
            )));
        }
        if let Some(r) = rows.iter().find(|r| r.engine != e.scenario.sim.engine) {
            return Err(Error::Usage(format!(
                "{file} holds rows landed on the {} engine; this run lands `{}` on {}: \
                 merge the rows of one engine (--engine)",
                r.engine, env.name, e.scenario.sim.engine
            )));
        }
        if let Some(r) = rows.iter().find(|r| r.setup != setup) {
            return Err(Error::Usage(if r.setup.is_empty() {
                format!(
                    "{file} has rows that carry no setup (written by an earlier touchdown): \
                     land its lines again to merge them"
                )
            } else {
                format!(
                    "{file} holds rows of another setup of `{}` (setup {}, this run's {setup}): \
                     its grid, inputs, laws, iterations, vehicle, scenario or flags differ; \
                     merge the shards of one run, with the flags it was run with",
                    env.name, r.setup
                )
            }));
        }
        if let Some(r) = rows.iter().find(|r| !env.dampers.contains(&r.damper)) {
            return Err(Error::Usage(format!(
                "{file} has rows of the {} law, which `{}` does not land",
                r.damper.name(),
                env.name
            )));
        }
        let mut lines: Vec<usize> = rows.iter().map(|r| r.line).collect();
        lines.sort_unstable();
        lines.dedup();
        for line in lines {
            let slot = seen.get_mut(line).ok_or_else(|| {
                Error::Usage(format!(
                    "{file} has line {line}; `{}` has lines 0 to {}",
                    env.name,
                    across_axis.steps - 1
                ))
            })?;
            if let Some(other) = slot {
                return Err(Error::Usage(format!(
                    "line {line} is in both {other} and {file}: give each shard's rows once"
                )));
            }
            *slot = Some(file);
            for &kind in &env.dampers {
                let cells = rows
                    .iter()
                    .filter(|r| r.line == line && r.damper == kind && !r.probe)
                    .count();
                if cells != along_axis.steps {
                    let why = if cells > along_axis.steps {
                        "rows given twice: an edited file, or one shard's rows appended twice"
                    } else {
                        "a cut-short file"
                    };
                    return Err(Error::Usage(format!(
                        "{file}: line {line} has {cells} of its {} cells with {}: {why}",
                        along_axis.steps,
                        kind.name()
                    )));
                }
            }
        }
    }
    if let Some(line) = seen.iter().position(Option::is_none) {
        return Err(Error::Usage(format!(
            "no file has line {line} of `{}`: merge every shard's rows (lines 0 to {})",
            env.name,
            across_axis.steps - 1
        )));
    }
    let mut rows: Vec<EnvelopeRow> = parts.into_iter().flat_map(|(_, r)| r).collect();
    // One run's order: by line, then law (as the envelope lists them),
    // then along the line, whatever order the files hold them in.
    let law = |k: DamperKind| env.dampers.iter().position(|&d| d == k);
    let along = env.boundary.along;
    rows.sort_by(|a, b| {
        (a.line, law(a.damper))
            .cmp(&(b.line, law(b.damper)))
            .then(a.along(along).total_cmp(&b.along(along)))
    });
    Ok(rows)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A grid cell of law mr on line 0 at (x, y): not upright, no figures.
    fn cell(x: f64, y: f64) -> EnvelopeRow {
        EnvelopeRow {
            envelope: "e".into(),
            engine: EngineKind::Rapier,
            setup: String::new(),
            damper: DamperKind::Mr,
            probe: false,
            line: 0,
            x,
            y,
            upright: false,
            tipped_over: false,
            bottomed_out: false,
            outcome: None,
            max_tilt_deg: 0.0,
            peak_spring_n: 0.0,
            peak_total_n: 0.0,
            peak_decel_g: 0.0,
            problems: None,
        }
    }

    /// A line's rows at x = 0, 1, 2, 3: upright, upright, not a landing,
    /// tipped. The edge is drawn only between two landings of which one
    /// tipped; the upright landing beside the run that is none is counted
    /// (it drew an edge at 1.5 "below", from a run that says nothing of
    /// tipping).
    #[test]
    fn no_edge_is_drawn_beside_a_run_that_is_not_a_landing() {
        let row = |x: f64, upright: bool, tipped: bool, problems: Option<&str>| EnvelopeRow {
            upright,
            tipped_over: tipped,
            problems: problems.map(str::to_string),
            ..cell(x, 0.0)
        };
        let axis = Axis {
            input: crate::description::envelope::Input::named("mu").unwrap(),
            from: 0.0,
            to: 0.0,
            steps: 1,
        };
        let resolved = [row(0.0, true, false, None), row(1.0, false, true, None)];
        let drawn = edge(&resolved, Along::X, &axis);
        assert_eq!(
            (drawn.len(), drawn[0].at, drawn[0].upright_below),
            (1, 0.5, true)
        );
        assert_eq!(unresolved_brackets(&resolved), 0);
        let rows = [
            row(0.0, true, false, None),
            row(1.0, true, false, None),
            row(2.0, false, false, Some("a foot left the grid")),
            row(3.0, false, true, None),
        ];
        assert!(edge(&rows, Along::X, &axis).is_empty());
        assert_eq!(unresolved_brackets(&rows), 1);
    }

    /// The JSON lists a cell's problems, one string each, where the rows
    /// file joins them in one column.
    #[test]
    fn a_cells_problems_are_a_list_in_the_json() {
        let mut row = EnvelopeRow {
            problems: Some(
                ["leg 0: stroke is NaN: the landing diverged", "the books"]
                    .join(PROBLEMS_JOINED_BY),
            ),
            ..cell(1.0, 2.0)
        };
        let json = |r: &EnvelopeRow| serde_json::to_value(JsonCell::from(r)).unwrap();
        assert_eq!(
            json(&row)["problems"],
            serde_json::json!(["leg 0: stroke is NaN: the landing diverged", "the books"])
        );
        row.problems = None;
        assert_eq!(json(&row)["problems"], serde_json::json!([]));
        // Every other field as the row's own serialisation has it.
        let (mut listed, plain) = (json(&row), serde_json::to_value(&row).unwrap());
        listed["problems"] = serde_json::Value::Null;
        assert_eq!(listed, plain);
    }
}
