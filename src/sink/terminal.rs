//! Terminal tables: aligned, with a units row, rounded for reading.

use crate::campaign::shard::Shard;
use crate::campaign::summary::CampaignSummary;
use crate::damper::DamperKind;
use crate::description::LoadedCampaign;
use crate::description::ModelKind;
use crate::report::{
    LandReport, LegReport, MemberReport, ParetoReport, RunReport, ScenarioReport,
    SensitivityReport, SweepReport, TableReport, ValidateReport,
};

/// An aligned text table: a header row, a units row (left out when no
/// column has a unit), then data rows. The first column and those marked
/// with [`TextTable::left`] are left-aligned, the others right-aligned.
#[derive(Debug, Clone, Default)]
pub struct TextTable {
    header: Vec<String>,
    units: Vec<String>,
    left: Vec<bool>,
    rows: Vec<Vec<String>>,
}

impl TextTable {
    /// Columns as (name, unit).
    pub fn new(columns: &[(&str, &str)]) -> Self {
        TextTable {
            header: columns.iter().map(|c| c.0.to_string()).collect(),
            units: columns.iter().map(|c| c.1.to_string()).collect(),
            left: (0..columns.len()).map(|i| i == 0).collect(),
            rows: Vec::new(),
        }
    }

    /// Left-align these columns (text rather than numbers).
    pub fn left(mut self, columns: &[usize]) -> Self {
        for &i in columns {
            self.left[i] = true;
        }
        self
    }

    pub fn row(&mut self, cells: Vec<String>) {
        debug_assert_eq!(cells.len(), self.header.len());
        self.rows.push(cells);
    }

    /// Laid out by comfy-table: names over units in one header cell, a
    /// rule of dashes under it, two spaces between columns, no borders,
    /// no line ending in spaces.
    pub fn render(&self) -> String {
        use comfy_table::{Cell, CellAlignment, ContentArrangement, Table};
        // Only the header's rule: its lines and where they cross columns.
        const RULE_ONLY: &str = "     --            ";
        let has_units = self.units.iter().any(|u| !u.is_empty());
        let mut t = Table::new();
        t.load_preset(RULE_ONLY)
            .set_content_arrangement(ContentArrangement::Disabled)
            .set_header(self.header.iter().zip(&self.units).map(|(name, unit)| {
                Cell::new(if has_units {
                    format!("{name}\n{unit}")
                } else {
                    name.clone()
                })
            }));
        for row in &self.rows {
            t.add_row(row);
        }
        // Between two columns: the first's one space of padding, and the
        // blank comfy-table leaves where a vertical line would be.
        let last = self.header.len() - 1;
        for (i, column) in t.column_iter_mut().enumerate() {
            column.set_padding((0, u16::from(i < last)));
            column.set_cell_alignment(if self.left[i] {
                CellAlignment::Left
            } else {
                CellAlignment::Right
            });
        }
        let mut out = String::new();
        for line in t.lines() {
            out.push_str(line.trim_end());
            out.push('\n');
        }
        out
    }
}

fn f1(v: f64) -> String {
    format!("{v:.1}")
}

fn f0(v: f64) -> String {
    format!("{v:.0}")
}

fn settle(s: Option<f64>) -> String {
    s.map_or_else(|| "no".to_string(), |t| format!("{t:.3}"))
}

fn scenario_line(s: &ScenarioReport) -> String {
    let overrides = if s.overrides.is_empty() {
        String::new()
    } else {
        format!(" (changed: {})", s.overrides.join(", "))
    };
    let device = mr_device(s.mr_device, s.mr_lag_ms);
    format!(
        "scenario {}{}{overrides}: v = {} m/s at tilt {} deg (v0 = {:.3} m/s), ground {} {:.0} kN/m{}\n\
         vehicle {}: m = {} kg per leg, k = {:.1} kN/m, k_eff = {:.1} kN/m, c_max basis {}{device}; dt {} ms, {} s\n",
        s.id,
        if s.name.is_empty() {
            String::new()
        } else {
            format!(" ({})", s.name)
        },
        s.velocity_mps,
        s.tilt_deg,
        s.vertical_velocity_mps,
        s.ground,
        s.ground_stiffness_n_per_m / 1e3,
        gravity_note(s.gravity_m_per_s2),
        s.vehicle,
        s.mass_kg,
        s.leg_stiffness_n_per_m / 1e3,
        s.effective_stiffness_n_per_m / 1e3,
        s.cmax_basis,
        s.dt_s * 1e3,
        s.duration_s,
    )
}

