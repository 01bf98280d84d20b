//! Benchmark of a manufacturing-tolerance analysis
//! ([`flapsynth::evaluate::tolerance::analyse`]): 10,000 builds of the single-crank optimum
//! (`problems/seed003_single_crank.toml`, every length within +-0.1 mm) with their
//! sensitivities, on every core. The search that finds the optimum runs once, before the
//! timing. Target: under 2 s.

use criterion::{criterion_group, criterion_main, Criterion};
use flapsynth::evaluate::tolerance::{analyse, Setting};
use flapsynth::optimize::Study;
use flapsynth::problem::Problem;
use std::hint::black_box;
use std::path::Path;
use std::time::Duration;

fn tolerance(c: &mut Criterion) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("problems/seed003_single_crank.toml");
    let problem = Problem::load(&path).expect("the committed problem loads");
    let study = Study::design_only(&problem, true).expect("the search runs");
    let optimum = &study.search.as_ref().expect("the file searches").best.spec;
    let tolerance = problem
        .tolerance
        .as_ref()
        .expect("the file has [tolerance]");
    let setting = Setting::of(&problem, &problem.analysis);
    let mut group = c.benchmark_group("tolerance");
    group.sample_size(10);
    group.measurement_time(Duration::from_secs(10));
    group.bench_function("single_crank_optimum_10000_builds", |b| {
        b.iter(|| {
            analyse(&setting, black_box(optimum), tolerance, 10_000, "optimum")
                .expect("the optimum is evaluated")
        })
    });
    group.finish();
}

criterion_group!(benches, tolerance);
criterion_main!(benches);
