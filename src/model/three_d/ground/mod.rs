//! The ground under the feet: one type per ground model, each in its own
//! file, behind one small interface the step uses.
//!
//! - [`SpringGround`] (`contact`): each foot on its own spring and damper,
//!   normal force kg d + cg d' (never pulling), with Coulomb friction.
//! - [`RigidGround`] (`series`): a rigid support; the ground's compliance is
//!   in the strut (k_eff), as the study's series spring has it.
//! - [`SoilGround`] (`soil`): elastic-plastic soil, loading at kg and
//!   unloading stiffer, keeping the energy between the two.
//!
//! The step asks the terrain ([`Terrain`]: a [`Plane`], flat or sloped, or
//! a [`HeightMap`], with [`Rock`]s on it) where a foot touches it
//! ([`Touch`]: point, normal, tangent plane, depth) and the ground which
//! normal law holds there ([`NormalLaw`]); it solves the normal force
//! implicitly from that law and friction in the tangent plane. A new shape
//! of ground is a new file beside the plane's; a new law, one beside the
//! contact ground's.

mod contact;
mod heightfield;
mod plane;
mod rock;
mod series;
mod soil;
mod terrain;

pub use contact::SpringGround;
pub use heightfield::HeightMap;
pub use plane::Plane;
pub use rock::Rock;
pub use series::RigidGround;
pub use soil::SoilGround;
pub use terrain::{Base, Terrain};

use crate::description::{GroundModel, GroundSpec};
use parry3d_f64::math::Vector;

/// The point of a disc (`centre`, unit `axis`, `radius`: the body's base)
/// lowest along `down`: on its rim where `down` leaves the disc's plane,
/// its centre where the disc faces straight down.
pub fn disc_lowest(centre: Vector, axis: Vector, radius: f64, down: Vector) -> Vector {
    let across = down - axis * down.dot(axis);
    centre + across.try_normalize().map_or(Vector::ZERO, |d| d * radius)
}

/// Where a spherical foot meets the ground.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Touch {
    /// The foot's point nearest the ground, where the contact acts (m).
    pub point: Vector,
    /// Unit normal of the ground there, out of the ground.
    pub normal: Vector,
    /// Two unit vectors spanning the ground's tangent plane there.
    pub tangents: [Vector; 2],
    /// How far the foot is into the ground (m); negative when clear.
    pub depth: f64,
}

/// The normal force law: F = stiffness d + damping d', never pulling.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NormalLaw {
    pub stiffness_n_per_m: f64,
    pub damping_ns_per_m: f64,
}

impl NormalLaw {
    /// The force at depth `d` going in at `rate` (N), never pulling.
    pub fn force(&self, d: f64, rate: f64) -> f64 {
        if d <= 0.0 {
            0.0
        } else {
            (self.stiffness_n_per_m * d + self.damping_ns_per_m * rate).max(0.0)
        }
    }
}

/// The ground models touchdown knows.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Ground {
    Contact(SpringGround),
    Series(RigidGround),
    Soil(SoilGround),
}

/// What a built ground is, for reports: its model, friction, the site's
/// stiffness and soil's unloading ratio.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GroundDescription {
    pub model: GroundModel,
    pub mu: f64,
    /// The ground's (loading) stiffness; on the series ground, the site's
    /// stiffness in series with the struts (N/m).
    pub stiffness_n_per_m: f64,
    /// `soil`: unloading over loading stiffness.
    pub soil_unloading_ratio: Option<f64>,
}

impl Ground {
    /// The ground `spec` describes under a site of stiffness `kg` (N/m),
    /// damped for feet of `foot_mass_kg`.
    pub fn new(spec: &GroundSpec, kg: f64, foot_mass_kg: f64) -> Ground {
        match *spec {
            GroundSpec::Series(g) => Ground::Series(RigidGround::new(g.mu, kg)),
            GroundSpec::Contact(g) => {
                Ground::Contact(SpringGround::new(kg, g.damping_ratio, foot_mass_kg, g.mu))
            }
            GroundSpec::Soil(g) => Ground::Soil(SoilGround::new(
                kg,
                g.soil_unloading_ratio,
                g.damping_ratio,
                foot_mass_kg,
                g.mu,
            )),
        }
    }

    pub fn describe(&self) -> GroundDescription {
        let (model, stiffness_n_per_m, soil_unloading_ratio) = match self {
            Ground::Series(g) => (GroundModel::Series, g.series_n_per_m, None),
            Ground::Contact(g) => (GroundModel::Contact, g.law.stiffness_n_per_m, None),
            Ground::Soil(g) => (
                GroundModel::Soil,
                g.loading.stiffness_n_per_m,
                Some(g.unloading_n_per_m / g.loading.stiffness_n_per_m),
            ),
        };
        GroundDescription {
            model,
            mu: self.mu(),
            stiffness_n_per_m,
            soil_unloading_ratio,
        }
    }

    /// The strut's spring on this ground (N/m): the leg's `k`, or on the
    /// series ground `k` in series with the site.
    pub fn strut_stiffness_n_per_m(&self, k: f64) -> f64 {
        match self {
            Ground::Series(g) => crate::units::series_stiffness(k, g.series_n_per_m),
            _ => k,
        }
    }

