//! One analysis for every model: it reads the sampled motion and fills the figure table from
//! the model's outputs (wing lines, joint angles, extents, areas, coordinates, mirror gaps,
//! traced paths) and loops (every dyad's transmission angle and toggle clearance, every crank
//! loop's Grashof class), with the mobility count. A crank loop's transmission extremes and a
//! crank-rocker's flap limits come in closed form ([`crate::linkage::crank_loop`]); every other
//! extreme is located on the samples and refined between them with the linkage's analytic
//! rates ([`extrema`]).

pub mod efd;
pub mod extrema;
pub mod figure_eight;
pub mod figures;
pub mod grashof;
mod outputs;
pub mod path_match;
pub mod unfolding;

pub use crate::linkage::mobility;

pub use figures::{Figure, Figures, Group, Origin, Value};
pub use grashof::{GrashofClass, GrashofTerms};

use crate::linkage::crank_loop::CrankLoop;
use crate::linkage::signals::{dyad_transmission_key, dyad_transmission_signal, dyads};
use crate::linkage::{angle_of, Mechanism, PointId, Unassembled};
use crate::model::{crank_loop, Model, Unit};
use crate::motion::Motion;
use extrema::{periodic_range, Extremum, Range};
use figure_eight::PathShape;
use mobility::Mobility;
use std::f64::consts::{PI, TAU};

/// A transmission angle within this of 0 or pi (radians) is a toggle: the dyad's two links are
/// collinear, its velocity is undefined there, and the mechanism could switch branch.
pub const TOGGLE_TOLERANCE: f64 = 1e-6;

/// Which traced paths have their shape analysed (self-crossings, lobes): every one for a
/// report, only what a constraint reads during a search (a path that swings back along
/// itself costs more than the rest of a four-bar's analysis).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Shapes {
    /// Every traced path.
    All,
    /// The first traced path (the one a figure-eight constraint reads).
    First,
    /// None.
    None,
}

/// Everything the analysis reads off one design.
#[derive(Debug, Clone)]
pub struct Analysis {
    /// The figure table.
    pub figures: Figures,
    /// Each traced point with its path's shape, where analysed.
    pub traces: Vec<TracedPath>,
    /// The counts behind the mobility figure.
    pub mobility: Mobility,
    /// The simulated unfolding of a passive hand wing.
    pub unfolding: Option<std::sync::Arc<crate::dynamics::unfolding::UnfoldingRun>>,
    /// The traced path against the problem's `[target_path]`, when it has one.
    pub target: Option<path_match::PathMatch>,
}

/// A traced point's path over the cycle and its shape.
#[derive(Debug, Clone, PartialEq)]
pub struct TracedPath {
    /// The point.
    pub point: PointId,
    /// Its name.
    pub name: String,
    /// The path's shape (`None` where not analysed).
    pub shape: Option<PathShape>,
}

/// Why a design cannot be analysed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum AnalysisError {
    /// It cannot be placed somewhere on the cycle.
    #[error("{0}")]
    NotAssembled(#[from] Unassembled),
    /// Its cycle could not be sampled (no steady state of an integrated drive).
    #[error(transparent)]
    Motion(#[from] crate::motion::MotionError),
    /// Its passive hand wing could not be simulated.
    #[error("the passive hand wing: {0}")]
    Unfolding(String),
    /// Every sample closed, yet a crank loop is a four-bar whose crank cannot turn fully: it
    /// fails between two samples.
    #[error(
        "the crank {pin} cannot turn fully: the loop closed at {dyad} forms a {class} four-bar"
    )]
    CrankCannotTurn {
        /// The crank pin.
        pin: String,
        /// The loop's dyad point.
        dyad: String,
        /// The loop's class.
        class: GrashofClass,
    },
    /// A crank loop is a change-point four-bar.
    #[error(
        "the crank {pin} passes a toggle at crank angle {crank_angle_deg:.2} deg: the loop \
         closed at {dyad} forms a change-point four-bar, whose dyad can switch branch there"
    )]
    ChangePoint {
        /// The crank pin.
        pin: String,
        /// The loop's dyad point.
        dyad: String,
        /// Where the toggle is, deg.
        crank_angle_deg: f64,
    },
    /// A wing line turns fully: it has no flap limits.
    #[error("{wing} turns fully over the cycle: it has no flap limits")]
    NoFlapLimits {
        /// The wing.
        wing: String,
    },
    /// A wing line swings about a direction on the -x side.
    #[error(
        "{wing} swings about {middle_deg:.1} deg, toward -x: flap angles are measured for a \
         wing pointing toward +x (a right wing); mirror the design{hint}"
    )]
    WingPointsInboard {
        /// The wing.
        wing: String,
        /// The middle of its swing, deg.
        middle_deg: f64,
        /// How to mirror it (" (...)", or empty).
        hint: String,
    },
    /// A wing's line has no length at some sample, so it has no direction to flap.
    #[error(
        "{wing} has zero length ({from} and {to} coincide), so it has no flap angle: place {to} \
         away from {from}"
    )]
    WingLineVanishes {
        /// The wing.
        wing: String,
        /// The line's first point.
        from: String,
        /// Its second point.
        to: String,
    },
    /// An extent or area falls to zero or below, so it has no ratio.
    #[error("the {what} falls to {least} at its least: it has no ratio of largest to least")]
    NoRatio {
        /// The output.
        what: String,
        /// Its least value, with its unit.
        least: String,
    },
}

