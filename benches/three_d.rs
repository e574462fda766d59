//! 3D speed.
//!
//! First, the targets: CPU time of one `land --legs 4 --tilt 10 --damper
//! mr` landing and of a 3D campaign's landing on one thread, each beside
//! MuJoCo's C engine landing the same booster (`../shared/peers/
//! mujoco_speed.py`, `rollout_cpu_ms`), measured in the same run,
//! interleaved, as ratios. MuJoCo is timed when a Python with `mujoco` is
//! found (`TOUCHDOWN_MUJOCO_PYTHON`, else `.venv-peers/bin/python`; the
//! guide's speed page, docs/guide/speed.md, says how to make it); without
//! it the table says so.
//!
//! Then criterion's figures: the landing against the 1-DOF landing of the
//! same scenario as a baseline in the same process; the landing recorded to
//! an .rrd; the yielding devices against the viscous one.

use criterion::{Criterion, criterion_group};
use std::hint::black_box;
use std::path::PathBuf;
use std::process::Command;
use touchdown::campaign;
use touchdown::damper::DamperKind;
use touchdown::description::{Campaign, EngineKind, GroundModel, Scenario, Vehicle};
use touchdown::model::ModelKind;
use touchdown::model::one_dof::OneDofLanding;
use touchdown::model::three_d::{ThreeDModel, land};
use touchdown::sink::rerun::{self as rerun_sink, Recording, RecordingTarget};

/// This thread's CPU time (s).
fn thread_cpu_s() -> f64 {
    let mut t = libc::timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: clock_gettime writes one timespec through a valid pointer.
    unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut t) };
    t.tv_sec as f64 + t.tv_nsec as f64 * 1e-9
}

fn median(mut x: Vec<f64>) -> f64 {
    x.sort_by(f64::total_cmp);
    x[x.len() / 2]
}

/// One figure's rounds: each round's median, and the least of every
/// repetition of every round. The shared VM slows in bursts of seconds
/// (contention only adds time), so the least is the other honest reading
/// of a CPU time: the table prints both.
#[derive(Default)]
struct Rounds {
    medians: Vec<f64>,
    least: Option<f64>,
}

impl Rounds {
    fn add(&mut self, reps: Vec<f64>) {
        let least = reps.iter().copied().fold(f64::INFINITY, f64::min);
        self.least = Some(self.least.map_or(least, |l| l.min(least)));
        self.medians.push(median(reps));
    }

    /// The median of the rounds' medians, and the least.
    fn read(self) -> (f64, f64) {
        let least = self.least.unwrap_or(f64::NAN);
        (median(self.medians), least)
    }
}

/// The tilted booster over MuJoCo's 3 s (`--duration 3`: not run until
/// decided, which may end sooner).
fn tilted() -> Scenario {
    let mut s = Scenario::nominal();
    s.tilt_deg = 10.0;
    three_s(s)
}

/// A scenario run for 3 s, as the benchmarks' names say.
fn three_s(mut s: Scenario) -> Scenario {
    s.sim.duration_s = Some(3.0);
    s
}

fn on(engine: EngineKind, mut s: Scenario) -> Scenario {
    s.sim.engine = engine;
    s
}

/// CPU ms of each of `reps` `land --legs 4 --tilt 10 --damper mr`
/// landings, on the booster's own ground or on `ground`.
fn touchdown_landing_ms(engine: EngineKind, ground: Option<GroundModel>, reps: usize) -> Vec<f64> {
    let booster = Vehicle::load("booster").unwrap();
    let mut scenario = on(engine, tilted());
    scenario.ground_model = ground;
    let model = ThreeDModel::resolved(&booster, &scenario).unwrap();
    (0..reps)
        .map(|_| {
            let t0 = thread_cpu_s();
            black_box(land(black_box(&model), &booster.damper, DamperKind::Mr));
            (thread_cpu_s() - t0) * 1e3
        })
        .collect()
}

