//! 3D speed: one 3 s 4-leg landing, against the 1-DOF landing of the same
//! scenario as a baseline run in the same process; and the same landing
//! recorded to an .rrd, against itself unrecorded.

use criterion::{Criterion, criterion_group, criterion_main};
use rapier3d_f64::prelude::*;
use std::hint::black_box;
use touchdown::damper::DamperKind;
use touchdown::description::{GroundModel, Scenario, Vehicle};
use touchdown::model::one_dof::OneDofLanding;
use touchdown::model::three_d::{ThreeDModel, land};
use touchdown::sink::rerun::{self as rerun_sink, Recording, RecordingTarget};

/// The engine's floor under the 3D landing: a Rapier world of the same five
/// bodies stepped as often as one landing steps it (3,000 samples x 2),
/// with no joints, with the four strut joints, and with the four friction
/// joints as well, and no forces or reads of ours.
fn rapier_floor(joints: usize) -> PhysicsWorld {
    let mut world = PhysicsWorld::new();
    let ip = &mut world.integration_parameters;
    ip.dt = 0.5e-3;
    ip.num_solver_iterations = 1;
    ip.max_ccd_substeps = 0;
    let body = world.bodies.insert(
        RigidBodyBuilder::dynamic()
            .can_sleep(false)
            .additional_mass(2e4),
    );
    let ground = world.bodies.insert(RigidBodyBuilder::fixed());
    for i in 0..4 {
        let at = Vector::new(i as f64, 0.0, -4.0);
        let foot = world.bodies.insert(
            RigidBodyBuilder::dynamic()
                .can_sleep(false)
                .additional_mass(50.0)
                .translation(at),
        );
        if joints >= 4 {
            let strut = PrismaticJointBuilder::new(-Vector::Z)
                .local_anchor1(at)
                .limits([-1.5, 0.0]);
            world.impulse_joints.insert(body, foot, strut, true);
        }
        if joints >= 8 {
            let mut friction = GenericJoint::new(JointAxesMask::empty());
            for axis in [JointAxis::LinX, JointAxis::LinY] {
                friction
                    .set_motor_model(axis, MotorModel::ForceBased)
                    .set_motor_velocity(axis, 0.0, 1e15)
                    .set_motor_max_force(axis, 1e4);
            }
            world.impulse_joints.insert(ground, foot, friction, true);
        }
    }
    world
}

fn engine_floor(c: &mut Criterion) {
    let mut group = c.benchmark_group("rapier_floor_6000_steps");
    group.sample_size(20);
    for joints in [0, 4, 8] {
        group.bench_function(format!("{joints}_joints"), |b| {
            b.iter_batched_ref(
                || rapier_floor(joints),
                |world| {
                    for _ in 0..6000 {
                        world.step();
                    }
                },
                criterion::BatchSize::LargeInput,
            )
        });
    }
    group.finish();
}

fn landing_3d(c: &mut Criterion) {
    let mut group = c.benchmark_group("landing_3s");
    group.sample_size(20);
    let booster = Vehicle::load("booster").unwrap();
    let mut tilted = Scenario::nominal();
    tilted.tilt_deg = 10.0;
    group.bench_function("one_dof_baseline", |b| {
        let l = OneDofLanding::new(&booster, &tilted);
        b.iter(|| black_box(&l).run(&booster.damper, DamperKind::Mr))
    });
    let contact = ThreeDModel::new(&booster, &tilted, GroundModel::Contact, 0.6).unwrap();
    group.bench_function("booster_4_legs_contact_tilt_10", |b| {
        b.iter(|| land(black_box(&contact), &booster.damper, DamperKind::Mr))
    });
    // The same landing, recorded to an .rrd as `land` does by default.
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("bench.rrd");
    group.bench_function("booster_4_legs_contact_tilt_10_recorded", |b| {
        b.iter(|| {
            let (run, frames) = land(black_box(&contact), &booster.damper, DamperKind::Mr);
            let rec = Recording::create(&RecordingTarget::File(path.clone()), "bench").unwrap();
            rerun_sink::log_ground(rec.stream(), 1).unwrap();
            rerun_sink::log_3d(rec.stream(), &contact, "mr", 0, &frames).unwrap();
            rerun_sink::send_blueprint(rec.stream(), true).unwrap();
            rec.finish().unwrap();
            run
        })
    });
    let paper = Vehicle::load("paper-leg").unwrap();
    let series = ThreeDModel::new(&paper, &Scenario::nominal(), GroundModel::Series, 0.6).unwrap();
    group.bench_function("paper_leg_4_legs_series", |b| {
        b.iter(|| land(black_box(&series), &paper.damper, DamperKind::Mr))
    });
    group.finish();
}

/// The yielding MR devices in 3D, against the viscous one in the same run.
fn devices_3d(c: &mut Criterion) {
    use touchdown::damper::DeviceKind;
    let mut group = c.benchmark_group("landing_3s_devices");
    group.sample_size(10);
    let mut tilted = Scenario::nominal();
    tilted.tilt_deg = 10.0;
    for device in DeviceKind::ALL {
        let mut booster = Vehicle::load("booster").unwrap();
        booster.damper.device.model = device;
        let model = ThreeDModel::new(&booster, &tilted, GroundModel::Contact, 0.6).unwrap();
        group.bench_function(device.name(), |b| {
            b.iter(|| land(black_box(&model), &booster.damper, DamperKind::Mr))
        });
    }
    group.finish();
}

criterion_group!(benches, landing_3d, engine_floor, devices_3d);
criterion_main!(benches);
