//! GPSO: a hybrid genetic-algorithm / particle-swarm optimiser (seed 000, section 4) as an
//! argmin solver.
//!
//! Seed 000 names the method (a particle swarm merged with a genetic algorithm, with an
//! adaptive inertia weight and an adaptive mutation) but gives neither its update rules nor its
//! settings, so the rules below are this module's own, each a standard choice:
//!
//! Every iteration works on the costs `f_i` of the particles' current positions, with `f_min`
//! their least and `f_avg` their mean (over finite costs). A particle's *rank weight* is
//! `b_i = (f_i - f_min) / (f_avg - f_min)` clipped to `[0, 1]`: 0 for the best particle, 1 for
//! any particle at or above the mean, and 1 for every particle when all costs are equal (the
//! costs then say nothing, so the swarm explores) or when `f_i` is not finite.
//!
//! 1. Flight, with a fitness-adaptive inertia weight `w_i = w_min + (w_max - w_min) b_i`: good
//!    particles slow down and search locally, poor ones keep their momentum.
//!    `v = w_i v + c1 r1 (p_i - x) + c2 r2 (g - x)` per coordinate with `r1, r2 ~ U(0, 1)`,
//!    `p_i` the particle's best position and `g` the swarm's; each velocity coordinate is
//!    limited to a fraction of the box width, and a coordinate that would leave the box stops
//!    on its wall with that velocity coordinate zeroed.
//! 2. Elitism: the `elite` particles with the lowest current cost fly but skip steps 3 and 4.
//! 3. Crossover, with probability `p_c`: a mate is drawn by binary tournament on best costs and
//!    the particle's new position is crossed with the mate's best position ([`Crossover`]). The
//!    default, uniform crossover, swaps whole coordinates: it gains most where the cost is close
//!    to separable in the design variables.
//! 4. Adaptive mutation: each coordinate mutates with probability
//!    `p_m,i = p_min + (p_max - p_min) b_i` (good particles are kept, poor ones are shaken) by a
//!    normal step of standard deviation `sigma(t)` times the box width, where `sigma` falls
//!    geometrically from `sigma_start` to `sigma_end` over the run,
//!    `sigma(t) = sigma_start (sigma_end / sigma_start)^((t + 1) / T)` for iteration `t` of `T`
//!    (it stays at `sigma_start` when the executor sets no iteration limit); the result is
//!    clipped to the box.
//! 5. Every particle is evaluated once; best positions and the swarm's best are updated on
//!    strict improvement (a NaN cost never improves anything).
//!
//! The swarm therefore costs exactly `swarm size x (iterations + 1)` evaluations, the same as
//! argmin's `ParticleSwarm`, and no evaluated point ever lies outside the box. The state is the
//! same `PopulationState<Particle<Vec<f64>, f64>, f64>` as `ParticleSwarm`'s, so the same
//! executor settings and observers apply; the state's best particle carries the swarm's best
//! position and cost.

use argmin::core::{
    CostFunction, Error, PopulationState, Problem, Solver, State, SyncAlias, TerminationReason,
    TerminationStatus, KV,
};
use argmin::solver::particleswarm::Particle;
use rand::rngs::StdRng;
use rand::{Rng, SeedableRng};
use std::cmp::Ordering;
use std::f64::consts::TAU;

/// The executor state GPSO runs in (the same as argmin's `ParticleSwarm`).
pub type GpsoState = PopulationState<Particle<Vec<f64>, f64>, f64>;

/// Default inertia weight range (the classical 0.4-0.9 of the adaptive-inertia literature).
pub const DEFAULT_INERTIA: (f64, f64) = (0.4, 0.9);
/// Default cognitive and social acceleration factors.
pub const DEFAULT_ACCELERATION: f64 = 1.5;
/// Default velocity limit per coordinate, as a fraction of the box width.
pub const DEFAULT_VELOCITY_LIMIT: f64 = 0.2;
/// Default crossover probability.
pub const DEFAULT_CROSSOVER_PROBABILITY: f64 = 0.6;
/// Default crossover scheme.
pub const DEFAULT_CROSSOVER: Crossover = Crossover::Uniform;
/// Default per-coordinate mutation probability range (best particle, particles above mean).
pub const DEFAULT_MUTATION_PROBABILITY: (f64, f64) = (0.01, 0.2);
/// Default mutation standard deviation at the start and the end of a run, as a fraction of
/// the box width.
pub const DEFAULT_MUTATION_STRENGTH: (f64, f64) = (0.1, 0.001);
/// Default number of elite particles exempt from crossover and mutation.
pub const DEFAULT_ELITE: usize = 2;
/// Seed of the random number generator when none is given.
pub const DEFAULT_SEED: u64 = 0;

/// How a particle's position is crossed with its mate's best position.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Crossover {
    /// A point on the segment between the two: `l a + (1 - l) b` with one `l ~ U(0, 1)`.
    Arithmetic,
    /// BLX-alpha: each coordinate uniform on the parents' interval widened by `alpha` times
    /// its length on both sides, clipped to the box.
    Blend {
        /// How far the interval is widened on each side, as a fraction of its length.
        alpha: f64,
    },
    /// Each coordinate taken from either parent with probability 1/2.
    Uniform,
}

