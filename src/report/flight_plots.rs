//! The plots of an ornithopter's free flight ([`FreeFlight`], seed 003 chapter 7), on
//! plotters' SVG backend except the animation: the safe-zone chart of the outcomes over tail
//! elevation and flapping frequency ([`safe_zone_chart`]), one flight's path in the vertical
//! plane at equal scale with the fuselage drawn at its pitch ([`trajectory`]), its airspeed,
//! pitch, angle of attack and altitude against time in three stacked panels
//! ([`time_history`]) and an animated side view in real time ([`side_view_animation`], SMIL,
//! written by hand). The data hold radians; every angle is shown in degrees. Every key sits
//! outside the plot area, and no number is written as a negative zero.

use super::curves::{bounds, padded, Run};
use super::dynamics_plots::tick;
use super::markdown::{num, plain};
use super::plot::{
    animate_element, equal_height, equal_scale, font, fpx, group, hex, key_below, key_height,
    key_times, page, progress_bar, px, render, svg_head, text_width, titled, upx, Area, Chart,
    DrawResult, Swatch, BEST, CRANK, FINE, GREY, INK, LIGHT_GREY, PATH_COLOURS, ROLE_COLOURS,
    WIDTH, X_LABEL_AREA,
};
use super::unfolding_plots::{
    linear_chart, plot_error, scale_bar_length, square_mark, write_reading, write_scale_bar,
};
use super::ReportError;
use crate::dynamics::free_flight::outcome::Outcome;
use crate::dynamics::free_flight::FlightSample;
use crate::evaluate::free_flight::{FlightCase, FreeFlight};
use plotters::coord::types::RangedCoordf64;
use plotters::coord::CoordTranslate;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use std::fmt::Write;

/// Safe outcomes (climb filled, glide open).
const SAFE: RGBColor = ROLE_COLOURS[2];
/// Pitch oscillation.
const OSCILLATION: RGBColor = PATH_COLOURS[2];
/// Flip.
const FLIP: RGBColor = INK;
/// Crash.
const CRASH: RGBColor = CRANK;
/// The level-flight trim.
const TRIM: RGBColor = ROLE_COLOURS[3];
/// The flown path.
const PATH: RGBColor = BEST;
/// The start of a flight.
const START: RGBColor = ROLE_COLOURS[2];
/// Where a flight met the ground.
const CONTACT: RGBColor = CRANK;
/// The ground.
const GROUND: RGBColor = ROLE_COLOURS[4];
/// Pitch.
const PITCH: RGBColor = BEST;
/// Angle of attack.
const ALPHA: RGBColor = ROLE_COLOURS[3];

/// Height taken by the title and subtitle, px.
const HEADER: u32 = 62;
/// Height of the safe-zone chart's plot, px.
const CHART_HEIGHT: u32 = 540;
/// Gap between the safe-zone chart and its legend, and the legend's inner margin, px.
const LEGEND_GAP: i32 = px(16);
/// Height of one line of the safe-zone legend, px.
const LEGEND_LINE: i32 = px(18);
/// Heights of the time history's panels (airspeed, angles, altitude with the time axis), px.
const SPEED_PANEL: u32 = 210;
const ANGLE_PANEL: u32 = 240;
const ALTITUDE_PANEL: u32 = 250;
/// Most fuselages drawn along a trajectory, and the shortest time between them, s.
const MOST_FUSELAGES: f64 = 40.0;
const FUSELAGE_SPACING_S: f64 = 0.5;
/// Length of a fuselage on the trajectory, as a fraction of the plot's width.
const FUSELAGE_FRACTION: f64 = 0.035;
/// A jump between samples larger than this (deg) is a wrap of the angle: the line breaks.
const WRAP_DEG: f64 = 180.0;

/// The animation's page: width, side margin, most and least height of the view, px.
const PAGE_WIDTH: f64 = 900.0;
const PAGE_SIDE: f64 = 20.0;
const MAX_VIEW_HEIGHT: f64 = 520.0;
const MIN_VIEW_HEIGHT: f64 = 220.0;
/// Height of the animation's title and its two lines below, px.
const ANIMATION_HEADER: f64 = 80.0;
/// The fuselage's length, m, and the least it is drawn, px.
const FUSELAGE_M: f64 = 0.32;
const MIN_FUSELAGE_PX: f64 = 28.0;
/// Most keyframes of the animation, of clock readings, and of points of its faint path.
const MAX_FRAMES: usize = 400;
const MAX_CLOCK: usize = 100;
const MAX_PATH_POINTS: usize = 1500;

/// The samples whose time, position and attitude are all finite.
fn drawable(case: &FlightCase) -> Vec<&FlightSample> {
    case.run
        .samples
        .iter()
        .filter(|s| {
            [s.time, s.distance, s.altitude, s.pitch, s.yaw]
                .iter()
                .all(|v| v.is_finite())
        })
        .collect()
}

/// The fuselage's direction in the vertical plane of the launch (rad above the horizon,
/// toward the nose): the nose's projection `(cos yaw cos pitch, sin pitch)`, which is the
/// pitch itself while the body keeps the launch heading.
fn body_angle(s: &FlightSample) -> f64 {
    let (sin, cos) = s.pitch.sin_cos();
    sin.atan2(s.yaw.cos() * cos)
}

/// The outcome in words ("pitch oscillation").
fn outcome_words(o: Outcome) -> String {
    o.name().replace('_', " ")
}

/// A case's frequency, tail elevation and outcome in words.
fn case_words(case: &FlightCase) -> String {
    format!(
        "{} Hz, tail {}°: {} ({})",
        num(case.frequency_hz, 2),
        num(case.tail_elevation_deg, 1),
        outcome_words(case.verdict.outcome),
        case.verdict.reason
    )
}

// ----------------------------------------------------------------------------------------
// The safe-zone chart

/// How a point of the safe-zone chart is marked.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Marker {
    /// A filled circle.
    Disc(RGBColor),
    /// An open circle on white.
    Circle(RGBColor),
    /// A diagonal cross.
    Cross(RGBColor),
    /// A filled diamond edged in ink.
    Diamond(RGBColor),
    /// A ring around another marker.
    Ring(RGBColor),
}

