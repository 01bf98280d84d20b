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

use super::markdown::plain;
use super::plot::{
    animate_element, escape, joint_labels, key_times, label_anchor, outline, progress_bar,
    svg_head, text_width, FINE, LABEL_OFFSET_PX,
};
use super::unfolding_plots::{scale_bar_length, write_scale_bar};
use crate::linkage::{Mechanism, Placement, PointId, Vec2};
use plotters::style::text_anchor::{HPos, VPos};
use std::fmt::Write;

/// Frames per cycle, at most.
pub const FRAMES: usize = 72;
/// Shortest time one cycle takes on screen, s.
pub const MIN_PLAYED_PERIOD_S: f64 = 2.0;

const WIDTH: f64 = 900.0;
const HEADER: f64 = 62.0;
const FOOTER: f64 = 44.0;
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
    /// Paths drawn faintly behind the mechanism.
    pub traces: &'a [Trace],
    /// The colour key of the links: (role, SVG colour), the ground's colour (#808080) drawn
    /// dashed; the traces' paths are added to it.
    pub key: &'a [(String, String)],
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

/// Where one view of the mechanism sits on the page: px per m and the page position of the
/// origin (y up in the mechanism, down on the page).
#[derive(Clone, Copy)]
struct View {
    scale: f64,
    ox: f64,
    oy: f64,
}

impl View {
    /// The view that shows `lo` to `hi` (m) centred in the page box `(x, y, w, h)` (px).
    fn fit(lo: Vec2, hi: Vec2, (x, y, w, h): (f64, f64, f64, f64)) -> View {
        let (w_m, h_m) = ((hi.x - lo.x).max(1e-9), (hi.y - lo.y).max(1e-9));
        let scale = (w / w_m).min(h / h_m);
        View {
            scale,
            ox: x + 0.5 * w - scale * 0.5 * (lo.x + hi.x),
            oy: y + 0.5 * h + scale * 0.5 * (lo.y + hi.y),
        }
    }

    fn page(&self, p: &Vec2) -> (f64, f64) {
        (self.ox + self.scale * p.x, self.oy - self.scale * p.y)
    }

    /// px per mm.
    fn per_mm(&self) -> f64 {
        self.scale * 1e-3
    }
}

/// The extent (m) of `points` of every frame, padded by `pad` of the larger span, or `None`.
fn extent(frames: &[&[Vec2]], points: &[usize], pad: f64) -> Option<(Vec2, Vec2)> {
    let mut lo = Vec2::new(f64::INFINITY, f64::INFINITY);
    let mut hi = Vec2::new(f64::NEG_INFINITY, f64::NEG_INFINITY);
    for frame in frames {
        for &i in points {
            if let Some(p) = frame.get(i).filter(|p| p.x.is_finite() && p.y.is_finite()) {
                lo = lo.inf(p);
                hi = hi.sup(p);
            }
        }
    }
    if !(lo.x.is_finite() && hi.x.is_finite()) {
        return None;
    }
    let span = (hi - lo).max().max(1e-6);
    Some((
        lo - Vec2::new(pad * span, pad * span),
        hi + Vec2::new(pad * span, pad * span),
    ))
}

/// The points of the drive: the ground points, the crank pins and every point of a link that
/// carries a crank pin.
pub(super) fn drive_points(m: &Mechanism) -> Vec<usize> {
    let pin = |i: usize| matches!(m.placements()[i], Placement::Crank { .. });
    let fixed = |i: usize| matches!(m.placements()[i], Placement::Fixed(_));
    let mut v: Vec<usize> = (0..m.point_count())
        .filter(|&i| fixed(i) || pin(i))
        .collect();
    for link in m.links() {
        if link.points.iter().any(|p| pin(p.0)) {
            v.extend(link.points.iter().map(|p| p.0));
        }
    }
    v.sort_unstable();
    v.dedup();
    v
}

/// Height of the enlarged drive's view, px, and the gap above it for its caption.
const DRIVE_HEIGHT: f64 = 300.0;
const DRIVE_GAP: f64 = 34.0;

/// Height of one row of the key, px.
const KEY_ROW: f64 = 20.0;

