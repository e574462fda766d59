//! `touchdown envelope`: the landing-stability envelope over a grid of two
//! inputs, or one shard of it, or its shards merged.

use crate::campaign::shard::Shard;
use crate::description::envelope::{Envelope, LoadedEnvelope};
use crate::error::Error;
use crate::model::three_d::ThreeDModel;
use crate::sink;
use crate::study::envelope::{self, EnvelopeReport, EnvelopeRow};

use crate::cli::args::{BindingLaw, EnvelopeArgs};
use crate::cli::{in_pool, progress_bar_of};

/// Returns whether every landing was one (exit 1 otherwise, as `land`).
pub fn run(args: &EnvelopeArgs) -> Result<bool, Error> {
    for path in args.rows.iter().chain(&args.output.output) {
        sink::check_writable(path)?;
    }
    if let Some(dir) = &args.plot {
        sink::check_folder(dir, "--plot")?;
    }
    let (e, rows) = landed(args)?;
    // The rows and the plots land together or not at all.
    let mut staged = sink::Staged::default();
    if let Some(path) = &args.rows {
        staged.add(path, sink::csv::envelope_rows(&rows).as_bytes())?;
    }
    let report = EnvelopeReport::new(&e, &rows);
    if let Some(dir) = &args.plot {
        staged.folder(dir)?;
        for (name, svg) in sink::plot::envelope_maps(&report)? {
            staged.add(&dir.join(name), svg.as_bytes())?;
        }
    }
    for path in staged.commit()? {
        if args.plot.as_ref().is_some_and(|dir| path.starts_with(dir)) {
            eprintln!("{}", path.display());
        }
    }
    args.output
        .emit(&report, sink::terminal::envelope, sink::csv::envelope_edge)?;
    Ok(rows.iter().all(|r| r.problems.is_none()))
}

/// Land the envelope (or its shard) `args` names, or merge its shards,
/// with no sink: the envelope as flags changed it, and its rows.
pub fn landed(args: &EnvelopeArgs) -> Result<(LoadedEnvelope, Vec<EnvelopeRow>), Error> {
    let mut e = Envelope::load(&args.envelope)?;
    if let Some(engine) = args.engine {
        e.envelope.engine = Some(engine);
        e.scenario.sim.engine = engine;
    }
    BindingLaw::choose(
        &args.damper,
        args.custom.as_ref(),
        &mut e.envelope.dampers,
        &mut e.vehicle,
        true,
    )?;
    let rows = if args.merge.is_empty() {
        let lines = e.envelope.axes().1.steps;
        let shard = args.shard.unwrap_or(Shard::ALL);
        let mine = shard.samples(lines);
        if mine.is_empty() {
            return Err(Error::Usage(format!(
                "shard {}/{} of {lines} lines has no lines; use fewer shards",
                shard.index, shard.count
            )));
        }
        let tasks = envelope::task_count(&e, mine.clone());
        crate::model::estimate::say(
            &format!("envelope {}", e.envelope.name),
            envelope::landing_count(&e, mine.clone()),
            {
                let (vehicle, scenario) = e.at(e.envelope.x.from, e.envelope.y.from);
                crate::model::estimate::three_d(&ThreeDModel::resolved(&vehicle, &scenario)?)
            },
            crate::model::estimate::threads(args.workers.threads),
            "fewer steps or iterations, a shorter duration_s, or --shard over several machines",
        );
        let bar = progress_bar_of(tasks as u64, "lines x laws", args.workers.quiet);
        let started = std::time::Instant::now();
        let tick = |n: usize| bar.inc(n as u64);
        let rows = in_pool(args.workers.threads, || {
            envelope::run(&e, mine.clone(), &tick)
        })??;
        bar.finish_and_clear();
        if !args.workers.quiet {
            eprintln!(
                "landed {} lines x {} laws ({} landings) in {:.2} s",
                mine.len(),
                e.envelope.dampers.len(),
                rows.len(),
                started.elapsed().as_secs_f64()
            );
        }
        rows
    } else {
        let parts = args
            .merge
            .iter()
            .map(|p| Ok((p.display().to_string(), envelope::read_rows(p)?)))
            .collect::<Result<Vec<_>, Error>>()?;
        envelope::merge(&e, parts)?
    };
    Ok((e, rows))
}
