//! A gear whose legs are mechanisms, resolved to the body frame: each leg's
//! parts, where they join and what each strut pushes with. Rapier steps it
//! ([`super::rapier::linkage`]); the reduced step, whose legs are one
//! stroke each, does not.
//!
//! Body frame: the origin on the axis at the body's base plane, z up the
//! axis, leg i in the plane at azimuth i x 360/N deg from +x.

use super::strut::{StrutForce, StrutSpring};
use crate::damper::crush::Crush;
pub use crate::description::linkage::Member;
use crate::description::linkage::{Cantilever, Pad, Tripod};
use parry3d_f64::math::Vector;

/// One leg's joints, fully extended, in the body frame (m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LinkageLeg {
    Cantilever {
        /// The primary's upper fitting: a ball joint on the stage.
        upper: Vector,
        /// The pad's joint at the piston's end.
        pad: Vector,
        /// Where the secondaries meet the primary's cylinder.
        collar: Vector,
        /// The secondaries' fittings on the stage.
        lower: [Vector; 2],
    },
    Tripod {
        /// The leg's hinge on the stage and its axis (unit, tangential).
        hinge: Vector,
        hinge_axis: Vector,
        pad: Vector,
        /// The strut's ends: on the stage, and on the leg.
        strut_upper: Vector,
        strut_lower: Vector,
    },
}

impl LinkageLeg {
    /// The pad's joint, extended.
    pub fn pad(&self) -> Vector {
        match *self {
            LinkageLeg::Cantilever { pad, .. } | LinkageLeg::Tripod { pad, .. } => pad,
        }
    }

    /// The leg's top on the stage: the primary's upper fitting, the hinge.
    pub fn top(&self) -> Vector {
        match *self {
            LinkageLeg::Cantilever { upper, .. } => upper,
            LinkageLeg::Tripod { hinge, .. } => hinge,
        }
    }

    /// The strut a leg's own frame reports (the primary, or the tripod's
    /// strut): its top end and its axis toward its lower end.
    pub fn reported(&self) -> (Vector, Vector) {
        match *self {
            LinkageLeg::Cantilever { upper, pad, .. } => (upper, (pad - upper).normalize()),
            LinkageLeg::Tripod {
                strut_upper,
                strut_lower,
                ..
            } => (strut_upper, (strut_lower - strut_upper).normalize()),
        }
    }
}

/// A two-force strut's law: its spring (a honeycomb or a linear rate), a
/// passive damper, and its stroke each way before it bottoms.
#[derive(Debug, Clone, PartialEq)]
pub struct StrutLaw {
    pub spring: StrutSpring,
    pub c_ns_per_m: f64,
    /// A law of the vehicle's in place of the passive damper, sized for
    /// this strut (built with the 3D model: [`super::ThreeDModel::new`]).
    pub law: Option<crate::damper::Damper>,
    pub compression_m: f64,
    pub tension_m: f64,
}

/// The gear's static description.
#[derive(Debug, Clone, PartialEq)]
pub struct Linkage {
    pub legs: Vec<LinkageLeg>,
    pub pad: Pad,
    /// Cantilever: the cylinder's mass with half of each secondary's (the
    /// secondaries are two-force members: their mass is split to their
    /// ends); tripod: the leg's (kg).
    pub upper_mass_kg: f64,
    /// Of that: the cylinder's (the tripod's leg's), its centre halfway
    /// along it, and what the secondaries put at the collar (kg).
    pub cylinder_kg: f64,
    pub collar_kg: f64,
    /// The piston's with the pad's, at the pad's joint (kg); tripod: the
    /// pad's.
    pub pad_mass_kg: f64,
    /// What the stage carries of the secondaries (kg): the other halves.
    pub on_stage_kg: f64,
    /// The secondaries' law (cantilever only).
    pub secondary: Option<StrutLaw>,
}

/// The leg's radial and tangential unit vectors at azimuth `az` (rad).
fn frame(az: f64) -> (Vector, Vector) {
    let (s, c) = az.sin_cos();
    (Vector::new(c, s, 0.0), Vector::new(-s, c, 0.0))
}

