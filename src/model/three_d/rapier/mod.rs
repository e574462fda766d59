//! The 3D landing stepped by Rapier (rapier3d-f64): the booster's body and
//! each foot are Rapier bodies, each strut a Rapier prismatic joint, gravity
//! Rapier's; the strut's force is the project's own spring and damper law
//! and its end stops' (stage 3), applied to the body at the hip and to the
//! foot along the strut each step. The joint's limits sit past the stops,
//! a backstop in Rapier's solver only while a stroke could reach it. On the
//! compliant grounds the joint holds its foot on the strut's axis alone
//! (two rows), a rigid pad turning with the body ([`PadJoints`]).
//!
//! Rapier's collision pipeline finds every contact of the vehicle (the feet
//! as balls, the body as a cylinder) with the ground (a half-space, the
//! heightfield, the rocks). On the compliant grounds (`contact`, `soil`)
//! the ground's own law and Coulomb friction push back ([`contact`]); on
//! the rigid `series` ground Rapier's own contact does, made stiff enough
//! that its softness adds no spring the file does not name. A heightfield
//! is met through the terrain's own queries, whose cost does not grow with
//! the grid's fineness as parry's manifolds' does: each foot's nearest
//! point (`grid_contacts`; on the series ground, a pad under the foot that
//! Rapier's contact solves: `place_pads`) and the hull's line of discs
//! (`hull_grid_contacts`).
//!
//! Each step runs in named stages, as the reduced step's:
//! 1. [`kinematics`](RapierLanding::kinematics): each strut's stroke, rate
//!    and the body's rate at the hip, read from the bodies' poses;
//! 2. [`ground_forces`](RapierLanding::ground_forces): the ground's push and
//!    friction at every contact point;
//! 3. [`strut_forces`](RapierLanding::strut_forces): each law's coefficient
//!    and each device's force, applied along the strut;
//! 4. Rapier's step (joints, native contacts, integration);
//! 5. [`book`](RapierLanding::book): what each leg felt, and each force's
//!    work over the step.

mod contact;
pub mod linkage;

use super::engine::Engine;
use super::ground::Ground;
use super::strut::{StrutForce, StrutSpring};
use super::{Frame, LegFrame, MAX_PHYSICS_STEPS, ThreeDModel, mode_steps};
use crate::damper::device::DeviceState;
use crate::damper::{Damper, DamperLaw, Device, StrutState};
use crate::description::Footpad;
use crate::error::Error;
use crate::metrics::EnergyAudit;
use contact::{GroundPoint, PadSpin, PointKey, PointMemory, coulomb};
use rapier3d_f64::prelude::*;
use smallvec::SmallVec;

/// The friction element's stiffness as h^2 k / m on the lightest mass it
/// moves: its mode at h w = sqrt(2), stable (below 2) and stiff enough that
/// a foot sticking creeps by under a millimetre.
pub(super) const FRICTION_MODE: f64 = 2.0;

/// How far ahead of a touch Rapier reports a contact (m): more than a foot
/// moves in a step at 40 m/s.
const PREDICTION_M: f64 = 0.1;

/// How far past its end stops a strut's joint limits sit (m): the stops are
/// the strut step's own (stage 3, their work booked); Rapier's limits only
/// catch a stroke that got past them.
const BACKSTOP_M: f64 = 0.05;

/// How near its limit (m), beyond what the stroke moves in a step, a
/// strut's joint carries its limit row: a row is a sixth of the joint's
/// solve, and far from its limit it pushes nothing (`arm_backstops`).
const BACKSTOP_ARM_M: f64 = 0.02;

/// Collision groups: the ground's heightfield, and the vehicle, which looks
/// for it with the terrain's own query on the compliant grounds (see
/// `grid_contacts` and `hull_grid_contacts`).
const GRID: Group = Group::GROUP_1;
const VEHICLE: Group = Group::GROUP_2;

/// The group of foot `leg` and of its pad on the series ground's grid (see
/// [`place_pads`]): legs are at most 16, so bits 3 to 18.
fn pad_group(leg: usize) -> Group {
    Group::from_bits_truncate(1 << (2 + leg))
}

/// How far apart along the body's axis the hull meets a heightfield (m) on
/// the compliant grounds: one point per disc of the body this far apart.
const HULL_SAMPLE_M: f64 = 0.25;

/// On a grid with relief, how far apart around the lower half of each of
/// the hull's discs it looks for ground that rises into it off its lowest
/// line (deg: 32 cm of the booster's rim), and how far above the plane
/// under the lowest point that ground must rise to be relief (m).
const HULL_RELIEF_DEG: f64 = 10.0;
const HULL_RELIEF_M: f64 = 1e-3;

/// The feature number of a hull disc's face point (its rim's turns are
/// numbered from 1).
const FACE_FEATURE: u32 = u32::MAX;

/// How near the ground the body's hull comes before Rapier looks for its
/// contacts (m): more than it falls in a step.
const HULL_MARGIN_M: f64 = 1.0;

/// Physics steps per sample on Rapier for a foot of `foot_mass_kg` on a
/// strut of `strut_k` and a ground whose stiffest branch is `ground_k`:
/// one, or as many as the explicit modes need; refused past
/// [`MAX_PHYSICS_STEPS`].
pub fn physics_steps(
    dt_s: f64,
    strut_k: f64,
    ground_k: f64,
    foot_mass_kg: f64,
) -> Result<usize, Error> {
    let omega = ((strut_k + ground_k) / foot_mass_kg).sqrt();
    let steps = match mode_steps(dt_s, omega) {
        Ok(steps) => return Ok(steps),
        Err(steps) => steps,
    };
    use crate::field::number;
    Err(Error::Usage(format!(
        "on the rapier engine the foot's mode on its strut and ground springs (w = {omega:.4e} \
         rad/s, from {} N/m on the {} kg foot) needs {steps:.3e} physics steps per {} s \
         sample; at most {MAX_PHYSICS_STEPS} are allowed: lower ground.stiffness or \
         leg.stiffness_n_per_m, raise gear.foot_mass_kg, lower --dt, or land with \
         --engine reduced (its ground is implicit)",
        number(strut_k + ground_k),
        number(foot_mass_kg),
        number(dt_s),
    )))
}

/// A strut's damper as its step solves it: linear in the rate the step
/// ends with (`d0 + slope u'`), or Bingham's, linear on each piece.
#[derive(Debug, Clone, Copy)]
enum StrutDamper {
    Linear(f64, f64),
    Bingham { c0: f64, yield_n: f64, v_eps: f64 },
}

/// One strut's step as stage 3 solves it.
#[derive(Debug, Clone, Copy)]
struct StrutStep {
    leg: usize,
    /// The law's coefficient this step (N s/m).
    c: f64,
    spring: f64,
    /// The strut's push the step before (N).
    before: f64,
    /// How readily the foot (1 / kg) and the body at the hip give along
    /// the strut.
    foot_mobility: f64,
    body_mobility: f64,
    /// The explicit pushes on the foot along the strut: its weight,
    /// friction, and the ground but at its deepest contact (N).
    explicit: f64,
    /// On the rigid ground, where Rapier's contact stops the foot this
    /// step: the foot's velocity along the ground, which it keeps, and the
    /// ground's normal.
    stopped: Option<(Vector, Vector)>,
    /// The foot's weight along the ground's normal where it is stopped (N,
    /// negative: into the ground).
    weight_in: f64,
    /// The deepest contact's normal and its law at the step's end,
    /// N = push + gain r', r' the foot's rate into the ground.
    ground: Option<(Vector, f64, f64)>,
    deepest: Option<usize>,
    damper: StrutDamper,
    /// The damper's force, the ground's (if in) and the end stop's, once
    /// solved (N).
    solved: (f64, Option<f64>, f64),
    /// The stroke at the step's start and its limit (m).
    stroke: f64,
    limit: f64,
}

impl StrutStep {
    /// The ground's whole push on the foot (N), with the deepest contact's
    /// normal force as solved.
    fn ground_push(&self, points: &[GroundPoint]) -> Vector {
        let mut push = Vector::ZERO;
        for (j, p) in points.iter().enumerate() {
            if p.law.is_none() || p.leg != Some(self.leg) {
                continue;
            }
            let normal = match (Some(j) == self.deepest, self.solved.1) {
                (true, Some(n)) => n,
                _ => p.normal_n,
            };
            push += p.normal * normal + p.friction;
        }
        push
    }

    /// Backward Euler along the strut: the stroke rate u' the step ends
    /// with, from where the body's motion (its last step's acceleration at
    /// the strut, `accel`, and `others`, the other struts' changes) and the
    /// explicit forces leave it; the damper at u', and the ground's push at
    /// the foot's rate in, r' = r + slant (u' - u) less the body's share.
    fn solve(
        &self,
        kin: &LegKinematics,
        accel: Vector,
        others: f64,
        points: &[GroundPoint],
        h: f64,
    ) -> (f64, Option<f64>, f64) {
        if let Some((slide, normal)) = self.stopped {
            // The rigid ground holds the foot only while the strut presses
            // it in: a strut pulling it off harder than its weight (the top
            // stop as the body rises, a damper in rebound) lifts it, and a
            // foot held still there would take the whole body's swing.
            let held = self.solve_on(kin, accel, others, points, h, Some(slide));
            let push = self.spring + held.0 + held.2;
            if push * kin.axis.dot(normal) + self.weight_in <= 0.0 {
                return held;
            }
        }
        self.solve_on(kin, accel, others, points, h, None)
    }