/// CPU ms per landing of each of `reps` 3D campaigns (the shipped
/// dispersed S2, both laws) on one thread.
fn touchdown_campaign_ms(engine: EngineKind, samples: usize, reps: usize) -> Vec<f64> {
    let mut shipped = Campaign::load("dispersed-s2").unwrap();
    shipped.campaign.model = ModelKind::ThreeD;
    shipped.campaign.engine = Some(engine);
    shipped.scenario.sim.engine = engine;
    shipped.scenario.sim.duration_s = Some(3.0);
    let landings = (samples * shipped.campaign.dampers.len()) as f64;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    (0..reps)
        .map(|_| {
            pool.install(|| {
                let t0 = thread_cpu_s();
                black_box(campaign::run(&shipped, 0..samples, &|_| {}).unwrap());
                (thread_cpu_s() - t0) * 1e3 / landings
            })
        })
        .collect()
}

/// How a floor row builds the booster in Rapier.
#[derive(Clone, Copy)]
enum Floor {
    /// The engine's way on the compliant grounds: each foot on an impulse
    /// prismatic joint holding it on the strut's axis (two rows), its
    /// rotation locked, the limit row off (armed only near a limit).
    Impulse,
    /// The same joints with all five rows and the limit row, the foot
    /// turning with the body through them (the engine until 2026-12-23;
    /// still the series ground's).
    FiveRows,
    /// The legs as links of one multibody rooted at the body (reduced
    /// coordinates: no joint constraints to assemble).
    Multibody,
}

/// Median CPU ms per landing of Rapier's own floor under the booster: its
/// body and four feet on four prismatic joints (the engine's settings, 1
/// ms, 3,000 steps), stepped with nothing else, or with one force written
/// on each body every step (as the engine writes the struts' and the
/// ground's; a jointed body written to re-assembles the joints): what a
/// landing in Rapier cannot go under. `landings` boosters share one world,
/// 20 m apart (a campaign's lever: the joints of several landings solved
/// side by side).
fn rapier_floor_ms(floor: Floor, landings: usize, write_forces: bool, reps: usize) -> f64 {
    use rapier3d_f64::prelude::*;
    let booster = Vehicle::load("booster").unwrap();
    let model = ThreeDModel::resolved(&booster, &tilted()).unwrap();
    median(
        (0..reps)
            .map(|_| {
                let mut world = PhysicsWorld::new();
                world.gravity = Vector::new(0.0, 0.0, -9.81);
                let ip = &mut world.integration_parameters;
                ip.dt = 1e-3;
                ip.num_solver_iterations = 1;
                ip.max_ccd_substeps = 0;
                let mut handles = vec![];
                for l in 0..landings {
                    let mut pose = model.initial_pose;
                    pose.translation.x += 20.0 * l as f64;
                    let body = world.bodies.insert(
                        RigidBodyBuilder::dynamic()
                            .pose(pose)
                            .additional_mass_properties(MassProperties::new(
                                model.body_com,
                                model.body_mass_kg,
                                model.body_inertia,
                            ))
                            .can_sleep(false),
                    );
                    handles.push(body);
                    for s in &model.struts {
                        let mut foot = RigidBodyBuilder::dynamic()
                            .pose(Pose::from_parts(
                                pose.transform_point(s.extended_foot),
                                pose.rotation,
                            ))
                            .additional_mass_properties(MassProperties::new(
                                Vector::ZERO,
                                model.foot_mass_kg,
                                Vector::splat(1.8),
                            ))
                            .can_sleep(false);
                        if matches!(floor, Floor::Impulse) {
                            foot = foot.lock_rotations();
                        }
                        let foot = world.bodies.insert(foot);
                        let mut joint = PrismaticJointBuilder::new(s.axis)
                            .local_anchor1(s.extended_foot)
                            .local_anchor2(Vector::ZERO)
                            .limits([-model.stroke_limit_m, 0.0])
                            .build()
                            .data;
                        if matches!(floor, Floor::Impulse) {
                            joint.locked_axes = JointAxesMask::LIN_Y | JointAxesMask::LIN_Z;
                            joint.limit_axes = JointAxesMask::empty();
                        }
                        match floor {
                            Floor::Impulse | Floor::FiveRows => {
                                world.impulse_joints.insert(body, foot, joint, true);
                            }
                            Floor::Multibody => {
                                world
                                    .multibody_joints
                                    .insert(body, foot, joint, true)
                                    .expect("a tree of joints");
                            }
                        }
                        handles.push(foot);
                    }
                }
                let t0 = thread_cpu_s();
                for _ in 0..3000 {
                    if write_forces {
                        for h in &handles {
                            let b = &mut world.bodies[*h];
                            b.reset_forces(false);
                            b.add_force(Vector::new(0.0, 0.0, 1.0), false);
                        }
                    }
                    world.step();
                }
                black_box(&world);
                (thread_cpu_s() - t0) * 1e3 / landings as f64
            })
            .collect(),
    )
}

