//! The multi-objective search against problems whose fronts are known in closed form: ZDT1 and
//! ZDT2 (Zitzler, Deb and Thiele 2000) solved by the same NSGA-II `Solver` through argmin's
//! `Executor`, their fronts' hypervolumes against the analytic ones; Srinivas and Deb's
//! constrained problem, whose Pareto set is known; the same seed giving the same front; and a
//! design search of two objectives whose reported front holds no infeasible design and whose
//! refined designs are not dominated by where they started.

use argmin::core::{CostFunction, Error, Executor};
use flapsynth::optimize::nsga2::{first_front, Member, Nsga2};
use flapsynth::optimize::pareto::{dominates, hypervolume, knee, Assessment};
use flapsynth::optimize::Study;
use flapsynth::problem::Problem;
use rand::rngs::StdRng;
use rand::SeedableRng;

/// ZDT1 (`square = false`) or ZDT2 (`square = true`) on [0, 1]^n: f1 = x1, g = 1 + 9 mean(x2..),
/// f2 = g (1 - sqrt(f1 / g)) or g (1 - (f1 / g)^2).
struct Zdt {
    square: bool,
}

impl CostFunction for Zdt {
    type Param = Vec<f64>;
    type Output = Assessment;

    fn cost(&self, x: &Vec<f64>) -> Result<Assessment, Error> {
        let f1 = x[0];
        let g = 1.0 + 9.0 * x[1..].iter().sum::<f64>() / (x.len() - 1) as f64;
        let r = f1 / g;
        let h = if self.square {
            1.0 - r * r
        } else {
            1.0 - r.sqrt()
        };
        Ok(Assessment {
            objectives: vec![f1, g * h],
            violation: 0.0,
        })
    }
}

/// Variables of the ZDT runs: the problems' own 30.
const ZDT_VARIABLES: usize = 30;
/// The budget: 100 designs for 250 generations, 25 100 evaluations.
const POPULATION: usize = 100;
const GENERATIONS: u64 = 250;

fn solve<O>(problem: O, n: usize, population: usize, generations: u64, seed: u64) -> Vec<Member>
where
    O: CostFunction<Param = Vec<f64>, Output = Assessment>,
{
    let solver = Nsga2::new((vec![0.0; n], vec![1.0; n]), population)
        .with_rng_generator(StdRng::seed_from_u64(seed));
    let mut result = Executor::new(problem, solver)
        .configure(|s| s.max_iters(generations))
        .run()
        .unwrap();
    result.state.take_population().unwrap()
}

fn front_objectives(population: &[Member]) -> Vec<Vec<f64>> {
    first_front(population)
        .into_iter()
        .map(|m| m.assessment.objectives.clone())
        .collect()
}

/// The area under the staircase of `count` points evenly spaced in f1 on the analytic front
/// `curve`, up to (1, 1), summed box by box: what the best front of that many points can reach.
fn staircase(curve: fn(f64) -> f64, count: usize) -> f64 {
    (0..count)
        .map(|i| {
            let x = i as f64 / (count - 1) as f64;
            let next = (i + 1) as f64 / (count - 1) as f64;
            // Each point's box reaches right to the next point's f1 (the last to 1).
            (next.min(1.0) - x) * (1.0 - curve(x))
        })
        .filter(|a| a.is_finite() && *a > 0.0)
        .sum()
}

/// The hypervolume of the found front w.r.t. (1, 1) against the analytic front's (ZDT1: the
/// integral of 1 - (1 - sqrt(f1)) over [0, 1], 2/3; ZDT2: of f1^2, 1/3) and every front point
/// within 0.02 of the analytic curve. As many points as the front has, evenly spaced in f1 on
/// the true front, already fall short of the analytic volume (by 0.79 % for ZDT1 and 1.5 % for
/// ZDT2 at 100 points): the found volume must lie within 1 % of the analytic one beyond that
/// shortfall, and never above the analytic volume.
fn assert_zdt(square: bool, analytic: f64) {
    let population = solve(Zdt { square }, ZDT_VARIABLES, POPULATION, GENERATIONS, 11);
    let front = front_objectives(&population);
    let hv = hypervolume(&front, &[1.0, 1.0]).unwrap();
    let name = if square { "ZDT2" } else { "ZDT1" };
    let curve: fn(f64) -> f64 = if square {
        |x| 1.0 - x * x
    } else {
        |x| 1.0 - x.sqrt()
    };
    let best = staircase(curve, front.len());
    let shortfall = (analytic - best) / analytic;
    eprintln!(
        "{name}: hypervolume {hv:.5} against {analytic:.5} ({} points; {:.2} % short, of which \
         {:.2} % is the staircase of that many points)",
        front.len(),
        100.0 * (analytic - hv) / analytic,
        100.0 * shortfall
    );
    assert!(hv <= analytic + 1e-12, "{name}: {hv}");
    assert!(
        (analytic - hv) / analytic < shortfall + 0.01,
        "{name}: hypervolume {hv} against {analytic}"
    );
    for f in &front {
        let on_curve = curve(f[0]);
        assert!(
            f[1] - on_curve < 0.02 && f[1] >= on_curve - 1e-12,
            "{name}: {f:?}"
        );
    }
}

