//! The full 3D landing, in Rapier: a rigid booster on N legs, each leg a
//! foot body on a prismatic joint along its strut axis, the strut force the
//! project's own spring plus damper law (the same laws as the 1-DOF model),
//! on compliant ground with friction.
//!
//! Split as MuJoCo splits a model from its data: [`ThreeDModel`] is the
//! static description resolved from a vehicle and a scenario;
//! [`ThreeDLanding`] is the Rapier world that steps it.

pub mod figures;
pub mod ground;
pub mod strut;

use crate::damper::DeviceKind;
use crate::damper::device::DeviceState;
use crate::damper::{
    Damper, DamperKind, DamperLaw, DamperSettings, Device, ForceLimitOutcome, StrutSizing,
    StrutState,
};
use crate::description::{GroundModel, Scenario, Vehicle, VelocityFrame};
use crate::error::Error;
pub use crate::metrics::EnergyAudit;
use crate::model::LandingRun;
use crate::units::{GRAVITY, series_stiffness};
use rapier3d_f64::prelude::*;
use strut::{StrutForce, StrutGeometry};

/// The resolved, static description of a 3D landing.
#[derive(Debug, Clone, PartialEq)]
pub struct ThreeDModel {
    pub struts: Vec<StrutGeometry>,
    pub body_mass_kg: f64,
    /// Principal moments of inertia about the centre of mass (kg m^2).
    pub body_inertia: Vector,
    /// Centre of mass in the body frame (m); the body origin is the centre
    /// of the hip plane.
    pub body_com: Vector,
    pub body_radius_m: f64,
    pub body_height_m: f64,
    pub foot_mass_kg: f64,
    pub foot_radius_m: f64,
    pub stroke_limit_m: f64,
    /// The strut's spring: k, or k_eff on the series ground (N/m).
    pub strut_stiffness_n_per_m: f64,
    pub ground_model: GroundModel,
    pub ground_stiffness_n_per_m: f64,
    /// `contact` model: ground damping (N s/m).
    pub ground_damping_ns_per_m: f64,
    pub mu: f64,
    /// Body pose and velocity at touchdown (every body starts with the same
    /// linear velocity and no rotation rate).
    pub initial_pose: Pose,
    pub initial_velocity: Vector,
    pub dt_s: f64,
    /// Physics steps per sample: more where the foot on its ground spring
    /// needs them.
    pub substeps: usize,
    pub steps: usize,
    /// How each strut's damper law is sized: the 1-DOF leg it stands for.
    pub sizing: StrutSizing,
}

/// Past this tilt the booster lies on its side and the run stops (deg).
const LYING_DEG: f64 = 90.0;

/// Rapier's integrator is first order: at one physics step per 1 ms sample
/// a tilted landing's peaks move 0.6% when dt halves; at two, 0.2%.
const PHYSICS_STEPS_PER_SAMPLE: usize = 2;

/// Largest foot-on-ground frequency times the physics step: the explicit
/// ground spring stays accurate below this.
const GROUND_OMEGA_DT: f64 = 0.2;

impl ThreeDModel {
    /// The model of `vehicle` landing in `scenario` on the ground model and
    /// friction the scenario names, or else the vehicle's.
    pub fn resolved(vehicle: &Vehicle, scenario: &Scenario) -> Result<Self, Error> {
        let ground = scenario.ground_model.unwrap_or(vehicle.ground.model);
        let mu = scenario.mu.unwrap_or(vehicle.ground.mu);
        Self::new(vehicle, scenario, ground, mu)
    }

