//! NSGA-II (Deb, Pratap, Agarwal and Meyarivan 2002) as an argmin [`Solver`]: a population
//! on a box, ranked by the fast non-dominated sort under constrained dominance
//! ([`super::pareto`]) and spread by the crowding distance. Each generation draws parents by
//! binary tournament on the crowded comparison, makes offspring by simulated binary crossover
//! (SBX, distribution index [`CROSSOVER_INDEX`], probability [`CROSSOVER_PROBABILITY`], each
//! variable crossed with probability 1/2 and its two children given to either offspring at
//! random) and polynomial mutation (distribution index
//! [`MUTATION_INDEX`], each variable with probability 1/n), evaluates them in one bulk call,
//! and keeps the best half of parents and offspring: whole fronts in order, the last one cut
//! by crowding distance.
//!
//! The problem is an argmin `CostFunction` whose output is an [`Assessment`] (objectives,
//! all minimised, and the total violation). The state is argmin's `PopulationState` of
//! [`Member`]s; its cost is the least first objective of a feasible member (infinite while
//! none is feasible), so a history observer records the first objective's progress. Every
//! random draw comes from the generator given, in a fixed order: the same seed gives the
//! same front, whatever evaluates the offspring.

use super::pareto::{crowded_order, crowding_distance, non_dominated_sort, Assessment};
use argmin::core::{
    CostFunction, Error, PopulationState, Problem, SendAlias, Solver, SyncAlias, KV,
};
use rand::rngs::StdRng;
use rand::{Rng, SeedableRng};
use std::cmp::Ordering;

/// SBX distribution index (Deb's usual range is 2 to 20; larger keeps children nearer their
/// parents).
pub const CROSSOVER_INDEX: f64 = 15.0;
/// Polynomial mutation distribution index.
pub const MUTATION_INDEX: f64 = 20.0;
/// Probability that a pair of parents is crossed (else copied).
pub const CROSSOVER_PROBABILITY: f64 = 0.9;

/// One design of the population.
#[derive(Debug, Clone, PartialEq)]
pub struct Member {
    /// Its position in the box.
    pub position: Vec<f64>,
    /// Its objectives and violation.
    pub assessment: Assessment,
    /// Its front, 0 for the non-dominated one.
    pub rank: usize,
    /// Its crowding distance within its front.
    pub crowding: f64,
}

/// The solver's state: argmin's population state of members.
pub type Nsga2State = PopulationState<Member, f64>;

/// Why the solver refuses to run.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Nsga2Error {
    /// The population is too small to hold a pair of parents and a tournament.
    #[error("NSGA-II needs a population of at least 4, got {0}")]
    Population(usize),
    /// The box's bounds are not finite, ordered and of one dimension.
    #[error("NSGA-II needs finite bounds of one length with lower <= upper")]
    Bounds,
    /// A given population has the wrong size.
    #[error("a given population has {given} members, the solver {expected}")]
    PopulationSize {
        /// Members given.
        given: usize,
        /// The solver's population.
        expected: usize,
    },
    /// An assessment has a non-finite objective or a negative or NaN violation.
    #[error("an assessment must have finite objectives and a violation >= 0")]
    Assessment,
    /// `next_iter` ran before `init`.
    #[error("NSGA-II was not initialised")]
    NotInitialised,
}

/// NSGA-II over the box `lower..upper`.
#[derive(Debug, Clone)]
pub struct Nsga2<R> {
    lower: Vec<f64>,
    upper: Vec<f64>,
    size: usize,
    rng: R,
    members: Vec<Member>,
}

impl Nsga2<StdRng> {
    /// NSGA-II over the box `bounds` with `population` members, seeded with 0 (give a seeded
    /// generator with [`Nsga2::with_rng_generator`]).
    pub fn new(bounds: (Vec<f64>, Vec<f64>), population: usize) -> Self {
        Nsga2 {
            lower: bounds.0,
            upper: bounds.1,
            size: population,
            rng: StdRng::seed_from_u64(0),
            members: Vec::new(),
        }
    }
}

impl<R: Rng> Nsga2<R> {
    /// The same solver drawing from `rng`.
    pub fn with_rng_generator<R1: Rng>(self, rng: R1) -> Nsga2<R1> {
        Nsga2 {
            lower: self.lower,
            upper: self.upper,
            size: self.size,
            rng,
            members: self.members,
        }
    }

