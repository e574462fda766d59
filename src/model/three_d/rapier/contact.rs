//! The ground's contacts in Rapier: found by Rapier's collision pipeline,
//! pushed back by the project's own ground law and Coulomb friction.
//!
//! Rapier's narrow phase finds every contact between every part of the
//! vehicle (its feet, its body) and every part of the ground (the plane or
//! heightfield, the rocks), several points where a part touches in several
//! places. Its solver does not push back on the compliant grounds: their
//! stiffness is in N/m, which Rapier's contact softness (a frequency, its
//! stiffness scaling with the contacting mass) cannot say. Each point's
//! normal force is the ground's law at the point's depth and rate, and its
//! friction a Coulomb element: a stiff spring against the slip of the
//! foot's material point at the contact, capped at mu N, so the cone is a
//! circle at the contact point, a foot sticks under mu N and slides at
//! mu N (a foot rolling on the ground does not slip). (`docs/guide/three-d.md`,
//! "The ground in Rapier", measures this design against two others.)
//!
//! The manifolds are the ones of the step's start (Rapier finds them at the
//! start of each step; the forces for the next step need them before it),
//! evaluated at the pose the step starts from: a point's depth is its live
//! separation along the manifold's normal, as Rapier's own solver reads it,
//! and a contact about to begin is already in the manifold, as its
//! prediction distance looks ahead.

use super::super::ground::NormalLaw;
use rapier3d_f64::prelude::*;

/// Which contact point a memory belongs to: the two colliders and, on the
/// hull, the features that touch (a foot has one point per part of the
/// ground).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) struct PointKey {
    pub vehicle: ColliderHandle,
    pub ground: ColliderHandle,
    pub feature: (u32, u32),
}

/// What the ground remembers of one contact point.
#[derive(Debug, Clone, Copy)]
pub(super) struct PointMemory {
    pub key: PointKey,
    /// The friction element's force on the vehicle at the last step (N):
    /// zero while clear.
    pub friction: Vector,
    /// Soil: the deepest the point has been (m).
    pub deepest: f64,
}

impl PointMemory {
    /// The memory of the point `key` from the last step's (taken out of
    /// them), or a fresh one for a point new to the ground.
    pub fn recalled(before: &mut Vec<PointMemory>, key: PointKey) -> PointMemory {
        match before.iter().position(|p| p.key == key) {
            Some(at) => before.swap_remove(at),
            None => PointMemory {
                key,
                friction: Vector::ZERO,
                deepest: 0.0,
            },
        }
    }
}

/// One contact point of this step, with the force the ground puts on it.
#[derive(Debug, Clone, Copy)]
pub(super) struct GroundPoint {
    /// The vehicle's body the point is on: the booster's body or a foot.
    pub body: RigidBodyHandle,
    /// Which part: a leg's foot, or none for the body's hull.
    pub leg: Option<usize>,
    /// The vehicle's point nearest the ground, where the contact acts (m).
    pub point: Vector,
    /// Where friction acts: the contact point, or a ball-jointed pad's centre.
    pub friction_point: Vector,
    /// The ground's unit normal there, out of the ground.
    pub normal: Vector,
    /// How deep the point is in (m); negative when clear.
    pub depth: f64,
    /// The ground's law there and the depth to give it, if it is in.
    pub law: Option<(NormalLaw, f64)>,
    pub normal_n: f64,
    pub friction: Vector,
    /// Friction before its cap (N): held to the normal force the step
    /// applies once that is solved.
    pub trial_friction: Vector,
    /// The velocities of the two points at the step's start (m/s).
    pub velocity: Vector,
    pub friction_velocity: Vector,
}

impl GroundPoint {
    /// A point found this step, on the body `handle` (a foot, `leg`, or the
    /// hull), before the ground has pushed on it: friction acts at
    /// `friction_point` (the contact point, or a ball-jointed pad's centre).
    pub fn found(
        spin: &PadSpin,
        bodies: &RigidBodySet,
        (handle, leg): (RigidBodyHandle, Option<usize>),
        (point, friction_point): (Vector, Vector),
        normal: Vector,
        depth: f64,
    ) -> GroundPoint {
        GroundPoint {
            body: handle,
            leg,
            point,
            friction_point,
            normal,
            depth,
            law: None,
            normal_n: 0.0,
            friction: Vector::ZERO,
            trial_friction: Vector::ZERO,
            velocity: spin.velocity(bodies, handle, point),
            friction_velocity: spin.velocity(bodies, handle, friction_point),
        }
    }
}

/// How a foot's points move: with the foot's own spin in Rapier, or, where
/// a rigid pad's rotation is not Rapier's (the compliant grounds: the
/// foot's rotation locked, its spin inertia the body's), with the body's.
#[derive(Debug, Clone, Copy)]
pub(super) struct PadSpin {
    pub body: RigidBodyHandle,
    pub pads_turn_with_body: bool,
}

impl PadSpin {
    /// The velocity of the vehicle's point `p` on the body `on` (m/s).
    pub fn velocity(&self, bodies: &RigidBodySet, on: RigidBodyHandle, p: Vector) -> Vector {
        let b = &bodies[on];
        if self.pads_turn_with_body && on != self.body {
            b.linvel() + bodies[self.body].angvel().cross(p - b.center_of_mass())
        } else {
            b.velocity_at_point(p)
        }
    }
}

/// The Coulomb element at one point: its force, stiff against the slip of
/// the foot's material point there, held under the cap mu N. `trial` is
/// the last step's force less the spring's answer to this step's slip;
/// the force is its part in the ground's plane, under `limit`, where it
/// slides. A force, not a stretch, is what carries over from step to step,
/// so a spring made softer when another point meets the ground (it shares
/// the body) does not let go of what it holds.
pub(super) fn coulomb(trial: Vector, normal: Vector, limit: f64) -> Vector {
    let tangent = trial - normal * trial.dot(normal);
    let size = tangent.length();
    if size <= limit {
        tangent
    } else {
        tangent * (limit / size)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The element sticks while its spring is under the cap and slides at
    /// it, in the ground's plane: the force is never past mu N, and with no
    /// normal force there is none.
    #[test]
    fn the_coulomb_element_sticks_then_slips_at_the_cap() {
        let n = Vector::Z;
        let f = coulomb(Vector::new(-4.0, 0.0, 3.0), n, 10.0);
        assert_eq!(f, Vector::new(-4.0, 0.0, 0.0));
        let f = coulomb(Vector::new(6.0, -8.0, 0.0), n, 5.0);
        assert!((f - Vector::new(3.0, -4.0, 0.0)).length() < 1e-15, "{f:?}");
        assert_eq!(coulomb(f, n, 0.0).length(), 0.0);
    }
}
