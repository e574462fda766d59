//! Spencer et al. (1997), "Phenomenological model of a magnetorheological
//! damper", ASCE J. Eng. Mech. 123(3): the modified Bouc-Wen model. A
//! Bouc-Wen element and the dashpot c0 and spring k0 in parallel across the
//! stretch w = x - y, in series with the dashpot c1 across y (their k1
//! accumulator is left out: the strut's spring is the leg's own):
//!
//! - dw/dt = (c1 s' - alpha z - k0 w) / (c0 + c1)
//! - dz/dt = A w' - gamma |w'| z |z| - beta w' z^2          (n = 2)
//! - d(field)/dt = eta (u - field)                          (the coil's lag)
//! - F = c1 (alpha z + c0 s' + k0 w) / (c0 + c1)           (= c1 dy/dt)
//!
//! with alpha, c0 and c1 linear in the coil voltage V = field x V_max.
//! The defaults are the parameters they identified for their prototype
//! damper; `[damper.device.spencer]` takes another damper's.

use super::{Command, DeviceModel, DeviceState};
use crate::error::{InputError, Origin};
use crate::field::{Bound, Field, conflict};
use serde::{Deserialize, Serialize};

/// Spencer et al. (1997)'s prototype, in SI units (V in volts).
pub mod spencer_1997 {
    pub const C0A: f64 = 21.0e2; // N s/m
    pub const C0B: f64 = 3.50e2; // N s/(m V)
    pub const K0: f64 = 46.9e2; // N/m
    pub const C1A: f64 = 283.0e2; // N s/m
    pub const C1B: f64 = 2.95e2; // N s/(m V)
    pub const ALPHA_A: f64 = 140.0e2; // N/m
    pub const ALPHA_B: f64 = 695.0e2; // N/(m V)
    pub const GAMMA: f64 = 363.0e4; // 1/m^2
    pub const BETA: f64 = 363.0e4; // 1/m^2
    pub const A: f64 = 301.0;
    pub const ETA: f64 = 190.0; // 1/s
    /// Their accumulator, k1 (x - x0): left out of the leg's device (the
    /// strut's spring is the leg's own), drawn in their test's loops.
    pub const K1: f64 = 5.00e2; // N/m
    pub const X0: f64 = 0.143; // m
    /// The largest voltage of their tests: the command u = 1.
    pub const V_MAX: f64 = 2.25;
    /// Their test stroke: 2.5 Hz sinusoid of amplitude 1.5 cm.
    pub const TEST_HZ: f64 = 2.5;
    pub const TEST_AMPLITUDE_M: f64 = 0.015;
}

macro_rules! fields {
    ($($name:ident: $key:literal, $unit:literal, $min:expr, $max:expr;)*) => {
        $(pub const $name: Field = Field::new(concat!("damper.device.spencer.", $key), "", $unit)
            .min($min)
            .max(Bound::Closed($max));)*
    };
}

// The upper bounds are far past any identified damper (Spencer's are 1e2
// to 1e6) and keep every derived rate finite.
fields! {
    C0A: "c0a_ns_per_m", "N s/m", Bound::Closed(0.0), 1e9;
    C0B: "c0b_ns_per_m_per_v", "N s/(m V)", Bound::Closed(0.0), 1e9;
    K0: "k0_n_per_m", "N/m", Bound::Closed(0.0), 1e10;
    C1A: "c1a_ns_per_m", "N s/m", Bound::Open(0.0), 1e9;
    C1B: "c1b_ns_per_m_per_v", "N s/(m V)", Bound::Closed(0.0), 1e9;
    ALPHA_A: "alpha_a_n_per_m", "N/m", Bound::Closed(0.0), 1e10;
    ALPHA_B: "alpha_b_n_per_m_per_v", "N/(m V)", Bound::Closed(0.0), 1e10;
    GAMMA: "gamma_per_m2", "1/m^2", Bound::Closed(0.0), 1e12;
    BETA: "beta_per_m2", "1/m^2", Bound::Closed(0.0), 1e12;
    A: "a", "", Bound::Open(0.0), 1e6;
    ETA: "eta_per_s", "1/s", Bound::Open(0.0), 1e6;
    V_MAX: "v_max", "V", Bound::Open(0.0), 1e4;
    TEST_RATE: "test_rate_mps", "m/s", Bound::Open(0.0), 100.0;
}

