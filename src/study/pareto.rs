//! The study's open question: can a semi-active law beat the best fixed
//! damper on peak spring force and peak total force at once?
//!
//! For one scenario, in either model: the passive damper swept over c, its
//! non-dominated front of (peak spring, peak total); the force-limiting law
//! swept over its target, its front; and each law's operating point, with
//! which passive coefficients it beats on both metrics and which beat it.
//! The force limit's front starts at the lowest target it can hold with
//! the stroke inside the limit, found by bisection: the truth the
//! peak-minimising law's closed-form target is tested against.

use crate::damper::{DamperKind, DamperSettings};
use crate::model::{Lander, LandingRun};
use rayon::prelude::*;

/// Passive coefficients swept: log-spaced over this range (N s/m).
pub const PASSIVE_RANGE: (f64, f64) = (1e3, 1.2e5);
pub const PASSIVE_POINTS: usize = 81;
/// Force-limit targets swept, from the lowest feasible one up to the
/// two-state skyhook's peak (above it the limit never acts).
const TARGET_POINTS: usize = 41;

/// One landing on the (peak spring, peak total) plane.
#[derive(Debug, Clone, PartialEq)]
pub struct Point {
    pub kind: DamperKind,
    /// What was varied: c for the passive damper (N s/m), the target for
    /// the force limit (N); the law's c_max for the others.
    pub parameter: f64,
    pub peak_spring_n: f64,
    pub peak_total_n: f64,
    pub max_stroke_m: f64,
}

impl Point {
    fn of(run: &LandingRun, parameter: f64) -> Self {
        Point {
            kind: run.damper,
            parameter,
            peak_spring_n: run.peak_spring_n(),
            peak_total_n: run.peak_total_n(),
            max_stroke_m: run.max_stroke_m(),
        }
    }

    /// Better or equal on both metrics and strictly better on one.
    pub fn dominates(&self, other: &Point) -> bool {
        self.peak_spring_n <= other.peak_spring_n
            && self.peak_total_n <= other.peak_total_n
            && (self.peak_spring_n < other.peak_spring_n || self.peak_total_n < other.peak_total_n)
    }
}

