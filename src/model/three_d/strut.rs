//! The strut of one leg, computed in named steps as JSBSim's FGLGear does:
//! compression (stroke and its rate, from the two bodies), then the spring,
//! then the damping the law commands. The force acts along the strut axis,
//! equal and opposite on the body (at the hip) and the foot.

use crate::damper::{DamperLaw, StrutState};
use rapier3d_f64::prelude::*;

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

/// The strut's state and force at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StrutReading {
    /// Stroke and stroke rate: 0 fully extended, positive in compression.
    pub state: StrutState,
    /// Hip and strut axis in the world frame.
    pub hip_world: Vector,
    pub axis_world: Vector,
}

impl StrutGeometry {
    /// Step 1, compression: stroke from the foot's position along the axis
    /// and its rate from the two bodies' velocities (a prismatic joint has
    /// no stroke accessor). The joint keeps the foot on the axis, so the
    /// axis' rotation adds nothing to the rate.
    pub fn read(&self, body: &RigidBody, foot: &RigidBody) -> StrutReading {
        let pose = body.position();
        let hip_world = pose.transform_point(self.hip);
        let axis_world = pose.transform_vector(self.axis);
        let extended = pose.transform_point(self.extended_foot);
        let foot_centre = foot.translation();
        let stroke = (extended - foot_centre).dot(axis_world);
        let hip_velocity = body.velocity_at_point(hip_world);
        let stroke_rate = (hip_velocity - foot.linvel()).dot(axis_world);
        StrutReading {
            state: StrutState {
                stroke,
                stroke_rate,
                body_rate: hip_velocity.dot(axis_world),
            },
            hip_world,
            axis_world,
        }
    }
}

/// The axial force of a strut, split into its parts.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StrutForce {
    /// Damping coefficient chosen for this step (N s/m).
    pub c_ns_per_m: f64,
    /// Step 2, the spring: k s (N).
    pub spring_n: f64,
    /// Step 3, the damper: c s_dot (N).
    pub damping_n: f64,
}

impl StrutForce {
    /// The axial force, positive pushing hip and foot apart (N).
    pub fn total_n(&self) -> f64 {
        self.spring_n + self.damping_n
    }

    /// Steps 2 and 3 for a strut of spring `k` under `law`.
    pub fn compute<D: DamperLaw + ?Sized>(k: f64, reading: &StrutReading, law: &mut D) -> Self {
        let c = law.coefficient(&reading.state);
        StrutForce {
            c_ns_per_m: c,
            spring_n: k * reading.state.stroke,
            damping_n: c * reading.state.stroke_rate,
        }
    }

    /// The same coefficient applied to another state (for samples, which
    /// pair the state a step ends in with the coefficient of that step).
    pub fn with_state(c: f64, k: f64, state: &StrutState) -> Self {
        StrutForce {
            c_ns_per_m: c,
            spring_n: k * state.stroke,
            damping_n: c * state.stroke_rate,
        }
    }
}