/// `[damper.device.spencer]`: a damper's identified parameters (SI, V in
/// volts), and whether to scale them to the leg.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SpencerSettings {
    pub c0a_ns_per_m: f64,
    pub c0b_ns_per_m_per_v: f64,
    pub k0_n_per_m: f64,
    pub c1a_ns_per_m: f64,
    pub c1b_ns_per_m_per_v: f64,
    pub alpha_a_n_per_m: f64,
    pub alpha_b_n_per_m_per_v: f64,
    pub gamma_per_m2: f64,
    pub beta_per_m2: f64,
    pub a: f64,
    pub eta_per_s: f64,
    /// The voltage of full command (u = 1).
    pub v_max: f64,
    /// The stroke rate the parameters were identified around (their test
    /// stroke's peak rate, m/s): a touchdown at v_ref is put there.
    pub test_rate_mps: f64,
    /// Scale lengths and forces so the damper fits the leg (see
    /// [`Spencer::scaled`]); false takes the parameters as they are.
    pub scale_to_leg: bool,
}

impl Default for SpencerSettings {
    fn default() -> Self {
        use spencer_1997 as p;
        SpencerSettings {
            c0a_ns_per_m: p::C0A,
            c0b_ns_per_m_per_v: p::C0B,
            k0_n_per_m: p::K0,
            c1a_ns_per_m: p::C1A,
            c1b_ns_per_m_per_v: p::C1B,
            alpha_a_n_per_m: p::ALPHA_A,
            alpha_b_n_per_m_per_v: p::ALPHA_B,
            gamma_per_m2: p::GAMMA,
            beta_per_m2: p::BETA,
            a: p::A,
            eta_per_s: p::ETA,
            v_max: p::V_MAX,
            test_rate_mps: 2.0 * std::f64::consts::PI * p::TEST_HZ * p::TEST_AMPLITUDE_M,
            scale_to_leg: true,
        }
    }
}

impl SpencerSettings {
    pub fn validate(&self, origin: &Origin) -> Result<(), InputError> {
        for (field, value) in [
            (C0A, self.c0a_ns_per_m),
            (C0B, self.c0b_ns_per_m_per_v),
            (K0, self.k0_n_per_m),
            (C1A, self.c1a_ns_per_m),
            (C1B, self.c1b_ns_per_m_per_v),
            (ALPHA_A, self.alpha_a_n_per_m),
            (ALPHA_B, self.alpha_b_n_per_m_per_v),
            (GAMMA, self.gamma_per_m2),
            (BETA, self.beta_per_m2),
            (A, self.a),
            (ETA, self.eta_per_s),
            (V_MAX, self.v_max),
            (TEST_RATE, self.test_rate_mps),
        ] {
            field.check(value, origin)?;
        }
        if self.gamma_per_m2 + self.beta_per_m2 <= 0.0 {
            return Err(conflict(
                origin,
                GAMMA.name(origin),
                "and beta_per_m2 are both 0: z would never saturate",
                "gamma_per_m2 + beta_per_m2 > 0",
            ));
        }
        Ok(())
    }
}

/// A parameter that varies with the field: `off + per_field * field`, the
/// field in [0, 1] (Spencer's a + b V with V = field x V_max).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FieldLinear {
    pub off: f64,
    pub per_field: f64,
}

impl FieldLinear {
    #[inline]
    pub fn at(&self, field: f64) -> f64 {
        self.off + self.per_field * field
    }

    fn times(self, k: f64) -> Self {
        FieldLinear {
            off: self.off * k,
            per_field: self.per_field * k,
        }
    }
}

/// Spencer's damper, in SI units, driven by the command u.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Spencer {
    pub(super) command: Command,
    pub c0: FieldLinear,
    pub c1: FieldLinear,
    pub alpha: FieldLinear,
    pub k0: f64,
    pub a: f64,
    pub beta: f64,
    pub gamma: f64,
    /// The coil's rate eta (1/s).
    pub field_rate: f64,
}