/// The marker of each outcome: safe ones circles, the others crosses.
fn outcome_marker(o: Outcome) -> Marker {
    match o {
        Outcome::Climb => Marker::Disc(SAFE),
        Outcome::Glide => Marker::Circle(SAFE),
        Outcome::PitchOscillation => Marker::Cross(OSCILLATION),
        Outcome::Flip => Marker::Cross(FLIP),
        Outcome::Crash => Marker::Cross(CRASH),
    }
}

/// `marker` at `at` on any drawing area, `r` px from its centre to its edge.
fn draw_marker<CT>(
    area: &DrawingArea<SVGBackend, CT>,
    at: CT::From,
    marker: Marker,
    r: i32,
) -> DrawResult
where
    CT: CoordTranslate,
    CT::From: Clone + 'static,
{
    let here = || EmptyElement::at(at.clone());
    match marker {
        Marker::Disc(c) => area.draw(&(here() + Circle::new((0, 0), r as u32, c.filled())))?,
        Marker::Circle(c) => area.draw(
            &(here()
                + Circle::new((0, 0), r as u32, WHITE.filled())
                + Circle::new((0, 0), (r - px(1)) as u32, c.stroke_width(upx(2)))),
        )?,
        Marker::Cross(c) => area.draw(
            &(here()
                + PathElement::new(vec![(-r, -r), (r, r)], c.stroke_width(upx(3)))
                + PathElement::new(vec![(-r, r), (r, -r)], c.stroke_width(upx(3)))),
        )?,
        Marker::Diamond(c) => {
            let d = r + px(3);
            let corners = vec![(0, -d), (d, 0), (0, d), (-d, 0)];
            let mut edge = corners.clone();
            edge.push((0, -d));
            area.draw(
                &(here()
                    + Polygon::new(corners, c.filled())
                    + PathElement::new(edge, INK.stroke_width(upx(1)))),
            )?
        }
        Marker::Ring(c) => {
            area.draw(&(here() + Circle::new((0, 0), r as u32, c.stroke_width(upx(2)))))?
        }
    }
    Ok(())
}

/// An axis range around grid values and `extra` points: half the smallest spacing of the
/// grid beyond its ends (a tenth of the span, or one unit, without a spacing). Returns the
/// range and the spacing.
fn grid_range(values: &[f64], extra: &[f64]) -> ((f64, f64), f64) {
    let mut sorted: Vec<f64> = values.iter().copied().filter(|v| v.is_finite()).collect();
    sorted.sort_by(f64::total_cmp);
    sorted.dedup_by(|a, b| (*a - *b).abs() <= 1e-9 * (1.0 + b.abs()));
    let (lo, hi) = bounds(sorted.iter().chain(extra).copied()).unwrap_or((0.0, 1.0));
    let spacing = sorted
        .windows(2)
        .map(|w| w[1] - w[0])
        .fold(f64::INFINITY, f64::min);
    let spacing = if spacing.is_finite() {
        spacing
    } else if hi > lo {
        0.1 * (hi - lo)
    } else {
        1.0
    };
    let pad = (0.5 * spacing).max(0.04 * (hi - lo));
    ((lo - pad, hi + pad), spacing)
}

/// Whether two grid values are the same.
fn same(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-6 * (1.0 + a.abs().max(b.abs()))
}

/// One entry of the safe-zone legend: its marker, its text and a grey second line.
type LegendEntry = (Marker, String, Option<String>);

/// The seed's safe-zone chart: every cell of `flight.safe_zone` a marker at its tail elevation
/// (x, deg) and flapping frequency (y, Hz), the safe outcomes circles (climb filled, glide
/// open, green) and the others crosses (pitch oscillation magenta, flip black, crash red).
/// The case the section flies is ringed when it lies on the grid, and the level-flight trim,
/// when found, is an orange diamond. The legend, to the right of the plot, names each outcome
/// that appears with its count, the example case and the trim.
pub fn safe_zone_chart(
    file: &str,
    title: &str,
    flight: &FreeFlight,
) -> Result<String, ReportError> {
    let cells = &flight.safe_zone;
    if cells.is_empty() {
        return Err(plot_error(file, "the safe-zone chart has no cells"));
    }
    let trim = match &flight.trim {
        Some(Ok(t)) if t.frequency_hz.is_finite() && t.tail_elevation_deg.is_finite() => Some(t),
        _ => None,
    };
    let case = &flight.case;
    let case_cell = cells.iter().find(|c| {
        same(c.frequency_hz, case.frequency_hz)
            && same(c.tail_elevation_deg, case.tail_elevation_deg)
    });
    let (frequencies, tails) = if flight.axes.0.is_empty() || flight.axes.1.is_empty() {
        (
            cells.iter().map(|c| c.frequency_hz).collect(),
            cells.iter().map(|c| c.tail_elevation_deg).collect(),
        )
    } else {
        (flight.axes.0.clone(), flight.axes.1.clone())
    };
    let extra = |v: Option<f64>| v.into_iter().collect::<Vec<f64>>();
    let (x, x_step) = grid_range(&tails, &extra(trim.map(|t| t.tail_elevation_deg)));
    let (y, y_step) = grid_range(&frequencies, &extra(trim.map(|t| t.frequency_hz)));

    let mut legend: Vec<LegendEntry> = Vec::new();
    for o in Outcome::ALL {
        let count = cells.iter().filter(|c| c.outcome == o).count();
        if count > 0 {
            let safety = if o.is_safe() { "safe" } else { "unsafe" };
            legend.push((
                outcome_marker(o),
                outcome_words(o),
                Some(format!(
                    "{safety}, {count} cell{}",
                    if count == 1 { "" } else { "s" }
                )),
            ));
        }
    }
    if let Some(cell) = case_cell {
        legend.push((
            Marker::Ring(INK),
            "example case".to_string(),
            Some(format!(
                "{} Hz, tail {}°: {}",
                num(cell.frequency_hz, 2),
                num(cell.tail_elevation_deg, 1),
                outcome_words(cell.outcome)
            )),
        ));
    }
    if let Some(t) = trim {
        legend.push((
            Marker::Diamond(TRIM),
            format!("level-flight trim at {} m/s", num(t.speed_m_s, 2)),
            Some(format!(
                "{} Hz, tail {}°, pitch {}°",
                num(t.frequency_hz, 2),
                num(t.tail_elevation_deg, 1),
                num(t.pitch_deg, 1)
            )),
        ));
    }
    let legend_width = legend
        .iter()
        .flat_map(|(_, a, b)| [Some(a), b.as_ref()])
        .flatten()
        .map(|t| text_width(t, 13.0))
        .max()
        .unwrap_or(0)
        + px(50)
        + 2 * LEGEND_GAP;

    let safe = cells.iter().filter(|c| c.outcome.is_safe()).count();
    let mut subtitle = format!(
        "{} flights, {safe} safe (climb or glide); flap {}° to {}°",
        cells.len(),
        num(flight.flap_range_deg.0, 1),
        num(flight.flap_range_deg.1, 1)
    );
    if matches!(flight.trim, Some(Err(_))) {
        subtitle.push_str("; no level-flight trim found");
    }
    render(file, (WIDTH, HEADER + CHART_HEIGHT + 10), |root| {
        let area = titled(root, title, &subtitle)?;
        let (w, _) = area.dim_in_pixel();
        let (plot, side) = area.split_horizontally(w as i32 - legend_width);
        let chart = linear_chart(
            &plot,
            (x, y),
            ("tail elevation (deg)", "flapping frequency (Hz)"),
            X_LABEL_AREA,
            tick,
        )?;
        let plotting = chart.plotting_area();
        let (pw, ph) = plotting.dim_in_pixel();
        let cell_px =
            (f64::from(pw) * x_step / (x.1 - x.0)).min(f64::from(ph) * y_step / (y.1 - y.0));
        let r = fpx((0.3 * cell_px / f64::from(FINE)).clamp(3.0, 9.0));
        for c in cells {
            let at = (c.tail_elevation_deg, c.frequency_hz);
            if at.0.is_finite() && at.1.is_finite() {
                draw_marker(plotting, at, outcome_marker(c.outcome), r)?;
            }
        }
        if let Some(c) = case_cell {
            draw_marker(
                plotting,
                (c.tail_elevation_deg, c.frequency_hz),
                Marker::Ring(INK),
                r + px(5),
            )?;
        }
        if let Some(t) = trim {
            draw_marker(
                plotting,
                (t.tail_elevation_deg, t.frequency_hz),
                Marker::Diamond(TRIM),
                r.min(px(6)),
            )?;
        }
        let side = side.margin(0, 0, LEGEND_GAP, 0);
        group(&side, "legend", || draw_legend(&side, &legend))
    })
}

