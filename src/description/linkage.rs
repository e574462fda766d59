//! Landing gear as flown: legs that are mechanisms, not one strut.
//!
//! - `cantilever` (the Apollo LM's): a primary shock strut from an upper
//!   fitting on the stage to the footpad, braced by two secondary struts
//!   from lower fittings to a collar on the primary, so each leg is a
//!   closed loop;
//! - `inverted-tripod` (RETALT1's, Falcon-type): a rigid leg on a hinge at
//!   the base and a telescoping strut from the stage to a point on the leg.
//!
//! Points are given in the leg's radial plane as `[radius_m, height_m]`:
//! the distance out from the body axis and the height above the body's
//! base plane (the body origin), leg i at azimuth i x 360/N deg from body
//! +x. Every part is checked at load: a geometry that does not close, a
//! stroke longer than its strut, a pad above its hinge.

use super::vehicle::Footpad;
use crate::damper::crush::CrushSettings;
use crate::error::{InputError, Origin};
use crate::field::{Bound, Field, conflict};
use serde::{Deserialize, Serialize};

/// What a strut of the mechanism is, as reported.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Member {
    /// A cantilever's primary shock strut, upper fitting to pad.
    Primary,
    /// A cantilever's secondary strut, stage to the primary's collar
    /// (0 on the leg's counter-clockwise side, 1 on the other).
    Secondary(u8),
    /// An inverted tripod's telescoping strut, stage to leg.
    Strut,
}

impl Member {
    pub fn name(self) -> &'static str {
        match self {
            Member::Primary => "primary",
            Member::Secondary(0) => "secondary-a",
            Member::Secondary(_) => "secondary-b",
            Member::Strut => "strut",
        }
    }
}

const fn length(key: &'static str) -> Field {
    Field::new(key, "", "m")
        .min(Bound::Open(0.0))
        .max(Bound::Closed(100.0))
}
const fn height(key: &'static str) -> Field {
    Field::new(key, "", "m")
        .min(Bound::Closed(-100.0))
        .max(Bound::Closed(100.0))
}
const fn mass(key: &'static str) -> Field {
    Field::new(key, "", "kg")
        .min(Bound::Closed(0.001))
        .max(Bound::Closed(1e6))
}

pub const LEGS: Field = Field::new("gear.legs", "--legs", "")
    .min(Bound::Closed(3.0))
    .max(Bound::Closed(16.0));

/// `[gear.pad]`: the footpad at the end of the leg.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Pad {
    /// `ball`: a dish on a ball joint (the LM's), lying flat on the ground
    /// and passing no moment; `rigid`: a sphere fixed to the leg.
    pub footpad: Footpad,
    /// The dish's diameter, or the sphere's (m).
    pub diameter_m: f64,
    /// A ball pad's base below its ball joint (m); a rigid sphere's centre
    /// is its radius above the ground.
    #[serde(default)]
    pub ball_height_m: f64,
    pub mass_kg: f64,
}

impl Pad {
    /// How far above the ground the pad's joint (or centre) stands on it,
    /// along the ground's normal (m).
    pub fn standoff_m(&self) -> f64 {
        match self.footpad {
            Footpad::Ball => self.ball_height_m,
            Footpad::Rigid => 0.5 * self.diameter_m,
        }
    }

    fn validate(&self, origin: &Origin) -> Result<(), InputError> {
        length("gear.pad.diameter_m").check(self.diameter_m, origin)?;
        mass("gear.pad.mass_kg").check(self.mass_kg, origin)?;
        if self.footpad == Footpad::Ball {
            length("gear.pad.ball_height_m").check(self.ball_height_m, origin)?;
        }
        Ok(())
    }
}

/// `[gear.secondary]`: what a cantilever's secondary strut pushes with, a
/// crushable absorber or a linear spring, damped by a passive damper of
/// its own (`c_ns_per_m`) or by one of the vehicle's laws (`damper`, sized
/// for the secondary's spring).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SecondaryStrut {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub crush: Option<CrushSettings>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stiffness_n_per_m: Option<f64>,
    #[serde(default)]
    pub c_ns_per_m: f64,
    /// A law of the vehicle's `[damper.*]` for each secondary (`mr`,
    /// `passive`, ...), in place of `c_ns_per_m`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub damper: Option<crate::damper::DamperKind>,
}