    fn check(&self) -> Result<(), Nsga2Error> {
        if self.size < 4 {
            return Err(Nsga2Error::Population(self.size));
        }
        let ordered = self
            .lower
            .iter()
            .zip(&self.upper)
            .all(|(l, u)| l.is_finite() && u.is_finite() && l <= u);
        if self.lower.len() != self.upper.len() || self.lower.is_empty() || !ordered {
            return Err(Nsga2Error::Bounds);
        }
        Ok(())
    }

    /// Binary tournament on the crowded comparison; a tie goes to the first drawn.
    fn tournament(&mut self) -> usize {
        let n = self.members.len();
        let a = self.rng.random_range(0..n);
        let b = self.rng.random_range(0..n);
        let (x, y) = (&self.members[a], &self.members[b]);
        match crowded_order(x.rank, x.crowding, y.rank, y.crowding) {
            Ordering::Greater => b,
            _ => a,
        }
    }

    /// Simulated binary crossover of two parents, variable by variable, bounded to the box
    /// (Deb and Agrawal 1995, with the bounded spread of Deb's NSGA-II code).
    fn crossover(&mut self, p1: &[f64], p2: &[f64]) -> (Vec<f64>, Vec<f64>) {
        let (mut c1, mut c2) = (p1.to_vec(), p2.to_vec());
        if self.rng.random::<f64>() >= CROSSOVER_PROBABILITY {
            return (c1, c2);
        }
        let eta = CROSSOVER_INDEX;
        for i in 0..p1.len() {
            // Each variable's draws are made whether or not it is crossed, so the stream of
            // draws does not depend on the values.
            let swap = self.rng.random::<f64>();
            let u = self.rng.random::<f64>();
            let side = self.rng.random::<f64>();
            let (lo, hi) = (self.lower[i], self.upper[i]);
            let (y1, y2) = if p1[i] < p2[i] {
                (p1[i], p2[i])
            } else {
                (p2[i], p1[i])
            };
            if swap > 0.5 || y2 - y1 <= 1e-14 {
                continue;
            }
            let spread = |beta: f64| {
                let alpha = 2.0 - beta.powf(-(eta + 1.0));
                if u <= 1.0 / alpha {
                    (u * alpha).powf(1.0 / (eta + 1.0))
                } else {
                    (1.0 / (2.0 - u * alpha)).powf(1.0 / (eta + 1.0))
                }
            };
            let beta_low = 1.0 + 2.0 * (y1 - lo) / (y2 - y1);
            let beta_high = 1.0 + 2.0 * (hi - y2) / (y2 - y1);
            let low = 0.5 * ((y1 + y2) - spread(beta_low) * (y2 - y1));
            let high = 0.5 * ((y1 + y2) + spread(beta_high) * (y2 - y1));
            let (low, high) = (low.clamp(lo, hi), high.clamp(lo, hi));
            // Each child takes either side, at random (so the children mix their parents'
            // variables, as uniform crossover would).
            if side < 0.5 {
                c1[i] = low;
                c2[i] = high;
            } else {
                c1[i] = high;
                c2[i] = low;
            }
        }
        (c1, c2)
    }

    /// Polynomial mutation (Deb and Goyal 1996, the bounded form), each variable with
    /// probability 1/n.
    fn mutate(&mut self, x: &mut [f64]) {
        let n = x.len();
        let eta = MUTATION_INDEX;
        for (i, v) in x.iter_mut().enumerate() {
            let hit = self.rng.random::<f64>();
            let u = self.rng.random::<f64>();
            let (lo, hi) = (self.lower[i], self.upper[i]);
            if hit >= 1.0 / n as f64 || hi <= lo {
                continue;
            }
            let width = hi - lo;
            let (d1, d2) = ((*v - lo) / width, (hi - *v) / width);
            let power = 1.0 / (eta + 1.0);
            let dq = if u < 0.5 {
                let t = 2.0 * u + (1.0 - 2.0 * u) * (1.0 - d1).powf(eta + 1.0);
                t.powf(power) - 1.0
            } else {
                let t = 2.0 * (1.0 - u) + 2.0 * (u - 0.5) * (1.0 - d2).powf(eta + 1.0);
                1.0 - t.powf(power)
            };
            *v = (*v + dq * width).clamp(lo, hi);
        }
    }

    /// The state published after a generation: the population, and as the individual the
    /// feasible member of least first objective (else the least violation).
    fn publish(&self, state: Nsga2State) -> Nsga2State {
        let best = self
            .members
            .iter()
            .min_by(|a, b| {
                let (x, y) = (&a.assessment, &b.assessment);
                match (x.feasible(), y.feasible()) {
                    (true, true) => x.objectives[0].total_cmp(&y.objectives[0]),
                    (true, false) => Ordering::Less,
                    (false, true) => Ordering::Greater,
                    (false, false) => x.violation.total_cmp(&y.violation),
                }
            })
            .cloned();
        let cost = best
            .as_ref()
            .filter(|m| m.assessment.feasible())
            .map_or(f64::INFINITY, |m| m.assessment.objectives[0]);
        let state = state.population(self.members.clone()).cost(cost);
        match best {
            Some(b) => state.individual(b),
            None => state,
        }
    }
}

