//! `touchdown sensitivity`: the reductions over carried mass and leg stiffness.

use crate::damper::DamperKind;
use crate::error::Error;
use crate::model::one_dof::OneDofLanding;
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
    crate::cli::args::only_mr_and_passive(&changed, "sensitivity", false)?;
    // Every leg of the study, as `land` checks one.
    let legs = masses
        .iter()
        .map(|&m| (m, vehicle.leg.stiffness_n_per_m))
        .chain(stiffnesses.iter().map(|&k| (vehicle.leg.mass_kg, k)));
    for (mass_kg, stiffness_n_per_m) in legs {
        let mut v = vehicle.clone();
        (v.leg.mass_kg, v.leg.stiffness_n_per_m) = (mass_kg, stiffness_n_per_m);
        OneDofLanding::new(&v, &scenario).check_laws(
            &v.damper,
            &[DamperKind::Mr, DamperKind::Passive],
            &[],
        )?;
    }
    let s = study::sensitivity::sensitivity(&vehicle, &scenario, &masses, &stiffnesses);
    let report = SensitivityReport::new(ScenarioReport::new(&vehicle, &scenario, changed), &s);
    args.output
        .emit(&report, sink::terminal::sensitivity, sink::csv::sensitivity)
}
