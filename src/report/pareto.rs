//! The report of a Pareto search ([`crate::optimize::front`]): `pareto.svg`, the front among
//! every evaluation (one panel for two objectives; the three pairwise projections for three),
//! and report.md's "Pareto front" section: how the front was found, a table of its designs
//! (objectives, variables, least margin), the chosen design, and a first-principles bound
//! beside the power-for-lift headline (the actuator disk's ideal induced power).

use super::curves::{bounds, padded};
use super::markdown::{cell, num};
use super::plot::{
    self, font, group, key_below, key_height_px, title_line, titled, upx, with_key_band, Swatch,
};
use super::ReportError;
use crate::optimize::front::ParetoFront;
use crate::optimize::Study;
use crate::problem::{Objective, OptimizerSpec};
use plotters::prelude::*;
use std::fmt::Write as _;

/// Faint marks of dominated feasible evaluations.
const FEASIBLE_CLOUD: RGBColor = RGBColor(150, 150, 150);
/// Fainter marks of infeasible evaluations.
const INFEASIBLE_CLOUD: RGBColor = RGBColor(230, 150, 150);
/// The front's line and marks.
const FRONT: RGBColor = RGBColor(31, 100, 190);
/// The chosen (knee) design.
const CHOSEN: RGBColor = RGBColor(200, 45, 45);
/// The extremes of each objective.
const EXTREME: [RGBColor; 3] = [
    RGBColor(25, 135, 60),
    RGBColor(230, 140, 20),
    RGBColor(140, 50, 170),
];

/// What an objective is called on an axis and in a key (without its sense).
pub fn noun(objective: Objective) -> &'static str {
    match objective {
        Objective::MaximizeFlapRange => "flap range",
        Objective::MinimizeTransmissionDeviation => "transmission deviation",
        Objective::MinimizeMeanPositivePower => "mean positive crank power",
        Objective::MinimizePeakTorque => "peak crank torque",
        Objective::MaximizeMeanLift => "mean lift",
        Objective::MinimizeElectricalPower => "electrical power",
        Objective::MaximizeEndurance => "endurance",
        Objective::MaximizeLiftPerPower => "lift per power",
        Objective::MinimizeFlapAmplitude => "flap amplitude",
        Objective::MinimizeWristSpring => "wrist spring",
        Objective::MinimizePathError => "path error",
    }
}

/// How the reported design is marked: the knee of a feasible front, else the first design.
fn chosen_mark(front: &ParetoFront) -> &'static str {
    if front.designs.iter().any(|d| d.feasible) {
        "knee, reported"
    } else {
        "reported (no feasible design: the first)"
    }
}

/// "most mean lift" / "least electrical power".
fn best_of(objective: Objective) -> String {
    let word = if objective.maximizes() {
        "most"
    } else {
        "least"
    };
    format!("{word} {}", noun(objective))
}

/// The objectives of a design in words: "2.56 N, 9.4 W".
fn values(front: &ParetoFront, values: &[f64]) -> String {
    front
        .units
        .iter()
        .zip(values)
        .map(|(unit, v)| format!("{} {unit}", num(*v, 3)))
        .collect::<Vec<_>>()
        .join(", ")
}

/// The pairs of objectives plotted: (x, y) indices.
fn panels(front: &ParetoFront) -> Vec<(usize, usize)> {
    match front.objectives.len() {
        2 => vec![(1, 0)],
        _ => vec![(1, 0), (2, 0), (2, 1)],
    }
}

