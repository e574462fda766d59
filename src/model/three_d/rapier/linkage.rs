//! A gear whose legs are mechanisms, stepped by Rapier: each leg's parts
//! are Rapier bodies on Rapier joints, closed into a loop through the stage.
//!
//! - Cantilever (the LM's): the primary's cylinder hangs from the stage on
//!   a ball joint at its upper fitting; its piston, with the pad, slides in
//!   it on a prismatic joint. The two secondaries are two-force members
//!   (ball-jointed at both ends, light beside what they carry): each is a
//!   force along the line from its stage fitting to the primary's collar,
//!   its mass split to its ends, so the leg is a closed loop: stage, ball
//!   joint, cylinder, secondaries, stage.
//! - Inverted tripod (RETALT1's): the leg swings on a revolute hinge at the
//!   base; its strut, a two-force member from the stage to the leg, holds
//!   it: stage, hinge, leg, strut, stage.
//!
//! Every strut's force is the project's own: its spring (the leg's linear
//! spring or a honeycomb, [`StrutSpring`]), its law's damper (the primary's
//! and the tripod strut's: the law the landing names; a secondary's: its
//! passive damper), and stops past its stroke each way, applied equal and
//! opposite along the strut at its two ends. The pads stand on the ground's
//! own law with Coulomb friction. All are explicit forces, the physics step
//! cut short enough that each strut's mode and damper and each pad's
//! ground hold (`inner_steps`); Rapier's joints hold the parts together.
//!
//! The stage's hull does not meet the ground here ([`Engine::HULL_CONTACT`]
//! is false): a tipped lander's run ends when it lies on its side.

use super::super::engine::Engine;
use super::super::linkage::{LinkageLeg, Member, MemberFrame};
use super::super::strut::{StrutForce, StrutSpring};
use super::super::{Frame, LegFrame, MODE_STEP, ThreeDModel};
use super::contact::coulomb;
use crate::damper::device::{Bingham, DeviceState};
use crate::damper::{Damper, DamperLaw, Device, StrutState};
use crate::description::Footpad;
use crate::metrics::EnergyAudit;
use rapier3d_f64::prelude::*;

/// How far past a strut's stops Rapier's prismatic limits sit (m): a
/// backstop; the stops are the step's own, their work booked.
const BACKSTOP_M: f64 = 0.25;

/// The pads' friction element's stiffness as h^2 k / m on the pad's own
/// mass: its mode at h w = 0.7, a quarter of the strut engine's stiffness
/// ([`super::FRICTION_MODE`]). Measured on the LM at 5 m/s with 1.5 m/s
/// downhill on 12 deg, its primary on its stop and its pads sliding 5 m,
/// at 1 ms: the books were off by 1.5% (passive) and 2.7% (MR) at the
/// strut engine's stiffness, 0.4% and 0.55% at this one; a stuck pad
/// creeps under a millimetre.
const FRICTION_MODE: f64 = 0.5;

/// How stiff a strut's stop is, as h w on the lighter part it stops: a
/// quarter of what the step holds (at h w = 0.5 the same landing's books
/// were off by 1.3%, at 0.25 by 0.45%).
const STOP_MODE: f64 = 0.25;

/// A stop's damping, as a fraction of critical on the lightest part it
/// stops: an impact that does not ring.
const STOP_DAMPING_RATIO: f64 = 0.5;

/// Who sets a strut's damper.
#[derive(Debug, Clone)]
#[allow(clippy::large_enum_variant)]
enum Damping {
    /// The landing's law on this leg (the primary, the tripod's strut).
    Law,
    /// A passive damper of its own (N s/m).
    Passive(f64),
    /// A law of its own (a secondary's), and its coefficient this step.
    Own(Damper, f64),
}

