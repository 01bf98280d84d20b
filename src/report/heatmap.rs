//! Heat maps: a value over a grid of two parameters drawn as coloured cells, with its colour
//! bar, reference lines, a marked ridge and a key below, on plotters' SVG backend.

use super::curves::{bounds, padded};
use super::plot::{
    clip, fine_mesh, font, group, key_layout, mark_plot_area, page, px, render, text_width, titled,
    upx, Area, DrawResult, Plot, FULL_WIDTH, GREY, INK, KEY_ROW, MARGIN, TEXT_HEIGHT, WIDTH,
    X_LABEL_AREA, Y_LABEL_AREA,
};
use super::ReportError;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use plotters::style::FontTransform;

/// One heat map: `values[iy * x.len() + ix]` is the value at `(x[ix], y[iy])`; a non-finite
/// value is a cell drawn hatched/grey and labelled in the key as "not converged".
pub struct HeatMap<'a> {
    /// Plot title.
    pub title: &'a str,
    /// X-axis label with its unit, e.g. "pitch phase (deg)".
    pub x_label: &'a str,
    /// Y-axis label with its unit, e.g. "torque frequency (Hz)".
    pub y_label: &'a str,
    /// Strictly increasing grid coordinates, at least two.
    pub x: &'a [f64],
    /// Strictly increasing grid coordinates, at least two.
    pub y: &'a [f64],
    /// `x.len() * y.len()` values, row-major, x fastest.
    pub values: &'a [f64],
    /// Colour-bar label with its unit, e.g. "stroke amplitude (deg)".
    pub value_label: &'a str,
    /// A blue-white-red map symmetric about zero (for signed values), else a perceptual
    /// sequential map (viridis) over the finite values' range.
    pub diverging: bool,
    /// Horizontal (constant-y) or vertical (constant-x) reference lines with a label, e.g. the
    /// natural frequency: (value, label, vertical?)
    pub lines: &'a [(f64, &'a str, bool)],
    /// Points to mark (e.g. the refined resonance of each column/row), drawn as small
    /// white-edged dots joined by a thin line, with one legend label.
    pub ridge: Option<(&'a [(f64, f64)], &'a str)>,
}

/// Height of the figure without its key, px.
const HEIGHT: u32 = 600;
/// Space between the plot and the colour bar, px.
const BAR_GAP: i32 = px(24);
/// Width of the colour bar, px.
const BAR: i32 = px(18);
/// Fill of a cell without a value, under its hatching.
const NO_VALUE: RGBColor = RGBColor(212, 212, 212);
/// Spacing of the hatching, px.
const HATCH: i32 = px(6);
/// Key text for cells without a value.
const NOT_CONVERGED: &str = "not converged";

/// Viridis at eleven evenly spaced anchors, low to high.
const SEQUENTIAL: [RGBColor; 11] = [
    RGBColor(68, 1, 84),
    RGBColor(72, 36, 117),
    RGBColor(65, 68, 135),
    RGBColor(53, 95, 141),
    RGBColor(42, 120, 142),
    RGBColor(33, 145, 140),
    RGBColor(34, 168, 132),
    RGBColor(68, 191, 112),
    RGBColor(122, 209, 81),
    RGBColor(189, 223, 38),
    RGBColor(253, 231, 37),
];

/// Blue through white to red (ColorBrewer RdBu), negative to positive.
const DIVERGING: [RGBColor; 7] = [
    RGBColor(33, 102, 172),
    RGBColor(103, 169, 207),
    RGBColor(209, 229, 240),
    RGBColor(247, 247, 247),
    RGBColor(253, 219, 199),
    RGBColor(239, 138, 98),
    RGBColor(178, 24, 43),
];

/// How an entry of the key is drawn.
#[derive(Clone, Copy, PartialEq)]
enum Swatch {
    /// Dots joined by a thin line.
    Ridge,
    /// A reference line.
    Line,
    /// A hatched cell.
    Hatched,
}