    /// [`Self::solve`] with the foot held by the rigid ground (`hold`: the
    /// slide along it the foot keeps) or free.
    fn solve_on(
        &self,
        kin: &LegKinematics,
        accel: Vector,
        others: f64,
        points: &[GroundPoint],
        h: f64,
        hold: Option<Vector>,
    ) -> (f64, Option<f64>, f64) {
        let a = kin.axis;
        // A foot the rigid ground stops keeps only its slide along it: the
        // stroke rate is the body's less that, and the foot does not give.
        let (u, p) = match hold {
            Some(slide) => ((kin.body_velocity - slide).dot(a), 0.0),
            None => (kin.strut.stroke_rate, self.foot_mobility),
        };
        let q = p + self.body_mobility;
        // The foot pushed up the strut closes it; the body's own change is
        // the strut's, implicitly.
        let free = u + h
            * (accel.dot(a) + others + self.before * self.body_mobility
                - self.spring * q
                - self.explicit * p);
        let ground = self.ground.zip(self.deepest).map(|((n, push, gain), j)| {
            let rate = -(points[j].velocity + accel * h).dot(n);
            (a.dot(n), push, gain, rate)
        });
        let linear = |d0: f64, slope: f64| {
            let alone = (free - h * q * d0) / (1.0 + h * q * slope);
            let Some((s, push, gain, rate)) = ground else {
                return (d0 + slope * alone, None, alone);
            };
            // u' = free - h [s N p + D q], N = push + gain (rate + s (u' - u)).
            let end = (free - h * s * p * (push + gain * (rate - s * u)) - h * q * d0)
                / (1.0 + h * s * s * p * gain + h * q * slope);
            let normal = push + gain * (rate + s * (end - u));
            if normal > 0.0 {
                (d0 + slope * end, Some(normal), end)
            } else {
                // The ground lets go: it does not pull.
                (d0 + slope * alone, Some(0.0), alone)
            }
        };
        // The end stops: where the step would take the stroke past its
        // limit (or past full extension), the stop holds it there, pushing
        // the strut's ends apart (or together) as hard as that takes.
        let stops = |d0: f64, slope: f64| {
            let free_run = linear(d0, slope);
            let next = self.stroke + h * free_run.2;
            let target = if next > self.limit {
                self.limit
            } else if next < 0.0 {
                0.0
            } else {
                return (free_run.0, free_run.1, 0.0, free_run.2);
            };
            let held = (target - self.stroke) / h;
            let (normal, slant) = match ground {
                Some((s, push, gain, rate)) => {
                    (Some((push + gain * (rate + s * (held - u))).max(0.0)), s)
                }
                None => (None, 0.0),
            };
            let damping = d0 + slope * held;
            let stop =
                (free - h * (slant * normal.unwrap_or(0.0) * p + damping * q) - held) / (h * q);
            let pushes = if target > 0.0 { stop > 0.0 } else { stop < 0.0 };
            if pushes {
                (damping, normal, stop, held)
            } else {
                (free_run.0, free_run.1, 0.0, free_run.2)
            }
        };
        let (damping, normal, stop, _) = match self.damper {
            StrutDamper::Linear(d0, slope) => stops(d0, slope),
            StrutDamper::Bingham { c0, yield_n, v_eps } => {
                // On the piece of its law the step ends on: linear about
                // zero rate, c0 v + y sgn v past v_eps.
                let inner = stops(0.0, c0 + yield_n / v_eps);
                if inner.3.abs() <= v_eps {
                    inner
                } else {
                    stops(yield_n * inner.3.signum(), c0)
                }
            }
        };
        (damping, normal, stop)
    }
}

/// Whether the rigid ground, normal `n`, holds a push `f` on a foot
/// without Rapier: pressed in, and inside friction's cone (coefficient `mu`).
fn holds(f: Vector, n: Vector, mu: f64) -> bool {
    let into = -f.dot(n);
    into > 0.0 && (f + n * into).length() <= mu * into
}

/// What touchdown pushes a body with over a step: the force, and its
/// moment about the body's centre of mass (as Rapier sums them).
#[derive(Debug, Clone, Copy, Default)]
struct Load {
    force: Vector,
    torque: Vector,
    com: Vector,
}

impl Load {
    /// Nothing yet, on `body`.
    fn on(body: &RigidBody) -> Load {
        Load {
            com: body.center_of_mass(),
            ..Load::default()
        }
    }

    /// A force `f` at the point `p`.
    fn at(&mut self, f: Vector, p: Vector) {
        if f != Vector::ZERO {
            self.force += f;
            self.torque += (p - self.com).cross(f);
        }
    }
}

/// Where one leg is at the start of a step.
#[derive(Debug, Clone, Copy)]
struct LegKinematics {
    hip: Vector,
    axis: Vector,
    foot: Vector,
    /// The body's velocity where the extended foot would be (m/s).
    body_velocity: Vector,
    strut: StrutState,
}

/// What one leg felt in the last step.
#[derive(Debug, Clone, Copy, Default)]
struct LegStep {
    force: StrutForce,
    normal_n: f64,
    ground_normal: Option<Vector>,
    friction: Vector,
    side_load_n: f64,
    in_contact: bool,
}

/// How each strut's prismatic joint holds its foot.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PadJoints {
    /// On the axis alone where the foot's turning is not Rapier's to
    /// solve (the compliant grounds; a ball-jointed pad): see
    /// [`RapierLanding::new`].
    Fewest,
    /// A rigid pad turning with the body through its joint's five rows
    /// on every ground: the check that [`PadJoints::Fewest`] is the same
    /// mechanics.
    Rotating,
}

/// A landing in progress in a Rapier world.
pub struct RapierLanding<'m> {
    pub model: &'m ThreeDModel,
    world: PhysicsWorld,
    body: RigidBodyHandle,
    hull: ColliderHandle,
    feet: Vec<RigidBodyHandle>,
    foot_colliders: Vec<ColliderHandle>,
    /// Every part of the ground: the base (the plane or the grid), the
    /// rocks, and on the series ground's grid each foot's pad.
    grounds: Vec<ColliderHandle>,
    /// The series ground's grid: a half-space under each foot, tangent to
    /// the grid where the foot meets it (`place_pads`).
    pads: Vec<ColliderHandle>,
    struts: Vec<ImpulseJointHandle>,
    /// The compliant grounds push back by their law; the rigid one through
    /// Rapier's contacts.
    own_ground: bool,
    devices: Vec<Device>,
    /// Each strut's spring: the leg's, or its honeycomb (from its device).
    strut_springs: Vec<StrutSpring>,
    device_states: Vec<DeviceState>,
    kin: Vec<LegKinematics>,
    legs: Vec<LegStep>,
    points: Vec<GroundPoint>,
    memory: Vec<PointMemory>,
    /// What the points that left for good kept of soil's work (J).
    soil_kept_j: f64,
    hull_normal_n: f64,
    audit: EnergyAudit,
    /// Each strut's stroke rate at the step's start, for its books (m/s).
    strut_start_rates: Vec<f64>,
    /// The body's acceleration at each extended foot over the last step
    /// (m/s^2): gravity at touchdown.
    body_accel: Vec<Vector>,
    /// Time since touchdown (s).
    t_s: f64,
    /// The ground's pushes of the last step, for [`Self::contact_forces`].
    applied: Vec<(Option<usize>, f64, Vector)>,
    /// Each foot's velocity at the step's start (m/s).
    foot_start_velocity: Vec<Vector>,
    /// The body's centre of mass, velocity and spin at the step's start,
    /// for the rigid ground's work on the hull.
    body_start: (Vector, Vector, Vector),
    /// Stage 3's workspaces: the struts' steps and, between its sweeps,
    /// each strut's change of push and of the ground's push across it.
    strut_steps: Vec<StrutStep>,
    changes: Vec<(f64, Vector)>,
    /// The ground's push on each foot the step before (N).
    ground_before: Vec<Vector>,
    /// The end stop's push on each foot the rigid ground holds, which the
    /// ground takes without Rapier (N; see `strut_forces`).
    ground_takes: Vec<Vector>,
    /// Whether each strut's joint carries its limit row this step.
    backstops_armed: Vec<bool>,
    /// The step's forces on the body, then on each foot, summed before
    /// they are written.
    loads: Vec<Load>,
    /// Whether a foot turns in Rapier or with the body (see `new`).
    spin: PadSpin,
    /// The body's principal moments of inertia in Rapier, the spin of
    /// pads that turn with it included (kg m^2).
    body_inertia: Vector,
    /// Every joint's limit row in the solver at every step, as stock
    /// (`always_backstopped`: the check that arming them changes nothing).
    always_backstopped: bool,
}