/// Sample `model` over `steps` crank angles (positions only, at 1 Hz) and analyse it, every
/// traced path's shape included: the figures of a design without loads, in one call.
///
/// ```
/// use flapsynth::{analyze_cycle, Kind};
/// use flapsynth::linkage::fourbar::Circuit;
/// use flapsynth::problem::kinds::FourBarSpec;
///
/// // Seed 003's single crank: 13, 64, 31, 58 mm, the base vertical, crossed circuit.
/// let model = FourBarSpec::new(13.0, 64.0, 31.0, 58.0, 90.0, Circuit::Crossed).build()?;
/// let (_, analysis) = analyze_cycle(&model, 360)?;
/// let range = analysis.figures.shown("flap_range").unwrap();
/// assert!((range - 55.14).abs() < 0.01, "{range}");
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn analyze_cycle(model: &Model, steps: usize) -> Result<(Motion, Analysis), AnalysisError> {
    let motion = Motion::sample(model, steps, 1.0, false)?;
    let analysis = analyze(model, &motion, Shapes::All)?;
    Ok((motion, analysis))
}

/// Match the traced path `target` applies to against it ([`path_match`]), its figures added to
/// `analysis`; with `check`, the match's independent check too. `None` where the model traces
/// no such point.
pub fn match_target(
    model: &Model,
    motion: &Motion,
    analysis: &mut Analysis,
    target: &path_match::TargetPath,
    check: bool,
) -> Option<()> {
    let mechanism = &model.mechanism;
    let point = path_match::traced_point(mechanism, &model.outputs.traces, target)?;
    let m = path_match::match_path(
        mechanism,
        point,
        motion.angles(),
        &motion.path(point),
        target,
        check,
    );
    analysis.figures.extend(m.figures());
    analysis.target = Some(m);
    Some(())
}

/// A figure of `value`, missing (without a hint) when the value is not finite.
pub(crate) fn finite_figure(
    key: &'static str,
    label: &'static str,
    unit: Unit,
    value: f64,
) -> Figure {
    let figure = Figure::number(key, label, unit, value);
    if value.is_finite() {
        figure
    } else {
        figure.missing(None)
    }
}

/// The figures of an integrated (spring-wing) cycle and of how its steady state was found.
fn integrated_figures(cycle: &crate::dynamics::spring_wing::SpringCycle, figures: &mut Figures) {
    let f = &cycle.figures;
    let steady = &cycle.steady;
    let number = finite_figure;
    figures.extend([
        number(
            "stroke_amplitude",
            "stroke amplitude, peak to peak in the steady state",
            Unit::Angle,
            f.stroke_amplitude,
        ),
        number(
            "stroke_phase_lag",
            "phase by which the stroke lags the torque",
            Unit::Angle,
            f.stroke_phase_lag,
        ),
        number(
            "kinematic_phase",
            "lead of the pitch over the stroke (kinematic phase difference)",
            Unit::Angle,
            f.kinematic_phase.unwrap_or(f64::NAN),
        ),
        number("mean_lift", "cycle-mean lift", Unit::Force, f.mean_lift),
        number(
            "mean_drag_moment",
            "cycle mean of the drag moment's magnitude",
            Unit::Torque,
            f.mean_drag_moment,
        ),
        number(
            "mean_input_power",
            "cycle-mean power into the shaft",
            Unit::Power,
            f.mean_input_power,
        ),
        number(
            "mean_pitch_power",
            "cycle-mean power the pitch drive puts into the fluid",
            Unit::Power,
            f.mean_pitch_power,
        ),
        number(
            "mean_dissipated_power",
            "cycle-mean power dissipated by drag and damper",
            Unit::Power,
            f.mean_dissipated_power,
        ),
        number(
            "lift_per_power",
            "mean lift over the power both drives put in (N/W)",
            Unit::Ratio,
            f.lift_per_power,
        ),
        number(
            "ideal_lift_power",
            "ideal power for the mean lift (actuator disc over the swept sector)",
            Unit::Power,
            f.ideal_lift_power,
        ),
        number(
            "figure_of_merit",
            "figure of merit (ideal power for the lift / power both drives put in)",
            Unit::Ratio,
            f.figure_of_merit,
        ),
        number(
            "reynolds_number",
            "Reynolds number (mean tip speed x chord / kinematic viscosity)",
            Unit::Ratio,
            f.reynolds_number,
        ),
        number(
            "weis_fogh_number",
            "Weis-Fogh number (peak drag moment / peak inertial torque)",
            Unit::Ratio,
            f.weis_fogh_number,
        ),
        number(
            "steady_state_iterations",
            "Newton shooting iterations to the steady state",
            Unit::Count,
            steady.iterations as f64,
        ),
        number(
            "steady_state_residual",
            "change of the scaled state over one period at the steady state",
            Unit::Ratio,
            steady.residual,
        ),
        number(
            "floquet_multiplier",
            "largest Floquet multiplier of the steady cycle (below 1: it attracts)",
            Unit::Ratio,
            steady.floquet_multiplier,
        ),
    ]);
}