/// The key's rows: (x, row) of each entry across `width` px.
fn key_layout(key: &[(String, String)], width: f64) -> Vec<(f64, usize)> {
    let mut out = Vec::with_capacity(key.len());
    let (mut x, mut row) = (0.0, 0usize);
    for (text, _) in key {
        let w = 34.0 + text_px(text) + 18.0;
        if x > 0.0 && x + w > width {
            x = 0.0;
            row += 1;
        }
        out.push((x, row));
        x += w;
    }
    out
}

/// The width of `text` at the animation's 13 px, px.
fn text_px(text: &str) -> f64 {
    f64::from(text_width(text, 13.0 * 1.24)) / f64::from(FINE)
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
    let caption = caption(a.period_s);
    let dur = format!("{}s", short(played_period(a.period_s)));

    // Extent (m) of every frame and path; equal scale.
    let kept_frames: Vec<&[Vec2]> = kept.iter().map(|(_, p)| *p).collect();
    let all: Vec<usize> = (0..n).collect();
    let traced: Vec<Vec2> = a
        .traces
        .iter()
        .flat_map(|t| t.runs.iter().flatten().copied())
        .collect();
    let (lo, hi) = match (
        extent(&kept_frames, &all, 0.0),
        extent(&[&traced[..]], &(0..traced.len()).collect::<Vec<_>>(), 0.0),
    ) {
        (Some((l1, h1)), Some((l2, h2))) => (l1.inf(&l2), h1.sup(&h2)),
        (Some(e), None) | (None, Some(e)) => e,
        (None, None) => (Vec2::new(-0.05, -0.05), Vec2::new(0.05, 0.05)),
    };
    let span = (hi - lo).max().max(1e-6);
    let pad = 0.08 * span;
    let (lo, hi) = (lo - Vec2::new(pad, pad), hi + Vec2::new(pad, pad));
    let (w_m, h_m) = ((hi.x - lo.x).max(1e-6), (hi.y - lo.y).max(1e-6));
    let plot_w = WIDTH - 2.0 * SIDE;
    let plot_h = (plot_w * h_m / w_m).clamp(260.0, 1000.0);
    let main = View::fit(lo, hi, (SIDE, HEADER, plot_w, plot_h));

    // The drive enlarged below, when it is small beside the whole.
    let drive = drive_points(m);
    let drive_box = extent(&kept_frames, &drive, 0.12).filter(|(dl, dh)| {
        drive.len() < n
            && (dh.x - dl.x) < 0.4 * (hi.x - lo.x)
            && (dh.y - dl.y) < 0.6 * (hi.y - lo.y)
    });
    let inset_top = HEADER + plot_h + DRIVE_GAP;
    let inset =
        drive_box.map(|(dl, dh)| View::fit(dl, dh, (SIDE, inset_top, plot_w, DRIVE_HEIGHT)));
    let views_bottom = match inset {
        Some(_) => inset_top + DRIVE_HEIGHT,
        None => HEADER + plot_h,
    };
    let mut key: Vec<(String, String)> = a.key.to_vec();
    let mut paths: Vec<(Vec<&str>, &str)> = Vec::new();
    for t in a.traces.iter().filter(|t| t.point.0 < n) {
        match paths.iter_mut().find(|(_, c)| *c == t.colour) {
            Some((names, _)) => names.push(m.name(t.point)),
            None => paths.push((vec![m.name(t.point)], &t.colour)),
        }
    }
    for (names, colour) in paths {
        key.push((format!("path of {}", names.join(", ")), colour.to_string()));
    }
    let key_rows = key_layout(&key, plot_w).last().map_or(0, |e| e.1 + 1);
    let height = views_bottom + FOOTER + KEY_ROW * key_rows as f64 + 8.0;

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
    let cycle = Cycle {
        frames: &frames,
        key_times: &key_times,
        dur: &dur,
    };

    // With the drive enlarged, its joints are named there only.
    let outside = |p: &Vec2| {
        drive_box.is_none_or(|(dl, dh)| !(p.x >= dl.x && p.x <= dh.x && p.y >= dl.y && p.y <= dh.y))
    };
    write_view(out, a, &cycle, main, "", Some(&outside))?;
    let right = WIDTH - SIDE;
    if let (Some(view), Some((dl, dh))) = (inset, drive_box) {
        let corner = |p: Vec2| main.page(&p);
        let (x0, y0) = corner(Vec2::new(dl.x, dh.y));
        let (x1, y1) = corner(Vec2::new(dh.x, dl.y));
        writeln!(
            out,
            r##"<rect class="drive-box" x="{}" y="{}" width="{}" height="{}" fill="none" stroke="#1E1E1E" stroke-width="1" stroke-dasharray="4 4"/>"##,
            f(x0, 1),
            f(y0, 1),
            f(x1 - x0, 1),
            f(y1 - y0, 1)
        )?;
        writeln!(
            out,
            r##"<text x="{}" y="{}" font-family="sans-serif" font-size="13" fill="#808080">the drive at the crank pivots, enlarged (dashed box above)</text>"##,
            f(SIDE, 1),
            f(inset_top - 10.0, 1)
        )?;
        let mm = scale_bar_length(0.2 * plot_w / view.per_mm(), -1, 1.0);
        write_scale_bar(
            out,
            (right, inset_top - 10.0),
            mm * view.per_mm(),
            1,
            &format!("{} mm", plain(mm)),
        )?;
        writeln!(
            out,
            r##"<clipPath id="drive-clip"><rect x="{}" y="{}" width="{}" height="{}"/></clipPath>"##,
            f(SIDE, 1),
            f(inset_top, 1),
            f(plot_w, 1),
            f(DRIVE_HEIGHT, 1)
        )?;
        writeln!(
            out,
            r##"<rect class="plot-area" x="{}" y="{}" width="{}" height="{}" fill="none" stroke="#DCDCDC" stroke-width="1"/>"##,
            f(SIDE, 1),
            f(inset_top, 1),
            f(plot_w, 1),
            f(DRIVE_HEIGHT, 1)
        )?;
        writeln!(out, r#"<g clip-path="url(#drive-clip)">"#)?;
        let inside = |p: &Vec2| p.x >= dl.x && p.x <= dh.x && p.y >= dl.y && p.y <= dh.y;
        write_view(out, a, &cycle, view, "drive-", Some(&inside))?;
        writeln!(out, "</g>")?;
    }

    // The cycle's progress, filling over one period, and the scale.
    let bar_y = views_bottom + 12.0;
    let bar_w = WIDTH - 2.0 * SIDE;
    progress_bar(out, (SIDE, bar_y), bar_w, &dur, "#1F64BE")?;
    writeln!(
        out,
        r##"<text x="{}" y="{}" font-family="sans-serif" font-size="12" fill="#808080">crank angle 0° to 360° over one cycle</text>"##,
        f(SIDE, 1),
        f(bar_y + 21.0, 1)
    )?;
    let mm = scale_bar_length(0.2 * plot_w / main.per_mm(), -1, 1.0);
    write_scale_bar(
        out,
        (right, bar_y + 21.0),
        mm * main.per_mm(),
        1,
        &format!("{} mm", plain(mm)),
    )?;
    // The key: a line of each link role's colour (the ground's dashed) and each path's.
    writeln!(out, r#"<g class="legend">"#)?;
    let key_y = bar_y + 44.0;
    for ((text, colour), (x, row)) in key.iter().zip(key_layout(&key, plot_w)) {
        let (x, y) = (SIDE + x, key_y + KEY_ROW * row as f64);
        let dash = if colour == "#808080" {
            r#" stroke-dasharray="5 3""#
        } else {
            ""
        };
        writeln!(
            out,
            r#"<polyline points="{},{y} {},{y}" fill="none" stroke="{}" stroke-width="3"{dash}/>"#,
            f(x + 4.0, 1),
            f(x + 28.0, 1),
            escape(colour),
            y = f(y - 4.0, 1)
        )?;
        writeln!(
            out,
            r##"<text x="{}" y="{}" font-family="sans-serif" font-size="13" fill="#1E1E1E">{}</text>"##,
            f(x + 34.0, 1),
            f(y, 1),
            escape(text)
        )?;
    }
    writeln!(out, "</g>")?;
    writeln!(out, "</svg>")
}

/// The frames of one cycle as the animations play them.
struct Cycle<'a> {
    frames: &'a [&'a [Vec2]],
    key_times: &'a str,
    dur: &'a str,
}

