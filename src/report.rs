//! The stable report documents: what `--json` prints, what the terminal
//! tables and CSV files show. SI, or the unit in the key's name; full
//! precision (rounding only happens in terminal tables).

use crate::damper::DamperKind;
use crate::description::scenario::STUDY_DURATION_S;
use crate::description::{Scenario, Vehicle};
use crate::metrics::{LegMetrics, MemberMetrics, VehicleMetrics};
use crate::model::LandingRun;
use crate::model::one_dof::OneDofLanding;
use crate::model::three_d::ThreeDModel;
use crate::study::Comparison;
use crate::study::pareto::{Pareto, Point};
use crate::study::sensitivity::Sensitivity;
use crate::study::sweep::Sweep;
use crate::study::table::TableRow;
use crate::study::validation::Check;
use crate::units::{cm, kn};
use serde::Serialize;

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LegReport {
    pub leg: usize,
    pub peak_spring_kn: f64,
    pub peak_total_kn: f64,
    pub max_stroke_cm: f64,
    pub settle_s: Option<f64>,
    pub touchdown_s: Option<f64>,
    /// 3D only.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub peak_side_load_kn: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub peak_ground_normal_kn: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub bottomed_out: Option<bool>,
    /// A crushable strut's crush by the end, and its stages' stroke left.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub crushed_cm: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub crush_left_cm: Option<f64>,
}

impl LegReport {
    fn new(leg: usize, m: &LegMetrics) -> Self {
        LegReport {
            leg,
            peak_spring_kn: kn(m.peak_spring_n),
            peak_total_kn: kn(m.peak_total_n),
            max_stroke_cm: cm(m.max_stroke_m),
            settle_s: m.settle_s,
            touchdown_s: m.touchdown_s,
            peak_side_load_kn: m.peak_side_load_n.map(kn),
            peak_ground_normal_kn: m.peak_ground_normal_n.map(kn),
            bottomed_out: m.bottomed_out,
            crushed_cm: m.crushed_m.map(cm),
            crush_left_cm: m.crush_left_m.map(cm),
        }
    }
}

/// One strut of a mechanism gear's leg (kN, cm, kJ).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MemberReport {
    pub leg: usize,
    pub strut: &'static str,
    /// Positive pushing (compression), negative pulling.
    pub peak_force_kn: f64,
    pub max_stroke_cm: f64,
    pub max_stretch_cm: f64,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub crushed_cm: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub crushed_in_tension_cm: Option<f64>,
    pub stroke_left_cm: f64,
    pub absorbed_kj: f64,
    pub bottomed_out: bool,
}

impl From<&MemberMetrics> for MemberReport {
    fn from(m: &MemberMetrics) -> Self {
        MemberReport {
            leg: m.leg,
            strut: m.member.name(),
            peak_force_kn: kn(m.peak_force_n),
            max_stroke_cm: cm(m.max_stroke_m),
            max_stretch_cm: cm(m.max_stretch_m),
            crushed_cm: m.crushed_m.map(|[c, _]| cm(c)),
            crushed_in_tension_cm: m.crushed_m.map(|[_, t]| cm(t)),
            stroke_left_cm: cm(m.stroke_left_m),
            absorbed_kj: m.absorbed_j / 1e3,
            bottomed_out: m.bottomed,
        }
    }
}

/// The vehicle's figures of a 3D run, as the metrics hold them (forces
/// in kN), and the energy books' residual as a share.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct VehicleReport {
    #[serde(flatten)]
    pub figures: VehicleMetrics,
    /// The audit's residual over the energy that moved
    /// ([`crate::metrics::EnergyAudit::turnover_j`]) (%).
    pub energy_residual_pct: f64,
}

impl std::ops::Deref for VehicleReport {
    type Target = VehicleMetrics;
    fn deref(&self) -> &VehicleMetrics {
        &self.figures
    }
}

impl From<&VehicleMetrics> for VehicleReport {
    fn from(v: &VehicleMetrics) -> Self {
        VehicleReport {
            figures: *v,
            energy_residual_pct: v.energy.relative_residual() * 100.0,
        }
    }
}

