//! 1-DOF speed: one 3 s landing (stage-by-stage RK4 as the baseline, the
//! step map as shipped) and the whole of Table 2.

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use touchdown::damper::DamperKind;
use touchdown::description::{Scenario, Vehicle};
use touchdown::model::one_dof::{Integrator, OneDofLanding};
use touchdown::study::table::table;

fn landing(c: &mut Criterion) {
    let vehicle = Vehicle::study_leg();
    let scenario = Scenario::nominal();
    let mut group = c.benchmark_group("one_dof_landing_3s");
    for (name, integrator) in [
        ("stages", Integrator::Stages),
        ("step_map", Integrator::StepMap),
    ] {
        let mut l = OneDofLanding::new(&vehicle, &scenario);
        l.model.integrator = integrator;
        for kind in [DamperKind::Mr, DamperKind::Passive] {
            group.bench_function(format!("{name}/{}", kind.name()), |b| {
                b.iter(|| black_box(&l).run(&vehicle.damper, kind))
            });
        }
    }
    group.finish();
}

fn whole_table(c: &mut Criterion) {
    let vehicle = Vehicle::study_leg();
    let scenarios = Scenario::study_scenarios();
    c.bench_function("table_2_all_18_landings", |b| {
        b.iter(|| table(black_box(&vehicle), black_box(&scenarios)))
    });
}

/// What the laws beyond the study, the lag and the yielding devices cost,
/// against the study's two-state skyhook on the viscous device (baseline).
fn laws_and_devices(c: &mut Criterion) {
    use touchdown::damper::DeviceKind;
    let scenario = Scenario::nominal();
    let mut group = c.benchmark_group("one_dof_laws_3s");
    let base = Vehicle::study_leg();
    let on = |device| {
        let mut v = base.clone();
        v.damper.device.model = device;
        v
    };
    let variants: Vec<(&str, Vehicle, DamperKind)> = vec![
        ("mr_baseline", base.clone(), DamperKind::Mr),
        (
            "skyhook_continuous",
            base.clone(),
            DamperKind::SkyhookContinuous,
        ),
        ("force_limit", base.clone(), DamperKind::ForceLimit),
        ("peak_min", base.clone(), DamperKind::PeakMin),
        (
            "mr_lag_15ms",
            {
                let mut v = base.clone();
                v.damper.mr.lag_ms = 15.0;
                v
            },
            DamperKind::Mr,
        ),
        ("mr_bingham", on(DeviceKind::Bingham), DamperKind::Mr),
        ("mr_bouc_wen", on(DeviceKind::BoucWen), DamperKind::Mr),
        ("mr_spencer", on(DeviceKind::Spencer), DamperKind::Mr),
    ];
    for (name, v, kind) in &variants {
        let l = OneDofLanding::new(v, &scenario);
        group.bench_function(*name, |b| b.iter(|| black_box(&l).run(&v.damper, *kind)));
    }
    group.finish();
}

criterion_group!(benches, landing, whole_table, laws_and_devices);
criterion_main!(benches);
