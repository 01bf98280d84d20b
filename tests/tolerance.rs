//! Manufacturing tolerance against what statistics and the closed forms say independently:
//! the single-crank optimum's transmission limit breaks in half its builds; a design off its
//! limit breaks in Phi(-m / sigma) of them, sigma from the law of cosines by hand; the drawn
//! deviations have the moments their distribution gives; the analysis is the same on one
//! thread as on two; the closed-form sensitivities agree with central differences; a robust
//! search moves the optimum inside its limits; and the command line writes its two files all
//! or nothing.

mod common;

use common::{committed, edited, flapsynth};
use flapsynth::evaluate::tolerance::{
    analyse, deviations, normal_cdf, to_json, Method, Setting, ToleranceAnalysis,
};
use flapsynth::optimize::Study;
use flapsynth::problem::tolerance::{Dimension, Distribution, ToleranceSpec};
use flapsynth::problem::Problem;
use serde_json::Value;

/// The single-crank problem with its search's optimum written as the design: coupler and
/// ground on their 130 mm bound, and the rocker that puts the transmission angle at crank
/// angle 0 exactly on 40 deg. With b = 130 (coupler), e = d - a = 117 (ground less crank), the
/// law of cosines c^2 - 2 b c cos 40 + b^2 - e^2 = 0 gives c = b cos 40 - sqrt(b^2 cos^2 40 -
/// b^2 + e^2) (the smaller root: the crank-rocker).
fn optimum_text(samples: usize) -> (String, f64) {
    let (b, e) = (130.0f64, 117.0f64);
    let cos = 40f64.to_radians().cos();
    let c = b * cos - (b * b * cos * cos - b * b + e * e).sqrt();
    let text = edited(
        &committed("seed003_single_crank.toml"),
        &[
            ("coupler_mm = 64", "coupler_mm = 130"),
            ("rocker_mm = 31", &format!("rocker_mm = {c}")),
            ("ground_mm = 58", "ground_mm = 130"),
            ("samples = 4000", &format!("samples = {samples}")),
        ],
    );
    (text, c)
}

fn analysis_of(text: &str, samples: usize) -> ToleranceAnalysis {
    let problem = Problem::parse(text, "p.toml").unwrap();
    let tolerance = problem.tolerance.clone().unwrap();
    let setting = Setting::of(&problem, &problem.analysis);
    analyse(
        &setting,
        &problem.mechanism,
        &tolerance,
        samples,
        "nominal design",
    )
    .unwrap()
}

fn margin<'a>(
    a: &'a ToleranceAnalysis,
    name: &str,
) -> &'a flapsynth::evaluate::tolerance::MarginSpread {
    a.margins.iter().find(|m| m.name == name).unwrap()
}

/// The transmission angle at crank angle 0 of crank a, coupler b, rocker c, ground d (deg).
fn mu0(a: f64, b: f64, c: f64, d: f64) -> f64 {
    ((b * b + c * c - (d - a) * (d - a)) / (2.0 * b * c))
        .acos()
        .to_degrees()
}

/// The optimum sits on its limit: half its builds break it. With n = 1500 builds the
/// binomial standard error is sqrt(0.25 / 1500) = 1.3 %; the fraction must be within 4 of
/// them of 0.5, and the linearised prediction Phi(0) = 0.5 exactly.
#[test]
fn the_optimum_breaks_its_transmission_limit_in_half_its_builds() {
    let n = 1500;
    let (text, rocker) = optimum_text(n);
    assert!((mu0(13.0, 130.0, rocker, 130.0) - 40.0).abs() < 1e-9);
    let a = analysis_of(&text, n);
    let m = margin(&a, "transmission_angle_min");
    assert!(m.nominal.abs() < 1e-8, "{}", m.nominal);
    let se = (0.25 / n as f64).sqrt();
    assert!(
        (m.broken.fraction - 0.5).abs() < 4.0 * se,
        "{} of {n}",
        m.broken.count
    );
    assert!((m.broken.standard_error - se).abs() < 0.1 * se);
    assert!((m.linear_broken.unwrap() - 0.5).abs() < 1e-6);
    assert!(m.broken.wilson_low < 0.5 && 0.5 < m.broken.wilson_high);
    assert_eq!(a.unassembled.count, 0);
}

