//! Reports of a study: `report.md`, `design.json` and SVG plots, written to a temporary
//! folder and renamed into place.
//!
//! Everything is rendered in memory first, in the layout of the study's mechanism ([`render`]
//! dispatches on the nominal design's [`Detail`]): for a four-bar, [`curves`] samples the
//! designs, [`svg`] draws and [`markdown`] writes the review; for a folding wing,
//! [`fold_curves`], [`fold_svg`] and [`fold_markdown`]; for a bat wing, [`bat_curves`],
//! [`bat_svg`] and [`bat_markdown`]. Every layout shares [`plot`]'s
//! drawing primitives, [`review`]'s sections, the animated cycle of [`animation`], the
//! convergence plot and [`json`]'s `design.json`. The files then go into a hidden sibling
//! folder `out_root/.<name>.partial-<pid>-<n>` that is renamed to `out_root/<name>` only once
//! complete. An earlier report there is moved aside first and deleted after, so a reader sees
//! either the old report whole or the new one whole, and a failed run leaves no partial folder.

pub mod animation;
pub mod bat_curves;
pub mod bat_markdown;
pub mod bat_svg;
pub mod comparison;
pub mod curves;
pub mod fold_curves;
pub mod fold_markdown;
pub mod fold_svg;
pub mod json;
pub mod linkage_curves;
pub mod linkage_markdown;
pub mod linkage_svg;
pub mod markdown;
pub mod plot;
pub mod review;
pub mod svg;
pub mod synthesis;

pub use json::design_json;

use crate::constraints::Constraint;
use crate::evaluate::{
    BatWingEvaluation, Detail, Evaluation, FoldWingEvaluation, FourBarEvaluation, LinkageEvaluation,
};
use crate::linkage::{Mechanism, PointId};
use crate::optimize::Study;
use std::fs;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};

/// Why a report could not be written.
#[derive(Debug, thiserror::Error)]
pub enum ReportError {
    #[error("cannot write {path}: {source}")]
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("cannot draw {name}: {message}")]
    Plot { name: String, message: String },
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

/// Every file of the report, rendered: (file name, contents).
pub fn render(study: &Study) -> Result<Vec<File>, ReportError> {
    let mut files = match &study.nominal.detail {
        Detail::FourBar(nominal) => {
            four_bar_files(study, nominal, best_part(study, Evaluation::four_bar)?)?
        }
        Detail::FoldWing(nominal) => {
            fold_wing_files(study, nominal, best_part(study, Evaluation::fold_wing)?)?
        }
        Detail::BatWing(nominal) => {
            bat_wing_files(study, nominal, best_part(study, Evaluation::bat_wing)?)?
        }
        Detail::Linkage(nominal) => {
            linkage_files(study, nominal, best_part(study, Evaluation::linkage)?)?
        }
    };
    if let Some(file) = convergence(study)? {
        files.push(file);
    }
    let shown = study.search.as_ref().map_or(&study.nominal, |s| &s.best);
    if let Some(loads) = shown.loads.as_ref() {
        files.push((
            "lift_thrust.svg",
            plot::lift_thrust(
                "lift_thrust.svg",
                &format!(
                    "{}: lift and thrust over one cycle ({})",
                    study.problem.name,
                    design_name(study)
                ),
                loads,
            )?,
        ));
    }
    if let Some(loads) = shown.loads.as_ref().filter(|l| l.crank.is_some()) {
        let nominal = study.search.as_ref().and(study.nominal.loads.as_ref());
        files.push((
            "crank_torque.svg",
            plot::crank_torque(
                "crank_torque.svg",
                &format!(
                    "{}: crank torque over one turn ({})",
                    study.problem.name,
                    design_name(study)
                ),
                loads,
                nominal,
            )?,
        ));
    }
    let json =
        serde_json::to_string_pretty(&design_json(study)).map_err(|e| ReportError::Plot {
            name: "design.json".into(),
            message: e.to_string(),
        })?;
    files.push(("design.json", json + "\n"));
    let report = match &study.nominal.detail {
        Detail::FourBar(nominal) => {
            markdown::render(study, nominal, best_part(study, Evaluation::four_bar)?)
        }
        Detail::FoldWing(nominal) => {
            fold_markdown::render(study, nominal, best_part(study, Evaluation::fold_wing)?)
        }
        Detail::BatWing(nominal) => {
            bat_markdown::render(study, nominal, best_part(study, Evaluation::bat_wing)?)
        }
        Detail::Linkage(nominal) => {
            linkage_markdown::render(study, nominal, best_part(study, Evaluation::linkage)?)
        }
    };
    files.push(("report.md", report));
    Ok(files)
}