/// ", gravity 1.62 m/s^2 (moon)" off Earth; nothing at the study's 9.81.
fn gravity_note(g: f64) -> String {
    if g == crate::units::GRAVITY {
        return String::new();
    }
    let name = crate::description::scenario::NAMED_GRAVITY
        .iter()
        .find(|(_, named)| *named == g)
        .map_or(String::new(), |(n, _)| format!(" ({n})"));
    format!(", gravity {g} m/s^2{name}")
}

/// "; MR device bouc-wen, MR lag 15 ms", or nothing for the study's
/// instantaneous viscous damper.
fn mr_device(device: &str, lag_ms: f64) -> String {
    let mut parts = Vec::new();
    if device != "viscous" {
        parts.push(format!("MR device {device}"));
    }
    if lag_ms > 0.0 {
        parts.push(format!("MR lag {lag_ms} ms"));
    }
    if parts.is_empty() {
        String::new()
    } else {
        format!("; {}", parts.join(", "))
    }
}

fn model_name(model: ModelKind) -> &'static str {
    match model {
        ModelKind::OneDof => "1-DOF",
        ModelKind::ThreeD => "3d",
    }
}

fn run_row(run: &RunReport) -> Vec<String> {
    vec![
        run.damper.to_string(),
        f0(run.c_min_ns_per_m),
        f0(run.c_max_ns_per_m),
        f1(run.peak_spring_kn),
        f1(run.peak_total_kn),
        f1(run.max_disp_cm),
        settle(run.settle_s),
    ]
}

pub fn land(r: &LandReport) -> String {
    if r.model == ModelKind::ThreeD {
        return land_3d(r);
    }
    let mut t = TextTable::new(&[
        ("damper", ""),
        ("c_min", "N s/m"),
        ("c_max", "N s/m"),
        ("peak spring", "kN"),
        ("peak total", "kN"),
        ("max disp", "cm"),
        ("settles", "s"),
    ]);
    for run in &r.runs {
        t.row(run_row(run));
    }
    if let Some(red) = &r.reductions {
        t.row(vec![
            "reduction %".into(),
            String::new(),
            String::new(),
            f1(red.spring_reduction_pct),
            f1(red.total_reduction_pct),
            f1(red.disp_reduction_pct),
            String::new(),
        ]);
    }
    format!(
        "{} landing\n{}\n{}{}",
        model_name(r.model),
        scenario_line(&r.scenario),
        t.render(),
        law_notes(&r.runs)
    )
}

/// What a law could not do, said under the table.
fn law_notes(runs: &[RunReport]) -> String {
    let problems: String = runs
        .iter()
        .flat_map(|run| {
            run.problems
                .iter()
                .map(move |p| format!("NOT A LANDING: {}: {p}\n", run.damper))
        })
        .collect();
    problems + &force_limit_notes(runs)
}

fn force_limit_notes(runs: &[RunReport]) -> String {
    runs.iter()
        .filter_map(|run| {
            let (target, steps) = (run.force_target_kn?, run.infeasible_steps?);
            let peak = run.peak_total_kn;
            let overrun = run
                .stroke_limit_cm
                .filter(|&limit| run.max_disp_cm > limit * (1.0 + 1e-9));
            Some(if let Some(limit) = overrun {
                format!(
                    "{}: the stroke ran to {:.1} cm, past its {limit:.1} cm limit: no force the \
                     device can make stops the leg within it at this speed, and the target \
                     rose to {target:.1} kN chasing it; give the law more stroke \
                     (--stroke-limit) or land slower\n",
                    run.damper, run.max_disp_cm
                )
            } else if steps > 0 {
                format!(
                    "{}: the {target:.1} kN target is infeasible here: even c_min passes it in \
                     {steps} steps (the spring force alone is over it); raise --force-target\n",
                    run.damper
                )
            } else if peak <= target {
                format!(
                    "{}: peak total {peak:.1} kN, at or under the {target:.1} kN target\n",
                    run.damper
                )
            } else {
                format!(
                    "{}: peak total {peak:.1} kN, {:.1}% over the {target:.1} kN target: the law \
                     predicts each step with a 1-DOF leg on a viscous or Bingham device, which \
                     the 3D model (foot, other legs) or a hysteretic MR device departs from\n",
                    run.damper,
                    100.0 * (peak / target - 1.0)
                )
            })
        })
        .collect()
}

fn yes_no(b: Option<bool>) -> String {
    match b {
        Some(true) => "yes".into(),
        Some(false) => "no".into(),
        None => "-".into(),
    }
}

/// A column of per-part figures: name, unit, how to print it.
type Figure<T> = (&'static str, &'static str, fn(&T) -> String);
/// A per-leg column.
type LegFigure = Figure<LegReport>;
/// A vehicle row: name, how to print it for one run.
type VehicleFigure = (&'static str, fn(&RunReport) -> String);

fn short_name(damper: DamperKind) -> &'static str {
    super::style::law(damper).short
}

