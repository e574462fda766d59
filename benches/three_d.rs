//! 3D speed: one 3 s 4-leg landing, against the 1-DOF landing of the same
//! scenario as a baseline run in the same process; and the same landing
//! recorded to an .rrd, against itself unrecorded.

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use touchdown::damper::DamperKind;
use touchdown::description::{GroundModel, Scenario, Vehicle};
use touchdown::model::one_dof::OneDofLanding;
use touchdown::model::three_d::{ThreeDModel, land};
use touchdown::sink::rerun::{self as rerun_sink, Recording, RecordingTarget};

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

criterion_group!(benches, landing_3d);
criterion_main!(benches);
