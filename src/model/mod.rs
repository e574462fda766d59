//! Models: a static description turned into something that steps a state
//! and emits samples.
//!
//! - [`one_dof`]: the study's 1-DOF leg, integrated with RK4: the reference.
//! - [`three_d`]: a rigid booster on N prismatic legs, stepped by Rapier or
//!   by touchdown's reduced coordinates (implicit contact and friction).

pub mod estimate;
pub mod one_dof;
pub mod three_d;

use crate::damper::{DamperKind, ForceLimitOutcome};
use crate::metrics::{LegMetrics, VehicleMetrics};

// Which model lands the vehicle is part of a run's description; it lives
// there, beside the descriptions that name it.
pub use crate::description::ModelKind;

/// The outcome of one landing with one damper law.
#[derive(Debug, Clone, PartialEq)]
pub struct LandingRun {
    pub damper: DamperKind,
    /// The law's smallest and largest coefficient (N s/m).
    pub c_min_ns_per_m: f64,
    pub c_max_ns_per_m: f64,
    /// Per-leg figures, leg 0 first.
    pub legs: Vec<LegMetrics>,
    /// The mass one leg carries (kg): the 1-DOF leg's; in 3D the body's
    /// share.
    pub carried_mass_kg: f64,
    /// Gravity where it landed (m/s^2).
    pub gravity_m_per_s2: f64,
    /// 3D only: the vehicle as a whole.
    pub vehicle: Option<VehicleMetrics>,
    /// Force-limiting law only: its target, and the steps (over all legs)
    /// in which even c_min passed it.
    pub force_limit: Option<ForceLimitOutcome>,
    /// A mechanism gear's every strut, leg by leg (empty for single
    /// struts).
    pub members: Vec<crate::metrics::MemberMetrics>,
}

/// The most a 3D landing's energy books may be off, as a share of the
/// energy that moved ([`EnergyAudit::turnover_j`]), before its
/// figures are not reported as a landing: the tests hold 1%.
pub const ENERGY_BOOKS_BOUND: f64 = 0.01;

impl LandingRun {
    /// What makes this run's figures not a landing, as MuJoCo's
    /// `mj_checkPos/Vel/Acc` warn: a figure that is not a finite number
    /// (the state diverged), or energy books off by more than
    /// [`ENERGY_BOOKS_BOUND`]. Empty for every landing the tests run; the
    /// report says each, and `land` exits 1.
    pub fn problems(&self) -> Vec<String> {
        let mut problems = Vec::new();
        for (i, l) in self.legs.iter().enumerate() {
            let figures = [
                ("peak spring force", Some(l.peak_spring_n)),
                ("peak total force", Some(l.peak_total_n)),
                ("stroke", Some(l.max_stroke_m)),
                ("side load", l.peak_side_load_n),
                ("ground normal force", l.peak_ground_normal_n),
            ];
            for (what, value) in figures {
                if let Some(v) = value.filter(|v| !v.is_finite()) {
                    problems.push(format!("leg {i}: {what} is {v}: the landing diverged"));
                }
            }
        }
        if let Some(v) = &self.vehicle {
            if !v.peak_decel_g.is_finite() {
                problems.push(format!(
                    "peak deceleration is {}: the landing diverged",
                    v.peak_decel_g
                ));
            }
            if let Some(leg) = v.left_terrain_leg {
                problems.push(format!(
                    "leg {leg}'s foot left the terrain's heightfield at t = {} s, and the run \
                     stopped there: widen the grid (more heights, or a larger spacing_m)",
                    v.end_s
                ));
            }
            let books = v.energy.relative_residual();
            if !books.is_finite() || books.abs() > ENERGY_BOOKS_BOUND {
                // Rapier's books can stay open at any step (an impact its
                // solver exchanges impulses through: see the guide's 3D
                // page), so there a smaller step is not the only advice.
                let advice = if v.hull_modelled {
                    "lower --dt, and if the books stay off, land with --engine reduced"
                } else {
                    "lower --dt"
                };
                problems.push(format!(
                    "the energy books are off by {:.3}% of the energy that moved (bound {}%): \
                     the step did not resolve this landing; {advice}",
                    books * 100.0,
                    ENERGY_BOOKS_BOUND * 100.0
                ));
            }
        }
        problems
    }

    fn max_over_legs(&self, f: impl Fn(&LegMetrics) -> f64) -> f64 {
        self.legs.iter().map(f).fold(f64::NEG_INFINITY, f64::max)
    }

    pub fn peak_spring_n(&self) -> f64 {
        self.max_over_legs(|l| l.peak_spring_n)
    }

    pub fn peak_total_n(&self) -> f64 {
        self.max_over_legs(|l| l.peak_total_n)
    }

    pub fn max_stroke_m(&self) -> f64 {
        self.max_over_legs(|l| l.max_stroke_m)
    }

