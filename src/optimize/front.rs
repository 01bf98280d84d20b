//! The multi-objective search: NSGA-II ([`super::nsga2`]) over the design space's unit box,
//! each design assessed once by the merit (which records it) for all its objectives and for
//! the total violation its penalty sums; then the reported front designs (the extremes of
//! every objective and points spread along the front), each refined by the epsilon-constraint
//! SQP step ([`super::sqp::refine_holding`]: the first objective improved with the others
//! held at the point's values), kept only when the refined design is feasible and not
//! dominated by the design it started from; and the knee ([`super::pareto::knee`]) chosen as
//! the design the rest of the report shows.

use super::drivers::Search;
use super::merit::{Merit, Trial, UNASSEMBLED};
use super::nsga2::{first_front, Member, Nsga2, Nsga2State};
use super::pareto::{dominates, knee, Assessment};
use crate::constraints::Margin;
use crate::evaluate::Evaluation;
use crate::problem::Objective;
use argmin::core::observers::ObserverMode;
use argmin::core::{CostFunction, Error, Executor, SendAlias, SyncAlias};
use rand::rngs::StdRng;
use rand::SeedableRng;
use rayon::prelude::*;
use std::sync::{Mutex, PoisonError};

/// Evaluations kept for the front's plot, at most (later ones are not kept).
pub const MAX_CLOUD: usize = 20_000;

/// One evaluated design as the plot shows it.
#[derive(Debug, Clone, PartialEq)]
pub struct CloudPoint {
    /// Its position in the unit box.
    pub unit: Vec<f64>,
    /// Its objectives, in their units.
    pub objectives: Vec<f64>,
    /// Whether it satisfies every constraint.
    pub feasible: bool,
}

/// One design of the reported front.
#[derive(Debug, Clone, PartialEq)]
pub struct FrontDesign {
    /// Its unit-box position.
    pub unit: Vec<f64>,
    /// Its variables, in file units, in the problem's order.
    pub variables: Vec<f64>,
    /// Its objectives, in their units, in the problem's order.
    pub objectives: Vec<f64>,
    /// The objectives of the front point it was refined from.
    pub unrefined: Vec<f64>,
    /// Whether the refinement was kept.
    pub refined: bool,
    /// Whether it satisfies every constraint.
    pub feasible: bool,
    /// Its margins.
    pub margins: Vec<Margin>,
}

impl FrontDesign {
    /// The smallest of its margins (each in its own unit), if it has any.
    pub fn least_margin(&self) -> Option<&Margin> {
        self.margins
            .iter()
            .min_by(|a, b| a.margin.total_cmp(&b.margin))
    }
}

/// What the multi-objective search found.
#[derive(Debug, Clone, PartialEq)]
pub struct ParetoFront {
    /// The objectives, in the problem's order.
    pub objectives: Vec<Objective>,
    /// Each objective's unit in this problem ([`crate::Problem::objective_unit`]).
    pub units: Vec<&'static str>,
    /// The reported designs, best first objective first; feasible unless no design was.
    pub designs: Vec<FrontDesign>,
    /// The index in `designs` of the one the report shows (the knee).
    pub chosen: usize,
    /// For each objective, the index in `designs` of its best design.
    pub extremes: Vec<usize>,
    /// The evaluations made by NSGA-II (at most [`MAX_CLOUD`]).
    pub cloud: Vec<CloudPoint>,
    /// Members of the last generation's non-dominated front.
    pub front_size: usize,
}

/// The merit as a multi-objective argmin problem: every objective (minimised) and the total
/// violation of one evaluation, recorded. A generation's designs are evaluated in parallel
/// and recorded (and added to the cloud) in their order.
struct ParetoProblem<'m, 'a> {
    merit: &'m Merit<'a>,
    objectives: &'m [Objective],
    cloud: Mutex<Vec<CloudPoint>>,
}