/// One strut of the mechanism as stepped: a force along the line between
/// a point on each of two bodies.
#[derive(Debug, Clone)]
struct Strut {
    leg: usize,
    member: Member,
    /// The bodies its ends are on, and where (in each body's frame).
    upper: (RigidBodyHandle, Vector),
    lower: (RigidBodyHandle, Vector),
    /// The length between its ends fully extended (m).
    extended_m: f64,
    /// Stroke to the compression stop and to the extension stop (m, the
    /// latter as a stretch, positive).
    compression_m: f64,
    tension_m: f64,
    spring: StrutSpring,
    damping: Damping,
    device: Device,
    device_state: DeviceState,
    /// The lighter of its two ends (kg): what its modes are sized on.
    light_kg: f64,
    // The step's state and force.
    state: StrutState,
    axis: Vector,
    ends: [Vector; 2],
    force: StrutForce,
    rate_start: f64,
    absorbed_j: f64,
    bottomed: bool,
    /// The stops' stiffness, as the step holds it (N/m), and their
    /// damping's part of the stop force this step (N).
    k_stop: f64,
    stop_damping_n: f64,
}

/// One pad on the ground.
#[derive(Debug, Clone, Copy, Default)]
struct PadContact {
    /// Deepest the pad has been in (soil's memory, m).
    deepest: f64,
    friction: Vector,
    normal_n: f64,
    normal: Vector,
    in_contact: bool,
    /// Where the push acts, in the pad body's frame, and that point's
    /// velocity at the step's start: its work is booked over the step.
    at_local: Vector,
    v_start: Vector,
}

/// A mechanism gear's landing in a Rapier world.
pub struct LinkageLanding<'m> {
    pub model: &'m ThreeDModel,
    world: PhysicsWorld,
    body: RigidBodyHandle,
    /// Every part's body (cylinders, pistons, legs), for the energy.
    parts: Vec<RigidBodyHandle>,
    /// Each leg's pad: its body and the pad joint in that body's frame.
    pads: Vec<(RigidBodyHandle, Vector)>,
    struts: Vec<Strut>,
    contacts: Vec<PadContact>,
    /// Physics steps Rapier takes per engine step, found at the first.
    inner: usize,
    audit: EnergyAudit,
    /// What the soil kept of pads that have left it (J).
    soil_kept_j: f64,
    t_s: f64,
}

/// Mass properties of a part of `mass` (kg) with its centre at `com` in
/// its frame, spread over `length` (m): a rod's inertia about every axis
/// (its spin about its own axis is free in the joints, and slow).
fn part(com: Vector, mass: f64, length: f64) -> MassProperties {
    MassProperties::new(com, mass, Vector::splat(mass * length * length / 12.0))
}