/// The source's own design is 0.17 deg inside its limit. By hand: the transmission angle at
/// crank angle 0 moves with each length by the central difference of the law of cosines (step
/// 1e-6 mm), sigma^2 = sum (dmu/dL)^2 (0.1 mm / 3)^2, and the break fraction is
/// Phi(-m / sigma). The builds must agree within 4 binomial standard errors plus 1 % for the
/// curvature the linearisation leaves out; the tool's own linearised fraction within 1e-4.
#[test]
fn a_design_off_its_limit_breaks_as_the_law_of_cosines_predicts() {
    let n = 1500;
    let text = edited(
        &committed("seed003_single_crank.toml"),
        &[("samples = 4000", &format!("samples = {n}"))],
    );
    let a = analysis_of(&text, n);
    let lengths = [13.0, 64.0, 31.0, 58.0];
    let sigma_length = 0.1 / 3.0;
    let mut variance = 0.0;
    for k in 0..4 {
        let at = |s: f64| {
            let mut l = lengths;
            l[k] += s;
            mu0(l[0], l[1], l[2], l[3])
        };
        let slope = (at(1e-6) - at(-1e-6)) / 2e-6;
        variance += (slope * sigma_length).powi(2);
    }
    let sigma = variance.sqrt();
    let m0 = mu0(13.0, 64.0, 31.0, 58.0) - 40.0;
    let predicted = normal_cdf(-m0 / sigma);
    let m = margin(&a, "transmission_angle_min");
    assert!((m.nominal - m0).abs() < 1e-6, "{} vs {m0}", m.nominal);
    assert!((m.linear_std.unwrap() - sigma).abs() < 1e-6 * sigma.max(1.0));
    assert!((m.linear_broken.unwrap() - predicted).abs() < 1e-4);
    let se = (predicted * (1.0 - predicted) / n as f64).sqrt();
    assert!(
        (m.broken.fraction - predicted).abs() < 4.0 * se + 0.01,
        "{} vs predicted {predicted} (sigma {sigma} deg)",
        m.broken.fraction
    );
}

/// Drawn deviations have their distribution's moments. With n = 20000 draws: the mean within
/// 4 sigma / sqrt(n); the standard deviation within 4 of its own standard errors,
/// sigma / sqrt(2 n) for a normal and sigma sqrt((9/5 - 1) / (4 n)) for a uniform (kurtosis
/// 9/5). A normal tolerance is 3 sigma, so 99.73 % of draws lie within it (binomial, 4 standard
/// errors); a uniform draw never leaves it.
#[test]
fn deviations_have_their_distributions_moments() {
    let n = 20_000u64;
    for distribution in [Distribution::Normal, Distribution::Uniform] {
        let spec = ToleranceSpec {
            dimensions: vec![
                Dimension {
                    key: "crank_mm".into(),
                    tolerance: 0.3,
                },
                Dimension {
                    key: "rocker_mm".into(),
                    tolerance: 0.05,
                },
            ],
            distribution,
            samples: n as usize,
            seed: 11,
            robust_k: None,
        };
        for (j, d) in spec.dimensions.iter().enumerate() {
            let draws: Vec<f64> = (0..n).map(|i| deviations(&spec, i)[j]).collect();
            let t = d.tolerance;
            let sigma = match distribution {
                Distribution::Normal => t / 3.0,
                Distribution::Uniform => t / 3f64.sqrt(),
            };
            let nf = n as f64;
            let mean = draws.iter().sum::<f64>() / nf;
            let std = (draws.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (nf - 1.0)).sqrt();
            assert!(
                mean.abs() < 4.0 * sigma / nf.sqrt(),
                "{distribution:?}: mean {mean}"
            );
            let std_error = match distribution {
                Distribution::Normal => sigma / (2.0 * nf).sqrt(),
                Distribution::Uniform => sigma * (0.8 / (4.0 * nf)).sqrt(),
            };
            assert!(
                (std - sigma).abs() < 4.0 * std_error,
                "{distribution:?}: std {std} vs {sigma}"
            );
            let inside = draws.iter().filter(|x| x.abs() <= t).count() as f64 / nf;
            match distribution {
                Distribution::Normal => {
                    let p = 1.0 - 2.0 * normal_cdf(-3.0);
                    assert!(
                        (inside - p).abs() < 4.0 * (p * (1.0 - p) / nf).sqrt(),
                        "{inside}"
                    );
                }
                Distribution::Uniform => assert_eq!(inside, 1.0),
            }
        }
        // Build i's draws depend on (seed, i) alone.
        assert_eq!(deviations(&spec, 7), deviations(&spec, 7));
        assert_ne!(deviations(&spec, 7), deviations(&spec, 8));
    }
}

/// The same analysis on a pool of one thread and of two.
#[test]
fn the_analysis_is_the_same_for_any_number_of_threads() {
    let (text, _) = optimum_text(300);
    let run = |threads: usize| -> Value {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| to_json(&analysis_of(&text, 300)))
    };
    let one = run(1);
    let two = run(2);
    assert_eq!(
        serde_json::to_string(&one).unwrap(),
        serde_json::to_string(&two).unwrap()
    );
}

