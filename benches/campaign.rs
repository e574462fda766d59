//! Campaign throughput: landings per second of a dispersed 1-DOF campaign on
//! one thread and on two (the scaling), against one 1-DOF landing run in the
//! same process as the baseline; and a small 3D campaign on one and two.

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use std::hint::black_box;
use touchdown::campaign;
use touchdown::damper::DamperKind;
use touchdown::description::{Campaign, Scenario, Vehicle};
use touchdown::model::ModelKind;
use touchdown::model::one_dof::OneDofLanding;

fn pool(threads: usize) -> rayon::ThreadPool {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap()
}

fn one_dof_campaign(c: &mut Criterion) {
    let mut group = c.benchmark_group("campaign_1dof");
    group.sample_size(20);
    let booster = Vehicle::load("booster").unwrap();
    let landing = OneDofLanding::new(&booster, &Scenario::nominal());
    group.throughput(Throughput::Elements(1));
    group.bench_function("one_landing_baseline", |b| {
        b.iter(|| black_box(&landing).run(&booster.damper, DamperKind::Mr))
    });
    let shipped = Campaign::load("dispersed-s2").unwrap();
    let samples = 10_000;
    group.throughput(Throughput::Elements(
        (samples * shipped.campaign.dampers.len()) as u64,
    ));
    for threads in [1, 2] {
        let pool = pool(threads);
        group.bench_function(format!("10000_samples_x2_laws_{threads}_threads"), |b| {
            b.iter(|| pool.install(|| campaign::run(black_box(&shipped), 0..samples, &|_| {})))
        });
    }
    group.finish();
}

/// The same 512 dispersed landings stepped one at a time (the baseline),
/// two and four side by side.
fn lanes(c: &mut Criterion) {
    let mut group = c.benchmark_group("one_dof_lanes_512_landings");
    group.sample_size(20);
    let shipped = Campaign::load("dispersed-s2").unwrap();
    let prepared: Vec<(Vehicle, OneDofLanding)> = (0..256)
        .map(|i| {
            let (v, s) = shipped.apply(&shipped.draw(i));
            let l = OneDofLanding::new(&v, &s);
            (v, l)
        })
        .collect();
    let jobs: Vec<_> = prepared
        .iter()
        .flat_map(|(v, l)| [DamperKind::Mr, DamperKind::Passive].map(|k| (l, &v.damper, k)))
        .collect();
    group.throughput(Throughput::Elements(jobs.len() as u64));
    group.bench_function("one_by_one", |b| {
        b.iter(|| {
            jobs.iter()
                .map(|(l, d, k)| l.run(d, *k).peak_total_n())
                .sum::<f64>()
        })
    });
    fn side_by_side<const L: usize>(
        jobs: &[(
            &OneDofLanding,
            &touchdown::damper::DamperSettings,
            DamperKind,
        )],
    ) -> f64 {
        jobs.chunks_exact(L)
            .flat_map(|g| OneDofLanding::run_lanes::<L>(g.try_into().unwrap()))
            .map(|r| r.peak_total_n())
            .sum()
    }
    group.bench_function("2_lanes", |b| {
        b.iter(|| side_by_side::<2>(black_box(&jobs)))
    });
    group.bench_function("4_lanes", |b| {
        b.iter(|| side_by_side::<4>(black_box(&jobs)))
    });
    group.finish();
}

fn three_d_campaign(c: &mut Criterion) {
    let mut group = c.benchmark_group("campaign_3d");
    group.sample_size(10);
    let mut shipped = Campaign::load("dispersed-s2").unwrap();
    shipped.campaign.model = ModelKind::ThreeD;
    let samples = 8;
    group.throughput(Throughput::Elements(
        (samples * shipped.campaign.dampers.len()) as u64,
    ));
    for threads in [1, 2] {
        let pool = pool(threads);
        group.bench_function(format!("8_samples_x2_laws_{threads}_threads"), |b| {
            b.iter(|| pool.install(|| campaign::run(black_box(&shipped), 0..samples, &|_| {})))
        });
    }
    group.finish();
}

criterion_group!(benches, one_dof_campaign, lanes, three_d_campaign);
criterion_main!(benches);
