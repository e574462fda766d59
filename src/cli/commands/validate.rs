//! `touchdown validate`: the integrator's checks against closed forms.

use crate::description::Scenario;
use crate::error::Error;
use crate::report::ValidateReport;
use crate::sink;
use crate::study::{self};

use crate::cli::args::{ThreeDWay, ValidateArgs, only_1dof_inputs, only_mr_and_passive};

pub fn run(args: &ValidateArgs) -> Result<bool, Error> {
    let mut changed = Vec::new();
    let vehicle = args.vehicle.resolve("study-leg", &mut changed)?;
    // The checks land the 1-DOF leg under MR and passive: other inputs
    // changed nothing.
    if args.vehicle.soil_unloading_ratio.is_some() {
        return Err(Error::Usage(
            "--soil-unloading-ratio: validate checks the 1-DOF leg on its spring ground, not on \
             soil; leave it out"
                .into(),
        ));
    }
    only_1dof_inputs(&Scenario::nominal(), &changed, ThreeDWay::None("validate"))?;
    only_mr_and_passive(&changed, "validate", false)?;
    let report = ValidateReport::new(study::validation::validate(&vehicle, &Scenario::nominal()));
    args.output
        .emit(&report, sink::terminal::validate, sink::csv::validate)?;
    Ok(report.pass)
}
