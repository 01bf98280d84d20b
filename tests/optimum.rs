//! The optimiser's answer to `problems/seed003_single_crank.toml` is the best feasible design
//! within the file's bounds: checked against an exhaustive search that uses only the seed's
//! closed-form formulas (section 3.2), not the library's solver.

use flapsynth::optimize::Study;
use flapsynth::problem::Problem;
use std::path::Path;

const CRANK: f64 = 13.0;
const LOWER: f64 = 13.0;
const UPPER: f64 = 130.0;

fn acos_deg(x: f64) -> f64 {
    x.clamp(-1.0, 1.0).acos().to_degrees()
}

/// Flap range of a feasible design under Table 3.2, or `None`.
fn flap_range(coupler: f64, rocker: f64, ground: f64) -> Option<f64> {
    let (a, h, b, g) = (CRANK, coupler, rocker, ground);
    let longest_coupler = h >= b.max(g);
    let shortest_crank = a <= h.min(b).min(g);
    let crank_rocker = g + h - a - b >= 0.0 && b + g - a - h >= 0.0 && b + h - a - g >= 0.0;
    if !(longest_coupler && shortest_crank && crank_rocker) {
        return None;
    }
    // The transmission angle is extreme with the crank along the ground line.
    let mu = |d: f64| acos_deg((h * h + b * b - d * d) / (2.0 * h * b));
    if mu(g - a) < 40.0 || mu(g + a) > 140.0 {
        return None;
    }
    // Rocker limit positions: crank and coupler collinear.
    let rocker_angle = |d: f64| acos_deg((g * g + b * b - d * d) / (2.0 * g * b));
    Some(rocker_angle(h + a) - rocker_angle(h - a))
}

/// The best rocker for one coupler and ground: a 0.1 mm scan of the whole rocker range, the
/// best feasible sample then refined by bisection onto the feasibility boundary (when a
/// neighbouring sample is infeasible) or by golden-section search (when both are feasible).
fn best_rocker(coupler: f64, ground: f64) -> Option<(f64, f64)> {
    let n = 1171;
    let step = (UPPER - LOWER) / (n - 1) as f64;
    let rocker = |k: usize| LOWER + step * k as f64;
    let (k, _) = (0..n)
        .filter_map(|k| flap_range(coupler, rocker(k), ground).map(|v| (k, v)))
        .max_by(|a, b| a.1.total_cmp(&b.1))?;
    let f = |r: f64| flap_range(coupler, r, ground);
    let mut best = (f(rocker(k)).unwrap(), rocker(k));
    for neighbour in [k.checked_sub(1), (k + 1 < n).then_some(k + 1)]
        .into_iter()
        .flatten()
    {
        let (mut inside, mut outside) = (rocker(k), rocker(neighbour));
        if f(outside).is_none() {
            for _ in 0..80 {
                let mid = 0.5 * (inside + outside);
                if f(mid).is_some() {
                    inside = mid;
                } else {
                    outside = mid;
                }
            }
            if f(inside).unwrap() > best.0 {
                best = (f(inside).unwrap(), inside);
            }
        }
    }
    if k > 0 && k + 1 < n && f(rocker(k - 1)).is_some() && f(rocker(k + 1)).is_some() {
        let (mut a, mut b) = (rocker(k - 1), rocker(k + 1));
        let phi = (5f64.sqrt() - 1.0) / 2.0;
        for _ in 0..80 {
            let (x1, x2) = (b - phi * (b - a), a + phi * (b - a));
            let (f1, f2) = (
                f(x1).unwrap_or(f64::NEG_INFINITY),
                f(x2).unwrap_or(f64::NEG_INFINITY),
            );
            if f1 > f2 {
                b = x2;
            } else {
                a = x1;
            }
        }
        if let Some(v) = f(0.5 * (a + b)).filter(|v| *v > best.0) {
            best = (v, 0.5 * (a + b));
        }
    }
    Some(best)
}

/// Best design over a grid of coupler and ground lengths (1 mm, then finer grids in boxes
/// shrunk around the best point), each with its best rocker.
fn exhaustive() -> (f64, [f64; 3]) {
    let mut best = (f64::NEG_INFINITY, [0.0; 3]);
    let (mut lo, mut hi) = ([LOWER; 2], [UPPER; 2]);
    for n in [118, 21, 21, 21, 21, 21, 21] {
        let step = [
            (hi[0] - lo[0]) / (n - 1) as f64,
            (hi[1] - lo[1]) / (n - 1) as f64,
        ];
        for i in 0..n {
            for k in 0..n {
                let (c, g) = (lo[0] + step[0] * i as f64, lo[1] + step[1] * k as f64);
                if let Some((range, r)) = best_rocker(c, g) {
                    if range > best.0 {
                        best = (range, [c, r, g]);
                    }
                }
            }
        }
        // Zoom: a box of three grid steps around the best point, kept within the bounds.
        for (i, at) in [best.1[0], best.1[2]].into_iter().enumerate() {
            lo[i] = (at - 3.0 * step[i]).max(LOWER);
            hi[i] = (at + 3.0 * step[i]).min(UPPER);
        }
    }
    best
}

#[test]
fn single_crank_optimum_matches_exhaustive_search() {
    let problem = Problem::load(Path::new("problems/seed003_single_crank.toml")).unwrap();
    let study = Study::run(&problem).unwrap();
    let search = study.search.expect("the file has an optimize section");
    assert!(search.feasible);
    let (reference, at) = exhaustive();
    let found = search.objective;
    println!("optimiser {found:.6} deg, exhaustive search {reference:.6} deg at {at:?} mm");
    assert!(
        (found - reference).abs() < 0.05,
        "optimiser {found} deg, exhaustive {reference} deg at {at:?}"
    );
    // No design the exhaustive search visits beats the optimiser by more than rounding.
    assert!(
        reference <= found + 1e-6,
        "exhaustive {reference} beats optimiser {found}"
    );
    // The optimiser's own figures agree with the closed form at its design.
    let v: Vec<f64> = search.variables.iter().map(|v| v.value).collect();
    let closed =
        flap_range(v[0], v[1], v[2]).expect("the optimum is feasible by the closed form too");
    assert!(
        (closed - found).abs() < 1e-9,
        "closed form {closed} vs solver {found}"
    );
    // The seed's own design is a feasible point the optimiser improves on.
    assert!((study.nominal.figures().flap_range_deg - 55.14).abs() < 0.01);
    assert!(found > 55.14);
}

#[test]
fn active_constraints_hold_exactly() {
    let problem = Problem::load(Path::new("problems/seed003_single_crank.toml")).unwrap();
    let search = Study::run(&problem).unwrap().search.unwrap();
    let figures = search.best.figures();
    // The minimum transmission angle presses on its 40 deg bound: 40.000 to 1e-6 deg, never
    // below it.
    assert!(figures.transmission_angle_min_deg >= 40.0);
    assert!(
        figures.transmission_angle_min_deg - 40.0 < 1e-6,
        "{}",
        figures.transmission_angle_min_deg
    );
    let active: Vec<&str> = search
        .active_constraints()
        .iter()
        .map(|m| m.name.as_str())
        .collect();
    assert!(active.contains(&"transmission_angle_min"), "{active:?}");
    assert!(search
        .best
        .margins
        .iter()
        .all(|m| m.satisfied && m.margin >= 0.0));
}
