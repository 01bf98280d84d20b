//! Drawing primitives every plot shares, on plotters' SVG backend: rendering into a string,
//! titles, colours (one per link role, one per traced path) and fonts, keys below a plot,
//! clipping, rigid-link outlines, ground pivots, joint labels, the crank-angle axis, chart
//! grids, legends and notes beside marked points; and the plots that draw only these: the
//! convergence of a search, the crank torque and the lift and thrust over a cycle.

use super::curves::{bounds, padded, Run};
use super::markdown::num;
use super::ReportError;
use crate::linkage::mechanism::Link;
use crate::linkage::{Mechanism, Placement};
use plotters::chart::MeshStyle;
use plotters::coord::ranged1d::ValueFormatter;
use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

pub(super) type DrawResult = Result<(), Box<dyn std::error::Error>>;
pub(super) type Area<'a> = DrawingArea<SVGBackend<'a>, Shift>;
pub(super) type Plot<'a> = DrawingArea<SVGBackend<'a>, Cartesian2d<RangedCoordf64, RangedCoordf64>>;
pub(super) type Chart<'a, 'b, X> = ChartContext<'a, SVGBackend<'b>, Cartesian2d<X, RangedCoordf64>>;

pub(super) const FONT: &str = "sans-serif";
/// How many drawing units make one pixel of the page: plots are laid out and drawn on a grid
/// this much finer than the page, and the SVG's `viewBox` scales it back, so curves keep
/// sub-pixel positions. Every length handed to plotters is in drawing units ([`px`]); the
/// sizes of whole figures ([`render`], [`WIDTH`]) are in page pixels.
pub(super) const FINE: u32 = 10;
/// The width of a figure, page pixels.
pub(super) const WIDTH: u32 = 900;
/// The width of a figure, drawing units.
pub(super) const FULL_WIDTH: u32 = WIDTH * FINE;

/// `v` drawing units in page pixels (rounded up).
pub(super) const fn page(v: u32) -> u32 {
    v.div_ceil(FINE)
}
pub(super) const X_LABEL_AREA: u32 = 45 * FINE;
pub(super) const Y_LABEL_AREA: u32 = 65 * FINE;
pub(super) const MARGIN: u32 = 15 * FINE;

/// `v` page pixels in drawing units.
pub(super) const fn px(v: i32) -> i32 {
    v * FINE as i32
}

/// `v` page pixels in drawing units, unsigned (stroke widths, radii, sizes).
pub(super) const fn upx(v: u32) -> u32 {
    v * FINE
}

/// `v` page pixels in drawing units, for sizes computed in floating point.
pub(super) fn fpx(v: f64) -> i32 {
    (v * f64::from(FINE)).round() as i32
}

pub(super) const INK: RGBColor = RGBColor(30, 30, 30);
pub(super) const GREY: RGBColor = RGBColor(128, 128, 128);
pub(super) const LIGHT_GREY: RGBColor = RGBColor(200, 200, 200);
pub(super) const BEST: RGBColor = RGBColor(31, 100, 190);
pub(super) const NOMINAL: RGBColor = RGBColor(120, 120, 120);
pub(super) const CRANK: RGBColor = RGBColor(200, 45, 45);
pub(super) const BAND: RGBColor = RGBColor(60, 170, 90);

/// Link colours, one per role in order of appearance (the ground is grey).
pub(super) const ROLE_COLOURS: [RGBColor; 6] = [
    RGBColor(200, 45, 45),
    RGBColor(31, 100, 190),
    RGBColor(25, 135, 60),
    RGBColor(230, 140, 20),
    RGBColor(160, 100, 40),
    RGBColor(90, 90, 160),
];

/// Path colours, one per traced point (its mirror twin shares it), apart from the links'.
pub(super) const PATH_COLOURS: [RGBColor; 5] = [
    RGBColor(140, 50, 170),
    RGBColor(20, 150, 160),
    RGBColor(210, 60, 150),
    RGBColor(180, 140, 0),
    RGBColor(0, 110, 110),
];

/// The colour of each link of a model and the key of its roles: the ground's links grey,
/// every other role its own colour, the same on both sides of a mirrored mechanism.
pub(super) struct Roles {
    /// By link index.
    pub colours: Vec<RGBColor>,
    /// (role, colour), in order of appearance, the ground first.
    pub key: Vec<(String, RGBColor)>,
}

impl Roles {
    pub(super) fn of(model: &crate::model::Model, monochrome: bool) -> Roles {
        let m = &model.mechanism;
        let mut key: Vec<(String, RGBColor)> = Vec::new();
        let colours = model
            .link_roles()
            .into_iter()
            .zip(m.links())
            .map(|(role, link)| {
                let ground = link.points.iter().all(|p| is_fixed(m, p.0));
                if let Some((_, c)) = key.iter().find(|(r, _)| r == role) {
                    return *c;
                }
                let colour = if ground {
                    GREY
                } else if monochrome {
                    RGBColor(90, 90, 90)
                } else {
                    let used = key.iter().filter(|(_, c)| *c != GREY).count();
                    ROLE_COLOURS[used % ROLE_COLOURS.len()]
                };
                key.push((role.to_string(), colour));
                colour
            })
            .collect();
        Roles { colours, key }
    }

    /// Whether link `index` is drawn as the ground (dashed, grey).
    pub(super) fn is_ground(&self, index: usize) -> bool {
        self.colours.get(index) == Some(&GREY)
    }
}

/// How an entry of a key is drawn.
#[derive(Clone, Copy)]
pub(super) enum Swatch {
    /// A line of this colour and width (page pixels).
    Line(RGBColor, u32),
    /// A dashed line.
    Dashed(RGBColor),
    /// A dashed line of this width (page pixels) with the dashes of the curve it stands for.
    DashedWide(RGBColor, u32),
    /// A dotted line.
    Dotted(RGBColor),
    /// A solid and a dashed line side by side (one colour for two curves, e.g. lift and
    /// thrust), of this width.
    SolidDashed(RGBColor, u32),
    /// A filled patch.
    Fill(RGBColor),
    /// A small square mark.
    Mark(RGBColor),
    /// A square ring, as drawn around a marked joint.
    Ring(RGBColor),
    /// A filled disc, as a marked point.
    Dot(RGBColor),
}

/// Rows of a key laid out across `width` (drawing units; entries flow left to right).
pub(super) fn key_rows(entries: &[(String, Swatch)], width: u32) -> usize {
    key_layout(entries, width).last().map_or(0, |e| e.1 + 1)
}

/// Width of a key entry's swatch and the gap to its text, drawing units.
const SWATCH: i32 = px(34);

/// (column x, row) of each entry of a key across `width` (drawing units), flowing left to
/// right.
pub(super) fn key_layout<S>(entries: &[(String, S)], width: u32) -> Vec<(i32, usize)> {
    let mut out = Vec::with_capacity(entries.len());
    let (mut x, mut row) = (0i32, 0usize);
    for (text, _) in entries {
        let w = SWATCH + text_width(text, 13.0) + px(18);
        if x > 0 && x + w > width as i32 {
            x = 0;
            row += 1;
        }
        out.push((x, row));
        x += w;
    }
    out
}

/// Height of one row of a key, drawing units.
pub(super) const KEY_ROW: u32 = 20 * FINE;

/// A key in `area` (a band below a plot): each entry its swatch and text, marked as a
/// legend in the SVG.
pub(super) fn draw_key(area: &Area, entries: &[(String, Swatch)]) -> DrawResult {
    group(area, "legend", || {
        let (w, _) = area.dim_in_pixel();
        for ((text, swatch), (x, row)) in entries.iter().zip(key_layout(entries, w)) {
            let y = px(6) + (row as u32 * KEY_ROW) as i32;
            draw_swatch(area, *swatch, (x + px(4), y + px(7)))?;
            area.draw(&Text::new(text.clone(), (x + SWATCH, y), font(13.0)))?;
        }
        Ok(())
    })
}