/// A table of figures with the runs side by side: one column per run for
/// each figure, its name over the first, the run's name and the unit
/// below; `first` heads the rows' own column.
fn side_by_side<T>(first: &str, figures: &[Figure<T>], names: &[&str]) -> TextTable {
    let headers: Vec<(String, String)> = std::iter::once((first.to_string(), String::new()))
        .chain(figures.iter().flat_map(|(name, unit, _)| {
            names.iter().enumerate().map(move |(j, d)| {
                let head = if j == 0 {
                    name.to_string()
                } else {
                    String::new()
                };
                (head, format!("{d} {unit}").trim_end().to_string())
            })
        }))
        .collect();
    let cols: Vec<(&str, &str)> = headers
        .iter()
        .map(|(a, b)| (a.as_str(), b.as_str()))
        .collect();
    TextTable::new(&cols)
}

/// A strut's column.
type StrutFigure = Figure<MemberReport>;

/// A mechanism gear's every strut, leg by leg, with the runs side by side;
/// empty for single struts.
fn struts_3d(r: &LandReport, names: &[&str]) -> String {
    let Some(first) = r.runs.first().filter(|run| !run.struts.is_empty()) else {
        return String::new();
    };
    let mut figures: Vec<StrutFigure> = vec![
        ("peak", "kN", |m| f1(m.peak_force_kn)),
        ("stroke", "cm", |m| f1(m.max_stroke_cm)),
        ("stretch", "cm", |m| f1(m.max_stretch_cm)),
    ];
    if first.struts.iter().any(|m| m.crushed_cm.is_some()) {
        figures.push(("crushed", "cm", |m| m.crushed_cm.map_or("-".into(), f1)));
    }
    if first
        .struts
        .iter()
        .any(|m| m.crushed_in_tension_cm.is_some_and(|t| t > 0.0))
    {
        figures.push(("pulled", "cm", |m| {
            m.crushed_in_tension_cm.map_or("-".into(), f1)
        }));
    }
    figures.extend::<[StrutFigure; 3]>([
        ("left", "cm", |m| f1(m.stroke_left_cm)),
        ("absorbed", "kJ", |m| format!("{:.2}", m.absorbed_kj)),
        ("bottomed", "", |m| yes_no(Some(m.bottomed_out))),
    ]);
    let mut t = side_by_side("leg strut", &figures, names);
    for (j, m) in first.struts.iter().enumerate() {
        let mut row = vec![format!("{} {}", m.leg, m.strut)];
        for (_, _, f) in &figures {
            row.extend(r.runs.iter().map(|run| f(&run.struts[j])));
        }
        t.row(row);
    }
    format!("{}\n", t.render())
}

