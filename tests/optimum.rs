//! The optimiser's answers to `problems/seed003_single_crank.toml` and
//! `problems/seed003_dual_crank.toml` are the best feasible designs within the files' bounds:
//! checked against an exhaustive search that uses only the seed's closed-form formulas
//! (section 3.2), not the library's solver.

use flapsynth::optimize::Study;
use flapsynth::problem::Problem;
use std::path::Path;

/// The conditions of seed 003's Table 3.2 (single crank) or Table 3.4 (dual crank), in closed
/// form.
#[derive(Clone, Copy)]
struct Table {
    crank: f64,
    lower: f64,
    upper: f64,
    /// Table 3.2: the coupler is the longest link; Table 3.4: the ground is.
    coupler_longest: bool,
    /// Table 3.4: base angle (deg) of the mirrored layout whose rockers must not cross the
    /// mirror plane through the crank pivot.
    clash_base_deg: Option<f64>,
}

const SINGLE: Table = Table {
    crank: 13.0,
    lower: 13.0,
    upper: 130.0,
    coupler_longest: true,
    clash_base_deg: None,
};
const DUAL: Table = Table {
    crank: 15.0,
    lower: 15.0,
    upper: 150.0,
    coupler_longest: false,
    clash_base_deg: Some(67.0),
};

fn acos_deg(x: f64) -> f64 {
    x.clamp(-1.0, 1.0).acos().to_degrees()
}

/// Flap range of a feasible design, or `None`.
fn flap_range(t: Table, coupler: f64, rocker: f64, ground: f64) -> Option<f64> {
    let (a, h, b, g) = (t.crank, coupler, rocker, ground);
    let longest = if t.coupler_longest {
        h >= b.max(g)
    } else {
        g >= h.max(b)
    };
    let shortest_crank = a <= h.min(b).min(g);
    let crank_rocker = g + h - a - b >= 0.0 && b + g - a - h >= 0.0 && b + h - a - g >= 0.0;
    if !(longest && shortest_crank && crank_rocker) {
        return None;
    }
    // The transmission angle is extreme with the crank along the ground line.
    let mu = |d: f64| acos_deg((h * h + b * b - d * d) / (2.0 * h * b));
    if mu(g - a) < 40.0 || mu(g + a) > 140.0 {
        return None;
    }
    // Rocker angle from the ground line at the limit positions: crank and coupler collinear.
    let rocker_angle = |d: f64| acos_deg((g * g + b * b - d * d) / (2.0 * g * b));
    let (folded, extended) = (rocker_angle(h - a), rocker_angle(h + a));
    if let Some(base) = t.clash_base_deg {
        // The spar (opposite the rocker lever) swings over base - extended .. base - folded;
        // the lever's inboard reach is largest where the spar is nearest horizontal.
        let (lowest, highest) = (base - extended, base - folded);
        let nearest_horizontal = if lowest <= 0.0 && highest >= 0.0 {
            0.0
        } else {
            lowest.abs().min(highest.abs())
        };
        if g * base.to_radians().cos() - b * nearest_horizontal.to_radians().cos() < 0.0 {
            return None;
        }
    }
    Some(extended - folded)
}

/// The interval of ground lengths that the linear conditions (link order, Grashof terms,
/// bounds) and the transmission-angle window allow for one coupler and rocker, from the
/// closed forms: mu_min >= 40 deg <=> (g - a)^2 <= h^2 + b^2 - 2 h b cos 40 deg, and
/// mu_max <= 140 deg <=> (g + a)^2 <= h^2 + b^2 - 2 h b cos 140 deg.
fn ground_interval(t: Table, coupler: f64, rocker: f64) -> Option<(f64, f64)> {
    let (a, h, b) = (t.crank, coupler, rocker);
    let mut lo = t.lower.max(a + h - b).max(a + b - h); // T2 >= 0, T1 >= 0
    let mut hi = t.upper.min(b + h - a); // T3 >= 0
    let (c40, c140) = (40f64.to_radians().cos(), 140f64.to_radians().cos());
    hi = hi.min(a + (h * h + b * b - 2.0 * h * b * c40).max(0.0).sqrt());
    hi = hi.min((h * h + b * b - 2.0 * h * b * c140).sqrt() - a);
    if t.coupler_longest {
        hi = hi.min(h);
    } else {
        lo = lo.max(h.max(b));
    }
    (lo <= hi).then_some((lo, hi))
}