/// One swatch 24 px wide whose left end, at mid-height, is `at`.
fn draw_swatch(area: &Area, swatch: Swatch, at: (i32, i32)) -> DrawResult {
    let end = (at.0 + px(24), at.1);
    match swatch {
        Swatch::Line(c, width) => {
            area.draw(&PathElement::new(vec![at, end], c.stroke_width(upx(width))))?
        }
        Swatch::Dashed(c) => area.draw(&DashedPathElement::new(
            vec![at, end],
            px(5),
            px(3),
            c.stroke_width(upx(2)),
        ))?,
        Swatch::DashedWide(c, width) => area.draw(&DashedPathElement::new(
            vec![at, end],
            px(7),
            px(4),
            c.stroke_width(upx(width)),
        ))?,
        Swatch::Dotted(c) => area.draw(&DashedPathElement::new(
            vec![at, end],
            px(2),
            px(3),
            c.stroke_width(upx(2)),
        ))?,
        Swatch::SolidDashed(c, width) => {
            let style = c.stroke_width(upx(width));
            area.draw(&PathElement::new(vec![at, (at.0 + px(10), at.1)], style))?;
            area.draw(&DashedPathElement::new(
                vec![(at.0 + px(14), at.1), end],
                px(4),
                px(2),
                style,
            ))?
        }
        Swatch::Fill(c) => area.draw(&Rectangle::new(
            [(at.0, at.1 - px(5)), (end.0, at.1 + px(5))],
            c.mix(0.35).filled(),
        ))?,
        Swatch::Mark(c) => area.draw(&Rectangle::new(
            [(at.0 + px(8), at.1 - px(4)), (at.0 + px(16), at.1 + px(4))],
            c.filled(),
        ))?,
        Swatch::Ring(c) => area.draw(
            &(EmptyElement::at((at.0 + px(12), at.1))
                + PathElement::new(square_ring(px(7)), c.stroke_width(upx(2)))),
        )?,
        Swatch::Dot(c) => area.draw(&Circle::new((at.0 + px(12), at.1), upx(5), c.filled()))?,
    }
    Ok(())
}

/// The closed outline of a square `half` from its centre to a side, about (0, 0): plotters'
/// SVG backend writes an outlined rectangle without its stroke width.
pub(super) fn square_ring(half: i32) -> Vec<(i32, i32)> {
    vec![
        (-half, -half),
        (half, -half),
        (half, half),
        (-half, half),
        (-half, -half),
    ]
}

/// Space above and below a key's rows, drawing units.
pub(super) const KEY_PAD: u32 = 10 * FINE;

/// The width a key's rows flow across: the plot's, from its left axis.
pub(super) fn key_width() -> u32 {
    FULL_WIDTH - 2 * MARGIN - Y_LABEL_AREA
}

/// The height of a key of `entries` below a plot, with its padding, drawing units.
pub(super) fn key_height(entries: &[(String, Swatch)]) -> u32 {
    key_rows(entries, key_width()) as u32 * KEY_ROW + KEY_PAD
}

/// The height of a key of `entries` below a plot, with its padding, page pixels.
pub(super) fn key_height_px(entries: &[(String, Swatch)]) -> u32 {
    key_height(entries).div_ceil(FINE)
}

/// A key below a plot, starting under its left axis.
pub(super) fn key_below(band: &Area, entries: &[(String, Swatch)]) -> DrawResult {
    let (w, _) = band.dim_in_pixel();
    let (_, band) = band.split_horizontally(Y_LABEL_AREA.min(w) as i32);
    draw_key(&band, entries)
}

/// `area` split into the plot and a band below it for a key of `entries`.
pub(super) fn with_key_band<'a>(
    area: &Area<'a>,
    entries: &[(String, Swatch)],
) -> (Area<'a>, Area<'a>) {
    let (_, h) = area.dim_in_pixel();
    area.split_vertically(h.saturating_sub(key_height(entries)).max(1))
}

/// Render into an SVG string `size` page pixels; plot errors name the file. `draw` gets an
/// area [`FINE`] times finer, and the SVG's `viewBox` maps it back onto the page.
pub(super) fn render(
    file: &str,
    size: (u32, u32),
    draw: impl FnOnce(&Area) -> DrawResult,
) -> Result<String, ReportError> {
    let fine = (upx(size.0), upx(size.1));
    let mut svg = String::new();
    let result = {
        let root = SVGBackend::with_string(&mut svg, fine).into_drawing_area();
        draw(&root).and_then(|_| root.present().map_err(Into::into))
    };
    result.map_err(|e| ReportError::Plot {
        name: file.to_string(),
        message: e.to_string(),
    })?;
    let header = format!(r#"<svg width="{}" height="{}" "#, fine.0, fine.1);
    let page = format!(r#"<svg width="{}" height="{}" "#, size.0, size.1);
    Ok(replace_markers(&svg.replacen(&header, &page, 1)))
}

/// The text that stands for markup in plotters' output until [`replace_markers`] puts it in.
const MARKER: &str = "flapsynth-markup:";

/// Write `markup` into the SVG at this point of the drawing (plotters writes only what it
/// draws: the markup rides in a text element that [`render`] replaces).
fn markup<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, markup: &str) -> DrawResult
where
    DB::ErrorType: 'static,
{
    area.draw_text(&format!("{MARKER}{markup}"), &font(1.0), (0, 0))?;
    Ok(())
}

/// Plotters' text elements that carry markup replaced by it (the markup unescaped).
fn replace_markers(svg: &str) -> String {
    let lines: Vec<&str> = svg.lines().collect();
    let mut out = String::with_capacity(svg.len());
    let mut i = 0;
    while i < lines.len() {
        if i + 2 < lines.len()
            && lines[i].starts_with("<text")
            && lines[i + 1].starts_with(MARKER)
            && lines[i + 2] == "</text>"
        {
            let m = &lines[i + 1][MARKER.len()..];
            out.push_str(
                &m.replace("&quot;", "\"")
                    .replace("&lt;", "<")
                    .replace("&gt;", ">")
                    .replace("&amp;", "&"),
            );
            out.push('\n');
            i += 3;
            continue;
        }
        out.push_str(lines[i]);
        out.push('\n');
        i += 1;
    }
    out
}

/// Whatever `draw` draws, inside `<g class="{class}">` in the SVG: `legend` marks a key,
/// `data` what a plot shows, so that readers of the SVG (and the render test) find them.
pub(super) fn group(area: &Area, class: &str, draw: impl FnOnce() -> DrawResult) -> DrawResult {
    markup(area, &format!(r#"<g class="{class}">"#))?;
    let drawn = draw();
    markup(area, "</g>")?;
    drawn
}

/// Mark a chart's plotting area in the SVG: an empty `<rect class="plot-area">` over it.
pub(super) fn mark_plot_area<DB, X, Y>(chart: &ChartContext<DB, Cartesian2d<X, Y>>) -> DrawResult
where
    DB: DrawingBackend,
    DB::ErrorType: 'static,
    X: Ranged,
    Y: Ranged,
{
    let plot = chart.plotting_area();
    let (x, y) = plot.get_base_pixel();
    let (w, h) = plot.dim_in_pixel();
    markup(
        &plot.strip_coord_spec(),
        &format!(
            r#"<rect class="plot-area" x="{x}" y="{y}" width="{w}" height="{h}" fill="none" stroke="none"/>"#
        ),
    )
}

/// The sans-serif of every plot at `size` page pixels (as plotters counts a font's size).
pub(super) fn font(size: f64) -> TextStyle<'static> {
    (FONT, size * f64::from(FINE)).into_font().color(&INK)
}

/// The height in pixels of a line set in `font(13.0)`, as the SVG backend writes it.
pub(super) const TEXT_HEIGHT: i32 = px(10);

/// The width in pixels of `text` set in `font(size)`, from the advance widths of a
/// Helvetica-metric sans-serif (Arial, Liberation Sans), in em. Plotters' own estimate counts
/// bytes at a fixed width and so overshoots; its SVG backend writes the font at `size / 1.24`.
pub(super) fn text_width(text: &str, size: f64) -> i32 {
    let em: f64 = text
        .chars()
        .map(|c| match c {
            'i' | 'j' | 'l' => 0.222,
            ' ' | '.' | ',' | ':' | ';' | '/' | 'f' | 't' | 'I' | '!' => 0.278,
            'r' | '-' | '(' | ')' | '[' | ']' | '²' => 0.333,
            '°' => 0.4,
            'c' | 'k' | 's' | 'v' | 'x' | 'y' | 'z' | 'J' => 0.5,
            'w' => 0.722,
            'm' => 0.833,
            '0'..='9' | 'a'..='z' | '_' => 0.556,
            '+' | '=' | '<' | '>' => 0.584,
            'F' | 'T' | 'Z' => 0.611,
            'C' | 'D' | 'H' | 'N' | 'R' | 'U' => 0.722,
            'G' | 'O' | 'Q' => 0.778,
            'M' => 0.833,
            '%' => 0.889,
            'W' => 0.944,
            _ => 0.667,
        })
        .sum();
    (em * size / 1.24 * f64::from(FINE)).ceil() as i32
}

/// Title and subtitle lines at the top; the rest of the area below them, inside the margin.
pub(super) fn titled<'a>(
    root: &Area<'a>,
    title: &str,
    subtitle: &str,
) -> Result<Area<'a>, Box<dyn std::error::Error>> {
    root.fill(&WHITE)?;
    let mut area = title_line(root, title, font(20.0))?;
    if !subtitle.is_empty() {
        area = title_line(&area, subtitle, font(13.0).color(&GREY))?;
    }
    Ok(area.margin(0, MARGIN, MARGIN, MARGIN))
}