    pub fn new(
        vehicle: &Vehicle,
        scenario: &Scenario,
        ground_model: GroundModel,
        mu: f64,
    ) -> Result<Self, Error> {
        let (body, gear) = vehicle.three_d()?;
        let n = gear.legs;
        let k = vehicle.leg.stiffness_n_per_m;
        let kg = scenario.ground_stiffness_n_per_m();
        let k_eff = series_stiffness(k, kg);
        let body_mass = n as f64 * vehicle.leg.mass_kg;
        let (r, h) = (body.radius_m, body.height_m);
        let lateral = body_mass * (3.0 * r * r + h * h) / 12.0;
        let splay = gear.splay_deg.to_radians();
        let struts: Vec<StrutGeometry> = (0..n)
            .map(|i| {
                let (s, c) = gear.azimuth_rad(i).sin_cos();
                let hip = Vector::new(gear.hip_radius_m * c, gear.hip_radius_m * s, 0.0);
                let axis = Vector::new(splay.sin() * c, splay.sin() * s, -splay.cos());
                StrutGeometry {
                    hip,
                    axis,
                    extended_foot: hip + axis * gear.extended_length_m,
                }
            })
            .collect();

        // Attitude: tilt about the horizontal axis z x d, d the azimuth the
        // tilt lowers (0 = toward leg 0), so that side goes down first.
        let psi = scenario.tilt_azimuth_deg.to_radians();
        let down = Vector::new(psi.cos(), psi.sin(), 0.0);
        let rotation =
            Rotation::from_axis_angle(Vector::Z.cross(down), scenario.tilt_deg.to_radians());
        // Lowest foot just touching: its bottom at z = 0.
        let lowest = struts
            .iter()
            .map(|s| (rotation * s.extended_foot).z)
            .fold(f64::INFINITY, f64::min);
        let origin = Vector::new(0.0, 0.0, gear.foot_radius_m - lowest);
        let axis_world = rotation * Vector::Z;
        let drift = scenario.drift_azimuth_deg.to_radians();
        let initial_velocity = match scenario.velocity_frame {
            VelocityFrame::Body => -axis_world * scenario.velocity_mps,
            VelocityFrame::Vertical => -Vector::Z * scenario.velocity_mps,
        } + Vector::new(drift.cos(), drift.sin(), 0.0) * scenario.drift_mps;

        let (strut_k, substeps) = match ground_model {
            GroundModel::Series => (k_eff, PHYSICS_STEPS_PER_SAMPLE),
            GroundModel::Contact => {
                let omega = ((kg + k) / gear.foot_mass_kg).sqrt();
                let n = (omega * scenario.sim.dt_s / GROUND_OMEGA_DT).ceil() as usize;
                (k, n.max(PHYSICS_STEPS_PER_SAMPLE))
            }
        };
        // The Bouc-Wen element is a stiff spring (f_y / z_y) applied
        // explicitly, and Bingham's yield force is the strut joint's motor,
        // solved in one sweep with the contact and the joint's other axes:
        // twice the physics steps keep either landing within 1% of the
        // 1-DOF leg's (with one, Bingham's S2 stroke is 5% long). Rapier's
        // own substeps (solver iterations) converge Bingham as well but
        // write back only the last substep's motor impulse, so its work
        // would not be known.
        let substeps = match vehicle.damper.device.model {
            DeviceKind::BoucWen | DeviceKind::Bingham => 2 * substeps,
            _ => substeps,
        };
        Ok(ThreeDModel {
            struts,
            body_mass_kg: body_mass,
            body_inertia: Vector::new(lateral, lateral, body_mass * r * r / 2.0),
            body_com: Vector::new(0.0, 0.0, body.com_height_m),
            body_radius_m: r,
            body_height_m: h,
            foot_mass_kg: gear.foot_mass_kg,
            foot_radius_m: gear.foot_radius_m,
            stroke_limit_m: gear.stroke_limit_m,
            strut_stiffness_n_per_m: strut_k,
            ground_model,
            ground_stiffness_n_per_m: kg,
            ground_damping_ns_per_m: vehicle.ground.damping_ratio
                * 2.0
                * (kg * gear.foot_mass_kg).sqrt(),
            mu,
            initial_pose: Pose::from_parts(origin, rotation),
            initial_velocity,
            dt_s: scenario.sim.dt_s,
            substeps,
            steps: scenario.sim.steps(),
            sizing: StrutSizing {
                mass_kg: vehicle.leg.mass_kg,
                stiffness_n_per_m: k,
                effective_stiffness_n_per_m: k_eff,
                spring_n_per_m: strut_k,
                dt_s: scenario.sim.dt_s / substeps as f64,
            },
        })
    }