impl<'m> RapierLanding<'m> {
    /// The landing at touchdown, each strut's joint holding its foot with
    /// the fewest rows its ground needs ([`PadJoints::Fewest`]).
    pub fn new(model: &'m ThreeDModel) -> Self {
        Self::with_pad_joints(model, PadJoints::Fewest)
    }

    /// The landing with each strut's joint holding its foot as `joints`
    /// says.
    pub fn with_pad_joints(model: &'m ThreeDModel, joints: PadJoints) -> Self {
        let mut world = PhysicsWorld::new();
        world.gravity = model.gravity();
        let ip = &mut world.integration_parameters;
        ip.dt = model.dt_s / model.substeps as f64;
        ip.num_solver_iterations = 1;
        // No CCD: a foot moves millimetres a step against its 0.3 m radius.
        ip.max_ccd_substeps = 0;
        // Fresh manifolds every step, holding their own impulses.
        ip.contact_recycling = false;
        ip.contact_clustering = false;
        ip.normalized_prediction_distance = PREDICTION_M;
        ip.friction_model = FrictionModel::Coulomb;
        // The rigid ground holds a foot as a stiff, non-bouncing support:
        // at 1,000 Hz a 50 kg foot sees 2e9 N/m, 10^4 times the strut.
        let stiff = SpringCoefficients::new(1000.0, 1.0);
        ip.contact_softness = stiff;
        ip.static_contact_softness = stiff;
        ip.normalized_allowed_linear_error = 1e-6;

        let own_ground = !matches!(model.ground, Ground::Series(_));
        // The compliant grounds' contacts are found, not solved.
        let solver = if own_ground {
            InteractionGroups::none()
        } else {
            InteractionGroups::all()
        };
        // A foot slides on its strut's axis. On the compliant grounds the
        // ground's pushes are touchdown's own, so a rigid pad's turning need
        // not be Rapier's: its rotation is locked, its spin inertia the
        // body's (a sphere's is the same about every axis), and the moment
        // of the ground's push about its centre goes to the body
        // (`strut_forces`), so its joint holds it on the axis alone: two
        // rows, not five (a landing 11% fewer instructions). On the rigid
        // ground Rapier's contact pushes at the contact, on the foot, so a
        // rigid pad there turns with the body through its joint.
        let fewest = joints == PadJoints::Fewest;
        let pads_turn_with_body = fewest && own_ground && model.footpad == Footpad::Rigid;
        let slide_only = (fewest && own_ground) || model.footpad == Footpad::Ball;
        let spin_inertia = if pads_turn_with_body {
            model.foot_spin_inertia() * model.legs() as f64
        } else {
            0.0
        };
        let body_inertia = model.body_inertia + Vector::splat(spin_inertia);
        let pose = model.initial_pose;
        let body = world.bodies.insert(
            RigidBodyBuilder::dynamic()
                .pose(pose)
                .linvel(model.initial_velocity)
                .additional_mass_properties(MassProperties::new(
                    model.body_com,
                    model.body_mass_kg,
                    body_inertia,
                ))
                .gyroscopic_forces_enabled(true)
                .can_sleep(false),
        );
        // On the compliant grounds the vehicle meets a heightfield through
        // the terrain's query, not Rapier's pairs (`grid_contacts`,
        // `hull_grid_contacts`); the series ground's rigid support is
        // Rapier's contact, so there the hull keeps them (the feet meet
        // their pads). Only a foot is in its pad's group: a pad is a
        // half-space, and under a foot in the air it is nowhere the ground is.
        let vehicle_groups = if own_ground {
            InteractionGroups::all()
                .with_memberships(VEHICLE)
                .with_filter(Group::ALL - GRID)
        } else {
            InteractionGroups::all().with_memberships(VEHICLE)
        };
        // parry's cylinder stands on its y axis: turned onto the body's z,
        // its base on the hip plane.
        let hull = world.colliders.insert_with_parent(
            ColliderBuilder::cylinder(0.5 * model.body_height_m, model.body_radius_m)
                .position(Pose::from_parts(
                    Vector::Z * (0.5 * model.body_height_m),
                    Rotation::from_rotation_arc(Vector::Y, Vector::Z),
                ))
                .density(0.0)
                .friction(model.ground.mu())
                .restitution(0.0)
                .collision_groups(vehicle_groups)
                .solver_groups(solver),
            body,
            &mut world.bodies,
        );
        let ground_body = world.bodies.insert(RigidBodyBuilder::fixed());
        let mut grounds = Vec::new();
        let mut shapes = model.terrain.shapes();
        if let (false, super::ground::Base::Heightfield(grid)) = (own_ground, &model.terrain.base) {
            // Only the hull pairs with the grid on the rigid ground (the feet
            // meet their pads), through a copy no finer than the shipped grids.
            shapes[0] = grid.hull_shape();
        }
        for (shape, at) in shapes {
            // The first shape is the base: a heightfield's is in its group.
            let groups = match (grounds.is_empty(), &model.terrain.base) {
                (true, super::ground::Base::Heightfield(_)) => {
                    InteractionGroups::all().with_memberships(GRID)
                }
                _ => InteractionGroups::all(),
            };
            grounds.push(
                world.colliders.insert_with_parent(
                    ColliderBuilder::new(shape)
                        .position(at)
                        .friction(model.ground.mu())
                        .restitution(0.0)
                        .collision_groups(groups),
                    ground_body,
                    &mut world.bodies,
                ),
            );
        }
        // The series ground's rigid support on a grid: a pad under each
        // foot, its own (`place_pads`), and the feet do not pair with the grid.
        let padded =
            !own_ground && matches!(model.terrain.base, super::ground::Base::Heightfield(_));
        let pads: Vec<ColliderHandle> = (0..if padded { model.legs() } else { 0 })
            .map(|leg| {
                world.colliders.insert(
                    ColliderBuilder::new(SharedShape::halfspace(Vector::Z))
                        .friction(model.ground.mu())
                        .restitution(0.0)
                        .collision_groups(InteractionGroups::new(
                            pad_group(leg),
                            pad_group(leg),
                            InteractionTestMode::And,
                        )),
                )
            })
            .collect();
        let foot_groups = |leg: usize| match padded {
            true => InteractionGroups::all()
                .with_memberships(VEHICLE | pad_group(leg))
                .with_filter(Group::ALL - GRID),
            false => vehicle_groups,
        };
        let foot_inertia = 0.4 * model.foot_mass_kg * model.foot_radius_m.powi(2);
        let mut feet = Vec::new();
        let mut foot_colliders = Vec::new();
        let mut struts = Vec::new();
        for s in &model.struts {
            let mut foot = RigidBodyBuilder::dynamic()
                .pose(Pose::from_parts(
                    pose.transform_point(s.extended_foot),
                    pose.rotation,
                ))
                .linvel(model.initial_velocity)
                .additional_mass_properties(MassProperties::new(
                    Vector::ZERO,
                    model.foot_mass_kg,
                    Vector::splat(foot_inertia),
                ))
                .can_sleep(false);
            if slide_only {
                // A ball-jointed pad tilts on the strut's end to sit flat;
                // it does not roll. Free to turn, the ball Rapier meets the
                // ground with rolled: on the rigid ground's contact, whose
                // friction acts at the contact, the booster ran 617 m down
                // an 8 deg slope on its four pads (the reduced step: 3.9 m).
                // A rigid pad on the compliant grounds turns with the body.
                foot = foot.lock_rotations();
            }
            let foot = world.bodies.insert(foot);
            foot_colliders.push(
                world.colliders.insert_with_parent(
                    ColliderBuilder::ball(model.foot_radius_m)
                        .density(0.0)
                        .friction(model.ground.mu())
                        .restitution(0.0)
                        .solver_groups(solver)
                        .collision_groups(foot_groups(feet.len())),
                    foot,
                    &mut world.bodies,
                ),
            );
            // The strut: the foot slides on the axis through the extended
            // foot, compressing toward the hip down to the stroke limit.
            let mut joint = PrismaticJointBuilder::new(s.axis)
                .local_anchor1(s.extended_foot)
                .local_anchor2(Vector::ZERO)
                .limits([-model.stroke_limit_m - BACKSTOP_M, BACKSTOP_M])
                .contacts_enabled(false)
                .build()
                .data;
            // At full extension the top limit is BACKSTOP_M away; armed
            // from the first step if a stroke could reach it.
            joint.limit_axes = JointAxesMask::empty();
            if slide_only {
                // On the axis alone: a ball-jointed pad turns freely on the
                // strut's end; a rigid one's turn is the body's (above).
                joint.locked_axes = JointAxesMask::LIN_Y | JointAxesMask::LIN_Z;
            }
            struts.push(world.impulse_joints.insert(body, foot, joint, true));
            feet.push(foot);
        }
        place_pads(&mut world, &pads, &feet, model);
        // A step of no length applies the changes and finds the contacts
        // of the touchdown pose.
        let h = world.integration_parameters.dt;
        world.integration_parameters.dt = 0.0;
        world.step();
        world.integration_parameters.dt = h;
        let n = model.legs();
        let mut landing = RapierLanding {
            model,
            world,
            body,
            hull,
            feet,
            foot_colliders,
            grounds: grounds.iter().chain(&pads).copied().collect(),
            pads,
            struts,
            own_ground,
            devices: vec![Device::Viscous; n],
            strut_springs: vec![StrutSpring::Linear(model.strut_stiffness_n_per_m); n],
            device_states: vec![DeviceState::default(); n],
            kin: Vec::with_capacity(n),
            legs: vec![LegStep::default(); n],
            points: Vec::new(),
            memory: Vec::new(),
            soil_kept_j: 0.0,
            hull_normal_n: 0.0,
            audit: EnergyAudit::default(),
            strut_start_rates: vec![0.0; n],
            body_accel: vec![model.gravity(); n],
            strut_steps: Vec::with_capacity(n),
            changes: Vec::with_capacity(n),
            foot_start_velocity: vec![Vector::ZERO; n],
            body_start: (Vector::ZERO, Vector::ZERO, Vector::ZERO),
            applied: Vec::new(),
            t_s: 0.0,
            ground_before: vec![Vector::ZERO; n],
            ground_takes: vec![Vector::ZERO; n],
            backstops_armed: vec![false; n],
            loads: vec![Load::default(); n + 1],
            always_backstopped: false,
            spin: PadSpin {
                body,
                pads_turn_with_body,
            },
            body_inertia,
        };
        landing.kinematics();
        landing.find_contacts();
        landing
    }