impl Spencer {
    /// The damper of `settings`, as given, for commands in [c_min, c_max].
    pub fn unscaled(settings: &SpencerSettings, c_min: f64, c_max: f64) -> Self {
        let s = settings;
        Spencer {
            command: Command { c_min, c_max },
            c0: FieldLinear {
                off: s.c0a_ns_per_m,
                per_field: s.c0b_ns_per_m_per_v * s.v_max,
            },
            c1: FieldLinear {
                off: s.c1a_ns_per_m,
                per_field: s.c1b_ns_per_m_per_v * s.v_max,
            },
            alpha: FieldLinear {
                off: s.alpha_a_n_per_m,
                per_field: s.alpha_b_n_per_m_per_v * s.v_max,
            },
            k0: s.k0_n_per_m,
            a: s.a,
            beta: s.beta_per_m2,
            gamma: s.gamma_per_m2,
            field_rate: s.eta_per_s,
        }
    }

    /// The published prototype, unscaled.
    pub fn prototype(c_min: f64, c_max: f64) -> Self {
        Spencer::unscaled(&SpencerSettings::default(), c_min, c_max)
    }

    /// Scaled to the leg, keeping the loop's shape: lengths by
    /// L = v_ref / v_test (v_test the rate the parameters were identified
    /// around), so that a touchdown at v_ref sits where the test did, and
    /// forces by S, so that the full-field post-yield force at v_ref,
    /// c1/(c0+c1) (alpha z_s + c0 v), equals the viscous device's c_max v_ref.
    /// Dashpots and stiffnesses scale by S / L, beta and gamma by 1 / L^2;
    /// A and eta are kept. The field-off force stays the damper's share of
    /// the field-on one (a third at v_ref for the 1997 prototype), not
    /// c_min's: c_min plays no part.
    pub fn scaled(settings: &SpencerSettings, c_min: f64, c_max: f64, v_ref: f64) -> Self {
        let given = Spencer::unscaled(settings, c_min, c_max);
        if !settings.scale_to_leg {
            return given;
        }
        let v_test = settings.test_rate_mps;
        let length = v_ref / v_test;
        let force = c_max * v_ref / given.post_yield_force(1.0, v_test);
        let per_rate = force / length;
        Spencer {
            c0: given.c0.times(per_rate),
            c1: given.c1.times(per_rate),
            alpha: given.alpha.times(per_rate),
            k0: given.k0 * per_rate,
            beta: given.beta / (length * length),
            gamma: given.gamma / (length * length),
            ..given
        }
    }

    /// z's saturation (A / (beta + gamma))^(1/2) (m).
    pub fn z_saturated(&self) -> f64 {
        (self.a / (self.beta + self.gamma)).sqrt()
    }

    /// The force with z saturated and the spring k0 slack, at stroke rate
    /// `v` under a steady `field`: the loop's high-rate asymptote (N).
    pub fn post_yield_force(&self, field: f64, v: f64) -> f64 {
        let (c0, c1) = (self.c0.at(field), self.c1.at(field));
        c1 / (c0 + c1) * (self.alpha.at(field) * self.z_saturated() * v.signum() + c0 * v)
    }

    /// For the full field: z's saturating rate 2 (beta + gamma) |v| z_s at
    /// stroke rate `v`, the Bouc-Wen element's stiffness on a mass `m`, and
    /// z's pull through the stretch, A alpha / (c0 + c1) (1/s).
    pub(super) fn rate(&self, m: f64, v: f64) -> f64 {
        let (c0, c1, alpha) = (self.c0.at(1.0), self.c1.at(1.0), self.alpha.at(1.0));
        (2.0 * (self.beta + self.gamma) * v.abs() * self.z_saturated())
            .max((alpha * self.a / m).sqrt())
            .max(self.a * alpha / (c0 + c1))
            .max(self.field_rate)
    }
}

impl DeviceModel for Spencer {
    type State = DeviceState;
    /// The force and the state's rate, at stroke rate `v` under the
    /// coefficient `c`.
    #[inline]
    fn force(&self, c: f64, v: f64, s: &DeviceState) -> (f64, DeviceState) {
        let field = s.field;
        let (c0, c1, alpha) = (self.c0.at(field), self.c1.at(field), self.alpha.at(field));
        let inv = 1.0 / (c0 + c1);
        let elastic = alpha * s.z + self.k0 * s.stretch;
        let stretch_rate = (c1 * v - elastic) * inv;
        let z_rate = self.a * stretch_rate
            - self.gamma * stretch_rate.abs() * s.z * s.z.abs()
            - self.beta * stretch_rate * s.z * s.z;
        let force = c1 * (elastic + c0 * v) * inv;
        (
            force,
            DeviceState {
                z: z_rate,
                stretch: stretch_rate,
                field: self.field_rate * (self.command.u(c) - field),
            },
        )
    }
}