/// One landing with one law; the figures are the maxima over legs.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RunReport {
    pub damper: DamperKind,
    pub c_min_ns_per_m: f64,
    pub c_max_ns_per_m: f64,
    pub peak_spring_kn: f64,
    pub peak_total_kn: f64,
    pub max_disp_cm: f64,
    pub settle_s: Option<f64>,
    pub legs: Vec<LegReport>,
    /// 3D only: maxima over legs, and the vehicle as a whole.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub peak_side_load_kn: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub peak_ground_normal_kn: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub bottomed_out: Option<bool>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub vehicle: Option<VehicleReport>,
    /// A mechanism gear's every strut, leg by leg.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub struts: Vec<MemberReport>,
    /// Force-limiting law only: its target, and the steps in which even
    /// c_min passed it (0: every step could hold it).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub force_target_kn: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub infeasible_steps: Option<usize>,
    /// Peak-minimising law only: the stroke it must stop within (cm).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub stroke_limit_cm: Option<f64>,
    /// Why these figures are not a landing (a non-finite figure, energy
    /// books off): empty for a good run (`LandingRun::problems`).
    pub problems: Vec<String>,
}

impl From<&LandingRun> for RunReport {
    fn from(run: &LandingRun) -> Self {
        RunReport {
            problems: run.problems(),
            damper: run.damper,
            c_min_ns_per_m: run.c_min_ns_per_m,
            c_max_ns_per_m: run.c_max_ns_per_m,
            peak_spring_kn: kn(run.peak_spring_n()),
            peak_total_kn: kn(run.peak_total_n()),
            max_disp_cm: cm(run.max_stroke_m()),
            settle_s: run.settle_s(),
            force_target_kn: run.force_limit.map(|f| kn(f.target_n)),
            infeasible_steps: run.force_limit.map(|f| f.infeasible_steps),
            stroke_limit_cm: run.force_limit.and_then(|f| f.stroke_limit_m).map(cm),
            peak_side_load_kn: run
                .vehicle
                .map(|_| kn(max_of(&run.legs, |l| l.peak_side_load_n))),
            peak_ground_normal_kn: run
                .vehicle
                .map(|_| kn(max_of(&run.legs, |l| l.peak_ground_normal_n))),
            bottomed_out: run.bottomed_out(),
            vehicle: run.vehicle.as_ref().map(VehicleReport::from),
            struts: run.members.iter().map(MemberReport::from).collect(),
            legs: run
                .legs
                .iter()
                .enumerate()
                .map(|(i, m)| LegReport::new(i, m))
                .collect(),
        }
    }
}

fn max_of(legs: &[LegMetrics], f: impl Fn(&LegMetrics) -> Option<f64>) -> f64 {
    legs.iter().filter_map(f).fold(f64::NEG_INFINITY, f64::max)
}

/// Both laws' reductions, when both ran (MR first).
pub fn reductions(runs: &[LandingRun]) -> Option<Reductions> {
    let of = |kind| runs.iter().find(|r| r.damper == kind).cloned();
    Some(Reductions::from(&Comparison {
        mr: of(DamperKind::Mr)?,
        passive: of(DamperKind::Passive)?,
    }))
}

/// The MR law's reductions against passive (%), positive when MR is lower.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Reductions {
    pub spring_reduction_pct: f64,
    pub total_reduction_pct: f64,
    pub disp_reduction_pct: f64,
}

impl From<&Comparison> for Reductions {
    fn from(c: &Comparison) -> Self {
        Reductions {
            spring_reduction_pct: c.spring_reduction_pct(),
            total_reduction_pct: c.total_reduction_pct(),
            disp_reduction_pct: c.disp_reduction_pct(),
        }
    }
}