    /// Every contact point the ground pushed on in the last step: which
    /// leg's foot (none: the hull), the normal force (N) and friction (N).
    pub fn contact_forces(&self) -> &[(Option<usize>, f64, Vector)] {
        &self.applied
    }

    /// The same landing with every strut's joint limits in Rapier's solver
    /// at every step, rather than only near them: the same bits, or
    /// [`BACKSTOP_ARM_M`] is too short.
    pub fn always_backstopped(mut self) -> Self {
        self.always_backstopped = true;
        self
    }

    /// How many struts' joint limits are in Rapier's solver this step.
    pub fn armed_backstops(&self) -> usize {
        self.backstops_armed.iter().filter(|a| **a).count()
    }

    /// The whole vehicle's linear momentum, body and feet (kg m/s).
    pub fn momentum(&self) -> Vector {
        std::iter::once(&self.body)
            .chain(&self.feet)
            .map(|h| {
                let b = &self.world.bodies[*h];
                b.linvel() * b.mass()
            })
            .sum()
    }

    /// The booster's body in the world.
    fn body(&self) -> &RigidBody {
        &self.world.bodies[self.body]
    }

    /// The body's centre of mass, and its inverse inertia in the world frame
    /// (R I^-1 R^T, applied to a vector): formed once, as stage 3 applies
    /// it some thirty times a step.
    fn body_inertia(&self) -> (Vector, impl Fn(Vector) -> Vector + use<>) {
        use rapier3d_f64::math::Matrix;
        let body = self.body();
        let (com, rotation) = (body.center_of_mass(), body.position().rotation);
        let r = Matrix::from_quat(rotation);
        let inverse = r * Matrix::from_diagonal(self.body_inertia.recip()) * r.transpose();
        (com, move |x: Vector| inverse * x)
    }

    /// Stage 1: each strut's stroke and rates, from the bodies' poses: the
    /// foot's distance back up the axis from the extended foot, and the
    /// two ends' velocities along it.
    fn kinematics(&mut self) {
        let body = &self.world.bodies[self.body];
        let pose = *body.position();
        self.kin.clear();
        for (s, f) in self.model.struts.iter().zip(&self.feet) {
            let foot = &self.world.bodies[*f];
            let axis = pose.rotation * s.axis;
            let extended = pose.transform_point(s.extended_foot);
            let hip = pose.transform_point(s.hip);
            let centre = foot.translation();
            let body_velocity = body.velocity_at_point(extended);
            self.kin.push(LegKinematics {
                hip,
                axis,
                foot: centre,
                body_velocity,
                strut: StrutState {
                    stroke: (extended - centre).dot(axis),
                    stroke_rate: (body_velocity - foot.linvel()).dot(axis),
                    body_rate: body.velocity_at_point(hip).dot(axis),
                },
            });
        }
    }

    /// Every contact point of the vehicle with the ground, at the pose the
    /// next step starts from, from Rapier's manifolds; each with its
    /// memory (`memory[j]` is `points[j]`'s).
    fn find_contacts(&mut self) {
        let m = self.model;
        self.points.clear();
        let mut before = std::mem::take(&mut self.memory);
        let bodies = &self.world.bodies;
        for &ground in &self.grounds {
            let ground_pose = *self.world.colliders[ground].position();
            for pair in self.world.narrow_phase.contact_pairs_with(ground) {
                let PairContacts::Rigid(contacts) = &pair.contacts else {
                    continue;
                };
                let ground_first = pair.collider1 == ground;
                let vehicle = if ground_first {
                    pair.collider2
                } else {
                    pair.collider1
                };
                let leg = self.foot_colliders.iter().position(|c| *c == vehicle);
                let collider = &self.world.colliders[vehicle];
                let (Some(owner), true) =
                    (collider.parent(), leg.is_some() || vehicle == self.hull)
                else {
                    continue;
                };
                let vehicle_pose = *collider.position();
                let first = self.points.len();
                for manifold in &contacts.manifolds {
                    let local_n = if ground_first {
                        manifold.local_n1
                    } else {
                        manifold.local_n2
                    };
                    // The normal out of the ground, toward the vehicle.
                    let normal = (ground_pose.rotation * local_n).normalize();
                    for c in &manifold.points {
                        let (on_ground, on_vehicle, fids) = if ground_first {
                            (c.local_p1, c.local_p2, (c.fid1, c.fid2))
                        } else {
                            (c.local_p2, c.local_p1, (c.fid2, c.fid1))
                        };
                        let ground_point = ground_pose.transform_point(on_ground);
                        // A ball's point nearest the ground is exact at
                        // any pose; the hull's rides with the body.
                        let point = match leg {
                            Some(i) => self.kin[i].foot - normal * m.foot_radius_m,
                            None => vehicle_pose.transform_point(on_vehicle),
                        };
                        let depth = (ground_point - point).dot(normal);
                        // A foot is a ball: one contact on each part of the
                        // ground, its deepest (two triangles of a
                        // heightfield under it are one surface); the hull
                        // keeps every point.
                        if leg.is_some() && self.points.len() > first {
                            if depth <= self.points[first].depth {
                                continue;
                            }
                            self.points.truncate(first);
                            before.push(self.memory.pop().expect("a memory per point"));
                        }
                        let friction_point = match (leg, m.footpad) {
                            (Some(i), Footpad::Ball) => self.kin[i].foot,
                            _ => point,
                        };
                        let key = PointKey {
                            vehicle,
                            ground,
                            feature: match leg {
                                Some(_) => (0, 0),
                                None => (fids.0.0, fids.1.0),
                            },
                        };
                        self.memory.push(PointMemory::recalled(&mut before, key));
                        self.points.push(GroundPoint::found(
                            &self.spin,
                            bodies,
                            (owner, leg),
                            (point, friction_point),
                            normal,
                            depth,
                        ));
                    }
                }
            }
        }
        self.grid_contacts(&mut before);
        self.hull_grid_contacts(&mut before);
        // A point gone from the manifolds has left the ground: what soil
        // kept of it is booked, and it starts afresh if it comes back.
        self.soil_kept_j += before
            .iter()
            .map(|p| m.ground.kept_j(p.deepest))
            .sum::<f64>();
    }

    /// The hull's collider takes part in Rapier's collision pipeline only
    /// while the body is within a metre of the ground (a cylinder against
    /// the ground is a support-map query, a sixth of a step's cost):
    /// switched when that changes.
    fn hull_near_ground(&mut self) {
        let m = self.model;
        let pose = *self.body().position();
        let axis = pose.rotation * Vector::Z;
        let rim = |at: f64| {
            m.terrain
                .disc_clearance(
                    pose.translation + axis * at,
                    axis,
                    m.body_radius_m,
                    HULL_MARGIN_M,
                )
                .unwrap_or(0.0)
        };
        let near = rim(0.0).min(rim(m.body_height_m)) < HULL_MARGIN_M;
        // Read first: a mutable access marks the collider changed, and
        // Rapier's narrow phase then redoes its pairs.
        if self.world.colliders[self.hull].is_enabled() != near {
            self.world.colliders[self.hull].set_enabled(near);
        }
    }