/// Why GPSO cannot be set up or run.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum GpsoError {
    /// The box's two corners have different numbers of coordinates.
    #[error("GPSO bounds: the lower corner has {lower} coordinates, the upper corner {upper}")]
    BoundsLength {
        /// Coordinates of the lower corner.
        lower: usize,
        /// Coordinates of the upper corner.
        upper: usize,
    },
    /// The box has no coordinates.
    #[error("GPSO bounds: the box has no dimension")]
    NoDimension,
    /// A coordinate's bounds are not finite or are reversed.
    #[error(
        "GPSO bounds: coordinate {index} has lower {lower} and upper {upper}; both must be \
         finite with lower <= upper"
    )]
    BoundsOrder {
        /// The coordinate.
        index: usize,
        /// Its lower bound.
        lower: f64,
        /// Its upper bound.
        upper: f64,
    },
    /// A swarm of fewer than two particles.
    #[error("GPSO swarm size {0}: at least 2 particles are needed")]
    SwarmSize(usize),
    /// A setting outside its range.
    #[error("GPSO {name} = {value}: {expected}")]
    Setting {
        /// The setting, in words.
        name: &'static str,
        /// The value given.
        value: f64,
        /// What it must be.
        expected: &'static str,
    },
    /// More elite particles than particles.
    #[error("GPSO elite count {elite} exceeds the swarm size {swarm}")]
    Elite {
        /// The elite count given.
        elite: usize,
        /// The swarm size.
        swarm: usize,
    },
    /// An initial population of the wrong size.
    #[error("GPSO initial population has {given} particles, the swarm has {expected}")]
    PopulationSize {
        /// Particles given.
        given: usize,
        /// The swarm size.
        expected: usize,
    },
    /// An initial particle outside the box (its index).
    #[error("GPSO initial particle {0} does not lie in the bounds")]
    PopulationOutside(usize),
    /// An iteration before the swarm was initialised.
    #[error("GPSO iterated before its swarm was initialised")]
    NotInitialised,
}

/// One particle's full memory (the state's `Particle` exposes only position and cost).
#[derive(Debug, Clone)]
struct Member {
    position: Vec<f64>,
    velocity: Vec<f64>,
    cost: f64,
    best_position: Vec<f64>,
    best_cost: f64,
}

/// The hybrid GA / particle-swarm solver over the box `[lower, upper]`. Build it with
/// [`Gpso::new`], adjust it with the `with_*` settings, and run it in an argmin `Executor`.
#[derive(Debug, Clone)]
pub struct Gpso<R> {
    lower: Vec<f64>,
    upper: Vec<f64>,
    swarm_size: usize,
    inertia: (f64, f64),
    cognitive: f64,
    social: f64,
    velocity_limit: f64,
    crossover_probability: f64,
    crossover: Crossover,
    mutation_probability: (f64, f64),
    mutation_strength: (f64, f64),
    elite: usize,
    stall_limit: Option<u64>,
    rng: R,
    swarm: Vec<Member>,
    leader: usize,
    stalled: u64,
}

impl Gpso<StdRng> {
    /// A swarm of `swarm_size` particles over the box with corners `bounds = (lower, upper)`,
    /// with the default settings and a generator seeded with [`DEFAULT_SEED`]. The bounds and
    /// the swarm size are checked when the run starts.
    pub fn new(bounds: (Vec<f64>, Vec<f64>), swarm_size: usize) -> Self {
        Gpso {
            lower: bounds.0,
            upper: bounds.1,
            swarm_size,
            inertia: DEFAULT_INERTIA,
            cognitive: DEFAULT_ACCELERATION,
            social: DEFAULT_ACCELERATION,
            velocity_limit: DEFAULT_VELOCITY_LIMIT,
            crossover_probability: DEFAULT_CROSSOVER_PROBABILITY,
            crossover: DEFAULT_CROSSOVER,
            mutation_probability: DEFAULT_MUTATION_PROBABILITY,
            mutation_strength: DEFAULT_MUTATION_STRENGTH,
            elite: DEFAULT_ELITE,
            stall_limit: None,
            rng: StdRng::seed_from_u64(DEFAULT_SEED),
            swarm: Vec::new(),
            leader: 0,
            stalled: 0,
        }
    }
}

fn setting(name: &'static str, value: f64, expected: &'static str) -> GpsoError {
    GpsoError::Setting {
        name,
        value,
        expected,
    }
}

/// `a` is a strictly better cost than `b`; NaN is worse than everything.
fn improves(a: f64, b: f64) -> bool {
    a < b || (b.is_nan() && !a.is_nan())
}

/// Orders costs ascending with NaN last.
fn cost_order(a: f64, b: f64) -> Ordering {
    let key = |c: f64| if c.is_nan() { f64::INFINITY } else { c };
    key(a).total_cmp(&key(b))
}

/// A standard normal draw (Box-Muller; `1 - u` keeps the logarithm's argument in (0, 1]).
fn standard_normal<R: Rng>(rng: &mut R) -> f64 {
    let radius = (-2.0 * (1.0 - rng.random::<f64>()).ln()).sqrt();
    radius * (TAU * rng.random::<f64>()).cos()
}

impl<R: Rng> Gpso<R> {
    /// Use `rng` for every random choice (seed it for reproducible runs).
    pub fn with_rng_generator<R1: Rng>(self, rng: R1) -> Gpso<R1> {
        Gpso {
            lower: self.lower,
            upper: self.upper,
            swarm_size: self.swarm_size,
            inertia: self.inertia,
            cognitive: self.cognitive,
            social: self.social,
            velocity_limit: self.velocity_limit,
            crossover_probability: self.crossover_probability,
            crossover: self.crossover,
            mutation_probability: self.mutation_probability,
            mutation_strength: self.mutation_strength,
            elite: self.elite,
            stall_limit: self.stall_limit,
            rng,
            swarm: self.swarm,
            leader: self.leader,
            stalled: self.stalled,
        }
    }

