//! Every numeric input of a landing by its key: its descriptor (the TOML
//! key, flag, unit and range) and where it lives in the vehicle and the
//! scenario. Envelope axes and the command line's numeric flags reach the
//! inputs through here, so a new input is its struct field, its
//! descriptor and one line in [`INPUTS`].

use super::ground::{GROUND_DAMPING, SOIL_UNLOADING_RATIO};
use super::scenario::{
    DRIFT, DRIFT_AZIMUTH, GRAVITY, GROUND_STIFFNESS, MU, SLOPE, SLOPE_AZIMUTH, TILT, TILT_AZIMUTH,
    VELOCITY,
};
use super::vehicle::{
    BODY_HEIGHT, BODY_RADIUS, COM_HEIGHT, EXTENDED_LENGTH, FOOT_MASS, FOOT_RADIUS, HIP_RADIUS,
    LEG_STIFFNESS, MASS, SPLAY, STROKE_LIMIT,
};
use super::{Body, Gear, GearSpec, GroundSpec, Scenario, Vehicle};
use crate::damper::fields::{C_MIN, C_PASSIVE, LAG, ZETA};
use crate::field::Field;

/// A numeric input of a landing.
pub struct Input {
    /// Its name in envelope axes and rows: a scenario's key as it is, a
    /// vehicle's by its own name (`mass_kg` for `leg.mass_kg`).
    pub key: &'static str,
    /// Its descriptor: the TOML key, the flag, the unit, the range.
    pub field: Field,
    /// Its value in a landing of `vehicle` in `scenario`, resolved as the
    /// model resolves it; None where the vehicle has no such part (a
    /// 1-DOF leg's splay, a cantilever gear's hip radius).
    get: fn(&Vehicle, &Scenario) -> Option<f64>,
    /// Give it `value`: only where `get` finds it.
    set: fn(&mut Vehicle, &mut Scenario, f64),
}

impl Input {
    pub fn get(&self, vehicle: &Vehicle, scenario: &Scenario) -> Option<f64> {
        (self.get)(vehicle, scenario)
    }

    /// Set it to `value` in a landing's vehicle and scenario.
    ///
    /// Panics where the vehicle has no such part: callers check `get`
    /// first (an envelope at load).
    pub fn set(&self, vehicle: &mut Vehicle, scenario: &mut Scenario, value: f64) {
        assert!(
            self.get(vehicle, scenario).is_some(),
            "{} set on a vehicle without it",
            self.key
        );
        (self.set)(vehicle, scenario, value)
    }

    /// Its name on a plot's axis: the key, with its unit when it has one
    /// short enough.
    pub fn title(&self) -> String {
        let unit = self.field.unit;
        if unit.is_empty() || unit.contains(' ') {
            self.key.to_string()
        } else {
            format!("{} ({unit})", self.key)
        }
    }

    /// The descriptor under the input's own key (a row's column, an axis).
    pub fn keyed(&self) -> Field {
        self.field.keyed(self.key)
    }
}

impl std::fmt::Debug for Input {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "Input({})", self.key)
    }
}

impl PartialEq for Input {
    fn eq(&self, other: &Self) -> bool {
        self.key == other.key
    }
}

/// The inputs the 1-DOF leg reads: its touchdown speed and tilt (v0 = v
/// cos(tilt)), its ground's stiffness, gravity, its mass, spring, dampers
/// and stroke limit. The rest are the 3D model's.
const ONE_DOF_READS: [&str; 11] = [
    "velocity_mps",
    "tilt_deg",
    "ground_stiffness_n_per_m",
    "gravity_m_per_s2",
    "mass_kg",
    "leg_stiffness_n_per_m",
    "stroke_limit_m",
    "damper.passive.c_ns_per_m",
    "damper.mr.c_min_ns_per_m",
    "damper.mr.zeta",
    "damper.mr.lag_ms",
];

impl Input {
    /// Whether the 1-DOF leg reads this input.
    pub fn one_dof_reads(&self) -> bool {
        ONE_DOF_READS.contains(&self.key)
    }
}

/// The input named `name`: by its key or its TOML key.
pub fn find(name: &str) -> Option<&'static Input> {
    INPUTS.iter().find(|i| i.key == name || i.field.key == name)
}