/// One view of the mechanism moving: its faint paths, links, ground pivots and joints in a
/// group in mm (ids prefixed by `prefix`), then the joints' names following them on the page;
/// where `labelled` is given, only the joints it holds for (in the first frame) are named.
fn write_view(
    out: &mut String,
    a: &Animation,
    cycle: &Cycle,
    view: View,
    prefix: &str,
    labelled: Option<&dyn Fn(&Vec2) -> bool>,
) -> std::fmt::Result {
    let m = a.mechanism;
    let n = m.point_count();
    let frames = cycle.frames;
    let fixed = |i: usize| matches!(m.placements().get(i), Some(Placement::Fixed(_)));
    let animate = |attribute: &str, values: String| {
        animate_element(attribute, cycle.dur, cycle.key_times, &values)
    };
    let points_of = |frame: &[Vec2], ids: &[PointId]| {
        ids.iter()
            .map(|id| format!("{},{}", mm(frame[id.0].x), mm(frame[id.0].y)))
            .collect::<Vec<_>>()
            .join(" ")
    };
    let s_mm = view.per_mm();
    let px = |p: f64| f(p / s_mm, 3); // a length of p px, in mm
                                      // The main view's group is the plotted data; the enlarged drive's is cut to its frame,
                                      // which stands for it (the group itself reaches beyond).
    let (group_id, class) = if prefix.is_empty() {
        ("mechanism".to_string(), r#" class="data""#)
    } else {
        (format!("{prefix}mechanism"), "")
    };
    writeln!(
        out,
        r#"<g id="{group_id}"{class} transform="matrix({} 0 0 {} {} {})" stroke-linejoin="round" stroke-linecap="round">"#,
        f(s_mm, 6),
        f(-s_mm, 6),
        f(view.ox, 3),
        f(view.oy, 3)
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
                r##"<{shape} id="{prefix}link-{}" points="{}" fill="none" stroke="#808080" stroke-width="{}" stroke-dasharray="{} {}"/>"##,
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
            r#"<{shape} id="{prefix}link-{}" class="link" points="{}" {fill} stroke="{colour}" stroke-width="{}">"#,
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
                r##"<circle id="{prefix}joint-{name}" cx="{}" cy="{}" r="{r}" fill="#FFFFFF" stroke="#1E1E1E" stroke-width="{}"/>"##,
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
            r##"<circle id="{prefix}joint-{name}" class="joint" cx="{}" cy="{}" r="{r}" fill="#FFFFFF" stroke="#1E1E1E" stroke-width="{}">"##,
            mm(p.x),
            mm(p.y),
            px(1.5)
        )?;
        writeln!(out, "{}", animate("cx", coordinate(0)))?;
        writeln!(out, "{}", animate("cy", coordinate(1)))?;
        writeln!(out, "</circle>")?;
    }
    writeln!(out, "</g>")?;

    // Every joint's name (joints on one spot share one), placed as the pose drawing places
    // them in the first frame and following its joint from there (page coordinates: the text
    // stays upright).
    let first_mm: Vec<(f64, f64)> = first.iter().map(|p| (p.x * 1e3, p.y * 1e3)).collect();
    let mm_per_unit = 1.0 / s_mm / f64::from(FINE);
    for label in joint_labels(m, &first_mm, mm_per_unit) {
        let Some(i) = (0..n).find(|&i| first_mm[i] == label.at) else {
            continue;
        };
        if labelled.is_some_and(|keep| !keep(&first[i])) {
            continue;
        }
        let (dx, dy) = label.direction;
        let (h, v) = label_anchor(label.direction);
        let anchor = match h {
            HPos::Left => "start",
            HPos::Right => "end",
            HPos::Center => "middle",
        };
        let shift = match v {
            VPos::Top => "0.76em",
            VPos::Center => "0.5ex",
            VPos::Bottom => "-0.5ex",
        };
        let offset = f64::from(LABEL_OFFSET_PX);
        let at = |frame: &[Vec2]| {
            let (x, y) = view.page(&frame[i]);
            (x + dx * offset, y - dy * offset)
        };
        let (x0, y0) = at(first);
        write!(
            out,
            r##"<text id="{prefix}label-{}" class="label" x="{}" y="{}" dy="{shift}" text-anchor="{anchor}" font-family="sans-serif" font-size="12" fill="#1E1E1E">{}"##,
            escape(m.name(PointId(i))),
            f(x0, 1),
            f(y0, 1),
            escape(&label.text)
        )?;
        if fixed(i) {
            writeln!(out, "</text>")?;
            continue;
        }
        writeln!(out)?;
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
        writeln!(out, "{}", animate("x", xs))?;
        writeln!(out, "{}", animate("y", ys))?;
        writeln!(out, "</text>")?;
    }
    Ok(())
}