impl ParetoProblem<'_, '_> {
    /// The assessment of the design at `unit`, measured as `trial` and `evaluation` (already
    /// recorded), its point added to the cloud while there is room.
    fn assessment(
        &self,
        unit: &[f64],
        trial: &Trial,
        evaluation: Option<Evaluation>,
    ) -> Assessment {
        let values: Option<Vec<f64>> = evaluation.as_ref().and_then(|ev| {
            let values: Vec<f64> = self.objectives.iter().map(|&o| ev.objective(o)).collect();
            values.iter().all(|v| v.is_finite()).then_some(values)
        });
        let (Some(ev), Some(values)) = (evaluation, values) else {
            // Worse than any assembled design: the merit of a design that does not close is
            // UNASSEMBLED plus its penalised shortfall.
            let violation = if trial.merit.is_finite() {
                trial.merit.max(UNASSEMBLED)
            } else {
                f64::MAX
            };
            return Assessment {
                objectives: vec![0.0; self.objectives.len()],
                violation,
            };
        };
        let violation: f64 = ev.margins.iter().map(|m| (-m.margin).max(0.0)).sum();
        let mut cloud = self.cloud.lock().unwrap_or_else(PoisonError::into_inner);
        if cloud.len() < MAX_CLOUD {
            cloud.push(CloudPoint {
                unit: unit.to_vec(),
                objectives: values.clone(),
                feasible: ev.feasible(),
            });
        }
        Assessment {
            objectives: minimised(self.objectives, &values),
            // A margin that cannot be found ranks the design with those that do not close.
            violation: if violation.is_finite() {
                violation
            } else {
                UNASSEMBLED
            },
        }
    }
}

impl CostFunction for ParetoProblem<'_, '_> {
    type Param = Vec<f64>;
    type Output = Assessment;

    fn cost(&self, unit: &Vec<f64>) -> Result<Assessment, Error> {
        let (trial, evaluation) = self.merit.assess(unit);
        Ok(self.assessment(unit, &trial, evaluation))
    }

    /// A generation, evaluated in parallel and recorded in its order.
    fn bulk_cost<P>(&self, params: &[P]) -> Result<Vec<Assessment>, Error>
    where
        P: std::borrow::Borrow<Vec<f64>> + SyncAlias,
        Assessment: SendAlias,
        Self: SyncAlias,
    {
        let units: Vec<Vec<f64>> = params.iter().map(|p| p.borrow().clone()).collect();
        let assessed = self.merit.assess_all(&units);
        Ok(units
            .iter()
            .zip(assessed)
            .map(|(unit, (trial, evaluation))| self.assessment(unit, &trial, evaluation))
            .collect())
    }
}

/// Objective values (their units) as minimised numbers: maximised ones negated.
pub fn minimised(objectives: &[Objective], values: &[f64]) -> Vec<f64> {
    objectives
        .iter()
        .zip(values)
        .map(|(o, v)| if o.maximizes() { -v } else { *v })
        .collect()
}

/// The NSGA-II settings of a search.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct FrontSettings {
    /// Designs per generation.
    pub population: usize,
    /// Generations after the first.
    pub generations: u64,
    /// Front designs reported.
    pub front_points: usize,
    /// Whether each reported design is refined.
    pub refine: bool,
    /// The seed.
    pub seed: u64,
}

