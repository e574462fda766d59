//! The vehicle: what one leg carries and how its strut is sprung and damped
//! (`[leg]`, `[damper.*]`: all the 1-DOF model needs), and for the 3D model
//! the body, the landing gear's geometry and the ground it expects
//! (`[body]`, `[gear]`, `[ground]`).

use super::ground::GroundSpec;
use super::linkage::{Cantilever, Tripod};
use super::{Shipped, parse_toml, resolve};
use crate::damper::{DamperSettings, StrutSizing};
use crate::error::{Error, Origin};
use crate::field::{Bound, Field, conflict};
use serde::{Deserialize, Serialize};

pub const MASS: Field = Field::new("leg.mass_kg", "--mass", "kg")
    .min(Bound::Open(0.0))
    .max(Bound::Closed(1e6));
pub const LEG_STIFFNESS: Field = Field::new("leg.stiffness_n_per_m", "--leg-stiffness", "N/m")
    .min(Bound::Open(0.0))
    .max(Bound::Closed(1e10));

pub const BODY_RADIUS: Field = Field::new("body.radius_m", "", "m")
    .min(Bound::Closed(0.01))
    .max(Bound::Closed(100.0));
pub const BODY_HEIGHT: Field = Field::new("body.height_m", "", "m")
    .min(Bound::Closed(0.01))
    .max(Bound::Closed(1000.0));
pub const NOZZLE_RADIUS: Field = Field::new("body.nozzle.exit_radius_m", "", "m")
    .min(Bound::Open(0.0))
    .max(Bound::Closed(100.0));
pub const NOZZLE_BELOW: Field = Field::new("body.nozzle.exit_below_m", "", "m")
    .min(Bound::Closed(0.0))
    .max(Bound::Closed(100.0));
pub const COM_HEIGHT: Field = Field::new("body.com_height_m", "", "m")
    .min(Bound::Closed(-1000.0))
    .max(Bound::Closed(1000.0));
pub const INERTIA: Field = Field::new("body.inertia_kg_m2", "", "kg m^2")
    .min(Bound::Open(0.0))
    .max(Bound::Closed(1e12));
pub const LEG_COUNT: Field = Field::new("gear.legs", "--legs", "")
    .min(Bound::Closed(3.0))
    .max(Bound::Closed(16.0));
pub const HIP_RADIUS: Field = Field::new("gear.hip_radius_m", "", "m")
    .min(Bound::Closed(0.0))
    .max(Bound::Closed(100.0));
pub const SPLAY: Field = Field::new("gear.splay_deg", "", "deg")
    .min(Bound::Closed(0.0))
    .max(Bound::Open(80.0));
pub const EXTENDED_LENGTH: Field = Field::new("gear.extended_length_m", "", "m")
    .min(Bound::Open(0.0))
    .max(Bound::Closed(100.0));
pub const STROKE_LIMIT: Field = Field::new("gear.stroke_limit_m", "", "m")
    .min(Bound::Open(0.0))
    .max(Bound::Closed(100.0));
pub const FOOT_RADIUS: Field = Field::new("gear.foot_radius_m", "", "m")
    .min(Bound::Closed(0.001))
    .max(Bound::Closed(10.0));
pub const FOOT_MASS: Field = Field::new("gear.foot_mass_kg", "", "kg")
    .min(Bound::Closed(0.001))
    .max(Bound::Closed(1e6));
const SHIPPED: &[Shipped] = &[
    Shipped {
        name: "booster",
        file: "vehicles/booster.toml",
        text: include_str!("../../vehicles/booster.toml"),
    },
    Shipped {
        name: "lm",
        file: "vehicles/lm.toml",
        text: include_str!("../../vehicles/lm.toml"),
    },
    Shipped {
        name: "paper-leg",
        file: "vehicles/paper-leg.toml",
        text: include_str!("../../vehicles/paper-leg.toml"),
    },
    Shipped {
        name: "retalt1",
        file: "vehicles/retalt1.toml",
        text: include_str!("../../vehicles/retalt1.toml"),
    },
    Shipped {
        name: "study-leg",
        file: "vehicles/study-leg.toml",
        text: include_str!("../../vehicles/study-leg.toml"),
    },
];

/// A vehicle file (`vehicles/*.toml`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Vehicle {
    pub name: String,
    #[serde(default)]
    pub description: String,
    pub leg: Leg,
    pub damper: DamperSettings,
    /// The rigid body (3D model only).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub body: Option<Body>,
    /// The landing gear's layout (3D model only).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub gear: Option<GearSpec>,
    /// The ground this vehicle is meant for (3D model only).
    #[serde(default)]
    pub ground: GroundSpec,
}