impl<'m> LinkageLanding<'m> {
    pub fn new(model: &'m ThreeDModel) -> Self {
        let linkage = model
            .linkage
            .as_ref()
            .expect("a linkage landing lands a mechanism gear");
        let mut world = PhysicsWorld::new();
        world.gravity = model.gravity();
        let ip = &mut world.integration_parameters;
        ip.dt = model.dt_s / model.substeps as f64;
        // Rapier's own substeps hold the joints of light parts on a heavy
        // stage; no contact is solved by Rapier (the pads' are the step's).
        ip.num_solver_iterations = 4;
        ip.max_ccd_substeps = 0;
        let pose = model.initial_pose;
        let v0 = model.initial_velocity;
        let dynamic = |at: Vector, props: MassProperties| {
            RigidBodyBuilder::dynamic()
                .pose(Pose::from_parts(pose.transform_point(at), pose.rotation))
                .linvel(v0)
                .additional_mass_properties(props)
                .gyroscopic_forces_enabled(true)
                .can_sleep(false)
        };
        let body = world.bodies.insert(dynamic(
            Vector::ZERO,
            MassProperties::new(model.body_com, model.body_mass_kg, model.body_inertia),
        ));
        let spring = StrutSpring::Linear(model.strut_stiffness_n_per_m);
        let mut parts = Vec::new();
        let mut pads = Vec::new();
        let mut struts = Vec::new();
        let stage_end = |at: Vector| (body, at);
        for (i, leg) in linkage.legs.iter().enumerate() {
            match *leg {
                LinkageLeg::Cantilever {
                    upper,
                    pad,
                    collar,
                    lower,
                } => {
                    // The cylinder from its fitting to the collar, the
                    // secondaries' lower halves at the collar.
                    let cylinder_com = ((upper + collar) * 0.5 * linkage.cylinder_kg
                        + collar * linkage.collar_kg)
                        / linkage.upper_mass_kg
                        - upper;
                    let cylinder = world.bodies.insert(dynamic(
                        upper,
                        part(
                            cylinder_com,
                            linkage.upper_mass_kg,
                            (collar - upper).length(),
                        ),
                    ));
                    let piston = world.bodies.insert(dynamic(
                        pad,
                        part(Vector::ZERO, linkage.pad_mass_kg, linkage.pad.diameter_m),
                    ));
                    let ball = SphericalJointBuilder::new()
                        .local_anchor1(upper)
                        .local_anchor2(Vector::ZERO)
                        .contacts_enabled(false);
                    world.impulse_joints.insert(body, cylinder, ball, true);
                    let axis = (pad - upper).normalize();
                    let stroke = model.stroke_limit_m;
                    let slide = PrismaticJointBuilder::new(axis)
                        .local_anchor1(pad - upper)
                        .local_anchor2(Vector::ZERO)
                        .limits([-stroke - BACKSTOP_M, BACKSTOP_M])
                        .contacts_enabled(false);
                    world.impulse_joints.insert(cylinder, piston, slide, true);
                    struts.push(Strut::new(
                        (i, Member::Primary),
                        (cylinder, Vector::ZERO),
                        (piston, Vector::ZERO),
                        (pad - upper).length(),
                        (stroke, 0.0),
                        (spring, Damping::Law),
                        linkage.pad_mass_kg,
                    ));
                    let law = linkage
                        .secondary
                        .as_ref()
                        .expect("a cantilever has secondaries");
                    for (side, fitting) in lower.iter().enumerate() {
                        struts.push(Strut::new(
                            (i, Member::Secondary(side as u8)),
                            stage_end(*fitting),
                            (cylinder, collar - upper),
                            (collar - *fitting).length(),
                            (law.compression_m, law.tension_m),
                            (
                                law.spring,
                                match &law.law {
                                    Some(own) => Damping::Own(own.clone(), 0.0),
                                    None => Damping::Passive(law.c_ns_per_m),
                                },
                            ),
                            linkage.upper_mass_kg,
                        ));
                    }
                    parts.extend([cylinder, piston]);
                    pads.push((piston, Vector::ZERO));
                }
                LinkageLeg::Tripod {
                    hinge,
                    hinge_axis,
                    pad,
                    strut_upper,
                    strut_lower,
                } => {
                    let length = (pad - hinge).length();
                    let (m_leg, m_pad) = (linkage.upper_mass_kg, linkage.pad_mass_kg);
                    let mass = m_leg + m_pad;
                    // The leg's centre halfway, the pad at its end.
                    let c = (0.5 * m_leg + m_pad) / mass;
                    let inertia = m_leg * length * length / 12.0
                        + m_leg * ((0.5 - c) * length).powi(2)
                        + m_pad * ((1.0 - c) * length).powi(2);
                    let leg_body = world.bodies.insert(dynamic(
                        hinge,
                        MassProperties::new((pad - hinge) * c, mass, Vector::splat(inertia)),
                    ));
                    let hinge_joint = RevoluteJointBuilder::new(hinge_axis)
                        .local_anchor1(hinge)
                        .local_anchor2(Vector::ZERO)
                        .contacts_enabled(false);
                    world
                        .impulse_joints
                        .insert(body, leg_body, hinge_joint, true);
                    struts.push(Strut::new(
                        (i, Member::Strut),
                        stage_end(strut_upper),
                        (leg_body, strut_lower - hinge),
                        (strut_lower - strut_upper).length(),
                        (model.stroke_limit_m, 0.0),
                        (spring, Damping::Law),
                        mass,
                    ));
                    parts.push(leg_body);
                    pads.push((leg_body, pad - hinge));
                }
            }
        }
        // A step of no length puts the joints in place.
        let h = world.integration_parameters.dt;
        world.integration_parameters.dt = 0.0;
        world.step();
        world.integration_parameters.dt = h;
        let n = model.legs();
        let mut landing = LinkageLanding {
            model,
            world,
            body,
            parts,
            pads,
            struts,
            contacts: vec![PadContact::default(); n],
            inner: 0,
            audit: EnergyAudit::default(),
            soil_kept_j: 0.0,
            t_s: 0.0,
        };
        landing.kinematics();
        landing
    }
}