    /// Each foot's contact with a heightfield on the compliant grounds, from
    /// the terrain's own nearest-point query (the grid's min/max pyramid, as
    /// the reduced step has it): the feet are not paired with the grid, as
    /// parry's ball-heightfield manifold visits every triangle under the
    /// foot's box, (2 r / spacing)^2 of them, so a fine grid cost seconds a
    /// simulated second; the query's cost does not grow so. The series
    /// ground's feet meet the grid through their pads instead (its rigid
    /// support is Rapier's contact: `place_pads`), placed by the same query.
    fn grid_contacts(&mut self, before: &mut Vec<PointMemory>) {
        let m = self.model;
        let super::ground::Base::Heightfield(grid) = &m.terrain.base else {
            return;
        };
        if !self.own_ground {
            return;
        }
        let ground = self.grounds[0];
        for i in 0..self.kin.len() {
            let foot = self.kin[i].foot;
            if !grid.covers(foot) {
                continue;
            }
            let reach = m.reach_m(self.world.bodies[self.feet[i]].linvel().length());
            let touch = grid.touch(foot, m.foot_radius_m, reach);
            if touch.depth <= -reach {
                continue;
            }
            let friction_point = match m.footpad {
                Footpad::Ball => foot,
                Footpad::Rigid => touch.point,
            };
            let key = PointKey {
                vehicle: self.foot_colliders[i],
                ground,
                feature: (0, 0),
            };
            self.memory.push(PointMemory::recalled(before, key));
            self.points.push(GroundPoint::found(
                &self.spin,
                &self.world.bodies,
                (self.feet[i], Some(i)),
                (touch.point, friction_point),
                touch.normal,
                touch.depth,
            ));
        }
    }

    /// The hull's contacts with a heightfield on the compliant grounds,
    /// from the grid's own triangles rather than Rapier's pairs: parry's
    /// cylinder-heightfield manifold visits every triangle under the hull's
    /// box, a lying booster's 12 m by 4 m or more, so a 6 s tip-over took
    /// 21 s on a 25 cm grid and 143 s on a 10 cm one (0.17 s on a plane).
    /// The hull is taken as discs [`HULL_SAMPLE_M`] apart along its axis,
    /// each meeting the ground at its rim's point lowest along the ground's
    /// normal there (found from the triangle under the point lowest
    /// straight down, then once more from the triangle under that, which
    /// is exact on a plane or a ramp): the hull's line of contact when it
    /// lies, its rim's lowest point when it comes down on its base, at a
    /// cost that does not grow with the grid's fineness. On a grid that is
    /// not one plane, each disc also looks round the lower half of its rim
    /// for relief that rises into the hull off that line (a ridge against
    /// its side): a point wherever the ground rises above the plane it has
    /// under the lowest point, and into the rim; the end whose face faces
    /// down also meets the grid's vertex furthest into that face
    /// (`HeightMap::under_disc`: a boulder under the base).
    fn hull_grid_contacts(&mut self, before: &mut Vec<PointMemory>) {
        let m = self.model;
        let super::ground::Base::Heightfield(grid) = &m.terrain.base else {
            return;
        };
        if !self.own_ground || !self.world.colliders[self.hull].is_enabled() {
            return;
        }
        let ground = self.grounds[0];
        let pose = *self.body().position();
        let axis = pose.rotation * Vector::Z;
        let (r, length) = (m.body_radius_m, m.body_height_m);
        // The point of the disc at `centre` lowest along -n, and the ground
        // under it: its height and normal.
        let lowest = |centre: Vector, n: Vector| {
            let p = super::ground::disc_lowest(centre, axis, r, -n);
            grid.surface_at(p.x, p.y).map(|(z, normal)| (p, z, normal))
        };
        let discs = (length / HULL_SAMPLE_M).ceil() as usize + 1;
        // The turns round the rim from the lowest point, either way, to a
        // quarter turn: -1, 1, -2, 2, ... times HULL_RELIEF_DEG; none on a
        // grid that is one plane, where the lowest line is all that meets it.
        let steps = if grid.is_planar() {
            0
        } else {
            (90.0 / HULL_RELIEF_DEG).round() as u32
        };
        let turns: SmallVec<[(f64, f64); 18]> = (1..=2 * steps)
            .map(|arc| {
                let side = if arc % 2 == 0 { 1.0 } else { -1.0 };
                (side * HULL_RELIEF_DEG * arc.div_ceil(2) as f64)
                    .to_radians()
                    .sin_cos()
            })
            .collect();
        let top = grid.top_m();
        let mut found = |k: usize, arc: u32, point: Vector, normal: Vector, depth: f64| {
            let key = PointKey {
                vehicle: self.hull,
                ground,
                feature: (k as u32, arc),
            };
            self.memory.push(PointMemory::recalled(before, key));
            self.points.push(GroundPoint::found(
                &self.spin,
                &self.world.bodies,
                (self.body, None),
                (point, point),
                normal,
                depth,
            ));
        };
        for k in 0..discs {
            let centre = pose.translation + axis * (length * k as f64 / (discs - 1) as f64);
            let Some((_, _, n)) = lowest(centre, Vector::Z) else {
                continue;
            };
            let Some((point, z, normal)) = lowest(centre, n) else {
                continue;
            };
            let depth = (z - point.z) * normal.z;
            if depth > 0.0 {
                found(k, 0, point, normal, depth);
            }
            if turns.is_empty() {
                continue;
            }
            // Relief off the lowest line: the lower half of the disc's rim
            // every HULL_RELIEF_DEG, wherever the ground there rises above
            // the plane it has under the lowest point (a ridge against the
            // hull's side, a rock beside its line) and into the hull.
            let down = (point - centre) / r;
            let across = axis.cross(down);
            let plane = |p: Vector| {
                z - (normal.x * (p.x - point.x) + normal.y * (p.y - point.y)) / normal.z
            };
            // Relief under the face that faces down (the base's, upright):
            // the vertex furthest into it, off the plane under the lowest
            // point (a boulder under the base's centre), pushing along the
            // face's normal.
            let facing = if k == 0 { axis.z } else { -axis.z };
            if (k == 0 || k == discs - 1)
                && facing > 0.0
                && let Some((q, gap)) = grid.under_disc(centre, axis, r, 0.0)
                && q.z - gap - plane(q) > HULL_RELIEF_M
            {
                found(k, FACE_FEATURE, q, axis * axis.z.signum(), -gap * facing);
            }
            for (arc, &(sin, cos)) in (1..).zip(&turns) {
                let p = centre + (down * cos + across * sin) * r;
                // Above the grid's highest point, the rim meets nothing.
                if p.z > top {
                    continue;
                }
                let Some((z_p, n_p)) = grid.surface_at(p.x, p.y) else {
                    continue;
                };
                let depth = (z_p - p.z) * n_p.z;
                if z_p - plane(p) > HULL_RELIEF_M && depth > 0.0 {
                    found(k, arc, p, n_p, depth);
                }
            }
        }
    }

    /// The lightest mass the friction element at a point moves, along the
    /// worst tangent (kg): a foot moves alone along its strut's share of
    /// the ground plane; across the strut it moves the body, which turns
    /// about its centre of mass and which every point in the ground pushes
    /// on at once (`sharing` of them), so each spring gets its share.
    fn friction_mass(&self, p: &GroundPoint, sharing: usize) -> f64 {
        let m = self.model;
        let r = p.point - self.body().center_of_mass();
        let lightest = self.body_inertia.min_element();
        let body = sharing as f64 * (1.0 / m.body_mass_kg + r.length_squared() / lightest);
        let foot = match p.leg {
            Some(i) => (1.0 - self.kin[i].axis.dot(p.normal).powi(2)) / m.foot_mass_kg,
            None => 0.0,
        };
        1.0 / (foot + body)
    }

