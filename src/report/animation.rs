//! `animation.svg`: any [`Mechanism`] moving through one cycle, as an SVG that plays in a
//! browser without script (SMIL `<animate>` elements, repeated indefinitely).
//!
//! The writer knows nothing of a particular mechanism: it takes the mechanism (for its point
//! names, placements and links), the positions of every point at frames of the cycle with the
//! fraction of the cycle at which each falls, the links to draw in their colours, the points
//! whose paths are drawn faintly, and the cycle's period. Each moving link is one `<polygon>`
//! (three or more points) or `<polyline>` (two) whose `points` attribute is animated; each
//! moving joint is a `<circle>` whose `cx` and `cy` are animated; links and joints fixed to the
//! ground are drawn still. Coordinates inside the drawing group are millimetres, y up (the
//! group's transform maps them to the page at equal scale), so the animated values read back
//! as positions in mm. A frame with a coordinate that is not finite is skipped: the values keep
//! their times through `keyTimes`. A cycle shorter than [`MIN_PLAYED_PERIOD_S`] plays slowed
//! down to that length, as the caption and `<title>` say.

use super::plot::{animate_element, escape, key_times, outline, progress_bar, svg_head};
use crate::linkage::{Mechanism, Placement, PointId, Vec2};
use std::fmt::Write;

/// Frames per cycle, at most.
pub const FRAMES: usize = 72;
/// Shortest time one cycle takes on screen, s.
pub const MIN_PLAYED_PERIOD_S: f64 = 2.0;

const WIDTH: f64 = 900.0;
const HEADER: f64 = 62.0;
const FOOTER: f64 = 34.0;
const SIDE: f64 = 20.0;

/// The faint path of one point over the cycle (m), closed.
#[derive(Debug, Clone, PartialEq)]
pub struct Trace {
    /// The point.
    pub point: PointId,
    /// Its path.
    pub runs: Vec<Vec<Vec2>>,
    /// SVG colour of the path ("#8C32AA").
    pub colour: String,
}

/// What to animate.
#[derive(Debug, Clone, Copy)]
pub struct Animation<'a> {
    /// The title line.
    pub title: &'a str,
    /// The mechanism.
    pub mechanism: &'a Mechanism,
    /// Positions (m) of every point at each frame, the first at the start of the cycle;
    /// `None` where the mechanism cannot be placed.
    pub frames: &'a [Option<Vec<Vec2>>],
    /// The fraction of the cycle (0 to 1) at which each frame falls, increasing.
    pub times: &'a [f64],
    /// The links to draw: (index into [`Mechanism::links`], SVG colour).
    pub links: &'a [(usize, String)],
    /// Paths drawn faintly behind the mechanism, labelled with their point's name.
    pub traces: &'a [Trace],
    /// The cycle's real period, s.
    pub period_s: f64,
}

/// How long one cycle takes on screen, s: the real period, or [`MIN_PLAYED_PERIOD_S`] when
/// that is shorter (or not a positive number).
pub fn played_period(period_s: f64) -> f64 {
    if period_s.is_finite() && period_s >= MIN_PLAYED_PERIOD_S {
        period_s
    } else {
        MIN_PLAYED_PERIOD_S
    }
}

fn finite(points: &[Vec2]) -> bool {
    points.iter().all(|p| p.x.is_finite() && p.y.is_finite())
}

/// A number for the SVG: fixed decimals, no "-0".
fn f(value: f64, decimals: usize) -> String {
    let s = format!("{value:.decimals$}");
    if s.starts_with('-') && s[1..].chars().all(|c| c == '0' || c == '.') {
        s[1..].to_string()
    } else {
        s
    }
}

/// A duration or factor as short as it reads ("2", "0.25").
fn short(value: f64) -> String {
    let s = format!("{value:.3}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s.is_empty() || s == "-" {
        "0".into()
    } else {
        s.to_string()
    }
}

/// A coordinate in mm.
fn mm(value: f64) -> String {
    f(value * 1e3, 3)
}