/// A value over a grid as coloured cells centred on the grid points, each reaching half-way
/// to its neighbours; a colour bar on the right, the reference lines dashed and labelled in
/// the plot, the ridge marked, and a key below for the ridge, the lines and any cell without
/// a value.
pub fn heatmap(file: &str, map: &HeatMap) -> Result<String, ReportError> {
    check(map).map_err(|message| ReportError::Plot {
        name: file.to_string(),
        message,
    })?;
    let range = colour_range(map.values, map.diverging);
    let (ticks, decimals) = bar_ticks(range);
    let tick_texts: Vec<(f64, String)> = ticks.iter().map(|&v| (v, fixed(v, decimals))).collect();
    let widest = tick_texts
        .iter()
        .map(|(_, t)| text_width(t, 13.0))
        .max()
        .unwrap_or(0);
    let bar_width = (BAR_GAP + BAR + px(8) + widest + px(14) + TEXT_HEIGHT + px(6)) as u32;
    let key = key_entries(map);
    let key_height = if key.is_empty() {
        0
    } else {
        key_layout(&key, FULL_WIDTH - 2 * MARGIN)
            .last()
            .map_or(0, |e| e.1 + 1) as u32
            * KEY_ROW
            + upx(14)
    };
    let xs = edges(map.x);
    let ys = edges(map.y);
    let x_range = (xs[0], xs[xs.len() - 1]);
    let y_range = (ys[0], ys[ys.len() - 1]);
    render(file, (WIDTH, HEIGHT + page(key_height)), |root| {
        let area = titled(root, map.title, "")?.margin(px(10), 0, 0, 0);
        let (w, h) = area.dim_in_pixel();
        let (area, band) = area.split_vertically(h.saturating_sub(key_height).max(1));
        let (main, bar_area) = area.split_horizontally(w.saturating_sub(bar_width).max(1));
        let mut chart = ChartBuilder::on(&main)
            .x_label_area_size(X_LABEL_AREA)
            .y_label_area_size(Y_LABEL_AREA)
            .build_cartesian_2d(x_range.0..x_range.1, y_range.0..y_range.1)?;
        let x_span = x_range.1 - x_range.0;
        let y_span = y_range.1 - y_range.0;
        fine_mesh(&mut chart.configure_mesh())
            .disable_mesh()
            .x_label_formatter(&|v| trimmed(*v, x_span))
            .y_label_formatter(&|v| trimmed(*v, y_span))
            .x_desc(map.x_label)
            .y_desc(map.y_label)
            .label_style(font(13.0))
            .axis_desc_style(font(14.0))
            .draw()?;
        mark_plot_area(&chart)?;
        let plot = chart.plotting_area();
        draw_cells(root, plot, map, &xs, &ys, range)?;
        let window = (x_range, y_range);
        let ridge: Vec<(i32, i32)> = map.ridge.map_or_else(Vec::new, |(points, _)| {
            points
                .iter()
                .filter(|p| p.0.is_finite() && p.1.is_finite())
                .map(|p| plot.map_coordinate(p))
                .collect()
        });
        draw_lines(plot, map.lines, window)?;
        if let Some((points, _)) = map.ridge {
            draw_ridge(plot, points, window)?;
        }
        // The cells' corners: bottom left, top right.
        let (a, b) = (
            plot.map_coordinate(&(x_range.0, y_range.0)),
            plot.map_coordinate(&(x_range.1, y_range.1)),
        );
        draw_frame(root, (a, b))?;
        label_lines(root, plot, map.lines, window, &ridge)?;
        let (bar_x, _) = bar_area.get_pixel_range();
        draw_bar(
            root,
            (bar_x.start + BAR_GAP, b.1, a.1),
            range,
            map.diverging,
            &tick_texts,
            widest,
            map.value_label,
        )?;
        if !key.is_empty() {
            draw_key(&band, &key)?;
        }
        Ok(())
    })
}

/// Why `map` cannot be drawn, if it cannot.
fn check(map: &HeatMap) -> Result<(), String> {
    for (name, c) in [("x", map.x), ("y", map.y)] {
        if c.len() < 2 {
            return Err(format!("a heat map needs at least two {name} values"));
        }
        if c.iter().any(|v| !v.is_finite()) || c.windows(2).any(|w| w[1] <= w[0]) {
            return Err(format!(
                "the {name} values of a heat map must increase strictly"
            ));
        }
    }
    if map.values.len() != map.x.len() * map.y.len() {
        return Err(format!(
            "a {} by {} heat map needs {} values, not {}",
            map.x.len(),
            map.y.len(),
            map.x.len() * map.y.len(),
            map.values.len()
        ));
    }
    Ok(())
}