/// Analyse `model` over its sampled `motion`, the shapes of `shapes` traced paths included.
pub fn analyze(model: &Model, motion: &Motion, shapes: Shapes) -> Result<Analysis, AnalysisError> {
    let mechanism = &model.mechanism;
    crank_loops_turn_fully(mechanism)?;
    let mut figures = Figures::default();
    let reading = outputs::Reading::new(model, motion);
    let strokes = reading.wings(&mut figures)?;
    reading.joint_angles(&mut figures, strokes);
    reading.extents(&mut figures)?;
    reading.areas(&mut figures)?;
    reading.coordinates(&mut figures)?;
    reading.phases(&mut figures)?;
    reading.gaps(&mut figures);
    reading.mirror(&mut figures);
    loops(&reading, mechanism, motion, &mut figures);
    let mobility = mobility::mobility(mechanism);
    figures.push(Figure::number(
        "mobility",
        "mobility (degrees of freedom)",
        Unit::Count,
        mobility.degrees_of_freedom() as f64,
    ));
    for c in &model.constants {
        figures.push(
            Figure::number(c.key.clone(), c.label.clone(), c.unit, c.value).from(Origin::Design),
        );
    }
    if let Some(cycle) = motion.integrated_cycle() {
        integrated_figures(cycle, &mut figures);
    }
    let unfolding = match &model.outputs.passive_hand {
        Some(hand) => Some(std::sync::Arc::new(unfolding::unfolding_figures(
            model,
            hand,
            &mut figures,
        )?)),
        None => None,
    };
    let analysed = match shapes {
        Shapes::All => usize::MAX,
        Shapes::First => 1,
        Shapes::None => 0,
    };
    let traces = model
        .outputs
        .traces
        .iter()
        .enumerate()
        .map(|(k, &point)| TracedPath {
            point,
            name: mechanism.name(point).to_string(),
            shape: (k < analysed).then(|| figure_eight::analyze_path(&motion.path(point))),
        })
        .collect();
    Ok(Analysis {
        figures,
        traces,
        mobility,
        unfolding,
        target: None,
    })
}