/// `pareto.svg`: each panel's feasible evaluations faint, infeasible ones fainter, the front
/// designs joined in order, each objective's extreme ringed, the chosen design marked.
pub fn svg(study: &Study, front: &ParetoFront) -> Result<String, ReportError> {
    let pairs = panels(front);
    let mut key: Vec<(String, Swatch)> = vec![
        (
            "evaluated design, feasible".to_string(),
            Swatch::Dot(FEASIBLE_CLOUD),
        ),
        (
            "evaluated design, infeasible".to_string(),
            Swatch::Dot(INFEASIBLE_CLOUD),
        ),
        (
            format!("front design ({})", front.designs.len()),
            Swatch::Line(FRONT, 2),
        ),
    ];
    for (k, &i) in front.extremes.iter().enumerate() {
        if let Some(d) = front.designs.get(i) {
            key.push((
                format!(
                    "{}: {}",
                    best_of(front.objectives[k]),
                    values(front, &d.objectives)
                ),
                Swatch::Ring(EXTREME[k % EXTREME.len()]),
            ));
        }
    }
    if let Some(d) = front.designs.get(front.chosen) {
        key.push((
            format!("{}: {}", chosen_mark(front), values(front, &d.objectives)),
            Swatch::Dot(CHOSEN),
        ));
    }
    let panel_height = 560;
    let height = 90 + panel_height * pairs.len() as u32 + key_height_px(&key);
    let title = format!("{}: Pareto front", study.problem.name);
    let subtitle = format!(
        "{} designs NSGA-II evaluated that assemble{}; the front's designs after refinement",
        front.cloud.len(),
        if front.cloud.len() >= crate::optimize::front::MAX_CLOUD {
            " (the first ones)"
        } else {
            ""
        }
    );
    plot::render("pareto.svg", (plot::WIDTH, height), |root| {
        let area = titled(root, &title, &subtitle)?;
        let (area, band) = with_key_band(&area, &key);
        let mut rest = area;
        for (n, &(xi, yi)) in pairs.iter().enumerate() {
            let (panel, below) = if n + 1 < pairs.len() {
                let h = rest.dim_in_pixel().1 / (pairs.len() - n) as u32;
                rest.split_vertically(h)
            } else {
                let empty = rest.clone();
                (rest.clone(), empty)
            };
            rest = below;
            let caption = format!(
                "{} against {}",
                noun(front.objectives[yi]),
                noun(front.objectives[xi])
            );
            let panel = title_line(&panel, &caption, font(14.0))?;
            let shown = front
                .designs
                .iter()
                .map(|d| (d.objectives[xi], d.objectives[yi]))
                .chain(
                    front
                        .cloud
                        .iter()
                        .filter(|c| c.feasible)
                        .map(|c| (c.objectives[xi], c.objectives[yi])),
                );
            let (xs, ys): (Vec<f64>, Vec<f64>) = shown.unzip();
            let x = padded(bounds(xs), 0.06);
            let y = padded(bounds(ys), 0.08);
            let inside = |p: (f64, f64)| p.0 >= x.0 && p.0 <= x.1 && p.1 >= y.0 && p.1 <= y.1;
            let mut chart = ChartBuilder::on(&panel)
                .x_label_area_size(plot::X_LABEL_AREA)
                .y_label_area_size(plot::Y_LABEL_AREA)
                .build_cartesian_2d(x.0..x.1, y.0..y.1)?;
            let label = |i: usize| format!("{} ({})", noun(front.objectives[i]), front.units[i]);
            plot::mesh_xy(
                &mut chart,
                (&label(xi), &label(yi)),
                &plot::tick_label,
                &plot::tick_label,
            )?;
            let data = chart.plotting_area().strip_coord_spec();
            group(&data, "data", || {
                for (feasible, colour) in [(false, INFEASIBLE_CLOUD), (true, FEASIBLE_CLOUD)] {
                    let points: Vec<(f64, f64)> = front
                        .cloud
                        .iter()
                        .filter(|c| c.feasible == feasible)
                        .map(|c| (c.objectives[xi], c.objectives[yi]))
                        .filter(|&p| inside(p))
                        .collect();
                    chart.draw_series(
                        points
                            .into_iter()
                            .map(|p| Circle::new(p, upx(2), colour.mix(0.5).filled())),
                    )?;
                }
                let mut line: Vec<(f64, f64)> = front
                    .designs
                    .iter()
                    .map(|d| (d.objectives[xi], d.objectives[yi]))
                    .collect();
                line.sort_by(|a, b| a.0.total_cmp(&b.0));
                if pairs.len() == 1 {
                    chart.draw_series(LineSeries::new(line.clone(), FRONT.stroke_width(upx(2))))?;
                }
                chart.draw_series(line.iter().map(|&p| Circle::new(p, upx(4), FRONT.filled())))?;
                for (k, &i) in front.extremes.iter().enumerate() {
                    if let Some(d) = front.designs.get(i) {
                        let at = (d.objectives[xi], d.objectives[yi]);
                        let colour = EXTREME[k % EXTREME.len()];
                        chart.draw_series([EmptyElement::at(at)
                            + PathElement::new(
                                plot::square_ring(plot::px(8 + 3 * k as i32)),
                                colour.stroke_width(upx(2)),
                            )])?;
                    }
                }
                if let Some(d) = front.designs.get(front.chosen) {
                    let at = (d.objectives[xi], d.objectives[yi]);
                    chart.draw_series([
                        EmptyElement::at(at) + Circle::new((0, 0), upx(6), CHOSEN.filled())
                    ])?;
                }
                Ok(())
            })?;
        }
        key_below(&band, &key)
    })
}