/// Per-leg figures with the runs side by side (one column per run for each
/// figure), then the vehicle's.
fn land_3d(r: &LandReport) -> String {
    let names: Vec<&str> = r.runs.iter().map(|run| short_name(run.damper)).collect();
    let mut figures: Vec<LegFigure> = vec![
        ("touchdown", "ms", |l| {
            l.touchdown_s.map_or("-".into(), |t| f0(t * 1e3))
        }),
        ("spring", "kN", |l| f1(l.peak_spring_kn)),
        ("total", "kN", |l| f1(l.peak_total_kn)),
        ("side", "kN", |l| l.peak_side_load_kn.map_or("-".into(), f1)),
        ("ground", "kN", |l| {
            l.peak_ground_normal_kn.map_or("-".into(), f1)
        }),
        ("stroke", "cm", |l| f1(l.max_stroke_cm)),
        ("bottomed", "", |l| yes_no(l.bottomed_out)),
    ];
    if r.runs
        .iter()
        .any(|run| run.legs.iter().any(|l| l.crushed_cm.is_some()))
    {
        figures.push(("crushed", "cm", |l| l.crushed_cm.map_or("-".into(), f1)));
        figures.push(("crush left", "cm", |l| {
            l.crush_left_cm.map_or("-".into(), f1)
        }));
    }
    let mut t = side_by_side("leg", &figures, &names);
    let legs = r.runs.first().map_or(0, |run| run.legs.len());
    for i in 0..legs {
        let mut row = vec![i.to_string()];
        for (_, _, f) in &figures {
            row.extend(r.runs.iter().map(|run| f(&run.legs[i])));
        }
        t.row(row);
    }
    let struts = struts_3d(r, &names);
    let mut columns = vec![("vehicle", "")];
    columns.extend(r.runs.iter().map(|run| (run.damper.name(), "")));
    let mut v = TextTable::new(&columns);
    let mut vehicle_rows: Vec<VehicleFigure> = vec![
        ("c_min / c_max (N s/m)", |run| {
            format!("{:.0} / {:.0}", run.c_min_ns_per_m, run.c_max_ns_per_m)
        }),
        ("peak deceleration (g)", |run| {
            run.vehicle
                .as_ref()
                .map_or("-".into(), |v| format!("{:.2}", v.peak_decel_g))
        }),
        ("final tilt (deg)", |run| {
            run.vehicle
                .as_ref()
                .map_or("-".into(), |v| format!("{:.2}", v.final_tilt_deg))
        }),
        ("tipped over", |run| {
            run.vehicle
                .as_ref()
                .map_or("-".into(), |v| match v.tip_over_s {
                    Some(t) => format!("yes, at {t:.2} s"),
                    None => "no".into(),
                })
        }),
        ("settles (s)", |run| settle(run.settle_s)),
        ("horizontal slide (m)", |run| {
            run.vehicle
                .as_ref()
                .map_or("-".into(), |v| format!("{:.3}", v.slide_m))
        }),
        ("bottomed out", |run| yes_no(run.bottomed_out)),
        ("outcome, at the end (s)", |run| {
            run.vehicle.as_ref().map_or("-".into(), |v| {
                format!("{}, {:.2}", v.outcome.name(), v.end_s)
            })
        }),
        ("stability margin, least / end (m)", |run| {
            let m = |x: Option<f64>| x.map_or("-".into(), |x| format!("{x:.2}"));
            run.vehicle.as_ref().map_or("-".into(), |v| {
                format!(
                    "{} / {}",
                    m(v.min_stability_margin_m),
                    m(v.final_stability_margin_m)
                )
            })
        }),
        ("least base clearance (m)", |run| {
            run.vehicle
                .as_ref()
                .map_or("-".into(), |v| format!("{:.3}", v.min_base_clearance_m))
        }),
        ("hull on the ground (s)", |run| {
            run.vehicle
                .as_ref()
                .map_or("-".into(), |v| match v.hull_contact_s {
                    Some(t) => match v.hull_peak_force_n {
                        Some(peak) => format!("{t:.3}, peak {:.1} kN", peak / 1e3),
                        None => format!("{t:.3}"),
                    },
                    None if v.hull_modelled => "no".into(),
                    None if v.min_base_clearance_m < 0.0 => {
                        format!("not modelled; base {:.2} m in", -v.min_base_clearance_m)
                    }
                    None => "not modelled".into(),
                })
        }),
        ("energy audit residual (%)", |run| {
            run.vehicle
                .as_ref()
                .map_or("-".into(), |v| format!("{:.3}", v.energy_residual_pct))
        }),
    ];
    let d = r
        .scenario
        .three_d
        .as_ref()
        .expect("a 3D report has its setup");
    if d.soil_unloading_ratio.is_some() {
        vehicle_rows.push(("kept by the soil (kJ)", |run| {
            run.vehicle
                .as_ref()
                .map_or("-".into(), |v| format!("{:.1}", v.energy.soil_j / 1e3))
        }));
    }
    let nozzle = |run: &RunReport| run.vehicle.as_ref().and_then(|v| v.min_nozzle_clearance_m);
    if r.runs.iter().any(|run| nozzle(run).is_some()) {
        vehicle_rows.push(("least nozzle clearance (m)", |run| {
            run.vehicle
                .as_ref()
                .and_then(|v| v.min_nozzle_clearance_m)
                .map_or("-".into(), |c| format!("{c:.3}"))
        }));
        vehicle_rows.push(("nozzle meets the ground (s)", |run| {
            run.vehicle.as_ref().map_or("-".into(), |v| {
                v.nozzle_contact_s
                    .map_or("no".into(), |t| format!("yes, at {t:.3}"))
            })
        }));
    }
    for (name, f) in vehicle_rows {
        let mut row = vec![name.to_string()];
        row.extend(r.runs.iter().map(f));
        v.row(row);
    }
    let s = &r.scenario;
    format!(
        "3D landing on {}: vehicle {}, {} {}legs ({} {}), {} ground {:.0} kN/m{}, mu {}{}\n\
         scenario {}{}: v = {} m/s ({} frame), tilt {} deg toward azimuth {} deg from leg 0{}; dt {} ms ({} physics step{} per sample), {}\n\n{}\n{}{}",
        d.engine,
        s.vehicle,
        d.legs,
        d.gear.map_or(String::new(), |g| format!("{g} ")),
        d.footpad,
        if d.gear.is_some() { "pads" } else { "feet" },
        d.ground_model,
        s.ground_stiffness_n_per_m / 1e3,
        match d.soil_unloading_ratio {
            Some(r) => format!(" (unloading x{r})"),
            None => String::new(),
        },
        d.mu,
        gravity_note(s.gravity_m_per_s2),
        s.id,
        if s.overrides.is_empty() {
            String::new()
        } else {
            format!(" (changed: {})", s.overrides.join(", "))
        },
        s.velocity_mps,
        d.velocity_frame,
        s.tilt_deg,
        d.tilt_azimuth_deg,
        if d.drift_mps > 0.0 {
            format!(
                ", drift {} m/s toward {} deg",
                d.drift_mps, d.drift_azimuth_deg
            )
        } else {
            String::new()
        } + &match (d.slope_deg, d.slope_azimuth_deg) {
            (Some(slope), Some(azimuth)) => {
                format!(", on a {slope} deg slope down toward {azimuth} deg")
            }
            _ => String::new(),
        } + &terrain_note(d),
        s.dt_s * 1e3,
        d.physics_steps_per_sample,
        if d.physics_steps_per_sample == 1 {
            ""
        } else {
            "s"
        },
        if d.until_decided {
            format!("until upright or tipped (at most {} s)", s.duration_s)
        } else {
            format!("{} s", s.duration_s)
        },
        t.render(),
        struts + &v.render(),
        law_notes(&r.runs)
    )
}