/// `[gear]` with `kind = "cantilever"`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Cantilever {
    pub legs: usize,
    /// The primary strut's upper fitting on the stage, `[radius, height]`.
    pub primary_upper: [f64; 2],
    /// The pad's joint with the primary fully extended, `[radius, height]`.
    pub pad_joint: [f64; 2],
    /// The primary's stroke to its stop (m).
    pub primary_stroke_m: f64,
    /// Each secondary's lower fitting on the stage, `[radius, height]`:
    /// the two stand `secondary_spacing_m` apart, one each side of the
    /// leg's plane.
    pub secondary_lower: [f64; 2],
    pub secondary_spacing_m: f64,
    /// The collar the secondaries meet, up the primary from the pad's
    /// joint (fully extended, m).
    pub collar_from_pad_m: f64,
    /// The secondaries' stroke each way before they bottom (m).
    pub secondary_compression_m: f64,
    pub secondary_tension_m: f64,
    /// Masses: the primary's outer cylinder, its inner piston, each
    /// secondary strut (kg).
    pub cylinder_mass_kg: f64,
    pub piston_mass_kg: f64,
    pub secondary_mass_kg: f64,
    pub pad: Pad,
    pub secondary: SecondaryStrut,
}

/// `[gear]` with `kind = "inverted-tripod"`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Tripod {
    pub legs: usize,
    /// The leg's hinge on the stage, `[radius, height]`; its axis
    /// tangential, across the leg's plane.
    pub hinge: [f64; 2],
    /// Hinge to the pad's joint (m).
    pub leg_length_m: f64,
    /// The leg's angle below the hinge plane, deployed (deg).
    pub leg_angle_deg: f64,
    /// The leg's mass, its centre halfway along it (kg).
    pub leg_mass_kg: f64,
    /// The strut's upper end on the stage, `[radius, height]`.
    pub strut_upper: [f64; 2],
    /// Where the strut meets the leg, from the hinge along the leg (m).
    pub strut_on_leg_m: f64,
    /// The strut's stroke to its stop (m).
    pub strut_stroke_m: f64,
    pub pad: Pad,
}

fn point(key: &'static str, p: [f64; 2], origin: &Origin) -> Result<(), InputError> {
    Field::new(key, "", "m")
        .min(Bound::Closed(0.0))
        .max(Bound::Closed(100.0))
        .check(p[0], origin)?;
    height(key).check(p[1], origin).map(|_| ())
}

impl Cantilever {
    /// The primary's length, upper fitting to the pad's joint, extended (m).
    pub fn primary_length_m(&self) -> f64 {
        let [r0, z0] = self.primary_upper;
        let [r1, z1] = self.pad_joint;
        (r1 - r0).hypot(z1 - z0)
    }

    pub fn validate(&self, origin: &Origin) -> Result<(), InputError> {
        LEGS.check(self.legs as f64, origin)?;
        point("gear.primary_upper", self.primary_upper, origin)?;
        point("gear.pad_joint", self.pad_joint, origin)?;
        point("gear.secondary_lower", self.secondary_lower, origin)?;
        length("gear.primary_stroke_m").check(self.primary_stroke_m, origin)?;
        length("gear.secondary_spacing_m").check(self.secondary_spacing_m, origin)?;
        length("gear.collar_from_pad_m").check(self.collar_from_pad_m, origin)?;
        length("gear.secondary_compression_m").check(self.secondary_compression_m, origin)?;
        length("gear.secondary_tension_m").check(self.secondary_tension_m, origin)?;
        mass("gear.cylinder_mass_kg").check(self.cylinder_mass_kg, origin)?;
        mass("gear.piston_mass_kg").check(self.piston_mass_kg, origin)?;
        mass("gear.secondary_mass_kg").check(self.secondary_mass_kg, origin)?;
        self.pad.validate(origin)?;
        if self.pad_joint[1] >= self.primary_upper[1] {
            return Err(conflict(
                origin,
                "gear.pad_joint",
                &format!(
                    "is at height {} m, not below the primary's upper fitting ({} m)",
                    self.pad_joint[1], self.primary_upper[1]
                ),
                "the pad below the upper fitting",
            ));
        }
        let primary = self.primary_length_m();
        if self.collar_from_pad_m >= primary {
            return Err(conflict(
                origin,
                "gear.collar_from_pad_m",
                &format!(
                    "= {} m is past the primary's length ({primary:.3} m)",
                    self.collar_from_pad_m
                ),
                "the collar between the pad and the upper fitting",
            ));
        }
        if self.primary_stroke_m >= self.collar_from_pad_m {
            return Err(conflict(
                origin,
                "gear.primary_stroke_m",
                &format!(
                    "= {} m would drive the pad's piston through the collar ({} m up the primary)",
                    self.primary_stroke_m, self.collar_from_pad_m
                ),
                "primary_stroke_m < collar_from_pad_m",
            ));
        }
        if self.secondary_spacing_m >= 2.0 * self.secondary_lower[0] {
            return Err(conflict(
                origin,
                "gear.secondary_spacing_m",
                &format!(
                    "= {} m is wider than the fittings' circle ({} m across)",
                    self.secondary_spacing_m,
                    2.0 * self.secondary_lower[0]
                ),
                "secondary_spacing_m < 2 x secondary_lower radius",
            ));
        }
        let s = &self.secondary;
        match (&s.crush, s.stiffness_n_per_m) {
            (Some(c), None) => c.validate_as("gear.secondary.crush", origin)?,
            (None, Some(k)) => {
                Field::new("gear.secondary.stiffness_n_per_m", "", "N/m")
                    .min(Bound::Open(0.0))
                    .max(Bound::Closed(1e12))
                    .check(k, origin)?;
            }
            _ => {
                return Err(conflict(
                    origin,
                    "gear.secondary",
                    "needs one of crush or stiffness_n_per_m",
                    "[gear.secondary.crush] (a honeycomb) or stiffness_n_per_m (a spring)",
                ));
            }
        }
        Field::new("gear.secondary.c_ns_per_m", "", "N s/m")
            .min(Bound::Closed(0.0))
            .max(Bound::Closed(1e9))
            .check(s.c_ns_per_m, origin)?;
        legs_apart(self.legs, self.pad_joint[0], self.pad.diameter_m, origin)
    }
}