/// `text` centred at the top of `area` in `style`; the area below it.
pub(super) fn title_line<'a>(
    area: &Area<'a>,
    text: &str,
    style: TextStyle,
) -> Result<Area<'a>, Box<dyn std::error::Error>> {
    let (w, _) = area.dim_in_pixel();
    let height = (style.font.get_size() / 1.24).ceil() as i32;
    area.draw_text(
        text,
        &style.pos(Pos::new(HPos::Center, VPos::Top)),
        (w as i32 / 2, px(5)),
    )?;
    Ok(area.split_vertically(height + px(10)).1)
}

// ----------------------------------------------------------------------------------------
// Hand-written SVG (the SMIL animations)

/// `text` with the characters XML reserves escaped.
pub(super) fn escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// A hex SVG colour.
pub(super) fn hex(c: RGBColor) -> String {
    format!("#{:02X}{:02X}{:02X}", c.0, c.1, c.2)
}

/// The start of a hand-written SVG page `width` by `height` px: the `<svg>` element, its
/// `<title>` (`tooltip`, escaped), a white background, `title` centred at the top and each
/// of `lines` (text, baseline px) centred below it in grey.
pub(super) fn svg_head(
    out: &mut String,
    (width, height): (f64, f64),
    title: &str,
    tooltip: &str,
    lines: &[(&str, u32)],
) -> std::fmt::Result {
    use std::fmt::Write;
    let (w, h) = (num(width, 0), num(height, 0));
    writeln!(
        out,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}">"#
    )?;
    writeln!(out, "<title>{}</title>", escape(tooltip))?;
    writeln!(
        out,
        r##"<rect x="0" y="0" width="{w}" height="{h}" fill="#FFFFFF"/>"##
    )?;
    let centre = num(width / 2.0, 1);
    writeln!(
        out,
        r#"<text x="{centre}" y="26" font-family="sans-serif" font-size="19" text-anchor="middle" fill="{}">{}</text>"#,
        hex(INK),
        escape(title)
    )?;
    for (line, y) in lines {
        writeln!(
            out,
            r#"<text x="{centre}" y="{y}" font-family="sans-serif" font-size="13" text-anchor="middle" fill="{}">{}</text>"#,
            hex(GREY),
            escape(line)
        )?;
    }
    Ok(())
}

/// The `keyTimes` of frames at `times` (fractions of the loop, the first 0 and the last 1),
/// to `decimals`.
pub(super) fn key_times(times: &[f64], decimals: usize) -> String {
    times
        .iter()
        .enumerate()
        .map(|(i, &t)| match i {
            0 => "0".to_string(),
            _ if i + 1 == times.len() => "1".to_string(),
            _ => num(t, decimals),
        })
        .collect::<Vec<_>>()
        .join(";")
}

/// An `<animate>` of `attribute` through `values` at `key_times`, linear between them and
/// looping every `dur`.
pub(super) fn animate_element(attribute: &str, dur: &str, key_times: &str, values: &str) -> String {
    format!(
        r#"<animate attributeName="{attribute}" dur="{dur}" repeatCount="indefinite" calcMode="linear" keyTimes="{key_times}" values="{values}"/>"#
    )
}

/// A progress bar `width` px wide at (`x`, `y`): a light track and a bar of `fill` growing
/// across it every `dur`.
pub(super) fn progress_bar(
    out: &mut String,
    (x, y): (f64, f64),
    width: f64,
    dur: &str,
    fill: &str,
) -> std::fmt::Result {
    use std::fmt::Write;
    let (x, y, width) = (num(x, 1), num(y, 1), num(width, 1));
    writeln!(
        out,
        r##"<rect x="{x}" y="{y}" width="{width}" height="5" fill="#EBEBEB"/>"##
    )?;
    writeln!(
        out,
        r#"<rect id="progress" x="{x}" y="{y}" width="0" height="5" fill="{fill}">"#
    )?;
    writeln!(
        out,
        r#"<animate attributeName="width" dur="{dur}" repeatCount="indefinite" values="0;{width}"/>"#
    )?;
    writeln!(out, "</rect>")
}

/// Cut a polyline to the rectangle `x` by `y`, keeping the pieces inside.
pub fn clip(run: &[(f64, f64)], x: (f64, f64), y: (f64, f64)) -> Vec<Run> {
    let mut pieces: Vec<Run> = Vec::new();
    let mut current: Run = Vec::new();
    let inside = |p: (f64, f64)| p.0 >= x.0 && p.0 <= x.1 && p.1 >= y.0 && p.1 <= y.1;
    if run.len() == 1 && inside(run[0]) {
        return vec![run.to_vec()];
    }
    for w in run.windows(2) {
        let (p, q) = (w[0], w[1]);
        let Some((a, b)) = clip_segment(p, q, x, y) else {
            if !current.is_empty() {
                pieces.push(std::mem::take(&mut current));
            }
            continue;
        };
        if current.last() != Some(&a) {
            if !current.is_empty() {
                pieces.push(std::mem::take(&mut current));
            }
            current.push(a);
        }
        current.push(b);
        if b != q {
            pieces.push(std::mem::take(&mut current));
        }
    }
    if !current.is_empty() {
        pieces.push(current);
    }
    pieces
}

