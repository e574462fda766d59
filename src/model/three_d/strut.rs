//! The strut of one leg, computed in named steps as JSBSim's FGLGear does:
//! compression (the stroke and its rate are the leg's own coordinates), then
//! the spring, then the damping the law commands. The force acts along the
//! strut axis, equal and opposite on the body (at the hip) and the foot.

use super::ThreeDModel;
use super::ground::Ground;
use crate::damper::Device;
use crate::damper::crush::{Crush, CrushState};
use parry3d_f64::math::Vector;

/// Where a leg's strut sits on the body, in the body frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StrutGeometry {
    /// Hip: the strut's top end, on the hip plane (m).
    pub hip: Vector,
    /// Unit strut axis, from hip toward the foot.
    pub axis: Vector,
    /// Foot centre, fully extended: hip + extended length x axis (m).
    pub extended_foot: Vector,
}

/// The axial force of a strut, split into its parts.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct StrutForce {
    /// Damping coefficient chosen for this step (N s/m).
    pub c_ns_per_m: f64,
    /// Step 2, the spring: k s (N).
    pub spring_n: f64,
    /// Step 3, the damper: c s_dot on the viscous device, the device's own
    /// force on the others (N).
    pub damping_n: f64,
    /// The end stops: the compression stop's push at the stroke limit
    /// (positive), the extension stop's pull at full extension (negative);
    /// zero off both (N). Kept out of [`Self::total_n`]: a rigid stop's
    /// force is an impact's, its size set by the step.
    pub end_stop_n: f64,
}

impl StrutForce {
    /// The axial force of the strut's law, positive pushing hip and foot
    /// apart: spring and damper (N).
    pub fn total_n(&self) -> f64 {
        self.spring_n + self.damping_n
    }

    /// Everything the strut pushes its ends apart with: the law's force
    /// and the end stop's (N).
    pub fn axial_n(&self) -> f64 {
        self.total_n() + self.end_stop_n
    }

    /// Whether the strut is on its compression stop, at `stroke_m` of its
    /// `limit_m`: bottomed. A push apart near full extension is the
    /// extension stop letting go (the reduced step reads its force at the
    /// step's end velocity, a pull in the step it lets go), not this stop.
    pub fn on_compression_stop(&self, stroke_m: f64, limit_m: f64) -> bool {
        self.end_stop_n > 0.0 && stroke_m > 0.5 * limit_m
    }
}

/// Step 2's spring: what pushes a strut's ends apart for its stroke, the
/// leg's linear spring or a crushable absorber's elastic-plastic element.
/// Both engines hold one per strut and ask it the same three things.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum StrutSpring {
    /// k s (N/m).
    Linear(f64),
    /// The honeycomb and how far it has crushed.
    Crush(Crush, CrushState),
}

impl StrutSpring {
    /// The spring of a strut of `model` on `device`: the honeycomb's, its
    /// elastic rate in series with the series ground's as the leg's spring
    /// is, or the model's leg spring.
    pub fn new(model: &ThreeDModel, device: &Device) -> Self {
        match device {
            Device::Crush(c) => {
                let c = match model.ground {
                    Ground::Series(g) => c.in_series(g.series_n_per_m),
                    _ => *c,
                };
                StrutSpring::Crush(c, c.initial)
            }
            _ => StrutSpring::Linear(model.strut_stiffness_n_per_m),
        }
    }

    /// The force at `stroke` (N), positive pushing the ends apart.
    #[inline]
    pub fn force_n(&self, stroke: f64) -> f64 {
        match self {
            StrutSpring::Linear(k) => k * stroke,
            StrutSpring::Crush(c, s) => c.force_n(s, stroke),
        }
    }

    /// The energy it stores at `stroke` (J).
    #[inline]
    pub fn stored_j(&self, stroke: f64) -> f64 {
        match self {
            StrutSpring::Linear(k) => 0.5 * k * stroke.powi(2),
            StrutSpring::Crush(c, s) => c.stored_j(s, stroke),
        }
    }

    /// Crush what the strut at `stroke` cannot hold, at the start of a
    /// step: the energy absorbed (J), none for a linear spring.
    #[inline]
    pub fn settle(&mut self, stroke: f64) -> f64 {
        match self {
            StrutSpring::Linear(_) => 0.0,
            StrutSpring::Crush(c, s) => c.settle(s, stroke),
        }
    }

    /// The spring as the next step takes it at `stroke`: a honeycomb with
    /// what the last step pushed past its load crushed (what a sample
    /// shows: its force, never over the stage's load, and its crush).
    pub fn settled(mut self, stroke: f64) -> Self {
        self.settle(stroke);
        self
    }

    /// Its stiffness while elastic (N/m): what the foot's mode feels.
    pub fn stiffness_n_per_m(&self) -> f64 {
        match self {
            StrutSpring::Linear(k) => *k,
            StrutSpring::Crush(c, _) => c.elastic_n_per_m,
        }
    }

    /// How far the honeycomb has crushed in compression (m); none for a
    /// linear spring.
    pub fn crushed_m(&self) -> Option<f64> {
        self.crushed_both_m().map(|[compressed, _]| compressed)
    }

    /// How far the honeycomb has crushed each way (m): in compression, in
    /// tension; none for a linear spring.
    pub fn crushed_both_m(&self) -> Option<[f64; 2]> {
        match self {
            StrutSpring::Linear(_) => None,
            StrutSpring::Crush(_, s) => Some([s.compressed_m, s.extended_m]),
        }
    }

    /// The bearings' friction under the strut's present force, for a
    /// crushable strut.
    pub fn bearing(&self, stroke: f64) -> Option<crate::damper::device::Bingham> {
        match self {
            StrutSpring::Linear(_) => None,
            StrutSpring::Crush(c, _) => Some(c.bearing(self.force_n(stroke))),
        }
    }
}