/// The resolved inputs of a landing.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ScenarioReport {
    pub id: String,
    pub name: String,
    /// Flags that changed the scenario or vehicle after it was loaded.
    pub overrides: Vec<String>,
    pub velocity_mps: f64,
    pub tilt_deg: f64,
    pub vertical_velocity_mps: f64,
    pub ground: &'static str,
    pub ground_stiffness_n_per_m: f64,
    /// Gravity where it lands (m/s^2).
    pub gravity_m_per_s2: f64,
    pub vehicle: String,
    pub mass_kg: f64,
    pub leg_stiffness_n_per_m: f64,
    pub effective_stiffness_n_per_m: f64,
    pub cmax_basis: &'static str,
    /// The MR laws' device model and actuation lag (0 = instantaneous).
    pub mr_device: &'static str,
    pub mr_lag_ms: f64,
    pub dt_s: f64,
    /// How long the landing runs (s); with `until_decided`, at most.
    pub duration_s: f64,
    /// 3D only: the resolved 3D setup.
    #[serde(flatten, skip_serializing_if = "Option::is_none")]
    pub three_d: Option<ThreeDSetupReport>,
}

/// What a 3D landing resolved its inputs to.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ThreeDSetupReport {
    /// The engine that stepped it: `rapier` or `reduced`.
    pub engine: crate::description::EngineKind,
    /// Run until the outcome is upright or tipped (no duration given).
    pub until_decided: bool,
    pub legs: usize,
    /// A gear whose legs are mechanisms: `cantilever` or
    /// `inverted-tripod` (left out for single struts).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub gear: Option<&'static str>,
    /// How the feet meet the struts: `rigid` or `ball`.
    pub footpad: &'static str,
    pub ground_model: &'static str,
    pub mu: f64,
    pub tilt_azimuth_deg: f64,
    pub velocity_frame: &'static str,
    pub drift_mps: f64,
    pub drift_azimuth_deg: f64,
    /// The ground's slope and which way it goes down (deg); left out on
    /// flat ground.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub slope_deg: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub slope_azimuth_deg: Option<f64>,
    /// `soil` ground: unloading over loading stiffness.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub soil_unloading_ratio: Option<f64>,
    /// The heightfield file the feet stand on, if any.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub heightfield: Option<String>,
    /// Rocks on the ground.
    #[serde(skip_serializing_if = "is_zero_count")]
    pub rocks: usize,
    pub body_mass_kg: f64,
    pub foot_mass_kg: f64,
    /// The strut's spring in the model: k, or k_eff on the series ground.
    pub strut_stiffness_n_per_m: f64,
    /// With the viscous device; Bouc-Wen and Bingham take twice as many.
    pub physics_steps_per_sample: usize,
}

fn is_zero_count(n: &usize) -> bool {
    *n == 0
}

impl ThreeDSetupReport {
    pub fn new(model: &ThreeDModel, scenario: &Scenario) -> Self {
        let ground = model.ground.describe();
        ThreeDSetupReport {
            engine: model.engine,
            until_decided: model.until_decided,
            legs: model.legs(),
            gear: model.linkage.as_ref().map(|l| l.kind()),
            footpad: model.footpad.name(),
            ground_model: ground.model.name(),
            mu: ground.mu,
            tilt_azimuth_deg: scenario.tilt_azimuth_deg,
            velocity_frame: scenario.velocity_frame.name(),
            drift_mps: scenario.drift_mps,
            drift_azimuth_deg: scenario.drift_azimuth_deg,
            slope_deg: (scenario.slope_deg != 0.0).then_some(scenario.slope_deg),
            slope_azimuth_deg: (scenario.slope_deg != 0.0).then_some(scenario.slope_azimuth_deg),
            soil_unloading_ratio: ground.soil_unloading_ratio,
            heightfield: scenario.terrain.heightfield.clone(),
            rocks: scenario.terrain.rocks.len(),
            body_mass_kg: model.body_mass_kg,
            foot_mass_kg: model.foot_mass_kg,
            strut_stiffness_n_per_m: model.strut_stiffness_n_per_m,
            physics_steps_per_sample: model.substeps,
        }
    }
}