/// The safe-zone legend in `area`, boxed: each entry's marker, text and grey second line.
fn draw_legend(area: &Area, entries: &[LegendEntry]) -> DrawResult {
    let (w, _) = area.dim_in_pixel();
    let lines: i32 = entries.iter().map(|e| 1 + i32::from(e.2.is_some())).sum();
    let height = lines * LEGEND_LINE + (entries.len() as i32 - 1) * px(8) + 2 * px(10);
    let right = w as i32 - px(1);
    area.draw(&PathElement::new(
        vec![(0, 0), (right, 0), (right, height), (0, height), (0, 0)],
        LIGHT_GREY.stroke_width(upx(1)),
    ))?;
    let mut y = px(10);
    for (marker, text, second) in entries {
        let at = (px(22), y + px(7));
        let r = if let Marker::Ring(_) = marker {
            px(9)
        } else {
            px(6)
        };
        draw_marker(area, at, *marker, r)?;
        area.draw(&Text::new(text.clone(), (px(42), y), font(13.0)))?;
        y += LEGEND_LINE;
        if let Some(second) = second {
            area.draw(&Text::new(
                second.clone(),
                (px(42), y),
                font(13.0).color(&GREY),
            ))?;
            y += LEGEND_LINE;
        }
        y += px(8);
    }
    Ok(())
}

// ----------------------------------------------------------------------------------------
// The trajectory

/// The spacing (s) of the fuselages along a flight of `duration` s: the shortest of 0.5, 1,
/// 2 and 5 times a power of ten, from [`FUSELAGE_SPACING_S`] up, that draws at most
/// [`MOST_FUSELAGES`] (the longest candidate when none does).
fn fuselage_spacing(duration: f64) -> f64 {
    let candidates = std::iter::once(FUSELAGE_SPACING_S)
        .chain((0..6).flat_map(|power| [1.0, 2.0, 5.0].map(|m| m * 10f64.powi(power))))
        .filter(|&s| s >= FUSELAGE_SPACING_S);
    let mut last = FUSELAGE_SPACING_S;
    for spacing in candidates {
        last = spacing;
        if duration / spacing < MOST_FUSELAGES {
            break;
        }
    }
    last
}

/// The first sample at or after each multiple of `spacing` s from the first sample's time.
fn every(samples: &[&FlightSample], spacing: f64) -> Vec<usize> {
    let t0 = samples.first().map_or(0.0, |s| s.time);
    let mut picked: Vec<usize> = Vec::new();
    let mut next = 0.0;
    for (i, s) in samples.iter().enumerate() {
        let since = s.time - t0 + 1e-9;
        if since >= next * spacing {
            picked.push(i);
            next = (since / spacing).floor() + 1.0;
        }
    }
    picked
}