    /// Inertia weight range: `min` for the best particle, `max` at and above the mean cost
    /// (default [`DEFAULT_INERTIA`]); `0 <= min <= max`, both finite.
    pub fn with_inertia_range(mut self, min: f64, max: f64) -> Result<Self, GpsoError> {
        if !(min.is_finite() && min >= 0.0) {
            return Err(setting("inertia minimum", min, "must be finite and >= 0"));
        }
        if !(max.is_finite() && max >= min) {
            return Err(setting(
                "inertia maximum",
                max,
                "must be finite and >= the minimum",
            ));
        }
        self.inertia = (min, max);
        Ok(self)
    }

    /// Pull toward the particle's own best position (default [`DEFAULT_ACCELERATION`]).
    pub fn with_cognitive_factor(mut self, factor: f64) -> Result<Self, GpsoError> {
        if !(factor.is_finite() && factor >= 0.0) {
            return Err(setting(
                "cognitive factor",
                factor,
                "must be finite and >= 0",
            ));
        }
        self.cognitive = factor;
        Ok(self)
    }

    /// Pull toward the swarm's best position (default [`DEFAULT_ACCELERATION`]).
    pub fn with_social_factor(mut self, factor: f64) -> Result<Self, GpsoError> {
        if !(factor.is_finite() && factor >= 0.0) {
            return Err(setting("social factor", factor, "must be finite and >= 0"));
        }
        self.social = factor;
        Ok(self)
    }

    /// Largest velocity coordinate as a fraction of the box width (default
    /// [`DEFAULT_VELOCITY_LIMIT`]); finite and > 0.
    pub fn with_velocity_limit(mut self, fraction: f64) -> Result<Self, GpsoError> {
        if !(fraction.is_finite() && fraction > 0.0) {
            return Err(setting(
                "velocity limit",
                fraction,
                "must be finite and > 0",
            ));
        }
        self.velocity_limit = fraction;
        Ok(self)
    }

    /// Crossover probability per non-elite particle and iteration, and the scheme (default
    /// [`DEFAULT_CROSSOVER_PROBABILITY`], [`DEFAULT_CROSSOVER`]).
    pub fn with_crossover(
        mut self,
        probability: f64,
        scheme: Crossover,
    ) -> Result<Self, GpsoError> {
        if !(0.0..=1.0).contains(&probability) {
            return Err(setting(
                "crossover probability",
                probability,
                "must lie in [0, 1]",
            ));
        }
        if let Crossover::Blend { alpha } = scheme {
            if !(alpha.is_finite() && alpha >= 0.0) {
                return Err(setting("blend alpha", alpha, "must be finite and >= 0"));
            }
        }
        self.crossover_probability = probability;
        self.crossover = scheme;
        Ok(self)
    }

    /// Per-coordinate mutation probability for the best particle (`min`) and for particles at
    /// or above the mean cost (`max`), default [`DEFAULT_MUTATION_PROBABILITY`];
    /// `0 <= min <= max <= 1`.
    pub fn with_mutation_probability(mut self, min: f64, max: f64) -> Result<Self, GpsoError> {
        if !(0.0..=1.0).contains(&min) {
            return Err(setting(
                "mutation probability minimum",
                min,
                "must lie in [0, 1]",
            ));
        }
        if !(min..=1.0).contains(&max) {
            return Err(setting(
                "mutation probability maximum",
                max,
                "must lie in [minimum, 1]",
            ));
        }
        self.mutation_probability = (min, max);
        Ok(self)
    }

    /// Mutation standard deviation, as a fraction of the box width, at the start and at the
    /// end of the run (default [`DEFAULT_MUTATION_STRENGTH`]); both finite and > 0.
    pub fn with_mutation_strength(mut self, start: f64, end: f64) -> Result<Self, GpsoError> {
        for (name, value) in [
            ("mutation strength at start", start),
            ("mutation strength at end", end),
        ] {
            if !(value.is_finite() && value > 0.0) {
                return Err(setting(name, value, "must be finite and > 0"));
            }
        }
        self.mutation_strength = (start, end);
        Ok(self)
    }

    /// Number of best particles (by current cost) that skip crossover and mutation (default
    /// [`DEFAULT_ELITE`]); at most the swarm size.
    pub fn with_elite_count(mut self, elite: usize) -> Result<Self, GpsoError> {
        if elite > self.swarm_size {
            return Err(GpsoError::Elite {
                elite,
                swarm: self.swarm_size,
            });
        }
        self.elite = elite;
        Ok(self)
    }

    /// Stop (as converged) after `iterations` consecutive iterations without a new best cost;
    /// by default only the executor's limits stop the run.
    pub fn with_stall_limit(mut self, iterations: u64) -> Result<Self, GpsoError> {
        if iterations == 0 {
            return Err(setting("stall limit", 0.0, "must be at least 1 iteration"));
        }
        self.stall_limit = Some(iterations);
        Ok(self)
    }

    fn check(&self) -> Result<(), GpsoError> {
        if self.lower.len() != self.upper.len() {
            return Err(GpsoError::BoundsLength {
                lower: self.lower.len(),
                upper: self.upper.len(),
            });
        }
        if self.lower.is_empty() {
            return Err(GpsoError::NoDimension);
        }
        for (index, (&lower, &upper)) in self.lower.iter().zip(&self.upper).enumerate() {
            if !(lower.is_finite() && upper.is_finite() && lower <= upper) {
                return Err(GpsoError::BoundsOrder {
                    index,
                    lower,
                    upper,
                });
            }
        }
        if self.swarm_size < 2 {
            return Err(GpsoError::SwarmSize(self.swarm_size));
        }
        if self.elite > self.swarm_size {
            return Err(GpsoError::Elite {
                elite: self.elite,
                swarm: self.swarm_size,
            });
        }
        Ok(())
    }