/// Cut a closed polygon to the rectangle `x` by `y` (Sutherland-Hodgman); empty when nothing
/// of it is inside.
pub fn clip_polygon(polygon: &[(f64, f64)], x: (f64, f64), y: (f64, f64)) -> Run {
    type Inside = fn((f64, f64), f64) -> bool;
    type Cross = fn((f64, f64), (f64, f64), f64) -> (f64, f64);
    let at_x: Cross = |p, q, c| (c, p.1 + (q.1 - p.1) * (c - p.0) / (q.0 - p.0));
    let at_y: Cross = |p, q, c| (p.0 + (q.0 - p.0) * (c - p.1) / (q.1 - p.1), c);
    let edges: [(Inside, Cross, f64); 4] = [
        (|p, c| p.0 >= c, at_x, x.0),
        (|p, c| p.0 <= c, at_x, x.1),
        (|p, c| p.1 >= c, at_y, y.0),
        (|p, c| p.1 <= c, at_y, y.1),
    ];
    let mut out: Run = polygon.to_vec();
    for (inside, cross, c) in edges {
        let input = std::mem::take(&mut out);
        let n = input.len();
        for i in 0..n {
            let (p, q) = (input[i], input[(i + 1) % n]);
            match (inside(p, c), inside(q, c)) {
                (true, true) => out.push(q),
                (true, false) => out.push(cross(p, q, c)),
                (false, true) => {
                    out.push(cross(p, q, c));
                    out.push(q);
                }
                (false, false) => {}
            }
        }
    }
    out.retain(|p| p.0.is_finite() && p.1.is_finite());
    out
}

/// Liang-Barsky clipping of the segment `p -> q`.
fn clip_segment(
    p: (f64, f64),
    q: (f64, f64),
    x: (f64, f64),
    y: (f64, f64),
) -> Option<((f64, f64), (f64, f64))> {
    let (dx, dy) = (q.0 - p.0, q.1 - p.1);
    let (mut t0, mut t1) = (0.0_f64, 1.0_f64);
    for (denominator, numerator) in [
        (-dx, p.0 - x.0),
        (dx, x.1 - p.0),
        (-dy, p.1 - y.0),
        (dy, y.1 - p.1),
    ] {
        if denominator == 0.0 {
            if numerator < 0.0 {
                return None;
            }
        } else {
            let t = numerator / denominator;
            if denominator < 0.0 {
                t0 = t0.max(t);
            } else {
                t1 = t1.min(t);
            }
        }
    }
    if t0 > t1 || !(t0.is_finite() && t1.is_finite()) {
        return None;
    }
    let at = |t: f64| {
        if t == 0.0 {
            p
        } else if t == 1.0 {
            q
        } else {
            (p.0 + t * dx, p.1 + t * dy)
        }
    };
    Some((at(t0), at(t1)))
}

// ----------------------------------------------------------------------------------------
// Mechanisms

/// The outline of a rigid link through `points`: a segment, or the polygon through its points
/// in order of angle about their centroid (closed).
pub(super) fn outline(points: &[(f64, f64)]) -> Vec<(f64, f64)> {
    if points.len() <= 2 {
        return points.to_vec();
    }
    let n = points.len() as f64;
    let c = (
        points.iter().map(|p| p.0).sum::<f64>() / n,
        points.iter().map(|p| p.1).sum::<f64>() / n,
    );
    let mut sorted = points.to_vec();
    sorted.sort_by(|a, b| {
        let ka = (a.1 - c.1).atan2(a.0 - c.0);
        let kb = (b.1 - c.1).atan2(b.0 - c.0);
        ka.total_cmp(&kb)
    });
    sorted.push(sorted[0]);
    sorted
}

/// A ground point (drawn as a ground pivot; its path is a single spot).
pub(super) fn is_fixed(m: &Mechanism, i: usize) -> bool {
    matches!(m.placements().get(i), Some(Placement::Fixed(_)))
}

/// A ground pivot: a small triangle under the joint standing on a hatched base.
pub(super) fn draw_ground_pivot(plot: &Plot, p: (f64, f64)) -> DrawResult {
    let triangle = vec![(0, 0), (px(-9), px(15)), (px(9), px(15))];
    plot.draw(&(EmptyElement::at(p) + Polygon::new(triangle.clone(), LIGHT_GREY.filled())))?;
    let mut closed = triangle;
    closed.push((0, 0));
    plot.draw(&(EmptyElement::at(p) + PathElement::new(closed, INK.stroke_width(upx(1)))))?;
    plot.draw(
        &(EmptyElement::at(p)
            + PathElement::new(
                vec![(px(-14), px(15)), (px(14), px(15))],
                INK.stroke_width(upx(2)),
            )),
    )?;
    for x in (-12..=14).step_by(6).map(px) {
        plot.draw(
            &(EmptyElement::at(p)
                + PathElement::new(
                    vec![(x, px(15)), (x - px(5), px(21))],
                    INK.stroke_width(upx(1)),
                )),
        )?;
    }
    Ok(())
}

/// Equal-scale ranges for a plot area of `w` by `h` pixels (minus the label areas) showing
/// `x` by `y` (mm): whichever axis has fewer mm per pixel is widened. Returns the ranges and
/// the scale, mm per pixel.
pub(super) fn equal_scale(
    area: (u32, u32),
    x: (f64, f64),
    y: (f64, f64),
) -> ((f64, f64), (f64, f64), f64) {
    let pw = f64::from(area.0.saturating_sub(Y_LABEL_AREA).max(1));
    let ph = f64::from(area.1.saturating_sub(X_LABEL_AREA).max(1));
    let scale = ((x.1 - x.0) / pw).max((y.1 - y.0) / ph);
    let (cx, cy) = (0.5 * (x.0 + x.1), 0.5 * (y.0 + y.1));
    (
        (cx - 0.5 * scale * pw, cx + 0.5 * scale * pw),
        (cy - 0.5 * scale * ph, cy + 0.5 * scale * ph),
        scale,
    )
}

/// A figure height (page pixels) that shows `x` by `y` (mm) at equal scale across the
/// standard width, with `overhead` page pixels of titles, labels and keys.
pub(super) fn equal_height(x: (f64, f64), y: (f64, f64), overhead: f64) -> u32 {
    let plot_w = f64::from(FULL_WIDTH - 2 * MARGIN - Y_LABEL_AREA) / f64::from(FINE);
    (plot_w * (y.1 - y.0) / (x.1 - x.0) + overhead).clamp(420.0, 1100.0) as u32
}

/// Grid, tick labels and axis titles of a drawing in mm.
pub(super) fn mm_mesh(chart: &mut Chart<RangedCoordf64>) -> DrawResult {
    {
        let mut mesh = chart.configure_mesh();
        fine_mesh(&mut mesh)
            .x_label_formatter(&tick_label)
            .y_label_formatter(&tick_label)
            .x_desc("x (mm)")
            .y_desc("y (mm)")
            .draw()?;
    }
    mark_plot_area(chart)
}

/// A titled drawing in mm: the key in a band `key_height` high below it, the window `x` by
/// `y` widened to one scale on both axes, its grid and axis titles drawn.
pub(super) fn mm_drawing<'b>(
    root: &Area<'b>,
    (title, subtitle): (&str, &str),
    key: &[(String, Swatch)],
    key_height: u32,
    (x, y): Window,
) -> Result<Chart<'b, 'b, RangedCoordf64>, Box<dyn std::error::Error>> {
    let area = titled(root, title, subtitle)?;
    let (_, h) = area.dim_in_pixel();
    let (area, band) = area.split_vertically(h.saturating_sub(key_height).max(1));
    let (_, band) = band.split_vertically(px(4));
    draw_key(&band, key)?;
    let ((x0, x1), (y0, y1), _) = equal_scale(area.dim_in_pixel(), x, y);
    let mut chart = ChartBuilder::on(&area)
        .x_label_area_size(X_LABEL_AREA)
        .y_label_area_size(Y_LABEL_AREA)
        .build_cartesian_2d(x0..x1, y0..y1)?;
    mm_mesh(&mut chart)?;
    Ok(chart)
}

/// The ranges `x` by `y` (mm) a drawing is cut to.
pub(super) type Window = ((f64, f64), (f64, f64));

/// Whether `p` lies in the window.
pub(super) fn in_window((x, y): Window, p: (f64, f64)) -> bool {
    p.0 >= x.0 && p.0 <= x.1 && p.1 >= y.0 && p.1 <= y.1
}