    /// Stage 2: the ground's law and friction at every contact point, at
    /// the step's start; the hull's applied. A foot's deepest contact is
    /// solved with its strut in stage 3.
    fn ground_forces(&mut self, h: f64) {
        if !self.own_ground {
            return;
        }
        let m = self.model;
        let mu = m.ground.mu();
        let in_ground = |p: &GroundPoint| {
            let rate = -p.velocity.dot(p.normal);
            p.depth > 0.0 || (p.leg.is_some() && p.depth + h * rate > 0.0)
        };
        let sharing = self.points.iter().filter(|p| in_ground(p)).count();
        let (com, inverse_inertia) = self.body_inertia();
        // The hull meets each part of the ground as one contact, as a foot
        // does: its law at the deepest point, not at each of its points (a
        // grid gives a point or two per triangle under it, a plane two).
        // The law's spring is shared among the points in proportion to
        // depth squared and its damping to depth, so the push is the law's
        // at the deepest depth and the depth-weighted rate, acting at the
        // points' depth-weighted centre, whatever the grid; a point coming
        // in at depth 0 takes no share, so it is continuous as points come
        // and go. Per part of the ground the hull is in: (its handle, the
        // deepest, the sum and the sum of squares of the depths); empty,
        // and unallocated, while the hull is clear.
        let mut hull_depths: Vec<(ColliderHandle, f64, f64, f64)> = Vec::new();
        for (p, memory) in self.points.iter().zip(&self.memory) {
            if p.leg.is_some() || p.depth <= 0.0 {
                continue;
            }
            let d = p.depth;
            match hull_depths.iter_mut().find(|g| g.0 == memory.key.ground) {
                Some((_, deepest, sum, squares)) => {
                    *deepest = f64::max(*deepest, d);
                    *sum += d;
                    *squares += d * d;
                }
                None => hull_depths.push((memory.key.ground, f64::max(0.0, d), d, d * d)),
            }
        }
        for j in 0..self.points.len() {
            let p = self.points[j];
            // In the ground by the step's end: a foot solved with its strut
            // meets the ground within the step it reaches it in.
            if !in_ground(&p) {
                self.memory[j].friction = Vector::ZERO;
                continue;
            }
            let rate = -p.velocity.dot(p.normal);
            let deepest = self.memory[j].deepest.max(p.depth);
            self.memory[j].deepest = deepest;
            // Short of the ground, the law it meets (soil's loading branch
            // where it is virgin), at the depth to go.
            let (law, d) = m.ground.law_at(p.depth.max(0.0), deepest);
            let d = d + p.depth.min(0.0);
            let normal = match p.leg {
                // A foot's is solved with its strut (stage 3); this is its
                // estimate at the step's start, for friction's cap.
                Some(_) => law.force(d, rate),
                // The hull's is linearly implicit in the body's give at the
                // point along the normal, shared with the other points on
                // the ground: the ground's damping, sized for a foot, is
                // past what an explicit force holds on the body's swing.
                None if d > 0.0 => {
                    let (spring, damping) = hull_depths
                        .iter()
                        .filter(|_| p.depth > 0.0)
                        .find(|g| g.0 == self.memory[j].key.ground)
                        .map_or((1.0, 1.0), |&(_, deepest, sum, squares)| {
                            (p.depth * deepest / squares, p.depth / sum)
                        });
                    let r = p.point - com;
                    let turn = r.cross(p.normal);
                    let give =
                        sharing as f64 * (1.0 / m.body_mass_kg + turn.dot(inverse_inertia(turn)));
                    let stiffness = spring * law.stiffness_n_per_m;
                    let gain = damping * law.damping_ns_per_m + h * stiffness;
                    ((stiffness * d + gain * rate) / (1.0 + h * gain * give)).max(0.0)
                }
                None => 0.0,
            };
            // The element's spring answers the material point's slip over
            // this step, at the velocity it starts with (from rest on a new
            // contact: sliding from its first step).
            let stiffness = FRICTION_MODE * self.friction_mass(&p, sharing) / (h * h);
            let trial = self.memory[j].friction - p.friction_velocity * (stiffness * h);
            let friction = coulomb(trial, p.normal, mu * normal);
            self.memory[j].friction = friction;
            let point = &mut self.points[j];
            point.law = Some((law, d));
            point.normal_n = normal;
            point.friction = friction;
            point.trial_friction = trial;
            if p.leg.is_none() {
                let body = &mut self.loads[0];
                body.at(p.normal * normal, p.point);
                body.at(friction, p.friction_point);
            }
        }
    }

    /// Stage 3: each law's coefficient from its strut's state at the step's
    /// start and each device's force, applied along the strut, equal and
    /// opposite at the hip and the foot; with the ground under the foot.
    ///
    /// The damper and the ground's push on the foot are implicit along the
    /// strut: the forces at the rates the step ends with, once the step's
    /// other forces (the spring, friction) have acted on the foot and the
    /// body at the hip, as backward Euler has it for the strut alone: two
    /// unknowns, the stroke rate and the foot's rate into the ground, tied
    /// by the strut's slant to the ground. A viscous damper's c / m_foot is
    /// ~1,000/s, and the ground's damping ~400/s, past what an explicit
    /// force holds accurately at 1 ms; and every strut's force is settled
    /// before Rapier's solver visits the joints, so none depends on the
    /// order it visits them in (a joint motor would: 5e-4 between mirror
    /// legs). Bingham's force is solved on the piece of its law the step
    /// ends on; a hysteretic device's is its force at the step's middle,
    /// held (as in the reduced step).
    fn strut_forces(&mut self, laws: &mut [Damper], h: f64) {
        let m = self.model;
        let mu = m.ground.mu();
        let (com, inverse_inertia) = self.body_inertia();
        let mut struts = std::mem::take(&mut self.strut_steps);
        let mut changes = std::mem::take(&mut self.changes);
        struts.clear();
        for (i, law) in laws.iter_mut().enumerate() {
            let kin = self.kin[i];
            // A foot the rigid ground holds this step: Rapier's contact
            // stops it going in.
            let stopped = if self.own_ground {
                None
            } else {
                self.points
                    .iter()
                    .find(|p| p.leg == Some(i) && p.depth - h * p.velocity.dot(p.normal) > 0.0)
                    .map(|p| {
                        let v = self.world.bodies[self.feet[i]].linvel();
                        (v - p.normal * v.dot(p.normal).min(0.0), p.normal)
                    })
            };
            // The foot's deepest contact, solved with the strut; the rest of
            // the ground's push on it is explicit.
            let deepest = (0..self.points.len())
                .filter(|&j| self.points[j].leg == Some(i) && self.points[j].law.is_some())
                .max_by(|&x, &y| self.points[x].depth.total_cmp(&self.points[y].depth));
            // The foot's weight, friction, and the ground but at its deepest.
            let explicit: Vector = (0..self.points.len())
                .filter(|&j| self.points[j].leg == Some(i))
                .map(|j| {
                    let p = &self.points[j];
                    let normal = if Some(j) == deepest { 0.0 } else { p.normal_n };
                    p.friction + p.normal * normal
                })
                .sum::<Vector>()
                + m.gravity() * m.foot_mass_kg;
            let c = law.coefficient(&kin.strut);
            let u = kin.strut.stroke_rate;
            self.audit.damper_j += self.strut_springs[i].settle(kin.strut.stroke);
            let spring = self.strut_springs[i];
            let damper = match self.devices[i] {
                Device::Crush(c) => {
                    let bearing = c.bearing(spring.force_n(kin.strut.stroke));
                    StrutDamper::Bingham {
                        c0: 0.0,
                        yield_n: bearing.yield_force(1.0),
                        v_eps: bearing.v_eps,
                    }
                }
                Device::Viscous => StrutDamper::Linear(0.0, c),
                Device::Bingham(b) => StrutDamper::Bingham {
                    c0: b.c0,
                    yield_n: b.yield_force(c),
                    v_eps: b.v_eps,
                },
                device => {
                    let (force, next) = device.step_force(c, u, self.device_states[i], h, u);
                    self.device_states[i] = next;
                    StrutDamper::Linear(force.force_n, 0.0)
                }
            };
            let a = kin.axis;
            let lever = (kin.hip - com).cross(a);
            struts.push(StrutStep {
                leg: i,
                c,
                spring: spring.force_n(kin.strut.stroke),
                before: self.legs[i].force.axial_n(),
                foot_mobility: 1.0 / m.foot_mass_kg,
                weight_in: stopped.map_or(0.0, |(_, n)| (m.gravity() * m.foot_mass_kg).dot(n)),
                stopped,
                body_mobility: 1.0 / m.body_mass_kg + lever.dot(inverse_inertia(lever)),
                explicit: explicit.dot(a),
                ground: deepest.map(|j| {
                    let p = &self.points[j];
                    let (law, d) = p.law.expect("a contact in the ground has its law");
                    (
                        p.normal,
                        law.stiffness_n_per_m * d,
                        law.damping_ns_per_m + h * law.stiffness_n_per_m,
                    )
                }),
                deepest,
                damper,
                solved: (0.0, None, 0.0),
                stroke: kin.strut.stroke,
                limit: m.stroke_limit_m,
            });
        }
        // Two sweeps, every strut at once (no order, so no leg first): the
        // first takes the body to move on as over the last step but for
        // each strut's own change; the second adds what the others' changes
        // do to the body at each strut: their pushes, and the ground's
        // pushes across their struts, which their joints hand to the body.
        for sweep in 0..2 {
            changes.clear();
            changes.extend(struts.iter().enumerate().map(|(j, s)| {
                let a = self.kin[j].axis;
                let ground = s.ground_push(&self.points) - self.ground_before[j];
                let push = s.spring + s.solved.0 + s.solved.2;
                (push - s.before, ground - a * ground.dot(a))
            }));
            // The body's answer at strut i to a push F at a point r (from
            // the centre of mass) is a_i . F / M + (r_i x a_i) . I^-1 (r x
            // F), linear in F: so every change's force and moment are
            // summed once, and each strut's own push taken back out. A
            // strut's push is -dF a_j at its hip, the ground's across it at
            // its foot.
            let own = |j: usize| {
                let f = -self.kin[j].axis * changes[j].0;
                (f, (self.kin[j].hip - com).cross(f))
            };
            let (mut force, mut moment) = (Vector::ZERO, Vector::ZERO);
            if sweep == 1 {
                for (j, &(_, across)) in changes.iter().enumerate() {
                    let (f, r_x_f) = own(j);
                    force += f + across;
                    moment += r_x_f + (self.kin[j].foot - com).cross(across);
                }
            }
            let spin = inverse_inertia(moment);
            for (i, s) in struts.iter_mut().enumerate() {
                let kin = &self.kin[i];
                let at = (kin.hip - com).cross(kin.axis);
                let others = if sweep == 0 {
                    0.0
                } else {
                    let (f, r_x_f) = own(i);
                    kin.axis.dot(force - f) / m.body_mass_kg + at.dot(spin - inverse_inertia(r_x_f))
                };
                s.solved = s.solve(kin, self.body_accel[i], others, &self.points, h);
            }
        }
        for (i, st) in struts.iter().enumerate() {
            let kin = self.kin[i];
            let (damping, normal, stop) = st.solved;
            self.legs[i].force = StrutForce {
                c_ns_per_m: st.c,
                spring_n: st.spring,
                damping_n: damping,
                end_stop_n: stop,
            };
            self.strut_start_rates[i] = kin.strut.stroke_rate;
            let push = kin.axis * self.legs[i].force.axial_n();
            self.loads[0].at(-push, kin.hip);
            // A foot the rigid ground holds (pressed in, the stop's push in
            // friction's cone) passes its end stop's push straight to the
            // ground: a strut bottoming is an impulse of tens of MN on the
            // 50 kg foot, which Rapier's one solver pass does not cancel
            // through the contact and the joint together (the booster tilted
            // 40 deg, bottoming at 4 m/s on a 12 deg rigid slope, was thrown
            // up at 53 m/s). Held, the foot does not move under it but for
            // its slide; the ground's answer joins the leg's reported loads
            // and its books (`book_rigid_ground`).
            let stop = kin.axis * st.solved.2;
            self.ground_takes[i] = match st.stopped {
                Some((_, n)) if st.solved.2 != 0.0 && holds(stop, n, mu) => stop,
                _ => Vector::ZERO,
            };
            self.loads[1 + i].force += push - self.ground_takes[i];
            if let (Some(j), Some(normal)) = (st.deepest, normal) {
                // Friction is held to the normal force the step applies.
                let p = &mut self.points[j];
                p.normal_n = normal;
                p.friction = coulomb(p.trial_friction, p.normal, mu * normal);
                self.memory[j].friction = p.friction;
            }
            for p in self
                .points
                .iter()
                .filter(|p| p.leg == Some(i) && p.law.is_some())
            {
                let normal = p.normal * p.normal_n;
                if self.spin.pads_turn_with_body {
                    // The foot does not turn in Rapier: the push's moment
                    // about its centre goes to the body it turns with.
                    let moment = (p.point - kin.foot).cross(normal)
                        + (p.friction_point - kin.foot).cross(p.friction);
                    self.loads[1 + i].force += normal + p.friction;
                    self.loads[0].torque += moment;
                } else {
                    let foot = &mut self.loads[1 + i];
                    foot.at(normal, p.point);
                    foot.at(p.friction, p.friction_point);
                }
            }
            self.ground_before[i] = st.ground_push(&self.points);
        }
        self.strut_steps = struts;
        self.changes = changes;
    }