/// Where a sensitivity is analytic, the central difference beside it agrees: the step is
/// 1e-4 mm (1e-3 of the tolerance), the figures are refined to about 1e-12 deg, so they
/// differ by well under 1e-5 deg/mm. The analytic ones are the transmission extremes; the
/// lengths' own figures move one to one with their length.
#[test]
fn analytic_sensitivities_agree_with_central_differences() {
    let text = edited(
        &committed("seed003_single_crank.toml"),
        &[("samples = 4000", "samples = 10")],
    );
    let a = analysis_of(&text, 10);
    let mut analytic = 0;
    let rows = a
        .margins
        .iter()
        .map(|m| &m.sensitivities)
        .chain(a.figures.iter().map(|f| &f.sensitivities));
    for row in rows {
        for s in row {
            if s.method == Method::Analytic {
                analytic += 1;
                let (v, cd) = (s.value.unwrap(), s.central_difference.unwrap());
                assert!((v - cd).abs() < 1e-5, "{v} vs {cd}");
            }
        }
    }
    // Two margins and two figures, each over the five lengths.
    assert_eq!(analytic, 4 * 5);
    let crank = a.figures.iter().find(|f| f.key == "crank_length").unwrap();
    let by_crank = crank.sensitivities[0].value.unwrap();
    assert!((by_crank - 1.0).abs() < 1e-6, "{by_crank}");
}

/// A search holding every margin at 3 standard deviations: its optimum's transmission limit
/// breaks in at most the normal tail Phi(-3) = 0.135 % of builds, plus 4 binomial standard
/// errors at n = 1500 (0.38 %), so at most 0.52 %; the plain optimum's breaks in half (see
/// above). The robust margins the search held are zero or above.
#[test]
fn a_robust_search_moves_the_optimum_inside_its_limits() {
    let n = 1500;
    let text = edited(
        &committed("seed003_single_crank_robust.toml"),
        &[
            ("samples = 4000", &format!("samples = {n}")),
            ("starts = 16", "starts = 2"),
        ],
    );
    let problem = Problem::parse(&text, "p.toml").unwrap();
    let mut study = Study::design_only(&problem, true).unwrap();
    study.tolerance = study.tolerance_analysis(None).transpose().unwrap();
    let a = study.tolerance.as_ref().unwrap();
    assert_eq!(a.design, "optimum");
    let tail = normal_cdf(-3.0);
    let bound = tail + 4.0 * (tail * (1.0 - tail) / n as f64).sqrt();
    let m = margin(a, "transmission_angle_min");
    assert!(
        m.broken.fraction <= bound,
        "{} > {bound}",
        m.broken.fraction
    );
    for m in &a.margins {
        assert!(
            m.robust_margin.unwrap() >= -1e-6,
            "{}: {:?}",
            m.name,
            m.robust_margin
        );
        assert!(m.nominal > 0.0, "{}: {}", m.name, m.nominal);
    }
}

/// `flapsynth tolerance` writes tolerance.md and tolerance.json, the JSON valid against its
/// schema and every number finite; run again without --overwrite it refuses, exit 2, leaving
/// both files as they were.
#[test]
fn the_command_writes_both_files_or_none() {
    let dir = tempfile::tempdir().unwrap();
    let (text, _) = optimum_text(200);
    let file = dir.path().join("p.toml");
    std::fs::write(&file, text).unwrap();
    let out = dir.path().join("out");
    let (file, out) = (file.display().to_string(), out.display().to_string());
    let run = flapsynth(&[
        "tolerance",
        &file,
        "--samples",
        "100",
        "--out",
        &out,
        "--json",
    ]);
    assert_eq!(run.status.code(), Some(0), "{run:?}");
    let printed: Value = serde_json::from_slice(&run.stdout).unwrap();
    let written = std::fs::read_to_string(format!("{out}/tolerance.json")).unwrap();
    let document: Value = serde_json::from_str(&written).unwrap();
    assert_eq!(printed, document);
    assert_eq!(document["samples"], 100);
    let schema: Value = serde_json::from_str(
        &std::fs::read_to_string(
            std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("schema/tolerance.schema.json"),
        )
        .unwrap(),
    )
    .unwrap();
    let validator = jsonschema::draft202012::new(&schema).unwrap();
    let errors: Vec<String> = validator
        .iter_errors(&document)
        .map(|e| e.to_string())
        .collect();
    assert!(errors.is_empty(), "{errors:?}");
    let markdown = std::fs::read_to_string(format!("{out}/tolerance.md")).unwrap();
    assert!(markdown.contains("## Manufacturing tolerance"));

    let again = flapsynth(&["tolerance", &file, "--out", &out]);
    assert_eq!(again.status.code(), Some(2));
    assert!(again.stdout.is_empty());
    assert_eq!(
        std::fs::read_to_string(format!("{out}/tolerance.json")).unwrap(),
        written
    );
}