    pub fn legs(&self) -> usize {
        self.struts.len()
    }

    /// The physics step (s).
    pub fn h(&self) -> f64 {
        self.dt_s / self.substeps as f64
    }
}

/// One leg at one sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LegFrame {
    pub state: StrutState,
    pub force: StrutForce,
    pub hip: Vector,
    pub foot: Vector,
    /// Ground normal force on the foot (N).
    pub ground_normal_n: f64,
    /// Constraint force of the joint across the strut axis (N).
    pub side_load_n: f64,
    pub in_contact: bool,
}

/// The whole vehicle at one sample.
#[derive(Debug, Clone, PartialEq)]
pub struct Frame {
    pub t_s: f64,
    /// Body pose (origin at the hip-plane centre).
    pub pose: Pose,
    pub com: Vector,
    pub com_velocity: Vector,
    pub angvel: Vector,
    pub legs: Vec<LegFrame>,
}

impl Frame {
    /// Angle of the body axis from the vertical (deg).
    pub fn tilt_deg(&self) -> f64 {
        (self.pose.rotation * Vector::Z)
            .z
            .clamp(-1.0, 1.0)
            .acos()
            .to_degrees()
    }
}

/// The Rapier world of one landing.
pub struct ThreeDLanding<'m> {
    pub model: &'m ThreeDModel,
    world: PhysicsWorld,
    body: RigidBodyHandle,
    feet: Vec<RigidBodyHandle>,
    foot_colliders: Vec<ColliderHandle>,
    ground_collider: Option<ColliderHandle>,
    struts: Vec<ImpulseJointHandle>,
    friction: Vec<ImpulseJointHandle>,
    /// Each strut's damper device, and its internal state.
    devices: Vec<Device>,
    device_states: Vec<DeviceState>,
}

impl<'m> ThreeDLanding<'m> {
    pub fn new(model: &'m ThreeDModel) -> Self {
        let mut world = PhysicsWorld::new();
        world.gravity = Vector::new(0.0, 0.0, -GRAVITY);
        let ip = &mut world.integration_parameters;
        ip.dt = model.h();
        ip.num_solver_iterations = 1;
        // No continuous collision detection: feet move a few millimetres per
        // physics step against a 0.3 m radius, and CCD cost a sixth of a step.
        ip.max_ccd_substeps = 0;
        // The rigid ground of the series model should hold a foot like a
        // stiff, non-bouncing support, not the default 30-60 Hz spring.
        let stiff = SpringCoefficients::new(1000.0, 1.0);
        ip.contact_softness = stiff;
        ip.static_contact_softness = stiff;

        let pose = model.initial_pose;
        let body = world.bodies.insert(
            RigidBodyBuilder::dynamic()
                .pose(pose)
                .linvel(model.initial_velocity)
                .additional_mass_properties(MassProperties::new(
                    model.body_com,
                    model.body_mass_kg,
                    model.body_inertia,
                ))
                .can_sleep(false),
        );
        let ground_body = world.bodies.insert(RigidBodyBuilder::fixed());
        let ground_collider = (model.ground_model == GroundModel::Series).then(|| {
            world.colliders.insert_with_parent(
                ColliderBuilder::cuboid(1e3, 1e3, 1.0)
                    .translation(Vector::new(0.0, 0.0, -1.0))
                    .friction(model.mu)
                    .restitution(0.0),
                ground_body,
                &mut world.bodies,
            )
        });
        let foot_inertia = 0.4 * model.foot_mass_kg * model.foot_radius_m.powi(2);
        let mut feet = Vec::new();
        let mut foot_colliders = Vec::new();
        let mut struts = Vec::new();
        let mut friction = Vec::new();
        for s in &model.struts {
            let foot = world.bodies.insert(
                RigidBodyBuilder::dynamic()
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
                    .can_sleep(false),
            );
            if model.ground_model == GroundModel::Series {
                foot_colliders.push(
                    world.colliders.insert_with_parent(
                        ColliderBuilder::ball(model.foot_radius_m)
                            .density(0.0)
                            .friction(model.mu)
                            .restitution(0.0),
                        foot,
                        &mut world.bodies,
                    ),
                );
            }
            let joint = PrismaticJointBuilder::new(s.axis)
                .local_anchor1(s.extended_foot)
                .local_anchor2(Vector::ZERO)
                .limits([-model.stroke_limit_m, 0.0])
                .contacts_enabled(false);
            struts.push(world.impulse_joints.insert(body, foot, joint, true));
            if model.ground_model == GroundModel::Contact {
                friction.push(world.impulse_joints.insert(
                    ground_body,
                    foot,
                    ground::friction_joint(),
                    true,
                ));
            }
            feet.push(foot);
        }
        // A step of zero length only applies the changes above (mass
        // properties, joints), so that t = 0 reads a complete world.
        world.integration_parameters.dt = 0.0;
        world.step();
        world.integration_parameters.dt = model.h();
        ThreeDLanding {
            model,
            world,
            body,
            feet,
            foot_colliders,
            ground_collider,
            struts,
            friction,
            devices: vec![Device::Viscous; model.legs()],
            device_states: vec![DeviceState::default(); model.legs()],
        }
    }

