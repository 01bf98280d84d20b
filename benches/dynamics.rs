//! Benchmarks of the integrated spring wing (seed 004): one periodic steady state (Newton
//! shooting with the variational equations) plus its sampled cycle of 180 samples, at the
//! seed's parameters and 0.7 Hz, pitch a quarter period ahead; and the whole 25 x 21 map of
//! `problems/seed004_spring_wing.toml` (525 points and the refinement of each phase's
//! resonance) on one thread (its target: under 5 s). The passive hand wing (seed 002): one
//! unfolding of three wingbeats at the seed's fold ratio 2.5 and 14 Hz (target: under 2 ms),
//! and the whole `problems/seed002_unfolding.toml` with its eight sweeps (target: under 5 s).
//! The whole ornithopter in free flight (seed 003 chapter 7): one 10 s flight of
//! `problems/seed003_flight_example.toml` on one core (target: under 0.5 s), its trim, and
//! the 70-cell safe-zone chart of `problems/seed003_safe_zone.toml` on every core (target:
//! under 10 s).

use criterion::{criterion_group, criterion_main, Criterion};
use flapsynth::dynamics::spring_wing::SpringWing;
use flapsynth::optimize::Study;
use flapsynth::problem::Problem;
use std::hint::black_box;
use std::time::Duration;

fn steady_state(c: &mut Criterion) {
    let wing = SpringWing::seed004(0.7, 90f64.to_radians());
    c.bench_function("spring_wing_steady_state", |b| {
        b.iter(|| black_box(&wing).steady_state().unwrap())
    });
    c.bench_function("spring_wing_steady_cycle_180", |b| {
        b.iter(|| black_box(&wing).cycle(180).unwrap())
    });
}

fn whole_map(c: &mut Criterion) {
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("problems/seed004_spring_wing.toml");
    let problem = Problem::load(&path).unwrap();
    let one = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    let mut group = c.benchmark_group("spring_wing_map");
    group.sample_size(10);
    group.measurement_time(Duration::from_secs(30));
    group.bench_function("seed004_map_one_thread", |b| {
        b.iter(|| one.install(|| Study::run(black_box(&problem)).unwrap()))
    });
    group.finish();
}

fn unfolding(c: &mut Criterion) {
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("problems/seed002_unfolding.toml");
    let problem = Problem::load(&path).unwrap();
    let model = problem.mechanism.build().unwrap();
    let hand = model.outputs.passive_hand.as_ref().unwrap();
    let mut wing = flapsynth::analysis::unfolding::driven_wing(&model, hand).unwrap();
    wing.wingbeats = 3.0;
    c.bench_function("unfolding_3_wingbeats", |b| {
        b.iter(|| black_box(&wing).simulate().unwrap())
    });
    let mut group = c.benchmark_group("unfolding_sweeps");
    group.sample_size(10);
    group.bench_function("seed002_unfolding_file", |b| {
        b.iter(|| Study::run(black_box(&problem)).unwrap())
    });
    group.finish();
}

fn free_flight(c: &mut Criterion) {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let problem = Problem::load(&root.join("problems/seed003_flight_example.toml")).unwrap();
    let spec = problem.simulation.as_ref().unwrap();
    let bird = spec.ornithopter(None).unwrap();
    let (speed, bounds) = spec.trim_bounds().unwrap();
    let mut group = c.benchmark_group("free_flight");
    group.sample_size(10);
    group.bench_function("flight_10s", |b| {
        b.iter(|| {
            black_box(&bird)
                .fly(spec.start(), spec.duration_s, spec.tolerance)
                .unwrap()
        })
    });
    group.bench_function("trim", |b| {
        b.iter(|| black_box(&bird).trim(speed, &bounds).unwrap())
    });
    let chart = Problem::load(&root.join("problems/seed003_safe_zone.toml")).unwrap();
    group.measurement_time(Duration::from_secs(60));
    group.bench_function("seed003_safe_zone_70_cells", |b| {
        b.iter(|| Study::run(black_box(&chart)).unwrap())
    });
    group.finish();
}

criterion_group!(benches, steady_state, whole_map, unfolding, free_flight);
criterion_main!(benches);
