//! Benchmarks of the path-shape analysis ([`flapsynth::analysis::figure_eight::analyze_path`])
//! on 3600 samples of four closed curves: a lemniscate, a 1:3 Lissajous figure whose samples
//! fall on its crossings (every crossing a degenerate contact), the lemniscate started at its
//! crossing, and an ellipse; and on 360 samples of a rocker point's arc travelled out and back
//! (the path of a four-bar's spar tip, the costliest shape per sample: its two passes lie on one
//! arc). And the shape match of a 360-sample path against a 72-point lemniscate target
//! (normalised elliptic Fourier descriptors of 8 harmonics, both directions), as a search makes
//! it at every evaluation.

use criterion::{criterion_group, criterion_main, Criterion};
use flapsynth::analysis::figure_eight::analyze_path;
use flapsynth::analysis::path_match::{MatchMode, TargetPath};
use flapsynth::linkage::Vec2;
use std::f64::consts::{FRAC_PI_2, TAU};
use std::hint::black_box;

/// `n` samples of the closed curve `f` over one period, the first at parameter `phase`.
fn sample(n: usize, phase: f64, f: impl Fn(f64) -> Vec2) -> Vec<Vec2> {
    (0..n)
        .map(|k| f(phase + TAU * k as f64 / n as f64))
        .collect()
}

/// Bernoulli's lemniscate of half-width `a`, m.
fn lemniscate(a: f64) -> impl Fn(f64) -> Vec2 {
    move |t| {
        let d = 1.0 + t.sin().powi(2);
        Vec2::new(a * t.cos() / d, a * t.sin() * t.cos() / d)
    }
}

fn paths(c: &mut Criterion) {
    let n = 3600;
    let phase = 0.37 * TAU / n as f64;
    let cases: [(&str, Vec<Vec2>); 5] = [
        ("lemniscate_3600", sample(n, phase, lemniscate(0.05))),
        (
            "lissajous_1_3_on_crossings_3600",
            sample(n, 0.0, |t| Vec2::new(t.cos(), (3.0 * t).sin())),
        ),
        (
            "lemniscate_from_its_crossing_3600",
            sample(n, FRAC_PI_2, lemniscate(0.05)),
        ),
        (
            "ellipse_3600",
            sample(n, 0.0, |t| Vec2::new(0.03 * t.cos(), 0.01 * t.sin())),
        ),
        (
            "rocker_arc_out_and_back_360",
            sample(360, 0.0, |t| {
                // A 0.12 m arm swinging +-0.5 rad, faster one way than the other.
                let swing = 0.5 * (t + 0.3 * t.sin()).sin();
                Vec2::new(0.12 * swing.cos(), 0.12 * swing.sin())
            }),
        ),
    ];
    let mut group = c.benchmark_group("paths");
    for (name, path) in &cases {
        group.bench_function(*name, |b| {
            b.iter(|| black_box(analyze_path(black_box(path))))
        });
    }
    group.finish();
}

fn shape_match(c: &mut Criterion) {
    let target = sample(72, 0.0, lemniscate(0.05));
    let target = TargetPath::new(None, target, false, MatchMode::Shape { harmonics: 8 })
        .expect("a lemniscate has a normal form");
    let path = sample(360, 0.3, |t| {
        Vec2::new(0.06 * t.cos(), 0.02 * (2.0 * t).sin() + 0.004 * t.sin())
    });
    let mut scratch = Vec::new();
    c.bench_function("shape_match_360", |b| {
        b.iter(|| black_box(target.shape_error_with(black_box(&path), &mut scratch)))
    });
}

criterion_group!(benches, paths, shape_match);
criterion_main!(benches);