/// A polyline cut to the window.
pub(super) fn draw_clipped(
    plot: &Plot,
    pts: &[(f64, f64)],
    (x, y): Window,
    style: ShapeStyle,
) -> DrawResult {
    for piece in clip(pts, x, y) {
        plot.draw(&PathElement::new(piece, style))?;
    }
    Ok(())
}

/// The points of `link` in `pose`.
fn link_points(link: &Link, pose: &[(f64, f64)]) -> Vec<(f64, f64)> {
    link.points
        .iter()
        .filter_map(|p| pose.get(p.0).copied())
        .collect()
}

/// The moving links of each faint pose, thin and pale, cut to the window.
pub(super) fn draw_faint_poses(
    plot: &Plot,
    m: &Mechanism,
    faint: &[Vec<(f64, f64)>],
    window: Window,
    roles: &Roles,
) -> DrawResult {
    for pose in faint {
        for (index, link) in m.links().iter().enumerate() {
            if roles.is_ground(index) {
                continue;
            }
            let pts = link_points(link, pose);
            let color = roles.colours[index];
            draw_clipped(
                plot,
                &outline(&pts),
                window,
                color.mix(0.3).stroke_width(upx(1)),
            )?;
        }
    }
    Ok(())
}

/// The links of the bold pose cut to the window (ground dashed, multi-point links as
/// polygons filled at opacity `fill`), then the ground pivots inside it.
pub(super) fn draw_bold_pose(
    plot: &Plot,
    m: &Mechanism,
    pose: &[(f64, f64)],
    window: Window,
    fill: f64,
    roles: &Roles,
) -> DrawResult {
    let (x, y) = window;
    for (index, link) in m.links().iter().enumerate() {
        let pts = link_points(link, pose);
        let color = roles.colours[index];
        if roles.is_ground(index) {
            for piece in clip(&outline(&pts), x, y) {
                plot.draw(&DashedPathElement::new(
                    piece,
                    px(6),
                    px(4),
                    GREY.stroke_width(upx(1)),
                ))?;
            }
            continue;
        }
        if pts.len() > 2 {
            let mut ring = outline(&pts);
            ring.pop();
            let cut = clip_polygon(&ring, x, y);
            if cut.len() > 2 {
                plot.draw(&Polygon::new(cut, color.mix(fill).filled()))?;
            }
        }
        draw_clipped(plot, &outline(&pts), window, color.stroke_width(upx(3)))?;
    }
    for i in (0..m.point_count()).filter(|&i| is_fixed(m, i)) {
        if let Some(&p) = pose.get(i).filter(|&&p| in_window(window, p)) {
            draw_ground_pivot(plot, p)?;
        }
    }
    Ok(())
}

/// The joints of a pose where `show` holds: white discs ringed in ink.
pub(super) fn draw_joints(
    plot: &Plot,
    pose: &[(f64, f64)],
    show: impl Fn((f64, f64)) -> bool,
) -> DrawResult {
    for &p in pose.iter().filter(|&&p| show(p)) {
        plot.draw(&(EmptyElement::at(p) + Circle::new((0, 0), upx(4), WHITE.filled())))?;
        plot.draw(&(EmptyElement::at(p) + Circle::new((0, 0), upx(4), INK.stroke_width(upx(2)))))?;
    }
    Ok(())
}

/// A joint's name (or the names of joints drawn on one spot) and where it goes.
pub(super) struct JointLabel {
    /// The joint, mm.
    pub at: (f64, f64),
    pub text: String,
    /// Unit direction from the joint to the label, y up.
    pub direction: (f64, f64),
}

/// Where each joint's name goes: points that fall on the same spot share one label; the label
/// sits on the side facing away from the links at the joint (a unit direction, y up), and
/// beside (not under) a ground pivot, whose symbol hangs below it.
pub(super) fn joint_labels(m: &Mechanism, pose: &[(f64, f64)], mm_per_px: f64) -> Vec<JointLabel> {
    let same = 6.0 * f64::from(FINE) * mm_per_px;
    let fixed = |i: usize| is_fixed(m, i);
    let mut groups: Vec<(usize, Vec<usize>)> = Vec::new();
    for i in 0..pose.len().min(m.point_count()) {
        let p = pose[i];
        match groups.iter_mut().find(|(first, _)| {
            let q = pose[*first];
            (p.0 - q.0).hypot(p.1 - q.1) <= same
        }) {
            Some((_, members)) => members.push(i),
            None => groups.push((i, vec![i])),
        }
    }
    let mut labels: Vec<JointLabel> = groups
        .into_iter()
        .map(|(first, members)| {
            let p = pose[first];
            let mut away = (0.0, 0.0);
            for link in m.links() {
                if !link.points.iter().any(|id| members.contains(&id.0)) {
                    continue;
                }
                for q in link.points.iter().filter(|id| !members.contains(&id.0)) {
                    let Some(q) = pose.get(q.0) else { continue };
                    let (dx, dy) = (p.0 - q.0, p.1 - q.1);
                    let d = dx.hypot(dy);
                    if d > same {
                        away = (away.0 + dx / d, away.1 + dy / d);
                    }
                }
            }
            let mut n = away.0.hypot(away.1);
            if n < 1e-6 {
                away = (1.0, 1.0);
                n = 2f64.sqrt();
            }
            let mut dir = (away.0 / n, away.1 / n);
            if members.iter().any(|&i| fixed(i)) {
                // Beside the pivot, slightly raised, away from its links horizontally.
                let side = if dir.0 < 0.0 { -1.0 } else { 1.0 };
                dir = (side * 1.4, 0.5);
            }
            let names: Vec<&str> = members.iter().map(|&i| m.names()[i].as_str()).collect();
            JointLabel {
                at: p,
                text: names.join(", "),
                direction: dir,
            }
        })
        .collect();
    // Move a label that would cover one placed before it: to the other side, then above or
    // below; where every side is taken it keeps its first place.
    let mut placed: Vec<[f64; 4]> = Vec::with_capacity(labels.len());
    for label in &mut labels {
        let (dx, dy) = label.direction;
        let candidates = [
            (dx, dy),
            (-dx, dy),
            (dx, -dy),
            (-dx, -dy),
            (0.0, 1.0),
            (0.0, -1.0),
        ];
        let free = candidates.into_iter().find(|&d| {
            let b = label_box(label.at, &label.text, d, mm_per_px);
            !placed
                .iter()
                .any(|q| b[0] < q[2] && q[0] < b[2] && b[1] < q[3] && q[1] < b[3])
        });
        if let Some(d) = free {
            label.direction = d;
        }
        placed.push(label_box(label.at, &label.text, label.direction, mm_per_px));
    }
    labels
}

/// Offset of a joint label from its joint along its direction, page pixels.
pub(super) const LABEL_OFFSET_PX: u32 = 10;
/// Offset of a joint label from its joint along its direction, drawing units.
const LABEL_OFFSET: f64 = (LABEL_OFFSET_PX * FINE) as f64;
/// Font size of joint labels.
const LABEL_FONT: f64 = 15.0;

/// How a label in direction `(dx, dy)` is anchored: beside, above or below its offset point.
pub(super) fn label_anchor((dx, dy): (f64, f64)) -> (HPos, VPos) {
    let h = if dx > 0.35 {
        HPos::Left
    } else if dx < -0.35 {
        HPos::Right
    } else {
        HPos::Center
    };
    let v = if dy > 0.35 {
        VPos::Bottom
    } else if dy < -0.35 {
        VPos::Top
    } else {
        VPos::Center
    };
    (h, v)
}