/// ", on the heightfield F with N rocks" as the scenario has them.
fn terrain_note(d: &crate::report::ThreeDSetupReport) -> String {
    let rocks = match d.rocks {
        0 => String::new(),
        1 => "1 rock".into(),
        n => format!("{n} rocks"),
    };
    match (&d.heightfield, rocks.is_empty()) {
        (Some(f), true) => format!(", on the heightfield {f}"),
        (Some(f), false) => format!(", on the heightfield {f} with {rocks}"),
        (None, false) => format!(", with {rocks} on the ground"),
        (None, true) => String::new(),
    }
}

pub fn table(r: &TableReport) -> String {
    let t = super::columns::terminal(&super::columns::TABLE_2, &r.scenarios);
    format!(
        "Table 2, 1-DOF RK4: skyhook MR vs passive (vehicle {}, c_max basis {}{})\n\
         red = reduction by MR; vs study = largest difference from the printed table\n\n{}",
        r.vehicle,
        r.cmax_basis,
        mr_device(r.mr_device, r.mr_lag_ms),
        t.render()
    )
}

pub fn sweep(r: &SweepReport) -> String {
    let mut t = TextTable::new(&[
        ("damper", ""),
        ("c", "N s/m"),
        ("peak spring", "kN"),
        ("peak total", "kN"),
        ("max disp", "cm"),
    ]);
    for p in &r.points {
        t.row(vec![
            "passive".into(),
            f0(p.c_ns_per_m),
            f1(p.peak_spring_kn),
            f1(p.peak_total_kn),
            f1(p.max_disp_cm),
        ]);
    }
    t.row(vec![
        "mr".into(),
        format!("{:.0}/{:.0}", r.mr.c_min_ns_per_m, r.mr.c_max_ns_per_m),
        f1(r.mr.peak_spring_kn),
        f1(r.mr.peak_total_kn),
        f1(r.mr.max_disp_cm),
    ]);
    format!(
        "passive coefficient sweep (1-DOF), with the MR law for comparison\n{}\n{}",
        scenario_line(&r.scenario),
        t.render()
    )
}

pub fn sensitivity(r: &SensitivityReport) -> String {
    let columns = |name| {
        TextTable::new(&[
            (name, ""),
            ("MR c_max", "N s/m"),
            ("spring red", "%"),
            ("total red", "%"),
            ("disp red", "%"),
        ])
    };
    let mut mass = columns("mass (kg)");
    for p in &r.mass {
        mass.row(vec![
            f0(p.mass_kg),
            f0(p.c_max_ns_per_m),
            f1(p.reductions.spring_reduction_pct),
            f1(p.reductions.total_reduction_pct),
            f1(p.reductions.disp_reduction_pct),
        ]);
    }
    let mut stiffness = columns("leg k (kN/m)");
    for p in &r.stiffness {
        stiffness.row(vec![
            f1(p.leg_stiffness_n_per_m / 1e3),
            f0(p.c_max_ns_per_m),
            f1(p.reductions.spring_reduction_pct),
            f1(p.reductions.total_reduction_pct),
            f1(p.reductions.disp_reduction_pct),
        ]);
    }
    format!(
        "sensitivity of the MR reductions vs passive (1-DOF); c_max follows m and k\n{}\n\
         mass varied, leg stiffness fixed:\n{}\nleg stiffness varied, mass fixed:\n{}",
        scenario_line(&r.scenario),
        mass.render(),
        stiffness.render()
    )
}

