//! `touchdown table`: the study's Table 2.

use crate::damper::DamperKind;
use crate::description::{Scenario, Vehicle};
use crate::error::Error;
use crate::model::one_dof::OneDofLanding;
use crate::report::TableReport;
use crate::sink;
use crate::sink::rerun::RecordingTarget;
use crate::study::{self};

use crate::cli::announce;
use crate::cli::args::{
    CLI, TableArgs, ThreeDWay, no_soil_on_1dof, only_1dof_inputs, only_mr_and_passive,
};
use crate::sink::rerun as rerun_sink;
use crate::sink::style::Series;

pub fn run(args: &TableArgs) -> Result<(), Error> {
    let (vehicle, scenarios, report) = landed(args)?;
    let target = args.rrd.clone().map(RecordingTarget::File);
    if let Some(target) = &target {
        record(&vehicle, &scenarios, target)?;
    }
    args.output
        .emit(&report, sink::terminal::table, sink::csv::table)?;
    target.iter().for_each(announce);
    Ok(())
}

/// Land Table 2 as `args` changes it, with no sink: the vehicle, the
/// study's scenarios and the report.
pub fn landed(args: &TableArgs) -> Result<(Vehicle, Vec<Scenario>, TableReport), Error> {
    let mut changed = Vec::new();
    let vehicle = args.vehicle.resolve("study-leg", &mut changed)?;
    let mut scenarios = Scenario::study_scenarios();
    let mut sim_changed = Vec::new();
    for s in &mut scenarios {
        args.sim.apply(s, &mut sim_changed);
        s.sim.validate(&CLI)?;
    }
    // The 1-DOF leg's inputs only: a 3D one was accepted and ignored.
    no_soil_on_1dof(args.vehicle.soil_unloading_ratio, ThreeDWay::None("table"))?;
    changed.extend(sim_changed);
    only_1dof_inputs(&scenarios[0], &changed, ThreeDWay::None("table"))?;
    only_mr_and_passive(&changed, "table", false)?;
    for s in &scenarios {
        OneDofLanding::new(&vehicle, s).check_laws(
            &vehicle.damper,
            &[DamperKind::Mr, DamperKind::Passive],
            &[],
        )?;
    }
    let rows = study::table::table(&vehicle, &scenarios);
    let report = TableReport::new(&vehicle, &rows);
    Ok((vehicle, scenarios, report))
}

/// Record every landing of the table to `target`.
pub fn record(
    vehicle: &Vehicle,
    scenarios: &[Scenario],
    target: &RecordingTarget,
) -> Result<(), Error> {
    let mut runs = Vec::new();
    for s in scenarios {
        let landing = OneDofLanding::new(vehicle, s);
        for kind in [DamperKind::Mr, DamperKind::Passive] {
            let (_, trace) = landing.run_traced(&vehicle.damper, kind);
            let (id, damper) = (&s.id, kind.name());
            runs.push((
                format!("{id}/{damper}"),
                format!("{id} {damper}"),
                Series::Law(kind),
                trace,
            ));
        }
    }
    rerun_sink::record_1dof(target, "Table 2", &runs)
}
