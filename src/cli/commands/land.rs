//! `touchdown land`: one scenario, one or more laws, 1-DOF or 3D.

use crate::damper::DamperKind;
use crate::description::{Scenario, Vehicle};
use crate::error::Error;
use crate::model::estimate;
use crate::model::one_dof::OneDofLanding;
use crate::model::three_d::{self, Frame, ThreeDModel};
use crate::model::{LandingRun, ModelKind};
use crate::report::{LandReport, RunReport, ScenarioReport};
use crate::sink;
use crate::sink::rerun::{self as rerun_sink, RecordingTarget};
use crate::trace::Trace;

use crate::cli::announce;
use crate::cli::args::{BindingLaw, DamperChoice, LandArgs, RecordingArgs};
use crate::sink::style::Series;

/// What `land` computed, before any sink: the report, and every run's
/// samples (what the recording, the CSV and the Python package's traces
/// are drawn from).
pub struct Landed {
    pub vehicle: Vehicle,
    pub scenario: Scenario,
    pub kinds: Vec<DamperKind>,
    pub report: LandReport,
    pub samples: Samples,
}

/// Each run's samples, in the order of [`Landed::kinds`].
pub enum Samples {
    OneDof(Vec<Trace>),
    ThreeD {
        model: Box<ThreeDModel>,
        frames: Vec<Vec<Frame>>,
    },
}

/// Land; `Ok(false)` when some run's figures are not a landing.
pub fn run(args: &LandArgs) -> Result<bool, Error> {
    let landed = land(args)?;
    let target = record(&landed, &args.recording)?;
    match &landed.samples {
        Samples::OneDof(traces) => {
            args.output
                .emit(&landed.report, sink::terminal::land, |_| {
                    sink::csv::traces(landed.kinds.iter().map(|k| k.name()).zip(traces))
                })?
        }
        Samples::ThreeD { frames, .. } => {
            args.output
                .emit(&landed.report, sink::terminal::land, |_| {
                    sink::csv::frames(landed.kinds.iter().map(|k| k.name()).zip(frames))
                })?
        }
    }
    target.iter().for_each(announce);
    Ok(landed.clean())
}

impl Landed {
    /// Whether every run's figures are a landing.
    pub fn clean(&self) -> bool {
        self.report.runs.iter().all(|r| r.problems.is_empty())
    }
}

/// Land every law `args` names, with no sink.
pub fn land(args: &LandArgs) -> Result<Landed, Error> {
    let (scenario, mut vehicle, changed) =
        crate::cli::args::landing(&args.scenario, &args.vehicle, args.model)?;
    vehicle.damper.custom = args.custom.as_ref().map(|c| c.settings.clone());
    let kinds = BindingLaw::after(args.custom.as_ref(), DamperChoice::resolve(&args.damper));
    crate::cli::args::only_landed_laws(&changed, &kinds, "land", false)?;
    match args.model {
        ModelKind::OneDof => {
            let landing = OneDofLanding::new(&vehicle, &scenario);
            for &kind in &kinds {
                landing.check_stable(&vehicle.damper, kind)?;
            }
            landing.check_memory(kinds.len(), !args.recording.no_rrd)?;
            estimate::say(
                "land",
                kinds.len(),
                estimate::one_dof(landing.model.steps),
                1,
                "a shorter --duration or a coarser --dt",
            );
            let (runs, traces): (Vec<LandingRun>, Vec<Trace>) = kinds
                .iter()
                .map(|&kind| landing.run_traced(&vehicle.damper, kind))
                .unzip();
            let report = LandReport {
                model: ModelKind::OneDof,
                scenario: ScenarioReport::new(&vehicle, &scenario, changed),
                runs: runs.iter().map(RunReport::from).collect(),
                reductions: crate::report::reductions(&runs),
            };
            Ok(Landed {
                vehicle,
                scenario,
                kinds,
                report,
                samples: Samples::OneDof(traces),
            })
        }
        ModelKind::ThreeD => {
            let model = ThreeDModel::resolved(&vehicle, &scenario)?;
            for &kind in &kinds {
                vehicle.damper.check_sized(kind, &model.sizing)?;
            }
            model.check_memory(kinds.len(), !args.recording.no_rrd)?;
            estimate::say(
                "land",
                kinds.len(),
                estimate::three_d(&model),
                1,
                "a shorter --duration, a coarser --dt or heightfield spacing_m",
            );
            let (runs, frames): (Vec<LandingRun>, Vec<Vec<Frame>>) = kinds
                .iter()
                .map(|&kind| three_d::land(&model, &vehicle.damper, kind))
                .unzip();
            let scenario_report =
                ScenarioReport::new(&vehicle, &scenario, changed).with_three_d(&model, &scenario);
            let report = LandReport {
                model: ModelKind::ThreeD,
                scenario: scenario_report,
                runs: runs.iter().map(RunReport::from).collect(),
                reductions: crate::report::reductions(&runs),
            };
            Ok(Landed {
                vehicle,
                scenario,
                kinds,
                report,
                samples: Samples::ThreeD {
                    model: Box::new(model),
                    frames,
                },
            })
        }
    }
}

/// Record the landing where `recording` says, if it says; the target.
pub fn record(
    landed: &Landed,
    recording: &RecordingArgs,
) -> Result<Option<RecordingTarget>, Error> {
    let Landed {
        vehicle,
        scenario,
        kinds,
        report,
        samples,
    } = landed;
    match samples {
        Samples::OneDof(traces) => {
            let target = recording.target(&report.scenario, "1dof")?;
            if let Some(target) = &target {
                let runs: Vec<_> = kinds
                    .iter()
                    .zip(traces.iter().cloned())
                    .map(|(k, trace)| {
                        (
                            format!("1dof/{}", k.name()),
                            k.name().to_string(),
                            Series::Law(*k),
                            trace,
                        )
                    })
                    .collect();
                rerun_sink::record_1dof(target, &format!("{} 1-DOF", scenario.id), &runs)?;
            }
            Ok(target)
        }
        Samples::ThreeD { model, frames } => {
            let tag = format!("3d-{}", model.engine);
            let target = recording.target(&report.scenario, &tag)?;
            if let Some(target) = &target {
                let reference = OneDofLanding::new(vehicle, scenario);
                let landings: Vec<_> = kinds.iter().copied().zip(&frames[..]).collect();
                rerun_sink::record_3d(
                    target,
                    &format!("{} 3D ({})", scenario.id, model.engine),
                    model,
                    &landings,
                    |kind| {
                        kind.on_spring()
                            .then(|| reference.run_traced(&vehicle.damper, kind).1)
                    },
                )?;
            }
            Ok(target)
        }
    }
}
