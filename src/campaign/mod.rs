//! Campaigns: many dispersed landings of one vehicle, in parallel, one row
//! of figures per landing, and the summary engineers size legs from.
//!
//! - [`run`] lands a campaign's samples (all, or one shard's share) over
//!   the cores with rayon; rows come back in sample order whatever the
//!   thread count, so the output bytes depend only on the inputs.
//! - [`summary`]: percentiles and probabilities from the rows.
//! - [`shard`]: splitting a campaign across machines, and merging the parts.

pub mod shard;
pub mod summary;

use crate::damper::DamperKind;
use crate::description::{Draw, EngineKind, LoadedCampaign};
use crate::error::Error;
use crate::model::one_dof::OneDofLanding;
use crate::model::three_d::stability::Outcome;
use crate::model::three_d::{self, ThreeDModel};
use crate::model::{LandingRun, ModelKind};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::ops::Range;
use std::sync::atomic::{AtomicUsize, Ordering};

/// Samples landed one after another by one task, and counted to the
/// progress callback together: many for the 1-DOF model (a landing takes
/// microseconds), one for the 3D model. Fixed per model, so the split never
/// depends on the thread count (and rows come back in order anyway).
fn chunk(model: ModelKind) -> usize {
    match model {
        ModelKind::OneDof => 256,
        ModelKind::ThreeD => 1,
    }
}

/// One landing of a campaign: which one, its inputs, and its figures.
/// The rows of a campaign describe it completely (campaign, seed, size and
/// model are on every row), so shards can be merged from their rows alone.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LandingRow {
    pub campaign: String,
    pub seed: u64,
    pub samples: usize,
    pub model: ModelKind,
    /// The engine that landed it (3D); empty for the 1-DOF model, and in
    /// rows written before the column.
    #[serde(default)]
    pub engine: Option<EngineKind>,
    pub sample: usize,
    pub damper: DamperKind,
    // The sample's inputs (a `Draw`, spelt out: CSV has no nesting).
    pub velocity_mps: f64,
    pub tilt_deg: f64,
    pub tilt_azimuth_deg: f64,
    pub drift_mps: f64,
    pub drift_azimuth_deg: f64,
    pub ground_stiffness_n_per_m: f64,
    pub mu: f64,
    pub mass_kg: f64,
    /// The ground's slope (deg; 3D); 0 in rows written before the column.
    #[serde(default)]
    pub slope_deg: f64,
    #[serde(default)]
    pub slope_azimuth_deg: f64,
    /// Peak strut spring force k s, the largest over the legs (N).
    pub peak_spring_n: f64,
    /// Peak total strut force |k s + c s_dot|, the largest over the legs (N).
    pub peak_total_n: f64,
    /// Largest stroke over the legs (m).
    pub max_stroke_m: f64,
    /// Peak upward acceleration of the carried mass (g): 3D, of the centre
    /// of mass; 1-DOF, peak total force / (m g) - 1.
    pub peak_decel_g: f64,
    /// Some strut reached its end stop (3D; 1-DOF when the vehicle has a
    /// gear: stroke >= its stroke limit).
    pub bottomed_out: Option<bool>,
    /// 3D: the body tilted past the tip-over angle.
    pub tipped_over: Option<bool>,
    /// 3D: how the landing ended (upright, tipping, tipped, moving); empty
    /// in rows written before the column.
    #[serde(default)]
    pub outcome: Option<Outcome>,
    /// When the landing settled (s); empty when it did not within the run.
    pub settle_s: Option<f64>,
    /// Why this is not a landing ([`LandingRun::problems`], joined by
    /// "; "); empty when it is one. Its figures are then left out of the
    /// summary. (Absent from rows written before the column was added.)
    #[serde(default)]
    pub problems: Option<String>,
    /// The crush law: the most a strut's honeycomb crushed (m); empty under
    /// the other laws, and in rows written before the column.
    #[serde(default)]
    pub max_crushed_m: Option<f64>,
    /// A body with a nozzle: its exit's least clearance (m), negative where
    /// it went into the ground; empty otherwise.
    #[serde(default)]
    pub min_nozzle_clearance_m: Option<f64>,
    /// A cantilever gear: the most a secondary strut carried, either way
    /// (N); empty otherwise.
    #[serde(default)]
    pub peak_secondary_n: Option<f64>,
    /// What the run was landed in ([`LoadedCampaign::setup_digest`]): the
    /// campaign, vehicle, scenario and ground as resolved; empty in rows
    /// written before the column.
    #[serde(default)]
    pub setup: String,
    /// The sample's other dispersed inputs (beyond the ten columns every
    /// row has), by key: columns of their own after the figures, written
    /// and read by the row sinks.
    #[serde(skip)]
    pub inputs: Vec<(&'static str, f64)>,
}

impl LandingRow {
    /// Whether the step resolved this landing (no problems).
    pub fn is_landing(&self) -> bool {
        self.problems.is_none()
    }
}

