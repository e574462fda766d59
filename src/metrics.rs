//! The study's metrics, defined exactly as in MODEL.md, computed online from
//! the samples of a run.

use crate::trace::{LegSample, Observer};
use serde::{Deserialize, Serialize};

/// Settled when the stroke rate is below this (m/s)...
pub const SETTLE_RATE_MPS: f64 = 0.01;
/// ...and the stroke is within this of static equilibrium (m).
pub const SETTLE_STROKE_M: f64 = 0.001;

/// One strut of a mechanism gear's leg, for one run, SI: the primary and
/// each secondary of a cantilever, a tripod's strut.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct MemberMetrics {
    pub leg: usize,
    pub member: crate::description::linkage::Member,
    /// The most its spring and damper pushed (N): positive in compression,
    /// the larger of that and the most they pulled.
    pub peak_force_n: f64,
    /// The most it closed, and the most it stretched (m, both positive).
    pub max_stroke_m: f64,
    pub max_stretch_m: f64,
    /// A honeycomb's crush by the end, in compression and in tension (m).
    pub crushed_m: Option<[f64; 2]>,
    /// The stroke left before it bottoms, in compression (m).
    pub stroke_left_m: f64,
    /// What it absorbed: its damper's work and the honeycomb's (J).
    pub absorbed_j: f64,
    /// On a stop, or crushed through, at any sample.
    pub bottomed: bool,
}

/// One leg's figures for one run, SI.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct LegMetrics {
    /// Peak spring force k max(s) (N).
    pub peak_spring_n: f64,
    /// Peak total reaction force max |k s + c s_dot| over all samples (N).
    pub peak_total_n: f64,
    /// Maximum stroke max(s) (m).
    pub max_stroke_m: f64,
    /// First sample time with |s_dot| < 0.01 m/s and |s - s_static| < 1 mm
    /// (1-DOF); in 3D, the first from which that holds to the end, with the
    /// final stroke as the static one (s).
    pub settle_s: Option<f64>,
    /// First sample with the foot on the ground (s).
    pub touchdown_s: Option<f64>,
    /// 3D only: peak constraint force of the joint across the strut axis (N).
    pub peak_side_load_n: Option<f64>,
    /// 3D only: peak ground normal force on the foot (N).
    pub peak_ground_normal_n: Option<f64>,
    /// Whether the strut reached its end stop ([`reached_end_stop`]); none
    /// when the leg has no stroke limit (the study's 1-DOF leg).
    pub bottomed_out: Option<bool>,
    /// A crushable strut's: the compression crushed by the end (m), and
    /// what of its stages is left for the next landing (m).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub crushed_m: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub crush_left_m: Option<f64>,
}

/// How near its stroke limit a strut must come to have bottomed out: the 3D
/// end stop is a stiff spring, so a strut that reaches it sits a hair short
/// of or past the limit, never exactly on it.
pub const END_STOP_REACH_M: f64 = 1e-3;

/// Whether a strut whose largest stroke was `max_stroke_m` reached the end
/// stop at `stroke_limit_m`: one definition for both models.
pub fn reached_end_stop(max_stroke_m: f64, stroke_limit_m: f64) -> bool {
    max_stroke_m >= stroke_limit_m - END_STOP_REACH_M
}

