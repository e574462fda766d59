//! `touchdown pareto`: the passive front and every law against it.

use crate::damper::DamperKind;
use crate::error::Error;
use crate::model::ModelKind;
use crate::model::one_dof::OneDofLanding;
use crate::model::three_d::ThreeDModel;
use crate::report::{ParetoReport, ScenarioReport};
use crate::sink;
use crate::study::{self};

use crate::cli::args::{CLI, ParetoArgs, STROKE_LIMIT};
use std::path::PathBuf;

pub fn run(args: &ParetoArgs) -> Result<(), Error> {
    let (scenario, vehicle, changed) =
        crate::cli::args::landing(&args.scenario, &args.vehicle, args.model)?;
    let stroke_limit = match args.stroke_limit {
        Some(s) => STROKE_LIMIT.check(s, &CLI)?,
        None => vehicle.gear.as_ref().map_or(1.5, |g| g.stroke_limit_m()),
    };
    // The model first: a leg it cannot land is refused before any folder
    // is made.
    enum Model {
        OneDof(OneDofLanding),
        ThreeD(Box<ThreeDModel>),
    }
    let model = match args.model {
        ModelKind::OneDof => {
            let landing = OneDofLanding::new(&vehicle, &scenario);
            // The front's stiffest passive damper, and the laws on the
            // leg's spring it lands (the force limits' c is the MR's).
            landing.check_laws(
                &vehicle.damper,
                &[
                    DamperKind::Mr,
                    DamperKind::SkyhookContinuous,
                    DamperKind::PeakMin,
                ],
                &[study::pareto::PASSIVE_RANGE.1],
            )?;
            Model::OneDof(landing)
        }
        ModelKind::ThreeD => Model::ThreeD(Box::new(ThreeDModel::resolved(&vehicle, &scenario)?)),
    };
    let svg_path = args
        .svg
        .clone()
        .unwrap_or_else(|| PathBuf::from("plots").join(format!("pareto-{}.svg", scenario.id)));
    if args.svg.is_none() {
        std::fs::create_dir_all("plots").map_err(|source| Error::Write {
            path: "plots".into(),
            source,
        })?;
    }
    sink::check_writable(&svg_path)?;
    let mut scenario_report = ScenarioReport::new(&vehicle, &scenario, changed);
    let result = match &model {
        Model::OneDof(landing) => study::pareto::pareto(landing, &vehicle.damper, stroke_limit),
        Model::ThreeD(model) => {
            scenario_report = scenario_report.with_three_d(model, &scenario);
            study::pareto::pareto(model.as_ref(), &vehicle.damper, stroke_limit)
        }
    };
    let report = ParetoReport::new(scenario_report, &result);
    let title = format!(
        "{} ({} m/s, {} kN/m ground)",
        scenario.id,
        scenario.velocity_mps,
        scenario.ground_stiffness_n_per_m() / 1e3
    );
    sink::write_atomic(&svg_path, sink::plot::pareto(&title, &report)?.as_bytes())?;
    args.output
        .emit(&report, sink::terminal::pareto, sink::csv::pareto)?;
    eprintln!("plot: {}", svg_path.display());
    Ok(())
}
