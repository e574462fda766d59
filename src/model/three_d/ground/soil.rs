//! The `soil` ground: soil that keeps energy, as the study's spring ground
//! cannot (its third limitation). Elastic-plastic under each foot:
//!
//! - loading past the deepest the foot has been, d >= d_max: F = k_l d,
//!   the ground's stiffness kg (a plate-load test's first loading);
//! - unloading and reloading below it: F = k_u (d - d_set), k_u = r k_l
//!   stiffer (the test's reload modulus, r = Ev2/Ev1), down to the
//!   permanent set d_set = d_max (1 - 1/r) the foot leaves behind.
//!
//! The two branches meet at d_max, so the force is continuous; each cycle
//! keeps the area between them. A foot loaded to d_max and let go keeps
//! k_l d_max^2 (1 - 1/r) / 2 of the k_l d_max^2 / 2 it put in. Damping
//! (on the loading stiffness's critical value) and friction are the
//! contact ground's. The set travels with the foot: a foot that slides
//! drags its dent along (landing feet mostly stay put).

use super::NormalLaw;

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SoilGround {
    /// Loading stiffness and the damping: the law on virgin ground.
    pub loading: NormalLaw,
    /// Unloading (and reloading) stiffness (N/m).
    pub unloading_n_per_m: f64,
    pub mu: f64,
}

impl SoilGround {
    /// Soil loading at `kg` (N/m), unloading `ratio` times stiffer, damped
    /// at `damping_ratio` of critical on `kg` for a foot of
    /// `foot_mass_kg`, with friction `mu`.
    pub fn new(kg: f64, ratio: f64, damping_ratio: f64, foot_mass_kg: f64, mu: f64) -> Self {
        SoilGround {
            loading: NormalLaw {
                stiffness_n_per_m: kg,
                damping_ns_per_m: damping_ratio * 2.0 * (kg * foot_mass_kg).sqrt(),
            },
            unloading_n_per_m: kg * ratio,
            mu,
        }
    }

    /// The permanent set a foot that has been `deepest` deep leaves (m).
    pub fn set_m(&self, deepest: f64) -> f64 {
        deepest.max(0.0) * (1.0 - self.loading.stiffness_n_per_m / self.unloading_n_per_m)
    }

    /// The linear law that holds at depth `d` for a foot that has been
    /// `deepest` deep, and the depth to give it (measured from the set on
    /// the unloading branch).
    #[inline]
    pub fn branch(&self, d: f64, deepest: f64) -> (NormalLaw, f64) {
        if d >= deepest {
            (self.loading, d)
        } else {
            let unloading = NormalLaw {
                stiffness_n_per_m: self.unloading_n_per_m,
                ..self.loading
            };
            (unloading, d - self.set_m(deepest))
        }
    }

    /// What the soil holds elastically at depth `d` under a foot that has
    /// been `deepest` deep (J): what it would give back.
    pub fn stored_j(&self, d: f64, deepest: f64) -> f64 {
        // On virgin ground the foot is as deep as it has been; let go,
        // either way, the soil follows the unloading branch.
        let x = (d - self.set_m(deepest.max(d))).max(0.0);
        0.5 * self.unloading_n_per_m * x * x
    }

    /// What the soil kept of a foot pressed `deepest` deep (J): the work of
    /// loading less what unloading gives back.
    pub fn kept_j(&self, deepest: f64) -> f64 {
        let d = deepest.max(0.0);
        0.5 * self.loading.stiffness_n_per_m * d * d - self.stored_j(d, d)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The two branches by hand: k_l = 1e6, r = 4, pressed to 2 cm:
    /// 20 kN there on either branch, a set of 1.5 cm, 10 kN at 1.75 cm
    /// on the way out, nothing at the set; it keeps 3/4 of the 200 J put in.
    #[test]
    fn loading_unloading_and_the_set() {
        let soil = SoilGround::new(1e6, 4.0, 0.0, 50.0, 0.6);
        let force = |d: f64, deepest: f64| {
            let (law, x) = soil.branch(d, deepest);
            law.force(x, 0.0)
        };
        assert!((force(0.02, 0.0) - 2e4).abs() < 1e-9);
        assert!((force(0.02 - 1e-12, 0.02) - 2e4).abs() < 1e-3);
        assert!((soil.set_m(0.02) - 0.015).abs() < 1e-15);
        assert!((force(0.0175, 0.02) - 1e4).abs() < 1e-9);
        assert_eq!(force(0.015, 0.02), 0.0);
        assert_eq!(force(0.01, 0.02), 0.0);
        assert!(
            (soil.kept_j(0.02) - 150.0).abs() < 1e-9,
            "{}",
            soil.kept_j(0.02)
        );
        assert!((soil.stored_j(0.02, 0.02) - 50.0).abs() < 1e-9);
        // With r = 1 it is the contact ground's spring: no set, nothing kept.
        let elastic = SoilGround::new(1e6, 1.0, 0.0, 50.0, 0.6);
        assert_eq!((elastic.set_m(0.02), elastic.kept_j(0.02)), (0.0, 0.0));
    }
}
