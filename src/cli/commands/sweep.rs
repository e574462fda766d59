//! `touchdown sweep`: the passive coefficient sweep, with the MR point.

use crate::damper::DamperKind;
use crate::error::Error;
use crate::model::one_dof::OneDofLanding;
use crate::report::{ScenarioReport, SweepReport};
use crate::sink;
use crate::sink::rerun::RecordingTarget;
use crate::study::{self};

use crate::cli::announce;
use crate::cli::args::{COEFFICIENTS, SweepArgs, check_list};
use crate::sink::rerun as rerun_sink;
use crate::sink::style::Series;

pub fn run(args: &SweepArgs) -> Result<(), Error> {
    let coefficients = args
        .coefficients
        .clone()
        .unwrap_or_else(|| study::sweep::STUDY_COEFFICIENTS.to_vec());
    check_list(&coefficients, &COEFFICIENTS)?;
    let (scenario, vehicle, changed) =
        crate::cli::args::one_dof_landing(&args.scenario, &args.vehicle, "sweep")?;
    crate::cli::args::only_mr_and_passive(&changed, "sweep", true)?;
    let landing = OneDofLanding::new(&vehicle, &scenario);
    landing.check_laws(&vehicle.damper, &[DamperKind::Mr], &coefficients)?;
    let sweep = study::sweep::sweep(&vehicle, &scenario, &coefficients);
    let report = SweepReport::new(ScenarioReport::new(&vehicle, &scenario, changed), &sweep);
    let target = args.rrd.clone().map(RecordingTarget::File);
    if let Some(target) = &target {
        let landing = OneDofLanding::new(&vehicle, &scenario);
        let mut runs: Vec<_> = coefficients
            .iter()
            .map(|&c| {
                let mut dampers = vehicle.damper.clone();
                dampers.passive.c_ns_per_m = c;
                let (_, trace) = landing.run_traced(&dampers, DamperKind::Passive);
                (
                    format!("passive/c{c:.0}"),
                    format!("passive c = {c:.0} N s/m"),
                    Series::Law(DamperKind::Passive),
                    trace,
                )
            })
            .collect();
        let (_, trace) = landing.run_traced(&vehicle.damper, DamperKind::Mr);
        runs.push(("mr".into(), "MR".into(), Series::Law(DamperKind::Mr), trace));
        rerun_sink::record_1dof(target, &format!("{} sweep", scenario.id), &runs)?;
    }
    args.output
        .emit(&report, sink::terminal::sweep, sink::csv::sweep)?;
    target.iter().for_each(announce);
    Ok(())
}