impl ScenarioReport {
    pub fn new(vehicle: &Vehicle, scenario: &Scenario, overrides: Vec<String>) -> Self {
        let landing = OneDofLanding::new(vehicle, scenario);
        ScenarioReport {
            id: scenario.id.clone(),
            name: scenario.name.clone(),
            overrides,
            velocity_mps: scenario.velocity_mps,
            tilt_deg: scenario.tilt_deg,
            vertical_velocity_mps: scenario.vertical_velocity_mps(),
            ground: scenario.ground_name(),
            ground_stiffness_n_per_m: scenario.ground_stiffness_n_per_m(),
            gravity_m_per_s2: scenario.gravity_m_per_s2(),
            vehicle: vehicle.name.clone(),
            mass_kg: vehicle.leg.mass_kg,
            leg_stiffness_n_per_m: vehicle.leg.stiffness_n_per_m,
            effective_stiffness_n_per_m: landing.sizing.effective_stiffness_n_per_m,
            cmax_basis: vehicle.damper.mr.cmax_basis.name(),
            mr_device: vehicle.damper.device.model.name(),
            mr_lag_ms: vehicle.damper.mr.lag_ms,
            dt_s: scenario.sim.dt_s,
            duration_s: scenario.sim.duration_s.unwrap_or(STUDY_DURATION_S),
            three_d: None,
        }
    }

    /// The report of the 3D landing of `model`: its setup, and the longest
    /// it runs.
    pub fn with_three_d(mut self, model: &ThreeDModel, scenario: &Scenario) -> Self {
        self.duration_s = model.steps as f64 * model.dt_s;
        self.three_d = Some(ThreeDSetupReport::new(model, scenario));
        self
    }
}

/// `touchdown land`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LandReport {
    pub model: crate::description::ModelKind,
    pub scenario: ScenarioReport,
    pub runs: Vec<RunReport>,
    /// When both laws ran; null otherwise (the key is always there).
    pub reductions: Option<Reductions>,
}

/// One row of `touchdown table`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TableScenarioReport {
    pub id: String,
    pub velocity_mps: f64,
    pub tilt_deg: f64,
    pub ground_stiffness_n_per_m: f64,
    pub mr: RunReport,
    pub passive: RunReport,
    #[serde(flatten)]
    pub reductions: Reductions,
    /// Largest difference from the study's printed Table 2 (kN or cm).
    pub study_max_deviation: Option<f64>,
}

/// `touchdown table`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TableReport {
    pub vehicle: String,
    pub cmax_basis: &'static str,
    /// The MR law's device and actuation lag (the study's: viscous, 0).
    pub mr_device: &'static str,
    pub mr_lag_ms: f64,
    pub scenarios: Vec<TableScenarioReport>,
}

impl TableReport {
    pub fn new(vehicle: &Vehicle, rows: &[TableRow]) -> Self {
        TableReport {
            vehicle: vehicle.name.clone(),
            cmax_basis: vehicle.damper.mr.cmax_basis.name(),
            mr_device: vehicle.damper.device.model.name(),
            mr_lag_ms: vehicle.damper.mr.lag_ms,
            scenarios: rows
                .iter()
                .map(|r| TableScenarioReport {
                    id: r.scenario.id.clone(),
                    velocity_mps: r.scenario.velocity_mps,
                    tilt_deg: r.scenario.tilt_deg,
                    ground_stiffness_n_per_m: r.scenario.ground_stiffness_n_per_m(),
                    mr: (&r.comparison.mr).into(),
                    passive: (&r.comparison.passive).into(),
                    reductions: (&r.comparison).into(),
                    study_max_deviation: r.max_deviation_from_study(),
                })
                .collect(),
        }
    }
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SweepPointReport {
    pub c_ns_per_m: f64,
    pub peak_spring_kn: f64,
    pub peak_total_kn: f64,
    pub max_disp_cm: f64,
}

/// `touchdown sweep`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SweepReport {
    pub scenario: ScenarioReport,
    pub points: Vec<SweepPointReport>,
    pub mr: RunReport,
}