/// Ranks and crowding distances of `pool`, and the indices of the best `keep` of it: whole
/// fronts in order, the last one cut by decreasing crowding distance (ties by index).
fn select(pool: &mut [Member], keep: usize) -> Vec<usize> {
    let assessments: Vec<Assessment> = pool.iter().map(|m| m.assessment.clone()).collect();
    let fronts = non_dominated_sort(&assessments);
    let mut chosen = Vec::with_capacity(keep);
    for (rank, front) in fronts.iter().enumerate() {
        let points: Vec<&[f64]> = front
            .iter()
            .map(|&i| pool[i].assessment.objectives.as_slice())
            .collect();
        let distance = crowding_distance(&points);
        for (&i, d) in front.iter().zip(distance) {
            pool[i].rank = rank;
            pool[i].crowding = d;
        }
        if chosen.len() >= keep {
            continue;
        }
        if chosen.len() + front.len() <= keep {
            chosen.extend_from_slice(front);
        } else {
            let mut order = front.clone();
            order.sort_by(|&a, &b| {
                pool[b]
                    .crowding
                    .total_cmp(&pool[a].crowding)
                    .then(a.cmp(&b))
            });
            chosen.extend(order.into_iter().take(keep - chosen.len()));
        }
    }
    chosen
}

fn checked(assessment: Assessment) -> Result<Assessment, Error> {
    let sound = assessment.objectives.iter().all(|f| f.is_finite())
        && assessment.violation >= 0.0
        && !assessment.violation.is_nan();
    if sound {
        Ok(assessment)
    } else {
        Err(Error::new(Nsga2Error::Assessment))
    }
}

fn members(positions: Vec<Vec<f64>>, assessments: Vec<Assessment>) -> Result<Vec<Member>, Error> {
    positions
        .into_iter()
        .zip(assessments)
        .map(|(position, a)| {
            Ok(Member {
                position,
                assessment: checked(a)?,
                rank: 0,
                crowding: 0.0,
            })
        })
        .collect()
}

impl<O, R> Solver<O, Nsga2State> for Nsga2<R>
where
    O: CostFunction<Param = Vec<f64>, Output = Assessment> + SyncAlias,
    Assessment: SendAlias,
    R: Rng,
{
    fn name(&self) -> &str {
        "NSGA-II"
    }

    /// Draws the population uniformly in the box (or takes one given in the state, whose
    /// assessments are trusted) and ranks it.
    fn init(
        &mut self,
        problem: &mut Problem<O>,
        mut state: Nsga2State,
    ) -> Result<(Nsga2State, Option<KV>), Error> {
        self.check().map_err(Error::new)?;
        self.members = match state.take_population() {
            Some(given) if given.len() != self.size => {
                return Err(Error::new(Nsga2Error::PopulationSize {
                    given: given.len(),
                    expected: self.size,
                }))
            }
            Some(given) => given,
            None => {
                let mut positions = Vec::with_capacity(self.size);
                for _ in 0..self.size {
                    let rng = &mut self.rng;
                    let x: Vec<f64> = self
                        .lower
                        .iter()
                        .zip(&self.upper)
                        .map(|(l, u)| (l + (u - l) * rng.random::<f64>()).clamp(*l, *u))
                        .collect();
                    positions.push(x);
                }
                let assessments = problem.bulk_cost(&positions)?;
                members(positions, assessments)?
            }
        };
        let all = select(&mut self.members, self.size);
        debug_assert_eq!(all.len(), self.size);
        Ok((self.publish(state), None))
    }

    /// One generation: offspring by tournament, SBX and mutation, evaluated together, then
    /// the best half of parents and offspring kept.
    fn next_iter(
        &mut self,
        problem: &mut Problem<O>,
        state: Nsga2State,
    ) -> Result<(Nsga2State, Option<KV>), Error> {
        if self.members.len() != self.size {
            return Err(Error::new(Nsga2Error::NotInitialised));
        }
        let mut offspring: Vec<Vec<f64>> = Vec::with_capacity(self.size + 1);
        while offspring.len() < self.size {
            let a = self.tournament();
            let b = self.tournament();
            let (pa, pb) = (
                self.members[a].position.clone(),
                self.members[b].position.clone(),
            );
            let (mut c1, mut c2) = self.crossover(&pa, &pb);
            self.mutate(&mut c1);
            self.mutate(&mut c2);
            offspring.push(c1);
            offspring.push(c2);
        }
        offspring.truncate(self.size);
        let assessments = problem.bulk_cost(&offspring)?;
        let mut pool = std::mem::take(&mut self.members);
        pool.extend(members(offspring, assessments)?);
        let chosen = select(&mut pool, self.size);
        let mut next: Vec<Member> = chosen.iter().map(|&i| pool[i].clone()).collect();
        // Ranks and crowding within the survivors, for the next tournaments.
        select(&mut next, self.size);
        self.members = next;
        Ok((self.publish(state), None))
    }
}