/// Altitude against distance at equal scale (the shorter range padded): the path as a line,
/// the fuselage every 0.5 s (or more, to draw at most 40) as a short bar at its pitch with a
/// dot at the nose, the start marked, the ground where it is in view, and the ground contact
/// marked when the flight met it. The key is below the plot.
pub fn trajectory(file: &str, title: &str, case: &FlightCase) -> Result<String, ReportError> {
    let samples = drawable(case);
    if samples.len() < 2 {
        return Err(plot_error(
            file,
            "the flight has fewer than two drawable samples",
        ));
    }
    let path: Run = samples.iter().map(|s| (s.distance, s.altitude)).collect();
    let contact = case.run.ground_contact.filter(|t| t.is_finite());
    let contact_at = contact.and(samples.last().map(|s| (s.distance, s.altitude.max(0.0))));
    let ground = contact.map(|_| 0.0);
    let x = padded(bounds(path.iter().map(|p| p.0)), 0.04);
    let y = padded(bounds(path.iter().map(|p| p.1).chain(ground)), 0.08);
    let duration = samples[samples.len() - 1].time - samples[0].time;
    let spacing = fuselage_spacing(duration);
    let bodies = every(&samples, spacing);
    let mut key: Vec<(String, Swatch)> = vec![
        ("flown path".to_string(), Swatch::Line(PATH, 2)),
        (
            format!(
                "fuselage at its pitch every {} s (dot at the nose)",
                plain(spacing)
            ),
            Swatch::Line(INK, 3),
        ),
        (
            format!(
                "start, {} m/s at {}° pitch",
                num(samples[0].speed, 2),
                num(samples[0].pitch.to_degrees(), 1)
            ),
            Swatch::Mark(START),
        ),
    ];
    if let Some(t) = contact {
        key.push((
            format!("ground contact at {} s", num(t, 2)),
            Swatch::Mark(CONTACT),
        ));
    }
    let ground_at = key.len();
    key.push(("ground".to_string(), Swatch::Line(GROUND, 2)));
    let key_h = key_height(&key);
    let overhead = f64::from(HEADER + page(X_LABEL_AREA + key_h) + 10);
    let height = equal_height(x, y, overhead);
    let subtitle = format!("{}; equal scale", case_words(case));
    render(file, (WIDTH, height), |root| {
        let area = titled(root, title, &subtitle)?;
        let (_, h) = area.dim_in_pixel();
        let (plot, band) = area.split_vertically(h as i32 - key_h as i32);
        let (x, y, _) = equal_scale(plot.dim_in_pixel(), x, y);
        let mut chart = linear_chart(
            &plot,
            (x, y),
            ("distance (m)", "altitude (m)"),
            X_LABEL_AREA,
            tick,
        )?;
        let ground_shown = y.0 <= 0.0 && y.1 >= 0.0;
        if ground_shown {
            chart.draw_series([PathElement::new(
                vec![(x.0, 0.0), (x.1, 0.0)],
                GROUND.stroke_width(upx(2)),
            )])?;
        }
        chart.draw_series([PathElement::new(path.clone(), PATH.stroke_width(upx(2)))])?;
        let half = 0.5 * FUSELAGE_FRACTION * (x.1 - x.0);
        for &i in &bodies {
            let s = samples[i];
            let (sin, cos) = body_angle(s).sin_cos();
            let nose = (s.distance + half * cos, s.altitude + half * sin);
            let tail = (s.distance - half * cos, s.altitude - half * sin);
            chart.draw_series([PathElement::new(vec![tail, nose], INK.stroke_width(upx(3)))])?;
            chart.draw_series([
                EmptyElement::at(nose) + Circle::new((0, 0), upx(3), INK.filled())
            ])?;
        }
        square_mark(&mut chart, path[0], START, px(4))?;
        if let Some(at) = contact_at {
            square_mark(&mut chart, at, CONTACT, px(4))?;
        }
        let shown = if ground_shown {
            &key[..]
        } else {
            &key[..ground_at]
        };
        key_below(&band, shown)
    })
}

// ----------------------------------------------------------------------------------------
// The time history

/// `value` of every sample against time, broken where it jumps more than `jump` between
/// samples (a wrapped angle) or is not finite; runs of one point are dropped.
fn against_time(
    samples: &[&FlightSample],
    value: impl Fn(&FlightSample) -> f64,
    jump: f64,
) -> Vec<Run> {
    let mut runs: Vec<Run> = vec![Vec::new()];
    for s in samples {
        let p = (s.time, value(s));
        let Some(run) = runs.last_mut() else { continue };
        if !p.1.is_finite() {
            if !run.is_empty() {
                runs.push(Vec::new());
            }
            continue;
        }
        if run.last().is_some_and(|q| (p.1 - q.1).abs() > jump) {
            runs.push(vec![p]);
        } else {
            run.push(p);
        }
    }
    runs.retain(|r| r.len() > 1);
    runs
}

/// Runs drawn as lines.
fn lines(chart: &mut Chart<RangedCoordf64>, runs: &[Run], colour: RGBColor) -> DrawResult {
    chart.draw_series(
        runs.iter()
            .map(|r| PathElement::new(r.clone(), colour.stroke_width(upx(2)))),
    )?;
    Ok(())
}

/// A vertical dashed line at time `t` across `y`.
fn at_time(chart: &mut Chart<RangedCoordf64>, t: f64, y: (f64, f64)) -> DrawResult {
    chart.draw_series([DashedPathElement::new(
        vec![(t, y.0), (t, y.1)],
        px(5),
        px(3),
        CONTACT.stroke_width(upx(1)),
    )])?;
    Ok(())
}