/// Run NSGA-II on `search`'s merit for `objectives` (the merit's own objective first), pick
/// and refine the reported designs, and choose the knee.
pub fn pareto_search(
    search: &mut Search,
    objectives: &[Objective],
    settings: FrontSettings,
) -> ParetoFront {
    let n = search.merit.space.dimension();
    let solver = Nsga2::new((vec![0.0; n], vec![1.0; n]), settings.population)
        .with_rng_generator(StdRng::seed_from_u64(settings.seed));
    let observer = search.observer();
    let problem = ParetoProblem {
        merit: &search.merit,
        objectives,
        cloud: Mutex::new(Vec::new()),
    };
    let result = Executor::new(problem, solver)
        .configure(|s: Nsga2State| s.max_iters(settings.generations))
        .add_observer(observer, ObserverMode::Always)
        .run();
    let (population, cloud) = match result {
        Ok(mut r) => {
            let population = r.state.take_population().unwrap_or_default();
            let cloud = r
                .problem
                .take_problem()
                .map(|p| p.cloud.into_inner().unwrap_or_else(PoisonError::into_inner))
                .unwrap_or_default();
            (population, cloud)
        }
        Err(_) => (Vec::new(), Vec::new()),
    };
    let merit = &search.merit;
    let front: Vec<&Member> = first_front(&population);
    let front_size = front.len();
    let picked = pick(&front, settings.front_points);
    // Each picked design is refined apart (in parallel), then recorded in the order picked.
    let refined: Vec<(Merit, Option<FrontDesign>)> = picked
        .par_iter()
        .map(|m| {
            let apart = merit.fork();
            let design = front_design(&apart, objectives, &m.position, settings.refine);
            (apart, design)
        })
        .collect();
    let mut designs: Vec<FrontDesign> = Vec::with_capacity(refined.len());
    for (apart, design) in refined {
        merit.absorb(apart);
        designs.extend(design);
    }
    if designs.is_empty() {
        // Nothing could be evaluated: the search's lowest-merit design, as it stands.
        let best = merit.recorded().best_merit.clone();
        if let Some(d) = best.and_then(|t| front_design(merit, objectives, &t.unit, false)) {
            designs.push(d);
        }
    }
    // Refinement may have moved one reported design past another, and the last generation
    // may have lost a design that beats one of its own: keep the non-dominated ones (among
    // feasible designs; all of them when none is feasible), judged against each other, the
    // whole last front and every feasible design NSGA-II evaluated, without repeats.
    let any_feasible = designs.iter().any(|d| d.feasible);
    designs.retain(|d| d.feasible || !any_feasible);
    if any_feasible {
        // A design that an evaluated feasible one beats gives its place to the best of those
        // (by the first objective), as that design stands.
        let feasible_cloud: Vec<(&CloudPoint, Vec<f64>)> = cloud
            .iter()
            .filter(|c| c.feasible)
            .map(|c| (c, minimised(objectives, &c.objectives)))
            .collect();
        let mut replacements = Vec::new();
        for d in &designs {
            let key = minimised(objectives, &d.objectives);
            let better = feasible_cloud
                .iter()
                .filter(|(_, k)| dominates(k, &key))
                .min_by(|(_, a), (_, b)| a[0].total_cmp(&b[0]));
            if let Some(r) =
                better.and_then(|(c, _)| front_design(merit, objectives, &c.unit, false))
            {
                replacements.push(r);
            }
        }
        designs.extend(replacements.into_iter().filter(|r| r.feasible));
    }
    let keys: Vec<Vec<f64>> = designs
        .iter()
        .map(|d| minimised(objectives, &d.objectives))
        .collect();
    let rivals: Vec<Vec<f64>> = front
        .iter()
        .filter(|m| m.assessment.feasible())
        .map(|m| m.assessment.objectives.clone())
        .chain(
            cloud
                .iter()
                .filter(|c| c.feasible)
                .map(|c| minimised(objectives, &c.objectives)),
        )
        .collect();
    let mut kept: Vec<FrontDesign> = Vec::new();
    let mut kept_keys: Vec<Vec<f64>> = Vec::new();
    for (d, k) in designs.into_iter().zip(&keys) {
        let beaten = keys.iter().chain(&rivals).any(|other| dominates(other, k));
        if (!any_feasible || !beaten) && !kept_keys.contains(k) {
            kept_keys.push(k.clone());
            kept.push(d);
        }
    }
    let mut order: Vec<usize> = (0..kept.len()).collect();
    order.sort_by(|&a, &b| {
        kept_keys[a]
            .iter()
            .zip(&kept_keys[b])
            .map(|(x, y)| x.total_cmp(y))
            .find(|o| o.is_ne())
            .unwrap_or(std::cmp::Ordering::Equal)
    });
    let designs: Vec<FrontDesign> = order.iter().map(|&i| kept[i].clone()).collect();
    let keys: Vec<Vec<f64>> = order.iter().map(|&i| kept_keys[i].clone()).collect();
    let extremes: Vec<usize> = (0..objectives.len())
        .map(|k| {
            (0..keys.len())
                .min_by(|&a, &b| keys[a][k].total_cmp(&keys[b][k]).then(a.cmp(&b)))
                .unwrap_or(0)
        })
        .collect();
    let chosen = if any_feasible {
        knee(&keys).unwrap_or(0)
    } else {
        0
    };
    ParetoFront {
        objectives: objectives.to_vec(),
        units: objectives
            .iter()
            .map(|&o| search.merit.problem.objective_unit(o))
            .collect(),
        designs,
        chosen,
        extremes,
        cloud,
        front_size,
    }
}