fn mujoco_python() -> Option<PathBuf> {
    std::env::var_os("TOUCHDOWN_MUJOCO_PYTHON")
        .map(PathBuf::from)
        .or_else(|| {
            let p = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(".venv-peers/bin/python");
            p.exists().then_some(p)
        })
}

/// MuJoCo's version and CPU ms per landing of five rollouts after a warm
/// one, as the shared peer script's `rollout_cpu_ms` times them (its
/// model, its `run_rollout`), each kept for the least.
fn mujoco_ms(python: &PathBuf) -> Result<(String, Vec<f64>), String> {
    let peers = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../shared/peers");
    let out = Command::new(python)
        .arg("-c")
        .arg(format!(
            "import sys; sys.path.insert(0, {:?}); import mujoco_speed as s\n\
             m = s.mujoco.MjModel.from_xml_string(s.xml('Euler')); d = s.mujoco.MjData(m)\n\
             s.run_rollout(m, d, 1)\n\
             print(s.mujoco.__version__, *[s.run_rollout(m, d, 1)[0][1] * 1e3 for _ in range(5)])",
            peers.display().to_string()
        ))
        .output()
        .map_err(|e| format!("cannot run {}: {e}", python.display()))?;
    if !out.status.success() {
        return Err(String::from_utf8_lossy(&out.stderr).trim().to_string());
    }
    let text = String::from_utf8_lossy(&out.stdout);
    let (version, ms) = text
        .trim()
        .split_once(' ')
        .ok_or_else(|| format!("MuJoCo's figure did not parse: {text}"))?;
    let ms = ms
        .split_whitespace()
        .map(str::parse)
        .collect::<Result<Vec<f64>, _>>()
        .map_err(|e| format!("MuJoCo's figure did not parse: {e}"))?;
    Ok((version.to_string(), ms))
}

