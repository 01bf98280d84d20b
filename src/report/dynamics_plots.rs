//! The plots of a resonant spring wing's steady cycle ([`SpringCycle`]), on plotters' SVG
//! backend: the stroke, pitch, torques and lift over one period in two stacked panels sharing
//! the time axis ([`cycle`]), and the phase portrait of the stroke ([`phase_portrait`]). Both
//! close their curves over the period (the first sample repeated at the period's end), keep
//! their keys below the plot area and write no negative zero on their axes.

use super::curves::{bounds, padded, Run};
use super::markdown::num;
use super::plot::{
    fine_mesh, font, key_below, key_height_px, mark_plot_area, px, render, titled, upx, Area,
    DrawResult, Swatch, BEST, CRANK, FINE, GREY, INK, PATH_COLOURS, ROLE_COLOURS, WIDTH,
    X_LABEL_AREA, Y_LABEL_AREA,
};
use super::ReportError;
use crate::dynamics::spring_wing::SpringCycle;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;

/// Stroke angle.
const STROKE: RGBColor = BEST;
/// Pitch angle.
const PITCH: RGBColor = ROLE_COLOURS[3];
/// Motor torque.
const MOTOR: RGBColor = CRANK;
/// Spring torque.
const SPRING: RGBColor = ROLE_COLOURS[2];
/// Drag moment.
const DRAG: RGBColor = PATH_COLOURS[0];
/// Lift.
const LIFT: RGBColor = INK;
/// The phase portrait's curve.
const PORTRAIT: RGBColor = BEST;
/// The t = 0 point of the phase portrait.
const START: RGBColor = CRANK;

/// Height of the upper panel of the cycle plot, px.
const UPPER: u32 = 290;
/// Height of the lower panel of the cycle plot, px.
const LOWER: u32 = 330;
/// Height of the phase portrait's plot, px.
const PORTRAIT_HEIGHT: u32 = 560;
/// Height taken by the title and subtitle, px.
const HEADER: u32 = 62;
/// Arrowheads along the phase portrait.
const ARROWS: usize = 4;

/// The period (s) and the samples' times as fractions of it, checking that every series of
/// the cycle has one value per sample.
fn period_of(file: &str, c: &SpringCycle) -> Result<(f64, Vec<f64>), ReportError> {
    let n = c.time.len();
    let fail = |message: &str| ReportError::Plot {
        name: file.to_string(),
        message: message.to_string(),
    };
    if n < 2 {
        return Err(fail("the cycle has fewer than two samples"));
    }
    let lengths = [
        c.stroke.len(),
        c.stroke_rate.len(),
        c.stroke_acceleration.len(),
        c.pitch.len(),
        c.torque.len(),
        c.spring_torque.len(),
        c.drag_moment.len(),
        c.lift.len(),
    ];
    if lengths.iter().any(|&l| l != n) {
        return Err(fail("the cycle's series have different lengths"));
    }
    // Samples are at k T / n: the period is n times the spacing.
    let period = n as f64 * (c.time[1] - c.time[0]);
    if !(period.is_finite() && period > 0.0) {
        return Err(fail("the cycle's sample times do not increase"));
    }
    Ok((period, c.time.iter().map(|t| t / period).collect()))
}

/// The curve of `values` against the time fractions `x`, closed at 1 by the first value, cut
/// into runs where a value is not finite.
fn closed(x: &[f64], values: &[f64], scale: f64) -> Vec<Run> {
    let points = x
        .iter()
        .zip(values)
        .map(|(&t, &v)| (t, scale * v))
        .chain(values.first().map(|&v| (1.0, scale * v)));
    finite_runs(points)
}

/// A polyline broken where a point is not finite; runs of one point are dropped.
fn finite_runs(points: impl IntoIterator<Item = (f64, f64)>) -> Vec<Run> {
    let mut runs: Vec<Run> = vec![Vec::new()];
    for p in points {
        if p.0.is_finite() && p.1.is_finite() {
            if let Some(run) = runs.last_mut() {
                run.push(p);
            }
        } else if runs.last().is_some_and(|r| !r.is_empty()) {
            runs.push(Vec::new());
        }
    }
    runs.retain(|r| r.len() > 1);
    runs
}

/// An axis tick: enough decimals for an axis spanning `span`, trailing zeros dropped, zero
/// unsigned.
pub(super) fn tick(v: f64, span: f64) -> String {
    let decimals = if span.is_finite() && span > 0.0 {
        (3 - span.log10().floor() as i32).clamp(0, 9) as usize
    } else {
        3
    };
    let text = format!("{v:.decimals$}");
    let text = if text.contains('.') {
        text.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        text
    };
    match text.strip_prefix('-') {
        Some(rest) if rest.chars().all(|c| c == '0' || c == '.') => rest.to_string(),
        _ => text,
    }
}