/// The booster's rigid body: a solid uniform cylinder standing on the hip
/// plane. Its mass is `gear.legs x leg.mass_kg`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Body {
    pub radius_m: f64,
    pub height_m: f64,
    /// Centre of mass above the hip plane, on the axis (m).
    pub com_height_m: f64,
    /// Principal moments of inertia about the centre of mass, `[x, y, z]`
    /// with z the axis (kg m^2); none: a solid uniform cylinder's.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub inertia_kg_m2: Option<[f64; 3]>,
    /// An engine nozzle under the base whose clearance the landing must
    /// keep (Apollo 15's buckled against a crater rim); none: none is
    /// looked at. Reported, not a collider.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub nozzle: Option<Nozzle>,
}

/// `[body.nozzle]`: the nozzle's exit, a disc on the body axis.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Nozzle {
    /// The exit's radius (m).
    pub exit_radius_m: f64,
    /// How far the exit is below the hip plane, along the axis (m).
    pub exit_below_m: f64,
}

/// `[gear]`: the landing gear, of the kind its `kind` names (`strut`
/// when it names none).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(try_from = "toml::Table")]
pub enum GearSpec {
    /// Each leg one strut, its foot on the strut's end.
    Strut(Gear),
    /// The Apollo LM's: a primary braced by two secondaries.
    Cantilever(Cantilever),
    /// A leg on a hinge held by a strut from the stage.
    InvertedTripod(Tripod),
}

/// The gear kinds, by their name in `[gear] kind`.
pub const GEAR_KINDS: &str = "strut, cantilever, inverted-tripod";

impl TryFrom<toml::Table> for GearSpec {
    type Error = String;
    fn try_from(mut table: toml::Table) -> Result<Self, String> {
        let kind = match table.remove("kind") {
            None => "strut".to_string(),
            Some(toml::Value::String(k)) => k,
            Some(v) => {
                return Err(format!(
                    "gear.kind = {v} is not a name: one of {GEAR_KINDS}"
                ));
            }
        };
        let value = toml::Value::Table(table);
        let read = |e: toml::de::Error| format!("in [gear] of kind `{kind}`: {}", e.message());
        match kind.as_str() {
            "strut" => value.try_into().map(GearSpec::Strut).map_err(read),
            "cantilever" => value.try_into().map(GearSpec::Cantilever).map_err(read),
            "inverted-tripod" => value.try_into().map(GearSpec::InvertedTripod).map_err(read),
            other => Err(format!(
                "gear.kind = \"{other}\" is not a gear touchdown knows: one of {GEAR_KINDS}"
            )),
        }
    }
}

/// A strut gear writes itself as before (no `kind`); the others say theirs.
impl Serialize for GearSpec {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        #[derive(Serialize)]
        #[serde(tag = "kind", rename_all = "kebab-case")]
        enum Tagged<'a> {
            Cantilever(&'a Cantilever),
            InvertedTripod(&'a Tripod),
        }
        match self {
            GearSpec::Strut(g) => g.serialize(s),
            GearSpec::Cantilever(c) => Tagged::Cantilever(c).serialize(s),
            GearSpec::InvertedTripod(t) => Tagged::InvertedTripod(t).serialize(s),
        }
    }
}

impl GearSpec {
    /// Its kind's name in `[gear] kind`.
    pub fn kind(&self) -> &'static str {
        match self {
            GearSpec::Strut(_) => "strut",
            GearSpec::Cantilever(_) => "cantilever",
            GearSpec::InvertedTripod(_) => "inverted-tripod",
        }
    }

    pub fn legs(&self) -> usize {
        match self {
            GearSpec::Strut(g) => g.legs,
            GearSpec::Cantilever(c) => c.legs,
            GearSpec::InvertedTripod(t) => t.legs,
        }
    }

    pub fn set_legs(&mut self, legs: usize) {
        match self {
            GearSpec::Strut(g) => g.legs = legs,
            GearSpec::Cantilever(c) => c.legs = legs,
            GearSpec::InvertedTripod(t) => t.legs = legs,
        }
    }

    /// The stroke of the strut a leg's landing is read on: the strut's,
    /// the primary's, the tripod's strut's (m).
    pub fn stroke_limit_m(&self) -> f64 {
        match self {
            GearSpec::Strut(g) => g.stroke_limit_m,
            GearSpec::Cantilever(c) => c.primary_stroke_m,
            GearSpec::InvertedTripod(t) => t.strut_stroke_m,
        }
    }

    /// The single-strut gear, if it is one, to change.
    pub fn as_strut_mut(&mut self) -> Option<&mut Gear> {
        match self {
            GearSpec::Strut(g) => Some(g),
            _ => None,
        }
    }

    /// The single-strut gear, if it is one.
    pub fn as_strut(&self) -> Option<&Gear> {
        match self {
            GearSpec::Strut(g) => Some(g),
            _ => None,
        }
    }

    pub fn validate(&self, origin: &Origin) -> Result<(), Error> {
        match self {
            GearSpec::Strut(g) => g.validate(origin),
            GearSpec::Cantilever(c) => Ok(c.validate(origin)?),
            GearSpec::InvertedTripod(t) => Ok(t.validate(origin)?),
        }
    }
}

