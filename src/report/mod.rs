//! Reports of a study: `report.md`, `design.json` and SVG plots, written to a temporary
//! folder and renamed into place.
//!
//! One layout for every kind: everything is read off the designs' figure tables, outputs and
//! sampled cycles and rendered in memory first: the pose drawing ([`drawing`]), the angle,
//! size and transmission plots over the cycle ([`cycle_plots`]), the traced paths
//! ([`paths`]), the loads plots and the convergence ([`plot`]), the animation
//! ([`animation`]), the design review ([`markdown`]), the same as one page ([`html`]) and
//! `design.json` ([`json`]); the
//! command line's summary is [`summary`]. [`folder`] writes them to disk, marked as
//! flapsynth's, so that a kill at any moment loses no report and nothing flapsynth did not
//! write is ever replaced.

pub mod animation;
pub mod beside;
pub mod comparison;
pub mod curves;
pub mod cycle_plots;
pub mod drawing;
pub mod dynamics_plots;
pub mod flight_plots;
pub mod flight_section;
pub mod folder;
pub mod heatmap;
pub mod html;
pub mod json;
pub mod map_section;
pub mod markdown;
pub mod pareto;
pub mod paths;
pub mod plot;
pub mod sources;
pub mod summary;
pub mod synthesis;
pub mod target_path;
pub mod tolerance;
pub mod unfolding_plots;
pub mod unfolding_section;

pub use cycle_plots::Shown;
pub use json::design_json;

use crate::constraints::Constraint;
use crate::evaluate::Evaluation;
use crate::optimize::Study;
use curves::Curves;
use std::path::{Path, PathBuf};

/// Why a report could not be written.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ReportError {
    /// A file or folder could not be written.
    #[error("cannot write {path}: {source}")]
    Io {
        /// Where.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// The problem's name cannot name a report folder.
    #[error("the name {name:?} {why}")]
    Name {
        /// The name.
        name: String,
        /// Why not.
        why: String,
    },
    /// Something flapsynth did not write stands where the report would go.
    #[error(
        "{path} {why}; flapsynth replaces only its own reports: move it, or choose another \
         --out or problem name"
    )]
    Occupied {
        /// The report's place.
        path: PathBuf,
        /// What stands there.
        why: String,
    },
    /// The folder to write reports in (or one above it) is a file.
    #[error("--out: {path} is a file, not a folder to write reports in")]
    NotAFolder {
        /// The file.
        path: PathBuf,
    },
    /// The folder to write reports in (or the nearest one above it) cannot be written.
    #[error("--out: cannot write in {path}: {reason}")]
    Unwritable {
        /// The folder.
        path: PathBuf,
        /// Why, in words.
        reason: String,
    },
    /// A plot could not be drawn.
    #[error("cannot draw {name}: {message}")]
    Plot {
        /// The file.
        name: String,
        /// What the plotting library said.
        message: String,
    },
}

fn io(path: &Path) -> impl FnOnce(std::io::Error) -> ReportError + '_ {
    move |source| ReportError::Io {
        path: path.to_path_buf(),
        source,
    }
}

/// Transmission-angle window of the problem (deg): its first `transmission_angle`
/// constraint, else 40 to 140.
pub fn transmission_window(study: &Study) -> (f64, f64) {
    study
        .problem
        .constraints
        .iter()
        .find_map(|c| match *c {
            Constraint::TransmissionAngle { min_deg, max_deg } => Some((min_deg, max_deg)),
            _ => None,
        })
        .unwrap_or((40.0, 140.0))
}

/// A rendered file: (file name, contents).
pub type File = (&'static str, String);

/// Which design the report shows in front.
fn design_name(study: &Study) -> &'static str {
    if study.search.is_some() {
        "optimum"
    } else {
        "nominal design"
    }
}