impl Strut {
    #[allow(clippy::too_many_arguments)]
    fn new(
        (leg, member): (usize, Member),
        upper: (RigidBodyHandle, Vector),
        lower: (RigidBodyHandle, Vector),
        extended_m: f64,
        (compression_m, tension_m): (f64, f64),
        (spring, damping): (StrutSpring, Damping),
        light_kg: f64,
    ) -> Self {
        Strut {
            leg,
            member,
            upper,
            lower,
            extended_m,
            compression_m,
            tension_m,
            spring,
            damping,
            device: Device::Viscous,
            device_state: DeviceState::default(),
            light_kg,
            state: StrutState {
                stroke: 0.0,
                stroke_rate: 0.0,
                body_rate: 0.0,
            },
            axis: Vector::Z,
            ends: [Vector::ZERO; 2],
            force: StrutForce::default(),
            rate_start: 0.0,
            absorbed_j: 0.0,
            bottomed: false,
            k_stop: 0.0,
            stop_damping_n: 0.0,
        }
    }

    /// Its stroke, rates and axis from its two bodies' poses: the stroke
    /// its ends have closed from fully extended, the rate they close at,
    /// and the upper end's own velocity toward the lower (what a skyhook
    /// damps).
    fn read(&mut self, bodies: &RigidBodySet) {
        let (a, b) = (&bodies[self.upper.0], &bodies[self.lower.0]);
        let (pa, pb) = (
            a.position().transform_point(self.upper.1),
            b.position().transform_point(self.lower.1),
        );
        let length = (pb - pa).length();
        let axis = (pb - pa) / length;
        let (va, vb) = (a.velocity_at_point(pa), b.velocity_at_point(pb));
        self.axis = axis;
        self.ends = [pa, pb];
        self.state = StrutState {
            stroke: self.extended_m - length,
            stroke_rate: (va - vb).dot(axis),
            body_rate: va.dot(axis),
        };
    }

    /// How far past a stop the stroke `x` is (m): positive past the
    /// compression stop, negative past the extension stop.
    fn past_stop(&self, x: f64) -> f64 {
        if x > self.compression_m {
            x - self.compression_m
        } else if x < -self.tension_m {
            x + self.tension_m
        } else {
            0.0
        }
    }

    /// The stiffest spring it pushes with while elastic (N/m).
    fn stiffness(&self) -> f64 {
        self.spring.stiffness_n_per_m()
    }
}

impl<'m> LinkageLanding<'m> {
    /// Each strut's stroke, rates and axis.
    fn kinematics(&mut self) {
        for s in &mut self.struts {
            s.read(&self.world.bodies);
        }
    }

    /// Each pad's body and the mass the ground meets at it (kg): a
    /// cantilever's piston with its pad; a tripod's leg as it swings on
    /// its hinge, I / L^2.
    fn pad_mass(&self, i: usize) -> f64 {
        let l = self.model.linkage.as_ref().expect("a mechanism gear");
        match l.legs[i] {
            LinkageLeg::Cantilever { .. } => l.pad_mass_kg,
            LinkageLeg::Tripod { .. } => l.cylinder_kg / 3.0 + l.pad_mass_kg,
        }
    }