/// The cell edges of grid coordinates: half-way between neighbours, half a spacing beyond
/// the first and the last.
fn edges(c: &[f64]) -> Vec<f64> {
    let n = c.len();
    let mut e = Vec::with_capacity(n + 1);
    e.push(c[0] - 0.5 * (c[1] - c[0]));
    e.extend(c.windows(2).map(|w| 0.5 * (w[0] + w[1])));
    e.push(c[n - 1] + 0.5 * (c[n - 1] - c[n - 2]));
    e
}

/// The values the colours span: the finite values' range, or symmetric about zero when
/// diverging; never empty.
fn colour_range(values: &[f64], diverging: bool) -> (f64, f64) {
    if diverging {
        let m = values
            .iter()
            .filter(|v| v.is_finite())
            .fold(0.0_f64, |m, v| m.max(v.abs()));
        let m = if m > 0.0 && m.is_finite() { m } else { 1.0 };
        (-m, m)
    } else {
        padded(bounds(values.iter().copied()), 0.0)
    }
}

/// The colour of `value` on the map over `range`, clamped to its ends.
fn colour(value: f64, range: (f64, f64), diverging: bool) -> RGBColor {
    let t = (value - range.0) / (range.1 - range.0);
    let t = if t.is_finite() {
        t.clamp(0.0, 1.0)
    } else {
        0.5
    };
    let table: &[RGBColor] = if diverging { &DIVERGING } else { &SEQUENTIAL };
    let s = t * (table.len() - 1) as f64;
    let i = (s.floor() as usize).min(table.len() - 2);
    let f = s - i as f64;
    let (a, b) = (table[i], table[i + 1]);
    let mix = |p: u8, q: u8| (f64::from(p) + f * (f64::from(q) - f64::from(p))).round() as u8;
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

/// Colour-bar ticks: the multiples of the widest step of 1, 2 or 5 times a power of ten that
/// gives at least five in `range`, and the decimals they need.
fn bar_ticks(range: (f64, f64)) -> (Vec<f64>, usize) {
    let (lo, hi) = range;
    let top = (hi - lo).log10().floor() as i32;
    for e in (top - 3..=top).rev() {
        for m in [5.0, 2.0, 1.0] {
            let step = m * 10f64.powi(e);
            let first = (lo / step - 1e-9).ceil() as i64;
            let last = (hi / step + 1e-9).floor() as i64;
            if last - first + 1 >= 5 {
                let ticks = (first..=last).map(|k| k as f64 * step).collect();
                return (ticks, e.min(0).unsigned_abs() as usize);
            }
        }
    }
    (vec![lo, hi], 3)
}

/// `v` with `decimals` decimals, zero unsigned.
fn fixed(v: f64, decimals: usize) -> String {
    unsigned_zero(format!("{v:.decimals$}"))
}

/// An axis tick: enough decimals for an axis spanning `span`, trailing zeros dropped.
fn trimmed(v: f64, span: f64) -> String {
    let decimals = (3 - span.abs().log10().floor() as i32).clamp(0, 9) as usize;
    let text = format!("{v:.decimals$}");
    let text = if text.contains('.') {
        text.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        text
    };
    unsigned_zero(text)
}

/// "-0", "-0.00" and the like written without their sign.
fn unsigned_zero(text: String) -> String {
    match text.strip_prefix('-') {
        Some(rest) if rest.chars().all(|c| c == '0' || c == '.') => rest.to_string(),
        _ => text,
    }
}

/// The cells: each value's colour, a hatched grey where there is none.
fn draw_cells(
    root: &Area,
    plot: &Plot,
    map: &HeatMap,
    xs: &[f64],
    ys: &[f64],
    range: (f64, f64),
) -> DrawResult {
    let nx = map.x.len();
    for (k, &v) in map.values.iter().enumerate() {
        let (ix, iy) = (k % nx, k / nx);
        let corners = [(xs[ix], ys[iy]), (xs[ix + 1], ys[iy + 1])];
        if v.is_finite() {
            plot.draw(&Rectangle::new(
                corners,
                colour(v, range, map.diverging).filled(),
            ))?;
        } else {
            plot.draw(&Rectangle::new(corners, NO_VALUE.filled()))?;
            let (a, b) = (
                plot.map_coordinate(&corners[0]),
                plot.map_coordinate(&corners[1]),
            );
            let cell = (a.0.min(b.0), a.1.min(b.1), a.0.max(b.0), a.1.max(b.1));
            hatch(root, cell)?;
        }
    }
    Ok(())
}

/// Diagonal hatching over the pixel rectangle (x0, y0, x1, y1), in step with the hatching of
/// neighbouring cells.
fn hatch(area: &Area, (x0, y0, x1, y1): (i32, i32, i32, i32)) -> DrawResult {
    let mut c = (x0 + y0).div_euclid(HATCH) * HATCH;
    while c <= x1 + y1 {
        let from = x0.max(c - y1);
        let to = x1.min(c - y0);
        if from < to {
            area.draw(&PathElement::new(
                vec![(from, c - from), (to, c - to)],
                GREY.stroke_width(upx(1)),
            ))?;
        }
        c += HATCH;
    }
    Ok(())
}

/// A frame just outside the cells from `a` (bottom left, px) to `b` (top right), over the
/// axis lines.
fn draw_frame(root: &Area, (a, b): ((i32, i32), (i32, i32))) -> DrawResult {
    root.draw(&PathElement::new(
        vec![
            (a.0 - px(1), a.1 + px(1)),
            (b.0 + px(1), a.1 + px(1)),
            (b.0 + px(1), b.1 - px(1)),
            (a.0 - px(1), b.1 - px(1)),
            (a.0 - px(1), a.1 + px(1)),
        ],
        BLACK.stroke_width(upx(2)),
    ))?;
    Ok(())
}

/// The ends of a reference line across `window`, if it crosses it.
fn line_ends(
    &(value, _, vertical): &(f64, &str, bool),
    ((x0, x1), (y0, y1)): ((f64, f64), (f64, f64)),
) -> Option<[(f64, f64); 2]> {
    if !value.is_finite() {
        return None;
    }
    if vertical {
        (value >= x0 && value <= x1).then_some([(value, y0), (value, y1)])
    } else {
        (value >= y0 && value <= y1).then_some([(x0, value), (x1, value)])
    }
}

/// The reference lines, dark with white dashes over them.
fn draw_lines(
    plot: &Plot,
    lines: &[(f64, &str, bool)],
    window: ((f64, f64), (f64, f64)),
) -> DrawResult {
    for line in lines {
        if let Some(ends) = line_ends(line, window) {
            plot.draw(&PathElement::new(ends.to_vec(), INK.stroke_width(upx(2))))?;
            plot.draw(&DashedPathElement::new(
                ends,
                px(7),
                px(7),
                WHITE.stroke_width(upx(2)),
            ))?;
        }
    }
    Ok(())
}

/// The ridge: its points as white-edged dark dots joined by a thin dark line, cut to
/// `window` and broken where a point is missing.
fn draw_ridge(plot: &Plot, points: &[(f64, f64)], window: ((f64, f64), (f64, f64))) -> DrawResult {
    let runs = points.split(|p| !(p.0.is_finite() && p.1.is_finite()));
    for run in runs.filter(|r| r.len() > 1) {
        for piece in clip(run, window.0, window.1) {
            if piece.len() > 1 {
                plot.draw(&PathElement::new(piece, INK.stroke_width(upx(1))))?;
            }
        }
    }
    let inside = |p: &&(f64, f64)| {
        p.0 >= window.0 .0 && p.0 <= window.0 .1 && p.1 >= window.1 .0 && p.1 <= window.1 .1
    };
    for p in points.iter().filter(inside) {
        plot.draw(&(EmptyElement::at(*p) + Circle::new((0, 0), upx(5), WHITE.filled())))?;
        plot.draw(&(EmptyElement::at(*p) + Circle::new((0, 0), upx(3), INK.filled())))?;
    }
    Ok(())
}

/// Each reference line's label on a pale box beside it inside the plot, at whichever end
/// and side covers the fewest ridge points, other labels and lines.
fn label_lines(
    root: &Area,
    plot: &Plot,
    lines: &[(f64, &str, bool)],
    window: ((f64, f64), (f64, f64)),
    ridge: &[(i32, i32)],
) -> DrawResult {
    let (cols, rows) = plot.get_pixel_range();
    let ends: Vec<Option<[(i32, i32); 2]>> = lines
        .iter()
        .map(|l| line_ends(l, window).map(|e| e.map(|p| plot.map_coordinate(&p))))
        .collect();
    let mut placed: Vec<[i32; 4]> = Vec::new();
    for (k, (line, end)) in lines.iter().zip(&ends).enumerate() {
        let (Some([a, _]), text) = (end, line.1) else {
            continue;
        };
        if text.is_empty() {
            continue;
        }
        let (w, t) = (text_width(text, 13.0), TEXT_HEIGHT);
        // Top-left corners of the text.
        let candidates: Vec<(i32, i32)> = if line.2 {
            let (right, left) = (a.0 + px(6), a.0 - px(6) - w);
            let (top, bottom) = (rows.start + px(8), rows.end - px(8) - t);
            vec![(right, top), (left, top), (right, bottom), (left, bottom)]
        } else {
            let (left, right) = (cols.start + px(8), cols.end - px(8) - w);
            let (above, below) = (a.1 - px(6) - t, a.1 + px(6));
            vec![(left, above), (right, above), (left, below), (right, below)]
        };
        let boxed = |(x, y): (i32, i32)| [x - px(3), y - px(2), x + w + px(3), y + t + px(2)];
        let overlaps =
            |b: &[i32; 4], c: &[i32; 4]| b[0] < c[2] && c[0] < b[2] && b[1] < c[3] && c[1] < b[3];
        let cost = |at: (i32, i32)| {
            let b = boxed(at);
            if b[0] < cols.start || b[2] > cols.end || b[1] < rows.start || b[3] > rows.end {
                return usize::MAX;
            }
            let dots = ridge
                .iter()
                .filter(|p| overlaps(&b, &[p.0 - px(5), p.1 - px(5), p.0 + px(5), p.1 + px(5)]))
                .count();
            let labels = placed.iter().filter(|c| overlaps(&b, c)).count();
            let crossed = ends
                .iter()
                .enumerate()
                .filter(|(j, _)| *j != k)
                .filter_map(|(_, e)| *e)
                .filter(|[p, q]| {
                    overlaps(
                        &b,
                        &[
                            p.0.min(q.0) - px(1),
                            p.1.min(q.1) - px(1),
                            p.0.max(q.0) + px(1),
                            p.1.max(q.1) + px(1),
                        ],
                    )
                })
                .count();
            dots * 10 + labels * 100 + crossed * 5
        };
        let at = candidates
            .iter()
            .copied()
            .min_by_key(|&c| cost(c))
            .unwrap_or(candidates[0]);
        let b = boxed(at);
        placed.push(b);
        root.draw(&Rectangle::new(
            [(b[0], b[1]), (b[2], b[3])],
            WHITE.mix(0.85).filled(),
        ))?;
        root.draw(&Text::new(
            text.to_string(),
            at,
            font(13.0).pos(Pos::new(HPos::Left, VPos::Top)),
        ))?;
    }
    Ok(())
}

/// The colour bar from `top` to `bottom` (px, of the figure) at `left`, framed, its ticks
/// labelled on the right and the value's label beside them, turned to read upwards.
fn draw_bar(
    root: &Area,
    (left, top, bottom): (i32, i32, i32),
    range: (f64, f64),
    diverging: bool,
    ticks: &[(f64, String)],
    widest: i32,
    label: &str,
) -> DrawResult {
    let right = left + BAR;
    let height = (bottom - top).max(1);
    let at =
        |v: f64| bottom - ((v - range.0) / (range.1 - range.0) * f64::from(height)).round() as i32;
    let mut y = bottom;
    while y > top {
        let next = (y - px(2)).max(top);
        let mid = 0.5 * f64::from(bottom - y + bottom - next) / f64::from(height);
        let v = range.0 + mid * (range.1 - range.0);
        root.draw(&Polygon::new(
            vec![(left, y), (right, y), (right, next), (left, next)],
            colour(v, range, diverging).filled(),
        ))?;
        y = next;
    }
    root.draw(&PathElement::new(
        vec![
            (left, top),
            (right, top),
            (right, bottom),
            (left, bottom),
            (left, top),
        ],
        INK.stroke_width(upx(1)),
    ))?;
    for (v, text) in ticks {
        let y = at(*v);
        root.draw(&PathElement::new(
            vec![(right, y), (right + px(5), y)],
            INK.stroke_width(upx(1)),
        ))?;
        root.draw(&Text::new(
            text.clone(),
            (right + px(8), y),
            font(13.0).pos(Pos::new(HPos::Left, VPos::Center)),
        ))?;
    }
    let x = right + px(8) + widest + px(14) + TEXT_HEIGHT / 2;
    root.draw(&Text::new(
        label.to_string(),
        (x, (top + bottom) / 2),
        font(14.0)
            .pos(Pos::new(HPos::Center, VPos::Center))
            .transform(FontTransform::Rotate270),
    ))?;
    Ok(())
}

/// The key's entries: the ridge, each labelled line, and cells without a value if any.
fn key_entries(map: &HeatMap) -> Vec<(String, Swatch)> {
    let mut key = Vec::new();
    if let Some((_, label)) = map.ridge {
        if !label.is_empty() {
            key.push((label.to_string(), Swatch::Ridge));
        }
    }
    for (_, label, _) in map.lines {
        if !label.is_empty() {
            key.push((label.to_string(), Swatch::Line));
        }
    }
    if map.values.iter().any(|v| !v.is_finite()) {
        key.push((NOT_CONVERGED.to_string(), Swatch::Hatched));
    }
    key
}

/// The key in `area`, a band below the plot: each entry its swatch and text.
fn draw_key(area: &Area, entries: &[(String, Swatch)]) -> DrawResult {
    group(area, "legend", || draw_key_entries(area, entries))
}

/// The entries of the key in `area`.
fn draw_key_entries(area: &Area, entries: &[(String, Swatch)]) -> DrawResult {
    let (w, _) = area.dim_in_pixel();
    for ((text, swatch), (x, row)) in entries.iter().zip(key_layout(entries, w)) {
        let y = px(8) + (row as u32 * KEY_ROW) as i32;
        let at = (x + px(4), y + px(7));
        match swatch {
            Swatch::Ridge => {
                area.draw(&PathElement::new(
                    vec![at, (at.0 + px(24), at.1)],
                    INK.stroke_width(upx(1)),
                ))?;
                for dx in [px(5), px(19)] {
                    area.draw(&Circle::new((at.0 + dx, at.1), upx(5), WHITE.filled()))?;
                    area.draw(&Circle::new((at.0 + dx, at.1), upx(3), INK.filled()))?;
                }
            }
            Swatch::Line => {
                let ends = vec![at, (at.0 + px(24), at.1)];
                area.draw(&PathElement::new(ends.clone(), INK.stroke_width(upx(2))))?;
                area.draw(&DashedPathElement::new(
                    ends,
                    px(5),
                    px(5),
                    WHITE.stroke_width(upx(2)),
                ))?;
            }
            Swatch::Hatched => {
                let cell = (at.0, at.1 - px(6), at.0 + px(24), at.1 + px(6));
                area.draw(&Rectangle::new(
                    [(cell.0, cell.1), (cell.2, cell.3)],
                    NO_VALUE.filled(),
                ))?;
                hatch(area, cell)?;
            }
        }
        area.draw(&Text::new(text.clone(), (x + px(34), y), font(13.0)))?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn grid(x: &[f64], y: &[f64], f: impl Fn(f64, f64) -> f64) -> Vec<f64> {
        y.iter()
            .flat_map(|&yv| x.iter().map(move |&xv| (xv, yv)))
            .map(|(xv, yv)| f(xv, yv))
            .collect()
    }

    fn map<'a>(x: &'a [f64], y: &'a [f64], values: &'a [f64]) -> HeatMap<'a> {
        HeatMap {
            title: "stroke amplitude over the grid",
            x_label: "pitch phase (deg)",
            y_label: "torque frequency (Hz)",
            x,
            y,
            values,
            value_label: "stroke amplitude (deg)",
            diverging: false,
            lines: &[],
            ridge: None,
        }
    }

    #[test]
    fn a_small_map_has_one_rectangle_per_cell() {
        let (x, y) = ([0.0, 1.0, 3.0], [0.1, 0.2, 0.4, 0.5]);
        let values = grid(&x, &y, |a, b| a + 10.0 * b);
        let svg = heatmap("map.svg", &map(&x, &y, &values)).unwrap();
        assert!(svg.contains("stroke amplitude over the grid"));
        assert!(svg.contains("stroke amplitude (deg)"));
        // Besides the cells, only the background and the plot area's mark are rectangles
        // (the colour bar is drawn as polygons and there is no key).
        assert_eq!(svg.matches("<rect class=\"plot-area\"").count(), 1);
        assert_eq!(svg.matches("<rect").count(), 2 + x.len() * y.len());
    }

    #[test]
    fn missing_values_are_hatched_and_never_nan() {
        let (x, y) = ([0.0, 1.0, 2.0], [0.0, 1.0]);
        let values = [1.0, f64::NAN, 3.0, f64::INFINITY, 2.0, f64::NAN];
        let svg = heatmap("map.svg", &map(&x, &y, &values)).unwrap();
        assert!(!svg.contains("NaN"));
        assert!(!svg.contains("inf"));
        assert!(svg.contains(NOT_CONVERGED));
        let all_missing = [f64::NAN; 6];
        let svg = heatmap("map.svg", &map(&x, &y, &all_missing)).unwrap();
        assert!(!svg.contains("NaN"));
    }

    #[test]
    fn a_constant_map_renders() {
        let (x, y) = ([0.0, 1.0], [0.0, 1.0]);
        for diverging in [false, true] {
            for v in [0.0, 5.0, -2.0] {
                let values = [v; 4];
                let mut m = map(&x, &y, &values);
                m.diverging = diverging;
                let svg = heatmap("map.svg", &m).unwrap();
                assert!(!svg.contains("NaN"));
                assert!(!svg.contains("-0<") && !svg.contains("-0.0<"));
            }
        }
    }

    #[test]
    fn the_diverging_map_is_white_at_zero_red_above_blue_below() {
        let range = colour_range(&[-1.0, 4.0, 2.0], true);
        assert_eq!(range, (-4.0, 4.0));
        let RGBColor(r, g, b) = colour(0.0, range, true);
        assert!(r > 230 && g > 230 && b > 230, "{r} {g} {b}");
        let RGBColor(r, g, b) = colour(4.0, range, true);
        assert!(r > 150 && g < 60 && b < 60, "{r} {g} {b}");
        let RGBColor(r, g, b) = colour(-4.0, range, true);
        assert!(b > 150 && r < 60 && g < 120, "{r} {g} {b}");
    }

    #[test]
    fn bar_ticks_are_five_or_more_without_negative_zero() {
        for range in [
            (-4.0, 4.0),
            (0.0, 1.0),
            (57.0, 63.0),
            (0.2, 0.2001),
            (-1e-3, 3e-3),
        ] {
            let (ticks, decimals) = bar_ticks(range);
            assert!(ticks.len() >= 5, "{range:?}");
            assert!(ticks
                .iter()
                .all(|t| *t >= range.0 - 1e-12 && *t <= range.1 + 1e-12));
            for t in &ticks {
                let text = fixed(*t, decimals);
                assert!(text.parse::<f64>().unwrap() != 0.0 || !text.starts_with('-'));
            }
        }
        assert_eq!(fixed(-0.0001, 1), "0.0");
        assert_eq!(trimmed(-1e-12, 360.0), "0");
        assert_eq!(trimmed(0.25, 1.0), "0.25");
    }

    #[test]
    fn cells_reach_half_way_to_neighbours() {
        assert_eq!(edges(&[0.0, 1.0, 3.0]), vec![-0.5, 0.5, 2.0, 4.0]);
    }
}
