//! `touchdown validate`: the integrator's checks against closed forms.

use crate::description::Scenario;
use crate::error::Error;
use crate::report::ValidateReport;
use crate::sink;
use crate::study::{self};

use crate::cli::args::{
    ThreeDWay, ValidateArgs, no_soil_on_1dof, only_1dof_inputs, only_mr_and_passive,
};

pub fn run(args: &ValidateArgs) -> Result<bool, Error> {
    let mut changed = Vec::new();
    let vehicle = args.vehicle.resolve("study-leg", &mut changed)?;
    // The checks land the 1-DOF leg under MR and passive: other inputs
    // changed nothing.
    no_soil_on_1dof(
        args.vehicle.soil_unloading_ratio,
        ThreeDWay::None("validate"),
    )?;
    only_1dof_inputs(&Scenario::nominal(), &changed, ThreeDWay::None("validate"))?;
    only_mr_and_passive(&changed, "validate", false)?;
    study::validation::check_leg(&vehicle, &Scenario::nominal())?;
    let report = ValidateReport::new(study::validation::validate(&vehicle, &Scenario::nominal()));
    args.output
        .emit(&report, sink::terminal::validate, sink::csv::validate)?;
    Ok(report.pass)
}
