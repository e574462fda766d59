//! `touchdown validate`: the integrator's checks against closed forms.

use crate::description::Scenario;
use crate::error::Error;
use crate::report::ValidateReport;
use crate::sink;
use crate::study::{self};

use crate::cli::args::ValidateArgs;

pub fn run(args: &ValidateArgs) -> Result<bool, Error> {
    let vehicle = args.vehicle.resolve("study-leg", &mut Vec::new())?;
    let report = ValidateReport::new(study::validation::validate(&vehicle, &Scenario::nominal()));
    args.output
        .emit(&report, sink::terminal::validate, sink::csv::validate)?;
    Ok(report.pass)
}
