//! `touchdown plot`: the study's figures as SVG files.

use crate::campaign;
use crate::damper::DamperKind;
use crate::error::Error;
use crate::sink;
use crate::sink::plot;

use crate::cli::args::PlotArgs;

pub fn run(args: &PlotArgs) -> Result<(), Error> {
    let (scenario, vehicle, changed) =
        crate::cli::args::one_dof_landing(&args.scenario, &args.vehicle, "plot")?;
    crate::cli::args::only_mr_and_passive(&changed, "plot", false)?;
    let rows = args
        .rows
        .as_ref()
        .map(|p| campaign::shard::read_rows(p))
        .transpose()?;
    sink::check_folder(&args.out, "--out")?;
    let figures = figures(&vehicle, &scenario, rows.as_deref())?;
    // Every figure or none.
    let mut staged = sink::Staged::default();
    staged.folder(&args.out)?;
    for (name, svg) in &figures {
        staged.add(&args.out.join(name), svg.as_bytes())?;
    }
    for path in staged.commit()? {
        println!("{}", path.display());
    }
    Ok(())
}

/// Every figure `touchdown plot` draws, by file name: the study's three
/// (peak spring force over its scenarios, the time histories and the
/// passive sweep of `scenario`), the MR device models' loops, and, given a
/// campaign's rows, its histograms of peak leg loads.
fn figures(
    vehicle: &crate::description::Vehicle,
    scenario: &crate::description::Scenario,
    rows: Option<&[campaign::LandingRow]>,
) -> Result<Vec<(&'static str, String)>, Error> {
    use crate::description::Scenario;
    use crate::model::one_dof::OneDofLanding;
    use crate::study;
    use crate::trace::Trace;
    let title = format!(
        "{} ({} m/s, {} kN/m ground)",
        scenario.id,
        scenario.velocity_mps,
        scenario.ground_stiffness_n_per_m() / 1e3
    );
    // Every landing the figures draw, as `land` and `table` check them.
    let both = [DamperKind::Mr, DamperKind::Passive];
    for s in Scenario::study_scenarios() {
        OneDofLanding::new(vehicle, &s).check_laws(&vehicle.damper, &both, &[])?;
    }
    let landing = OneDofLanding::new(vehicle, scenario);
    landing.check_laws(&vehicle.damper, &both, &study::sweep::STUDY_COEFFICIENTS)?;
    let traces: Vec<(DamperKind, Trace)> = [DamperKind::Mr, DamperKind::Passive]
        .into_iter()
        .map(|k| (k, landing.run_traced(&vehicle.damper, k).1))
        .collect();
    let traced: Vec<(DamperKind, &Trace)> = traces.iter().map(|(k, t)| (*k, t)).collect();
    let sweep = study::sweep::sweep(vehicle, scenario, &study::sweep::STUDY_COEFFICIENTS);
    let mut figures = vec![
        (
            "figure-1-peak-spring-force.svg",
            plot::figure_1(&study::table::table(vehicle, &Scenario::study_scenarios()))?,
        ),
        (
            "figure-2-time-histories.svg",
            plot::figure_2(&title, &traced)?,
        ),
        (
            "figure-3-passive-sweep.svg",
            plot::figure_3(&title, &sweep)?,
        ),
    ];
    let spencer = plot::LoopAxes {
        stroke: ("displacement (cm)", 1e2),
        rate: ("velocity (cm/s)", 1e2),
        force: ("force (kN)", 1e-3),
    };
    figures.push((
        "spencer-1997-loops.svg",
        plot::device_loops(
            "Spencer et al. (1997)'s prototype: 2.5 Hz, 1.5 cm, 0 to 2.25 V",
            &study::loops::spencer_test(),
            &spencer,
        )?,
    ));
    let record = study::measured::dyke_1996();
    figures.push((
        "spencer-1997-vs-measured.svg",
        plot::measured_record(
            "Dyke's measured MR damper (0-50 Hz, 0/2.25 V) against Spencer's published model",
            &record,
            &[
                (
                    "Spencer (1997), published parameters",
                    study::measured::spencer_prediction(&record),
                ),
                (
                    "Bingham fitted to this record",
                    study::measured::bingham_fit(&record),
                ),
            ],
        )?,
    ));
    let amplitude_m = 0.25;
    let leg = plot::LoopAxes {
        stroke: ("stroke (cm)", 1e2),
        rate: ("stroke rate (m/s)", 1.0),
        force: ("damper force (kN)", 1e-3),
    };
    figures.push((
        "leg-device-loops.svg",
        plot::device_loops(
            &format!(
                "The leg's MR device, field on: 25 cm stroke peaking at v_ref = {} m/s",
                vehicle.damper.device.v_ref_mps
            ),
            &study::loops::leg_devices(&vehicle.damper, &landing.sizing, amplitude_m),
            &leg,
        )?,
    ));
    if let Some(rows) = rows {
        figures.push((
            "campaign-peak-leg-loads.svg",
            plot::campaign_histograms(rows)?,
        ));
    }
    Ok(figures)
}