/// Four significant figures at most, trailing zeros dropped: 1e-11,
/// 1.5e-1, 3.97e-1.
fn short_exp(x: f64) -> String {
    let s = format!("{x:.3e}");
    match s.split_once('e') {
        Some((mantissa, exp)) => {
            let mantissa = mantissa.trim_end_matches('0').trim_end_matches('.');
            format!("{mantissa}e{exp}")
        }
        None => s,
    }
}

pub fn validate(r: &ValidateReport) -> String {
    let mut t = TextTable::new(&[
        ("check", ""),
        ("compares", ""),
        ("error", ""),
        ("bound", ""),
        ("unit", ""),
        ("result", ""),
    ])
    .left(&[1, 4, 5]);
    for c in &r.checks {
        t.row(vec![
            c.name.into(),
            c.what.into(),
            format!("{:.3e}", c.error),
            short_exp(c.bound),
            c.unit.into(),
            if c.pass { "pass" } else { "FAIL" }.into(),
        ]);
    }
    format!(
        "validation: the 1-DOF RK4 integrator and the MR devices, against closed forms and a measured record\n\n{}{}\n",
        t.render(),
        if r.pass {
            "all checks pass"
        } else {
            "SOME CHECKS FAIL"
        }
    )
}

/// What a batch run landed: campaign, model, vehicle, base scenario, the
/// dispersed inputs and the shard.
pub fn campaign_heading(c: &LoadedCampaign, shard: Shard) -> String {
    let k = &c.campaign;
    let dispersed: Vec<String> = k
        .dispersed()
        .iter()
        .map(|(input, dist)| format!("{input} ({dist})"))
        .collect();
    let shard = if shard == Shard::ALL {
        String::new()
    } else {
        let r = shard.samples(k.samples);
        format!(
            "; shard {}/{}: samples {}..{}",
            shard.index, shard.count, r.start, r.end
        )
    };
    format!(
        "campaign {} ({}): {} model, vehicle {}, base scenario {}; {} samples, seed {}{shard}\n\
         dispersed: {}\n",
        k.name,
        c.origin,
        k.model.name(),
        c.vehicle.name,
        c.scenario.id,
        k.samples,
        k.seed,
        if dispersed.is_empty() {
            "nothing (every landing is the base scenario)".to_string()
        } else {
            dispersed.join(", ")
        }
    ) + &unread_by_1dof(c)
}

/// The line naming what a 1-DOF campaign draws and does not land.
fn unread_by_1dof(c: &LoadedCampaign) -> String {
    let unread = c.unread_by_1dof();
    if c.campaign.model != ModelKind::OneDof || unread.is_empty() {
        return String::new();
    }
    let lands = if c.vehicle.three_d().is_ok() {
        "--model 3d lands them"
    } else {
        "a 3D vehicle lands them, with --model 3d"
    };
    format!(
        "not read by the 1-DOF leg: {} (drawn, so that each sample is one draw on both \
         models; {lands})\n",
        unread.join(", ")
    )
}