    fn read_struts(&self) -> Vec<strut::StrutReading> {
        let body = &self.world.bodies[self.body];
        self.model
            .struts
            .iter()
            .zip(&self.feet)
            .map(|(s, f)| s.read(body, &self.world.bodies[*f]))
            .collect()
    }

    /// Kinetic + potential energy of all bodies, plus what the strut and
    /// ground springs store (J).
    fn energy(&self) -> f64 {
        let m = self.model;
        let mut e = 0.0;
        for h in std::iter::once(&self.body).chain(&self.feet) {
            let b = &self.world.bodies[*h];
            e += b.kinetic_energy() + b.mass() * GRAVITY * b.center_of_mass().z;
        }
        for (r, f) in self.read_struts().iter().zip(&self.feet) {
            e += 0.5 * m.strut_stiffness_n_per_m * r.state.stroke.powi(2);
            if m.ground_model == GroundModel::Contact {
                let d = ground::penetration(self.world.bodies[*f].translation(), m.foot_radius_m)
                    .max(0.0);
                e += 0.5 * m.ground_stiffness_n_per_m * d * d;
            }
        }
        e
    }

    fn frame(&self, t: f64, forces: &[StrutForce], normals: &[f64], sides: &[f64]) -> Frame {
        let body = &self.world.bodies[self.body];
        let readings = self.read_struts();
        Frame {
            t_s: t,
            pose: *body.position(),
            com: body.center_of_mass(),
            com_velocity: body.linvel(),
            angvel: body.angvel(),
            legs: readings
                .iter()
                .enumerate()
                .map(|(i, r)| {
                    let foot = self.world.bodies[self.feet[i]].translation();
                    // A viscous damper's force is c s' at the sample; a
                    // hysteretic device's, what the last physics step applied.
                    let force = match self.devices[i] {
                        Device::Viscous => StrutForce::with_state(
                            forces[i].c_ns_per_m,
                            self.model.strut_stiffness_n_per_m,
                            &r.state,
                        ),
                        _ => StrutForce {
                            spring_n: self.model.strut_stiffness_n_per_m * r.state.stroke,
                            ..forces[i]
                        },
                    };
                    LegFrame {
                        state: r.state,
                        force,
                        hip: r.hip_world,
                        foot,
                        ground_normal_n: normals[i],
                        side_load_n: sides[i],
                        // Touching, to within a micrometre: the lowest foot
                        // touches at t = 0 with no load yet.
                        in_contact: normals[i] > 0.0
                            || ground::penetration(foot, self.model.foot_radius_m) > -1e-6,
                    }
                })
                .collect(),
        }
    }