/// The mechanism-specific part of the search's optimum (`None` without a search); an error
/// if the optimum is not the same kind of mechanism as the nominal design.
fn best_part<'a, T>(
    study: &'a Study,
    part: fn(&'a Evaluation) -> Option<&'a T>,
) -> Result<Option<&'a T>, ReportError> {
    match &study.search {
        None => Ok(None),
        Some(s) => part(&s.best).map(Some).ok_or_else(|| ReportError::Plot {
            name: "report".into(),
            message: format!(
                "the optimum is a {} design, the nominal a {} one",
                s.best.spec.kind(),
                study.nominal.spec.kind()
            ),
        }),
    }
}

/// `animation.svg` of `mechanism` over one cycle at the shown design's frequency, the paths
/// of `traced` drawn faintly in their colours.
fn animation_file(
    study: &Study,
    mechanism: &Mechanism,
    traced: &[(PointId, &'static str)],
    design: &str,
) -> File {
    let frames = animation::frames(mechanism, animation::FRAMES);
    let traces: Vec<animation::Trace> = traced
        .iter()
        .map(|&(p, colour)| animation::Trace {
            colour,
            ..animation::trace(mechanism, p, animation::TRACE_STEPS)
        })
        .collect();
    let title = format!("{}: {design}, one cycle", study.problem.name);
    let links = animation::all_links(mechanism);
    let svg = animation::svg(&animation::Animation {
        title: &title,
        mechanism,
        frames: &frames,
        links: &links,
        traces: &traces,
        period_s: fold_curves::period(shown_frequency(study)),
    });
    ("animation.svg", svg)
}

/// The crank frequency of the design a report shows: the optimum's when the search varies the
/// frequency, the problem's otherwise, Hz.
fn shown_frequency(study: &Study) -> f64 {
    study
        .search
        .as_ref()
        .and_then(|s| {
            s.variables
                .iter()
                .find(|v| v.name == crate::problem::FREQUENCY_VARIABLE)
        })
        .map_or(study.problem.analysis.frequency_hz, |v| v.value)
}

/// Colours of the wing-tip paths in the animations, as in the mechanism drawings.
const TIP_COLOUR: &str = "#8C32AA";
const INNER_TIP_COLOUR: &str = "#1496A0";

/// Which design the animation shows.
fn design_name(study: &Study) -> &'static str {
    if study.search.is_some() {
        "optimum"
    } else {
        "nominal design"
    }
}

/// `mechanism.svg` of the design shown (the optimum with a search, else the nominal design)
/// and, with a search, `mechanism_nominal.svg`; `draw` renders one (file, design, curves,
/// title, monochrome).
fn mechanism_files<E, C>(
    name: &str,
    nominal: (&E, &C),
    best: Option<(&E, &C)>,
    draw: impl Fn(&'static str, &E, &C, &str, bool) -> Result<String, ReportError>,
) -> Result<Vec<File>, ReportError> {
    let mut files = Vec::new();
    let mut push = |file: &'static str, (e, c): (&E, &C), title: String, mono: bool| {
        draw(file, e, c, &title, mono).map(|svg| files.push((file, svg)))
    };
    match best {
        Some(b) => {
            push("mechanism.svg", b, format!("{name}: optimum"), false)?;
            push(
                "mechanism_nominal.svg",
                nominal,
                format!("{name}: nominal design"),
                true,
            )?;
        }
        None => push(
            "mechanism.svg",
            nominal,
            format!("{name}: nominal design"),
            false,
        )?,
    }
    Ok(files)
}

/// The four-bar's drawings: mechanism, flap angle, transmission angle, animation.
fn four_bar_files(
    study: &Study,
    nominal: &FourBarEvaluation,
    best: Option<&FourBarEvaluation>,
) -> Result<Vec<File>, ReportError> {
    let name = &study.problem.name;
    let nominal_curves = curves::sample(nominal);
    let best_curves = best.map(|b| (b, curves::sample(b)));
    let mut files = mechanism_files(
        name,
        (nominal, &nominal_curves),
        best_curves.as_ref().map(|(b, c)| (*b, c)),
        svg::mechanism,
    )?;

    // Angles over the cycle: the nominal in grey behind the optimum.
    let mut shown = vec![svg::Shown {
        label: "nominal",
        eval: nominal,
        curves: &nominal_curves,
        highlight: best.is_none(),
    }];
    if let Some((b, c)) = &best_curves {
        shown.push(svg::Shown {
            label: "optimum",
            eval: b,
            curves: c,
            highlight: true,
        });
    }
    files.push((
        "flap_angle.svg",
        svg::flap_angle(
            "flap_angle.svg",
            &format!("{name}: flap angle over one crank turn"),
            &shown,
        )?,
    ));
    files.push((
        "transmission_angle.svg",
        svg::transmission_angle(
            "transmission_angle.svg",
            &format!("{name}: transmission angle over one crank turn"),
            &shown,
            transmission_window(study),
        )?,
    ));
    let shown_design = best.unwrap_or(nominal);
    files.push(animation_file(
        study,
        &shown_design.linkage.mechanism,
        &[(shown_design.linkage.tip, TIP_COLOUR)],
        design_name(study),
    ));
    files.extend(synthesis::files(study)?);
    Ok(files)
}

/// The folding wing's drawings: both wings, flap and fold against time, transmission
/// angles, the wing-tip path with its figure-eight analysis, animation.
fn fold_wing_files(
    study: &Study,
    nominal: &FoldWingEvaluation,
    best: Option<&FoldWingEvaluation>,
) -> Result<Vec<File>, ReportError> {
    let name = &study.problem.name;
    let frequency = study.problem.analysis.frequency_hz;
    let nominal_curves = fold_curves::sample(nominal, frequency);
    let best_curves = best.map(|b| (b, fold_curves::sample(b, frequency)));
    let mut files = mechanism_files(
        name,
        (nominal, &nominal_curves),
        best_curves.as_ref().map(|(b, c)| (*b, c)),
        fold_svg::mechanism,
    )?;
    let mut shown = vec![fold_svg::FoldShown {
        label: "nominal",
        eval: nominal,
        curves: &nominal_curves,
        highlight: best.is_none(),
    }];
    if let Some((b, c)) = &best_curves {
        shown.push(fold_svg::FoldShown {
            label: "optimum",
            eval: b,
            curves: c,
            highlight: true,
        });
    }
    files.push((
        "flap_fold.svg",
        fold_svg::flap_fold(
            "flap_fold.svg",
            &format!("{name}: inner-wing flap and outer-wing fold over one cycle"),
            &shown,
            frequency,
        )?,
    ));
    files.push((
        "transmission_angle.svg",
        fold_svg::transmission_angle(
            "transmission_angle.svg",
            &format!("{name}: transmission angle of every loop over one crank turn"),
            &shown,
            transmission_window(study),
        )?,
    ));
    let (shown_design, shown_curves) = match &best_curves {
        Some((b, c)) => (*b, c),
        None => (nominal, &nominal_curves),
    };
    files.push((
        "tip_path.svg",
        fold_svg::tip_path(
            "tip_path.svg",
            &format!("{name}: wing-tip path ({})", design_name(study)),
            shown_design,
            shown_curves,
            study.problem.analysis.steps,
        )?,
    ));
    let [right, left] = shown_design.linkage.sides;
    files.push(animation_file(
        study,
        &shown_design.linkage.mechanism,
        &[
            (right.e, INNER_TIP_COLOUR),
            (right.h, TIP_COLOUR),
            (left.e, INNER_TIP_COLOUR),
            (left.h, TIP_COLOUR),
        ],
        design_name(study),
    ));
    Ok(files)
}

/// The bat wing's drawings: skeleton with the membrane, span and area, transmission
/// angles, animation.
fn bat_wing_files(
    study: &Study,
    nominal: &BatWingEvaluation,
    best: Option<&BatWingEvaluation>,
) -> Result<Vec<File>, ReportError> {
    let name = &study.problem.name;
    let nominal_curves = bat_curves::sample(nominal);
    let best_curves = best.map(|b| (b, bat_curves::sample(b)));
    let mut files = mechanism_files(
        name,
        (nominal, &nominal_curves),
        best_curves.as_ref().map(|(b, c)| (*b, c)),
        |file, e, c, title, _| bat_svg::mechanism(file, e, c, title),
    )?;
    let (shown, curves) = match &best_curves {
        Some((b, c)) => (*b, c),
        None => (nominal, &nominal_curves),
    };
    let design = design_name(study);
    files.push((
        "span_area.svg",
        bat_svg::span_area(
            "span_area.svg",
            &format!("{name}: span and membrane area over one crank turn ({design})"),
            shown,
            curves,
        )?,
    ));
    files.push((
        "transmission_angle.svg",
        bat_svg::transmission_angle(
            "transmission_angle.svg",
            &format!("{name}: transmission angle of both loops over one crank turn ({design})"),
            shown,
            curves,
            transmission_window(study),
        )?,
    ));
    let l = &shown.linkage;
    files.push(animation_file(
        study,
        &l.mechanism,
        &[
            (l.p2, INNER_TIP_COLOUR),
            (l.tips[0], TIP_COLOUR),
            (l.tips[1], TIP_COLOUR),
            (l.tips[2], TIP_COLOUR),
        ],
        design,
    ));
    Ok(files)
}

/// A linkage's drawings: the mechanism with its traced paths, the flap angle (with a wing
/// line), every loop's transmission angle, animation.
fn linkage_files(
    study: &Study,
    nominal: &LinkageEvaluation,
    best: Option<&LinkageEvaluation>,
) -> Result<Vec<File>, ReportError> {
    let name = &study.problem.name;
    let nominal_curves = linkage_curves::sample(nominal);
    let best_curves = best.map(|b| (b, linkage_curves::sample(b)));
    let mut files = mechanism_files(
        name,
        (nominal, &nominal_curves),
        best_curves.as_ref().map(|(b, c)| (*b, c)),
        linkage_svg::mechanism,
    )?;
    let (shown, curves) = match &best_curves {
        Some((b, c)) => (*b, c),
        None => (nominal, &nominal_curves),
    };
    let design = design_name(study);
    if shown.analysis.wing.is_some() {
        let mut designs = vec![("nominal", nominal, &nominal_curves, best.is_none())];
        if let Some((b, c)) = &best_curves {
            designs.push(("optimum", *b, c, true));
        }
        files.push((
            "flap_angle.svg",
            linkage_svg::flap_angle(
                "flap_angle.svg",
                &format!("{name}: flap angle over one crank turn"),
                &designs,
            )?,
        ));
    }
    let subtitle = format!(
        "angle at each dyad joint between its two links; shaded: allowed {:.1}° to {:.1}°",
        transmission_window(study).0,
        transmission_window(study).1
    );
    files.push((
        "transmission_angle.svg",
        plot::loop_transmission(
            "transmission_angle.svg",
            &format!("{name}: transmission angle of every loop over one crank turn ({design})"),
            &subtitle,
            &shown.analysis.transmission,
            &curves.transmission,
            transmission_window(study),
        )?,
    ));
    let traced: Vec<(PointId, &'static str)> = shown
        .signals
        .trace
        .iter()
        .map(|&p| (p, TIP_COLOUR))
        .collect();
    files.push(animation_file(study, &shown.mechanism, &traced, design));
    Ok(files)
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
    let objective_label = format!("best objective ({})", spec.objective.unit());
    let svg = plot::convergence(
        "convergence.svg",
        &plot::Convergence {
            title: &title,
            objective_label: &objective_label,
            feasible_progress: &s.feasible_progress,
            runs,
            evaluations: s.evaluations,
            optimum: s.objective,
        },
    )?;
    Ok(Some(("convergence.svg", svg)))
}

/// Write the report of `study` to `out_root/<problem name>/`, replacing any earlier one
/// whole; returns that folder.
pub fn write_report(study: &Study, out_root: &Path) -> Result<PathBuf, ReportError> {
    let name = &study.problem.name;
    let target = out_root.join(name);
    if name.is_empty()
        || name.starts_with('.')
        || name.contains(['/', '\\'])
        || Path::new(name).components().count() != 1
    {
        return Err(ReportError::Io {
            path: target,
            source: std::io::Error::new(
                std::io::ErrorKind::InvalidInput,
                "the problem name must be a plain folder name",
            ),
        });
    }
    let files = render(study)?;
    fs::create_dir_all(out_root).map_err(io(out_root))?;
    // Unique per process and per call, so concurrent writers never share a folder.
    static CALLS: AtomicUsize = AtomicUsize::new(0);
    let pid = std::process::id();
    let call = CALLS.fetch_add(1, Ordering::Relaxed);
    let partial = out_root.join(format!(".{name}.partial-{pid}-{call}"));
    remove(&partial).map_err(io(&partial))?;
    let result = write_all(&partial, &files).and_then(|()| swap_in(&partial, &target, pid, call));
    if result.is_err() {
        let _ = remove(&partial);
    }
    result.map(|()| target)
}

/// Create `folder` and write every file into it.
fn write_all(folder: &Path, files: &[(&str, String)]) -> Result<(), ReportError> {
    fs::create_dir(folder).map_err(io(folder))?;
    for (file, contents) in files {
        let path = folder.join(file);
        fs::write(&path, contents).map_err(io(&path))?;
    }
    Ok(())
}

/// Rename the finished `partial` folder to `target`, an existing `target` moved aside first
/// and deleted after (put back if the new one cannot be renamed in).
fn swap_in(partial: &Path, target: &Path, pid: u32, call: usize) -> Result<(), ReportError> {
    let exists = fs::symlink_metadata(target).is_ok();
    if !exists {
        return fs::rename(partial, target).map_err(io(target));
    }
    let file_name = target
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let aside = target.with_file_name(format!(".{file_name}.old-{pid}-{call}"));
    remove(&aside).map_err(io(&aside))?;
    fs::rename(target, &aside).map_err(io(target))?;
    if let Err(e) = fs::rename(partial, target) {
        let _ = fs::rename(&aside, target);
        return Err(io(target)(e));
    }
    // The new report is in place; an old one that cannot be deleted is only clutter.
    let _ = remove(&aside);
    Ok(())
}

/// Remove a file or folder if it exists.
fn remove(path: &Path) -> std::io::Result<()> {
    match fs::symlink_metadata(path) {
        Ok(meta) if meta.is_dir() => fs::remove_dir_all(path),
        Ok(_) => fs::remove_file(path),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(()),
        Err(e) => Err(e),
    }
}

#[cfg(test)]
mod tests;

#[cfg(test)]
mod fold_tests;

#[cfg(test)]
mod bat_tests;
