//! `touchdown sensitivity`: the reductions over carried mass and leg stiffness.

use crate::error::Error;
use crate::report::{ScenarioReport, SensitivityReport};
use crate::sink;
use crate::study::{self};

use crate::cli::args::{MASSES, STIFFNESSES, SensitivityArgs, check_list};

pub fn run(args: &SensitivityArgs) -> Result<(), Error> {
    let masses = args
        .masses
        .clone()
        .unwrap_or_else(|| study::sensitivity::DEFAULT_MASSES.to_vec());
    let stiffnesses = args
        .stiffnesses
        .clone()
        .unwrap_or_else(|| study::sensitivity::DEFAULT_STIFFNESSES.to_vec());
    check_list(&masses, &MASSES)?;
    check_list(&stiffnesses, &STIFFNESSES)?;
    let (scenario, vehicle, changed) =
        crate::cli::args::one_dof_landing(&args.scenario, &args.vehicle, "sensitivity")?;
    let s = study::sensitivity::sensitivity(&vehicle, &scenario, &masses, &stiffnesses);
    let report = SensitivityReport::new(ScenarioReport::new(&vehicle, &scenario, changed), &s);
    args.output
        .emit(&report, sink::terminal::sensitivity, sink::csv::sensitivity)
}