/// At most `count` members of a front: the best of each objective, then members evenly
/// spaced in the order of the first objective.
fn pick<'p>(front: &[&'p Member], count: usize) -> Vec<&'p Member> {
    let mut unique: Vec<&Member> = Vec::new();
    for m in front {
        if !unique
            .iter()
            .any(|u| u.assessment.objectives == m.assessment.objectives)
        {
            unique.push(m);
        }
    }
    let by = |k: usize| {
        move |a: &&&Member, b: &&&Member| {
            a.assessment.objectives[k].total_cmp(&b.assessment.objectives[k])
        }
    };
    let mut sorted = unique.clone();
    sorted.sort_by(|a, b| {
        a.assessment.objectives[0]
            .total_cmp(&b.assessment.objectives[0])
            .then(
                a.assessment.objectives[1..]
                    .partial_cmp(&b.assessment.objectives[1..])
                    .unwrap_or(std::cmp::Ordering::Equal),
            )
    });
    if sorted.len() <= count {
        return sorted;
    }
    let m = sorted.first().map_or(0, |s| s.assessment.objectives.len());
    let mut chosen: Vec<usize> = Vec::new();
    for k in 0..m {
        if let Some((i, _)) = sorted.iter().enumerate().min_by(|a, b| by(k)(&a.1, &b.1)) {
            if !chosen.contains(&i) {
                chosen.push(i);
            }
        }
    }
    let last = (sorted.len() - 1) as f64;
    let slots = count.saturating_sub(1).max(1) as f64;
    let mut k = 0usize;
    while chosen.len() < count && k <= count * 4 {
        // Evenly spaced positions, then the gaps between them.
        let i = ((k as f64 * last / slots).round() as usize).min(sorted.len() - 1);
        if !chosen.contains(&i) {
            chosen.push(i);
        }
        k += 1;
    }
    let mut i = 0;
    while chosen.len() < count && i < sorted.len() {
        if !chosen.contains(&i) {
            chosen.push(i);
        }
        i += 1;
    }
    chosen.sort_unstable();
    chosen.into_iter().map(|i| sorted[i]).collect()
}

/// The front design at `unit`, refined when `refine` (and kept refined only when the refined
/// design is feasible and its start does not dominate it).
fn front_design(
    merit: &Merit,
    objectives: &[Objective],
    unit: &[f64],
    refine: bool,
) -> Option<FrontDesign> {
    let (_, start) = merit.assess(unit);
    let start = start?;
    let values: Vec<f64> = objectives.iter().map(|&o| start.objective(o)).collect();
    if !values.iter().all(|v| v.is_finite()) {
        return None;
    }
    let mut design = FrontDesign {
        unit: unit.to_vec(),
        variables: merit.space.values(unit),
        objectives: values.clone(),
        unrefined: values.clone(),
        refined: false,
        feasible: start.feasible(),
        margins: start.margins.clone(),
    };
    if !(refine && start.feasible()) {
        return Some(design);
    }
    let held: Vec<(Objective, f64)> = objectives[1..]
        .iter()
        .zip(&values[1..])
        .map(|(&o, &v)| (o, v))
        .collect();
    let x = merit
        .space
        .clamp(&super::sqp::refine_holding(merit, unit, &held));
    let (_, refined) = merit.assess(&x);
    if let Some(ev) = refined {
        let new: Vec<f64> = objectives.iter().map(|&o| ev.objective(o)).collect();
        let old_key = minimised(objectives, &values);
        let new_key = minimised(objectives, &new);
        let sound = new.iter().all(|v| v.is_finite());
        // The refinement improves the first objective with the others held: a held one may
        // not come back worse than the SQP's margin tolerance allows.
        let held_kept = new_key[1..]
            .iter()
            .zip(&old_key[1..])
            .all(|(n, o)| *n <= o + super::ACTIVE_TOLERANCE * o.abs().max(1.0));
        if sound
            && held_kept
            && ev.feasible()
            && new_key != old_key
            && !dominates(&old_key, &new_key)
        {
            design.unit = x.clone();
            design.variables = merit.space.values(&x);
            design.objectives = new;
            design.refined = true;
            design.margins = ev.margins.clone();
        }
    }
    Some(design)
}