    /// Physics steps per engine step of `h` that keep every explicit mode
    /// and damper under its bound: each strut's spring on its lighter
    /// end, each pad on its strut and the ground, each damper's rate at
    /// its law's largest coefficient.
    fn inner_steps(&self, laws: &[Damper], h: f64) -> usize {
        let m = self.model;
        let ground_k = m.ground.stiffest_n_per_m();
        let ground_c = m.ground.law_at(0.0, 0.0).0.damping_ns_per_m;
        let mut omega: f64 = 0.0;
        let mut rate: f64 = 0.0;
        for s in &self.struts {
            let c = match &s.damping {
                Damping::Law => laws[s.leg].bounds().1,
                Damping::Own(law, _) => law.bounds().1,
                Damping::Passive(c) => *c,
            };
            omega = omega.max((s.stiffness() / s.light_kg).sqrt());
            rate = rate.max(c / s.light_kg);
        }
        for i in 0..self.pads.len() {
            let pad = self.pad_mass(i);
            let strut = self
                .struts
                .iter()
                .find(|s| s.leg == i && matches!(s.damping, Damping::Law));
            let k = strut.map_or(0.0, Strut::stiffness);
            omega = omega.max(((k + ground_k) / pad).sqrt());
            rate = rate.max(ground_c / pad);
        }
        let modes = (h * omega / MODE_STEP).ceil();
        let dampers = (h * rate / 0.5).ceil();
        modes.max(dampers).max(1.0) as usize
    }

    /// The ground's push and friction on each pad, at the step's start.
    fn ground_forces(&mut self, h: f64) {
        let m = self.model;
        let mu = m.ground.mu();
        let standoff = m.foot_radius_m;
        for i in 0..self.pads.len() {
            let pad_mass = self.pad_mass(i);
            let (handle, local) = self.pads[i];
            let b = &self.world.bodies[handle];
            let joint = b.position().transform_point(local);
            let v = b.velocity_at_point(joint);
            let touch = m.terrain.touch(joint, standoff, m.reach_m(v.length()));
            let c = &mut self.contacts[i];
            if touch.depth <= 0.0 {
                // A pad that leaves the ground leaves what the soil kept of
                // it booked; it meets fresh soil when it comes back.
                self.soil_kept_j += m.ground.kept_j(c.deepest);
                *c = PadContact {
                    normal: touch.normal,
                    ..PadContact::default()
                };
                continue;
            }
            let n = touch.normal;
            // A ball pad lies flat: friction and the push act through its
            // joint; a rigid sphere's at its lowest point.
            let at = match m.footpad {
                Footpad::Ball => joint,
                Footpad::Rigid => touch.point,
            };
            let v_at = b.velocity_at_point(at);
            c.deepest = c.deepest.max(touch.depth);
            let (law, d) = m.ground.law_at(touch.depth, c.deepest);
            let normal = law.force(d, -v_at.dot(n));
            let slip = v_at - n * v_at.dot(n);
            let stiffness = FRICTION_MODE * pad_mass / (h * h);
            let friction = coulomb(c.friction - slip * (stiffness * h), n, mu * normal);
            *c = PadContact {
                deepest: c.deepest,
                friction,
                normal_n: normal,
                normal: n,
                in_contact: normal > 0.0,
                at_local: b.position().inverse_transform_point(at),
                v_start: v_at,
            };
            let b = &mut self.world.bodies[handle];
            b.add_force_at_point(n * normal + friction, at, false);
        }
    }
}