    fn inside(&self, x: &[f64]) -> bool {
        x.len() == self.lower.len()
            && x.iter()
                .zip(self.lower.iter().zip(&self.upper))
                .all(|(v, (l, u))| (l..=u).contains(&v))
    }

    fn random_velocity(&mut self) -> Vec<f64> {
        let limit = self.velocity_limit;
        let (lower, upper) = (&self.lower, &self.upper);
        let rng = &mut self.rng;
        lower
            .iter()
            .zip(upper)
            .map(|(l, u)| limit * (u - l) * (2.0 * rng.random::<f64>() - 1.0))
            .collect()
    }

    /// Rank weights `b_i` of the current costs (see the module documentation).
    fn rank_weights(&self) -> Vec<f64> {
        let mut least = f64::INFINITY;
        let mut mean = 0.0;
        let mut finite = 0usize;
        for m in self.swarm.iter().filter(|m| m.cost.is_finite()) {
            least = least.min(m.cost);
            finite += 1;
            mean += (m.cost - mean) / finite as f64;
        }
        let spread = mean - least;
        self.swarm
            .iter()
            .map(|m| {
                if finite == 0 || !m.cost.is_finite() || spread.is_nan() || spread <= 0.0 {
                    1.0
                } else {
                    ((m.cost - least) / spread).clamp(0.0, 1.0)
                }
            })
            .collect()
    }

    /// Whether each particle is among the `elite` lowest current costs (ties by index).
    fn elite_flags(&self) -> Vec<bool> {
        let mut order: Vec<usize> = (0..self.swarm.len()).collect();
        order.sort_by(|&a, &b| cost_order(self.swarm[a].cost, self.swarm[b].cost).then(a.cmp(&b)));
        let mut flags = vec![false; self.swarm.len()];
        for &i in order.iter().take(self.elite) {
            flags[i] = true;
        }
        flags
    }

    /// Mutation standard deviation (fraction of the width) at iteration `iter` of `max_iters`.
    fn mutation_sigma(&self, iter: u64, max_iters: u64) -> f64 {
        let (start, end) = self.mutation_strength;
        if max_iters == u64::MAX || max_iters == 0 {
            return start;
        }
        let progress = ((iter + 1) as f64 / max_iters as f64).min(1.0);
        start * (end / start).powf(progress)
    }

    /// Step 1: the particle's velocity and position update, stopping on the box walls.
    fn fly(&mut self, i: usize, global: &[f64], rank_weight: f64) {
        let (w_min, w_max) = self.inertia;
        let inertia = w_min + (w_max - w_min) * rank_weight;
        let member = &mut self.swarm[i];
        let walls = self.lower.iter().zip(&self.upper).zip(global);
        for (d, ((&l, &u), &g)) in walls.enumerate() {
            let limit = self.velocity_limit * (u - l);
            let x = member.position[d];
            let pull_own =
                self.cognitive * self.rng.random::<f64>() * (member.best_position[d] - x);
            let pull_swarm = self.social * self.rng.random::<f64>() * (g - x);
            let v = (inertia * member.velocity[d] + pull_own + pull_swarm).clamp(-limit, limit);
            let moved = x + v;
            if moved < l || moved > u {
                member.position[d] = moved.clamp(l, u);
                member.velocity[d] = 0.0;
            } else {
                member.position[d] = moved;
                member.velocity[d] = v;
            }
        }
    }

    /// Binary tournament on best costs.
    fn tournament(&mut self) -> usize {
        let n = self.swarm.len();
        let a = self.rng.random_range(0..n);
        let b = self.rng.random_range(0..n);
        if improves(self.swarm[b].best_cost, self.swarm[a].best_cost) {
            b
        } else {
            a
        }
    }

    /// Step 3: cross particle `i`'s position with `mate` (a best position).
    fn cross(&mut self, i: usize, mate: &[f64]) {
        let position = &mut self.swarm[i].position;
        match self.crossover {
            Crossover::Arithmetic => {
                let share = self.rng.random::<f64>();
                for (x, m) in position.iter_mut().zip(mate) {
                    *x = share * *x + (1.0 - share) * m;
                }
            }
            Crossover::Blend { alpha } => {
                for (x, m) in position.iter_mut().zip(mate) {
                    let (low, high) = (x.min(*m), x.max(*m));
                    let reach = alpha * (high - low);
                    *x = low - reach + (high - low + 2.0 * reach) * self.rng.random::<f64>();
                }
            }
            Crossover::Uniform => {
                for (x, m) in position.iter_mut().zip(mate) {
                    if self.rng.random::<f64>() < 0.5 {
                        *x = *m;
                    }
                }
            }
        }
        for ((x, l), u) in position.iter_mut().zip(&self.lower).zip(&self.upper) {
            *x = x.clamp(*l, *u);
        }
    }

    /// Step 4: mutate particle `i`'s coordinates with probability `probability` each.
    fn mutate(&mut self, i: usize, probability: f64, sigma: f64) {
        let position = &mut self.swarm[i].position;
        for ((x, l), u) in position.iter_mut().zip(&self.lower).zip(&self.upper) {
            if self.rng.random::<f64>() < probability {
                let step = sigma * (u - l) * standard_normal(&mut self.rng);
                *x = (*x + step).clamp(*l, *u);
            }
        }
    }

    /// Index of the particle holding the swarm's best cost (lowest index on ties).
    fn find_leader(&self) -> usize {
        let mut leader = 0;
        for (i, m) in self.swarm.iter().enumerate().skip(1) {
            if improves(m.best_cost, self.swarm[leader].best_cost) {
                leader = i;
            }
        }
        leader
    }

