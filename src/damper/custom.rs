//! A law written outside the crate: a callback handed in by a binding
//! (touchdown's Python package), asked at each step's start as every law
//! is, on the MR device (its limits and its actuation lag).
//!
//! The callback returns a damping coefficient or a force, as it says; a
//! force is turned into the coefficient that delivers it at the step's
//! stroke rate, since a law commands a coefficient held through the step
//! (the study's rule). Either is clamped to the device's limits.

use super::{DamperKind, DamperLaw, StrutState};
use std::sync::Arc;

/// What a custom law is shown at the start of a step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CustomInput {
    pub strut: StrutState,
    /// Time since touchdown's first sample (s).
    pub time_s: f64,
    /// The device's field-off and field-on coefficients (N s/m).
    pub c_min_ns_per_m: f64,
    pub c_max_ns_per_m: f64,
}

/// The callback. A binding that can fail (a Python exception) keeps the
/// error itself and unwinds; the landing has no error channel per step.
pub trait LawHook: Send + Sync {
    fn command(&self, input: &CustomInput) -> f64;
}

/// What the callback's number is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Command {
    /// A damping coefficient (N s/m).
    Coefficient,
    /// A strut force (N, positive resisting compression).
    Force,
}

/// A vehicle's custom law: set by a binding, never read from a file.
#[derive(Clone)]
pub struct CustomSettings {
    pub hook: Arc<dyn LawHook>,
    pub command: Command,
}

impl std::fmt::Debug for CustomSettings {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "CustomSettings({:?})", self.command)
    }
}

/// The same callback is the same law.
impl PartialEq for CustomSettings {
    fn eq(&self, other: &Self) -> bool {
        Arc::ptr_eq(&self.hook, &other.hook) && self.command == other.command
    }
}

#[derive(Clone)]
pub struct CustomLaw {
    settings: CustomSettings,
    c_min: f64,
    c_max: f64,
    time_s: f64,
}

impl std::fmt::Debug for CustomLaw {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("CustomLaw")
            .field("command", &self.settings.command)
            .field("c_min", &self.c_min)
            .field("c_max", &self.c_max)
            .finish()
    }
}

impl PartialEq for CustomLaw {
    fn eq(&self, other: &Self) -> bool {
        self.settings == other.settings
            && (self.c_min, self.c_max, self.time_s) == (other.c_min, other.c_max, other.time_s)
    }
}

impl CustomLaw {
    /// The callback on a device of limits `(c_min, c_max)`.
    pub fn new(settings: &CustomSettings, (c_min, c_max): (f64, f64)) -> Self {
        CustomLaw {
            settings: settings.clone(),
            c_min,
            c_max,
            time_s: 0.0,
        }
    }
}

impl DamperLaw for CustomLaw {
    fn kind(&self) -> DamperKind {
        DamperKind::Custom
    }
    fn coefficient(&mut self, strut: &StrutState) -> f64 {
        let input = CustomInput {
            strut: *strut,
            time_s: self.time_s,
            c_min_ns_per_m: self.c_min,
            c_max_ns_per_m: self.c_max,
        };
        let command = self.settings.hook.command(&input);
        let c = match self.settings.command {
            Command::Coefficient => command,
            // At rest no coefficient makes a force: field off.
            Command::Force if strut.stroke_rate == 0.0 => self.c_min,
            Command::Force => command / strut.stroke_rate,
        };
        // NaN (a callback's nonsense) clamps to field off, not through.
        if c.is_nan() {
            self.c_min
        } else {
            c.clamp(self.c_min, self.c_max)
        }
    }
    fn bounds(&self) -> (f64, f64) {
        (self.c_min, self.c_max)
    }
    fn clock(&mut self, time_s: f64) {
        self.time_s = time_s;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    struct Fixed(f64);
    impl LawHook for Fixed {
        fn command(&self, _: &CustomInput) -> f64 {
            self.0
        }
    }

    fn law(value: f64, command: Command) -> CustomLaw {
        let settings = CustomSettings {
            hook: Arc::new(Fixed(value)),
            command,
        };
        CustomLaw::new(&settings, (500.0, 40_000.0))
    }

    fn at(stroke_rate: f64) -> StrutState {
        StrutState {
            stroke: 0.1,
            stroke_rate,
            body_rate: stroke_rate,
        }
    }

    #[test]
    fn a_coefficient_is_clamped_to_the_device() {
        assert_eq!(
            law(1e9, Command::Coefficient).coefficient(&at(1.0)),
            40_000.0
        );
        assert_eq!(law(-3.0, Command::Coefficient).coefficient(&at(1.0)), 500.0);
        assert_eq!(
            law(f64::NAN, Command::Coefficient).coefficient(&at(1.0)),
            500.0
        );
        assert_eq!(
            law(7_000.0, Command::Coefficient).coefficient(&at(1.0)),
            7_000.0
        );
    }

    #[test]
    fn a_force_becomes_the_coefficient_that_delivers_it() {
        // 10 kN at 2 m/s is 5,000 N s/m; at rest, field off.
        assert_eq!(law(10_000.0, Command::Force).coefficient(&at(2.0)), 5_000.0);
        assert_eq!(law(10_000.0, Command::Force).coefficient(&at(0.0)), 500.0);
        // Pushing against the stroke is beyond a damper: field off.
        assert_eq!(law(10_000.0, Command::Force).coefficient(&at(-2.0)), 500.0);
    }
}
