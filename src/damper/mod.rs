//! Damper laws: what damping coefficient a strut gets for the next step.
//!
//! One small trait, one file per law, shared by every model. A model asks
//! its law for a coefficient at the start of each step, from the strut's
//! state at that moment, and holds it through the step (the study's rule).
//! A new law is one new file here plus its entry in [`DamperKind`],
//! [`DamperSettings`] and [`Damper`].

mod passive;
mod skyhook;

pub use passive::{Passive, PassiveSettings};
pub use skyhook::{CmaxBasis, SkyhookMr, SkyhookSettings};

use crate::error::{InputError, Origin};
use serde::{Deserialize, Serialize};

/// What a law sees of its strut at the start of a step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StrutState {
    /// Stroke (m): 0 at first contact, positive in compression.
    pub stroke: f64,
    /// Stroke rate (m/s): positive while the strut compresses.
    pub stroke_rate: f64,
}

/// What a law needs to know about the strut it damps, to size itself.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StrutSizing {
    /// Mass carried by this strut (kg).
    pub mass_kg: f64,
    /// The strut's own spring (N/m).
    pub stiffness_n_per_m: f64,
    /// The spring the mass feels: strut and ground in series (N/m).
    pub effective_stiffness_n_per_m: f64,
}

/// A damper control law.
pub trait DamperLaw {
    /// Which law this is.
    fn kind(&self) -> DamperKind;
    /// The coefficient (N s/m) for the step that starts in `strut`.
    fn coefficient(&mut self, strut: &StrutState) -> f64;
    /// Smallest and largest coefficient the law can command (N s/m).
    fn bounds(&self) -> (f64, f64);
}

/// The laws touchdown knows, by their name on the command line and in JSON.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "kebab-case")]
pub enum DamperKind {
    /// Two-state skyhook magnetorheological damper.
    Mr,
    /// Fixed-coefficient passive damper.
    Passive,
}

impl DamperKind {
    pub fn name(self) -> &'static str {
        match self {
            DamperKind::Mr => "mr",
            DamperKind::Passive => "passive",
        }
    }
}

/// Every law's settings, as a vehicle file gives them (`[damper.*]`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DamperSettings {
    pub passive: PassiveSettings,
    pub mr: SkyhookSettings,
}

impl DamperSettings {
    pub fn validate(&self, origin: &Origin) -> Result<(), InputError> {
        self.passive.validate(origin)?;
        self.mr.validate(origin)
    }

    /// The law of `kind`, sized for `strut`.
    pub fn build(&self, kind: DamperKind, strut: &StrutSizing) -> Damper {
        match kind {
            DamperKind::Mr => Damper::Mr(SkyhookMr::new(&self.mr, strut)),
            DamperKind::Passive => Damper::Passive(Passive::new(&self.passive)),
        }
    }
}

/// Any of the laws, chosen at run time. An enum rather than a trait object
/// so that the law inlines into the models' step loops (a virtual call per
/// step cost a third of a 1-DOF landing).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Damper {
    Mr(SkyhookMr),
    Passive(Passive),
}

impl DamperLaw for Damper {
    fn kind(&self) -> DamperKind {
        match self {
            Damper::Mr(d) => d.kind(),
            Damper::Passive(d) => d.kind(),
        }
    }
    #[inline(always)]
    fn coefficient(&mut self, strut: &StrutState) -> f64 {
        match self {
            Damper::Mr(d) => d.coefficient(strut),
            Damper::Passive(d) => d.coefficient(strut),
        }
    }
    fn bounds(&self) -> (f64, f64) {
        match self {
            Damper::Mr(d) => d.bounds(),
            Damper::Passive(d) => d.bounds(),
        }
    }
}