/// The caption: the cycle's real length and how it plays.
pub fn caption(period_s: f64) -> String {
    let played = played_period(period_s);
    let real = if period_s.is_finite() && period_s > 0.0 {
        format!(
            "one cycle lasts {} s ({} Hz)",
            short(period_s),
            short(1.0 / period_s)
        )
    } else {
        "one cycle".to_string()
    };
    if period_s.is_finite() && period_s >= MIN_PLAYED_PERIOD_S {
        format!("{real}, shown in real time")
    } else if period_s.is_finite() && period_s > 0.0 {
        format!(
            "{real}, shown {}x slower: {} s per cycle",
            short(played / period_s),
            short(played)
        )
    } else {
        format!("{real}, shown at {} s per cycle", short(played))
    }
}

/// The animated SVG.
pub fn svg(a: &Animation) -> String {
    let mut out = String::new();
    // Writing to a String cannot fail.
    let _ = write_svg(&mut out, a);
    out
}

fn write_svg(out: &mut String, a: &Animation) -> std::fmt::Result {
    let m = a.mechanism;
    let n = m.point_count();
    let count = a.frames.len();
    let kept: Vec<(usize, &[Vec2])> = a
        .frames
        .iter()
        .enumerate()
        .filter_map(|(k, p)| {
            let p = p.as_deref()?;
            (p.len() == n && finite(p)).then_some((k, p))
        })
        .collect();
    let fixed = |i: usize| matches!(m.placements().get(i), Some(Placement::Fixed(_)));
    let names: Vec<&str> = a
        .traces
        .iter()
        .filter(|t| t.point.0 < n)
        .map(|t| m.name(t.point))
        .collect();
    let mut caption = caption(a.period_s);
    if !names.is_empty() {
        write!(caption, "; faint: paths of {}", names.join(", "))?;
    }
    let dur = format!("{}s", short(played_period(a.period_s)));

    // Extent (m) of every frame and path; equal scale.
    let mut lo = Vec2::new(f64::INFINITY, f64::INFINITY);
    let mut hi = Vec2::new(f64::NEG_INFINITY, f64::NEG_INFINITY);
    let traced = a.traces.iter().flat_map(|t| t.runs.iter().flatten());
    for p in kept
        .iter()
        .flat_map(|(_, p)| p.iter())
        .chain(traced)
        .filter(|p| p.x.is_finite() && p.y.is_finite())
    {
        lo = lo.inf(p);
        hi = hi.sup(p);
    }
    if !(lo.x.is_finite() && hi.x.is_finite()) {
        lo = Vec2::new(-0.05, -0.05);
        hi = Vec2::new(0.05, 0.05);
    }
    let span = (hi - lo).max().max(1e-6);
    let pad = 0.08 * span;
    let (lo, hi) = (lo - Vec2::new(pad, pad), hi + Vec2::new(pad, pad));
    let (w_m, h_m) = ((hi.x - lo.x).max(1e-6), (hi.y - lo.y).max(1e-6));
    let plot_w = WIDTH - 2.0 * SIDE;
    let plot_h = (plot_w * h_m / w_m).clamp(260.0, 1000.0);
    let height = HEADER + plot_h + FOOTER;
    // px per m, and the page position of (0, 0).
    let scale = (plot_w / w_m).min(plot_h / h_m);
    let ox = SIDE + 0.5 * plot_w - scale * 0.5 * (lo.x + hi.x);
    let oy = HEADER + 0.5 * plot_h + scale * 0.5 * (lo.y + hi.y);
    let s_mm = scale * 1e-3; // px per mm
    let px = |p: f64| f(p / s_mm, 3); // a length of p px, in mm
    let page = |p: &Vec2| (ox + scale * p.x, oy - scale * p.y);

    svg_head(
        out,
        (WIDTH, height),
        a.title,
        &format!("{}: {caption}", a.title),
        &[(&caption, 48)],
    )?;
    if kept.is_empty() {
        writeln!(
            out,
            r##"<text x="{}" y="{}" font-family="sans-serif" font-size="15" text-anchor="middle" fill="#1E1E1E">the mechanism cannot be assembled at any frame</text>"##,
            f(WIDTH / 2.0, 1),
            f(HEADER + 0.5 * plot_h, 1)
        )?;
        return writeln!(out, "</svg>");
    }

    // Times of the values: each kept frame at its own time, the first held from 0, and the
    // cycle closed at 1 by the first frame again (or the last held, if frame 0 is missing).
    let mut times: Vec<f64> = kept
        .iter()
        .map(|&(k, _)| a.times.get(k).copied().unwrap_or(k as f64 / count as f64))
        .collect();
    times[0] = 0.0;
    let closing = if kept[0].0 == 0 {
        kept[0].1
    } else {
        kept[kept.len() - 1].1
    };
    let frames: Vec<&[Vec2]> = kept
        .iter()
        .map(|&(_, p)| p)
        .chain(std::iter::once(closing))
        .collect();
    times.push(1.0);
    let key_times = key_times(&times, 6);
    let animate =
        |attribute: &str, values: String| animate_element(attribute, &dur, &key_times, &values);
    let points_of = |frame: &[Vec2], ids: &[PointId]| {
        ids.iter()
            .map(|id| format!("{},{}", mm(frame[id.0].x), mm(frame[id.0].y)))
            .collect::<Vec<_>>()
            .join(" ")
    };

    writeln!(
        out,
        r#"<g id="mechanism" transform="matrix({} 0 0 {} {} {})" stroke-linejoin="round" stroke-linecap="round">"#,
        f(s_mm, 6),
        f(-s_mm, 6),
        f(ox, 3),
        f(oy, 3)
    )?;
    // Faint paths.
    for trace in a.traces {
        if trace.point.0 >= n {
            continue;
        }
        let colour = escape(&trace.colour);
        for run in trace
            .runs
            .iter()
            .filter(|r| r.len() > 1 && r.iter().all(|p| p.x.is_finite() && p.y.is_finite()))
        {
            let points = run
                .iter()
                .map(|p| format!("{},{}", mm(p.x), mm(p.y)))
                .collect::<Vec<_>>()
                .join(" ");
            writeln!(
                out,
                r#"<polyline class="path" data-point="{}" points="{points}" fill="none" stroke="{colour}" stroke-opacity="0.45" stroke-width="{}"/>"#,
                escape(m.name(trace.point)),
                px(1.5)
            )?;
        }
    }
    // Links: those fixed to the ground still and dashed, the others animated.
    let first = frames[0];
    let mut moving_links = Vec::new();
    for (index, colour) in a.links {
        let index = *index;
        let Some(link) = m.links().get(index) else {
            continue;
        };
        let ids: Vec<PointId> = link.points.iter().copied().filter(|p| p.0 < n).collect();
        if ids.is_empty() {
            continue;
        }
        // One order of the points for every frame: around their centroid in the first
        // frame (a rigid body keeps that order as it moves).
        let ordered: Vec<PointId> = if ids.len() > 2 {
            let pts: Vec<(f64, f64)> = ids
                .iter()
                .map(|id| (first[id.0].x, first[id.0].y))
                .collect();
            let mut ring = outline(&pts);
            ring.pop();
            ring.iter()
                .filter_map(|q| {
                    ids.iter()
                        .copied()
                        .find(|id| first[id.0].x == q.0 && first[id.0].y == q.1)
                })
                .collect()
        } else {
            ids.clone()
        };
        let ordered = if ordered.len() == ids.len() {
            ordered
        } else {
            ids.clone()
        };
        if ordered.iter().all(|id| fixed(id.0)) {
            let shape = if ordered.len() > 2 {
                "polygon"
            } else {
                "polyline"
            };
            writeln!(
                out,
                r##"<{shape} id="link-{}" points="{}" fill="none" stroke="#808080" stroke-width="{}" stroke-dasharray="{} {}"/>"##,
                escape(&link.name),
                points_of(first, &ordered),
                px(1.0),
                px(6.0),
                px(4.0)
            )?;
            continue;
        }
        moving_links.push((index, colour.clone(), ordered));
    }
    // Ground pivots under the fixed points.
    for i in (0..n).filter(|&i| fixed(i)) {
        let p = first[i];
        let (x, y) = (p.x * 1e3, p.y * 1e3);
        let u = 1.0 / s_mm; // 1 px in mm
        writeln!(
            out,
            r##"<polygon class="pivot" points="{},{} {},{} {},{}" fill="#C8C8C8" stroke="#1E1E1E" stroke-width="{}"/>"##,
            f(x, 3),
            f(y, 3),
            f(x - 8.0 * u, 3),
            f(y - 13.0 * u, 3),
            f(x + 8.0 * u, 3),
            f(y - 13.0 * u, 3),
            px(1.0)
        )?;
        writeln!(
            out,
            r##"<polyline class="pivot" points="{},{} {},{}" fill="none" stroke="#1E1E1E" stroke-width="{}"/>"##,
            f(x - 12.0 * u, 3),
            f(y - 13.0 * u, 3),
            f(x + 12.0 * u, 3),
            f(y - 13.0 * u, 3),
            px(2.0)
        )?;
    }
    for (index, colour, ordered) in &moving_links {
        let link = &m.links()[*index];
        let values = frames
            .iter()
            .map(|frame| points_of(frame, ordered))
            .collect::<Vec<_>>()
            .join(";");
        let (shape, fill) = if ordered.len() > 2 {
            ("polygon", format!(r#"fill="{colour}" fill-opacity="0.18""#))
        } else {
            ("polyline", r#"fill="none""#.to_string())
        };
        writeln!(
            out,
            r#"<{shape} id="link-{}" class="link" points="{}" {fill} stroke="{colour}" stroke-width="{}">"#,
            escape(&link.name),
            points_of(first, ordered),
            px(3.0)
        )?;
        writeln!(out, "{}", animate("points", values))?;
        writeln!(out, "</{shape}>")?;
    }
    // Joints.
    for i in 0..n {
        let p = first[i];
        let r = px(if fixed(i) { 3.0 } else { 3.5 });
        let name = escape(m.name(PointId(i)));
        if fixed(i) {
            writeln!(
                out,
                r##"<circle id="joint-{name}" cx="{}" cy="{}" r="{r}" fill="#FFFFFF" stroke="#1E1E1E" stroke-width="{}"/>"##,
                mm(p.x),
                mm(p.y),
                px(1.5)
            )?;
            continue;
        }
        let coordinate = |axis: usize| {
            frames
                .iter()
                .map(|frame| mm(frame[i][axis]))
                .collect::<Vec<_>>()
                .join(";")
        };
        writeln!(
            out,
            r##"<circle id="joint-{name}" class="joint" cx="{}" cy="{}" r="{r}" fill="#FFFFFF" stroke="#1E1E1E" stroke-width="{}">"##,
            mm(p.x),
            mm(p.y),
            px(1.5)
        )?;
        writeln!(out, "{}", animate("cx", coordinate(0)))?;
        writeln!(out, "{}", animate("cy", coordinate(1)))?;
        writeln!(out, "</circle>")?;
    }
    writeln!(out, "</g>")?;

    // Names of the traced points, following them (page coordinates: text stays upright).
    for trace in a.traces.iter().filter(|t| t.point.0 < n) {
        let i = trace.point.0;
        let at = |frame: &[Vec2]| {
            let (x, y) = page(&frame[i]);
            (x + 7.0, y - 7.0)
        };
        let (x0, y0) = at(first);
        let xs = frames
            .iter()
            .map(|fr| f(at(fr).0, 1))
            .collect::<Vec<_>>()
            .join(";");
        let ys = frames
            .iter()
            .map(|fr| f(at(fr).1, 1))
            .collect::<Vec<_>>()
            .join(";");
        writeln!(
            out,
            r##"<text class="label" x="{}" y="{}" font-family="sans-serif" font-size="14" fill="#1E1E1E">{}"##,
            f(x0, 1),
            f(y0, 1),
            escape(m.name(trace.point))
        )?;
        writeln!(out, "{}", animate("x", xs))?;
        writeln!(out, "{}", animate("y", ys))?;
        writeln!(out, "</text>")?;
    }

    // The cycle's progress, filling over one period.
    let bar_y = HEADER + plot_h + 12.0;
    let bar_w = WIDTH - 2.0 * SIDE;
    progress_bar(out, (SIDE, bar_y), bar_w, &dur, "#1F64BE")?;
    writeln!(
        out,
        r##"<text x="{}" y="{}" font-family="sans-serif" font-size="12" fill="#808080">crank angle 0° to 360° over one cycle</text>"##,
        f(SIDE, 1),
        f(bar_y + 19.0, 1)
    )?;
    writeln!(out, "</svg>")
}