/// What the 3D model reports for the vehicle as a whole.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct VehicleMetrics {
    /// Peak upward acceleration of the centre of mass (g).
    pub peak_decel_g: f64,
    /// Body axis from vertical at the end of the run (deg).
    pub final_tilt_deg: f64,
    pub max_tilt_deg: f64,
    /// Whether the body tilted past the tip-over angle.
    pub tipped_over: bool,
    /// When it did (s).
    pub tip_over_s: Option<f64>,
    /// First sample from which the body and every strut stay at rest
    /// (speeds under 0.01 m/s, strokes within 1 mm of their final value) (s).
    pub settle_s: Option<f64>,
    /// Horizontal travel of the hip-plane centre from touchdown to the end (m).
    pub slide_m: f64,
    /// Simulated time (s): shorter than asked when the run stopped after a
    /// tip-over, or when a foot left the terrain's heightfield.
    pub end_s: f64,
    /// How the landing ended: upright, tipping, tipped or moving.
    pub outcome: Outcome,
    /// The static stability margin (m): the centre of mass's projection to
    /// the nearest edge of the feet's support polygon, negative outside;
    /// its least over the samples with a foot down, and at the end.
    pub min_stability_margin_m: Option<f64>,
    pub final_stability_margin_m: Option<f64>,
    /// The least height of the body's base above the ground under it over
    /// the landing, and clear of the rocks (m): negative where the base
    /// went into the ground or a rock, which only an engine that models
    /// the hull (`hull_modelled`) stops.
    pub min_base_clearance_m: f64,
    /// With a nozzle under the base: its exit's least clearance over the
    /// landing, like the base's (m), and when it first met the ground or
    /// a rock (s).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub min_nozzle_clearance_m: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub nozzle_contact_s: Option<f64>,
    /// When the body's hull first met the ground (s), and the most the
    /// ground pushed on it (N; kN as a report prints it): None, and left
    /// out of a report, where it did not, or on an engine whose body does
    /// not meet the ground (`hull_modelled`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub hull_contact_s: Option<f64>,
    #[serde(
        rename = "hull_peak_force_kn",
        serialize_with = "newtons_as_kn",
        skip_serializing_if = "Option::is_none"
    )]
    pub hull_peak_force_n: Option<f64>,
    pub hull_modelled: bool,
    /// The leg whose foot left the heightfield's grid, stopping the run.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub left_terrain_leg: Option<usize>,
    pub energy: EnergyAudit,
}

/// A force in N written in kN, as the reports print forces.
fn newtons_as_kn<S: serde::Serializer>(n: &Option<f64>, s: S) -> Result<S::Ok, S::Error> {
    n.map(crate::units::kn).serialize(s)
}

/// Energy bookkeeping of a 3D run (J).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct EnergyAudit {
    /// Kinetic + potential + stored in the strut springs, at t = 0 and at
    /// the end.
    pub initial_j: f64,
    pub final_j: f64,
    /// Dissipated by the strut dampers and friction; and the work done on
    /// the ground and on the struts' end stops (a strut bottoming out, or
    /// a foot snapping to full extension): all of their force's work, so
    /// what they still hold at the end is in it, not in `final_j`.
    pub damper_j: f64,
    /// The work on the ground (its damping, and what it still holds), less
    /// what soil kept for good (`soil_j`).
    pub ground_j: f64,
    /// `soil` ground: what the soil kept of the feet's work, its permanent
    /// set's (k_l d_max^2 (1 - 1/r) / 2 a foot); zero on any other ground.
    #[serde(skip_serializing_if = "is_zero")]
    pub soil_j: f64,
    pub friction_j: f64,
    /// The end stops' work; on a mechanism gear, whose stops are springs
    /// stiff as the step holds, only their damping's (their springs' store
    /// is in `final_j`, as the struts' own).
    pub end_stop_j: f64,
    /// What the books do not explain: solver and integration error.
    pub residual_j: f64,
    /// The body's largest kinetic energy over the landing (J): with the
    /// books' entries, the energy that moved, the residual's scale.
    pub peak_kinetic_j: f64,
}

fn is_zero(v: &f64) -> bool {
    *v == 0.0
}

impl EnergyAudit {
    /// The books with what soil kept for good, `kept_j`, moved out of the
    /// ground's work into its own line.
    pub fn with_soil_kept(mut self, kept_j: f64) -> Self {
        self.soil_j = kept_j;
        self.ground_j -= kept_j;
        self
    }

    /// The energy that moved in the landing: every entry of the books
    /// (each force's work: what the landing took out or stored) and the
    /// body's largest kinetic energy (what falling turned potential energy
    /// into) (J). Unlike the initial energy it does not move with the
    /// datum of the potential energy.
    pub fn turnover_j(&self) -> f64 {
        [
            self.damper_j,
            self.ground_j,
            self.soil_j,
            self.friction_j,
            self.end_stop_j,
        ]
        .iter()
        .map(|w| w.abs())
        .sum::<f64>()
            + self.peak_kinetic_j
    }

    /// Residual as a fraction of the energy that moved
    /// ([`Self::turnover_j`]): raising or lowering the ground changes it
    /// by no more than rounding. Zero where nothing moved.
    pub fn relative_residual(&self) -> f64 {
        match self.turnover_j() {
            0.0 => 0.0,
            scale => self.residual_j / scale,
        }
    }
}