/// The non-dominated members of a population (rank 0 under constrained dominance), in
/// population order.
pub fn first_front(population: &[Member]) -> Vec<&Member> {
    let assessments: Vec<Assessment> = population.iter().map(|m| m.assessment.clone()).collect();
    non_dominated_sort(&assessments)
        .into_iter()
        .next()
        .unwrap_or_default()
        .into_iter()
        .map(|i| &population[i])
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use argmin::core::Executor;

    /// Schaffer's problem on [-10, 10]: f1 = x^2, f2 = (x - 2)^2, front for x in [0, 2].
    struct Schaffer;

    impl CostFunction for Schaffer {
        type Param = Vec<f64>;
        type Output = Assessment;
        fn cost(&self, x: &Vec<f64>) -> Result<Assessment, Error> {
            Ok(Assessment {
                objectives: vec![x[0] * x[0], (x[0] - 2.0) * (x[0] - 2.0)],
                violation: 0.0,
            })
        }
    }

    fn run(seed: u64) -> Vec<Member> {
        let solver = Nsga2::new((vec![-10.0], vec![10.0]), 20)
            .with_rng_generator(StdRng::seed_from_u64(seed));
        let result = Executor::new(Schaffer, solver)
            .configure(|s| s.max_iters(30))
            .run()
            .unwrap();
        result.state().get_population().unwrap().clone()
    }

    /// Every member of the final population of Schaffer's problem lies on its front: the
    /// analytic Pareto set is 0 <= x <= 2, found here to within 0.05.
    #[test]
    fn nsga2_finds_schaffers_pareto_set() {
        let population = run(7);
        assert_eq!(population.len(), 20);
        for m in &population {
            let x = m.position[0];
            assert!((-0.05..=2.05).contains(&x), "{x}");
        }
        let xs: Vec<f64> = population.iter().map(|m| m.position[0]).collect();
        let spread = xs.iter().cloned().fold(f64::MIN, f64::max)
            - xs.iter().cloned().fold(f64::MAX, f64::min);
        assert!(spread > 1.8, "the front is covered end to end: {spread}");
    }

    #[test]
    fn nsga2_same_seed_same_population() {
        let bits =
            |p: &[Member]| -> Vec<u64> { p.iter().map(|m| m.position[0].to_bits()).collect() };
        assert_eq!(bits(&run(3)), bits(&run(3)));
        assert_ne!(bits(&run(3)), bits(&run(4)));
    }

    #[test]
    fn nsga2_refuses_a_tiny_population() {
        let solver = Nsga2::new((vec![0.0], vec![1.0]), 3);
        let result = Executor::new(Schaffer, solver)
            .configure(|s| s.max_iters(2))
            .run();
        assert!(result.is_err());
    }

    /// Selection keeps whole fronts, then the most crowded-apart of the last one.
    #[test]
    fn nsga2_selection_cuts_the_last_front_by_crowding() {
        let member = |f: [f64; 2]| Member {
            position: vec![0.0],
            assessment: Assessment {
                objectives: f.to_vec(),
                violation: 0.0,
            },
            rank: 0,
            crowding: 0.0,
        };
        // Front 1: (0,4), (1,3.5), (2,2), (4,0); keep 3: both extremes (infinite distance) and
        // (2,2), whose neighbours are farther apart ((1,3.5)-(4,0): 3/4 + 3.5/4) than those of
        // (1,3.5) ((0,4)-(2,2): 2/4 + 2/4).
        let mut pool = vec![
            member([0.0, 4.0]),
            member([1.0, 3.5]),
            member([2.0, 2.0]),
            member([4.0, 0.0]),
            member([5.0, 5.0]),
        ];
        let mut chosen = select(&mut pool, 3);
        chosen.sort_unstable();
        assert_eq!(chosen, vec![0, 2, 3]);
        assert_eq!(pool[4].rank, 1);
    }
}