    /// Under the crush law, the most any strut's honeycomb crushed (m).
    pub fn max_crushed_m(&self) -> Option<f64> {
        self.legs
            .iter()
            .filter_map(|l| l.crushed_m)
            .reduce(f64::max)
    }

    /// A 3D body with a nozzle: its exit's least clearance (m).
    pub fn min_nozzle_clearance_m(&self) -> Option<f64> {
        self.vehicle.as_ref().and_then(|v| v.min_nozzle_clearance_m)
    }

    // The landing's figures below are defined once, here, and every
    // command (land, batch, pareto) reports them from here.

    /// When the landing settled (s): in 3D when the body and every strut
    /// came to rest for good; in 1-DOF when the leg did. None: not within
    /// the run.
    pub fn settle_s(&self) -> Option<f64> {
        match &self.vehicle {
            Some(v) => v.settle_s,
            None => self
                .legs
                .iter()
                .map(|l| l.settle_s)
                .try_fold(f64::NEG_INFINITY, |acc, s| s.map(|s| acc.max(s))),
        }
    }

    /// Whether some strut reached its end stop; None when the legs have
    /// no stroke limit (the study's leg).
    pub fn bottomed_out(&self) -> Option<bool> {
        let struts = self.members.iter().any(|m| m.bottomed);
        self.legs
            .iter()
            .map(|l| l.bottomed_out)
            .try_fold(struts, |any, b| b.map(|b| any || b))
    }

    /// A cantilever gear: the most any secondary strut carried, pushing
    /// or pulling (N).
    pub fn peak_secondary_n(&self) -> Option<f64> {
        self.members
            .iter()
            .filter(|m| matches!(m.member, crate::description::linkage::Member::Secondary(_)))
            .map(|m| m.peak_force_n.abs())
            .reduce(f64::max)
    }

    /// Peak upward acceleration of the carried mass (g): in 3D of the
    /// centre of mass; in 1-DOF the strut's peak force on the leg's mass,
    /// less its weight.
    pub fn peak_decel_g(&self) -> f64 {
        match &self.vehicle {
            Some(v) => v.peak_decel_g,
            None => {
                (self.peak_total_n() / self.carried_mass_kg - self.gravity_m_per_s2)
                    / crate::units::GRAVITY
            }
        }
    }

    /// 3D only: whether the body tipped over.
    pub fn tipped_over(&self) -> Option<bool> {
        self.vehicle.as_ref().map(|v| v.tipped_over)
    }
}

/// Either model, ready to land one scenario with any law: what studies that
/// compare laws (the Pareto study) need of a model.
pub trait Lander: Sync {
    /// Land with the `kind` law of `dampers`.
    fn land(&self, dampers: &crate::damper::DamperSettings, kind: DamperKind) -> LandingRun;
    /// The weight one leg carries at rest (N).
    fn leg_weight_n(&self) -> f64;
}

impl Lander for one_dof::OneDofLanding {
    fn land(&self, dampers: &crate::damper::DamperSettings, kind: DamperKind) -> LandingRun {
        self.run(dampers, kind)
    }
    fn leg_weight_n(&self) -> f64 {
        self.model.mass_kg * self.model.gravity
    }
}

impl Lander for three_d::ThreeDModel {
    fn land(&self, dampers: &crate::damper::DamperSettings, kind: DamperKind) -> LandingRun {
        three_d::land(self, dampers, kind).0
    }
    fn leg_weight_n(&self) -> f64 {
        self.body_mass_kg * self.gravity_m_per_s2 / self.legs() as f64
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::description::{GroundModel, Scenario, Vehicle};

    /// A good landing has no problems; the same run with a figure gone to
    /// NaN, or with its energy books 2% off, is not a landing, and says why.
    #[test]
    fn problems_name_a_diverged_figure_and_open_books() {
        let booster = Vehicle::load("booster").unwrap();
        let model =
            three_d::ThreeDModel::new(&booster, &Scenario::nominal(), GroundModel::Contact, 0.6)
                .unwrap();
        let (good, _) = three_d::land(&model, &booster.damper, DamperKind::Mr);
        assert_eq!(good.problems(), Vec::<String>::new());
        let mut diverged = good.clone();
        diverged.legs[2].peak_total_n = f64::NAN;
        let p = diverged.problems();
        assert_eq!(p.len(), 1, "{p:?}");
        assert!(p[0].contains("leg 2") && p[0].contains("NaN"), "{p:?}");
        let mut open = good.clone();
        let energy = &mut open.vehicle.as_mut().unwrap().energy;
        energy.residual_j = 0.02 * energy.turnover_j();
        let p = open.problems();
        assert!(p.len() == 1 && p[0].contains("2.000%"), "{p:?}");
    }
}
