//! The `series` ground: rigid, as the study's leg stands on it once its
//! ground spring is folded into the strut (k_eff = k kg / (k + kg)).
//!
//! Rigid here is a spring and damper far stiffer than anything on the leg,
//! solved implicitly with the rest of the step, so that a foot arriving at
//! 3 m/s stops within a microsecond, rests a micrometre deep under a leg's
//! load, and does not spring back: it dissipates the foot's impact, as a
//! rigid inelastic support does. Two things set the numbers. A critically
//! damped support returns the foot upward at up to e^-2 of its impact speed,
//! which adds to the strut's rate (the MR spike on S2 rose 6% at a 0.1 ms
//! step). And a load change dF makes the foot creep at dF / c until the
//! spring holds it: with c = 1e12 N s/m, 0.1 um/s for 100 kN, so that on a
//! vertical strut v_body and v_stroke agree as on the 1-DOF leg's inertial
//! ground. At 1.4e7 the stroke rate dithered by 5 mm/s at the bottom of the
//! stroke. (The step's matrix takes h c = 5e8 against the 50 kg foot: the
//! factor loses about 1e-12.)

use super::NormalLaw;

/// A 100 kN leg load sinks the foot a micrometre.
const RIGID_N_PER_M: f64 = 1e11;
/// Far past critical for any foot (ratio 220,000 for 50 kg).
const RIGID_NS_PER_M: f64 = 1e12;

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RigidGround {
    pub law: NormalLaw,
    pub mu: f64,
    /// The site's stiffness, folded into each strut in series (N/m).
    pub series_n_per_m: f64,
}

impl RigidGround {
    /// The rigid support's law (an end stop is as rigid and inelastic).
    pub const LAW: NormalLaw = NormalLaw {
        stiffness_n_per_m: RIGID_N_PER_M,
        damping_ns_per_m: RIGID_NS_PER_M,
    };

    /// A rigid support with friction `mu` under a site of stiffness
    /// `series_n_per_m`, which the struts take in series.
    pub fn new(mu: f64, series_n_per_m: f64) -> Self {
        RigidGround {
            law: Self::LAW,
            mu,
            series_n_per_m,
        }
    }

    /// A rigid ground stores what its stiff spring holds (J): microjoules.
    pub fn stored_j(&self, d: f64) -> f64 {
        let d = d.max(0.0);
        0.5 * self.law.stiffness_n_per_m * d * d
    }
}
