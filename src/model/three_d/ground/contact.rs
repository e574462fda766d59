//! The `contact` ground: each foot on its own spring kg and damper cg, as a
//! compliant pad or soil acts on a footpad; the strut keeps its own k.

use super::NormalLaw;

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpringGround {
    pub law: NormalLaw,
    pub mu: f64,
}

impl SpringGround {
    /// A ground of stiffness `kg` (N/m) damped at `damping_ratio` of
    /// critical for a foot of `foot_mass_kg`, with friction `mu`.
    pub fn new(kg: f64, damping_ratio: f64, foot_mass_kg: f64, mu: f64) -> Self {
        SpringGround {
            law: NormalLaw {
                stiffness_n_per_m: kg,
                damping_ns_per_m: damping_ratio * 2.0 * (kg * foot_mass_kg).sqrt(),
            },
            mu,
        }
    }

    /// What the ground's spring stores at depth `d` (J).
    pub fn stored_j(&self, d: f64) -> f64 {
        let d = d.max(0.0);
        0.5 * self.law.stiffness_n_per_m * d * d
    }
}