impl SweepReport {
    pub fn new(scenario: ScenarioReport, sweep: &Sweep) -> Self {
        SweepReport {
            scenario,
            points: sweep
                .points
                .iter()
                .map(|p| SweepPointReport {
                    c_ns_per_m: p.c_ns_per_m,
                    peak_spring_kn: kn(p.run.peak_spring_n()),
                    peak_total_kn: kn(p.run.peak_total_n()),
                    max_disp_cm: cm(p.run.max_stroke_m()),
                })
                .collect(),
            mr: (&sweep.mr).into(),
        }
    }
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MassPointReport {
    pub mass_kg: f64,
    pub c_max_ns_per_m: f64,
    #[serde(flatten)]
    pub reductions: Reductions,
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StiffnessPointReport {
    pub leg_stiffness_n_per_m: f64,
    pub c_max_ns_per_m: f64,
    #[serde(flatten)]
    pub reductions: Reductions,
}

/// `touchdown sensitivity`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SensitivityReport {
    pub scenario: ScenarioReport,
    pub mass: Vec<MassPointReport>,
    pub stiffness: Vec<StiffnessPointReport>,
}

impl SensitivityReport {
    pub fn new(scenario: ScenarioReport, s: &Sensitivity) -> Self {
        SensitivityReport {
            scenario,
            mass: s
                .mass
                .iter()
                .map(|p| MassPointReport {
                    mass_kg: p.value,
                    c_max_ns_per_m: p.comparison.mr.c_max_ns_per_m,
                    reductions: (&p.comparison).into(),
                })
                .collect(),
            stiffness: s
                .stiffness
                .iter()
                .map(|p| StiffnessPointReport {
                    leg_stiffness_n_per_m: p.value,
                    c_max_ns_per_m: p.comparison.mr.c_max_ns_per_m,
                    reductions: (&p.comparison).into(),
                })
                .collect(),
        }
    }
}

/// `touchdown validate`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ValidateReport {
    pub checks: Vec<Check>,
    pub pass: bool,
}

impl ValidateReport {
    pub fn new(checks: Vec<Check>) -> Self {
        let pass = checks.iter().all(|c| c.pass);
        ValidateReport { checks, pass }
    }
}

/// One point of `touchdown pareto`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ParetoPointReport {
    pub damper: DamperKind,
    /// c (N s/m) for the passive damper, the target (N) for the force limit,
    /// c_max (N s/m) for the skyhook laws.
    pub parameter: f64,
    pub peak_spring_kn: f64,
    pub peak_total_kn: f64,
    pub max_disp_cm: f64,
}

impl From<&Point> for ParetoPointReport {
    fn from(p: &Point) -> Self {
        ParetoPointReport {
            damper: p.kind,
            parameter: p.parameter,
            peak_spring_kn: kn(p.peak_spring_n),
            peak_total_kn: kn(p.peak_total_n),
            max_disp_cm: cm(p.max_stroke_m),
        }
    }
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct VerdictReport {
    pub law: String,
    pub point: ParetoPointReport,
    /// Passive coefficients (N s/m) this law beats on both metrics at once.
    pub beats_passive_c: Vec<f64>,
    /// Passive coefficients that beat this law on both.
    pub beaten_by_passive_c: Vec<f64>,
    pub beats_best_passive: bool,
}

/// `touchdown pareto`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ParetoReport {
    pub scenario: ScenarioReport,
    pub stroke_limit_m: f64,
    pub passive: Vec<ParetoPointReport>,
    pub passive_front: Vec<ParetoPointReport>,
    pub best_passive: ParetoPointReport,
    pub force_limit_front: Vec<ParetoPointReport>,
    pub laws: Vec<VerdictReport>,
    /// Whether some semi-active law beats the best passive damper on both
    /// metrics at once: the study's open question.
    pub semi_active_beats_best_passive: bool,
}

impl ParetoReport {
    pub fn new(scenario: ScenarioReport, p: &Pareto) -> Self {
        let points = |v: &[Point]| v.iter().map(ParetoPointReport::from).collect();
        ParetoReport {
            scenario,
            stroke_limit_m: p.stroke_limit_m,
            passive: points(&p.passive),
            passive_front: points(&p.passive_front),
            best_passive: (&p.best_passive).into(),
            force_limit_front: points(&p.force_limit_front),
            laws: p
                .verdicts
                .iter()
                .map(|v| VerdictReport {
                    law: v.name.clone(),
                    point: (&v.point).into(),
                    beats_passive_c: v.beats.clone(),
                    beaten_by_passive_c: v.beaten_by.clone(),
                    beats_best_passive: v.beats_best_passive,
                })
                .collect(),
            semi_active_beats_best_passive: p.verdicts.iter().any(|v| v.beats_best_passive),
        }
    }
}