/// Every loop's transmission-angle range and closest approach to a toggle, every crank loop's
/// Grashof class, and the extremes over all loops.
fn loops(
    reading: &outputs::Reading,
    mechanism: &Mechanism,
    motion: &Motion,
    figures: &mut Figures,
) {
    let loops = dyads(mechanism);
    let angles = motion.angles();
    let mut extremes: Option<Range> = None;
    let mut grashof = None;
    for &p in &loops {
        // A crank loop (whose crank turns fully: checked before) driven over a whole turn in
        // closed form; any other loop, or a crank rocked or integrated over part of a turn,
        // located on the samples and refined.
        let closed = (!motion.angles_are_phases())
            .then(|| CrankLoop::of(mechanism, p))
            .flatten()
            .and_then(|l| l.transmission_extremes());
        let range = match closed {
            Some([least, largest]) => Range {
                min: Extremum {
                    angle: least.0,
                    value: least.1,
                },
                max: Extremum {
                    angle: largest.0,
                    value: largest.1,
                },
            },
            None => {
                let keys: Vec<f64> = motion
                    .samples()
                    .map(|x| dyad_transmission_key(mechanism, p, x))
                    .collect();
                periodic_range(angles, &keys, |a| {
                    reading
                        .at(a, |pose| dyad_transmission_signal(mechanism, p, pose))
                        .flatten()
                })
            }
        };
        let name = mechanism.name(p).to_string();
        let group = Group::Loop(name.clone());
        let of_loop = |f: Figure| f.in_group(group.clone());
        figures.push(of_loop(
            Figure::number(
                "transmission_angle_min",
                format!("transmission angle at {name}, least"),
                Unit::Angle,
                range.min.value,
            )
            .at(range.min.angle),
        ));
        figures.push(of_loop(
            Figure::number(
                "transmission_angle_max",
                format!("transmission angle at {name}, largest"),
                Unit::Angle,
                range.max.value,
            )
            .at(range.max.angle),
        ));
        let (clearance, at) = toggle_clearance(&range);
        figures.push(of_loop(
            Figure::number(
                "toggle_clearance",
                format!("toggle clearance at {name}"),
                Unit::Angle,
                clearance,
            )
            .at(at),
        ));
        if let Some((lengths, _)) = crank_loop(mechanism, p) {
            let class = GrashofTerms::new(lengths[0], lengths[1], lengths[2], lengths[3]).class();
            grashof.get_or_insert(class);
            figures.push(of_loop(Figure::text(
                "grashof",
                format!("Grashof class of the loop closed at {name}"),
                class.name(),
            )));
        }
        extremes = Some(match extremes {
            None => range,
            Some(mut e) => {
                if range.min.value < e.min.value {
                    e.min = range.min;
                }
                if range.max.value > e.max.value {
                    e.max = range.max;
                }
                e
            }
        });
    }
    if let Some(e) = extremes {
        figures.push(
            Figure::number(
                "transmission_angle_min",
                "transmission angle, least over every loop",
                Unit::Angle,
                e.min.value,
            )
            .at(e.min.angle),
        );
        figures.push(
            Figure::number(
                "transmission_angle_max",
                "transmission angle, largest over every loop",
                Unit::Angle,
                e.max.value,
            )
            .at(e.max.angle),
        );
    }
    if let Some(class) = grashof {
        figures.push(Figure::text(
            "grashof",
            "Grashof class (of the first crank loop)",
            class.name(),
        ));
    }
}

/// A loop's closest approach to a toggle over the turn: how far its transmission angle stays
/// from 0 or pi (radians), and the crank angle where it comes closest.
pub fn toggle_clearance(range: &Range) -> (f64, f64) {
    let (low, high) = (&range.min, &range.max);
    if low.value <= PI - high.value {
        (low.value, low.angle)
    } else {
        (PI - high.value, high.angle)
    }
}

/// Every dyad closed between a crank pin and a ground point makes a four-bar loop with the
/// crank: samples that all close can still miss a gap between them when that four-bar's crank
/// cannot turn fully, or passes a change point. The first such loop, as an error.
fn crank_loops_turn_fully(mechanism: &Mechanism) -> Result<(), AnalysisError> {
    use crate::linkage::Placement::{Crank, Fixed};
    for p in dyads(mechanism) {
        let Some(([radius, pin_link, ground_link, ground_length], pin)) = crank_loop(mechanism, p)
        else {
            continue;
        };
        let terms = GrashofTerms::new(radius, pin_link, ground_link, ground_length);
        let class = terms.class();
        let (pin_name, dyad) = (
            mechanism.name(pin).to_string(),
            mechanism.name(p).to_string(),
        );
        if class == GrashofClass::ChangePoint {
            let (
                Crank {
                    pivot,
                    ratio,
                    phase,
                    ..
                },
                crate::linkage::Placement::Dyad { first, second, .. },
            ) = (mechanism.placement(pin), mechanism.placement(p))
            else {
                continue;
            };
            let ground = if first == &pin { *second } else { *first };
            let (Fixed(pivot_at), Fixed(ground_at)) =
                (mechanism.placement(*pivot), mechanism.placement(ground))
            else {
                continue;
            };
            // The dyad's links fall in line when the pin is farthest from the ground point or
            // nearest to it, whichever distance equals their sum or difference.
            let far = ground_length + radius;
            let near = (ground_length - radius).abs();
            let collinear = [pin_link + ground_link, (pin_link - ground_link).abs()];
            let gap = |d: f64| {
                collinear
                    .iter()
                    .map(|c| (c - d).abs())
                    .fold(f64::MAX, f64::min)
            };
            let away = angle_of(&(pivot_at - ground_at));
            let direction = if gap(far) <= gap(near) {
                away
            } else {
                away + PI
            };
            let crank_angle = ((direction - phase) / ratio).rem_euclid(TAU / ratio.abs());
            return Err(AnalysisError::ChangePoint {
                pin: pin_name,
                dyad,
                crank_angle_deg: crank_angle.to_degrees(),
            });
        }
        if !class.input_turns_fully() {
            return Err(AnalysisError::CrankCannotTurn {
                pin: pin_name,
                dyad,
                class,
            });
        }
    }
    Ok(())
}