    /// Land under one law per strut, recording a frame per sample.
    pub fn run(mut self, laws: &mut [Damper]) -> (Vec<Frame>, EnergyAudit) {
        let m = self.model;
        self.devices = laws.iter().map(DamperLaw::device).collect();
        let n = m.legs();
        let h = m.h();
        let k = m.strut_stiffness_n_per_m;
        let mut frames = Vec::with_capacity(m.steps + 1);
        let mut audit = EnergyAudit {
            initial_j: self.energy(),
            ..Default::default()
        };
        let readings = self.read_struts();
        let mut forces: Vec<StrutForce> = readings
            .iter()
            .zip(laws.iter_mut())
            .map(|(r, l)| StrutForce::compute(k, r, l))
            .collect();
        let mut normals = vec![0.0; n];
        let mut sides = vec![0.0; n];
        frames.push(self.frame(0.0, &forces, &normals, &sides));
        for step in 1..=m.steps {
            for _ in 0..m.substeps {
                self.substep(laws, &mut forces, &mut normals, &mut sides, &mut audit, h);
            }
            frames.push(self.frame(step as f64 * m.dt_s, &forces, &normals, &sides));
            // Lying on its side, the body (which has no collider) would sink
            // through the ground: the landing is over.
            if frames.last().is_some_and(|f| f.tilt_deg() > LYING_DEG) {
                break;
            }
        }
        audit.final_j = self.energy();
        audit.residual_j =
            audit.initial_j - audit.final_j - audit.damper_j - audit.ground_j - audit.friction_j;
        (frames, audit)
    }