/// Glauert's ideal induced power of an actuator disk of area `area` giving `lift` (N) in
/// level flight at `speed` through air of `density`: `P = T v`, with the induced velocity `v`
/// solving `v = T / (2 rho A sqrt(V^2 + v^2))` (bisection: the right side falls as `v`
/// grows). At `V = 0` it is the hover bound `T^(3/2) / sqrt(2 rho A)`.
pub fn ideal_induced_power(lift: f64, density: f64, area: f64, speed: f64) -> Option<f64> {
    if !(lift > 0.0 && density > 0.0 && area > 0.0 && speed >= 0.0) {
        return None;
    }
    let hover = (lift / (2.0 * density * area)).sqrt();
    let (mut lo, mut hi) = (0.0, hover);
    for _ in 0..200 {
        let v = 0.5 * (lo + hi);
        let f = v - lift / (2.0 * density * area * (speed * speed + v * v).sqrt().max(1e-300));
        if f > 0.0 {
            hi = v;
        } else {
            lo = v;
        }
    }
    let p = lift * 0.5 * (lo + hi);
    p.is_finite().then_some(p)
}

/// report.md's "Pareto front" section (nothing without a Pareto search).
pub fn section(out: &mut String, study: &Study) -> std::fmt::Result {
    let Some(front) = study.search.as_ref().and_then(|s| s.pareto.as_ref()) else {
        return Ok(());
    };
    let Some(spec) = study.problem.optimize.as_ref() else {
        return Ok(());
    };
    writeln!(out, "## Pareto front\n")?;
    let (population, generations, refine) = match spec.optimizer {
        OptimizerSpec::Nsga2 {
            population,
            generations,
            polish,
            ..
        } => (population, generations, polish),
        _ => (0, 0, false),
    };
    let names: Vec<String> = front
        .objectives
        .iter()
        .map(|o| o.describe().to_string())
        .collect();
    writeln!(
        out,
        "NSGA-II (Deb et al. 2002) searched {} at once: {population} designs for {generations} \
         generations after the first, each design ranked by non-dominated sorting under \
         constrained dominance (a feasible design beats an infeasible one; infeasible ones \
         compare by their total violation, the sum the merit's penalty takes). The last \
         generation's front had {} designs; {} of them are reported, the best of each \
         objective and the rest spread along the front{}. The design reported in the rest of \
         this report is the front's knee: with each objective scaled to 0..1 over the reported \
         front, the design farthest below the line between the two extremes (with three \
         objectives, the plane through the unit points).\n",
        names.join(" and "),
        front.front_size,
        front.designs.len(),
        if refine {
            "; each was then refined by SQP, improving the first objective with the others \
             held at the design's values as constraints, and the refinement kept only where \
             the refined design is feasible, no held objective came back worse and it is not \
             dominated by where it started; a reported design is never dominated by another, \
             by the last front or by any feasible design NSGA-II evaluated"
        } else {
            ""
        },
    )?;
    if !front.designs.iter().any(|d| d.feasible) {
        writeln!(
            out,
            "> **No feasible design was found.** The designs below violate at least one \
             constraint, and the one reported is the least first objective's, not a knee.\n"
        )?;
    }
    let variables = &spec.variables;
    write!(out, "| design |")?;
    for (o, unit) in front.objectives.iter().zip(&front.units) {
        write!(out, " {} ({}) |", cell(noun(*o)), cell(unit))?;
    }
    for v in variables {
        write!(out, " `{}` |", cell(&v.name))?;
    }
    writeln!(out, " least margin | refined |")?;
    write!(out, "| --- |")?;
    for _ in 0..front.objectives.len() + variables.len() {
        write!(out, " ---: |")?;
    }
    writeln!(out, " --- | --- |")?;
    for (i, d) in front.designs.iter().enumerate() {
        let mut marks: Vec<String> = front
            .extremes
            .iter()
            .enumerate()
            .filter(|(_, &e)| e == i)
            .map(|(k, _)| best_of(front.objectives[k]))
            .collect();
        if i == front.chosen {
            marks.push(chosen_mark(front).to_string());
        }
        let name = if marks.is_empty() {
            format!("{}", i + 1)
        } else {
            format!("{} ({})", i + 1, marks.join(", "))
        };
        write!(out, "| {} |", cell(&name))?;
        for v in &d.objectives {
            write!(out, " {} |", num(*v, 4))?;
        }
        for v in &d.variables {
            write!(out, " {} |", num(*v, 3))?;
        }
        let least = d.least_margin().map_or("none".to_string(), |m| {
            format!("`{}` {} {}", m.name, num(m.margin, 3), m.unit)
        });
        let refined = if d.refined {
            format!("yes, from {}", values(front, &d.unrefined))
        } else {
            "no".to_string()
        };
        writeln!(out, " {} | {} |", cell(&least), cell(&refined))?;
    }
    writeln!(out)?;
    bound(out, study, front)
}