#[test]
fn zdt1_front_has_the_analytic_hypervolume() {
    assert_zdt(false, 2.0 / 3.0);
}

#[test]
fn zdt2_front_has_the_analytic_hypervolume() {
    assert_zdt(true, 1.0 / 3.0);
}

/// The same seed gives the same front bit for bit; another seed another one.
#[test]
fn the_same_seed_gives_the_same_front() {
    let bits = |seed: u64| -> Vec<u64> {
        let population = solve(Zdt { square: false }, 10, 24, 20, seed);
        population
            .iter()
            .flat_map(|m| m.position.iter().map(|x| x.to_bits()))
            .collect()
    };
    assert_eq!(bits(5), bits(5));
    assert_ne!(bits(5), bits(6));
}

/// Srinivas and Deb (1994): f1 = 2 + (x - 2)^2 + (y - 1)^2, f2 = 9x - (y - 1)^2 on [-20, 20]^2,
/// subject to x^2 + y^2 <= 225 and x - 3y + 10 <= 0; both constraints cut its front.
struct Srinivas;

fn srinivas_constraints(x: f64, y: f64) -> [f64; 2] {
    [x * x + y * y - 225.0, x - 3.0 * y + 10.0]
}

fn srinivas_objectives(x: f64, y: f64) -> [f64; 2] {
    [
        2.0 + (x - 2.0).powi(2) + (y - 1.0).powi(2),
        9.0 * x - (y - 1.0).powi(2),
    ]
}

impl CostFunction for Srinivas {
    type Param = Vec<f64>;
    type Output = Assessment;

    fn cost(&self, u: &Vec<f64>) -> Result<Assessment, Error> {
        let (x, y) = (-20.0 + 40.0 * u[0], -20.0 + 40.0 * u[1]);
        let violation = srinivas_constraints(x, y).iter().map(|g| g.max(0.0)).sum();
        Ok(Assessment {
            objectives: srinivas_objectives(x, y).to_vec(),
            violation,
        })
    }
}

/// No infeasible design on the reported front (each checked against the constraints here),
/// and no feasible design of an exhaustive 801 x 801 grid over the box better than any front
/// design in both objectives by more than 1 % of the smaller objective range over the front
/// (off its Pareto set by d in x, a design is off the front by only about d^2 in objectives:
/// the front is flat across it, so the test is made in objectives).
#[test]
fn the_constrained_front_is_feasible_and_not_beaten_by_an_exhaustive_grid() {
    let population = solve(Srinivas, 2, 60, 300, 2);
    let front = first_front(&population);
    assert!(front.len() > 20, "{}", front.len());
    let n = 800;
    let mut grid: Vec<[f64; 2]> = Vec::new();
    for i in 0..=n {
        for j in 0..=n {
            let (x, y) = (
                -20.0 + 40.0 * i as f64 / n as f64,
                -20.0 + 40.0 * j as f64 / n as f64,
            );
            if srinivas_constraints(x, y).iter().all(|g| *g <= 0.0) {
                grid.push(srinivas_objectives(x, y));
            }
        }
    }
    // 1 % of the smaller of the two objectives' ranges over the front.
    let range = |k: usize| {
        let values = front.iter().map(|m| m.assessment.objectives[k]);
        values.clone().fold(f64::NEG_INFINITY, f64::max) - values.fold(f64::INFINITY, f64::min)
    };
    let tolerance = 0.01 * range(0).min(range(1));
    assert!(
        tolerance > 1.0,
        "the front spans both objectives: {tolerance}"
    );
    for m in &front {
        let (x, y) = (-20.0 + 40.0 * m.position[0], -20.0 + 40.0 * m.position[1]);
        let g = srinivas_constraints(x, y);
        assert!(
            g[0] <= 0.0 && g[1] <= 0.0,
            "infeasible front design {x} {y}"
        );
        assert!(m.assessment.feasible());
        let f = srinivas_objectives(x, y);
        let by = grid
            .iter()
            .map(|q| (f[0] - q[0]).min(f[1] - q[1]))
            .fold(f64::NEG_INFINITY, f64::max);
        assert!(
            by < tolerance,
            "front design ({x}, {y}) at {f:?} is beaten by the grid by {by}"
        );
    }
}