/// The targets' table: touchdown and MuJoCo, interleaved, medians of five
/// rounds (the shared VM has bursts of a second or so at two thirds speed),
/// and beside them the least of every repetition's CPU time, each side's.
fn versus_mujoco() {
    println!("== 3D speed against MuJoCo (CPU ms per 3 s landing, same run)");
    let python = mujoco_python();
    // Per engine: a landing and a campaign's landing; the targets of
    // issue #20 (Rapier <= 1.0x and 0.8x, reduced <= 0.5x both).
    let engines = [
        (EngineKind::Rapier, 1.0, 0.8),
        (EngineKind::Reduced, 0.5, 0.5),
    ];
    let mut ours: Vec<(Rounds, Rounds)> = engines.iter().map(|_| Default::default()).collect();
    // Rapier's floors, the designs beside the engine (guide, speed page).
    let floors = [
        (
            "Rapier's floor: body, 4 feet, 4 joints",
            Floor::Impulse,
            1,
            false,
        ),
        (
            "  the same, a force written per body",
            Floor::Impulse,
            1,
            true,
        ),
        (
            "  the same, five-row joints with limits",
            Floor::FiveRows,
            1,
            true,
        ),
        (
            "  the same, 16 landings in one world",
            Floor::Impulse,
            16,
            true,
        ),
        (
            "  the legs as multibody links, forces",
            Floor::Multibody,
            1,
            true,
        ),
    ];
    let mut floor_ms = vec![vec![]; floors.len()];
    // Rapier's own contact holding the feet (the series ground: a rigid
    // support, the compliance in the strut), against the compliant
    // ground's law and friction written as forces.
    let mut native = Rounds::default();
    let mut theirs = Rounds::default();
    let mut version = String::new();
    for _ in 0..5 {
        if let Some(p) = &python {
            match mujoco_ms(p) {
                Ok((v, ms)) => {
                    version = v;
                    theirs.add(ms);
                }
                Err(e) => println!("   MuJoCo not measured: {e}"),
            }
        }
        for ((engine, _, _), (land, camp)) in engines.iter().zip(ours.iter_mut()) {
            land.add(touchdown_landing_ms(*engine, None, 15));
            camp.add(touchdown_campaign_ms(*engine, 16, 3));
        }
        native.add(touchdown_landing_ms(
            EngineKind::Rapier,
            Some(GroundModel::Series),
            15,
        ));
        for ((_, floor, landings, forces), ms) in floors.iter().zip(floor_ms.iter_mut()) {
            ms.push(rapier_floor_ms(*floor, *landings, *forces, 5));
        }
    }
    let mj = (!theirs.medians.is_empty()).then(|| theirs.read());
    match mj {
        Some((mj, least)) => println!(
            "   MuJoCo {version} C rollout (its own contact, Euler, 1 ms): {mj:.2} ms (least {least:.2})"
        ),
        None => println!("   MuJoCo not measured: no Python with mujoco (see docs/guide/speed.md)"),
    }
    for ((engine, land_target, camp_target), (land, camp)) in engines.iter().zip(ours) {
        for (what, (ms, least), target) in [
            (
                "land --legs 4 --tilt 10 --damper mr",
                land.read(),
                land_target,
            ),
            (
                "3D campaign, one thread, per landing",
                camp.read(),
                camp_target,
            ),
        ] {
            let ratio = mj.map_or(String::new(), |(mj, mj_least)| {
                format!(
                    " = {:.2}x MuJoCo (target <= {target}x); least {least:.2} ms = {:.2}x",
                    ms / mj,
                    least / mj_least
                )
            });
            println!("   {engine:8} {what:38} {ms:6.2} ms{ratio}");
        }
    }
    let native = ("Rapier, series ground (Rapier's contact)", native.read().0);
    for (what, ms) in std::iter::once(native).chain(
        floors
            .iter()
            .zip(floor_ms)
            .map(|((what, ..), ms)| (*what, median(ms))),
    ) {
        let ratio = mj.map_or(String::new(), |(mj, _)| {
            format!(" = {:.2}x MuJoCo", ms / mj)
        });
        println!("   {what:47} {ms:6.2} ms{ratio}");
    }
}

fn landing_3d(c: &mut Criterion) {
    let mut group = c.benchmark_group("landing_3s");
    group.sample_size(20);
    let booster = Vehicle::load("booster").unwrap();
    let tilted = tilted();
    group.bench_function("one_dof_baseline", |b| {
        let l = OneDofLanding::new(&booster, &tilted);
        b.iter(|| black_box(&l).run(&booster.damper, DamperKind::Mr))
    });
    for engine in EngineKind::ALL {
        let model = ThreeDModel::new(
            &booster,
            &on(engine, tilted.clone()),
            GroundModel::Contact,
            0.6,
        )
        .unwrap();
        group.bench_function(format!("booster_4_legs_contact_tilt_10_{engine}"), |b| {
            b.iter(|| land(black_box(&model), &booster.damper, DamperKind::Mr))
        });
    }
    let contact = ThreeDModel::new(&booster, &tilted, GroundModel::Contact, 0.6).unwrap();
    // The same landing, recorded to an .rrd as `land` does by default.
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("bench.rrd");
    group.bench_function("booster_4_legs_contact_tilt_10_recorded", |b| {
        b.iter(|| {
            let (run, frames) = land(black_box(&contact), &booster.damper, DamperKind::Mr);
            let rec = Recording::create(&RecordingTarget::File(path.clone()), "bench").unwrap();
            rerun_sink::log_ground(rec.stream(), 1).unwrap();
            rerun_sink::log_3d(rec.stream(), &contact, DamperKind::Mr, 0, &frames).unwrap();
            rerun_sink::send_blueprint(
                rec.stream(),
                rerun_sink::Layout::Landing3d { dampers: &["mr"] },
            )
            .unwrap();
            rec.finish().unwrap();
            run
        })
    });
    let paper = Vehicle::load("paper-leg").unwrap();
    let series = ThreeDModel::new(
        &paper,
        &three_s(Scenario::nominal()),
        GroundModel::Series,
        0.6,
    )
    .unwrap();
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
    for device in DeviceKind::ALL {
        let mut booster = Vehicle::load("booster").unwrap();
        booster.damper.device.model = device;
        let model = ThreeDModel::new(&booster, &tilted(), GroundModel::Contact, 0.6).unwrap();
        group.bench_function(device.name(), |b| {
            b.iter(|| land(black_box(&model), &booster.damper, DamperKind::Mr))
        });
    }
    group.finish();
}

