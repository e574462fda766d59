//! The strut of one leg, computed in named steps as JSBSim's FGLGear does:
//! compression (the stroke and its rate are the leg's own coordinates), then
//! the spring, then the damping the law commands. The force acts along the
//! strut axis, equal and opposite on the body (at the hip) and the foot.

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

    /// Whether the strut is on its compression stop: bottomed.
    pub fn on_compression_stop(&self) -> bool {
        self.end_stop_n > 0.0
    }
}