/// A design search of lift against electrical power, small enough for a test: every reported
/// design is feasible (its margins checked here, not its flag), none dominates another, each
/// refined one is not dominated by the design it was refined from, the reported design is the
/// knee, and the same file gives the same front again.
#[test]
fn a_design_front_is_feasible_and_refinement_never_loses() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/problems/seed003_lift_vs_power.toml"
    );
    let text = std::fs::read_to_string(path).unwrap();
    let text = text
        .replace("population = 40", "population = 8")
        .replace("generations = 60", "generations = 3")
        .replace("front_points = 9", "front_points = 3");
    let problem = Problem::parse(&text, "small.toml").unwrap();
    let study = Study::run(&problem).unwrap();
    let search = study.search.as_ref().unwrap();
    let front = search.pareto.as_ref().unwrap();
    assert!(!front.designs.is_empty());
    // Lift maximised, power minimised.
    let key = |v: &[f64]| vec![-v[0], v[1]];
    for d in &front.designs {
        assert!(d.margins.iter().all(|m| m.margin >= 0.0), "{:?}", d.margins);
        assert!(d.feasible);
        if d.refined {
            assert!(!dominates(&key(&d.unrefined), &key(&d.objectives)));
        }
        for e in &front.designs {
            assert!(!dominates(&key(&e.objectives), &key(&d.objectives)));
        }
    }
    let keys: Vec<Vec<f64>> = front.designs.iter().map(|d| key(&d.objectives)).collect();
    assert_eq!(Some(front.chosen), knee(&keys));
    let chosen = &front.designs[front.chosen];
    assert!(search.feasible && search.best.feasible());
    assert!((search.best.objective(front.objectives[0]) - chosen.objectives[0]).abs() < 1e-9);

    let again = Study::run(&problem).unwrap();
    let other = again.search.unwrap().pareto.unwrap();
    assert_eq!(front.designs, other.designs);
}

/// Three objectives: the front's designs are mutually non-dominated in all three, the knee
/// is the one farthest below the plane through the normalised unit points (computed here),
/// and `pareto.svg` shows the three pairwise projections, each its own plot area.
#[test]
fn three_objectives_give_a_front_and_three_projections() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/problems/seed003_lift_vs_power.toml"
    );
    let text = std::fs::read_to_string(path).unwrap();
    let text = text
        .replace(
            "objectives = [\"maximize_mean_lift\", \"minimize_electrical_power\"]",
            "objectives = [\"maximize_mean_lift\", \"minimize_electrical_power\", \
             \"minimize_peak_torque\"]",
        )
        .replace("population = 40", "population = 8")
        .replace("generations = 60", "generations = 3")
        .replace("front_points = 9", "front_points = 4")
        .replace(
            "[optimize.optimizer]",
            "[optimize.optimizer]\npolish = false",
        );
    let problem = Problem::parse(&text, "three.toml").unwrap();
    let study = Study::run(&problem).unwrap();
    let front = study.search.as_ref().unwrap().pareto.as_ref().unwrap();
    assert_eq!(front.objectives.len(), 3);
    let key = |v: &[f64]| vec![-v[0], v[1], v[2]];
    for d in &front.designs {
        assert_eq!(d.objectives.len(), 3);
        for e in &front.designs {
            assert!(!dominates(&key(&e.objectives), &key(&d.objectives)));
        }
    }
    // The knee by hand: each objective scaled over the front, then 1 - sum.
    let keys: Vec<Vec<f64>> = front.designs.iter().map(|d| key(&d.objectives)).collect();
    let depth: Vec<f64> = keys
        .iter()
        .map(|k| {
            1.0 - (0..3)
                .map(|j| {
                    let lo = keys.iter().map(|q| q[j]).fold(f64::INFINITY, f64::min);
                    let hi = keys.iter().map(|q| q[j]).fold(f64::NEG_INFINITY, f64::max);
                    if hi > lo {
                        (k[j] - lo) / (hi - lo)
                    } else {
                        0.0
                    }
                })
                .sum::<f64>()
        })
        .collect();
    let deepest = (0..depth.len())
        .reduce(|b, i| if depth[i] > depth[b] { i } else { b })
        .unwrap();
    assert_eq!(front.chosen, deepest);
    let files = flapsynth::report::render(&study).unwrap();
    let svg = &files
        .iter()
        .find(|(name, _)| *name == "pareto.svg")
        .unwrap()
        .1;
    assert_eq!(svg.matches(r#"<rect class="plot-area""#).count(), 3);
    assert!(svg.contains(r#"<g class="legend">"#) && svg.contains(r#"<g class="data">"#));
}
