//! The vehicle: what one leg carries and how its strut is sprung and damped.

use super::field::{Bound, Field};
use super::{Shipped, parse_toml, resolve};
use crate::damper::DamperSettings;
use crate::error::{Error, Origin};
use serde::{Deserialize, Serialize};

pub const MASS: Field = Field::new("leg.mass_kg", "--mass", "kg").min(Bound::Open(0.0));
pub const LEG_STIFFNESS: Field =
    Field::new("leg.stiffness_n_per_m", "--leg-stiffness", "N/m").min(Bound::Open(0.0));

const SHIPPED: &[Shipped] = &[Shipped {
    name: "study-leg",
    file: "vehicles/study-leg.toml",
    text: include_str!("../../vehicles/study-leg.toml"),
}];

/// A vehicle file (`vehicles/*.toml`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Vehicle {
    pub name: String,
    #[serde(default)]
    pub description: String,
    pub leg: Leg,
    pub damper: DamperSettings,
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
        Ok(())
    }

    pub fn shipped_names() -> impl Iterator<Item = &'static str> {
        SHIPPED.iter().map(|s| s.name)
    }
}