impl<'m> LinkageLanding<'m> {
    /// Each strut's force at the step's start, applied equal and opposite
    /// at its two ends: its spring (the honeycomb settled first, what it
    /// crushed booked), its damper under `coefficients` (one per leg, the
    /// law's) or its own passive one, and its stops.
    fn strut_forces(&mut self, coefficients: &[f64], h: f64) {
        for s in &mut self.struts {
            let (x, u) = (s.state.stroke, s.state.stroke_rate);
            let plastic = s.spring.settle(x);
            s.absorbed_j += plastic;
            self.audit.damper_j += plastic;
            let spring = s.spring.force_n(x);
            let (c, damping) = match s.damping {
                Damping::Passive(c) => (c, c * u),
                Damping::Law | Damping::Own(..) => {
                    let c = match &s.damping {
                        Damping::Own(_, c) => *c,
                        _ => coefficients[s.leg],
                    };
                    let (force, _) = s.device.force(c, u, &s.device_state);
                    // A hysteretic device carries its state over the step.
                    if matches!(s.device, Device::BoucWen(_) | Device::Spencer(_)) {
                        s.device_state = s.device.advance(c, u, s.device_state, h);
                    }
                    (c, force)
                }
            };
            // A honeycomb strut's bearings: its Bingham yield, as the other
            // engines take it, smoothed over no less than the rate an
            // explicit step holds it at.
            let bearing = s.spring.bearing(x).map_or(0.0, |b| {
                let v_eps = b.v_eps.max(2.0 * h * b.f_y / s.light_kg);
                Bingham::yielding(b.f_y, v_eps).implicit(1.0, u, u).force_n
            });
            let damping = damping + bearing;
            // The stops: as stiff as the step holds on the lighter end,
            // damped so an impact does not ring.
            s.k_stop = s.light_kg * (STOP_MODE / h).powi(2);
            let c_stop = STOP_DAMPING_RATIO * 2.0 * (s.k_stop * s.light_kg).sqrt();
            let over = s.past_stop(x);
            let stop = match over {
                o if o > 0.0 => (s.k_stop * o + c_stop * u).max(0.0),
                o if o < 0.0 => (s.k_stop * o + c_stop * u).min(0.0),
                _ => 0.0,
            };
            // Its spring stores (the energy counts it); the rest is the
            // damping the books take.
            s.stop_damping_n = stop - s.k_stop * over;
            // Out of stroke: on the compression stop, or crushed through
            // a tension stroke (a strut at full extension is only topped
            // out).
            s.bottomed |= x > s.compression_m || (s.tension_m > 0.0 && x < -s.tension_m);
            s.force = StrutForce {
                c_ns_per_m: c,
                spring_n: spring,
                damping_n: damping,
                end_stop_n: stop,
            };
            s.rate_start = u;
            let push = s.axis * s.force.axial_n();
            let [pa, pb] = s.ends;
            self.world.bodies[s.upper.0].add_force_at_point(-push, pa, false);
            self.world.bodies[s.lower.0].add_force_at_point(push, pb, false);
        }
    }

    /// Each force's work over the step: its impulse times the mean of the
    /// start and end velocities along it.
    fn book(&mut self, h: f64) {
        self.kinematics();
        for s in &mut self.struts {
            let mid = 0.5 * (s.rate_start + s.state.stroke_rate);
            let damper = s.force.damping_n * mid * h;
            s.absorbed_j += damper;
            self.audit.damper_j += damper;
            self.audit.end_stop_j += s.stop_damping_n * mid * h;
        }
        for (i, c) in self.contacts.iter().enumerate() {
            if !c.in_contact {
                continue;
            }
            let b = &self.world.bodies[self.pads[i].0];
            let v_end = b.velocity_at_point(b.position().transform_point(c.at_local));
            let mid = 0.5 * (c.v_start + v_end);
            self.audit.ground_j -= c.normal_n * c.normal.dot(mid) * h;
            self.audit.friction_j -= c.friction.dot(mid) * h;
        }
    }

    /// Kinetic and potential energy of every body, plus what the struts'
    /// springs store (J).
    fn energy(&self) -> f64 {
        let g = self.model.gravity_m_per_s2;
        let bodies = std::iter::once(&self.body).chain(&self.parts);
        let motion: f64 = bodies
            .map(|h| {
                let b = &self.world.bodies[*h];
                b.kinetic_energy() + b.mass() * g * b.center_of_mass().z
            })
            .sum();
        motion
            + self
                .struts
                .iter()
                .map(|s| {
                    s.spring.stored_j(s.state.stroke)
                        + 0.5 * s.k_stop * s.past_stop(s.state.stroke).powi(2)
                })
                .sum::<f64>()
    }

    /// The strut a leg's frame reports: the one its law drives.
    fn reported(&self, leg: usize) -> &Strut {
        self.struts
            .iter()
            .find(|s| s.leg == leg && matches!(s.damping, Damping::Law))
            .expect("every leg has its law's strut")
    }