/// The landing gear: N legs equally spaced in azimuth, leg 0 on body +x,
/// counter-clockwise seen from above.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Gear {
    pub legs: usize,
    /// Hips on the hip plane at this radius from the axis (m).
    pub hip_radius_m: f64,
    /// Strut axis angle from the body axis, outward in the leg's radial plane (deg).
    pub splay_deg: f64,
    /// Hip to foot centre along the strut, fully extended (m).
    pub extended_length_m: f64,
    /// Stroke at the hard end stop (m).
    pub stroke_limit_m: f64,
    pub foot_radius_m: f64,
    pub foot_mass_kg: f64,
    /// How the foot meets the strut: `rigid` (a sphere fixed to the strut)
    /// or `ball` (a pad on a ball joint).
    #[serde(default)]
    pub footpad: Footpad,
}

/// How a foot meets its strut, as landing gear builds it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "kebab-case")]
pub enum Footpad {
    /// A sphere fixed to the strut: friction acts where it touches the
    /// ground, and its moment about the foot reaches the strut.
    #[default]
    Rigid,
    /// A pad on a ball joint at the strut's end: no moment reaches the
    /// strut; friction acts at the pad's centre.
    Ball,
}

impl Footpad {
    pub fn name(self) -> &'static str {
        match self {
            Footpad::Rigid => "rigid",
            Footpad::Ball => "ball",
        }
    }
}

impl Gear {
    /// Azimuth of leg `i` about the body axis, from body +x (rad).
    pub fn azimuth_rad(&self, i: usize) -> f64 {
        (i as f64) * std::f64::consts::TAU / self.legs as f64
    }

    /// Radius of the circle the foot centres stand on, fully extended (m).
    pub fn foot_circle_radius_m(&self) -> f64 {
        self.hip_radius_m + self.extended_length_m * self.splay_deg.to_radians().sin()
    }

    pub fn validate(&self, origin: &Origin) -> Result<(), Error> {
        LEG_COUNT.check(self.legs as f64, origin)?;
        HIP_RADIUS.check(self.hip_radius_m, origin)?;
        SPLAY.check(self.splay_deg, origin)?;
        EXTENDED_LENGTH.check(self.extended_length_m, origin)?;
        STROKE_LIMIT.check(self.stroke_limit_m, origin)?;
        FOOT_RADIUS.check(self.foot_radius_m, origin)?;
        FOOT_MASS.check(self.foot_mass_kg, origin)?;
        let key = |k: &'static str| match origin {
            Origin::File(_) => k,
            Origin::CommandLine => "--legs",
        };
        if self.stroke_limit_m >= self.extended_length_m {
            return Err(conflict(
                origin,
                "gear.stroke_limit_m",
                &format!(
                    "= {} m reaches the hip (extended length {} m)",
                    self.stroke_limit_m, self.extended_length_m
                ),
                "stroke_limit_m < extended_length_m",
            )
            .into());
        }
        // Neighbouring feet, fully extended, must not overlap.
        let gap =
            2.0 * self.foot_circle_radius_m() * (std::f64::consts::PI / self.legs as f64).sin();
        if gap <= 2.0 * self.foot_radius_m {
            return Err(conflict(
                origin,
                key("gear.legs"),
                &format!(
                    "= {} puts neighbouring feet {:.3} m apart, closer than a foot diameter ({} m): the feet overlap",
                    self.legs,
                    gap,
                    2.0 * self.foot_radius_m
                ),
                "fewer legs, a wider foot circle or smaller feet",
            )
            .into());
        }
        Ok(())
    }
}

impl Body {
    pub fn validate(&self, origin: &Origin) -> Result<(), Error> {
        BODY_RADIUS.check(self.radius_m, origin)?;
        BODY_HEIGHT.check(self.height_m, origin)?;
        COM_HEIGHT.check(self.com_height_m, origin)?;
        for i in self.inertia_kg_m2.iter().flatten() {
            INERTIA.check(*i, origin)?;
        }
        if let Some(n) = &self.nozzle {
            NOZZLE_RADIUS.check(n.exit_radius_m, origin)?;
            NOZZLE_BELOW.check(n.exit_below_m, origin)?;
        }
        Ok(())
    }
}

