//! The bounds every problem file is held to, in one place: the file's size, the length of every
//! list, the size of every number, each count's range, and the total work of one run. They are
//! checked before anything is computed, so that no input can exhaust memory, run for days, or
//! carry a number that is not finite into a result.

use super::{field, FieldError};

/// The largest problem file, bytes.
pub const MAX_FILE_BYTES: u64 = 1 << 20;

/// The longest list in a file (points, links, constraints, variables, sweep values, pairs...).
pub const MAX_LIST_LENGTH: usize = 1000;

/// The largest magnitude of any number in a file (in its own unit: mm, deg, g, Hz, m/s, ...).
/// Physical inputs are many orders of magnitude inside it, and products of a few dozen such
/// numbers stay finite.
pub const MAX_MAGNITUDE: f64 = 1e9;

/// The least magnitude of a number other than zero: below it a divisor would overflow what it
/// divides.
pub const MIN_MAGNITUDE: f64 = 1e-9;

/// Keys whose numbers are identifiers rather than quantities, so not held to the magnitudes.
const UNBOUNDED_KEYS: [&str; 1] = ["seed"];

/// Wings driven by one crank, at most.
pub const MAX_WINGS: usize = 16;
/// Particles in a swarm, at most.
pub const MAX_PARTICLES: usize = 10_000;
/// Iterations of one swarm run or one Nelder-Mead start, at most.
pub const MAX_ITERATIONS: u64 = 100_000;
/// Starts (runs) of a search, at most.
pub const MAX_STARTS: usize = 1_000;
/// Designs per NSGA-II generation, at most (its non-dominated sort keeps every pair of
/// parents and offspring that one dominates: 4 million at this bound).
pub const MAX_POPULATION: usize = 1_000;
/// NSGA-II generations, at most.
pub const MAX_GENERATIONS: u64 = 100_000;
/// Grid values per variable, at most.
pub const MAX_GRID_POINTS_PER_VARIABLE: usize = 10_000;
/// Builds a tolerance analysis draws (`[tolerance] samples`, `--samples`), at most.
pub const MAX_TOLERANCE_SAMPLES: usize = 1_000_000;
/// Points of a target path, at most.
pub const MAX_TARGET_POINTS: usize = 1000;
/// Fourier harmonics a shape match compares, at most.
pub const MAX_HARMONICS: usize = 100;
/// Grid points of a whole grid search, at most.
pub const MAX_GRID_POINTS: f64 = 5e7;

/// The most work one run may do, in sample-evaluations: the evaluations a search may make
/// times the cost of one ([`evaluation_cost`]). One unit takes 20 to 40 ns on a current core,
/// so the cap is about an hour of search; the committed problems need at most 0.4 % of it.
pub const MAX_WORK: f64 = 1e11;

/// The most work the analysis of one design may do, in sample-evaluations, with its loads at
/// every sweep point: a few seconds where strips dominate, up to half a minute where points
/// do; the committed problems need at most 4 % of it.
pub const MAX_ANALYSIS_WORK: f64 = 1e9;

/// The cost of one evaluation, in sample-evaluations: the cycle's samples times its points,
/// and with loads, the blade-element strips of every wing at every sample.
pub fn evaluation_cost(steps: usize, points: usize, strips_times_wings: Option<usize>) -> f64 {
    let per_sample = points as f64 + strips_times_wings.map_or(0.0, |s| 4.0 * s as f64);
    steps as f64 * per_sample
}

/// The work of NSGA-II's bookkeeping, in sample-evaluations: each generation sorts parents and
/// offspring together, `(2 population)^2` comparisons of `objectives` numbers each, counted as
/// one sample-evaluation per comparison (the cost of one is of that order). Counted in a
/// search's total work beside its evaluations, so a huge population of cheap designs is
/// bounded too.
pub fn sorting_work(population: usize, generations: u64, objectives: usize) -> f64 {
    let pool = 2.0 * population as f64;
    (generations as f64 + 1.0) * pool * pool * objectives as f64
}

/// `value` of the count at `at` lies in `min..=max`.
pub fn count<T>(at: &str, value: T, min: T, max: T) -> Result<T, FieldError>
where
    T: PartialOrd + Copy + std::fmt::Display,
{
    if value < min || value > max {
        Err(field(
            at,
            format!("must be between {min} and {max}, got {value}"),
        ))
    } else {
        Ok(value)
    }
}

/// Why the number `value` at `path` (a key path such as `mechanism.crank_mm`) is refused
/// whatever its key, or `None`: not finite, or of a magnitude outside [`MIN_MAGNITUDE`] ..
/// [`MAX_MAGNITUDE`] (zero allowed).
pub fn number_problem(path: &str, value: f64) -> Option<String> {
    let last = path.rsplit('.').next().unwrap_or(path);
    let key = last.split('[').next().unwrap_or(last);
    if UNBOUNDED_KEYS.contains(&key) {
        return None;
    }
    if !value.is_finite() {
        return Some(format!("must be a finite number, got {value}"));
    }
    let size = value.abs();
    if size > MAX_MAGNITUDE || (size > 0.0 && size < MIN_MAGNITUDE) {
        return Some(format!(
            "{value:e} is outside the sizes flapsynth accepts for any number (0, or \
             {MIN_MAGNITUDE:e} to {MAX_MAGNITUDE:e} in size, in the key's unit)"
        ));
    }
    None
}

/// Why a list of `length` entries is refused, or `None`.
pub fn list_problem(length: usize) -> Option<String> {
    (length > MAX_LIST_LENGTH)
        .then(|| format!("has {length} entries, more than the {MAX_LIST_LENGTH} a list may have"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_outside_the_sizes_are_refused() {
        assert!(number_problem("mechanism.crank_mm", 13.0).is_none());
        assert!(number_problem("mechanism.crank_mm", 0.0).is_none());
        assert!(number_problem("mechanism.crank_mm", -1e9).is_none());
        for bad in [f64::NAN, f64::INFINITY, 1e300, -1e10, 1e-300, 5e-10] {
            assert!(number_problem("mechanism.crank_mm", bad).is_some(), "{bad}");
        }
        assert!(number_problem("optimize.seed", 1e18).is_none());
    }

    #[test]
    fn counts_hold_their_ranges() {
        assert_eq!(count("x", 40usize, 2, MAX_PARTICLES).unwrap(), 40);
        let e = count(
            "optimize.optimizer.particles",
            1_000_000_000usize,
            2,
            MAX_PARTICLES,
        )
        .unwrap_err();
        assert_eq!(e.message, "must be between 2 and 10000, got 1000000000");
        assert!(list_problem(MAX_LIST_LENGTH).is_none());
        assert!(list_problem(MAX_LIST_LENGTH + 1).is_some());
    }
}