    /// Each strut's joint limits (its backstops) in Rapier's solver only
    /// while the stroke could reach one within the step, give or take
    /// [`BACKSTOP_ARM_M`]: the strut's own end stops hold it BACKSTOP_M
    /// short of them, so a limit row elsewhere adds nothing but its solve
    /// (a sixth of the joint's rows: 4% of a landing). Switching a joint's
    /// row re-assembles Rapier's joints for one step; a landing does so a
    /// few times, at its bottoming or none.
    fn arm_backstops(&mut self, h: f64) {
        let limit = self.model.stroke_limit_m;
        for (i, kin) in self.kin.iter().enumerate() {
            let stroke = kin.strut.stroke;
            let clear = (limit + BACKSTOP_M - stroke).min(stroke + BACKSTOP_M);
            let armed = self.always_backstopped
                || clear <= kin.strut.stroke_rate.abs() * h + BACKSTOP_ARM_M;
            if armed != self.backstops_armed[i] {
                self.backstops_armed[i] = armed;
                let joint = self
                    .world
                    .impulse_joints
                    .get_mut(self.struts[i], false)
                    .expect("a strut per leg");
                joint.data.limit_axes = if armed {
                    JointAxesMask::LIN_X
                } else {
                    JointAxesMask::empty()
                };
            }
        }
    }

    /// Stage 5: what each leg felt over the step, and each force's work, as
    /// its impulse times the mean of the start and end velocities along it.
    fn book(&mut self, h: f64) {
        // The body's acceleration at each strut over the step: its
        // velocity there before, less after.
        for (a, k) in self.body_accel.iter_mut().zip(&self.kin) {
            *a = k.body_velocity;
        }
        self.kinematics();
        for (a, k) in self.body_accel.iter_mut().zip(&self.kin) {
            *a = (k.body_velocity - *a) / h;
        }
        for (i, leg) in self.legs.iter_mut().enumerate() {
            let rate_mid = 0.5 * (self.strut_start_rates[i] + self.kin[i].strut.stroke_rate);
            let joint = self
                .world
                .impulse_joints
                .get(self.struts[i])
                .expect("a strut per leg");
            self.audit.damper_j += leg.force.damping_n * rate_mid * h;
            // The joint's impulses across the strut hold the foot on it.
            let imp = joint.impulses;
            leg.side_load_n = imp[1].hypot(imp[2]) / h;
            // The end stop's whole work, what it takes in an impact.
            self.audit.end_stop_j += leg.force.end_stop_n * rate_mid * h;
            leg.normal_n = 0.0;
            leg.friction = Vector::ZERO;
            leg.in_contact = false;
            leg.ground_normal = None;
        }
        self.hull_normal_n = 0.0;
        self.applied.clear();
        self.applied.extend(
            self.points
                .iter()
                .filter(|p| p.law.is_some())
                .map(|p| (p.leg, p.normal_n, p.friction)),
        );
        let bodies = &self.world.bodies;
        for p in &self.points {
            let v_mid = 0.5 * (p.velocity + self.spin.velocity(bodies, p.body, p.point));
            let vf_mid =
                0.5 * (p.friction_velocity + self.spin.velocity(bodies, p.body, p.friction_point));
            self.audit.ground_j -= p.normal_n * p.normal.dot(v_mid) * h;
            self.audit.friction_j -= p.friction.dot(vf_mid) * h;
            match p.leg {
                Some(i) => {
                    let leg = &mut self.legs[i];
                    leg.normal_n += p.normal_n;
                    leg.friction += p.friction;
                    leg.in_contact |= p.normal_n > 0.0;
                    leg.ground_normal = Some(p.normal);
                }
                None => self.hull_normal_n += p.normal_n,
            }
        }
        if !self.own_ground {
            self.book_rigid_ground(h);
        }
    }