    /// The normal law under a foot at depth `d` that has been `deepest`
    /// deep, and the depth to give it: one law for a spring, a branch of
    /// two for soil.
    #[inline]
    pub fn law_at(&self, d: f64, deepest: f64) -> (NormalLaw, f64) {
        match self {
            Ground::Contact(g) => (g.law, d),
            Ground::Series(g) => (g.law, d),
            Ground::Soil(g) => g.branch(d, deepest),
        }
    }

    /// The stiffest branch of the ground's law that an engine applies as a
    /// force (N/m): the spring's, soil's unloading; none for the rigid
    /// ground, which an engine holds as a constraint.
    pub fn stiffest_n_per_m(&self) -> f64 {
        match self {
            Ground::Contact(g) => g.law.stiffness_n_per_m,
            Ground::Series(_) => 0.0,
            Ground::Soil(g) => g.unloading_n_per_m,
        }
    }

    /// Coulomb's friction coefficient.
    #[inline]
    pub fn mu(&self) -> f64 {
        match self {
            Ground::Contact(g) => g.mu,
            Ground::Series(g) => g.mu,
            Ground::Soil(g) => g.mu,
        }
    }

    /// The energy a foot at depth `d`, that has been `deepest` deep, stores
    /// in the ground (J).
    pub fn stored_j(&self, d: f64, deepest: f64) -> f64 {
        match self {
            Ground::Contact(g) => g.stored_j(d),
            Ground::Series(g) => g.stored_j(d),
            Ground::Soil(g) => g.stored_j(d, deepest),
        }
    }

    /// What the ground kept for good of a foot pressed `deepest` deep (J):
    /// nothing for a spring; for soil, its permanent set's work.
    pub fn kept_j(&self, deepest: f64) -> f64 {
        match self {
            Ground::Soil(g) => g.kept_j(deepest),
            _ => 0.0,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn normal_force_never_pulls() {
        let law = NormalLaw {
            stiffness_n_per_m: 8e5,
            damping_ns_per_m: 1e4,
        };
        assert_eq!(law.force(-0.01, 1.0), 0.0);
        assert_eq!(law.force(0.01, -10.0), 0.0);
        assert!((law.force(0.01, 0.1) - (8e3 + 1e3)).abs() < 1e-9);
    }

    /// One foot on each ground: the contact ground's damping is its ratio
    /// of critical for that foot, 2 zeta sqrt(kg m); at rest under a load W
    /// it sinks W / kg and stores W^2 / (2 kg); the rigid ground sinks a
    /// micrometre under 100 kN.
    #[test]
    fn a_foot_on_each_ground() {
        let (kg, zeta, foot, load) = (8e5, 1.5, 50.0, 2e4);
        let g = Ground::Contact(SpringGround::new(kg, zeta, foot, 0.6));
        let (law, _) = g.law_at(0.0, 0.0);
        assert!((law.damping_ns_per_m - 2.0 * zeta * (kg * foot).sqrt()).abs() < 1e-9);
        let sink = load / kg;
        assert!((law.force(sink, 0.0) - load).abs() < 1e-9);
        assert!((g.stored_j(sink, sink) - load * load / (2.0 * kg)).abs() < 1e-9);
        assert_eq!((g.mu(), g.stored_j(-0.1, 0.0)), (0.6, 0.0));
        let rigid = Ground::Series(RigidGround::new(0.6, 8e5));
        let sink = 1e5 / rigid.law_at(0.0, 0.0).0.stiffness_n_per_m;
        assert!((sink - 1e-6).abs() < 1e-18, "{sink}");
    }

    #[test]
    fn flat_touch_is_the_lowest_point() {
        let t = Plane::FLAT.touch(Vector::new(1.0, 2.0, 0.25), 0.3);
        assert!((t.depth - 0.05).abs() < 1e-15);
        assert!((t.point - Vector::new(1.0, 2.0, -0.05)).length() < 1e-15);
        assert_eq!(t.normal, Vector::Z);
    }

    #[test]
    fn a_built_ground_describes_the_spec_it_was_built_from() {
        let (kg, foot) = (8e5, 50.0);
        for (spec, ratio) in [
            (GroundSpec::default().with_mu(0.3), None),
            (GroundSpec::default().with_model(GroundModel::Series), None),
            (
                GroundSpec::default().with_soil_unloading_ratio(6.0),
                Some(6.0),
            ),
        ] {
            let ground = Ground::new(&spec, kg, foot);
            let d = ground.describe();
            assert_eq!((d.model, d.mu), (spec.model(), spec.mu()));
            assert_eq!(d.stiffness_n_per_m, kg);
            assert_eq!(d.soil_unloading_ratio, ratio);
            // Only the series ground folds the site into the strut.
            let k = 2e6;
            let strut = ground.strut_stiffness_n_per_m(k);
            match spec.model() {
                GroundModel::Series => assert!((strut - k * kg / (k + kg)).abs() < 1e-6),
                _ => assert_eq!(strut, k),
            }
        }
    }
}