impl Tripod {
    /// The pad's joint, deployed, `[radius, height]`.
    pub fn pad_joint(&self) -> [f64; 2] {
        let a = self.leg_angle_deg.to_radians();
        let [r, z] = self.hinge;
        [
            r + self.leg_length_m * a.cos(),
            z - self.leg_length_m * a.sin(),
        ]
    }

    /// Where the strut meets the leg, deployed, `[radius, height]`.
    pub fn strut_lower(&self) -> [f64; 2] {
        let a = self.leg_angle_deg.to_radians();
        let [r, z] = self.hinge;
        [
            r + self.strut_on_leg_m * a.cos(),
            z - self.strut_on_leg_m * a.sin(),
        ]
    }

    /// The strut's length, fully extended (m).
    pub fn strut_length_m(&self) -> f64 {
        let [r0, z0] = self.strut_upper;
        let [r1, z1] = self.strut_lower();
        (r1 - r0).hypot(z1 - z0)
    }

    pub fn validate(&self, origin: &Origin) -> Result<(), InputError> {
        LEGS.check(self.legs as f64, origin)?;
        point("gear.hinge", self.hinge, origin)?;
        point("gear.strut_upper", self.strut_upper, origin)?;
        length("gear.leg_length_m").check(self.leg_length_m, origin)?;
        Field::new("gear.leg_angle_deg", "", "deg")
            .min(Bound::Open(0.0))
            .max(Bound::Open(90.0))
            .check(self.leg_angle_deg, origin)
            .map_err(|mut e| {
                e.problem += " (at 0 or above the pad is not below its hinge)";
                e
            })?;
        mass("gear.leg_mass_kg").check(self.leg_mass_kg, origin)?;
        length("gear.strut_on_leg_m").check(self.strut_on_leg_m, origin)?;
        length("gear.strut_stroke_m").check(self.strut_stroke_m, origin)?;
        self.pad.validate(origin)?;
        if self.strut_on_leg_m > self.leg_length_m {
            return Err(conflict(
                origin,
                "gear.strut_on_leg_m",
                &format!(
                    "= {} m is past the leg's end ({} m)",
                    self.strut_on_leg_m, self.leg_length_m
                ),
                "0 < strut_on_leg_m <= leg_length_m",
            ));
        }
        let strut = self.strut_length_m();
        if self.strut_stroke_m >= strut {
            return Err(conflict(
                origin,
                "gear.strut_stroke_m",
                &format!(
                    "= {} m is as long as the strut itself ({strut:.3} m)",
                    self.strut_stroke_m
                ),
                "strut_stroke_m < the strut's length",
            ));
        }
        // The strut must hold the leg about its hinge: not along the leg.
        let a = self.leg_angle_deg.to_radians();
        let along = [a.cos(), -a.sin()];
        let [r0, z0] = self.strut_upper;
        let [r1, z1] = self.strut_lower();
        let across = ((r1 - r0) * along[1] - (z1 - z0) * along[0]).abs() / strut;
        if across < 0.1 {
            return Err(conflict(
                origin,
                "gear.strut_upper",
                &format!(
                    "puts the strut within {:.1} deg of the leg: it cannot hold the leg about its hinge",
                    across.asin().to_degrees()
                ),
                "a strut at an angle to the leg",
            ));
        }
        legs_apart(self.legs, self.pad_joint()[0], self.pad.diameter_m, origin)
    }
}

/// Neighbouring pads must not overlap.
fn legs_apart(legs: usize, radius: f64, diameter: f64, origin: &Origin) -> Result<(), InputError> {
    let gap = 2.0 * radius * (std::f64::consts::PI / legs as f64).sin();
    if gap <= diameter {
        return Err(conflict(
            origin,
            "gear.legs",
            &format!(
                "= {legs} puts neighbouring pads {gap:.3} m apart, closer than a pad ({diameter} m)"
            ),
            "fewer legs or smaller pads",
        ));
    }
    Ok(())
}