/// How far a set of values reaches below and above zero (both at least zero).
fn reach(values: impl IntoIterator<Item = f64>) -> (f64, f64) {
    bounds(values).map_or((0.0, 0.0), |(lo, hi)| ((-lo).max(0.0), hi.max(0.0)))
}

/// Ranges for two axes of one chart with their zeros at the same height, each covering its
/// values' reach (below, above zero) and padded by `pad` of its span on each side.
fn zero_aligned(left: (f64, f64), right: (f64, f64), pad: f64) -> ((f64, f64), (f64, f64)) {
    let below = |r: (f64, f64)| {
        if r.0 + r.1 > 0.0 {
            r.0 / (r.0 + r.1)
        } else {
            0.5
        }
    };
    let f = (0.5 * (below(left) + below(right))).clamp(0.1, 0.9);
    let range = |r: (f64, f64)| {
        let span = (r.0 / f).max(r.1 / (1.0 - f));
        let span = if span.is_finite() && span > 0.0 {
            span
        } else {
            1.0
        };
        let span = span * (1.0 + 2.0 * pad);
        let lo = -f * span;
        (lo, lo + span)
    };
    (range(left), range(right))
}

/// The upper and lower bands of `area`: the top `height` px and the rest.
fn split_at<'a>(area: &Area<'a>, height: u32) -> (Area<'a>, Area<'a>) {
    area.split_vertically(upx(height).min(area.dim_in_pixel().1) as i32)
}