/// One landing leg as the study models it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Leg {
    /// The share of the vehicle's mass that this leg carries (kg).
    pub mass_kg: f64,
    /// Strut spring stiffness (N/m).
    pub stiffness_n_per_m: f64,
}

impl Vehicle {
    /// What sizes a leg's laws, as the 1-DOF leg feels it in `scenario`:
    /// the leg's mass, its spring and the ground in series with it (the
    /// study's k_eff), held for one scenario step. The 3D model sizes its
    /// laws on the same leg, with its own strut spring and physics step.
    pub fn leg_sizing(&self, scenario: &super::Scenario) -> StrutSizing {
        let k = self.leg.stiffness_n_per_m;
        let k_eff = crate::units::series_stiffness(k, scenario.ground_stiffness_n_per_m());
        StrutSizing {
            mass_kg: self.leg.mass_kg,
            stiffness_n_per_m: k,
            effective_stiffness_n_per_m: k_eff,
            spring_n_per_m: k_eff,
            dt_s: scenario.sim.dt_s,
            gravity_m_per_s2: scenario.gravity_m_per_s2(),
        }
    }

    /// The study's leg, `vehicles/study-leg.toml`.
    pub fn study_leg() -> Vehicle {
        Vehicle::load("study-leg").expect("the shipped study-leg vehicle is valid")
    }

    /// Load a shipped vehicle by name or a vehicle file by path.
    pub fn load(spec: &str) -> Result<Vehicle, Error> {
        let (text, origin) = resolve(spec, SHIPPED, "vehicle")?;
        Vehicle::from_toml(&text, &origin)
    }

    pub fn from_toml(text: &str, origin: &Origin) -> Result<Vehicle, Error> {
        let vehicle: Vehicle = parse_toml(text, origin)?;
        vehicle.validate(origin)?;
        Ok(vehicle)
    }

    pub fn validate(&self, origin: &Origin) -> Result<(), Error> {
        MASS.check(self.leg.mass_kg, origin)?;
        LEG_STIFFNESS.check(self.leg.stiffness_n_per_m, origin)?;
        self.damper.validate(origin)?;
        if let Some(body) = &self.body {
            body.validate(origin)?;
        }
        if let Some(gear) = &self.gear {
            gear.validate(origin)?;
            if let GearSpec::Cantilever(c) = gear {
                self.check_secondary_law(&c.secondary, origin)?;
            }
        }
        self.ground.validate(origin)?;
        if self.body.is_some() != self.gear.is_some() {
            return Err(conflict(
                origin,
                if self.body.is_some() { "gear" } else { "body" },
                "is missing",
                "both [body] and [gear] for a 3D vehicle, or neither for a 1-DOF leg",
            )
            .into());
        }
        Ok(())
    }

    /// A secondary strut's law, if it names one: one the vehicle's
    /// `[damper.*]` offers, not the honeycomb (its own is
    /// `[gear.secondary.crush]`), and not beside a passive damper of its own.
    fn check_secondary_law(
        &self,
        s: &super::linkage::SecondaryStrut,
        origin: &Origin,
    ) -> Result<(), Error> {
        let Some(kind) = s.damper else {
            return Ok(());
        };
        let refuse = |problem: String, allowed: &str| -> Result<(), Error> {
            Err(conflict(origin, "gear.secondary.damper", &problem, allowed).into())
        };
        if kind == crate::damper::DamperKind::Crush {
            return refuse(
                "= \"crush\": a secondary's honeycomb is its own table".into(),
                "[gear.secondary.crush] for its honeycomb; damper names a law on its spring",
            );
        }
        if s.c_ns_per_m > 0.0 {
            return refuse(
                format!("is set beside c_ns_per_m = {}", s.c_ns_per_m),
                "one damper per secondary: its law (damper) or its passive c_ns_per_m",
            );
        }
        match self.damper.offers(kind) {
            Ok(()) => Ok(()),
            Err(e) => refuse(
                format!("= \"{}\": {e}", kind.name()),
                "a law the vehicle's [damper.*] sets",
            ),
        }
    }

    /// The body and gear of a 3D vehicle, or an error that says this one is
    /// a 1-DOF leg.
    pub fn three_d(&self) -> Result<(&Body, &GearSpec), Error> {
        match (&self.body, &self.gear) {
            (Some(b), Some(g)) => Ok((b, g)),
            _ => Err(Error::Usage(format!(
                "vehicle `{}` has no [body] and [gear]: it is a 1-DOF leg; land it with --model 1dof, or use --vehicle booster or paper-leg",
                self.name
            ))),
        }
    }

    pub fn shipped_names() -> impl Iterator<Item = &'static str> {
        SHIPPED.iter().map(|s| s.name)
    }
}