/// Every file of the report, rendered: (file name, contents).
pub fn render(study: &Study) -> Result<Vec<File>, ReportError> {
    let name = &study.problem.name;
    let nominal = &study.nominal;
    let best = study.search.as_ref().map(|s| &s.best);
    let nominal_curves = Curves::of(nominal);
    let best_curves = best.map(Curves::of);
    let mut shown = vec![Shown {
        label: "nominal",
        eval: nominal,
        curves: &nominal_curves,
        highlight: best.is_none(),
    }];
    if let (Some(b), Some(c)) = (best, &best_curves) {
        shown.push(Shown {
            label: "optimum",
            eval: b,
            curves: c,
            highlight: true,
        });
    }
    let front = shown.last().expect("the nominal design is shown");
    let design = design_name(study);
    let mut files = Vec::new();
    files.push((
        "mechanism.svg",
        drawing::mechanism(
            "mechanism.svg",
            front.eval,
            front.curves,
            &format!("{name}: {design}"),
            false,
        )?,
    ));
    if best.is_some() {
        files.push((
            "mechanism_nominal.svg",
            drawing::mechanism(
                "mechanism_nominal.svg",
                nominal,
                &nominal_curves,
                &format!("{name}: nominal design"),
                true,
            )?,
        ));
    }
    if !front.curves.angles.is_empty() {
        let what = if front.eval.model.outputs.joint_angles.is_empty() {
            "flap angle"
        } else {
            "flap and joint angles"
        };
        files.push((
            "flap_angle.svg",
            cycle_plots::angles(
                "flap_angle.svg",
                &format!("{name}: {what} over one cycle"),
                &shown,
            )?,
        ));
    }
    if !front.curves.sizes.is_empty() {
        files.push((
            "shape.svg",
            cycle_plots::sizes(
                "shape.svg",
                &format!("{name}: span, areas and coordinates over one cycle ({design})"),
                front.eval,
                front.curves,
            )?,
        ));
    }
    if !front.curves.loops.is_empty() {
        files.push((
            "transmission_angle.svg",
            cycle_plots::transmission(
                "transmission_angle.svg",
                &format!("{name}: transmission angle of every loop over one cycle"),
                &shown,
                transmission_window(study),
            )?,
        ));
    }
    if let Some(svg) = paths::tip_path(
        "tip_path.svg",
        &format!("{name}: traced paths ({design})"),
        front.eval,
    )? {
        files.push(("tip_path.svg", svg));
    }
    files.push(animation_file(study, front.eval));
    if let Some(file) = convergence(study)? {
        files.push(file);
    }
    if let Some(front) = study.search.as_ref().and_then(|s| s.pareto.as_ref()) {
        files.push(("pareto.svg", pareto::svg(study, front)?));
    }
    if let Some(loads) = front.eval.loads.as_ref() {
        files.push((
            "lift_thrust.svg",
            plot::lift_thrust(
                "lift_thrust.svg",
                &format!("{name}: lift and thrust over one cycle ({design})"),
                &loads.model.label(),
                loads,
            )?,
        ));
        if loads.crank.is_some() {
            files.push((
                "crank_torque.svg",
                plot::crank_torque(
                    "crank_torque.svg",
                    &format!("{name}: crank torque over one turn ({design})"),
                    loads,
                    best.and(nominal.loads.as_ref()),
                )?,
            ));
        }
    }
    if let Some(cycle) = front.eval.motion.integrated_cycle() {
        files.push((
            "stroke_cycle.svg",
            dynamics_plots::cycle(
                "stroke_cycle.svg",
                &format!("{name}: stroke, pitch, torque and lift over one cycle ({design})"),
                cycle,
            )?,
        ));
        files.push((
            "phase_portrait.svg",
            dynamics_plots::phase_portrait(
                "phase_portrait.svg",
                &format!("{name}: phase portrait of the steady stroke ({design})"),
                cycle,
            )?,
        ));
    }
    if let Some(map) = &study.map {
        files.extend(map_files(study, front.eval, map)?);
    }
    files.extend(synthesis::files(study)?);
    files.extend(target_path::files(study)?);
    files.extend(unfolding_section::files(study)?);
    files.extend(flight_section::files(study)?);
    let json =
        serde_json::to_string_pretty(&design_json(study)).map_err(|e| ReportError::Plot {
            name: "design.json".into(),
            message: e.to_string(),
        })?;
    files.push(("design.json", json + "\n"));
    let plots = markdown::plot_list(study, front);
    files.push(("report.md", markdown::render(study, &plots)));
    files.push(html::file(&files, "report.md"));
    Ok(files)
}