/// A campaign's summary: the spread of each figure per law, then the
/// probabilities.
pub fn campaign_summary(s: &CampaignSummary) -> String {
    let mut t = TextTable::new(&[
        ("figure", ""),
        ("law", ""),
        ("mean", ""),
        ("p50", ""),
        ("p90", ""),
        ("p99", ""),
        ("max", ""),
    ])
    .left(&[1]);
    // Each figure as the terminal reads it; one a law's landings have not
    // got (the crush, the nozzle) is a row only where some law has it.
    let shown = [
        ("peak_spring_n", "peak spring force (kN)", 1e-3, 1),
        ("peak_total_n", "peak total force (kN)", 1e-3, 1),
        ("max_stroke_m", "max stroke (cm)", 1e2, 1),
        ("peak_decel_g", "peak deceleration (g)", 1.0, 2),
        ("max_crushed_m", "max crush (cm)", 1e2, 1),
        (
            "min_nozzle_clearance_m",
            "least nozzle clearance (m)",
            1.0,
            3,
        ),
        ("peak_secondary_n", "peak secondary force (kN)", 1e-3, 1),
    ];
    for (key, name, scale, digits) in shown {
        if s.dampers.iter().all(|d| d.figure(key).is_none()) {
            continue;
        }
        for (j, d) in s.dampers.iter().enumerate() {
            let v = |x: f64| format!("{:.*}", digits, x * scale);
            let mut row = vec![
                if j == 0 {
                    name.to_string()
                } else {
                    String::new()
                },
                d.damper.name().to_string(),
            ];
            match d.figure(key) {
                Some(spread) => {
                    row.extend([spread.mean, spread.p50, spread.p90, spread.p99, spread.max].map(v))
                }
                None => row.extend(std::iter::repeat_n("-".to_string(), 5)),
            }
            t.row(row);
        }
    }
    let mut columns = vec![("probability (%)", "")];
    columns.extend(s.dampers.iter().map(|d| (d.damper.name(), "")));
    let mut p = TextTable::new(&columns);
    let names = [
        ("bottomed_out", "bottomed out"),
        ("tipped_over", "tipped over"),
        ("upright", "upright at the end"),
        ("settled", "settled in the run"),
        ("nozzle_contact", "nozzle met the ground"),
    ];
    for (key, name) in names {
        let share = |d: &crate::campaign::summary::DamperSummary| {
            d.shares()
                .into_iter()
                .find(|(k, _)| *k == key)
                .and_then(|(_, p)| p)
        };
        // The nozzle's row only for a body that has one.
        if key == "nozzle_contact" && s.dampers.iter().all(|d| share(d).is_none()) {
            continue;
        }
        let mut row = vec![name.to_string()];
        row.extend(
            s.dampers
                .iter()
                .map(|d| share(d).map_or("n/a".into(), |p| format!("{:.2}", 100.0 * p))),
        );
        p.row(row);
    }
    let landings = s.dampers.first().map_or(0, |d| d.landings);
    // The study's comparison, on the campaign's design loads.
    let of = |kind| s.dampers.iter().find(|d| d.damper == kind);
    let versus = match (of(DamperKind::Mr), of(DamperKind::Passive)) {
        (Some(mr), Some(pas)) => {
            let change = |a: f64, b: f64| 100.0 * (a / b - 1.0);
            format!(
                "\nMR against passive at p99: peak spring {:+.1}%, peak total {:+.1}%, stroke {:+.1}%\n",
                change(mr.peak_spring_n.p99, pas.peak_spring_n.p99),
                change(mr.peak_total_n.p99, pas.peak_total_n.p99),
                change(mr.max_stroke_m.p99, pas.max_stroke_m.p99)
            )
        }
        _ => String::new(),
    };
    format!(
        "{} of {} samples, {landings} landings per law\n\n{}\n{}{versus}{}",
        s.landed_samples,
        s.samples,
        t.render(),
        p.render(),
        not_landings(s)
    )
}

/// The samples a law did not land (the step did not resolve them), said
/// under the tables: their figures are not in them.
fn not_landings(s: &CampaignSummary) -> String {
    s.dampers
        .iter()
        .filter(|d| !d.not_landings.is_empty())
        .map(|d| {
            let shown: Vec<String> = d
                .not_landings
                .iter()
                .take(10)
                .map(usize::to_string)
                .collect();
            let more = d.not_landings.len().saturating_sub(shown.len());
            format!(
                "NOT A LANDING: {}: {} of its samples (sample {}{}): the step did not resolve \
                 them (the rows' `problems` say why; lower --dt); {}\n",
                d.damper.name(),
                d.not_landings.len(),
                shown.join(", "),
                if more > 0 {
                    format!(" and {more} more")
                } else {
                    String::new()
                },
                if d.landings > 0 {
                    "left out of the figures above"
                } else {
                    "the figures above are theirs and mean nothing"
                }
            )
        })
        .collect()
}

/// `touchdown pareto`: the passive front, the force limit's front, and each
/// law against the passive sweep.
pub fn pareto(r: &ParetoReport) -> String {
    let point_table = |first: &str, unit: &str, points: &[crate::report::ParetoPointReport]| {
        let mut t = TextTable::new(&[
            (first, unit),
            ("peak spring", "kN"),
            ("peak total", "kN"),
            ("max disp", "cm"),
        ]);
        for p in points {
            t.row(vec![
                format!("{:.0}", p.parameter),
                f1(p.peak_spring_kn),
                f1(p.peak_total_kn),
                f1(p.max_disp_cm),
            ]);
        }
        t.render()
    };
    let mut laws = TextTable::new(&[
        ("law", ""),
        ("peak spring", "kN"),
        ("peak total", "kN"),
        ("max disp", "cm"),
        ("beats passive c", "of the sweep"),
        ("beaten by", "passive c"),
        ("beats best passive", ""),
    ]);
    let n = r.passive.len();
    for v in &r.laws {
        laws.row(vec![
            v.law.clone(),
            f1(v.point.peak_spring_kn),
            f1(v.point.peak_total_kn),
            f1(v.point.max_disp_cm),
            format!("{} of {n}", v.beats_passive_c.len()),
            format!("{} of {n}", v.beaten_by_passive_c.len()),
            if v.beats_best_passive { "yes" } else { "no" }.into(),
        ]);
    }
    let b = &r.best_passive;
    let answer = match r.laws.iter().find(|v| v.beats_best_passive) {
        Some(v) => format!(
            "yes: {} ({:.1} kN spring, {:.1} kN total) beats the best passive damper \
             (c = {:.0}: {:.1} kN, {:.1} kN) on both at once",
            v.law,
            v.point.peak_spring_kn,
            v.point.peak_total_kn,
            b.parameter,
            b.peak_spring_kn,
            b.peak_total_kn
        ),
        None => format!(
            "no: no law beats the best passive damper (c = {:.0}: {:.1} kN spring, {:.1} kN total) on both at once",
            b.parameter, b.peak_spring_kn, b.peak_total_kn
        ),
    };
    format!(
        "Pareto study, {}: peak leg spring vs peak leg total force\n{}\nstroke limit {} m\n\n\
         passive front ({} of {} swept coefficients are non-dominated):\n{}\n\
         force-limit front (targets it holds within the stroke limit):\n{}\n\
         laws against the passive sweep:\n{}\n\
         can a semi-active law beat the best fixed damper on both metrics at once? {answer}\n",
        if r.scenario.three_d.is_some() {
            "3D"
        } else {
            "1-DOF"
        },
        scenario_line(&r.scenario),
        r.stroke_limit_m,
        r.passive_front.len(),
        n,
        point_table("passive c", "N s/m", &r.passive_front),
        point_table("target", "N", &r.force_limit_front),
        laws.render(),
    )
}

