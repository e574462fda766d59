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
}

impl StrutForce {
    /// The axial force, positive pushing hip and foot apart (N).
    pub fn total_n(&self) -> f64 {
        self.spring_n + self.damping_n
    }
}