/// The box a label covers, mm (x0, y0, x1, y1, y up).
fn label_box(at: (f64, f64), text: &str, direction: (f64, f64), mm_per_px: f64) -> [f64; 4] {
    let (w, h) = (
        text_width(text, LABEL_FONT) as f64 * mm_per_px,
        LABEL_FONT / 1.24 * f64::from(FINE) * mm_per_px,
    );
    let (x, y) = (
        at.0 + direction.0 * LABEL_OFFSET * mm_per_px,
        at.1 + direction.1 * LABEL_OFFSET * mm_per_px,
    );
    let (h_pos, v_pos) = label_anchor(direction);
    let x0 = match h_pos {
        HPos::Left => x,
        HPos::Right => x - w,
        HPos::Center => x - w / 2.0,
    };
    let y0 = match v_pos {
        VPos::Bottom => y,
        VPos::Top => y - h,
        VPos::Center => y - h / 2.0,
    };
    [x0, y0, x0 + w, y0 + h]
}

/// Every joint's name beside it ([`joint_labels`]), placed on the side facing away from its
/// links; only the labels whose joint passes `keep`.
pub(super) fn draw_joint_labels(
    plot: &Plot,
    m: &Mechanism,
    pose: &[(f64, f64)],
    mm_per_px: f64,
    keep: impl Fn((f64, f64)) -> bool,
) -> DrawResult {
    for JointLabel {
        at: anchor,
        text,
        direction: (dx, dy),
    } in joint_labels(m, pose, mm_per_px)
        .into_iter()
        .filter(|l| keep(l.at))
    {
        let (h, v) = label_anchor((dx, dy));
        let offset = (
            (dx * LABEL_OFFSET).round() as i32,
            (-dy * LABEL_OFFSET).round() as i32,
        );
        plot.draw(
            &(EmptyElement::at(anchor)
                + Text::new(text, offset, font(LABEL_FONT).pos(Pos::new(h, v)))),
        )?;
    }
    Ok(())
}

// ----------------------------------------------------------------------------------------
// Curves against crank angle

/// Crank angle, 0 to 360 deg, ticked every 45 deg (every 15 deg for light grid lines).
#[derive(Clone)]
pub struct CrankAxis;

impl Ranged for CrankAxis {
    type FormatOption = plotters::coord::ranged1d::DefaultFormatting;
    type ValueType = f64;

    fn map(&self, value: &f64, limit: (i32, i32)) -> i32 {
        let t = (value / 360.0).clamp(-1.0, 2.0);
        limit.0 + (t * f64::from(limit.1 - limit.0)).round() as i32
    }

    fn key_points<Hint: plotters::coord::ranged1d::KeyPointHint>(&self, hint: Hint) -> Vec<f64> {
        let most = hint.max_num_points();
        let step = if hint.weight().allow_light_points() && most >= 25 {
            15.0
        } else if most >= 9 {
            45.0
        } else if most >= 5 {
            90.0
        } else {
            180.0
        };
        let n = (360.0 / step) as usize;
        (0..=n).map(|k| step * k as f64).collect()
    }

    fn range(&self) -> std::ops::Range<f64> {
        0.0..360.0
    }
}

/// Crank angles and evaluation counts are labelled as whole numbers.
pub(super) fn crank_label(x: &f64) -> String {
    format!("{x:.0}")
}

/// Grid, tick labels (x as whole numbers) and axis titles.
pub(super) fn mesh<X>(chart: &mut Chart<X>, x: &str, y: &str) -> DrawResult
where
    X: Ranged<ValueType = f64> + ValueFormatter<f64>,
{
    mesh_with(chart, x, y, &crank_label)
}

/// Grid, tick labels (x by `x_label`) and axis titles.
pub(super) fn mesh_with<X>(
    chart: &mut Chart<X>,
    x: &str,
    y: &str,
    x_label: &dyn Fn(&f64) -> String,
) -> DrawResult
where
    X: Ranged<ValueType = f64> + ValueFormatter<f64>,
{
    mesh_xy(chart, (x, y), x_label, &tick_label)
}

/// Grid, tick labels (x by `x_label`, y by `y_label`) and axis titles.
pub(super) fn mesh_xy<X>(
    chart: &mut Chart<X>,
    (x, y): (&str, &str),
    x_label: &dyn Fn(&f64) -> String,
    y_label: &dyn Fn(&f64) -> String,
) -> DrawResult
where
    X: Ranged<ValueType = f64> + ValueFormatter<f64>,
{
    let x_tick = |v: &f64| unsigned_zero(x_label(v));
    let y_tick = |v: &f64| unsigned_zero(y_label(v));
    {
        let mut mesh = chart.configure_mesh();
        fine_mesh(&mut mesh)
            .x_label_formatter(&x_tick)
            .y_label_formatter(&y_tick)
            .x_desc(x)
            .y_desc(y)
            .light_line_style(RGBColor(242, 242, 242).stroke_width(upx(1)))
            .draw()?;
    }
    mark_plot_area(chart)
}

/// The lengths of a mesh in drawing units (tick marks, axis, grid lines) and its fonts.
pub(super) fn fine_mesh<'m, 'a, 'b, X, Y, DB>(
    mesh: &'m mut MeshStyle<'a, 'b, X, Y, DB>,
) -> &'m mut MeshStyle<'a, 'b, X, Y, DB>
where
    X: Ranged,
    Y: Ranged,
    DB: DrawingBackend,
{
    mesh.set_all_tick_mark_size(px(5))
        .axis_style(BLACK.stroke_width(upx(1)))
        .label_style(font(13.0))
        .axis_desc_style(font(14.0))
        .light_line_style(RGBColor(240, 240, 240).stroke_width(upx(1)))
        .bold_line_style(RGBColor(225, 225, 225).stroke_width(upx(1)))
}

/// A tick label of a value axis: plotters' own, with no minus sign on a zero ("-0.0").
pub(super) fn tick_label(v: &f64) -> String {
    unsigned_zero(<RangedCoordf64 as ValueFormatter<f64>>::format(v))
}

/// `text` without the minus sign of a negative zero ("-0.00" reads "0.00").
pub(super) fn unsigned_zero(text: String) -> String {
    match text.strip_prefix('-') {
        Some(rest) if !rest.is_empty() && rest.chars().all(|c| c == '0' || c == '.') => {
            rest.to_string()
        }
        _ => text,
    }
}

/// Where to anchor a note beside a point at `x` of an axis running 0 to `end`.
pub(super) fn hpos_in(x: f64, end: f64) -> (HPos, i32) {
    let t = if end > 0.0 { x / end } else { 0.5 };
    if t < 0.14 {
        (HPos::Left, px(6))
    } else if t > 0.86 {
        (HPos::Right, px(-6))
    } else {
        (HPos::Center, 0)
    }
}

/// Runs drawn dashed (7 px dashes, 4 px gaps).
pub(super) fn draw_dashed<X>(chart: &mut Chart<X>, runs: &[Run], style: ShapeStyle) -> DrawResult
where
    X: Ranged<ValueType = f64>,
{
    for run in runs {
        chart.draw_series([DashedPathElement::new(
            run.iter().copied(),
            px(7),
            px(4),
            style,
        )])?;
    }
    Ok(())
}

/// Runs drawn as lines.
pub(super) fn draw_line<X>(chart: &mut Chart<X>, runs: &[Run], style: ShapeStyle) -> DrawResult
where
    X: Ranged<ValueType = f64>,
{
    for run in runs {
        chart.draw_series(LineSeries::new(run.iter().copied(), style))?;
    }
    Ok(())
}

/// The chart of a transmission angle against crank angle over `y` (deg), with the allowed
/// `window` (deg) shaded and its limits drawn.
pub(super) fn transmission_chart<'a, 'b>(
    area: &'a Area<'b>,
    y: (f64, f64),
    window: (f64, f64),
) -> Result<Chart<'a, 'b, CrankAxis>, Box<dyn std::error::Error>> {
    let mut chart = ChartBuilder::on(area)
        .x_label_area_size(X_LABEL_AREA)
        .y_label_area_size(Y_LABEL_AREA)
        .build_cartesian_2d(CrankAxis, y.0..y.1)?;
    mesh(&mut chart, "crank angle (deg)", "transmission angle (deg)")?;
    let band = (window.0.max(y.0), window.1.min(y.1));
    if band.0 < band.1 {
        chart.draw_series([Rectangle::new(
            [(0.0, band.0), (360.0, band.1)],
            BAND.mix(0.12).filled(),
        )])?;
    }
    for limit in [window.0, window.1] {
        if limit >= y.0 && limit <= y.1 {
            chart.draw_series(LineSeries::new(
                [(0.0, limit), (360.0, limit)],
                BAND.stroke_width(upx(2)),
            ))?;
        }
    }
    Ok(chart)
}