/// A map key as an axis label: "frequency_hz" -> "frequency (Hz)".
pub fn axis_label(key: &str) -> String {
    markdown::KEY_UNITS
        .iter()
        .find_map(|(suffix, unit)| {
            key.strip_suffix(suffix)
                .map(|stem| format!("{} ({unit})", stem.replace('_', " ")))
        })
        .unwrap_or_else(|| key.replace('_', " "))
}

/// The heat maps of a `[map]`: stroke amplitude (with the refined resonance of each line),
/// mean lift (diverging about zero) and mean input power, the natural frequency marked where
/// the frequency is an axis and the natural frequency is the same over the map.
fn map_files(
    study: &Study,
    shown: &Evaluation,
    map: &crate::evaluate::map::Map,
) -> Result<Vec<File>, ReportError> {
    use crate::evaluate::map::FREQUENCY_KEY;
    let name = &study.problem.name;
    let (x_label, y_label) = (axis_label(&map.x_key), axis_label(&map.y_key));
    let frequency_is_x = map.x_key == FREQUENCY_KEY;
    let frequency_axis = frequency_is_x || map.y_key == FREQUENCY_KEY;
    let natural_fixed = !["inertia_kg_m2", "stiffness_nm_per_rad"]
        .iter()
        .any(|k| map.x_key == *k || map.y_key == *k);
    let natural = shown
        .figures()
        .get("natural_frequency")
        .and_then(|f| f.si())
        .filter(|_| frequency_axis && natural_fixed);
    let natural_label = natural.map(|f| format!("natural frequency {f:.3} Hz"));
    let lines: Vec<(f64, &str, bool)> = natural
        .iter()
        .zip(natural_label.iter())
        .map(|(&f, label)| (f, label.as_str(), frequency_is_x))
        .collect();
    let ridge: Vec<(f64, f64)> = map
        .resonance
        .iter()
        .map(|r| {
            if frequency_is_x {
                (r.frequency_hz, r.at)
            } else {
                (r.at, r.frequency_hz)
            }
        })
        .collect();
    let values =
        |v: &[Option<f64>]| -> Vec<f64> { v.iter().map(|v| v.unwrap_or(f64::NAN)).collect() };
    // (file, what it shows, colour-bar label, values, diverging, with the resonance ridge)
    type MapPlot<'a> = (&'static str, &'a str, &'a str, Vec<f64>, bool, bool);
    let plots: [MapPlot; 3] = [
        (
            "map_stroke_amplitude.svg",
            "steady stroke amplitude",
            "stroke amplitude, peak to peak (deg)",
            values(&map.stroke_amplitude_deg),
            false,
            true,
        ),
        (
            "map_mean_lift.svg",
            "cycle-mean lift",
            "mean lift (N)",
            values(&map.mean_lift_N),
            true,
            false,
        ),
        (
            "map_mean_input_power.svg",
            "cycle-mean input power",
            "mean input power (W)",
            values(&map.mean_input_power_W),
            false,
            false,
        ),
    ];
    let mut files = Vec::new();
    for (file, what, value_label, data, diverging, with_ridge) in plots {
        let title = format!("{name}: {what}");
        let svg = heatmap::heatmap(
            file,
            &heatmap::HeatMap {
                title: &title,
                x_label: &x_label,
                y_label: &y_label,
                x: &map.x,
                y: &map.y,
                values: &data,
                value_label,
                diverging,
                lines: &lines,
                ridge: (with_ridge && !ridge.is_empty())
                    .then_some((ridge.as_slice(), "largest amplitude (refined)")),
            },
        )?;
        files.push((file, svg));
    }
    Ok(files)
}

/// The samples of a cycle of `steps` that the animation shows: every one, or every k-th so
/// that there are at most [`animation::FRAMES`].
pub fn animation_samples(steps: usize) -> Vec<usize> {
    let stride = steps.div_ceil(animation::FRAMES).max(1);
    (0..steps).step_by(stride).collect()
}