/// θ, φ, torque and lift of a spring wing's steady cycle over one period: two panels stacked,
/// sharing the time axis (fraction of the period, 0..1): the upper with stroke θ and pitch φ
/// (deg), the lower with motor torque, spring torque and drag moment (N m) on the left axis and
/// lift (N) on a secondary right axis, the zeros of both axes level. Each panel's key is below
/// it; the mean lift is written in the key ("lift, mean 0.796 N").
pub fn cycle(file: &str, title: &str, cycle: &SpringCycle) -> Result<String, ReportError> {
    let (period, x) = period_of(file, cycle)?;
    let f = &cycle.figures;
    let deg = 180.0 / std::f64::consts::PI;
    let stroke = closed(&x, &cycle.stroke, deg);
    let pitch = closed(&x, &cycle.pitch, deg);
    let motor = closed(&x, &cycle.torque, 1.0);
    let spring = closed(&x, &cycle.spring_torque, 1.0);
    let drag = closed(&x, &cycle.drag_moment, 1.0);
    let lift = closed(&x, &cycle.lift, 1.0);
    let upper_key = vec![
        (
            format!(
                "stroke θ, {}° peak to peak",
                num(f.stroke_amplitude.to_degrees(), 1)
            ),
            Swatch::Line(STROKE, 2),
        ),
        ("pitch φ".to_string(), Swatch::Line(PITCH, 2)),
    ];
    let lower_key = vec![
        ("motor torque".to_string(), Swatch::Line(MOTOR, 2)),
        ("spring torque −Kθ".to_string(), Swatch::Line(SPRING, 2)),
        (
            "drag moment against the stroke".to_string(),
            Swatch::Line(DRAG, 2),
        ),
        (
            format!("lift, mean {} N (right axis)", num(f.mean_lift, 3)),
            Swatch::Line(LIFT, 2),
        ),
    ];
    let angles = padded(
        bounds(
            cycle
                .stroke
                .iter()
                .chain(&cycle.pitch)
                .map(|v| v.to_degrees()),
        ),
        0.08,
    );
    let torques = reach(
        cycle
            .torque
            .iter()
            .chain(&cycle.spring_torque)
            .chain(&cycle.drag_moment)
            .copied(),
    );
    let (torque_range, lift_range) = zero_aligned(torques, reach(cycle.lift.iter().copied()), 0.06);
    let (upper_key_h, lower_key_h) = (key_height_px(&upper_key), key_height_px(&lower_key));
    let height = HEADER + UPPER + upper_key_h + LOWER + lower_key_h + 10;
    let subtitle = format!(
        "steady cycle at {} Hz (period {} s; natural frequency {} Hz), the stroke lagging the \
         torque by {}°; mean input power {} W",
        num(1.0 / period, 3),
        num(period, 3),
        num(f.natural_frequency_hz, 3),
        num(f.stroke_phase_lag.to_degrees(), 1),
        num(f.mean_input_power, 3),
    );
    render(file, (WIDTH, height), |root| {
        let area = titled(root, title, &subtitle)?;
        let (upper, rest) = split_at(&area, UPPER);
        let (upper_band, lower) = split_at(&rest, upper_key_h);
        let (lower, lower_band) = split_at(&lower, LOWER);
        // The upper panel keeps an empty margin as wide as the lower's right axis, so that
        // the two share one time axis.
        let mut chart = ChartBuilder::on(&upper)
            .x_label_area_size(X_LABEL_AREA - upx(15))
            .y_label_area_size(Y_LABEL_AREA)
            .margin_right(Y_LABEL_AREA)
            .build_cartesian_2d(0.0..1.0, angles.0..angles.1)?;
        let span = angles.1 - angles.0;
        fine_mesh(&mut chart.configure_mesh())
            .x_label_formatter(&|v| tick(*v, 1.0))
            .y_label_formatter(&|v| tick(*v, span))
            .y_desc("angle (deg)")
            .label_style(font(13.0))
            .axis_desc_style(font(14.0))
            .light_line_style(RGBColor(242, 242, 242).stroke_width(upx(1)))
            .bold_line_style(RGBColor(225, 225, 225).stroke_width(upx(1)))
            .draw()?;
        mark_plot_area(&chart)?;
        zero_line(&mut chart, angles)?;
        for (runs, colour) in [(&pitch, PITCH), (&stroke, STROKE)] {
            chart.draw_series(
                runs.iter()
                    .map(|r| PathElement::new(r.clone(), colour.stroke_width(upx(2)))),
            )?;
        }
        key_below(&upper_band, &upper_key)?;

        let mut chart = ChartBuilder::on(&lower)
            .x_label_area_size(X_LABEL_AREA)
            .y_label_area_size(Y_LABEL_AREA)
            .right_y_label_area_size(Y_LABEL_AREA)
            .build_cartesian_2d(0.0..1.0, torque_range.0..torque_range.1)?
            .set_secondary_coord(0.0..1.0, lift_range.0..lift_range.1);
        let (torque_span, lift_span) =
            (torque_range.1 - torque_range.0, lift_range.1 - lift_range.0);
        fine_mesh(&mut chart.configure_mesh())
            .x_label_formatter(&|v| tick(*v, 1.0))
            .y_label_formatter(&|v| tick(*v, torque_span))
            .x_desc("time (fraction of the period)")
            .y_desc("torque (N m)")
            .label_style(font(13.0))
            .axis_desc_style(font(14.0))
            .light_line_style(RGBColor(242, 242, 242).stroke_width(upx(1)))
            .bold_line_style(RGBColor(225, 225, 225).stroke_width(upx(1)))
            .draw()?;
        chart
            .configure_secondary_axes()
            .set_all_tick_mark_size(px(5))
            .axis_style(BLACK.stroke_width(upx(1)))
            .y_label_formatter(&|v| tick(*v, lift_span))
            .y_desc("lift (N)")
            .label_style(font(13.0))
            .axis_desc_style(font(14.0))
            .draw()?;
        mark_plot_area(&chart)?;
        zero_line(&mut chart, torque_range)?;
        for (runs, colour) in [(&spring, SPRING), (&drag, DRAG), (&motor, MOTOR)] {
            chart.draw_series(
                runs.iter()
                    .map(|r| PathElement::new(r.clone(), colour.stroke_width(upx(2)))),
            )?;
        }
        chart.draw_secondary_series(
            lift.iter()
                .map(|r| PathElement::new(r.clone(), LIFT.stroke_width(upx(2)))),
        )?;
        key_below(&lower_band, &lower_key)
    })
}

/// A thin grey line at zero across the period, if zero is in `y`.
fn zero_line<DB: DrawingBackend>(
    chart: &mut ChartContext<DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>,
    y: (f64, f64),
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    if y.0 < 0.0 && y.1 > 0.0 {
        chart.draw_series([PathElement::new(
            vec![(0.0, 0.0), (1.0, 0.0)],
            GREY.stroke_width(upx(1)),
        )])?;
    }
    Ok(())
}