/// The box a note covers about its point (drawing units, y down): the note above or below
/// the point, anchored at `hpos` with that horizontal offset, with its pale margin.
fn note_box(note: &str, above: bool, (h, dx): (HPos, i32)) -> [i32; 4] {
    let (w, t) = (text_width(note, 13.0), TEXT_HEIGHT);
    let dy = if above { px(-9) } else { px(9) };
    let x0 = match h {
        HPos::Left => dx,
        HPos::Right => dx - w,
        HPos::Center => dx - w / 2,
    };
    let y0 = if above { dy - t } else { dy };
    [x0 - px(3), y0 - px(2), x0 + w + px(3), y0 + t + px(2)]
}

/// A marked point in `color`, with `note` beside it (above or below, anchored at `hpos`
/// with that horizontal offset) on a pale box that keeps it legible over grid and limit lines.
pub(super) fn annotate<X>(
    chart: &mut Chart<X>,
    at: (f64, f64),
    color: RGBColor,
    note: Option<String>,
    above: bool,
    hpos: (HPos, i32),
) -> DrawResult
where
    X: Ranged<ValueType = f64>,
{
    if !(at.0.is_finite() && at.1.is_finite()) {
        return Ok(());
    }
    chart.draw_series([EmptyElement::at(at) + Circle::new((0, 0), upx(5), color.filled())])?;
    if let Some(note) = note {
        let (h, dx) = hpos;
        let (v, dy) = if above {
            (VPos::Bottom, px(-9))
        } else {
            (VPos::Top, px(9))
        };
        let style = font(13.0).color(&color).pos(Pos::new(h, v));
        let b = note_box(&note, above, hpos);
        chart.draw_series([EmptyElement::at(at)
            + Rectangle::new([(b[0], b[1]), (b[2], b[3])], WHITE.mix(0.85).filled())])?;
        chart.draw_series([EmptyElement::at(at) + Text::new(note, (dx, dy), style)])?;
    }
    Ok(())
}

/// [`annotate`], the note moved off the notes already `placed` on the chart (boxes in
/// drawing units): to the other side vertically, then horizontally, then both, keeping it
/// inside the plot; where every place is taken it keeps the one asked for. Its box joins
/// `placed`.
pub(super) fn annotate_apart<X>(
    chart: &mut Chart<X>,
    at: (f64, f64),
    color: RGBColor,
    note: String,
    (above, hpos): (bool, (HPos, i32)),
    placed: &mut Vec<[i32; 4]>,
) -> DrawResult
where
    X: Ranged<ValueType = f64>,
{
    if !(at.0.is_finite() && at.1.is_finite()) {
        return Ok(());
    }
    let (x, y) = chart.backend_coord(&at);
    let (cols, rows) = chart.plotting_area().get_pixel_range();
    let flipped = match hpos {
        (HPos::Left, dx) => (HPos::Right, -dx),
        (HPos::Right, dx) => (HPos::Left, -dx),
        centre => centre,
    };
    let candidates = [
        (above, hpos),
        (!above, hpos),
        (above, flipped),
        (!above, flipped),
    ];
    let page_box = |(a, h): (bool, (HPos, i32))| {
        let b = note_box(&note, a, h);
        [x + b[0], y + b[1], x + b[2], y + b[3]]
    };
    let fits = |b: &[i32; 4]| {
        b[0] >= cols.start && b[2] <= cols.end && b[1] >= rows.start && b[3] <= rows.end
    };
    let free = |b: &[i32; 4]| {
        !placed
            .iter()
            .any(|q| b[0] < q[2] && q[0] < b[2] && b[1] < q[3] && q[1] < b[3])
    };
    let chosen = candidates
        .iter()
        .copied()
        .find(|&c| {
            let b = page_box(c);
            fits(&b) && free(&b)
        })
        .unwrap_or(candidates[0]);
    placed.push(page_box(chosen));
    annotate(chart, at, color, Some(note), chosen.0, chosen.1)
}

// ----------------------------------------------------------------------------------------
// Convergence

/// What the convergence plot shows: all in objective units (deg), the sign of the objective.
pub struct Convergence<'a> {
    /// Plot title.
    pub title: &'a str,
    /// Y-axis label, with unit.
    pub objective_label: &'a str,
    /// (evaluations, best feasible objective) at each improvement.
    pub feasible_progress: &'a [(usize, f64)],
    /// Per run: (evaluations, best objective-equivalent merit) over its iterations.
    pub runs: Vec<Run>,
    /// Evaluations spent in total (the x-axis extent).
    pub evaluations: usize,
    /// The reported optimum (NaN: none is marked).
    pub optimum: f64,
}

/// Best feasible objective against evaluations as a step line, each run's best merit faint
/// behind it (cut to the axis range: penalised merits can be far off), the optimum marked.
pub fn convergence(file: &str, c: &Convergence) -> Result<String, ReportError> {
    let progress: Vec<(f64, f64)> = c
        .feasible_progress
        .iter()
        .map(|&(e, o)| (e as f64, o))
        .filter(|p| p.0.is_finite() && p.1.is_finite())
        .collect();
    let end = c.evaluations.max(1) as f64;
    let end = progress.iter().map(|p| p.0).fold(end, f64::max);
    let mut step: Run = Vec::new();
    for (i, &(e, o)) in progress.iter().enumerate() {
        if i > 0 {
            step.push((e, progress[i - 1].1));
        }
        step.push((e, o));
    }
    if let Some(&(_, last)) = progress.last() {
        step.push((end, last));
    }
    let mut b = bounds(progress.iter().map(|p| p.1).chain([c.optimum]));
    if b.is_none() {
        // No feasible design seen: fall back to where each run ended.
        b = bounds(
            c.runs
                .iter()
                .filter_map(|r| r.last().map(|p| p.1))
                .filter(|v| v.abs() < 1e6),
        );
    }
    let (lo, hi) = padded(b, 0.0);
    let span = hi - lo;
    let y = (lo - 0.15 * span, hi + 0.35 * span);
    let x = (0.0, end * 1.02);
    let mut key = vec![(
        "best merit of each run".to_string(),
        Swatch::Line(FAINT_RUN, 1),
    )];
    if !step.is_empty() {
        key.push(("best feasible objective".to_string(), Swatch::Line(BEST, 2)));
    }
    let optimum_shown = c.optimum.is_finite() && c.optimum >= y.0 && c.optimum <= y.1;
    if optimum_shown {
        key.push((
            format!("reported optimum {}", num(c.optimum, 3)),
            Swatch::Dot(CRANK),
        ));
    }
    render(file, (WIDTH, 520 + key_height_px(&key)), |root| {
        let area = titled(
            root,
            c.title,
            "step: best feasible objective so far; faint: best merit of each run (penalised)",
        )?;
        let (area, band) = with_key_band(&area, &key);
        let mut chart = ChartBuilder::on(&area)
            .x_label_area_size(X_LABEL_AREA)
            .y_label_area_size(Y_LABEL_AREA)
            .build_cartesian_2d(x.0..x.1, y.0..y.1)?;
        mesh(&mut chart, "evaluations", c.objective_label)?;
        let plot = chart.plotting_area().strip_coord_spec();
        group(&plot, "data", || {
            for run in &c.runs {
                for piece in clip(run, x, y) {
                    chart.draw_series(LineSeries::new(piece, FAINT_RUN.stroke_width(upx(1))))?;
                }
            }
            for piece in clip(&step, x, y) {
                chart.draw_series(LineSeries::new(piece, BEST.stroke_width(upx(2))))?;
            }
            if optimum_shown {
                let at = (end, c.optimum);
                chart.draw_series([
                    EmptyElement::at(at) + Circle::new((0, 0), upx(5), CRANK.filled())
                ])?;
            }
            Ok(())
        })?;
        key_below(&band, &key)
    })
}

