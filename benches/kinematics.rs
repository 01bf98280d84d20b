//! Benchmarks of the seed-003 single-crank four-bar (13 / 64 / 31 / 58 mm, base vertical,
//! crossed circuit): one 360-step crank cycle of positions and transmission angle (the inner
//! loop of every evaluation), the same with velocities and accelerations, the stages of one
//! evaluation on their own (building the model, sampling the cycle, the analysis), one whole
//! evaluation of the seed problem (with refined extremes and constraint margins; as a search
//! makes it, and with the traced tip path's shape as well), and the
//! problem's whole optimisation study.
//!
//! Also the two-sided folding wing of seed 001 (`problems/seed001_fold_wing.toml`): one
//! 360-step cycle of every point's position and velocity; and the whole study of the
//! figure-eight fold synthesis (`problems/figure_eight_fold.toml`: particle swarm, polish,
//! SQP and landing), whose command-line run should stay under 5 s.
//!
//! The cycle benchmarks report crank steps per second (360 elements per cycle).

use criterion::{criterion_group, criterion_main, Criterion, SamplingMode, Throughput};
use flapsynth::evaluate::{evaluate, evaluate_with_loads};
use flapsynth::linkage::cycle::{CrankTable, CycleArrays, Rates};
use flapsynth::linkage::fourbar::{Circuit, FourBar, FourBarMechanism};
use flapsynth::linkage::mechanism::CrankState;
use flapsynth::linkage::signals::dyad_transmission;
use flapsynth::linkage::{Mechanism, Pose};
use flapsynth::motion::Motion;
use flapsynth::optimize::Study;
use flapsynth::problem::{MechanismSpec, Problem};
use flapsynth::{analyze, Kind, Shapes};
use std::f64::consts::TAU;
use std::hint::black_box;
use std::path::Path;
use std::time::Duration;

const STEPS: usize = 360;
const MM: f64 = 1e-3;

/// The seed single-crank design, as in `problems/seed003_single_crank.toml`.
fn seed_linkage() -> FourBarMechanism {
    let mut bar = FourBar::new(
        13.0 * MM,
        64.0 * MM,
        31.0 * MM,
        58.0 * MM,
        90f64.to_radians(),
        Circuit::Crossed,
    );
    bar.wing_length = 120.0 * MM;
    bar.mechanism().expect("the seed design is well defined")
}

fn seed_problem() -> Problem {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("problems/seed003_single_crank.toml");
    Problem::load(&path).unwrap_or_else(|e| panic!("{e}"))
}

fn cycle(c: &mut Criterion) {
    let linkage = seed_linkage();
    let mechanism = &linkage.mechanism;
    let mut group = c.benchmark_group("kinematics");
    // Crank steps per second; a longer measurement than the default, against the noise of a
    // shared machine.
    group
        .throughput(Throughput::Elements(STEPS as u64))
        .measurement_time(Duration::from_secs(10));

    // Every point over the turn at once on the shared crank table, and the transmission
    // angle's cosine at every sample (its extremes need no arccosine per sample).
    let table = CrankTable::new(STEPS);
    let mut arrays = CycleArrays::default();
    let mut cosines = Vec::with_capacity(STEPS);
    group.bench_function("four_bar_cycle_360", |b| {
        b.iter(|| {
            mechanism
                .sweep_arrays(black_box(&table), Rates::None, &mut arrays)
                .expect("the seed design turns fully");
            arrays.transmission_cosines(mechanism, linkage.b, &mut cosines);
            black_box((&arrays, &cosines));
        })
    });
    // The point-by-point solver, an arccosine per sample: the reference the arrays are held
    // to.
    group.bench_function("four_bar_cycle_360_point_by_point", |b| {
        b.iter(|| {
            mechanism
                .sweep_positions(STEPS, |_, _, position| {
                    black_box(position);
                    black_box(dyad_transmission(mechanism, linkage.b, position));
                })
                .expect("the seed design turns fully")
        })
    });

    // At the problem's 4 Hz crank.
    let speed = TAU * 4.0;
    let mut pose = Pose::default();
    group.bench_function("four_bar_cycle_360_full_kinematics", |b| {
        b.iter(|| {
            for k in 0..STEPS {
                let angle = TAU * k as f64 / STEPS as f64;
                mechanism
                    .solve(CrankState::steady(angle, speed), &mut pose)
                    .expect("the seed design turns fully");
                black_box(&pose);
                black_box(dyad_transmission(mechanism, linkage.b, &pose.position));
            }
        })
    });
    let fold = fold_wing_mechanism();
    let speed = TAU * 5.0;
    group.bench_function("fold_wing_cycle_360_positions_velocities", |b| {
        b.iter(|| {
            fold.sweep_arrays(black_box(&table), Rates::Velocities, &mut arrays)
                .expect("the seed fold wing turns fully");
            black_box(&arrays);
        })
    });
    group.bench_function(
        "fold_wing_cycle_360_positions_velocities_point_by_point",
        |b| {
            b.iter(|| {
                for k in 0..STEPS {
                    let angle = TAU * k as f64 / STEPS as f64;
                    fold.solve_velocities(CrankState::steady(angle, speed), &mut pose)
                        .expect("the seed fold wing turns fully");
                    black_box(&pose);
                }
            })
        },
    );
    group.finish();
}