/// Three panels sharing the time axis: airspeed (m/s); pitch and body angle of attack (deg,
/// each its colour, a key below the panel, the line broken where the angle wraps); altitude
/// (m). The ground contact, when the flight met the ground, is a dashed red line in every
/// panel.
pub fn time_history(file: &str, title: &str, case: &FlightCase) -> Result<String, ReportError> {
    let samples = drawable(case);
    if samples.len() < 2 {
        return Err(plot_error(
            file,
            "the flight has fewer than two drawable samples",
        ));
    }
    let speed = against_time(&samples, |s| s.speed, f64::INFINITY);
    let pitch = against_time(&samples, |s| s.pitch.to_degrees(), WRAP_DEG);
    let alpha = against_time(&samples, |s| s.alpha.to_degrees(), WRAP_DEG);
    let altitude = against_time(&samples, |s| s.altitude, f64::INFINITY);
    let contact = case.run.ground_contact.filter(|t| t.is_finite());
    let values = |runs: &[&Vec<Run>]| {
        bounds(
            runs.iter()
                .flat_map(|r| r.iter().flatten().map(|p| p.1))
                .collect::<Vec<_>>(),
        )
    };
    let speed_y = padded(values(&[&speed]), 0.08);
    let angle_y = padded(values(&[&pitch, &alpha]), 0.08);
    let altitude_y = padded(
        bounds(
            altitude
                .iter()
                .flatten()
                .map(|p| p.1)
                .chain(contact.map(|_| 0.0)),
        ),
        0.08,
    );
    let x = (samples[0].time, samples[samples.len() - 1].time);
    let x = if x.1 > x.0 { x } else { (x.0, x.0 + 1.0) };
    let mut key: Vec<(String, Swatch)> = vec![
        ("pitch θ".to_string(), Swatch::Line(PITCH, 2)),
        (
            "angle of attack α (body, atan2(w, u))".to_string(),
            Swatch::Line(ALPHA, 2),
        ),
    ];
    if let Some(t) = contact {
        key.push((
            format!("ground contact at {} s", num(t, 2)),
            Swatch::Dashed(CONTACT),
        ));
    }
    let key_h = key_height(&key);
    let height = HEADER + SPEED_PANEL + ANGLE_PANEL + page(key_h) + ALTITUDE_PANEL + 10;
    let subtitle = case_words(case);
    render(file, (WIDTH, height), |root| {
        let area = titled(root, title, &subtitle)?;
        let (upper, rest) = area.split_vertically(upx(SPEED_PANEL) as i32);
        let (middle, rest) = rest.split_vertically(upx(ANGLE_PANEL) as i32);
        let (band, lower) = rest.split_vertically(key_h as i32);
        let upper_axis = X_LABEL_AREA - upx(15);

        let mut chart = linear_chart(
            &upper,
            (x, speed_y),
            ("", "airspeed (m/s)"),
            upper_axis,
            tick,
        )?;
        lines(&mut chart, &speed, INK)?;
        if let Some(t) = contact {
            at_time(&mut chart, t, speed_y)?;
        }

        let mut chart = linear_chart(&middle, (x, angle_y), ("", "angle (deg)"), upper_axis, tick)?;
        if angle_y.0 < 0.0 && angle_y.1 > 0.0 {
            chart.draw_series([PathElement::new(
                vec![(x.0, 0.0), (x.1, 0.0)],
                GREY.stroke_width(upx(1)),
            )])?;
        }
        lines(&mut chart, &alpha, ALPHA)?;
        lines(&mut chart, &pitch, PITCH)?;
        if let Some(t) = contact {
            at_time(&mut chart, t, angle_y)?;
        }
        key_below(&band, &key)?;

        let mut chart = linear_chart(
            &lower,
            (x, altitude_y),
            ("time (s)", "altitude (m)"),
            X_LABEL_AREA,
            tick,
        )?;
        if altitude_y.0 <= 0.0 && altitude_y.1 >= 0.0 {
            chart.draw_series([PathElement::new(
                vec![(x.0, 0.0), (x.1, 0.0)],
                GROUND.stroke_width(upx(2)),
            )])?;
        }
        lines(&mut chart, &altitude, INK)?;
        if let Some(t) = contact {
            at_time(&mut chart, t, altitude_y)?;
        }
        Ok(())
    })
}

// ----------------------------------------------------------------------------------------
// The side-view animation

/// The indices of `most` of `n` items (all of them when there are fewer), spread evenly from
/// the first to the last.
fn strided(n: usize, most: usize) -> Vec<usize> {
    let m = n.min(most.max(2));
    if m < 2 {
        return (0..n).collect();
    }
    (0..m)
        .map(|k| (k * (n - 1) + (m - 1) / 2) / (m - 1))
        .collect()
}

/// Where the animation's drawing lies on the page.
struct View {
    /// Page position of the view's left and top edges, px.
    left: f64,
    top: f64,
    /// Width and height of the view, px.
    width: f64,
    height: f64,
    /// Distance at the left edge and altitude at the top edge, m.
    x0: f64,
    y0: f64,
    /// px per m.
    scale: f64,
}

impl View {
    /// The view of `x` by `y` (m) across the page at one scale, `margin` px kept free inside
    /// its edges.
    fn of(x: (f64, f64), y: (f64, f64), margin: f64) -> View {
        let width = PAGE_WIDTH - 2.0 * PAGE_SIDE;
        let (w_m, h_m) = ((x.1 - x.0).max(1e-6), (y.1 - y.0).max(1e-6));
        let scale = ((width - 2.0 * margin) / w_m).min((MAX_VIEW_HEIGHT - 2.0 * margin) / h_m);
        let height = (h_m * scale + 2.0 * margin).max(MIN_VIEW_HEIGHT);
        View {
            left: PAGE_SIDE,
            top: ANIMATION_HEADER,
            width,
            height,
            x0: 0.5 * (x.0 + x.1) - 0.5 * width / scale,
            y0: 0.5 * (y.0 + y.1) + 0.5 * height / scale,
            scale,
        }
    }

    /// The page position of a point (distance, altitude), px.
    fn page(&self, (x, y): (f64, f64)) -> (f64, f64) {
        (
            self.left + self.scale * (x - self.x0),
            self.top + self.scale * (self.y0 - y),
        )
    }

    /// Whether altitude `y` is inside the view.
    fn shows_altitude(&self, y: f64) -> bool {
        y <= self.y0 && y >= self.y0 - self.height / self.scale
    }
}

/// A point of the page, two decimals.
fn xy((x, y): (f64, f64)) -> String {
    format!("{},{}", num(x, 2), num(y, 2))
}

/// An animated (SMIL, looping) side view of the flight in real time: the fuselage a bar
/// 0.32 m long at the drawing's scale (longer where that would be too small to see, as the
/// caption says), a dot at its nose, moving along the path at its pitch, the flown path faint
/// behind it and the ground where it is in view. At most 400 samples are keyframes. Below the
/// view: the flight's progress, a clock with the airspeed, altitude and pitch of the frame
/// shown, and a scale bar in metres.
pub fn side_view_animation(
    file: &str,
    title: &str,
    case: &FlightCase,
) -> Result<String, ReportError> {
    let samples = drawable(case);
    let duration = match (samples.first(), samples.last()) {
        (Some(a), Some(b)) => b.time - a.time,
        _ => 0.0,
    };
    if samples.len() < 2 || duration <= 0.0 {
        return Err(plot_error(
            file,
            "the flight has fewer than two drawable samples",
        ));
    }
    let mut out = String::new();
    write_animation(&mut out, title, case, &samples)
        .map_err(|e| plot_error(file, &e.to_string()))?;
    Ok(out)
}

