//! `touchdown batch`: a Monte Carlo campaign, or one shard of it.

use crate::campaign::{self, LandingRow, shard::Shard, summary};
use crate::description::Campaign;
use crate::description::campaign::LoadedCampaign;
use crate::error::Error;
use crate::model::ModelKind;
use crate::model::one_dof::OneDofLanding;
use crate::model::three_d::ThreeDModel;
use crate::sink;

use crate::cli::args::{BatchArgs, BindingLaw, CLI, ThreeDWay};
use crate::cli::progress_bar;

pub fn run(args: &BatchArgs) -> Result<bool, Error> {
    args.outputs.check(&args.output)?;
    let (c, shard, rows) = landed(args)?;
    args.outputs.write(&rows)?;
    let summary = summary::summarise(&rows).expect("a shard with samples has rows");
    let heading = sink::terminal::campaign_heading(&c, shard);
    args.output.emit(
        &summary,
        |s| format!("{heading}\n{}", sink::terminal::campaign_summary(s)),
        sink::csv::campaign_summary,
    )?;
    Ok(summary.all_landed())
}

/// Land the campaign (or its shard) `args` names, with no sink: the
/// campaign as flags changed it, the shard, and its rows.
pub fn landed(args: &BatchArgs) -> Result<(LoadedCampaign, Shard, Vec<LandingRow>), Error> {
    let mut c = Campaign::load(&args.campaign)?;
    if let Some(n) = args.samples {
        c.campaign.samples = n;
    }
    if let Some(seed) = args.seed {
        c.campaign.seed = seed;
    }
    if let Some(engine) = args.engine {
        c.campaign.engine = Some(engine);
        c.scenario.sim.engine = engine;
    }
    if let Some(model) = args.model {
        c.campaign.model = model;
        if model == ModelKind::ThreeD {
            c.vehicle.three_d()?;
        }
    }
    BindingLaw::choose(
        &args.damper,
        args.custom.as_ref(),
        &mut c.campaign.dampers,
        &mut c.vehicle,
        c.campaign.model == ModelKind::ThreeD,
    )?;
    c.campaign
        .validate(&CLI)
        .map_err(|e| match e.field.as_str() {
            "samples" => Error::Input(crate::error::InputError {
                field: "--samples".into(),
                ..e
            }),
            _ => e.into(),
        })?;
    if c.campaign.model == ModelKind::OneDof {
        if args.engine.is_some() {
            return Err(Error::Usage(
                "--engine: the 1-DOF model runs on no 3D engine; add --model 3d (or model = \
                 \"3d\" in the campaign), or leave it out"
                    .into(),
            ));
        }
        crate::cli::args::flat_for_1dof(&c.scenario, &c.vehicle, ThreeDWay::ModelFlag)?;
        if c.campaign.dispersions.get("slope_deg").is_some() {
            return Err(Error::Usage(
                "dispersions.slope_deg: the 1-DOF leg stands on flat ground; disperse the \
                 slope with --model 3d (or model = \"3d\"), or leave it out"
                    .into(),
            ));
        }
    }
    c.check_inputs_used()?;
    c.check_sizing_corners()?;
    let shard = args.shard.unwrap_or(Shard::ALL);
    let samples = shard.samples(c.campaign.samples);
    if samples.is_empty() {
        return Err(Error::Usage(format!(
            "shard {}/{} of {} samples has no samples; use fewer shards",
            shard.index, shard.count, c.campaign.samples
        )));
    }
    let landings = samples.len() * c.campaign.dampers.len();
    let each = match c.campaign.model {
        ModelKind::OneDof => {
            crate::model::estimate::one_dof(OneDofLanding::new(&c.vehicle, &c.scenario).model.steps)
        }
        ModelKind::ThreeD => {
            crate::model::estimate::three_d(&ThreeDModel::resolved(&c.vehicle, &c.scenario)?)
        }
    };
    crate::model::estimate::say(
        &format!("batch {}", c.campaign.name),
        landings,
        each,
        crate::model::estimate::threads(args.workers.threads),
        "fewer --samples, or --shard over several machines",
    );
    crate::memory::check_rows_fit(landings)?;
    let bar = progress_bar(samples.len() as u64, args.workers.quiet);
    let started = std::time::Instant::now();
    let tick = |n: usize| bar.inc(n as u64);
    let rows = crate::cli::in_pool(args.workers.threads, || {
        campaign::run(&c, samples.clone(), &tick)
    })??;
    bar.finish_and_clear();
    if !args.workers.quiet {
        let s = started.elapsed().as_secs_f64();
        eprintln!(
            "landed {} samples x {} laws in {s:.2} s ({:.0} landings/s)",
            samples.len(),
            c.campaign.dampers.len(),
            landings as f64 / s
        );
    }
    Ok((c, shard, rows))
}