    /// The rigid ground's pushes, which Rapier's contacts applied: each leg's
    /// normal force and the hull's from the contacts' impulses; each foot's
    /// friction and the work of both from the foot's momentum.
    fn book_rigid_ground(&mut self, h: f64) {
        for &ground in &self.grounds {
            for pair in self.world.narrow_phase.contact_pairs_with(ground) {
                let PairContacts::Rigid(contacts) = &pair.contacts else {
                    continue;
                };
                let vehicle = if pair.collider1 == ground {
                    pair.collider2
                } else {
                    pair.collider1
                };
                let leg = self.foot_colliders.iter().position(|c| *c == vehicle);
                let hull_pose = *self.world.colliders[vehicle].position();
                for manifold in &contacts.manifolds {
                    let n = manifold.data.normal;
                    let sign = if pair.collider1 == ground { 1.0 } else { -1.0 };
                    let normal: f64 = manifold.points.iter().map(|c| c.data.impulse).sum();
                    let normal = normal / h;
                    match leg {
                        Some(i) => {
                            let l = &mut self.legs[i];
                            l.normal_n += normal;
                            l.in_contact |= normal > 0.0;
                            l.ground_normal = Some(n * sign);
                        }
                        None => {
                            self.hull_normal_n += normal;
                            // The hull's work from its contacts' impulses
                            // (normal, and friction's in the world frame),
                            // at each point's mean velocity over the step.
                            let (com, v, w) = self.body_start;
                            let body = &self.world.bodies[self.body];
                            for c in &manifold.points {
                                let on_hull = if sign > 0.0 { c.local_p2 } else { c.local_p1 };
                                let p = hull_pose.transform_point(on_hull);
                                let start = v + w.cross(p - com);
                                let mid = 0.5 * (start + body.velocity_at_point(p));
                                let push = n * (sign * c.data.impulse);
                                let rub = c.data.warmstart_tangent_world * -sign;
                                self.audit.ground_j -= push.dot(mid);
                                self.audit.friction_j -= rub.dot(mid);
                            }
                        }
                    }
                }
            }
        }
        // The rigid ground's work on each foot, from the foot's
        // momentum: the ground's impulse is what moved the foot beyond
        // its weight, the strut and the joint's hold on it (Rapier's
        // joint impulses are the ones on the body, in the joint's frame
        // on the body); its part along the normal is the ground's,
        // the rest friction's.
        let m = self.model;
        let body_rotation = self.world.bodies[self.body].position().rotation;
        // The body's mean spin over the step, which turns a rigid foot.
        let body_turn = 0.5 * (self.body_start.2 + self.world.bodies[self.body].angvel());
        let weight = m.gravity() * m.foot_mass_kg;
        for i in 0..self.kin.len() {
            let Some(n) = self.legs[i]
                .ground_normal
                .filter(|_| self.legs[i].in_contact)
            else {
                continue;
            };
            let foot = &self.world.bodies[self.feet[i]];
            let joint = self
                .world
                .impulse_joints
                .get(self.struts[i])
                .expect("a strut per leg");
            let imp = joint.impulses;
            let on_body = body_rotation
                * joint.data.local_frame1.rotation
                * Vector::new(imp[0], imp[1], imp[2]);
            // The strut's push on the foot: spring, damper and end stop,
            // less what the ground took of the stop's straight.
            let push = self.kin[i].axis * self.legs[i].force.axial_n() - self.ground_takes[i];
            let (start, end) = (self.foot_start_velocity[i], foot.linvel());
            let ground = (end - start) * m.foot_mass_kg - (push + weight) * h + on_body;
            let mid = 0.5 * (start + end);
            let along = n * ground.dot(n);
            self.audit.ground_j -= along.dot(mid);
            // Friction acts at the contact, which a rigid foot carries
            // round at the body's spin as the booster turns over it (the
            // joint locks the foot to the body; the foot's own spin is
            // Rapier's, which its one pass does not hold to the body's
            // through an impact): booked at the foot's centre it missed
            // that turn, 1.4% of a 40 deg tip-over's energy; at the
            // contact at the foot's own spin, more. A ball-jointed pad
            // does not turn (see `new`).
            let turn = match m.footpad {
                Footpad::Rigid => body_turn,
                Footpad::Ball => Vector::ZERO,
            };
            let at_contact = mid + turn.cross(-n * m.foot_radius_m);
            self.audit.friction_j -= (ground - along).dot(at_contact);
            // The ground's answer to the stop's push it took: its work at
            // the foot's velocity (a held foot keeps its slide) is the
            // ground's and friction's, as the stop's is booked across
            // the strut.
            let took = -self.ground_takes[i];
            let took_normal = n * took.dot(n);
            self.audit.ground_j -= took_normal.dot(mid) * h;
            self.audit.friction_j -= (took - took_normal).dot(mid) * h;
            self.legs[i].normal_n += took.dot(n);
            self.legs[i].friction = (ground - along) / h + (took - took_normal);
        }
    }

    /// Kinetic and potential energy of the body and feet, plus what the
    /// struts' springs store (J). The ground's and friction's whole work is
    /// in their books, what they still hold included.
    fn energy(&self) -> f64 {
        let g = self.model.gravity_m_per_s2;
        let mut e = 0.0;
        for h in std::iter::once(&self.body).chain(&self.feet) {
            let b = &self.world.bodies[*h];
            e += b.kinetic_energy() + b.mass() * g * b.center_of_mass().z;
        }
        e + self
            .kin
            .iter()
            .zip(&self.strut_springs)
            .map(|(k, s)| s.stored_j(k.strut.stroke))
            .sum::<f64>()
    }

    fn frame(&self, t: f64) -> Frame {
        let m = self.model;
        let body = self.body();
        Frame {
            t_s: t,
            pose: *body.position(),
            com: body.center_of_mass(),
            com_velocity: body.linvel(),
            angvel: body.angvel(),
            hull_normal_n: self.hull_normal_n,
            members: Vec::new(),
            legs: self
                .kin
                .iter()
                .zip(&self.legs)
                .enumerate()
                .map(|(i, (kin, leg))| {
                    let touching = self
                        .points
                        .iter()
                        .filter(|p| p.leg == Some(i))
                        .map(|p| p.depth)
                        .fold(f64::NEG_INFINITY, f64::max);
                    let spring = self.strut_springs[i].settled(kin.strut.stroke);
                    let ground_normal = leg.ground_normal.unwrap_or_else(|| {
                        m.terrain
                            .touch(kin.foot, m.foot_radius_m, m.reach_m(0.0))
                            .normal
                    });
                    LegFrame {
                        state: kin.strut,
                        force: StrutForce {
                            spring_n: spring.force_n(kin.strut.stroke),
                            ..leg.force
                        },
                        crushed_m: spring.crushed_m(),
                        hip: kin.hip,
                        foot: kin.foot,
                        ground_normal_n: leg.normal_n,
                        ground_normal,
                        friction_n: leg.friction,
                        side_load_n: leg.side_load_n,
                        in_contact: leg.in_contact || touching > -1e-6,
                    }
                })
                .collect(),
        }
    }
}

/// The series ground's grid meets each foot through the foot's own pad:
/// a half-space tangent to the grid at the point the terrain's query
/// finds nearest the foot, placed before each Rapier step, so that
/// Rapier's contact solves the foot against a plane. A ball meets the
/// ground at its nearest point with the normal through its centre,
/// which is the pad's, so the contact is the grid's own; paired with
/// the grid itself, parry's ball-heightfield manifold visits every
/// triangle under the foot's box, (2 r / spacing)^2 of them (a 2 s
/// landing: 33 s on a 2 cm grid, 0.17 s on a 25 cm one). One contact
/// a foot, its deepest, as on the compliant grounds.
fn place_pads(
    world: &mut PhysicsWorld,
    pads: &[ColliderHandle],
    feet: &[RigidBodyHandle],
    m: &ThreeDModel,
) {
    let super::ground::Base::Heightfield(grid) = &m.terrain.base else {
        return;
    };
    for (&pad, &foot) in pads.iter().zip(feet) {
        let body = &world.bodies[foot];
        let (centre, reach) = (body.translation(), m.reach_m(body.linvel().length()));
        let touch = grid
            .covers(centre)
            .then(|| grid.touch(centre, m.foot_radius_m, reach))
            .filter(|t| t.depth > -reach);
        // Tangent to the grid where the foot meets it, if the ground is
        // within the foot's reach; else far under the foot.
        let pose = match touch {
            Some(t) => Pose::from_parts(
                t.point + t.normal * t.depth,
                Rotation::from_rotation_arc(Vector::Z, t.normal),
            ),
            None => Pose::from_translation(centre - Vector::Z * (m.foot_radius_m + 2.0 * reach)),
        };
        world.colliders[pad].set_position(pose);
    }
}

impl Engine for RapierLanding<'_> {
    const HULL_CONTACT: bool = true;

    fn model(&self) -> &ThreeDModel {
        self.model
    }

    fn start(&mut self, devices: &[Device]) {
        self.devices = devices.to_vec();
        self.strut_springs = devices
            .iter()
            .map(|d| StrutSpring::new(self.model, d))
            .collect();
    }

    fn step(&mut self, laws: &mut [Damper], h: f64) {
        self.world.integration_parameters.dt = h;
        let bodies = std::iter::once(&self.body).chain(&self.feet);
        for (load, handle) in self.loads.iter_mut().zip(bodies) {
            *load = Load::on(&self.world.bodies[*handle]);
        }
        self.hull_near_ground();
        self.ground_forces(h);
        self.strut_forces(laws, h);
        if let Some(push) = self.model.push {
            // At the centre of mass, at the step's start (as the reduced
            // step has it).
            self.loads[0].force += push.at(self.t_s);
        }
        // Written once a body: each mutable access marks it changed.
        let bodies = std::iter::once(&self.body).chain(&self.feet);
        for (load, handle) in self.loads.iter().zip(bodies) {
            let b = &mut self.world.bodies[*handle];
            b.reset_forces(false);
            b.reset_torques(false);
            b.add_force(load.force, false);
            b.add_torque(load.torque, false);
        }
        self.t_s += h;
        let body = self.body();
        self.body_start = (body.center_of_mass(), body.linvel(), body.angvel());
        for (v, f) in self.foot_start_velocity.iter_mut().zip(&self.feet) {
            *v = self.world.bodies[*f].linvel();
        }
        place_pads(&mut self.world, &self.pads, &self.feet, self.model);
        self.arm_backstops(h);
        self.world.step();
        self.book(h);
        self.find_contacts();
    }

    fn frame(&self, t: f64) -> Frame {
        RapierLanding::frame(self, t)
    }

    fn energy(&self) -> f64 {
        RapierLanding::energy(self)
    }

    fn books(&self) -> EnergyAudit {
        let ground = &self.model.ground;
        let held: f64 = self.memory.iter().map(|p| ground.kept_j(p.deepest)).sum();
        self.audit.with_soil_kept(self.soil_kept_j + held)
    }
}