/// The best ground length for one coupler and rocker: 64 samples over the allowed interval
/// (its ends included), the best then refined by bisection onto the feasibility boundary when
/// a neighbour is infeasible, or by golden-section search when both neighbours are feasible.
fn best_ground(t: Table, coupler: f64, rocker: f64) -> Option<(f64, [f64; 3])> {
    let (lo, hi) = ground_interval(t, coupler, rocker)?;
    let f = |g: f64| flap_range(t, coupler, rocker, g);
    let n = 64;
    let sample = |k: usize| {
        if k + 1 == n {
            hi
        } else {
            lo + (hi - lo) * k as f64 / (n - 1) as f64
        }
    };
    let (k, v) = (0..n)
        .filter_map(|k| f(sample(k)).map(|v| (k, v)))
        .max_by(|a, b| a.1.total_cmp(&b.1))?;
    let mut best = (v, sample(k));
    for neighbour in [k.checked_sub(1), (k + 1 < n).then_some(k + 1)]
        .into_iter()
        .flatten()
    {
        let (mut inside, mut outside) = (sample(k), sample(neighbour));
        if f(outside).is_none() {
            for _ in 0..80 {
                let mid = 0.5 * (inside + outside);
                if f(mid).is_some() {
                    inside = mid;
                } else {
                    outside = mid;
                }
            }
            if let Some(v) = f(inside).filter(|v| *v > best.0) {
                best = (v, inside);
            }
        }
    }
    if k > 0 && k + 1 < n && f(sample(k - 1)).is_some() && f(sample(k + 1)).is_some() {
        let (mut a, mut b) = (sample(k - 1), sample(k + 1));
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
    Some((best.0, [coupler, rocker, best.1]))
}

/// Best design over a grid of coupler and rocker lengths, each with its best ground length.
/// The transmission-angle window pins the rocker to a band a fraction of a millimetre wide,
/// so the first grid steps 1 mm in the coupler and 0.02 mm in the rocker; finer grids follow
/// in boxes shrunk around the best point.
fn exhaustive(t: Table) -> (f64, [f64; 3]) {
    let mut best = (f64::NEG_INFINITY, [0.0; 3]);
    let (mut lo, mut hi) = ([t.lower; 2], [t.upper; 2]);
    let first = [
        ((t.upper - t.lower) / 1.0) as usize + 1,
        ((t.upper - t.lower) / 0.02) as usize + 1,
    ];
    for n in [first, [41, 41], [41, 41], [41, 41], [41, 41], [41, 41]] {
        let step = [
            (hi[0] - lo[0]) / (n[0] - 1) as f64,
            (hi[1] - lo[1]) / (n[1] - 1) as f64,
        ];
        for i in 0..n[0] {
            for k in 0..n[1] {
                let (coupler, rocker) = (lo[0] + step[0] * i as f64, lo[1] + step[1] * k as f64);
                if let Some((range, d)) = best_ground(t, coupler, rocker) {
                    if range > best.0 {
                        best = (range, d);
                    }
                }
            }
        }
        // Zoom: a box of three grid steps around the best point, kept within the bounds.
        for i in 0..2 {
            lo[i] = (best.1[i] - 3.0 * step[i]).max(t.lower);
            hi[i] = (best.1[i] + 3.0 * step[i]).min(t.upper);
        }
    }
    best
}

/// Run the problem file's search and compare it with the exhaustive search.
fn check_against_exhaustive(file: &str, table: Table, seed_range: f64) {
    let problem = Problem::load(Path::new(file)).unwrap();
    check_problem_against_exhaustive(file, &problem, table, seed_range);
}

/// Run `problem`'s search (read from `file`) and compare it with the exhaustive search.
fn check_problem_against_exhaustive(file: &str, problem: &Problem, table: Table, seed_range: f64) {
    let study = Study::run(problem).unwrap();
    let search = study.search.expect("the file has an optimize section");
    assert!(search.feasible);
    let (reference, at) = exhaustive(table);
    let found = search.objective;
    println!("{file}: optimiser {found:.6} deg, exhaustive search {reference:.6} deg at {at:?} mm");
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
    let value = |name: &str| {
        search
            .variables
            .iter()
            .find(|v| v.name == name)
            .unwrap()
            .value
    };
    let closed = flap_range(
        table,
        value("coupler_mm"),
        value("rocker_mm"),
        value("ground_mm"),
    )
    .expect("the optimum is feasible by the closed form too");
    assert!(
        (closed - found).abs() < 1e-9,
        "closed form {closed} vs solver {found}"
    );
    let nominal_range = study.nominal.figures().shown("flap_range").unwrap();
    assert!((nominal_range - seed_range).abs() < 0.01, "{nominal_range}");
    assert!(found > seed_range);
}

#[test]
fn single_crank_optimum_matches_exhaustive_search() {
    check_against_exhaustive("problems/seed003_single_crank.toml", SINGLE, 55.14);
}

/// The same problem searched by SQP from 8 starts (the nominal design and 7 seeded random
/// points) instead of 16 Nelder-Mead starts, without the tolerance analysis: the same certified
/// optimum, to 0.05 deg.
#[test]
fn single_crank_sqp_multistart_matches_exhaustive_search() {
    let file = "problems/seed003_single_crank.toml";
    let mut problem = Problem::load(Path::new(file)).unwrap();
    let optimize = problem.optimize.as_mut().unwrap();
    optimize.optimizer = flapsynth::problem::OptimizerSpec::Sqp { starts: 8 };
    problem.tolerance = None;
    check_problem_against_exhaustive(file, &problem, SINGLE, 55.14);
}

#[test]
fn dual_crank_optimum_matches_exhaustive_search() {
    check_against_exhaustive("problems/seed003_dual_crank.toml", DUAL, 61.55);
}

#[test]
fn active_constraints_hold_exactly() {
    let problem = Problem::load(Path::new("problems/seed003_single_crank.toml")).unwrap();
    let search = Study::run(&problem).unwrap().search.unwrap();
    let figures = search.best.figures();
    // The minimum transmission angle presses on its 40 deg bound: 40.000 to 1e-6 deg, never
    // below it.
    let mu_min = figures.shown("transmission_angle_min").unwrap();
    assert!(mu_min >= 40.0);
    assert!(mu_min - 40.0 < 1e-6, "{mu_min}");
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