    /// Writes the swarm into the state: the population's current positions and costs, and the
    /// swarm's best position and cost as the state's particle.
    fn publish(&self, state: GpsoState) -> GpsoState {
        let leader = &self.swarm[self.leader];
        let best = Particle::new(
            leader.best_position.clone(),
            leader.best_cost,
            leader.velocity.clone(),
        );
        let population = self
            .swarm
            .iter()
            .map(|m| Particle::new(m.position.clone(), m.cost, m.velocity.clone()))
            .collect();
        state
            .individual(best)
            .cost(leader.best_cost)
            .population(population)
    }
}

impl<O, R> Solver<O, GpsoState> for Gpso<R>
where
    O: CostFunction<Param = Vec<f64>, Output = f64> + SyncAlias,
    R: Rng,
{
    fn name(&self) -> &str {
        "GPSO"
    }

    /// Draws the swarm uniformly in the box (or takes a population given in the state: its
    /// positions must lie in the box, and their costs are trusted) and evaluates it.
    fn init(
        &mut self,
        problem: &mut Problem<O>,
        mut state: GpsoState,
    ) -> Result<(GpsoState, Option<KV>), Error> {
        self.check().map_err(Error::new)?;
        self.swarm.clear();
        self.stalled = 0;
        match state.take_population() {
            Some(given) => {
                if given.len() != self.swarm_size {
                    return Err(Error::new(GpsoError::PopulationSize {
                        given: given.len(),
                        expected: self.swarm_size,
                    }));
                }
                for (index, particle) in given.into_iter().enumerate() {
                    if !self.inside(&particle.position) {
                        return Err(Error::new(GpsoError::PopulationOutside(index)));
                    }
                    let velocity = self.random_velocity();
                    self.swarm.push(Member {
                        best_position: particle.position.clone(),
                        best_cost: particle.cost,
                        position: particle.position,
                        velocity,
                        cost: particle.cost,
                    });
                }
            }
            None => {
                let mut positions = Vec::with_capacity(self.swarm_size);
                let mut velocities = Vec::with_capacity(self.swarm_size);
                for _ in 0..self.swarm_size {
                    let rng = &mut self.rng;
                    let position: Vec<f64> = self
                        .lower
                        .iter()
                        .zip(&self.upper)
                        .map(|(l, u)| (l + (u - l) * rng.random::<f64>()).clamp(*l, *u))
                        .collect();
                    positions.push(position);
                    velocities.push(self.random_velocity());
                }
                let costs = problem.bulk_cost(&positions)?;
                for ((position, velocity), cost) in positions.into_iter().zip(velocities).zip(costs)
                {
                    self.swarm.push(Member {
                        best_position: position.clone(),
                        best_cost: cost,
                        position,
                        velocity,
                        cost,
                    });
                }
            }
        }
        self.leader = self.find_leader();
        Ok((self.publish(state), None))
    }

    /// One generation: flight, then crossover and mutation of the non-elite particles, then
    /// one evaluation per particle (see the module documentation).
    fn next_iter(
        &mut self,
        problem: &mut Problem<O>,
        state: GpsoState,
    ) -> Result<(GpsoState, Option<KV>), Error> {
        if self.swarm.is_empty() || self.swarm.len() != self.swarm_size {
            return Err(Error::new(GpsoError::NotInitialised));
        }
        let rank_weights = self.rank_weights();
        let elite = self.elite_flags();
        let sigma = self.mutation_sigma(state.get_iter(), state.get_max_iters());
        let (p_min, p_max) = self.mutation_probability;
        let global = self.swarm[self.leader].best_position.clone();
        for i in 0..self.swarm.len() {
            self.fly(i, &global, rank_weights[i]);
            if elite[i] {
                continue;
            }
            if self.rng.random::<f64>() < self.crossover_probability {
                let mate = self.tournament();
                let mate_position = self.swarm[mate].best_position.clone();
                self.cross(i, &mate_position);
            }
            self.mutate(i, p_min + (p_max - p_min) * rank_weights[i], sigma);
        }
        let positions: Vec<Vec<f64>> = self.swarm.iter().map(|m| m.position.clone()).collect();
        let costs = problem.bulk_cost(&positions)?;
        let previous_best = self.swarm[self.leader].best_cost;
        for (member, cost) in self.swarm.iter_mut().zip(costs) {
            member.cost = cost;
            if improves(cost, member.best_cost) {
                member.best_cost = cost;
                member.best_position.clone_from(&member.position);
            }
        }
        self.leader = self.find_leader();
        if improves(self.swarm[self.leader].best_cost, previous_best) {
            self.stalled = 0;
        } else {
            self.stalled += 1;
        }
        Ok((self.publish(state), None))
    }

    fn terminate(&mut self, _state: &GpsoState) -> TerminationStatus {
        match self.stall_limit {
            Some(limit) if self.stalled >= limit => {
                TerminationStatus::Terminated(TerminationReason::SolverConverged)
            }
            _ => TerminationStatus::NotTerminated,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::optimize::history::HistoryObserver;
    use argmin::core::observers::ObserverMode;
    use argmin::core::Executor;
    use argmin::solver::particleswarm::ParticleSwarm;
    use std::cell::RefCell;
    use std::sync::atomic::{self, AtomicUsize};
    use std::sync::{Arc, Mutex};

    /// A cost function that records every point it is asked about and counts evaluations.
    struct Recorded {
        f: fn(&[f64]) -> f64,
        points: RefCell<Vec<Vec<f64>>>,
        evaluations: Arc<AtomicUsize>,
    }

    impl Recorded {
        fn new(f: fn(&[f64]) -> f64) -> Self {
            Recorded {
                f,
                points: RefCell::new(Vec::new()),
                evaluations: Arc::new(AtomicUsize::new(0)),
            }
        }

        fn evaluations(&self) -> usize {
            self.evaluations.load(atomic::Ordering::SeqCst)
        }
    }

    impl CostFunction for Recorded {
        type Param = Vec<f64>;
        type Output = f64;
        fn cost(&self, x: &Vec<f64>) -> Result<f64, Error> {
            self.points.borrow_mut().push(x.clone());
            self.evaluations.fetch_add(1, atomic::Ordering::SeqCst);
            Ok((self.f)(x))
        }
    }

    fn sphere(x: &[f64]) -> f64 {
        x.iter().map(|v| v * v).sum()
    }

    fn rosenbrock(x: &[f64]) -> f64 {
        (1.0 - x[0]).powi(2) + 100.0 * (x[1] - x[0] * x[0]).powi(2)
    }

    /// One coordinate's Rastrigin term; the function is their sum.
    fn rastrigin_term(v: f64) -> f64 {
        v * v - 10.0 * (TAU * v).cos() + 10.0
    }

    fn rastrigin(x: &[f64]) -> f64 {
        x.iter().map(|v| rastrigin_term(*v)).sum()
    }

    fn cube(n: usize, half: f64) -> (Vec<f64>, Vec<f64>) {
        (vec![-half; n], vec![half; n])
    }

    /// Outcome of one run: best position, best cost, every evaluated point.
    struct Outcome {
        best: Vec<f64>,
        cost: f64,
        points: Vec<Vec<f64>>,
    }

    fn run<S>(f: fn(&[f64]) -> f64, solver: S, iterations: u64) -> Outcome
    where
        S: Solver<Recorded, GpsoState>,
    {
        let result = Executor::new(Recorded::new(f), solver)
            .configure(|s| s.max_iters(iterations))
            .run()
            .expect("the solver runs");
        let state = result.state();
        let best = state
            .get_best_param()
            .expect("a best particle")
            .position
            .clone();
        let cost = state.get_best_cost();
        let points = result
            .problem()
            .problem
            .as_ref()
            .expect("problem")
            .points
            .take();
        Outcome { best, cost, points }
    }

    fn gpso(bounds: (Vec<f64>, Vec<f64>), particles: usize, seed: u64) -> Gpso<StdRng> {
        Gpso::new(bounds, particles).with_rng_generator(StdRng::seed_from_u64(seed))
    }

    fn pso(
        bounds: (Vec<f64>, Vec<f64>),
        particles: usize,
        seed: u64,
    ) -> ParticleSwarm<Vec<f64>, f64, StdRng> {
        ParticleSwarm::new(bounds, particles).with_rng_generator(StdRng::seed_from_u64(seed))
    }

    fn distance(x: &[f64], y: &[f64]) -> f64 {
        x.iter()
            .zip(y)
            .map(|(a, b)| (a - b).powi(2))
            .sum::<f64>()
            .sqrt()
    }

    fn bits(x: &[f64]) -> Vec<u64> {
        x.iter().map(|v| v.to_bits()).collect()
    }

    #[test]
    fn same_seed_repeats_bit_for_bit_and_another_seed_does_not() {
        let first = run(rastrigin, gpso(cube(3, 5.12), 20, 11), 30);
        let again = run(rastrigin, gpso(cube(3, 5.12), 20, 11), 30);
        let other = run(rastrigin, gpso(cube(3, 5.12), 20, 12), 30);
        assert_eq!(bits(&first.best), bits(&again.best));
        assert_eq!(first.cost.to_bits(), again.cost.to_bits());
        assert_eq!(first.points.len(), 20 * 31);
        assert!(first
            .points
            .iter()
            .zip(&again.points)
            .all(|(a, b)| bits(a) == bits(b)));
        // Another seed draws another first swarm, so the trajectories part at once.
        assert_ne!(bits(&first.points[0]), bits(&other.points[0]));
        assert_ne!(bits(&first.best), bits(&other.best));
    }

    #[test]
    fn sphere_minimum_is_found() {
        // f = |x|^2, so f < 1e-10 puts x within 1e-5 of the origin.
        for seed in 0..10 {
            let out = run(sphere, gpso(cube(5, 5.0), 30, seed), 100);
            assert!(out.cost < 1e-10, "seed {seed}: cost {}", out.cost);
            assert!(distance(&out.best, &[0.0; 5]) < 1e-5, "seed {seed}");
            assert_eq!(out.cost.to_bits(), sphere(&out.best).to_bits());
        }
    }

    #[test]
    fn rosenbrock_minimum_is_found() {
        // At (1, 1) the Hessian is [[802, -400], [-400, 200]] with least eigenvalue
        // (1002 - sqrt(1002^2 - 4 * 400)) / 2 = 0.3994, so f < 1e-8 lies within
        // sqrt(2e-8 / 0.3994) = 2.24e-4 of the minimum (to leading order).
        let least_eigenvalue = (1002.0 - (1002.0f64.powi(2) - 1600.0).sqrt()) / 2.0;
        let reach = (2.0 * 1e-8 / least_eigenvalue).sqrt();
        assert!((reach - 2.24e-4).abs() < 1e-6);
        for seed in 0..10 {
            let out = run(rosenbrock, gpso(cube(2, 2.0), 30, seed), 200);
            assert!(out.cost < 1e-8, "seed {seed}: cost {}", out.cost);
            assert!(distance(&out.best, &[1.0, 1.0]) < reach, "seed {seed}");
        }
    }

    #[test]
    fn rastrigin_2d_minimum_is_found() {
        // Near the origin f = (1 + 20 pi^2) |x|^2 to leading order, so f < 1e-10 lies within
        // 1e-5 / sqrt(1 + 20 pi^2) = 7.1e-7 of it.
        let reach = 1e-5 / (1.0 + 20.0 * std::f64::consts::PI.powi(2)).sqrt();
        for seed in 0..10 {
            let out = run(rastrigin, gpso(cube(2, 5.12), 30, seed), 100);
            assert!(out.cost < 1e-10, "seed {seed}: cost {}", out.cost);
            assert!(
                distance(&out.best, &[0.0, 0.0]) < 1.01 * reach,
                "seed {seed}"
            );
        }
    }

    #[test]
    fn rastrigin_5d_escapes_local_minima_where_plain_swarm_does_not() {
        // Every Rastrigin term is at least 0.99 outside |v| < 1/2 (checked here by a dense
        // scan), so a cost below 0.99 is in the global minimum's basin and any other run ended
        // in a local minimum.
        let outside = (0..=46_200)
            .map(|k| rastrigin_term(0.5 + k as f64 * 1e-4))
            .fold(f64::INFINITY, f64::min);
        assert!(outside > 0.99);
        let (particles, iterations) = (60, 500);
        let mut gpso_global = 0;
        let mut swarm_global = 0;
        for seed in 0..10 {
            let ours = run(rastrigin, gpso(cube(5, 5.12), particles, seed), iterations);
            let plain = run(rastrigin, pso(cube(5, 5.12), particles, seed), iterations);
            assert_eq!(ours.points.len(), plain.points.len());
            gpso_global += usize::from(ours.cost < 0.99);
            swarm_global += usize::from(plain.cost < 0.99);
            // Every GPSO run reaches the global minimum itself.
            assert!(ours.cost < 1e-10, "seed {seed}: cost {}", ours.cost);
        }
        assert_eq!(gpso_global, 10);
        assert!(
            swarm_global < gpso_global,
            "plain swarm: {swarm_global} of 10"
        );
    }

    /// Sum of coordinates: least at the lower corner of any box.
    fn coordinate_sum(x: &[f64]) -> f64 {
        x.iter().sum()
    }

    #[test]
    fn every_evaluated_point_lies_in_the_box() {
        // Bounds with a negative, a positive and a zero-width coordinate; the cost pushes
        // every particle onto the lower walls, and strong mutation and wide blending throw
        // steps well past the walls.
        let lower = vec![1.0, -2.0, 0.5];
        let upper = vec![3.0, -1.0, 0.5];
        let least = coordinate_sum(&lower);
        for scheme in [
            Crossover::Arithmetic,
            Crossover::Blend { alpha: 2.0 },
            Crossover::Uniform,
        ] {
            let solver = gpso((lower.clone(), upper.clone()), 15, 5)
                .with_crossover(0.9, scheme)
                .and_then(|g| g.with_mutation_probability(0.5, 1.0))
                .and_then(|g| g.with_mutation_strength(1.0, 0.5))
                .and_then(|g| g.with_velocity_limit(2.0))
                .expect("valid settings");
            let out = run(coordinate_sum, solver, 60);
            assert_eq!(out.points.len(), 15 * 61);
            for point in &out.points {
                assert_eq!(point.len(), 3);
                for (d, v) in point.iter().enumerate() {
                    assert!(lower[d] <= *v && *v <= upper[d], "{scheme:?}: {point:?}");
                }
            }
            // Walls stop particles exactly on the bound, so the corner itself is reached.
            assert!((out.cost - least).abs() < 1e-12, "{scheme:?}: {}", out.cost);
        }
    }

    #[test]
    fn history_observer_records_a_non_increasing_best() {
        let (particles, iterations) = (20, 40);
        let problem = Recorded::new(rastrigin);
        let evaluations = problem.evaluations.clone();
        let history = Arc::new(Mutex::new(Vec::new()));
        let observer = HistoryObserver {
            run: 1,
            evaluations: evaluations.clone(),
            history: history.clone(),
        };
        let result = Executor::new(problem, gpso(cube(4, 5.12), particles, 3))
            .configure(|s| s.max_iters(iterations))
            .add_observer(observer, ObserverMode::Always)
            .run()
            .expect("GPSO runs");
        let history = history.lock().unwrap();
        assert_eq!(history.len(), iterations as usize);
        for (k, point) in history.iter().enumerate() {
            assert_eq!(point.run, 1);
            assert_eq!(point.iteration, k as u64);
            // The first swarm, then one evaluation per particle and iteration.
            assert_eq!(point.evaluations, particles * (k + 2));
        }
        assert!(history
            .windows(2)
            .all(|w| w[1].best_merit <= w[0].best_merit));
        // The reported best is the least cost of all evaluated points.
        let points = result
            .problem()
            .problem
            .as_ref()
            .expect("problem")
            .points
            .take();
        let least = points
            .iter()
            .map(|p| rastrigin(p))
            .fold(f64::INFINITY, f64::min);
        let best = result.state().get_best_cost();
        assert_eq!(best.to_bits(), least.to_bits());
        assert_eq!(
            history.last().map(|p| p.best_merit.to_bits()),
            Some(least.to_bits())
        );
        assert_eq!(
            evaluations.load(atomic::Ordering::SeqCst),
            particles * (iterations as usize + 1)
        );
    }

    #[test]
    fn stall_limit_stops_a_search_that_cannot_improve() {
        let solver = gpso(cube(2, 1.0), 8, 1)
            .with_stall_limit(7)
            .expect("valid limit");
        let result = Executor::new(Recorded::new(|_| 4.0), solver)
            .configure(|s| s.max_iters(100))
            .run()
            .expect("GPSO runs");
        let state = result.state();
        assert_eq!(state.get_iter(), 7);
        assert_eq!(
            state.get_termination_reason(),
            Some(&TerminationReason::SolverConverged)
        );
        assert_eq!(
            result.problem().problem.as_ref().unwrap().evaluations(),
            8 * 8
        );
    }

    #[test]
    fn rank_weights_inertia_and_mutation_schedule_follow_their_rules() {
        let mut solver = gpso(cube(1, 1.0), 5, 0);
        solver.swarm = [1.0, 2.0, 3.0, 10.0, f64::NAN]
            .iter()
            .map(|&cost| Member {
                position: vec![0.0],
                velocity: vec![0.0],
                cost,
                best_position: vec![0.0],
                best_cost: cost,
            })
            .collect();
        // Finite costs 1, 2, 3, 10: least 1, mean 4, so b = (f - 1) / 3 clipped to [0, 1].
        let weights = solver.rank_weights();
        let expected = [0.0, 1.0 / 3.0, 2.0 / 3.0, 1.0, 1.0];
        for (w, e) in weights.iter().zip(expected) {
            assert!((w - e).abs() < 1e-15, "{weights:?}");
        }
        assert_eq!(solver.elite_flags(), vec![true, true, false, false, false]);
        // sigma falls from 0.1 to 0.001 geometrically: half-way (iteration 4 of 10) it is
        // 0.1 * 0.01^(1/2) = 0.01; at the last iteration 0.001; without a limit 0.1.
        assert!((solver.mutation_sigma(4, 10) - 0.01).abs() < 1e-15);
        assert!((solver.mutation_sigma(9, 10) - 0.001).abs() < 1e-15);
        assert_eq!(solver.mutation_sigma(9, u64::MAX), 0.1);
        // Equal costs say nothing: every particle explores.
        for m in solver.swarm.iter_mut() {
            m.cost = 2.0;
        }
        assert_eq!(solver.rank_weights(), vec![1.0; 5]);
    }

    #[test]
    fn a_given_population_is_taken_as_the_first_swarm() {
        let positions = [[0.5, 0.5], [-0.25, 0.0], [1.0, -1.0], [0.0, 0.75]];
        let population: Vec<_> = positions
            .iter()
            .map(|p| Particle::new(p.to_vec(), sphere(p), vec![0.0, 0.0]))
            .collect();
        let problem = Recorded::new(sphere);
        let evaluations = problem.evaluations.clone();
        let result = Executor::new(problem, gpso(cube(2, 1.0), 4, 0))
            .configure(|s| s.population(population.clone()).max_iters(0))
            .run()
            .expect("GPSO runs");
        // No evaluation is spent on a given swarm; its best is (-0.25, 0) with cost 0.0625.
        assert_eq!(evaluations.load(atomic::Ordering::SeqCst), 0);
        assert_eq!(result.state().get_best_cost(), 0.0625);
        let best = result.state().get_best_param().expect("a best particle");
        assert_eq!(best.position, vec![-0.25, 0.0]);

        let mut outside = population;
        outside[2].position = vec![1.5, 0.0];
        let error = Executor::new(Recorded::new(sphere), gpso(cube(2, 1.0), 4, 0))
            .configure(|s| s.population(outside).max_iters(3))
            .run()
            .err()
            .expect("a particle outside the box is refused");
        assert_eq!(
            error.downcast_ref::<GpsoError>(),
            Some(&GpsoError::PopulationOutside(2))
        );
    }

    #[test]
    fn invalid_settings_are_errors_not_panics() {
        let run_error = |solver: Gpso<StdRng>| {
            Executor::new(Recorded::new(sphere), solver)
                .configure(|s| s.max_iters(5))
                .run()
                .err()
                .and_then(|e| e.downcast_ref::<GpsoError>().cloned())
        };
        assert_eq!(
            run_error(Gpso::new((vec![0.0, 2.0], vec![1.0, 1.0]), 10)),
            Some(GpsoError::BoundsOrder {
                index: 1,
                lower: 2.0,
                upper: 1.0
            })
        );
        assert_eq!(
            run_error(Gpso::new((vec![0.0], vec![1.0, 1.0]), 10)),
            Some(GpsoError::BoundsLength { lower: 1, upper: 2 })
        );
        assert_eq!(
            run_error(Gpso::new((vec![], vec![]), 10)),
            Some(GpsoError::NoDimension)
        );
        assert!(matches!(
            run_error(Gpso::new((vec![f64::NAN], vec![1.0]), 10)),
            Some(GpsoError::BoundsOrder { index: 0, .. })
        ));
        assert_eq!(
            run_error(Gpso::new(cube(2, 1.0), 1)),
            Some(GpsoError::SwarmSize(1))
        );
        let g = || Gpso::new(cube(2, 1.0), 10);
        assert!(g().with_inertia_range(0.9, 0.4).is_err());
        assert!(g().with_inertia_range(-0.1, 0.4).is_err());
        assert!(g().with_cognitive_factor(f64::NAN).is_err());
        assert!(g().with_social_factor(-1.0).is_err());
        assert!(g().with_velocity_limit(0.0).is_err());
        assert!(g().with_crossover(1.5, Crossover::Uniform).is_err());
        assert!(g()
            .with_crossover(0.5, Crossover::Blend { alpha: -1.0 })
            .is_err());
        assert!(g().with_mutation_probability(0.3, 0.2).is_err());
        assert!(g().with_mutation_strength(0.1, 0.0).is_err());
        assert_eq!(
            g().with_elite_count(11).err(),
            Some(GpsoError::Elite {
                elite: 11,
                swarm: 10
            })
        );
        assert!(g().with_stall_limit(0).is_err());
    }
}