    fn frame(&self, t: f64) -> Frame {
        let m = self.model;
        let linkage = m.linkage.as_ref().expect("a mechanism gear");
        let body = &self.world.bodies[self.body];
        let pose = *body.position();
        let legs = (0..m.legs())
            .map(|i| {
                let s = self.reported(i);
                let (handle, local) = self.pads[i];
                let foot = self.world.bodies[handle].position().transform_point(local);
                let c = &self.contacts[i];
                let spring = s.spring.settled(s.state.stroke);
                LegFrame {
                    state: s.state,
                    force: StrutForce {
                        spring_n: spring.force_n(s.state.stroke),
                        ..s.force
                    },
                    // The leg's top: the primary's fitting, the hinge.
                    hip: pose.transform_point(linkage.legs[i].top()),
                    foot,
                    ground_normal_n: c.normal_n,
                    ground_normal: c.normal,
                    friction_n: c.friction,
                    side_load_n: 0.0,
                    in_contact: c.in_contact,
                    crushed_m: spring.crushed_m(),
                }
            })
            .collect();
        let members = self
            .struts
            .iter()
            .map(|s| {
                let spring = s.spring.settled(s.state.stroke);
                MemberFrame {
                    leg: s.leg,
                    member: s.member,
                    ends: s.ends,
                    stroke_m: s.state.stroke,
                    force: StrutForce {
                        spring_n: spring.force_n(s.state.stroke),
                        ..s.force
                    },
                    crushed_m: spring.crushed_both_m(),
                    absorbed_j: s.absorbed_j,
                    bottomed: s.bottomed,
                }
            })
            .collect();
        Frame {
            t_s: t,
            pose,
            com: body.center_of_mass(),
            com_velocity: body.linvel(),
            angvel: body.angvel(),
            hull_normal_n: 0.0,
            legs,
            members,
        }
    }
}

impl Engine for LinkageLanding<'_> {
    const HULL_CONTACT: bool = false;

    fn model(&self) -> &ThreeDModel {
        self.model
    }

    fn start(&mut self, devices: &[Device]) {
        for s in &mut self.struts {
            match &s.damping {
                Damping::Law => {
                    s.device = devices[s.leg];
                    s.spring = StrutSpring::new(self.model, &s.device);
                }
                Damping::Own(law, _) => s.device = law.device(),
                Damping::Passive(_) => {}
            }
        }
    }

    fn step(&mut self, laws: &mut [Damper], h: f64) {
        if self.inner == 0 {
            self.inner = self.inner_steps(laws, h);
        }
        // Each law's coefficient from its strut at the step's start, held
        // through it.
        let coefficients: smallvec::SmallVec<[f64; 8]> = (0..laws.len())
            .map(|i| {
                let state = self.reported(i).state;
                laws[i].coefficient(&state)
            })
            .collect();
        // A secondary's own law chooses from its strut, as the leg's does.
        for s in &mut self.struts {
            if let Damping::Own(law, c) = &mut s.damping {
                *c = law.coefficient(&s.state);
            }
        }
        let h_in = h / self.inner as f64;
        self.world.integration_parameters.dt = h_in;
        for _ in 0..self.inner {
            for handle in std::iter::once(self.body).chain(self.parts.iter().copied()) {
                let b = &mut self.world.bodies[handle];
                b.reset_forces(false);
                b.reset_torques(false);
            }
            self.ground_forces(h_in);
            self.strut_forces(&coefficients, h_in);
            if let Some(push) = self.model.push {
                self.world.bodies[self.body].add_force(push.at(self.t_s), false);
            }
            self.t_s += h_in;
            self.world.step();
            self.book(h_in);
        }
    }

    fn frame(&self, t: f64) -> Frame {
        LinkageLanding::frame(self, t)
    }

    fn energy(&self) -> f64 {
        LinkageLanding::energy(self)
    }

    fn books(&self) -> EnergyAudit {
        let ground = &self.model.ground;
        let held: f64 = self.contacts.iter().map(|c| ground.kept_j(c.deepest)).sum();
        self.audit.with_soil_kept(self.soil_kept_j + held)
    }
}
