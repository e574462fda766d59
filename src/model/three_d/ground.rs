//! The ground under the feet.
//!
//! - `series`: a rigid Rapier contact with friction; the ground's
//!   compliance is in the strut (k_eff).
//! - `contact`: each foot on its own spring and damper, normal force
//!   kg x penetration + cg x its rate (never pulling), applied by touchdown. Coulomb friction is solved by
//!   Rapier, implicitly and together with the joints: each foot has a
//!   free-axis joint to the ground whose velocity motors hold the contact
//!   point's horizontal velocity at zero with at most mu N of force. An
//!   explicit friction force on a 50 kg foot is unstable at 1 ms.

use rapier3d_f64::prelude::*;

/// Penetration of a spherical foot of `radius` centred at `centre` into the
/// flat ground z = 0 (m); negative when clear.
pub fn penetration(centre: Vector, radius: f64) -> f64 {
    radius - centre.z
}

/// The ground normal force on a foot (N): spring and damper, never pulling,
/// from the penetration and its rate (m, m/s; positive going in).
pub fn normal_force(stiffness: f64, damping: f64, penetration: f64, rate: f64) -> f64 {
    if penetration <= 0.0 {
        0.0
    } else {
        (stiffness * penetration + damping * rate).max(0.0)
    }
}

/// A friction joint between the ground body and a foot: no locked axes,
/// velocity motors on the two horizontal axes of its ground frame.
pub fn friction_joint() -> GenericJoint {
    let mut joint = GenericJoint::new(JointAxesMask::empty());
    for axis in [JointAxis::LinX, JointAxis::LinY] {
        joint
            .set_motor_model(axis, MotorModel::ForceBased)
            .set_motor_velocity(axis, 0.0, 1e15)
            .set_motor_max_force(axis, 0.0);
    }
    joint.set_contacts_enabled(false);
    joint
}

/// Point the friction joint at the foot's lowest point and let it push with
/// up to `max_force` (mu N) against the horizontal slip there. The ground
/// frame's x axis follows the slip, so the friction limit is a circle of
/// radius mu N, not a square.
pub fn update_friction(joint: &mut GenericJoint, foot: &RigidBody, radius: f64, max_force: f64) {
    let contact_world = foot.translation() - Vector::Z * radius;
    let slip = foot.velocity_at_point(contact_world);
    let horizontal = Vector::new(slip.x, slip.y, 0.0);
    let dir = if horizontal.length_squared() > 1e-24 {
        horizontal.normalize()
    } else {
        Vector::X
    };
    let rotation = Rotation::from_rotation_arc(Vector::X, dir);
    joint.set_local_frame1(Pose::from_parts(contact_world, rotation));
    let contact_local = foot.position().inverse_transform_point(contact_world);
    let foot_frame_rot = foot.rotation().inverse() * rotation;
    joint.set_local_frame2(Pose::from_parts(contact_local, foot_frame_rot));
    for axis in [JointAxis::LinX, JointAxis::LinY] {
        joint.set_motor_max_force(axis, max_force);
    }
}