/// The inputs' keys, for messages (serde's "expected one of" takes them
/// as a static list).
pub fn keys() -> &'static [&'static str] {
    static KEYS: std::sync::LazyLock<Vec<&'static str>> =
        std::sync::LazyLock::new(|| INPUTS.iter().map(|i| i.key).collect());
    &KEYS
}

fn strut(v: &Vehicle) -> Option<&Gear> {
    v.gear.as_ref().and_then(GearSpec::as_strut)
}

fn strut_mut(v: &mut Vehicle) -> &mut Gear {
    match v.gear.as_mut() {
        Some(GearSpec::Strut(g)) => g,
        _ => unreachable!("checked by Input::get"),
    }
}

fn body(v: &Vehicle) -> Option<&Body> {
    v.body.as_ref()
}

fn body_mut(v: &mut Vehicle) -> &mut Body {
    v.body.as_mut().expect("checked by Input::get")
}

/// The same ground, resolved for the scenario, with soil's unloading
/// ratio.
fn soil_ratio(v: &Vehicle, s: &Scenario) -> Option<f64> {
    match v.ground.resolved(s) {
        GroundSpec::Soil(g) => Some(g.soil_unloading_ratio),
        _ => None,
    }
}

/// Every numeric input, in a fixed order (the order campaign draws keep).
pub static INPUTS: &[Input] = &[
    Input {
        key: "velocity_mps",
        field: VELOCITY,
        get: |_, s| Some(s.velocity_mps),
        set: |_, s, x| s.velocity_mps = x,
    },
    Input {
        key: "tilt_deg",
        field: TILT,
        get: |_, s| Some(s.tilt_deg),
        set: |_, s, x| s.tilt_deg = x,
    },
    Input {
        key: "tilt_azimuth_deg",
        field: TILT_AZIMUTH,
        get: |_, s| Some(s.tilt_azimuth_deg),
        set: |_, s, x| s.tilt_azimuth_deg = x,
    },
    Input {
        key: "drift_mps",
        field: DRIFT,
        get: |_, s| Some(s.drift_mps),
        set: |_, s, x| s.drift_mps = x,
    },
    Input {
        key: "drift_azimuth_deg",
        field: DRIFT_AZIMUTH,
        get: |_, s| Some(s.drift_azimuth_deg),
        set: |_, s, x| s.drift_azimuth_deg = x,
    },
    Input {
        key: "ground_stiffness_n_per_m",
        field: GROUND_STIFFNESS,
        get: |_, s| Some(s.ground_stiffness_n_per_m()),
        set: |_, s, x| {
            // A stiffness of its own replaces the surface preset.
            s.surface = None;
            s.ground_stiffness_n_per_m = Some(x);
        },
    },
    Input {
        key: "mu",
        field: MU,
        get: |v, s| Some(v.ground.resolved(s).mu()),
        set: |_, s, x| s.mu = Some(x),
    },
    Input {
        key: "mass_kg",
        field: MASS,
        get: |v, _| Some(v.leg.mass_kg),
        set: |v, _, x| v.leg.mass_kg = x,
    },
    Input {
        key: "slope_deg",
        field: SLOPE,
        get: |_, s| Some(s.slope_deg),
        set: |_, s, x| s.slope_deg = x,
    },
    Input {
        key: "slope_azimuth_deg",
        field: SLOPE_AZIMUTH,
        get: |_, s| Some(s.slope_azimuth_deg),
        set: |_, s, x| s.slope_azimuth_deg = x,
    },
    Input {
        key: "gravity_m_per_s2",
        field: GRAVITY,
        get: |_, s| Some(s.gravity_m_per_s2()),
        set: |_, s, x| s.gravity_m_per_s2 = Some(x),
    },
    Input {
        key: "soil_unloading_ratio",
        field: SOIL_UNLOADING_RATIO,
        get: soil_ratio,
        set: |v, _, x| v.ground = v.ground.with_soil_unloading_ratio(x),
    },
    Input {
        key: "ground.damping_ratio",
        field: GROUND_DAMPING,
        get: |v, s| v.ground.resolved(s).damping_ratio(),
        set: |v, s, x| {
            // On the model the landing resolves to (the scenario may name
            // another than the vehicle's).
            let model = v.ground.resolved(s).model();
            v.ground = v.ground.with_model(model).with_damping_ratio(x);
        },
    },
    Input {
        key: "leg_stiffness_n_per_m",
        field: LEG_STIFFNESS,
        get: |v, _| Some(v.leg.stiffness_n_per_m),
        set: |v, _, x| v.leg.stiffness_n_per_m = x,
    },
    Input {
        key: "hip_radius_m",
        field: HIP_RADIUS,
        get: |v, _| strut(v).map(|g| g.hip_radius_m),
        set: |v, _, x| strut_mut(v).hip_radius_m = x,
    },
    Input {
        key: "splay_deg",
        field: SPLAY,
        get: |v, _| strut(v).map(|g| g.splay_deg),
        set: |v, _, x| strut_mut(v).splay_deg = x,
    },
    Input {
        key: "extended_length_m",
        field: EXTENDED_LENGTH,
        get: |v, _| strut(v).map(|g| g.extended_length_m),
        set: |v, _, x| strut_mut(v).extended_length_m = x,
    },
    Input {
        key: "stroke_limit_m",
        field: STROKE_LIMIT,
        get: |v, _| strut(v).map(|g| g.stroke_limit_m),
        set: |v, _, x| strut_mut(v).stroke_limit_m = x,
    },
    Input {
        key: "foot_radius_m",
        field: FOOT_RADIUS,
        get: |v, _| strut(v).map(|g| g.foot_radius_m),
        set: |v, _, x| strut_mut(v).foot_radius_m = x,
    },
    Input {
        key: "foot_mass_kg",
        field: FOOT_MASS,
        get: |v, _| strut(v).map(|g| g.foot_mass_kg),
        set: |v, _, x| strut_mut(v).foot_mass_kg = x,
    },
    Input {
        key: "com_height_m",
        field: COM_HEIGHT,
        get: |v, _| body(v).map(|b| b.com_height_m),
        set: |v, _, x| body_mut(v).com_height_m = x,
    },
    Input {
        key: "body.radius_m",
        field: BODY_RADIUS,
        get: |v, _| body(v).map(|b| b.radius_m),
        set: |v, _, x| body_mut(v).radius_m = x,
    },
    Input {
        key: "body.height_m",
        field: BODY_HEIGHT,
        get: |v, _| body(v).map(|b| b.height_m),
        set: |v, _, x| body_mut(v).height_m = x,
    },
    Input {
        key: "damper.passive.c_ns_per_m",
        field: C_PASSIVE,
        get: |v, _| Some(v.damper.passive.c_ns_per_m),
        set: |v, _, x| v.damper.passive.c_ns_per_m = x,
    },
    Input {
        key: "damper.mr.c_min_ns_per_m",
        field: C_MIN,
        get: |v, _| Some(v.damper.mr.c_min_ns_per_m),
        set: |v, _, x| v.damper.mr.c_min_ns_per_m = x,
    },
    Input {
        key: "damper.mr.zeta",
        field: ZETA,
        get: |v, _| Some(v.damper.mr.zeta),
        set: |v, _, x| v.damper.mr.zeta = x,
    },
    Input {
        key: "damper.mr.lag_ms",
        field: LAG,
        get: |v, _| Some(v.damper.mr.lag_ms),
        set: |v, _, x| v.damper.mr.lag_ms = x,
    },
];

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keys_and_toml_keys_are_unique() {
        let mut names: Vec<&str> = INPUTS.iter().flat_map(|i| [i.key, i.field.key]).collect();
        names.sort_unstable();
        let before = names.len();
        names.dedup();
        // An input's key may be its TOML key; no name means two inputs.
        let same = INPUTS.iter().filter(|i| i.key == i.field.key).count();
        assert_eq!(names.len(), before - same);
    }

    #[test]
    fn an_input_is_found_by_either_name() {
        for i in INPUTS {
            assert_eq!(find(i.key), Some(i));
            assert_eq!(find(i.field.key), Some(i));
        }
        assert_eq!(find("splay"), None);
    }
}