/// The animated SVG of [`side_view_animation`] into `out`, from its drawable `samples` (at
/// least two, spanning some time).
fn write_animation(
    out: &mut String,
    title: &str,
    case: &FlightCase,
    samples: &[&FlightSample],
) -> std::fmt::Result {
    let (t0, t1) = (samples[0].time, samples[samples.len() - 1].time);
    let duration = t1 - t0;
    let x = padded(bounds(samples.iter().map(|s| s.distance)), 0.03);
    let y = padded(bounds(samples.iter().map(|s| s.altitude)), 0.05);
    // The fuselage's half length at the first pass's scale keeps it inside the view.
    let first = View::of(x, y, 10.0);
    let half_px = 0.5 * (FUSELAGE_M * first.scale).max(MIN_FUSELAGE_PX);
    let view = View::of(x, y, 10.0 + half_px);
    let fuselage_px = (FUSELAGE_M * view.scale).max(MIN_FUSELAGE_PX);
    let to_scale = FUSELAGE_M * view.scale >= MIN_FUSELAGE_PX;
    let footer_top = view.top + view.height + 14.0;
    let height = footer_top + 48.0;

    let frames: Vec<&FlightSample> = strided(samples.len(), MAX_FRAMES)
        .into_iter()
        .map(|i| samples[i])
        .collect();
    let times: Vec<f64> = frames
        .iter()
        .map(|s| ((s.time - t0) / duration).clamp(0.0, 1.0))
        .collect();
    let dur = format!("{}s", plain((duration * 1e3).round() / 1e3));
    let key_times = key_times(&times, 5);
    let animate =
        |attribute: &str, values: String| animate_element(attribute, &dur, &key_times, &values);
    // Tail and nose of the fuselage on the page.
    let ends = |s: &FlightSample| {
        let (cx, cy) = view.page((s.distance, s.altitude));
        let (sin, cos) = body_angle(s).sin_cos();
        let h = 0.5 * fuselage_px;
        ((cx - h * cos, cy + h * sin), (cx + h * cos, cy - h * sin))
    };
    let size = if to_scale {
        format!("fuselage {} m to scale", num(FUSELAGE_M, 2))
    } else {
        format!(
            "fuselage drawn {} px long ({} m would be {} px)",
            num(fuselage_px, 0),
            num(FUSELAGE_M, 2),
            num(FUSELAGE_M * view.scale, 1)
        )
    };
    let about = case_words(case);
    let caption = format!(
        "{} s of flight in real time, looping; {size}; faint: the flown path",
        num(duration, 2)
    );
    let (ink, grey, light) = (hex(INK), hex(GREY), hex(LIGHT_GREY));
    svg_head(
        out,
        (PAGE_WIDTH, height),
        title,
        &format!("{title}: {about}; {caption}"),
        &[(&about, 47), (&caption, 65)],
    )?;
    writeln!(
        out,
        r#"<rect x="{}" y="{}" width="{}" height="{}" fill="none" stroke="{light}" stroke-width="1"/>"#,
        num(view.left, 1),
        num(view.top, 1),
        num(view.width, 1),
        num(view.height, 1)
    )?;
    if view.shows_altitude(0.0) {
        let (_, gy) = view.page((0.0, 0.0));
        writeln!(
            out,
            r#"<line class="ground" x1="{}" y1="{gy}" x2="{}" y2="{gy}" stroke="{}" stroke-width="2"/>"#,
            num(view.left, 1),
            num(view.left + view.width, 1),
            hex(GROUND),
            gy = num(gy, 2)
        )?;
        writeln!(
            out,
            r#"<text x="{}" y="{}" font-family="sans-serif" font-size="13" fill="{}">ground</text>"#,
            num(view.left + 6.0, 1),
            num(gy - 5.0, 2),
            hex(GROUND)
        )?;
    }
    let path = strided(samples.len(), MAX_PATH_POINTS)
        .into_iter()
        .map(|i| xy(view.page((samples[i].distance, samples[i].altitude))))
        .collect::<Vec<_>>()
        .join(" ");
    writeln!(
        out,
        r#"<polyline class="path" points="{path}" fill="none" stroke="{}" stroke-opacity="0.4" stroke-width="1.5"/>"#,
        hex(PATH)
    )?;
    let (tail, nose) = ends(frames[0]);
    let fuselage = frames
        .iter()
        .map(|s| {
            let (a, b) = ends(s);
            format!("{} {}", xy(a), xy(b))
        })
        .collect::<Vec<_>>()
        .join(";");
    writeln!(
        out,
        r#"<polyline class="fuselage" points="{} {}" fill="none" stroke="{ink}" stroke-width="4" stroke-linecap="round">"#,
        xy(tail),
        xy(nose)
    )?;
    writeln!(out, "{}", animate("points", fuselage))?;
    writeln!(out, "</polyline>")?;
    let coordinate = |axis: usize| {
        frames
            .iter()
            .map(|s| {
                let (_, n) = ends(s);
                num(if axis == 0 { n.0 } else { n.1 }, 2)
            })
            .collect::<Vec<_>>()
            .join(";")
    };
    writeln!(
        out,
        r##"<circle class="nose" cx="{}" cy="{}" r="3.5" fill="{ink}" stroke="#FFFFFF" stroke-width="1">"##,
        num(nose.0, 2),
        num(nose.1, 2)
    )?;
    writeln!(out, "{}", animate("cx", coordinate(0)))?;
    writeln!(out, "{}", animate("cy", coordinate(1)))?;
    writeln!(out, "</circle>")?;

    // The flight's progress.
    progress_bar(out, (view.left, footer_top), view.width, &dur, &grey)?;
    // The clock: one text per reading, shown from halfway after the reading before to
    // halfway before the next.
    let text_y = footer_top + 27.0;
    let readings: Vec<usize> = strided(frames.len(), MAX_CLOCK);
    for (k, &i) in readings.iter().enumerate() {
        let s = frames[i];
        let text = format!(
            "t = {} s, airspeed {} m/s, altitude {} m, pitch {}°",
            num(s.time, 2),
            num(s.speed, 2),
            num(s.altitude, 2),
            num(s.pitch.to_degrees(), 1)
        );
        let reading = |j: Option<usize>| j.and_then(|j| readings.get(j)).map(|&r| times[r]);
        write_reading(
            out,
            ("clock", &text),
            (view.left, text_y),
            &dur,
            (reading(k.checked_sub(1)), times[i], reading(Some(k + 1))),
        )?;
    }
    // The scale bar, at the right: from 1 cm up.
    let bar_m = scale_bar_length(0.2 * view.width / view.scale, -2, 0.01);
    let label = format!(
        "{} m",
        num(bar_m, (-bar_m.log10().floor()).max(0.0) as usize)
    );
    write_scale_bar(
        out,
        (view.left + view.width, text_y),
        bar_m * view.scale,
        2,
        &label,
    )?;
    writeln!(out, "</svg>")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dynamics::free_flight::outcome::Verdict;
    use crate::dynamics::free_flight::trim::Trim;
    use crate::dynamics::free_flight::{FlightRun, FlightState, Loads};
    use crate::evaluate::free_flight::SafeZoneCell;
    use crate::report::tests::{assert_svg, texts};
    use nalgebra::{UnitQuaternion, Vector3};
    use std::f64::consts::TAU;

    /// One sample at `t` s of a flight at `speed` m/s, nose `pitch` rad up, `alpha` rad
    /// angle of attack.
    fn sample(
        t: f64,
        (distance, altitude): (f64, f64),
        speed: f64,
        pitch: f64,
        alpha: f64,
    ) -> FlightSample {
        let path_angle = pitch - alpha;
        FlightSample {
            time: t,
            distance,
            lateral: 0.0,
            altitude,
            speed,
            climb_rate: speed * path_angle.sin(),
            path_angle,
            alpha,
            sideslip: 0.0,
            roll: 0.0,
            pitch,
            yaw: 0.0,
            upside_down: false,
            flap: 0.5 * (TAU * 8.0 * t).sin(),
            tip_pitch: 0.1,
            loads: Loads::default(),
            state: FlightState {
                position: Vector3::new(distance, 0.0, -altitude),
                velocity: Vector3::new(speed * alpha.cos(), 0.0, speed * alpha.sin()),
                attitude: UnitQuaternion::from_euler_angles(0.0, pitch, 0.0),
                rate: Vector3::zeros(),
            },
        }
    }

    /// A flight of `duration` s sampled every 20 ms: a phugoid climbing slowly, or, when
    /// `crash`, a dive that meets the ground; its angle of attack wraps once when it crashes.
    fn case(duration: f64, crash: bool) -> FlightCase {
        let n = (duration / 0.02).round() as usize;
        let mut samples = Vec::new();
        let mut contact = None;
        for k in 0..=n {
            let t = 0.02 * k as f64;
            let (altitude, pitch, alpha) = if crash {
                (6.0 - 0.35 * t * t, -0.15 * t, 0.1 + 0.9 * t)
            } else {
                (
                    6.0 + 0.15 * t + 0.6 * (TAU * 0.3 * t).sin(),
                    0.25 * (TAU * 0.3 * t).cos() + 0.05,
                    0.12 + 0.04 * (TAU * 0.3 * t).sin(),
                )
            };
            let alpha = (alpha + std::f64::consts::PI).rem_euclid(TAU) - std::f64::consts::PI;
            if altitude <= 0.0 {
                contact = Some(t);
                samples.push(sample(t, (4.5 * t, 0.0), 6.0, pitch, alpha));
                break;
            }
            samples.push(sample(
                t,
                (4.5 * t, altitude),
                4.5 + 0.3 * (TAU * 0.3 * t).sin(),
                pitch,
                alpha,
            ));
        }
        let final_state = samples.last().map(|s| s.state).unwrap();
        let outcome = if crash {
            Outcome::Crash
        } else {
            Outcome::Climb
        };
        FlightCase {
            frequency_hz: 8.0,
            tail_elevation_deg: 10.0,
            run: FlightRun {
                samples,
                ground_contact: contact,
                final_state,
            },
            verdict: Verdict {
                outcome,
                reason: if crash {
                    format!("met the ground at {:.2} s", contact.unwrap_or(0.0))
                } else {
                    "climbs at 0.15 m/s".to_string()
                },
                mean_climb_rate: 0.15,
                mean_path_angle: 0.03,
                pitch_swing: 0.5,
            },
        }
    }

    /// A chart of 5 frequencies by 7 tail elevations showing every outcome, the case at
    /// (8 Hz, 10 deg) on its grid and a trim between its points.
    fn flight() -> FreeFlight {
        let frequencies = vec![4.0, 6.0, 8.0, 10.0, 12.0];
        let tails = vec![-10.0, -5.0, 0.0, 5.0, 10.0, 15.0, 20.0];
        let mut safe_zone = Vec::new();
        for &f in &frequencies {
            for &e in &tails {
                let outcome = if f <= 4.0 {
                    Outcome::Crash
                } else if e <= -10.0 {
                    Outcome::Flip
                } else if e >= 20.0 {
                    Outcome::PitchOscillation
                } else if f >= 8.0 {
                    Outcome::Climb
                } else {
                    Outcome::Glide
                };
                safe_zone.push(SafeZoneCell {
                    frequency_hz: f,
                    tail_elevation_deg: e,
                    outcome,
                    reason: outcome.name().to_string(),
                    final_speed_m_s: 4.0,
                    mean_climb_rate_m_s: 0.1,
                });
            }
        }
        FreeFlight {
            case: case(8.0, false),
            trim: Some(Ok(Trim {
                speed_m_s: 4.5,
                frequency_hz: 7.1,
                tail_elevation_deg: 7.4,
                pitch_deg: 6.2,
                residual: [0.0; 3],
                wing_force_n: [0.1, -3.8],
                tail_force_n: [0.0, -0.05],
                modes: Vec::new(),
            })),
            safe_zone,
            axes: (frequencies, tails),
            flap_range_deg: (-6.2, 55.34),
        }
    }

    /// Well formed, free of non-finite numbers and of tick labels written as a negative zero,
    /// naming its title and every one of `labels`; written to `$FLAPSYNTH_PLOT_DIR` when that
    /// is set, to be looked at.
    fn check(svg: &str, file: &str, title: &str, labels: &[&str]) {
        assert_svg(svg, file);
        for text in std::iter::once(&title).chain(labels) {
            assert!(svg.contains(text), "{file}: {text}");
        }
        for t in texts(svg) {
            let negative_zero = t.starts_with('-') && t.parse::<f64>().is_ok_and(|v| v == 0.0);
            assert!(!negative_zero, "{file}: {t}");
        }
        if let Some(dir) = std::env::var_os("FLAPSYNTH_PLOT_DIR") {
            std::fs::write(std::path::Path::new(&dir).join(file), svg).unwrap();
        }
    }

    #[test]
    fn the_safe_zone_chart_marks_every_outcome_the_case_and_the_trim() {
        let f = flight();
        let svg = safe_zone_chart("safe_zone.svg", "bird: safe zone", &f).unwrap();
        check(
            &svg,
            "safe_zone.svg",
            "bird: safe zone",
            &[
                "tail elevation (deg)",
                "flapping frequency (Hz)",
                "climb",
                "glide",
                "pitch oscillation",
                "flip",
                "crash",
                "example case",
                "level-flight trim at 4.50 m/s",
                "safe, 15 cells",
            ],
        );
        // Off the grid, the case is not ringed; without a trim, none is named.
        let mut off = f.clone();
        off.case.frequency_hz = 9.0;
        off.trim = Some(Err("no root".to_string()));
        off.safe_zone.retain(|c| c.outcome != Outcome::Flip);
        let svg = safe_zone_chart("safe_zone_off.svg", "off grid", &off).unwrap();
        check(&svg, "safe_zone_off.svg", "off grid", &[]);
        assert!(!svg.contains("example case") && !svg.contains("level-flight trim at"));
        assert!(
            svg.contains("no level-flight trim found") && !texts(&svg).iter().any(|t| t == "flip")
        );
        let mut empty = f;
        empty.safe_zone.clear();
        assert!(safe_zone_chart("empty.svg", "empty", &empty).is_err());
    }

    #[test]
    fn the_trajectory_draws_the_fuselage_along_the_path_at_equal_scale() {
        let climb = case(8.0, false);
        let svg = trajectory("trajectory.svg", "bird: trajectory", &climb).unwrap();
        check(
            &svg,
            "trajectory.svg",
            "bird: trajectory",
            &[
                "distance (m)",
                "altitude (m)",
                "flown path",
                "every 0.5 s",
                "start, ",
            ],
        );
        assert!(!svg.contains("ground contact"));
        let crash = case(8.0, true);
        let svg = trajectory("trajectory_crash.svg", "bird: crash", &crash).unwrap();
        check(&svg, "trajectory_crash.svg", "bird: crash", &[]);
        assert!(svg.contains("ground contact at") && texts(&svg).iter().any(|t| t == "ground"));
        let long = case(60.0, false);
        let svg = trajectory("trajectory_long.svg", "long", &long).unwrap();
        assert!(svg.contains("every 2 s"), "at most 40 fuselages");
        assert_eq!(fuselage_spacing(8.0), 0.5);
        assert_eq!(every(&drawable(&climb), 0.5).len(), 17);
        assert_eq!(every(&drawable(&long), fuselage_spacing(60.0)).len(), 31);
        assert_eq!(fuselage_spacing(25.0), 1.0);
        let mut short = climb;
        short.run.samples.truncate(1);
        assert!(trajectory("short.svg", "short", &short).is_err());
    }

    #[test]
    fn the_time_history_stacks_three_panels_on_one_time_axis() {
        let climb = case(8.0, false);
        let svg = time_history("time_history.svg", "bird: time history", &climb).unwrap();
        check(
            &svg,
            "time_history.svg",
            "bird: time history",
            &[
                "airspeed (m/s)",
                "angle (deg)",
                "altitude (m)",
                "time (s)",
                "pitch θ",
                "angle of attack α",
            ],
        );
        let crash = case(8.0, true);
        let svg = time_history("time_history_crash.svg", "bird: crash", &crash).unwrap();
        check(&svg, "time_history_crash.svg", "bird: crash", &[]);
        assert!(svg.contains("ground contact at"));
        // The wrapped angle of attack breaks its line instead of crossing the panel.
        let runs = against_time(&drawable(&crash), |s| s.alpha.to_degrees(), WRAP_DEG);
        assert!(runs.len() >= 2);
        assert!(runs
            .iter()
            .all(|r| r.windows(2).all(|w| (w[1].1 - w[0].1).abs() <= WRAP_DEG)));
    }

    #[test]
    fn the_animation_moves_the_fuselage_in_real_time() {
        let climb = case(8.0, false);
        let svg = side_view_animation("side_view.svg", "bird: side view", &climb).unwrap();
        check(&svg, "side_view.svg", "bird: side view", &[]);
        assert!(svg.contains("dur=\"8s\""));
        assert!(svg.contains("fuselage 0.32 m to scale") || svg.contains("fuselage drawn"));
        assert!(svg.contains("t = 0.00 s, airspeed") && svg.contains(" m</text>"));
        assert_eq!(svg.matches("<animate attributeName=\"points\"").count(), 1);
        let keyframes = |svg: &str| {
            let at = svg.find("attributeName=\"points\"").unwrap();
            let values = &svg[at..];
            let start = values.find("values=\"").unwrap() + 8;
            values[start..]
                .split('"')
                .next()
                .unwrap()
                .split(';')
                .count()
        };
        assert_eq!(keyframes(&svg), MAX_FRAMES, "400 of 401 samples");
        assert_eq!(svg.matches("class=\"clock\"").count(), MAX_CLOCK);
        let long = case(60.0, false);
        let svg = side_view_animation("side_view_long.svg", "long", &long).unwrap();
        assert_eq!(keyframes(&svg), MAX_FRAMES);
        assert!(
            svg.contains("dur=\"60s\"") && svg.len() < 400_000,
            "{}",
            svg.len()
        );
        let crash = case(8.0, true);
        let svg = side_view_animation("side_view_crash.svg", "bird: crash", &crash).unwrap();
        check(&svg, "side_view_crash.svg", "bird: crash", &[]);
        assert!(svg.contains("class=\"ground\""));
    }

    #[test]
    fn helpers_pick_evenly_and_write_no_negative_zero() {
        assert_eq!(strided(10, 4), vec![0, 3, 6, 9]);
        assert_eq!(strided(5, 400), vec![0, 1, 2, 3, 4]);
        assert_eq!(strided(11, 4), vec![0, 3, 7, 10]);
        assert_eq!(strided(1, 400), vec![0]);
        assert_eq!(tick(-1e-12, 10.0), "0");
        assert_eq!(scale_bar_length(3.0, -2, 0.01), 2.0);
        assert_eq!(scale_bar_length(0.3, -2, 0.01), 0.2);
        let ((lo, hi), step) = grid_range(&[0.0, 5.0, 10.0], &[12.0]);
        assert_eq!((lo, hi, step), (-2.5, 14.5, 5.0));
    }
}