/// `animation.svg` of the design in front over its cycle, at its own frequency: at most
/// [`animation::FRAMES`] of its samples, the traced points' paths faint in their colours.
fn animation_file(study: &Study, e: &Evaluation) -> File {
    let motion = &e.motion;
    let picked = animation_samples(motion.steps());
    let frames: Vec<Option<Vec<crate::linkage::Vec2>>> = picked
        .iter()
        .map(|&k| Some(motion.positions(k).to_vec()))
        .collect();
    let times: Vec<f64> = picked
        .iter()
        .map(|&k| motion.angle(k) / std::f64::consts::TAU)
        .collect();
    let hex = |c: plotters::style::RGBColor| format!("#{:02X}{:02X}{:02X}", c.0, c.1, c.2);
    let roles = plot::Roles::of(&e.model, false);
    let links: Vec<(usize, String)> = roles
        .colours
        .iter()
        .enumerate()
        .map(|(i, &c)| (i, hex(c)))
        .collect();
    let traces: Vec<animation::Trace> = drawing::path_colours(e)
        .into_iter()
        .map(|(point, colour)| {
            let mut run = motion.path(point);
            if let Some(&first) = run.first() {
                run.push(first);
            }
            animation::Trace {
                point,
                runs: vec![run],
                colour: hex(colour),
            }
        })
        .collect();
    let key: Vec<(String, String)> = roles
        .key
        .iter()
        .map(|(r, c)| (r.clone(), hex(*c)))
        .collect();
    let title = format!("{}: {}, one cycle", study.problem.name, design_name(study));
    let svg = animation::svg(&animation::Animation {
        title: &title,
        mechanism: &e.model.mechanism,
        frames: &frames,
        times: &times,
        links: &links,
        traces: &traces,
        key: &key,
        period_s: motion.period(),
    });
    ("animation.svg", svg)
}

/// The convergence plot of a search (`None` without one).
fn convergence(study: &Study) -> Result<Option<File>, ReportError> {
    let (Some(s), Some(spec)) = (&study.search, &study.problem.optimize) else {
        return Ok(None);
    };
    let sense = if spec.objective.maximizes() {
        -1.0
    } else {
        1.0
    };
    let mut runs: Vec<curves::Run> = Vec::new();
    let mut current: Option<usize> = None;
    for h in &s.history {
        let value = sense * h.best_merit;
        if current != Some(h.run) {
            runs.push(Vec::new());
            current = Some(h.run);
        }
        if let Some(run) = runs.last_mut() {
            if value.is_finite() {
                run.push((h.evaluations as f64, value));
            }
        }
    }
    runs.retain(|r| !r.is_empty());
    let runs: Vec<curves::Run> = runs.iter().map(|r| curves::steps_only(r)).collect();
    let title = format!("{}: convergence ({})", study.problem.name, s.optimizer);
    let objective_label = match study.problem.objective_unit(spec.objective) {
        "" => "best objective".to_string(),
        unit => format!("best objective ({unit})"),
    };
    let svg = plot::convergence(
        "convergence.svg",
        &plot::Convergence {
            title: &title,
            objective_label: &objective_label,
            feasible_progress: &s.feasible_progress,
            runs,
            evaluations: s.evaluations,
            // A Pareto search reports the front's knee, no optimum of its first objective:
            // no optimum is marked.
            optimum: if s.pareto.is_some() {
                f64::NAN
            } else {
                s.objective
            },
        },
    )?;
    Ok(Some(("convergence.svg", svg)))
}

/// Write the report of `study` to `out_root/<problem name>/`, replacing an earlier flapsynth
/// report there whole ([`folder::write_folder`]); returns that folder.
pub fn write_report(study: &Study, out_root: &Path) -> Result<PathBuf, ReportError> {
    let name = &study.problem.name;
    if let Some(why) = folder::name_problem(name) {
        return Err(ReportError::Name {
            name: name.clone(),
            why,
        });
    }
    let files = render(study)?;
    folder::write_folder(out_root, name, &files)
}

#[cfg(test)]
mod tests;

#[cfg(test)]
mod fold_tests;

#[cfg(test)]
mod bat_tests;