/// The actuator-disk bound beside the front's power for lift, when the front trades lift
/// against a power.
fn bound(out: &mut String, study: &Study, front: &ParetoFront) -> std::fmt::Result {
    let lift = front
        .objectives
        .iter()
        .position(|&o| o == Objective::MaximizeMeanLift);
    let power = front.objectives.iter().position(|&o| {
        matches!(
            o,
            Objective::MinimizeElectricalPower | Objective::MinimizeMeanPositivePower
        )
    });
    let (Some(li), Some(pi), Some(loads)) = (lift, power, study.problem.loads.as_ref()) else {
        return Ok(());
    };
    // One wing each side of the body, whatever the crank drives: wings on one side share
    // the disk their side sweeps.
    let span = 2.0 * loads.wing.length;
    let area = std::f64::consts::PI * span * span / 4.0;
    let density = loads.flow.density;
    let speed = loads.flow.freestream;
    writeln!(
        out,
        "**A first-principles bound.** An actuator disk as wide as the span ({} m tip to tip, \
         the wings' length end to end: disk area {} m²) that gives lift T in level flight at \
         {} m/s through air of {} kg/m³ needs at least the ideal induced power T v, with v = \
         T / (2 ρ A sqrt(V² + v²)) (Glauert; at rest, T^(3/2) / sqrt(2 ρ A)). Each front \
         design's {} against it:\n",
        num(span, 3),
        num(area, 3),
        num(speed, 3),
        num(density, 4),
        noun(front.objectives[pi]),
    )?;
    writeln!(
        out,
        "| design | lift (N) | {} (W) | ideal induced power (W) | ratio | hover bound (W) |",
        noun(front.objectives[pi])
    )?;
    writeln!(out, "| --- | ---: | ---: | ---: | ---: | ---: |")?;
    let mut ratios = Vec::new();
    for (i, d) in front.designs.iter().enumerate() {
        let t = d.objectives[li];
        let p = d.objectives[pi];
        let ideal = ideal_induced_power(t, density, area, speed);
        let hover = ideal_induced_power(t, density, area, 0.0);
        let ratio = ideal.filter(|&q| q > 0.0).map(|q| p / q);
        if let Some(r) = ratio {
            ratios.push(r);
        }
        let show = |v: Option<f64>, d: usize| v.map_or("n/a".to_string(), |v| num(v, d));
        writeln!(
            out,
            "| {} | {} | {} | {} | {} | {} |",
            i + 1,
            num(t, 3),
            num(p, 3),
            show(ideal, 4),
            show(ratio, 1),
            show(hover, 3),
        )?;
    }
    writeln!(out)?;
    let (Some(lo), Some(hi)) = (
        ratios.iter().copied().reduce(f64::min),
        ratios.iter().copied().reduce(f64::max),
    ) else {
        return Ok(());
    };
    let below = ratios.iter().any(|&r| r < 1.0);
    writeln!(
        out,
        "The front's power is {} to {} times the ideal induced power{}. The gap is expected: \
         the bound counts only the momentum given to the air for lift by a uniform disk, while \
         the front's power also pays for the thrust that overcomes the drag, the wings' \
         profile drag and their flow past stall, the unsteady flapping's non-uniform wake, the \
         inertia of the wings the spring does not return, and the gear's, motor's and \
         battery's losses. In forward flight the bound is far below the hover bound, because \
         the disk meets fresh air at the flight speed.\n",
        num(lo, 3),
        num(hi, 3),
        if below {
            " — below 1 for some design, which no real wing can do: the model's numbers need \
             checking"
        } else {
            ", never below 1, as it must be"
        },
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The hover limit against the closed form, and the fast-flight limit T^2 / (2 rho A V).
    #[test]
    fn the_induced_power_meets_both_limits() {
        let (t, rho, a) = (3.8, 1.25, 0.95);
        let hover = ideal_induced_power(t, rho, a, 0.0).unwrap();
        let closed = t.powf(1.5) / (2.0 * rho * a).sqrt();
        assert!((hover - closed).abs() < 1e-12 * closed, "{hover} {closed}");
        let v = 200.0;
        let fast = ideal_induced_power(t, rho, a, v).unwrap();
        let limit = t * t / (2.0 * rho * a * v);
        assert!((fast - limit).abs() < 1e-6 * limit, "{fast} {limit}");
        assert!(ideal_induced_power(0.0, rho, a, v).is_none());
    }
}