/// A law's point against the passive sweep.
#[derive(Debug, Clone, PartialEq)]
pub struct Verdict {
    pub name: String,
    pub point: Point,
    /// Passive coefficients this point beats on both metrics at once.
    pub beats: Vec<f64>,
    /// Passive coefficients that beat this point on both.
    pub beaten_by: Vec<f64>,
    /// Whether it beats the passive damper of lowest peak total force (the
    /// "best fixed damper" for the touchdown load) on both metrics.
    pub beats_best_passive: bool,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Pareto {
    pub passive: Vec<Point>,
    /// The non-dominated passive points, by rising peak spring force.
    pub passive_front: Vec<Point>,
    /// The passive point of lowest peak total force.
    pub best_passive: Point,
    /// The force limit over its targets (feasible ones), its front.
    pub force_limit_front: Vec<Point>,
    pub stroke_limit_m: f64,
    pub verdicts: Vec<Verdict>,
}

/// The non-dominated points, sorted by peak spring force, each landing
/// once (several parameters can give the same one).
pub fn front(points: &[Point]) -> Vec<Point> {
    let mut f: Vec<Point> = points
        .iter()
        .filter(|p| !points.iter().any(|q| q.dominates(p)))
        .cloned()
        .collect();
    f.sort_by(|a, b| a.peak_spring_n.total_cmp(&b.peak_spring_n));
    f.dedup_by(|a, b| a.peak_spring_n == b.peak_spring_n && a.peak_total_n == b.peak_total_n);
    f
}

fn log_spaced(lo: f64, hi: f64, n: usize) -> impl Iterator<Item = f64> {
    (0..n).map(move |i| lo * (hi / lo).powf(i as f64 / (n - 1) as f64))
}

fn land_limited(landing: &impl Lander, dampers: &DamperSettings, target: f64) -> LandingRun {
    let mut d = dampers.clone();
    d.force_limit.target_n = target;
    landing.land(&d, DamperKind::ForceLimit)
}

/// Whether the force limit holds `run`'s target with the stroke in limit.
fn holds(run: &LandingRun, stroke_limit: f64) -> bool {
    run.force_limit.is_some_and(|f| f.infeasible_steps == 0) && run.max_stroke_m() <= stroke_limit
}

/// The lowest target the force limit holds within the stroke limit (N),
/// by bisection between the static load (never holdable) and a target it
/// holds; `None` when even the passive peak cannot be held.
pub fn lowest_target(
    landing: &impl Lander,
    dampers: &DamperSettings,
    stroke_limit: f64,
) -> Option<f64> {
    let mr_peak = landing.land(dampers, DamperKind::Mr).peak_total_n();
    lowest_target_under(landing, dampers, stroke_limit, mr_peak)
}

/// [`lowest_target`], given the two-state skyhook's peak total force: ten
/// times it is a target any law holds, the bisection's upper end.
fn lowest_target_under(
    landing: &impl Lander,
    dampers: &DamperSettings,
    stroke_limit: f64,
    mr_peak: f64,
) -> Option<f64> {
    let mut lo = landing.leg_weight_n();
    let mut hi = 10.0 * mr_peak;
    if !holds(&land_limited(landing, dampers, hi), stroke_limit) {
        return None;
    }
    // To 0.01% of the target.
    while hi - lo > 1e-4 * hi {
        let mid = 0.5 * (lo + hi);
        if holds(&land_limited(landing, dampers, mid), stroke_limit) {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    Some(hi)
}

/// The study for one scenario, landed by `landing` (the sweeps run over
/// the cores; the order of the points does not depend on it).
pub fn pareto(landing: &impl Lander, dampers: &DamperSettings, stroke_limit_m: f64) -> Pareto {
    // The peak-minimising law works to the same stroke limit.
    let mut dampers = dampers.clone();
    dampers.peak_min.stroke_limit_m = stroke_limit_m;
    let dampers = &dampers;
    let cs: Vec<f64> = log_spaced(PASSIVE_RANGE.0, PASSIVE_RANGE.1, PASSIVE_POINTS).collect();
    let passive: Vec<Point> = cs
        .par_iter()
        .map(|&c| {
            let mut d = dampers.clone();
            d.passive.c_ns_per_m = c;
            Point::of(&landing.land(&d, DamperKind::Passive), c)
        })
        .collect();
    let best_passive = passive
        .iter()
        .min_by(|a, b| a.peak_total_n.total_cmp(&b.peak_total_n))
        .expect("the sweep has points")
        .clone();
    // The two-state skyhook, landed once: its point, and the ends of the
    // force limit's search and sweep.
    let mr = landing.land(dampers, DamperKind::Mr);
    let mr_peak = mr.peak_total_n();
    let lowest = lowest_target_under(landing, dampers, stroke_limit_m, mr_peak);
    let force_limit_front = lowest.map_or_else(Vec::new, |t0| {
        let targets: Vec<f64> = log_spaced(t0, mr_peak.max(t0), TARGET_POINTS).collect();
        let points: Vec<Point> = targets
            .par_iter()
            .map(|&t| land_limited(landing, dampers, t))
            .filter(|r| holds(r, stroke_limit_m))
            .map(|r| {
                let t = r.force_limit.expect("a force limit").target_n;
                Point::of(&r, t)
            })
            .collect();
        front(&points)
    });
    let mut laws: Vec<(String, Point)> = std::iter::once(mr)
        .chain(
            [DamperKind::SkyhookContinuous, DamperKind::PeakMin]
                .into_iter()
                .map(|k| landing.land(dampers, k)),
        )
        .map(|run| {
            (
                run.damper.name().to_string(),
                Point::of(&run, run.c_max_ns_per_m),
            )
        })
        .collect();
    let vehicle_target = dampers.force_limit.target_n;
    laws.push((
        format!("force-limit {:.0} kN", vehicle_target / 1e3),
        Point::of(
            &land_limited(landing, dampers, vehicle_target),
            vehicle_target,
        ),
    ));
    // The force limit's target that beats the best passive damper by the
    // widest margin on both metrics, if any does.
    let margin = |p: &Point| {
        (1.0 - p.peak_spring_n / best_passive.peak_spring_n)
            .min(1.0 - p.peak_total_n / best_passive.peak_total_n)
    };
    if let Some(p) = force_limit_front
        .iter()
        .filter(|p| p.dominates(&best_passive))
        .max_by(|a, b| margin(a).total_cmp(&margin(b)))
    {
        laws.push((
            format!("force-limit {:.1} kN", p.parameter / 1e3),
            p.clone(),
        ));
    }
    let verdicts = laws
        .into_iter()
        .map(|(name, point)| Verdict {
            beats: passive
                .iter()
                .filter(|p| point.dominates(p))
                .map(|p| p.parameter)
                .collect(),
            beaten_by: passive
                .iter()
                .filter(|p| p.dominates(&point))
                .map(|p| p.parameter)
                .collect(),
            beats_best_passive: point.dominates(&best_passive),
            name,
            point,
        })
        .collect();
    Pareto {
        passive_front: front(&passive),
        passive,
        best_passive,
        force_limit_front,
        stroke_limit_m,
        verdicts,
    }
}