fn at(radial: Vector, [r, z]: [f64; 2]) -> Vector {
    radial * r + Vector::Z * z
}

impl Linkage {
    pub fn cantilever(g: &Cantilever) -> Self {
        let n = g.legs;
        let legs = (0..n)
            .map(|i| {
                let (radial, tangent) = frame(i as f64 * std::f64::consts::TAU / n as f64);
                let upper = at(radial, g.primary_upper);
                let pad = at(radial, g.pad_joint);
                let collar = pad + (upper - pad).normalize() * g.collar_from_pad_m;
                // Each fitting at its radius, the two spaced across the leg.
                let half = 0.5 * g.secondary_spacing_m;
                let out = (g.secondary_lower[0].powi(2) - half * half).sqrt();
                let lower = [1.0, -1.0].map(|side| {
                    radial * out + tangent * (side * half) + Vector::Z * g.secondary_lower[1]
                });
                LinkageLeg::Cantilever {
                    upper,
                    pad,
                    collar,
                    lower,
                }
            })
            .collect();
        let s = &g.secondary;
        let spring = match (&s.crush, s.stiffness_n_per_m) {
            (Some(c), _) => {
                let c = Crush::new(c);
                StrutSpring::Crush(c, c.initial)
            }
            (None, k) => StrutSpring::Linear(k.expect("a secondary's law is checked at load")),
        };
        Linkage {
            legs,
            pad: g.pad,
            upper_mass_kg: g.cylinder_mass_kg + g.secondary_mass_kg,
            cylinder_kg: g.cylinder_mass_kg,
            collar_kg: g.secondary_mass_kg,
            pad_mass_kg: g.piston_mass_kg + g.pad.mass_kg,
            on_stage_kg: n as f64 * g.secondary_mass_kg,
            secondary: Some(StrutLaw {
                spring,
                c_ns_per_m: s.c_ns_per_m,
                law: None,
                compression_m: g.secondary_compression_m,
                tension_m: g.secondary_tension_m,
            }),
        }
    }

    pub fn tripod(g: &Tripod) -> Self {
        let n = g.legs;
        let legs = (0..n)
            .map(|i| {
                let (radial, tangent) = frame(i as f64 * std::f64::consts::TAU / n as f64);
                LinkageLeg::Tripod {
                    hinge: at(radial, g.hinge),
                    hinge_axis: tangent,
                    pad: at(radial, g.pad_joint()),
                    strut_upper: at(radial, g.strut_upper),
                    strut_lower: at(radial, g.strut_lower()),
                }
            })
            .collect();
        Linkage {
            legs,
            pad: g.pad,
            upper_mass_kg: g.leg_mass_kg,
            cylinder_kg: g.leg_mass_kg,
            collar_kg: 0.0,
            pad_mass_kg: g.pad.mass_kg,
            on_stage_kg: 0.0,
            secondary: None,
        }
    }

    /// The gear's kind, as `[gear] kind` names it.
    pub fn kind(&self) -> &'static str {
        match self.legs.first() {
            Some(LinkageLeg::Tripod { .. }) => "inverted-tripod",
            _ => "cantilever",
        }
    }

    /// The mass of the parts that move on the stage's joints (kg): the
    /// gear's but what the stage carries of it ([`Self::on_stage_kg`]).
    pub fn parts_mass_kg(&self) -> f64 {
        self.legs.len() as f64 * (self.upper_mass_kg + self.pad_mass_kg)
    }
}

/// One strut of the mechanism at one sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MemberFrame {
    pub leg: usize,
    pub member: Member,
    /// Its two ends in the world (m): upper, lower.
    pub ends: [Vector; 2],
    /// Stroke (m): positive in compression, negative stretched.
    pub stroke_m: f64,
    pub force: StrutForce,
    /// A honeycomb's crush so far each way (m): compression, tension.
    pub crushed_m: Option<[f64; 2]>,
    /// What it has absorbed so far: its damper's work and the honeycomb's
    /// (J).
    pub absorbed_j: f64,
    /// On its stop (or out of crushable stroke).
    pub bottomed: bool,
}