/// Accumulates [`LegMetrics`] from samples.
#[derive(Debug, Clone, Copy)]
pub struct LegMetricsAccumulator {
    stiffness: f64,
    static_stroke: f64,
    max_stroke: f64,
    peak_total: f64,
    settle: Option<f64>,
    stroke_limit: Option<f64>,
}

impl LegMetricsAccumulator {
    /// For a leg of spring `stiffness` (N/m) whose static stroke is
    /// `static_stroke` (m).
    pub fn new(stiffness: f64, static_stroke: f64) -> Self {
        LegMetricsAccumulator {
            stiffness,
            static_stroke,
            max_stroke: f64::NEG_INFINITY,
            peak_total: 0.0,
            settle: None,
            stroke_limit: None,
        }
    }

    /// With the stroke limit the leg bottoms out at.
    pub fn with_stroke_limit(mut self, limit: Option<f64>) -> Self {
        self.stroke_limit = limit;
        self
    }

    pub fn finish(&self) -> LegMetrics {
        LegMetrics {
            peak_spring_n: self.stiffness * self.max_stroke,
            peak_total_n: self.peak_total,
            max_stroke_m: self.max_stroke,
            settle_s: self.settle,
            touchdown_s: Some(0.0),
            peak_side_load_n: None,
            peak_ground_normal_n: None,
            bottomed_out: self
                .stroke_limit
                .map(|l| reached_end_stop(self.max_stroke, l)),
            crushed_m: None,
            crush_left_m: None,
        }
    }
}

impl Observer for LegMetricsAccumulator {
    #[inline]
    fn observe(&mut self, s: &LegSample) {
        self.max_stroke = self.max_stroke.max(s.stroke_m);
        self.peak_total = self.peak_total.max(s.total_n.abs());
        if self.settle.is_none()
            && s.stroke_rate_mps.abs() < SETTLE_RATE_MPS
            && (s.stroke_m - self.static_stroke).abs() < SETTLE_STROKE_M
        {
            self.settle = Some(s.t_s);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample(t: f64, x: f64, v: f64, c: f64) -> LegSample {
        LegSample {
            t_s: t,
            stroke_m: x,
            stroke_rate_mps: v,
            c_ns_per_m: c,
            spring_n: 100.0 * x,
            total_n: 100.0 * x + c * v,
        }
    }

    #[test]
    fn metrics_by_hand() {
        let mut acc = LegMetricsAccumulator::new(100.0, 0.5);
        // total forces: 0+10*2 = 20, 100*1 - 5*3 = 85, 100*0.6 + 0 = 60,
        // 100*0.5005 + 0.005*1 = 50.055 (settled: rate and offset both small)
        for s in [
            sample(0.0, 0.0, 2.0, 10.0),
            sample(0.1, 1.0, -3.0, 5.0),
            sample(0.2, 0.6, 0.0, 1.0),
            sample(0.3, 0.5005, 0.005, 1.0),
            sample(0.4, 0.5, 0.0, 1.0),
        ] {
            acc.observe(&s);
        }
        let m = acc.finish();
        assert_eq!(m.max_stroke_m, 1.0);
        assert_eq!(m.peak_spring_n, 100.0);
        assert_eq!(m.peak_total_n, 85.0);
        // 0.2 s is 0.1 m from static: not settled; 0.3 s is.
        assert_eq!(m.settle_s, Some(0.3));
    }

    #[test]
    fn peak_total_takes_the_magnitude_and_unsettled_is_none() {
        let mut acc = LegMetricsAccumulator::new(100.0, 0.5);
        acc.observe(&sample(0.0, 0.1, -2.0, 50.0)); // 10 - 100 = -90
        acc.observe(&sample(0.1, 0.2, 0.0, 50.0)); // 20
        let m = acc.finish();
        assert_eq!(m.peak_total_n, 90.0);
        assert_eq!(m.settle_s, None);
    }
}

/// How a landing ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Outcome {
    /// Standing: the margin positive, the body's tilt rate and sink rate
    /// decayed (a slow creep of the feet is still upright).
    Upright,
    /// The centre of mass outside the feet and the tilt growing.
    Tipping,
    /// Past the tip-over angle.
    Tipped,
    /// Neither decided at the end (also: no foot down, after a bounce).
    Moving,
}

impl Outcome {
    pub fn name(self) -> &'static str {
        match self {
            Outcome::Upright => "upright",
            Outcome::Tipping => "tipping",
            Outcome::Tipped => "tipped",
            Outcome::Moving => "moving",
        }
    }
}