/// The phase portrait of the steady cycle: stroke rate (deg/s) against stroke (deg), a closed
/// curve travelled clockwise, with arrowheads along it in the direction of travel and the
/// t = 0 point (the motor torque rising through zero) marked; the key below the plot.
pub fn phase_portrait(file: &str, title: &str, cycle: &SpringCycle) -> Result<String, ReportError> {
    let (period, _) = period_of(file, cycle)?;
    let f = &cycle.figures;
    let n = cycle.stroke.len();
    let points: Vec<(f64, f64)> = cycle
        .stroke
        .iter()
        .zip(&cycle.stroke_rate)
        .map(|(a, r)| (a.to_degrees(), r.to_degrees()))
        .collect();
    let runs = finite_runs(points.iter().copied().chain(points.first().copied()));
    let x = padded(bounds(points.iter().map(|p| p.0)), 0.08);
    let y = padded(bounds(points.iter().map(|p| p.1)), 0.08);
    // The arrows: at evenly spaced samples, pointing along the velocity (θ', θ'').
    let arrows: Vec<((f64, f64), (f64, f64))> = (0..ARROWS)
        .map(|j| ((2 * j + 1) * n / (2 * ARROWS)) % n)
        .map(|k| {
            (
                points[k],
                (
                    cycle.stroke_rate[k].to_degrees(),
                    cycle.stroke_acceleration[k].to_degrees(),
                ),
            )
        })
        .filter(|(p, d)| p.0.is_finite() && p.1.is_finite() && d.0.is_finite() && d.1.is_finite())
        .collect();
    let start = points[0];
    let key = vec![
        (
            format!(
                "stroke rate against stroke over one period, {}° peak to peak; arrows: direction \
                 of travel",
                num(f.stroke_amplitude.to_degrees(), 1)
            ),
            Swatch::Line(PORTRAIT, 2),
        ),
        (
            "t = 0 (motor torque rising through zero)".to_string(),
            Swatch::Mark(START),
        ),
    ];
    let key_h = key_height_px(&key);
    let subtitle = format!(
        "steady cycle at {} Hz, travelled clockwise",
        num(1.0 / period, 3)
    );
    render(
        file,
        (WIDTH, HEADER + PORTRAIT_HEIGHT + key_h + 10),
        |root| {
            let area = titled(root, title, &subtitle)?;
            let (plot, band) = split_at(&area, PORTRAIT_HEIGHT);
            let mut chart = ChartBuilder::on(&plot)
                .x_label_area_size(X_LABEL_AREA)
                .y_label_area_size(Y_LABEL_AREA)
                .build_cartesian_2d(x.0..x.1, y.0..y.1)?;
            let (x_span, y_span) = (x.1 - x.0, y.1 - y.0);
            fine_mesh(&mut chart.configure_mesh())
                .x_label_formatter(&|v| tick(*v, x_span))
                .y_label_formatter(&|v| tick(*v, y_span))
                .x_desc("stroke θ (deg)")
                .y_desc("stroke rate dθ/dt (deg/s)")
                .label_style(font(13.0))
                .axis_desc_style(font(14.0))
                .light_line_style(RGBColor(242, 242, 242).stroke_width(upx(1)))
                .bold_line_style(RGBColor(225, 225, 225).stroke_width(upx(1)))
                .draw()?;
            mark_plot_area(&chart)?;
            if y.0 < 0.0 && y.1 > 0.0 {
                chart.draw_series([PathElement::new(
                    vec![(x.0, 0.0), (x.1, 0.0)],
                    GREY.stroke_width(upx(1)),
                )])?;
            }
            if x.0 < 0.0 && x.1 > 0.0 {
                chart.draw_series([PathElement::new(
                    vec![(0.0, y.0), (0.0, y.1)],
                    GREY.stroke_width(upx(1)),
                )])?;
            }
            chart.draw_series(
                runs.iter()
                    .map(|r| PathElement::new(r.clone(), PORTRAIT.stroke_width(upx(2)))),
            )?;
            // Data units per pixel, to shape the arrowheads in pixels (y down) but draw them in
            // data coordinates.
            let (w, h) = chart.plotting_area().dim_in_pixel();
            let per_px = (x_span / f64::from(w.max(1)), y_span / f64::from(h.max(1)));
            for &(at, velocity) in &arrows {
                if let Some(head) = arrowhead(at, velocity, per_px) {
                    chart.draw_series([Polygon::new(head, PORTRAIT.filled())])?;
                }
            }
            if start.0.is_finite() && start.1.is_finite() {
                chart.draw_series([EmptyElement::at(start)
                    + Rectangle::new([(px(-6), px(-6)), (px(6), px(6))], WHITE.filled())
                    + Rectangle::new([(px(-4), px(-4)), (px(4), px(4))], START.filled())])?;
            }
            key_below(&band, &key)
        },
    )
}