    fn substep(
        &mut self,
        laws: &mut [Damper],
        forces: &mut [StrutForce],
        normals: &mut [f64],
        sides: &mut [f64],
        audit: &mut EnergyAudit,
        h: f64,
    ) {
        let m = self.model;
        let k = m.strut_stiffness_n_per_m;
        let readings = self.read_struts();
        // User forces and torques both persist across steps in Rapier 0.36,
        // and `reset_forces` leaves the torques: clear both.
        for h_ in std::iter::once(self.body).chain(self.feet.iter().copied()) {
            let b = &mut self.world.bodies[h_];
            b.reset_forces(false);
            b.reset_torques(false);
        }
        let mut ground = vec![0.0; m.legs()];
        for (i, r) in readings.iter().enumerate() {
            let mut f = StrutForce::compute(k, r, &mut laws[i]);
            let device = &self.devices[i];
            if let Device::Bingham(b) = device {
                // The viscous part c0 s' acts as the viscous device's does.
                // The yield force, far too stiff about zero rate to apply
                // explicitly on a 50 kg foot, is the strut joint's velocity
                // motor, solved with the bodies: force-based, of slope
                // u f_y / v_eps about zero rate (Bingham's smoothing) and
                // capped at u f_y.
                f.damping_n = b.c0 * r.state.stroke_rate;
                let yield_n = b.yield_force(f.c_ns_per_m);
                let strut = self.world.impulse_joints.get_mut(self.struts[i], false);
                strut
                    .expect("every leg has its strut joint")
                    .data
                    .set_motor_model(JointAxis::LinX, MotorModel::ForceBased)
                    .set_motor_velocity(JointAxis::LinX, 0.0, yield_n / b.v_eps)
                    .set_motor_max_force(JointAxis::LinX, yield_n);
            } else if !device.is_viscous() {
                // The force held through the step is the one at its middle:
                // the device's state there, from the stroke rate at its start.
                let (d, v, c) = (self.device_states[i], r.state.stroke_rate, f.c_ns_per_m);
                let d_mid = device.advance(c, v, d, 0.5 * h);
                f.damping_n = device.force(c, v, &d_mid).0;
                self.device_states[i] = device.advance(c, v, d, h);
            }
            forces[i] = f;
            // The damper's work: its start share now, the rest after the step.
            audit.damper_j += f.damping_n * r.state.stroke_rate * h * start_share(&self.devices[i]);
            let push = r.axis_world * f.total_n();
            self.world.bodies[self.body].add_force_at_point(-push, r.hip_world, false);
            let foot = &mut self.world.bodies[self.feet[i]];
            foot.add_force(push, false);
            if m.ground_model == GroundModel::Contact {
                let n = ground::normal_force(
                    m.ground_stiffness_n_per_m,
                    m.ground_damping_ns_per_m,
                    ground::penetration(foot.translation(), m.foot_radius_m),
                    -foot.linvel().z,
                );
                ground[i] = n;
                if n > 0.0 {
                    let spring = m.ground_stiffness_n_per_m
                        * ground::penetration(foot.translation(), m.foot_radius_m);
                    audit.ground_j += (n - spring) * -foot.linvel().z * h;
                }
                foot.add_force(Vector::Z * n, false);
                let foot = &self.world.bodies[self.feet[i]];
                let joint = &mut self
                    .world
                    .impulse_joints
                    .get_mut(self.friction[i], false)
                    .unwrap()
                    .data;
                ground::update_friction(joint, foot, m.foot_radius_m, m.mu * n);
            }
        }
        self.world.step();
        for i in 0..m.legs() {
            let joint = self.world.impulse_joints.get(self.struts[i]).unwrap();
            sides[i] = joint.impulses[1].hypot(joint.impulses[2]) / h;
            if !self.devices[i].is_viscous() {
                let after = self.model.struts[i].read(
                    &self.world.bodies[self.body],
                    &self.world.bodies[self.feet[i]],
                );
                let rate = after.state.stroke_rate;
                audit.damper_j +=
                    forces[i].damping_n * rate * h * (1.0 - start_share(&self.devices[i]));
                if let Device::Bingham(_) = self.devices[i] {
                    // The motor's impulse is the one on the body, along the
                    // axis: resisting compression, it pulls the body back.
                    let yield_n = -joint.data.motors[JointAxis::LinX as usize].impulse / h;
                    forces[i].damping_n += yield_n;
                    // Implicit: it acts at the step's end rate.
                    audit.damper_j += yield_n * rate * h;
                }
            }
            normals[i] = match m.ground_model {
                GroundModel::Contact => ground[i],
                GroundModel::Series => self
                    .world
                    .narrow_phase
                    .contact_pair(self.foot_colliders[i], self.ground_collider.unwrap())
                    .map_or(0.0, |p| p.total_impulse().z / h),
            };
            if m.ground_model == GroundModel::Contact {
                // Friction's work: the motors' impulses against the slip they
                // stop. Rapier stores a motor's impulse as the one it applies
                // to the first body (the ground), so the foot gets its negative.
                let joint = self.world.impulse_joints.get(self.friction[i]).unwrap();
                let foot = &self.world.bodies[self.feet[i]];
                let frame = joint.data.local_frame1;
                let v = foot.velocity_at_point(frame.translation);
                let (ex, ey) = (frame.rotation * Vector::X, frame.rotation * Vector::Y);
                let [ix, iy] = [JointAxis::LinX, JointAxis::LinY]
                    .map(|a| joint.data.motors[a as usize].impulse);
                audit.friction_j += ix * v.dot(ex) + iy * v.dot(ey);
            }
        }
    }
}

/// The share of a physics step's explicit damper work booked at the step's
/// start stroke rate; the rest is booked at its end rate. A viscous force
/// follows the rate: all at the start (Bingham's c0 s' too; its yield force
/// is booked apart). A stiff hysteretic one, half and half: booked at either
/// end alone, the books miss by 1% on the booster.
fn start_share(device: &Device) -> f64 {
    match device {
        Device::Viscous | Device::Bingham(_) => 1.0,
        Device::BoucWen(_) | Device::Spencer(_) => 0.5,
    }
}

/// Land `model` with the `kind` law of `dampers` on every strut.
pub fn land(
    model: &ThreeDModel,
    dampers: &DamperSettings,
    kind: DamperKind,
) -> (LandingRun, Vec<Frame>) {
    let mut laws: Vec<Damper> = (0..model.legs())
        .map(|_| dampers.build(kind, &model.sizing))
        .collect();
    let bounds = laws[0].bounds();
    let (frames, audit) = ThreeDLanding::new(model).run(&mut laws);
    (
        LandingRun {
            force_limit: ForceLimitOutcome::sum(laws.iter().map(DamperLaw::force_limit)),
            ..figures::figures(model, &frames, audit, kind, bounds)
        },
        frames,
    )
}