/// The faint lines of each run's merit.
const FAINT_RUN: RGBColor = RGBColor(185, 185, 185);

/// Colours of a mechanism's loops in transmission plots, in the analysis's order.
pub(super) const LOOP_COLOURS: [RGBColor; 6] = [
    RGBColor(31, 100, 190),
    RGBColor(200, 45, 45),
    RGBColor(25, 135, 60),
    RGBColor(230, 140, 20),
    RGBColor(140, 50, 170),
    RGBColor(20, 150, 160),
];

/// The crank torque over one crank turn: with the spring (when there is one), without it, and
/// the aerodynamic, inertial and gravity parts of the torque without it.
pub(super) fn crank_torque(
    file: &str,
    title: &str,
    loads: &crate::evaluate::Loads,
    nominal: Option<&crate::evaluate::Loads>,
) -> Result<String, ReportError> {
    let Some(crank) = loads.crank.as_ref() else {
        return Err(ReportError::Plot {
            name: file.into(),
            message: "no crank drives the wings".into(),
        });
    };
    let n = crank.total.len().max(1);
    let run = |v: &[f64]| -> Run {
        v.iter()
            .enumerate()
            .map(|(k, t)| (360.0 * k as f64 / n as f64, *t))
            .chain(v.first().map(|t| (360.0, *t)))
            .collect()
    };
    let mut series: Vec<(String, Run, RGBColor, u32)> = vec![
        (
            "aerodynamic part".into(),
            run(&crank.aero),
            LOOP_COLOURS[2],
            1,
        ),
        (
            "inertia part".into(),
            run(&crank.inertia),
            LOOP_COLOURS[3],
            1,
        ),
        (
            "gravity part".into(),
            run(&crank.gravity),
            LOOP_COLOURS[5],
            1,
        ),
        ("without the spring".into(), run(&crank.total), NOMINAL, 2),
    ];
    if let Some(torque) = nominal.and_then(|n| n.torque()) {
        series.insert(
            0,
            (
                "nominal design, as it runs".into(),
                run(torque),
                LIGHT_GREY,
                3,
            ),
        );
    }
    if let Some(s) = &loads.spring {
        series.push((
            format!(
                "with the spring ({:.3} N m/rad, rest {:.1}°)",
                s.stiffness,
                s.rest_angle.to_degrees()
            ),
            run(&s.torque),
            BEST,
            2,
        ));
    }
    lines_against_crank(
        file,
        (
            title,
            "torque the crank must supply (all wings), by virtual work through the linkage",
        ),
        "crank torque (N m)",
        &series,
        520,
    )
}

/// A colour for each aerodynamic term in the lift and thrust plot (the total is [`INK`]),
/// in the order of the model's terms: hues told apart on white and from each other.
const TERM_COLOURS: [RGBColor; 8] = [
    RGBColor(31, 100, 190),
    RGBColor(200, 45, 45),
    RGBColor(25, 135, 60),
    RGBColor(140, 50, 170),
    RGBColor(230, 140, 20),
    RGBColor(130, 85, 40),
    RGBColor(210, 60, 150),
    RGBColor(0, 150, 160),
];

/// One wing-set's lift (solid) and thrust (dashed) over one cycle against crank angle (every
/// wing): the total bold and black, each term of the aerodynamic model in its own colour, with
/// the cycle means in a key below the chart.
pub(super) fn lift_thrust(
    file: &str,
    title: &str,
    model: &str,
    loads: &crate::evaluate::Loads,
) -> Result<String, ReportError> {
    let wings = loads.wings as f64;
    let n = loads.aero.total.lift.len().max(1);
    let run = |v: &[f64]| -> Run {
        v.iter()
            .enumerate()
            .map(|(k, t)| (360.0 * k as f64 / n as f64, wings * t))
            .chain(v.first().map(|t| (360.0, wings * t)))
            .collect()
    };
    let mut rows: Vec<(String, &crate::aero::TermLoads, RGBColor, u32)> =
        vec![("total".to_string(), &loads.aero.total, INK, 2)];
    for (part, colour) in loads.aero.parts.iter().zip(TERM_COLOURS.iter().cycle()) {
        if loads.aero.terms.is_on(part.term) {
            rows.push((part.term.label().to_string(), &part.loads, *colour, 1));
        }
    }
    let (lo, hi) = padded(
        bounds(
            rows.iter()
                .flat_map(|(_, t, _, _)| t.lift.iter().chain(&t.thrust).map(|v| wings * v)),
        ),
        0.08,
    );
    let key: Vec<(String, Swatch)> = rows
        .iter()
        .map(|(name, t, colour, width)| {
            (
                format!(
                    "{name}: mean lift {} N, thrust {} N",
                    num(wings * t.mean.lift, 3),
                    num(wings * t.mean.thrust, 3)
                ),
                Swatch::SolidDashed(*colour, (*width).max(2)),
            )
        })
        .collect();
    render(file, (WIDTH, 460 + key_height_px(&key)), |root| {
        let area = titled(
            root,
            title,
            &format!(
                "{model}, every wing: lift (solid) perpendicular to the flight path, thrust \
                 (dashed) along it"
            ),
        )?;
        let (plot, band) = with_key_band(&area, &key);
        let mut chart = ChartBuilder::on(&plot)
            .x_label_area_size(X_LABEL_AREA)
            .y_label_area_size(Y_LABEL_AREA)
            .build_cartesian_2d(CrankAxis, lo..hi)?;
        mesh(&mut chart, "crank angle (deg)", "force (N)")?;
        let data = chart.plotting_area().strip_coord_spec();
        group(&data, "data", || {
            // Terms first, so the total is drawn over them.
            for (_, t, colour, width) in rows.iter().rev() {
                let style = colour.stroke_width(upx(*width) + FINE / 2);
                draw_line(&mut chart, &[run(&t.lift)], style)?;
                draw_dashed(&mut chart, &[run(&t.thrust)], style)?;
            }
            Ok(())
        })?;
        key_below(&band, &key)
    })
}

/// Labelled lines against crank angle over one turn, the y axis fitted to them, their key
/// below the chart.
fn lines_against_crank(
    file: &str,
    (title, subtitle): (&str, &str),
    y_label: &str,
    series: &[(String, Run, RGBColor, u32)],
    height: u32,
) -> Result<String, ReportError> {
    let (lo, hi) = padded(
        bounds(series.iter().flat_map(|(_, r, _, _)| r.iter().map(|p| p.1))),
        0.08,
    );
    let key: Vec<(String, Swatch)> = series
        .iter()
        .map(|(label, _, c, w)| (label.clone(), Swatch::Line(*c, *w)))
        .collect();
    render(file, (WIDTH, height + key_height_px(&key)), |root| {
        let area = titled(root, title, subtitle)?;
        let (area, band) = with_key_band(&area, &key);
        let mut chart = ChartBuilder::on(&area)
            .x_label_area_size(X_LABEL_AREA)
            .y_label_area_size(Y_LABEL_AREA)
            .build_cartesian_2d(CrankAxis, lo..hi)?;
        mesh(&mut chart, "crank angle (deg)", y_label)?;
        let data = chart.plotting_area().strip_coord_spec();
        group(&data, "data", || {
            for (_, r, c, w) in series {
                draw_line(&mut chart, std::slice::from_ref(r), c.stroke_width(upx(*w)))?;
            }
            Ok(())
        })?;
        key_below(&band, &key)
    })
}