/// An arrowhead at `at` pointing along `velocity` (data units), 14 px long and 11 px wide,
/// as a triangle in data coordinates; `per_px` is data units per pixel in x and y.
fn arrowhead(at: (f64, f64), velocity: (f64, f64), per_px: (f64, f64)) -> Option<Vec<(f64, f64)>> {
    // Direction in pixels, y down.
    let (dx, dy) = (velocity.0 / per_px.0, -velocity.1 / per_px.1);
    let length = dx.hypot(dy);
    if !(length.is_finite() && length > 0.0) {
        return None;
    }
    let (ux, uy) = (dx / length, dy / length);
    let (nx, ny) = (-uy, ux);
    let to_data = |px: f64, py: f64| (at.0 + px * per_px.0, at.1 - py * per_px.1);
    let fine = f64::from(FINE);
    let (ahead, behind, half) = (7.0 * fine, 7.0 * fine, 5.5 * fine);
    Some(vec![
        to_data(ux * ahead, uy * ahead),
        to_data(-ux * behind + nx * half, -uy * behind + ny * half),
        to_data(-ux * behind - nx * half, -uy * behind - ny * half),
    ])
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dynamics::spring_wing::SpringWing;
    use std::f64::consts::PI;

    /// The seed wing of spring_wing's tests at 0.7 Hz, pitch leading by a quarter turn.
    fn seed_cycle() -> SpringCycle {
        SpringWing::seed004(0.7, PI / 2.0).cycle(120).unwrap()
    }

    fn no_negative_zero(svg: &str) {
        for bad in [">-0<", ">-0.0<", ">-0.00<", ">-0.000<", "-0.000 N"] {
            assert!(!svg.contains(bad), "{bad}");
        }
    }

    #[test]
    fn the_cycle_plot_renders_with_its_keys() {
        let c = seed_cycle();
        let svg = cycle("cycle.svg", "seed 004: steady cycle", &c).unwrap();
        assert!(svg.contains("seed 004: steady cycle"));
        for label in [
            "stroke θ",
            "pitch φ",
            "motor torque",
            "spring torque",
            "drag moment",
            "lift (N)",
            "torque (N m)",
            "time (fraction of the period)",
        ] {
            assert!(svg.contains(label), "{label}");
        }
        let mean = format!("lift, mean {} N", num(c.figures.mean_lift, 3));
        assert!(svg.contains(&mean), "{mean}");
        assert!(!svg.contains("NaN"));
        no_negative_zero(&svg);
    }

    #[test]
    fn the_phase_portrait_renders_with_its_key() {
        let c = seed_cycle();
        let svg = phase_portrait("phase.svg", "seed 004: phase portrait", &c).unwrap();
        assert!(svg.contains("seed 004: phase portrait"));
        for label in [
            "stroke θ (deg)",
            "stroke rate dθ/dt (deg/s)",
            "t = 0",
            "arrows",
        ] {
            assert!(svg.contains(label), "{label}");
        }
        assert!(!svg.contains("NaN"));
        no_negative_zero(&svg);
    }

    #[test]
    fn curves_are_closed_and_broken_at_missing_values() {
        let x = [0.0, 0.25, 0.5, 0.75];
        let runs = closed(&x, &[1.0, 2.0, 3.0, 4.0], 2.0);
        assert_eq!(runs.len(), 1);
        assert_eq!(runs[0].last(), Some(&(1.0, 2.0)));
        let runs = closed(&x, &[1.0, f64::NAN, 3.0, 4.0], 1.0);
        assert_eq!(runs, vec![vec![(0.5, 3.0), (0.75, 4.0), (1.0, 1.0)]]);
    }

    #[test]
    fn ticks_have_no_negative_zero() {
        assert_eq!(tick(-1e-12, 1.0), "0");
        assert_eq!(tick(-0.0, 0.02), "0");
        assert_eq!(tick(0.30000000000000004, 1.0), "0.3");
        assert_eq!(tick(-120.0, 400.0), "-120");
    }

    #[test]
    fn aligned_axes_share_their_zero() {
        let (l, r) = zero_aligned((0.5, 0.5), (0.2, 1.4), 0.05);
        let at = |range: (f64, f64)| -range.0 / (range.1 - range.0);
        assert!((at(l) - at(r)).abs() < 1e-12);
        assert!(l.0 <= -0.5 && l.1 >= 0.5 && r.0 <= -0.2 && r.1 >= 1.4);
        let (l, r) = zero_aligned((0.0, 0.0), (0.0, 0.0), 0.0);
        assert!(l.1 > l.0 && r.1 > r.0);
    }
}