/// One cell of an envelope's map: `o` upright, `b` upright but a strut
/// bottomed out, `T` tipped over, `?` not a landing, blank not landed here
/// (another shard's line).
fn envelope_mark(r: Option<&crate::study::envelope::EnvelopeRow>) -> &'static str {
    match r {
        None => " ",
        Some(r) if r.problems.is_some() => "?",
        Some(r) if r.tipped_over => "T",
        Some(r) if r.bottomed_out => "b",
        Some(_) => "o",
    }
}

/// A number on an envelope's axis, as short as it reads.
fn axis_value(v: f64) -> String {
    crate::field::number((v * 1e6).round() / 1e6)
}

/// An envelope: each law's map (y up, x across), the edge of the upright
/// region line by line, and how much of the grid each law kept upright.
pub fn envelope(r: &crate::study::envelope::EnvelopeReport) -> String {
    use crate::description::envelope::Along;
    let mut out = format!(
        "envelope {}: vehicle {}, base scenario {}; {} x {} grid, {} laws, {} bisection landings\n\
         x: {}, y: {}; o upright, b upright but bottomed out, T tipped over, ? not a landing\n",
        r.envelope,
        r.vehicle,
        r.scenario,
        r.x.steps,
        r.y.steps,
        r.dampers.len(),
        r.probes,
        r.x.input.title(),
        r.y.input.title(),
    );
    let xs: Vec<String> = r.x.values().into_iter().map(axis_value).collect();
    let width = xs.iter().map(String::len).max().unwrap_or(1).max(1);
    let ys: Vec<String> = r.y.values().into_iter().map(axis_value).collect();
    let margin = ys.iter().map(String::len).max().unwrap_or(1);
    for &kind in &r.dampers {
        out += &format!("\n{}\n", super::style::law(kind).legend);
        for j in (0..r.y.steps).rev() {
            out += &format!("{:>margin$} |", ys[j]);
            for i in 0..r.x.steps {
                out += &format!(" {:>width$}", envelope_mark(r.cell(kind, i, j)));
            }
            out += "\n";
        }
        out += &format!("{:>margin$} +{}\n", "", "-".repeat((width + 1) * r.x.steps));
        out += &format!("{:>margin$}  ", "");
        for x in &xs {
            out += &format!(" {x:>width$}");
        }
        out += "\n";
    }
    let (along, across) = match r.along {
        Along::X => (&r.x, &r.y),
        Along::Y => (&r.y, &r.x),
    };
    out += &format!(
        "\nedge of the upright region along {} (to 1/{} of a cell):\n",
        along.input.key(),
        1u64 << r.iterations.min(63)
    );
    let mut t = TextTable::new(&[
        (across.input.key(), ""),
        ("law", ""),
        ("edge", ""),
        ("upright", ""),
    ]);
    for p in &r.edge {
        t.row(vec![
            axis_value(p.across),
            p.damper.name().to_string(),
            format!("{:.4}", p.at),
            if p.upright_below { "below" } else { "above" }.to_string(),
        ]);
    }
    out += &if r.edge.is_empty() {
        "  none: every line is upright, or tipped, all along\n".to_string()
    } else {
        t.render()
    };
    if r.unresolved_brackets > 0 {
        out += &format!(
            "  and {} place(s) where an upright landing neighbours one the step could not \
             resolve (`?` in the map; the JSON's cells say why): no edge is drawn there\n",
            r.unresolved_brackets
        );
    }
    out += "\nupright cells:";
    for u in &r.upright {
        out += &format!(" {} {}/{}", u.damper.name(), u.upright, u.cells);
    }
    out + "\n"
}