/// The grounds in 3D, against flat spring ground in the same run: soil
/// (its branch per foot), a rock primitive, and the rock-field heightfield
/// (parry3d's nearest-point query per foot and step).
fn grounds_3d(c: &mut Criterion) {
    let mut group = c.benchmark_group("landing_3s_grounds");
    group.sample_size(10);
    let booster = Vehicle::load("booster").unwrap();
    let terrain = |name: &str| {
        three_s(
            Scenario::load(&format!(
                "{}/scenarios/terrain/{name}.toml",
                env!("CARGO_MANIFEST_DIR")
            ))
            .unwrap(),
        )
    };
    for (name, scenario, ground) in [
        (
            "flat_contact_baseline",
            three_s(Scenario::nominal()),
            GroundModel::Contact,
        ),
        ("flat_soil", three_s(Scenario::nominal()), GroundModel::Soil),
        (
            "rock_under_leg_2",
            terrain("rock-under-leg-2"),
            GroundModel::Contact,
        ),
        (
            "rock_field_heightfield",
            terrain("rock-field"),
            GroundModel::Contact,
        ),
    ] {
        let model = ThreeDModel::new(&booster, &scenario, ground, 0.6).unwrap();
        group.bench_function(name, |b| {
            b.iter(|| land(black_box(&model), &booster.damper, DamperKind::Mr))
        });
    }
    group.finish();
}

/// A 12 deg ramp as a heightfield at ever finer spacings, on both engines,
/// against the same ramp at 25 cm in the same run: what a heightfield's
/// fineness costs (the terrain's pyramid query, issue #25 item 9). A 1 s
/// landing, the booster at 1 m/s.
fn heightfield_spacing_3d(c: &mut Criterion) {
    use std::sync::Arc;
    use touchdown::description::terrain::Heightfield;
    let mut group = c.benchmark_group("landing_1s_ramp_spacing");
    group.sample_size(10);
    let booster = Vehicle::load("booster").unwrap();
    let rise = 12f64.to_radians().tan();
    // The contact ground (the vehicle's), and the series ground's rigid
    // support, which Rapier's contact solves.
    let grounds = [("", None), ("series_", Some(GroundModel::Series))];
    for (engine, (ground, model)) in EngineKind::ALL
        .into_iter()
        .flat_map(|e| grounds.map(|g| (e, g)))
    {
        for (name, spacing) in [("25cm_baseline", 0.25), ("5cm", 0.05), ("2cm", 0.02)] {
            let mut s = on(engine, Scenario::nominal());
            s.velocity_mps = 1.0;
            s.sim.duration_s = Some(1.0);
            let n = (12.0 / spacing) as usize + 1;
            s.terrain.heightfield = Some("ramp".into());
            s.terrain.grid = Some(Arc::new(Heightfield {
                spacing_m: spacing,
                origin_m: Some([-6.0, -6.0]),
                heights_m: (0..n)
                    .map(|_| (0..n).map(|i| rise * (i as f64 * spacing - 6.0)).collect())
                    .collect(),
            }));
            let model = match model {
                Some(g) => ThreeDModel::new(&booster, &s, g, booster.ground.mu()).unwrap(),
                None => ThreeDModel::resolved(&booster, &s).unwrap(),
            };
            group.bench_function(format!("{engine}_{ground}{name}"), |b| {
                b.iter(|| land(black_box(&model), &booster.damper, DamperKind::Mr))
            });
        }
    }
    group.finish();
}

criterion_group!(
    benches,
    landing_3d,
    devices_3d,
    grounds_3d,
    heightfield_spacing_3d
);

fn main() {
    versus_mujoco();
    benches();
    Criterion::default().configure_from_args().final_summary();
}