/// Land the samples in `samples` (a shard's share, or all of them) with
/// every law of the campaign, calling `progress(n)` as each n samples finish.
pub fn run(
    c: &LoadedCampaign,
    samples: Range<usize>,
    progress: &(dyn Fn(usize) + Sync),
) -> Result<Vec<LandingRow>, Error> {
    let size = chunk(c.campaign.model);
    let chunks: Vec<Range<usize>> = samples
        .clone()
        .step_by(size)
        .map(|start| start..(start + size).min(samples.end))
        .collect();
    // The refusal names the first sample that fails, whatever the threads:
    // a chunk past a failure already found is skipped, every chunk before
    // it lands, and the chunks' results are read in order.
    let first_failure = AtomicUsize::new(usize::MAX);
    let rows: Vec<Option<Result<Vec<LandingRow>, Error>>> = chunks
        .into_par_iter()
        .map(|chunk| {
            if chunk.start > first_failure.load(Ordering::Relaxed) {
                return None;
            }
            let len = chunk.len();
            let rows = chunk
                .clone()
                .map(|i| {
                    land_sample(c, i).inspect_err(|_| {
                        first_failure.fetch_min(i, Ordering::Relaxed);
                    })
                })
                .collect::<Result<Vec<Vec<_>>, _>>()
                .map(|r| r.into_iter().flatten().collect());
            progress(len);
            Some(rows)
        })
        .collect();
    let chunks: Vec<Vec<LandingRow>> = rows.into_iter().flatten().collect::<Result<_, _>>()?;
    // Into one vector of the rows' own length, each chunk freed as it is
    // moved: a flattening collect doubles its buffer past the rows (a
    // 637 MB buffer for 1.4 million rows aborted under `ulimit -v 1000000`
    // beside the chunks still held).
    let setup = c.setup_digest();
    let mut rows = Vec::with_capacity(chunks.iter().map(Vec::len).sum());
    for chunk in chunks {
        rows.extend(chunk.into_iter().map(|mut row| {
            row.setup.clone_from(&setup);
            row
        }));
    }
    Ok(rows)
}

/// One sample, landed once with each of the campaign's laws.
pub fn land_sample(c: &LoadedCampaign, index: usize) -> Result<Vec<LandingRow>, Error> {
    let draw = c.draw(index);
    let (vehicle, scenario) = c.apply(&draw);
    let campaign = &c.campaign;
    // A draw the model cannot land is the campaign's input error, named by
    // its sample, as `land` refuses the same leg.
    let in_sample = |e: Error| match e {
        Error::Usage(message) => Error::Usage(format!(
            "sample {index} of campaign {}: {message} (the draw: {}); narrow the dispersion \
             that drew it, or change the campaign's vehicle or scenario file (batch has no \
             flags for them)",
            campaign.name,
            draw.summary()
        )),
        other => other,
    };
    let runs: Vec<LandingRun> = match campaign.model {
        ModelKind::OneDof => {
            let landing = OneDofLanding::new(&vehicle, &scenario);
            for &k in &campaign.dampers {
                landing
                    .check_stable(&vehicle.damper, k)
                    .map_err(in_sample)?;
            }
            campaign
                .dampers
                .iter()
                .map(|&k| landing.run(&vehicle.damper, k))
                .collect()
        }
        ModelKind::ThreeD => {
            let model = ThreeDModel::resolved(&vehicle, &scenario).map_err(in_sample)?;
            for &k in &campaign.dampers {
                vehicle
                    .damper
                    .check_sized(k, &model.sizing)
                    .map_err(in_sample)?;
            }
            campaign
                .dampers
                .iter()
                .map(|&k| three_d::land(&model, &vehicle.damper, k).0)
                .collect()
        }
    };
    Ok(runs
        .into_iter()
        .map(|run| row(c, index, &draw, run))
        .collect())
}

/// A landing's row: its inputs and its figures.
fn row(c: &LoadedCampaign, index: usize, draw: &Draw, run: LandingRun) -> LandingRow {
    let campaign = &c.campaign;
    let problems = Some(run.problems().join("; ")).filter(|p| !p.is_empty());
    LandingRow {
        campaign: campaign.name.clone(),
        seed: campaign.seed,
        samples: campaign.samples,
        model: campaign.model,
        engine: (campaign.model == ModelKind::ThreeD).then_some(c.scenario.sim.engine),
        sample: index,
        damper: run.damper,
        velocity_mps: draw.velocity_mps,
        tilt_deg: draw.tilt_deg,
        tilt_azimuth_deg: draw.tilt_azimuth_deg,
        drift_mps: draw.drift_mps,
        drift_azimuth_deg: draw.drift_azimuth_deg,
        ground_stiffness_n_per_m: draw.ground_stiffness_n_per_m,
        mu: draw.mu,
        mass_kg: draw.mass_kg,
        slope_deg: draw.slope_deg,
        slope_azimuth_deg: draw.slope_azimuth_deg,
        peak_spring_n: run.peak_spring_n(),
        peak_total_n: run.peak_total_n(),
        max_stroke_m: run.max_stroke_m(),
        peak_decel_g: run.peak_decel_g(),
        bottomed_out: run.bottomed_out(),
        tipped_over: run.tipped_over(),
        outcome: run.vehicle.as_ref().map(|v| v.outcome),
        settle_s: run.settle_s(),
        problems,
        max_crushed_m: run.max_crushed_m(),
        min_nozzle_clearance_m: run.min_nozzle_clearance_m(),
        peak_secondary_n: run.peak_secondary_n(),
        // [`run`] stamps every row of the run with it.
        setup: String::new(),
        inputs: draw.others.iter().map(|&(i, x)| (i.key, x)).collect(),
    }
}