/// The folding wing's mechanism, of `problems/seed001_fold_wing.toml`.
fn fold_wing_mechanism() -> Mechanism {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("problems/seed001_fold_wing.toml");
    let problem = Problem::load(&path).unwrap_or_else(|e| panic!("{e}"));
    match &problem.mechanism {
        MechanismSpec::FoldWing(spec) => spec.build().expect("well defined").mechanism,
        _ => panic!("seed001_fold_wing.toml holds a fold wing"),
    }
}

/// The stages of one evaluation of the seed single crank, each on its own: the model built
/// from the file's section, one sampled cycle, and the analysis of that cycle.
fn stages(c: &mut Criterion) {
    let problem = seed_problem();
    let mut group = c.benchmark_group("stages");
    group.bench_function("build_model_four_bar", |b| {
        b.iter(|| black_box(problem.mechanism.build().expect("well defined")))
    });
    let model = problem.mechanism.build().expect("well defined");
    group.bench_function("sample_motion_four_bar_360", |b| {
        b.iter(|| black_box(Motion::sample(&model, STEPS, 4.0, false).expect("it turns")))
    });
    let motion = Motion::sample(&model, STEPS, 4.0, false).expect("it turns");
    group.bench_function("analyze_four_bar_360", |b| {
        b.iter(|| black_box(analyze(&model, &motion, Shapes::None).expect("it analyses")))
    });
    group.finish();
}

/// One evaluation as a search makes it (no traced path's shape), and as a user asks for it
/// (every traced path's crossings and lobes as well).
fn evaluation(c: &mut Criterion) {
    let problem = seed_problem();
    c.bench_function("evaluate_four_bar_search", |b| {
        b.iter(|| {
            black_box(
                evaluate_with_loads(
                    black_box(&problem.mechanism),
                    &problem.constraints,
                    &problem.analysis,
                    None,
                    Shapes::None,
                )
                .expect("the seed design evaluates"),
            )
        })
    });
    c.bench_function("evaluate_four_bar", |b| {
        b.iter(|| {
            black_box(
                evaluate(
                    black_box(&problem.mechanism),
                    &problem.constraints,
                    &problem.analysis,
                )
                .expect("the seed design evaluates"),
            )
        })
    });
}

fn study(c: &mut Criterion) {
    let problem = seed_problem();
    let mut group = c.benchmark_group("optimize");
    group
        .sample_size(10)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(20));
    group.bench_function("study_seed003_single_crank", |b| {
        b.iter(|| black_box(Study::run(black_box(&problem)).expect("the seed problem runs")))
    });
    // The search alone, by SQP from 8 starts (the certified optimum to 0.05 deg, as
    // tests/optimum.rs checks), without the file's tolerance analysis.
    let mut sqp = problem.clone();
    if let Some(optimize) = sqp.optimize.as_mut() {
        optimize.optimizer = flapsynth::problem::OptimizerSpec::Sqp { starts: 8 };
    }
    sqp.tolerance = None;
    group.bench_function("study_seed003_single_crank_sqp", |b| {
        b.iter(|| black_box(Study::run(black_box(&sqp)).expect("the seed problem runs")))
    });
    group.finish();
}

/// The figure-eight fold synthesis, a few seconds per run: ten runs, each timed on its own.
fn fold_study(c: &mut Criterion) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("problems/figure_eight_fold.toml");
    let problem = Problem::load(&path).unwrap_or_else(|e| panic!("{e}"));
    let mut group = c.benchmark_group("optimize");
    group
        .sample_size(10)
        .sampling_mode(SamplingMode::Flat)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(50));
    group.bench_function("study_figure_eight_fold", |b| {
        b.iter(|| black_box(Study::run(black_box(&problem)).expect("the fold problem runs")))
    });
    group.finish();
}

criterion_group!(benches, cycle, stages, evaluation, study, fold_study);
criterion_main!(benches);
