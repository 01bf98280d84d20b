//! Shape of a closed planar point path, such as a wing-tip or coupler-point path sampled over
//! one crank turn: its self-crossings, the lobes (loops) it splits into at those crossings,
//! each lobe's area, sense and centroid, its extent, and whether it is a figure-eight.
//!
//! The path is a polygon: samples `0..n`, the last joined back to the first. Coordinates are
//! metres, areas square metres; positive signed area means counter-clockwise.
//!
//! Method:
//! - Non-finite samples are skipped, and so is any sample within the tolerance of the sample
//!   kept before it (duplicates, and a closing copy of the first sample). The tolerance is
//!   [`RELATIVE_TOLERANCE`] times the larger side of the path's bounding box.
//! - Self-crossings are proper intersections of two non-adjacent segments (each strictly
//!   separates the other's ends), found with a uniform grid whose cells span a few segments
//!   (each segment is entered in the cells it passes through, and only segments sharing a
//!   cell are tested, so the work is near linear in the number of samples).
//! - Degenerate contacts (a sample within the tolerance of a segment it does not belong to:
//!   a path passing exactly through one of its own samples, or touching itself) are broken
//!   first by moving that sample a few tolerances, in the direction, among sixteen, that
//!   leaves the fewest crossings near it. Every small move leaves the same parity of
//!   crossings there, so a transversal passage keeps its one crossing and a tangential touch
//!   gets none. Once no contact is left, no orientation test that decides a crossing is
//!   within rounding of zero. Segments meeting at a grazing angle ([`GRAZING_SINE`]), or,
//!   where the path is a sampled smooth curve, at an angle no larger than it turns at their
//!   ends ([`SMOOTH_TURN`]), do not cross: a path that swings
//!   back along itself (a rocker point's arc, a stretch drawn twice) then has no crossings
//!   however its two passes interleave and however coarsely it is sampled.
//! - Lobes: the path is cut at a crossing whose two passages are nearest along the path (the
//!   loop between them goes first), giving two closed sub-paths; each sub-path that still
//!   crosses itself is cut again. A lobe is a sub-path without self-crossings; lobes of a path
//!   whose crossings interleave (as a trefoil's do) may cross one another. Cutting adds no
//!   edges, so the lobes' signed areas sum to the path's.
//! - Resolved lobes: where the path is a sampled curve, the samples bound how far the curve may
//!   stray from its chords, and two passes of one curve (or of one noisy curve) can enclose
//!   between them no more than that band times the length of their boundary (see
//!   `sampling_band`). A lobe enclosing no more than that is a sliver between two strands that
//!   coincide: it is no lobe, and each crossing on its boundary, where those strands meet, is
//!   no crossing. Such crossings are dropped and the lobes found again, until every lobe with
//!   a crossing on it encloses more; the whole path, when it has no crossing left, is a lobe
//!   only if it does too. So a path that runs back and forth along one curve (a rocker point,
//!   a wing tip whose fold follows the flap alone) has neither crossings nor lobes, however its
//!   two passes interleave, however coarsely it is sampled (a tight bend sampled a few times)
//!   and with noise on its samples; and the reported lobes' signed areas sum to the path's
//!   less the slivers' (within the same bands). A polygon drawn as such (fewer than half its
//!   samples on a sampled curve: corners every few samples) is taken as drawn, with no band.
//! - A figure-eight has exactly one crossing and two lobes of opposite senses, the smaller
//!   covering at least a given fraction of the bounding box:
//!   [`PathShape::figure_eight_margin`], the one definition the `figure_eight` constraint and
//!   the summary use too.

use crate::linkage::{cross, perp, Vec2};
use std::f64::consts::TAU;

/// Length tolerance relative to the larger side of the path's bounding box: samples closer
/// than this are merged, and a sample closer than this to another segment is a contact.
pub const RELATIVE_TOLERANCE: f64 = 1e-9;

/// A lobe counts toward [`PathShape::is_figure_eight`] only if its area is at least this
/// fraction of the path's bounding box (`width * height`), so that numerical specks do not.
pub const MIN_LOBE_FRACTION: f64 = 1e-6;

/// Two segments meeting at an angle whose sine is at most this (about 0.6 degrees) graze
/// rather than cross: the two passes of a path that swings back along itself, as the point of a
/// rocker does, meet only at such angles, and a loop this thin encloses nothing.
pub const GRAZING_SINE: f64 = 1e-2;

/// Directions tried when breaking a contact.
const NUDGE_DIRECTIONS: usize = 16;
/// Lengths of the moves tried when breaking a contact, in tolerances.
const NUDGE_STEPS: [f64; 4] = [4.0, 8.0, 16.0, 32.0];
/// Total move of one sample while breaking contacts, at most, in tolerances.
const MAX_SHIFT: f64 = 64.0;
/// Passes over all samples while breaking contacts.
const NUDGE_PASSES: usize = 4;
/// How far grid entries reach beyond their segments, in tolerances (covers every move).
const GRID_MARGIN: f64 = 128.0;

/// Direction in which a lobe is traversed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Sense {
    /// Positive enclosed area (y up).
    CounterClockwise,
    /// Negative enclosed area.
    Clockwise,
}

/// One self-crossing of the path.
///
/// A path parameter locates a point on the path in sample steps: `k + f` is the fraction `f`
/// of the way from sample `k` to the next sample kept (skipped samples count as steps), in
/// `[0, n)`.
#[derive(Debug, Clone, PartialEq)]
pub struct Crossing {
    /// Where the path crosses itself, m.
    pub point: Vec2,
    /// The samples that start the two crossing segments (a segment runs from its sample to
    /// the next sample kept), in the order of `params`.
    pub segments: [usize; 2],
    /// Path parameters of the two passages through the crossing, increasing.
    pub params: [f64; 2],
}

/// A stretch of the path: from parameter `start` forward over `length` sample steps,
/// wrapping from the last sample to the first.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PathSpan {
    /// Path parameter where the stretch begins.
    pub start: f64,
    /// How many sample steps it covers.
    pub length: f64,
}

/// A closed loop of the path between crossings.
#[derive(Debug, Clone, PartialEq)]
pub struct Lobe {
    /// Enclosed area, m^2, non-negative.
    pub area: f64,
    /// Shoelace area, m^2: positive when counter-clockwise.
    pub signed_area: f64,
    /// Counter-clockwise when `signed_area >= 0`.
    pub sense: Sense,
    /// Centroid of the enclosed region, m (within the lobe's bounding box, so within the
    /// path's).
    pub centroid: Vec2,
    /// The stretches of the path that make up the lobe, in traversal order, the first being
    /// the one that starts earliest. A lobe without crossings is the whole path.
    pub spans: Vec<PathSpan>,
    /// Indices into [`PathShape::crossings`] of the crossings on the lobe's boundary.
    pub crossings: Vec<usize>,
}

/// Everything [`analyze_path`] finds.
#[derive(Debug, Clone, PartialEq)]
pub struct PathShape {
    /// Self-crossings, by increasing first parameter.
    pub crossings: Vec<Crossing>,
    /// Lobes that enclose more than the sampling accounts for (see the module
    /// documentation), by increasing start parameter. Empty when fewer than three distinct
    /// samples remain, and for a path that only runs back and forth along one curve.
    pub lobes: Vec<Lobe>,
    /// Exactly one crossing and two lobes of opposite senses, each at least
    /// [`MIN_LOBE_FRACTION`] of `width * height`:
    /// `figure_eight_margin(MIN_LOBE_FRACTION) >= 0`.
    pub is_figure_eight: bool,
    /// Extent in x, m.
    pub width: f64,
    /// Extent in y, m.
    pub height: f64,
    /// Shoelace area of the whole path, m^2 (the sum of the lobes' signed areas and of the
    /// slivers left out).
    pub signed_area: f64,
}

impl PathShape {
    fn without_loops(width: f64, height: f64) -> Self {
        PathShape {
            crossings: Vec::new(),
            lobes: Vec::new(),
            is_figure_eight: false,
            width,
            height,
            signed_area: 0.0,
        }
    }
}

/// Analyse the closed path through `path`'s samples (see the module documentation).
pub fn analyze_path(path: &[Vec2]) -> PathShape {
    let sampled = match Sampled::new(path) {
        Ok(sampled) => sampled,
        Err(shape) => return shape,
    };
    let Sampled {
        frame,
        points,
        samples,
        width,
        height,
        mut crossings,
        mut local,
    } = sampled;
    let params = Params {
        samples: &samples,
        count: path.len() as f64,
    };
    let band = sampling_band(&points, RELATIVE_TOLERANCE);
    // A crossing on the boundary of a lobe that encloses no more than the sampling accounts
    // for joins two strands that coincide on that side of it: it is dropped, and the lobes
    // found again, until every lobe with a crossing on it is resolved. Each pass drops at
    // least one crossing.
    let lobes = loop {
        let found = split_lobes(&points, &crossings, &local, &band, &params, frame);
        let mut unresolved = vec![false; crossings.len()];
        for (lobe, resolved) in &found {
            if !resolved {
                for &c in &lobe.crossings {
                    unresolved[c] = true;
                }
            }
        }
        if !unresolved.contains(&true) {
            break found
                .into_iter()
                .filter_map(|(lobe, resolved)| resolved.then_some(lobe))
                .collect::<Vec<Lobe>>();
        }
        let mut keep = unresolved.iter().map(|u| !u);
        crossings.retain(|_| keep.next().unwrap_or(true));
        let mut keep = unresolved.iter().map(|u| !u);
        local.retain(|_| keep.next().unwrap_or(true));
    };
    let m = points.len();
    let signed_area = frame.area(
        0.5 * (0..m)
            .map(|k| cross(&points[k], &points[succ(k, m)]))
            .sum::<f64>(),
    );
    let mut shape = PathShape {
        crossings,
        lobes,
        is_figure_eight: false,
        width,
        height,
        signed_area,
    };
    shape.is_figure_eight = shape.figure_eight_margin(MIN_LOBE_FRACTION) >= 0.0;
    shape
}

/// A path in working coordinates with every crossing its samples resolve pairwise, before
/// any is dropped for the lobes it bounds.
struct Sampled {
    frame: Frame,
    /// The kept samples, in working coordinates (contacts broken).
    points: Vec<Vec2>,
    /// The path's index of each kept sample.
    samples: Vec<usize>,
    width: f64,
    height: f64,
    /// By increasing first parameter.
    crossings: Vec<Crossing>,
    /// Each crossing's point in working coordinates.
    local: Vec<Vec2>,
}

impl Sampled {
    /// The path's samples and crossings, or the shape of a path too small to have any.
    fn new(path: &[Vec2]) -> Result<Self, PathShape> {
        let finite: Vec<(usize, Vec2)> = path
            .iter()
            .enumerate()
            .filter(|(_, p)| p.x.is_finite() && p.y.is_finite())
            .map(|(k, p)| (k, *p))
            .collect();
        let Some(&(_, first)) = finite.first() else {
            return Err(PathShape::without_loops(0.0, 0.0));
        };
        let (mut lo, mut hi) = (first, first);
        for (_, p) in &finite {
            lo = lo.inf(p);
            hi = hi.sup(p);
        }
        let (width, height) = (hi.x - lo.x, hi.y - lo.y);
        let size = width.max(height);
        if !(size >= f64::MIN_POSITIVE && size.is_finite()) {
            return Err(PathShape::without_loops(width, height));
        }
        // Work in units of the box's larger side from its centre: orientation tests then lose
        // no digits to an offset, and nothing overflows whatever the path's scale.
        let frame = Frame {
            center: lo + (hi - lo) * 0.5,
            size,
        };
        let tol = RELATIVE_TOLERANCE;
        let mut points: Vec<Vec2> = Vec::with_capacity(finite.len());
        let mut samples: Vec<usize> = Vec::with_capacity(finite.len());
        for (k, p) in finite {
            let q = (p - frame.center) / size;
            if points
                .last()
                .is_some_and(|last| (q - last).norm_squared() <= tol * tol)
            {
                continue;
            }
            points.push(q);
            samples.push(k);
        }
        while points.len() > 1 && (points[points.len() - 1] - points[0]).norm() <= tol {
            points.pop();
            samples.pop();
        }
        if points.len() < 3 {
            return Err(PathShape::without_loops(width, height));
        }

        let grid = Grid::new(&points, tol);
        let mut contacts = vec![false; points.len()];
        let mut shift = vec![0.0; points.len()];
        let mut found = scan(&points, &grid, tol, &mut contacts);
        for _ in 0..NUDGE_PASSES {
            if !contacts.contains(&true) {
                break;
            }
            if !break_contacts(&mut points, &grid, tol, &contacts, &mut shift) {
                break;
            }
            contacts.fill(false);
            found = scan(&points, &grid, tol, &mut contacts);
        }
        found.retain(|f| resolves(&points, f.segments[0], f.segments[1]));

        let params = Params {
            samples: &samples,
            count: path.len() as f64,
        };
        // Each crossing in the path's coordinates, with its point in working ones.
        let mut both: Vec<(Crossing, Vec2)> = found
            .into_iter()
            .map(|f| {
                let (pi, pj) = (
                    params.at(f.segments[0], f.at[0]),
                    params.at(f.segments[1], f.at[1]),
                );
                let (i, j) = (samples[f.segments[0]], samples[f.segments[1]]);
                let (segments, params) = if pi <= pj {
                    ([i, j], [pi, pj])
                } else {
                    ([j, i], [pj, pi])
                };
                let crossing = Crossing {
                    point: frame.point(f.point),
                    segments,
                    params,
                };
                (crossing, f.point)
            })
            .collect();
        both.sort_by(|p, q| p.0.params[0].total_cmp(&q.0.params[0]));
        let (crossings, local): (Vec<Crossing>, Vec<Vec2>) = both.into_iter().unzip();
        Ok(Sampled {
            frame,
            points,
            samples,
            width,
            height,
            crossings,
            local,
        })
    }
}

impl PathShape {
    /// How far the path is from being a figure-eight whose smaller lobe covers `min_fraction`
    /// of its bounding box (`width * height`), in fractions of that box: `>= 0` exactly when it
    /// is one. This is the one definition of a figure-eight: [`PathShape::is_figure_eight`] is
    /// `figure_eight_margin(MIN_LOBE_FRACTION) >= 0`, and the `figure_eight` constraint's
    /// margin is this at its own fraction.
    ///
    /// The area enclosed in opposite senses, `(sum |lobe| - |signed area|) / 2`, is the smaller
    /// lobe of a path with one crossing and two lobes of opposite senses, and zero for a path
    /// that winds one way only, so the margin rises continuously as a second lobe opens. With
    /// one crossing the margin is that area's fraction of the box less `min_fraction`. With
    /// none it is `-min_fraction`; with `n >= 2` the fraction counts only while it falls short
    /// (the margin is at most zero) and each crossing past the first costs `min_fraction` more,
    /// so that no path with other than one crossing satisfies it. A path without extent gives
    /// `-min_fraction`.
    pub fn figure_eight_margin(&self, min_fraction: f64) -> f64 {
        // In units of the larger side, where nothing overflows or underflows.
        let size = self.width.max(self.height);
        let bbox = (self.width / size) * (self.height / size);
        if !(bbox > 0.0 && bbox.is_finite()) {
            return -min_fraction;
        }
        let share = self.opposite_area() / size / size / bbox - min_fraction;
        match self.crossings.len() {
            1 => share,
            n => share.min(0.0) - n.saturating_sub(1) as f64 * min_fraction,
        }
    }

    /// Area enclosed in opposite senses, m^2: `(sum |lobe| - |signed area|) / 2`, at least
    /// zero. For a figure-eight, the smaller lobe's area.
    pub fn opposite_area(&self) -> f64 {
        let total: f64 = self.lobes.iter().map(|l| l.area).sum();
        0.5 * (total - self.signed_area.abs()).max(0.0)
    }
}

/// Working coordinates: a point `p` is at `center + size * p` in the path's own.
#[derive(Debug, Clone, Copy)]
struct Frame {
    center: Vec2,
    size: f64,
}

impl Frame {
    fn point(&self, p: Vec2) -> Vec2 {
        self.center + p * self.size
    }

    fn area(&self, a: f64) -> f64 {
        a * self.size * self.size
    }
}

/// Maps positions on the kept polygon to path parameters.
struct Params<'a> {
    /// Sample index of each kept point.
    samples: &'a [usize],
    /// Number of samples in the path, kept or not.
    count: f64,
}

impl Params<'_> {
    /// Parameter of the point a fraction `t` along kept segment `k`.
    fn at(&self, k: usize, t: f64) -> f64 {
        let m = self.samples.len();
        let start = self.samples[k] as f64;
        let end = if k + 1 < m {
            self.samples[k + 1] as f64
        } else {
            self.samples[0] as f64 + self.count
        };
        let p = start + t * (end - start);
        if p >= self.count {
            p - self.count
        } else {
            p
        }
    }
}

fn distance_to_segment(p: &Vec2, a: &Vec2, b: &Vec2) -> f64 {
    let ab = b - a;
    let len2 = ab.norm_squared();
    let s = if len2 > 0.0 {
        ((p - a).dot(&ab) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (p - (a + ab * s)).norm()
}

/// Where segments `a b` and `c d` cross properly (each strictly separates the other's ends, at
/// an angle whose sine exceeds [`GRAZING_SINE`]): the fractions along each.
fn proper_crossing(a: &Vec2, b: &Vec2, c: &Vec2, d: &Vec2) -> Option<(f64, f64)> {
    let ab = b - a;
    let o1 = cross(&ab, &(c - a));
    let o2 = cross(&ab, &(d - a));
    if !((o1 > 0.0 && o2 < 0.0) || (o1 < 0.0 && o2 > 0.0)) {
        return None;
    }
    let cd = d - c;
    if cross(&ab, &cd).abs() <= GRAZING_SINE * ab.norm() * cd.norm() {
        return None;
    }
    let o3 = cross(&cd, &(a - c));
    let o4 = cross(&cd, &(b - c));
    if !((o3 > 0.0 && o4 < 0.0) || (o3 < 0.0 && o4 > 0.0)) {
        return None;
    }
    Some((o3 / (o3 - o4), o1 / (o1 - o2)))
}

/// Where the line of a path turns by less than this (20 degrees, in radians) at both ends of
/// each of two segments, it is read as a sampled smooth curve there, and two such segments
/// meeting at no more than the sum of those turns do not cross: they may be chords of one
/// curve drawn twice (see the module documentation). A swing back counts as no turn of the
/// line.
pub const SMOOTH_TURN: f64 = 0.35;

/// Whether the sampling resolves a crossing of segments `i` and `j` of the closed path
/// `points`. Where the path is a sampled smooth curve, chords of one curve drawn twice (a
/// rocker point's arc on its way out and back) meet at angles up to the turning of the path's
/// line at their ends: a meeting at no more than that turning (summed over both segments)
/// cannot be told from a swing back along the curve, and encloses nothing.
fn resolves(points: &[Vec2], i: usize, j: usize) -> bool {
    let m = points.len();
    // The angle between two segments' lines, in [0, pi / 2].
    let angle = |u: Vec2, v: Vec2| cross(&u, &v).abs().atan2(u.dot(&v).abs());
    let segment = |i: usize| points[succ(i, m)] - points[i];
    let turn = |k: usize| angle(segment(pred(k, m)), segment(k));
    let span = |i: usize| turn(i).max(turn(succ(i, m)));
    let (a, b) = (span(i), span(j));
    // Two segments one apart meet at exactly the sum of the turns between them when those
    // turn the same way: the margin keeps rounding from deciding that case.
    a.max(b) >= SMOOTH_TURN || angle(segment(i), segment(j)) > (a + b) * (1.0 + 1e-9)
}

/// How far, in working units, a curve sampled at `points` may stray from each segment (segment
/// `k` runs from sample `k` to the next), by what the samples show: the band within which two
/// passes of one curve may wander about each other, so that a region between them encloses
/// at most its boundary's length times the band (see [`split_lobes`]).
///
/// Where the line of the path turns by less than [`SMOOTH_TURN`] at a sample (a swing back
/// counts as no turn) and its two segments there differ in length by less than a factor of
/// two, the path is read as a sampled curve there, and the sample's distance `d` from the
/// chord of its two neighbours tells how far the curve strays from its chords: a chord's
/// sagitta `s` is at most `d / 2` (a quarter for equal steps), and the sliver between a chord
/// and its arc averages `2 s / 3` across. Noise on the samples shows as roughness, the second
/// difference of `d` (signed) from one sample to the next: a few times the noise, where a
/// smooth curve's is far below its `d`. A sample's own value is the larger of `d / 3` and its
/// roughness; a sample read as a corner takes the values of the nearest sampled-curve samples
/// on either side (where a path slows to a stop, noise outgrows its steps and turns them every
/// way, and it is still that noise). A segment's band is the larger value at its two ends, at
/// least the median roughness over the path (the noise, wherever it is), plus the most the
/// contact-breaking moves a sample ([`MAX_SHIFT`] tolerances). A path read as a sampled curve
/// at fewer than half its samples is a polygon, taken as drawn: its band is that last term.
fn sampling_band(points: &[Vec2], tol: f64) -> Vec<f64> {
    let m = points.len();
    let shift = MAX_SHIFT * tol;
    let smooth_tan = SMOOTH_TURN.tan();
    // Each sample's signed distance from its neighbours' chord, NaN where it is no
    // sampled-curve sample.
    let deviation: Vec<f64> = (0..m)
        .map(|k| {
            let (p, q, r) = (points[pred(k, m)], points[k], points[succ(k, m)]);
            let (u, v) = (q - p, r - q);
            let (a, b) = (u.norm_squared(), v.norm_squared());
            if !(cross(&u, &v).abs() < smooth_tan * u.dot(&v).abs() && a <= 4.0 * b && b <= 4.0 * a)
            {
                return f64::NAN;
            }
            let chord = r - p;
            let length = chord.norm();
            if length > 0.0 {
                cross(&chord, &u) / length
            } else {
                u.norm()
            }
        })
        .collect();
    let curve = deviation.iter().filter(|d| !d.is_nan()).count();
    if 2 * curve < m {
        return vec![shift; m];
    }
    let mut rough: Vec<f64> = Vec::with_capacity(curve);
    let mut own: Vec<f64> = (0..m)
        .map(|k| {
            let (a, b, c) = (deviation[pred(k, m)], deviation[k], deviation[succ(k, m)]);
            let roughness = (a - 2.0 * b + c).abs();
            if !roughness.is_nan() {
                rough.push(roughness);
            }
            // NaN stays NaN where the sample is a corner; max ignores a NaN roughness.
            (b.abs() / 3.0).max(roughness)
        })
        .collect();
    // Corners take the nearest sampled-curve values before and after them, round the cycle.
    let last = (0..m).rev().find(|&k| !own[k].is_nan()).unwrap_or(0);
    let mut before = vec![own[last]; m];
    let mut carry = own[last];
    for k in 0..m {
        if !own[k].is_nan() {
            carry = own[k];
        }
        before[k] = carry;
    }
    let first = (0..m).find(|&k| !own[k].is_nan()).unwrap_or(0);
    let mut carry = own[first];
    for k in (0..m).rev() {
        if own[k].is_nan() {
            own[k] = carry.max(before[k]);
        } else {
            carry = own[k];
        }
    }
    let floor = if rough.is_empty() {
        0.0
    } else {
        let middle = rough.len() / 2;
        *rough.select_nth_unstable_by(middle, f64::total_cmp).1
    };
    (0..m)
        .map(|k| own[k].max(own[succ(k, m)]).max(floor) + shift)
        .collect()
}

/// The index after `k` round a cycle of `m`.
#[inline]
fn succ(k: usize, m: usize) -> usize {
    if k + 1 == m {
        0
    } else {
        k + 1
    }
}

/// The index before `k` round a cycle of `m`.
#[inline]
fn pred(k: usize, m: usize) -> usize {
    if k == 0 {
        m - 1
    } else {
        k - 1
    }
}

/// Segments `i` and `j` of an `m`-gon share a sample (or are the same).
#[inline]
fn adjacent(i: usize, j: usize, m: usize) -> bool {
    i == j || succ(i, m) == j || succ(j, m) == i
}

/// Uniform grid over the polygon's segments: for each cell, the segments that reach it when
/// widened by the grid margin (so they still do after any contact-breaking move).
struct Grid {
    origin: Vec2,
    cell: f64,
    /// `1 / cell`.
    scale: f64,
    columns: usize,
    rows: usize,
    /// Segments of cell `c`: `items[starts[c]..starts[c + 1]]`, increasing.
    starts: Vec<usize>,
    items: Vec<u32>,
}

impl Grid {
    fn new(points: &[Vec2], tol: f64) -> Self {
        let m = points.len();
        let squares: f64 = (0..m)
            .map(|k| (points[succ(k, m)] - points[k]).norm_squared())
            .sum();
        let margin = GRID_MARGIN * tol;
        let (mut lo, mut hi) = (points[0], points[0]);
        for p in points {
            lo = lo.inf(p);
            hi = hi.sup(p);
        }
        let origin = lo - Vec2::repeat(2.0 * margin);
        let extent = hi - lo + Vec2::repeat(4.0 * margin);
        // Cells of a couple of segments or more (by root mean square length), and no more
        // cells than twice the segments.
        let cell = (2.0 * (squares / m as f64).sqrt())
            .max((extent.x * extent.y / (2 * m) as f64).sqrt())
            .max(tol);
        let columns = (extent.x / cell) as usize + 1;
        let rows = (extent.y / cell) as usize + 1;
        let mut grid = Grid {
            origin,
            cell,
            scale: 1.0 / cell,
            columns,
            rows,
            starts: Vec::new(),
            items: Vec::new(),
        };
        // Counting sort by cell; a segment's pieces enter a cell once.
        let cells = columns * rows;
        let mut last = vec![u32::MAX; cells];
        let mut starts = vec![0; cells + 1];
        let mut pairs: Vec<(usize, u32)> = Vec::with_capacity(2 * m);
        for k in 0..m {
            let id = k as u32;
            grid.for_each_cell(&points[k], &points[succ(k, m)], margin, |c| {
                if last[c] != id {
                    last[c] = id;
                    starts[c + 1] += 1;
                    pairs.push((c, id));
                }
            });
        }
        for c in 0..cells {
            starts[c + 1] += starts[c];
        }
        let mut fill = starts.clone();
        let mut items = vec![0; pairs.len()];
        for (c, id) in pairs {
            items[fill[c]] = id;
            fill[c] += 1;
        }
        grid.starts = starts;
        grid.items = items;
        grid
    }

    /// Column and row of the cell holding `p`; points outside go to the nearest cell.
    fn index(&self, p: &Vec2) -> (usize, usize) {
        // `as` truncates, which is the floor above the origin, and saturates below it (and
        // takes NaN to 0).
        let x = ((p.x - self.origin.x) * self.scale) as usize;
        let y = ((p.y - self.origin.y) * self.scale) as usize;
        (x.min(self.columns - 1), y.min(self.rows - 1))
    }

    fn cell_of(&self, p: &Vec2) -> usize {
        let (x, y) = self.index(p);
        y * self.columns + x
    }

    /// Every cell reached by segment `a b` widened by `reach` (some more than once).
    fn for_each_cell(&self, a: &Vec2, b: &Vec2, reach: f64, mut f: impl FnMut(usize)) {
        let ab = b - a;
        if ab.norm_squared() <= self.cell * self.cell {
            self.box_cells(a, b, reach, &mut f);
            return;
        }
        // Pieces no longer than a cell: each piece's box then spans a few cells at most.
        let pieces = ((ab.norm() * self.scale) as usize).min(1 << 20) + 1;
        let mut start = *a;
        for q in 1..=pieces {
            let end = if q == pieces {
                *b
            } else {
                a + ab * (q as f64 / pieces as f64)
            };
            self.box_cells(&start, &end, reach, &mut f);
            start = end;
        }
    }

    /// Every cell reached by the box of `a` and `b` widened by `reach`.
    #[inline]
    fn box_cells(&self, a: &Vec2, b: &Vec2, reach: f64, f: &mut impl FnMut(usize)) {
        let (x0, y0) = self.index(&Vec2::new(a.x.min(b.x) - reach, a.y.min(b.y) - reach));
        let (x1, y1) = self.index(&Vec2::new(a.x.max(b.x) + reach, a.y.max(b.y) + reach));
        for y in y0..y1 + 1 {
            for x in x0..x1 + 1 {
                f(y * self.columns + x);
            }
        }
    }

    fn segments_in(&self, c: usize) -> &[u32] {
        &self.items[self.starts[c]..self.starts[c + 1]]
    }
}

/// A proper crossing between kept segments.
struct Found {
    /// The two segments, increasing.
    segments: [usize; 2],
    /// Fractions along each.
    at: [f64; 2],
    point: Vec2,
}

/// All proper crossings between non-adjacent segments, and every sample within `tol` of a
/// segment it does not belong to (flagged in `contacts`).
fn scan(points: &[Vec2], grid: &Grid, tol: f64, contacts: &mut [bool]) -> Vec<Found> {
    let m = points.len();
    let boxes: Vec<(Vec2, Vec2)> = (0..m)
        .map(|k| {
            let (a, b) = (points[k], points[succ(k, m)]);
            (a.inf(&b), a.sup(&b))
        })
        .collect();
    let mut found = Vec::new();
    for c in 0..grid.columns * grid.rows {
        let cell = grid.segments_in(c);
        for (x, &i) in cell.iter().enumerate() {
            let i = i as usize;
            let (lo, hi) = (
                boxes[i].0 - Vec2::repeat(tol),
                boxes[i].1 + Vec2::repeat(tol),
            );
            for &j in &cell[x + 1..] {
                let j = j as usize;
                let (lj, hj) = boxes[j];
                if hi.x < lj.x || hj.x < lo.x || hi.y < lj.y || hj.y < lo.y || adjacent(i, j, m) {
                    continue;
                }
                let (a, b) = (&points[i], &points[succ(i, m)]);
                let (p, q) = (&points[j], &points[succ(j, m)]);
                // Non-adjacent segments share no sample. A sample in contact with a segment
                // is an end of a segment that is not adjacent to it and comes this close.
                for (w, near, s, e) in [(i, a, p, q), (succ(i, m), b, p, q)]
                    .into_iter()
                    .chain([(j, p, a, b), (succ(j, m), q, a, b)])
                {
                    if distance_to_segment(near, s, e) <= tol {
                        contacts[w] = true;
                    }
                }
                let Some((t, u)) = proper_crossing(a, b, p, q) else {
                    continue;
                };
                let point = a + (b - a) * t;
                // A pair may share several cells: report it in the cell holding its point.
                if grid.cell_of(&point) == c {
                    found.push(Found {
                        segments: [i, j],
                        at: [t, u],
                        point,
                    });
                }
            }
        }
    }
    found
}

/// Sample `k` placed at `at` lies within `tol` of a segment it does not belong to.
fn in_contact(points: &[Vec2], grid: &Grid, tol: f64, k: usize, at: &Vec2) -> bool {
    let m = points.len();
    let before = pred(k, m);
    grid.segments_in(grid.cell_of(at)).iter().any(|&j| {
        let j = j as usize;
        j != k && j != before && distance_to_segment(at, &points[j], &points[succ(j, m)]) <= tol
    })
}

/// Crossings near sample `k` if it were moved to `at`, or `None` if that leaves a contact
/// (the sample near another segment, or another sample near one of its two segments).
fn crossings_if_moved(
    points: &[Vec2],
    grid: &Grid,
    tol: f64,
    k: usize,
    at: &Vec2,
    near: &mut Vec<u32>,
) -> Option<usize> {
    if in_contact(points, grid, tol, k, at) {
        return None;
    }
    let m = points.len();
    let before = pred(k, m);
    let after = succ(k, m);
    near.clear();
    for (a, b) in [(&points[before], at), (at, &points[after])] {
        grid.for_each_cell(a, b, tol, |c| near.extend_from_slice(grid.segments_in(c)));
    }
    near.sort_unstable();
    near.dedup();
    let mut count = 0;
    for &j in near.iter() {
        let j = j as usize;
        for w in [j, succ(j, m)] {
            if w == k {
                continue;
            }
            if (w != before && distance_to_segment(&points[w], &points[before], at) <= tol)
                || (w != after && distance_to_segment(&points[w], at, &points[after]) <= tol)
            {
                return None;
            }
        }
        let (c, d) = (&points[j], &points[succ(j, m)]);
        // Neither moved segment shares a sample with j here, so j's ends are unmoved.
        if !adjacent(j, before, m) && proper_crossing(&points[before], at, c, d).is_some() {
            count += 1;
        }
        if !adjacent(j, k, m) && proper_crossing(at, &points[after], c, d).is_some() {
            count += 1;
        }
    }
    Some(count)
}

/// Move each flagged sample that is still in contact (see the module documentation).
/// `shift` accumulates each sample's moves, in tolerances. Whether any sample moved.
fn break_contacts(
    points: &mut [Vec2],
    grid: &Grid,
    tol: f64,
    contacts: &[bool],
    shift: &mut [f64],
) -> bool {
    let m = points.len();
    let mut near = Vec::new();
    let mut moved = false;
    for k in (0..m).filter(|&k| contacts[k]) {
        let v = points[k];
        if !in_contact(points, grid, tol, k, &v) {
            continue;
        }
        let before = points[pred(k, m)];
        let after = points[succ(k, m)];
        // Try first toward the chord of the neighbours, then ever further round.
        let inward = (before + after) * 0.5 - v;
        let chord = after - before;
        let base = if inward.norm() > 0.0 {
            inward.normalize()
        } else if chord.norm() > 0.0 {
            perp(&chord).normalize()
        } else {
            Vec2::x()
        };
        let mut best: Option<(usize, Vec2)> = None;
        for step in NUDGE_STEPS {
            if shift[k] + step > MAX_SHIFT {
                break;
            }
            for d in 0..NUDGE_DIRECTIONS {
                let turn = d.div_ceil(2);
                let sign = if d % 2 == 1 { 1.0 } else { -1.0 };
                let (s, c) = (sign * TAU * turn as f64 / NUDGE_DIRECTIONS as f64).sin_cos();
                let direction = Vec2::new(c * base.x - s * base.y, s * base.x + c * base.y);
                let at = v + direction * (step * tol);
                if let Some(count) = crossings_if_moved(points, grid, tol, k, &at, &mut near) {
                    if best.is_none_or(|(fewest, _)| count < fewest) {
                        best = Some((count, at));
                    }
                    if count == 0 {
                        break;
                    }
                }
            }
            if let Some((_, at)) = best {
                shift[k] += step;
                points[k] = at;
                moved = true;
                break;
            }
        }
    }
    moved
}

/// A stretch of consecutive nodes of the path with passages: `len` nodes from `from`,
/// wrapping from the last node to the first.
#[derive(Debug, Clone, Copy)]
struct Run {
    from: usize,
    len: usize,
}

/// A closed sub-path: its runs joined end to start, the last back to the first. After the
/// first cut every run starts and ends at a passage through a cut crossing.
struct SubPath {
    runs: Vec<Run>,
    /// The uncut path: one run that closes on itself through an ordinary segment.
    whole: bool,
}

/// The path with a node at each passage through a crossing, and running sums along it.
struct Nodes {
    at: Vec<Vec2>,
    param: Vec<f64>,
    /// Node index and crossing of each passage, in path order.
    passages: Vec<(usize, usize)>,
    /// `twice_area[i]`: sum of `at[k] x at[k + 1]` over the first `i` edges, going round
    /// twice (indices mod the node count), so any run's edges are one difference.
    twice_area: Vec<f64>,
    /// The same for `(at[k] + at[k + 1]) * (at[k] x at[k + 1])`, the centroid moment.
    moment: Vec<Vec2>,
    /// The same for `|at[k + 1] - at[k]|` times the sampling band of the segment holding
    /// that edge: how much area the sampling may add to or take from a run.
    uncertainty: Vec<f64>,
    /// The sampling band of the segment holding the edge from each node to the next.
    band: Vec<f64>,
}

impl Nodes {
    /// `local`: the crossings' points in working coordinates.
    fn new(
        points: &[Vec2],
        crossings: &[Crossing],
        local: &[Vec2],
        band: &[f64],
        params: &Params,
    ) -> Self {
        let mut passages: Vec<(f64, usize)> = crossings
            .iter()
            .enumerate()
            .flat_map(|(c, crossing)| crossing.params.map(|p| (p, c)))
            .collect();
        passages.sort_by(|p, q| p.0.total_cmp(&q.0).then(p.1.cmp(&q.1)));
        // Passages before the first kept sample's parameter lie on the last segment.
        let wrapped = passages.partition_point(|p| p.0 < params.samples[0] as f64);
        passages.rotate_left(wrapped);
        let total = points.len() + passages.len();
        let mut nodes = Nodes {
            at: Vec::with_capacity(total),
            param: Vec::with_capacity(total),
            passages: Vec::with_capacity(passages.len()),
            twice_area: Vec::with_capacity(2 * total + 1),
            moment: Vec::with_capacity(2 * total + 1),
            uncertainty: Vec::with_capacity(2 * total + 1),
            band: Vec::with_capacity(total),
        };
        let mut next = passages.iter().peekable();
        for (k, p) in points.iter().enumerate() {
            let here = params.samples[k] as f64;
            nodes.at.push(*p);
            nodes.param.push(here);
            nodes.band.push(band[k]);
            // Passages on segment k: up to the next sample, or round to the first.
            let end = params
                .samples
                .get(k + 1)
                .map_or(f64::INFINITY, |&s| s as f64);
            while let Some(&&(param, crossing)) = next.peek() {
                if k + 1 < points.len() && param >= end {
                    break;
                }
                nodes.passages.push((nodes.at.len(), crossing));
                nodes.at.push(local[crossing]);
                nodes.param.push(param);
                nodes.band.push(band[k]);
                next.next();
            }
        }
        let n = nodes.at.len();
        let (mut area, mut moment, mut uncertainty) = (0.0, Vec2::zeros(), 0.0);
        nodes.twice_area.push(area);
        nodes.moment.push(moment);
        nodes.uncertainty.push(uncertainty);
        for i in 0..n {
            let (p, q) = (nodes.at[i], nodes.at[succ(i, n)]);
            let c = cross(&p, &q);
            area += c;
            moment += (p + q) * c;
            uncertainty += (q - p).norm() * nodes.band[i];
            nodes.twice_area.push(area);
            nodes.moment.push(moment);
            nodes.uncertainty.push(uncertainty);
        }
        for i in 1..=n {
            nodes.twice_area.push(area + nodes.twice_area[i]);
            nodes.moment.push(moment + nodes.moment[i]);
            nodes.uncertainty.push(uncertainty + nodes.uncertainty[i]);
        }
        nodes
    }

    fn len(&self) -> usize {
        self.at.len()
    }

    /// The run from node `from` forward to node `to`, both included.
    fn run(&self, from: usize, to: usize) -> Run {
        Run {
            from,
            len: (to + self.len() - from) % self.len() + 1,
        }
    }

    fn last(&self, run: &Run) -> usize {
        (run.from + run.len - 1) % self.len()
    }
}

/// Where to cut a sub-path next.
struct Cut {
    crossing: usize,
    /// The first passage, as (run, node).
    first: (usize, usize),
    /// The second passage, as (run, node).
    second: (usize, usize),
}

/// The crossing, not yet cut, whose two passages are nearest along the sub-path (fewest
/// other passages between them, either way round); `None` if the sub-path does not cross
/// itself. `first_seen` is scratch space, one entry per crossing, left all `None`.
fn choose_cut(
    sub: &SubPath,
    nodes: &Nodes,
    cut: &[bool],
    first_seen: &mut [Option<(usize, usize, usize)>],
) -> Option<Cut> {
    let n = nodes.len();
    let node_of = |&(node, _): &(usize, usize)| node;
    // Passages of uncut crossings in traversal order, with their run.
    let mut order: Vec<(usize, usize, usize)> = Vec::new();
    for (r, run) in sub.runs.iter().enumerate() {
        let mut take = |lo: usize, hi: usize| {
            let a = nodes.passages.partition_point(|p| node_of(p) < lo);
            let b = nodes.passages.partition_point(|p| node_of(p) < hi);
            for &(node, crossing) in &nodes.passages[a..b] {
                if !cut[crossing] {
                    order.push((r, node, crossing));
                }
            }
        };
        if run.from + run.len <= n {
            take(run.from, run.from + run.len);
        } else {
            take(run.from, n);
            take(0, run.from + run.len - n);
        }
    }
    let total = order.len();
    let mut best: Option<(usize, Cut)> = None;
    for (ordinal, &(r, node, crossing)) in order.iter().enumerate() {
        match first_seen[crossing] {
            None => first_seen[crossing] = Some((r, node, ordinal)),
            Some((fr, fnode, fordinal)) => {
                let inside = ordinal - fordinal - 1;
                let between = inside.min(total - inside - 2);
                if best.as_ref().is_none_or(|(fewest, _)| between < *fewest) {
                    let cut = Cut {
                        crossing,
                        first: (fr, fnode),
                        second: (r, node),
                    };
                    best = Some((between, cut));
                }
            }
        }
    }
    for &(_, _, crossing) in &order {
        first_seen[crossing] = None;
    }
    best.map(|(_, cut)| cut)
}

/// Cut `sub` at the two passages of one crossing: the loop from the first passage to the
/// second, and the rest.
fn cut_at(sub: &SubPath, nodes: &Nodes, cut: &Cut) -> (SubPath, SubPath) {
    let ((rp, p), (rq, q)) = (cut.first, cut.second);
    let runs = &sub.runs;
    let (inner, outer) = if sub.whole {
        (vec![nodes.run(p, q)], vec![nodes.run(q, p)])
    } else if rp == rq {
        let mut outer = vec![nodes.run(q, nodes.last(&runs[rp]))];
        outer.extend_from_slice(&runs[rp + 1..]);
        outer.extend_from_slice(&runs[..rp]);
        outer.push(nodes.run(runs[rp].from, p));
        (vec![nodes.run(p, q)], outer)
    } else {
        let mut inner = vec![nodes.run(p, nodes.last(&runs[rp]))];
        inner.extend_from_slice(&runs[rp + 1..rq]);
        inner.push(nodes.run(runs[rq].from, q));
        let mut outer = vec![nodes.run(q, nodes.last(&runs[rq]))];
        outer.extend_from_slice(&runs[rq + 1..]);
        outer.extend_from_slice(&runs[..rp]);
        outer.push(nodes.run(runs[rp].from, p));
        (inner, outer)
    };
    (
        SubPath {
            runs: inner,
            whole: false,
        },
        SubPath {
            runs: outer,
            whole: false,
        },
    )
}

/// The lobes of the path cut at `crossings`, each with whether it is resolved: whether it
/// encloses more than the sampling band along its boundary accounts for.
fn split_lobes(
    points: &[Vec2],
    crossings: &[Crossing],
    local: &[Vec2],
    band: &[f64],
    params: &Params,
    frame: Frame,
) -> Vec<(Lobe, bool)> {
    let nodes = Nodes::new(points, crossings, local, band, params);
    let mut cut = vec![false; crossings.len()];
    let mut first_seen = vec![None; crossings.len()];
    let mut stack = vec![SubPath {
        runs: vec![Run {
            from: 0,
            len: nodes.len(),
        }],
        whole: true,
    }];
    let mut lobes = Vec::new();
    while let Some(sub) = stack.pop() {
        match choose_cut(&sub, &nodes, &cut, &mut first_seen) {
            Some(next) => {
                cut[next.crossing] = true;
                let (inner, outer) = cut_at(&sub, &nodes, &next);
                stack.push(outer);
                stack.push(inner);
            }
            None => lobes.push(make_lobe(&sub, &nodes, params, frame)),
        }
    }
    lobes.sort_by(|a, b| a.0.spans[0].start.total_cmp(&b.0.spans[0].start));
    lobes
}

/// The lobe of sub-path `sub`, and whether it is resolved (see [`split_lobes`]).
fn make_lobe(sub: &SubPath, nodes: &Nodes, params: &Params, frame: Frame) -> (Lobe, bool) {
    let runs = &sub.runs;
    let n = nodes.len();
    let (mut twice_area, mut moment, mut uncertainty) = (0.0, Vec2::zeros(), 0.0);
    let (mut lo, mut hi) = (nodes.at[runs[0].from], nodes.at[runs[0].from]);
    for (r, run) in runs.iter().enumerate() {
        let (first, last) = (run.from, run.from + run.len - 1);
        twice_area += nodes.twice_area[last] - nodes.twice_area[first];
        moment += nodes.moment[last] - nodes.moment[first];
        uncertainty += nodes.uncertainty[last] - nodes.uncertainty[first];
        // The join to the next run (a cut: zero length) or, for the whole path, its close.
        let (p, q) = (
            nodes.at[last % n],
            nodes.at[runs[(r + 1) % runs.len()].from],
        );
        let c = cross(&p, &q);
        twice_area += c;
        moment += (p + q) * c;
        uncertainty += (q - p).norm() * nodes.band[last % n];
        for i in first..=last {
            lo = lo.inf(&nodes.at[i % n]);
            hi = hi.sup(&nodes.at[i % n]);
        }
    }
    let local_area = 0.5 * twice_area;
    let resolved = local_area.abs() > uncertainty;
    // The centroid of a region lies in its bounding box: the clamp only undoes rounding. A
    // lobe without area (never reported) gets the middle of its box.
    let centroid = if resolved && local_area.is_finite() {
        (moment / (6.0 * local_area)).sup(&lo).inf(&hi)
    } else {
        lo + (hi - lo) * 0.5
    };
    let mut spans: Vec<PathSpan> = if sub.whole {
        vec![PathSpan {
            start: params.samples[0] as f64,
            length: params.count,
        }]
    } else {
        runs.iter()
            .map(|run| {
                let start = nodes.param[run.from];
                PathSpan {
                    start,
                    length: (nodes.param[nodes.last(run)] - start).rem_euclid(params.count),
                }
            })
            .collect()
    };
    let earliest = (0..spans.len())
        .min_by(|&a, &b| spans[a].start.total_cmp(&spans[b].start))
        .unwrap_or(0);
    spans.rotate_left(earliest);
    let signed_area = frame.area(local_area);
    let mut crossings: Vec<usize> = if sub.whole {
        Vec::new()
    } else {
        runs.iter()
            .filter_map(|run| {
                let i = nodes.passages.partition_point(|e| e.0 < run.from);
                nodes.passages.get(i).map(|e| e.1)
            })
            .collect()
    };
    crossings.sort_unstable();
    crossings.dedup();
    let lobe = Lobe {
        area: signed_area.abs(),
        signed_area,
        sense: if signed_area >= 0.0 {
            Sense::CounterClockwise
        } else {
            Sense::Clockwise
        },
        centroid: frame.point(centroid),
        spans,
        crossings,
    };
    (lobe, resolved)
}

#[cfg(test)]
mod tests {
    //! Expected values are closed forms. Sampling tolerances: the shoelace area of a smooth
    //! closed curve sampled at `n` equal parameter steps `h = 2 pi / n` differs from the
    //! curve's by `-(h^2 / 12) * integral(p' x p'') dt + O(h^4)` (expand `p(t) x p(t + h)` and
    //! sum; the first two terms integrate exactly for a periodic curve). Over each lobe below
    //! that is at most 4e-6 of the lobe's area at n = 3600 (lemniscate 2.0e-6, limacon inner
    //! 3.9e-6 and outer 1.4e-6, Lissajous 2.5e-6, touching rose 2.5e-6, whole trefoil 2.2e-6;
    //! the integrals by dense quadrature, the trefoil's in closed form, 62 pi), so areas are
    //! checked to 2e-5 relative. A chord of a curve with curvature at most `k`, sampled at
    //! speed at most `v`, lies within `k v^2 h^2 / 8` of its arc; two chords crossing at angle
    //! `phi` then cross within `2 / sin(phi)` times that of the curve's crossing.

    use super::*;
    use std::f64::consts::{FRAC_PI_2, PI, SQRT_2};

    const N: usize = 3600;
    /// Parameter step at N samples.
    const H: f64 = TAU / N as f64;
    /// A phase that puts no sample on a crossing or an extreme.
    const PHASE: f64 = 0.37 * H;
    const AREA_TOLERANCE: f64 = 2e-5;

    fn sample(n: usize, phase: f64, f: impl Fn(f64) -> Vec2) -> Vec<Vec2> {
        (0..n)
            .map(|k| f(phase + TAU * k as f64 / n as f64))
            .collect()
    }

    /// Lemniscate of Bernoulli of half-width `a`.
    fn lemniscate(a: f64) -> impl Fn(f64) -> Vec2 {
        move |t| {
            let (s, c) = t.sin_cos();
            let d = 1.0 + s * s;
            Vec2::new(a * c / d, a * s * c / d)
        }
    }

    fn relative(value: f64, expected: f64) -> f64 {
        (value - expected).abs() / expected.abs()
    }

    /// Lobes of a figure-eight as (right, left) by centroid.
    fn right_and_left(shape: &PathShape) -> (&Lobe, &Lobe) {
        assert_eq!(shape.lobes.len(), 2);
        let (p, q) = (&shape.lobes[0], &shape.lobes[1]);
        if p.centroid.x > q.centroid.x {
            (p, q)
        } else {
            (q, p)
        }
    }

    /// The lobes' signed areas sum to the path's.
    fn assert_lobes_add_up(shape: &PathShape, scale: f64) {
        let sum: f64 = shape.lobes.iter().map(|l| l.signed_area).sum();
        assert!(
            (sum - shape.signed_area).abs() <= 1e-12 * scale,
            "{sum} vs {}",
            shape.signed_area
        );
    }

    const A: f64 = 0.05;

    #[test]
    fn lemniscate_is_a_figure_eight() {
        let shape = analyze_path(&sample(N, PHASE, lemniscate(A)));
        assert!(shape.is_figure_eight);
        assert_eq!(shape.crossings.len(), 1);
        // Curvature <= 3 / a, speed <= a, strands at right angles: within
        // 2 * 3 a h^2 / 8 of the origin; checked against a h^2 (3e-6 a).
        let crossing = &shape.crossings[0];
        assert!(crossing.point.norm() <= A * H * H, "{:?}", crossing.point);
        // The node is at t = pi/2 and 3 pi/2: a quarter and three quarters of the samples.
        for (param, t) in crossing.params.iter().zip([FRAC_PI_2, 3.0 * FRAC_PI_2]) {
            assert!((param - (t - PHASE) / H).abs() < 0.01, "{param}");
        }
        // Each lobe: a^2 / 2 (r^2 = a^2 cos 2 theta, integrated over |theta| < pi / 4).
        let (right, left) = right_and_left(&shape);
        for lobe in [right, left] {
            assert!(
                relative(lobe.area, A * A / 2.0) < AREA_TOLERANCE,
                "{}",
                lobe.area
            );
            assert_eq!(lobe.crossings, vec![0]);
            assert_eq!(lobe.spans.len(), 1);
            assert!((lobe.spans[0].length - N as f64 / 2.0).abs() < 0.02);
            // Centroid of a lobe: x = pi sqrt(2) a / 8, y = 0 (by symmetry).
            assert!(relative(lobe.centroid.x.abs(), PI * SQRT_2 * A / 8.0) < AREA_TOLERANCE);
            assert!(lobe.centroid.y.abs() < 1e-9 * A);
        }
        // x = a cos t / (1 + sin^2 t): at t = 0 the path runs up, so the right lobe is
        // counter-clockwise.
        assert_eq!(right.sense, Sense::CounterClockwise);
        assert_eq!(left.sense, Sense::Clockwise);
        assert!(shape.signed_area.abs() < 1e-12 * A * A);
        assert_lobes_add_up(&shape, A * A);
        // Width 2a. Height: y^2 = a^2 s (1 - s) / (1 + s)^2 with s = sin^2 t is largest at
        // s = 1/3, where y = a / (2 sqrt 2); so the height is a / sqrt 2. The nearest
        // sample is within h/2 of each extreme, and |x''| <= 3a, |y''| <= 2.2a, so each
        // side is short by at most 3a (h/2)^2 / 2 < a h^2 / 2.
        assert!((shape.width - 2.0 * A).abs() < A * H * H);
        assert!((shape.height - A / SQRT_2).abs() < A * H * H);
    }

    #[test]
    fn lemniscate_backwards_swaps_the_senses() {
        let mut path = sample(N, PHASE, lemniscate(A));
        path.reverse();
        let shape = analyze_path(&path);
        assert!(shape.is_figure_eight);
        let (right, left) = right_and_left(&shape);
        assert_eq!(right.sense, Sense::Clockwise);
        assert_eq!(left.sense, Sense::CounterClockwise);
        for lobe in [right, left] {
            assert!(relative(lobe.area, A * A / 2.0) < AREA_TOLERANCE);
        }
    }

    #[test]
    fn moved_lemniscate_keeps_its_lobes() {
        let path = sample(N, PHASE, lemniscate(A));
        let plain = analyze_path(&path);
        let (s, c) = 0.7f64.sin_cos();
        let offset = Vec2::new(3.0, -2.0);
        let moved: Vec<Vec2> = path
            .iter()
            .map(|p| Vec2::new(c * p.x - s * p.y, s * p.x + c * p.y) + offset)
            .collect();
        let shape = analyze_path(&moved);
        assert!(shape.is_figure_eight);
        assert!((shape.crossings[0].point - offset).norm() <= A * H * H);
        for (p, q) in plain.lobes.iter().zip(&shape.lobes) {
            // The same polygon, rotated and moved: equal to rounding.
            assert!(relative(q.signed_area, p.signed_area) < 1e-9);
            assert_eq!(p.sense, q.sense);
        }
    }

    #[test]
    fn lemniscate_started_at_its_crossing() {
        // Samples k = 0 and k = N/2 both land on the node (to rounding): the path passes
        // through one of its own samples.
        let path = sample(N, FRAC_PI_2, lemniscate(A));
        assert!(path[0].norm() < 1e-15 && path[N / 2].norm() < 1e-15);
        let shape = analyze_path(&path);
        assert!(shape.is_figure_eight);
        assert_eq!(shape.crossings.len(), 1);
        // Both passages are at samples: only the contact-breaking moves (at most 64
        // tolerances of 1e-9 * 2a) separate the crossing from the origin.
        assert!(shape.crossings[0].point.norm() < 64.0 * RELATIVE_TOLERANCE * 2.0 * A);
        for lobe in &shape.lobes {
            assert!(relative(lobe.area, A * A / 2.0) < AREA_TOLERANCE);
        }
        assert_lobes_add_up(&shape, A * A);
    }

    #[test]
    fn duplicate_and_missing_samples_change_nothing() {
        let path = sample(N, PHASE, lemniscate(A));
        let plain = analyze_path(&path);
        let mut noisy = Vec::new();
        for (k, p) in path.iter().enumerate() {
            noisy.push(*p);
            if k % 7 == 0 {
                noisy.push(*p);
                noisy.push(*p);
            }
            if k % 11 == 0 {
                noisy.push(Vec2::new(f64::NAN, 0.0));
            }
        }
        noisy.push(path[0]);
        let shape = analyze_path(&noisy);
        assert!(shape.is_figure_eight);
        assert_eq!(shape.width, plain.width);
        assert_eq!(shape.height, plain.height);
        for (p, q) in plain.lobes.iter().zip(&shape.lobes) {
            assert!(relative(q.signed_area, p.signed_area) < 1e-12);
        }
        // Parameters count the skipped samples: the crossing sits at the same sample.
        let k = shape.crossings[0].segments[0];
        assert!((noisy[k] - path[plain.crossings[0].segments[0]]).norm() == 0.0);
    }

    #[test]
    fn ellipse_is_one_lobe_without_crossings() {
        let (a, b) = (0.03, 0.01);
        let shape = analyze_path(&sample(N, 0.0, |t| Vec2::new(a * t.cos(), b * t.sin())));
        assert!(shape.crossings.is_empty());
        assert!(!shape.is_figure_eight);
        assert_eq!(shape.lobes.len(), 1);
        let lobe = &shape.lobes[0];
        assert_eq!(lobe.sense, Sense::CounterClockwise);
        // The samples form an affine image of a regular N-gon: area (N/2) a b sin(2 pi/N),
        // exactly; and pi a b to the sampling, 1 - sin(h)/h = h^2/6 = 5.1e-7.
        let polygon = N as f64 / 2.0 * a * b * H.sin();
        assert!(relative(lobe.area, polygon) < 1e-12);
        assert!(relative(lobe.area, PI * a * b) < 1e-6);
        assert_eq!(
            lobe.spans,
            vec![PathSpan {
                start: 0.0,
                length: N as f64
            }]
        );
        assert!(lobe.centroid.norm() < 1e-12 * a);
        // Samples at t = 0, pi/2, pi, 3 pi/2 hit the extremes.
        assert!(relative(shape.width, 2.0 * a) < 1e-12);
        assert!(relative(shape.height, 2.0 * b) < 1e-12);
    }

    #[test]
    fn limacon_inner_loop_runs_the_same_way() {
        // r = b + a cos t, a = 2b: r < 0 (the inner loop) for |t - pi| < alpha,
        // alpha = arccos(b / a) = pi / 3; the path passes the pole at t = pi -+ alpha.
        let (a, b) = (0.02, 0.01);
        let path = sample(N, PHASE, |t| {
            let r = b + a * t.cos();
            Vec2::new(r * t.cos(), r * t.sin())
        });
        let shape = analyze_path(&path);
        assert_eq!(shape.crossings.len(), 1);
        assert!(!shape.is_figure_eight);
        // At the pole the curvature is 2 / (a sin alpha) = 2.3 / a and the speed
        // a sin alpha = 0.87 a, the strands 60 degrees apart:
        // 2 / sin 60 * 2.3 * 0.87^2 a h^2 / 8 = 0.5 a h^2.
        assert!(shape.crossings[0].point.norm() < a * H * H);
        // Shoelace of a sub-path = (1/2) integral r^2 dt over its t (p x p' = r^2, also where
        // r < 0). Inner: (1/2) integral over |t - pi| < alpha of (b + a cos t)^2
        //   = alpha b^2 - 2 a b sin(alpha) + (a^2/2)(alpha + sin(alpha) cos(alpha)).
        // The whole turn gives pi (b^2 + a^2/2); the outer sub-path gets the rest, which is
        // the area inside the outer loop, inner loop region included.
        let alpha = (b / a).acos();
        let inner_area = alpha * b * b - 2.0 * a * b * alpha.sin()
            + a * a / 2.0 * (alpha + alpha.sin() * alpha.cos());
        let total = PI * (b * b + a * a / 2.0);
        assert!(relative(inner_area, (PI - 1.5 * 3f64.sqrt()) * b * b) < 1e-14);
        assert_eq!(shape.lobes.len(), 2);
        let (inner, outer) = if shape.lobes[0].area < shape.lobes[1].area {
            (&shape.lobes[0], &shape.lobes[1])
        } else {
            (&shape.lobes[1], &shape.lobes[0])
        };
        assert!(
            relative(inner.area, inner_area) < AREA_TOLERANCE,
            "{}",
            inner.area
        );
        assert!(relative(outer.area, total - inner_area) < AREA_TOLERANCE);
        assert_eq!(inner.sense, Sense::CounterClockwise);
        assert_eq!(outer.sense, Sense::CounterClockwise);
        assert!(relative(shape.signed_area, total) < AREA_TOLERANCE);
        assert_lobes_add_up(&shape, total);
        // The inner loop is drawn over the third of the turn around t = pi.
        assert!((inner.spans[0].length - N as f64 / 3.0).abs() < 0.02);
        assert!((inner.spans[0].start - ((PI - alpha - PHASE) / H)).abs() < 0.02);
    }

    #[test]
    fn lissajous_one_to_three_has_two_crossings() {
        // x = s cos t, y = s sin 3t: the branches y = +-s sin(3 arccos(x/s)) meet where
        // sin(3u) = 0 inside, x = +-s/2. With x = s cos u, a lobe's area is
        // 2 s^2 integral |sin 3u| sin u du: 3 sqrt(3)/8 s^2 for u in (0, pi/3) and
        // (2 pi/3, pi), 3 sqrt(3)/4 s^2 for the middle.
        let s = 0.02;
        let side = 3.0 * 3f64.sqrt() / 8.0 * s * s;
        // The second phase puts samples on both crossings.
        for phase in [PHASE, 0.0] {
            let shape = analyze_path(&sample(N, phase, |t| {
                Vec2::new(s * t.cos(), s * (3.0 * t).sin())
            }));
            assert_eq!(shape.crossings.len(), 2);
            assert!(!shape.is_figure_eight);
            // Near the crossings the curvature is below 0.05 / s, the speed below 3.2 s,
            // the strands 32 degrees apart: within 2 / sin 32 * 0.05 * 3.2^2 s h^2 / 8 < s h^2.
            let mut points: Vec<Vec2> = shape.crossings.iter().map(|c| c.point).collect();
            points.sort_by(|p, q| p.x.total_cmp(&q.x));
            for (point, x) in points.iter().zip([-0.5 * s, 0.5 * s]) {
                assert!((point - Vec2::new(x, 0.0)).norm() < s * H * H, "{point:?}");
            }
            let mut lobes: Vec<&Lobe> = shape.lobes.iter().collect();
            assert_eq!(lobes.len(), 3);
            lobes.sort_by(|p, q| p.centroid.x.total_cmp(&q.centroid.x));
            // At t = 0 the path runs up at x = s: the right lobe turns counter-clockwise,
            // the middle one clockwise (at t = pi/2 it runs left along the bottom).
            let expected = [
                (side, Sense::CounterClockwise),
                (2.0 * side, Sense::Clockwise),
                (side, Sense::CounterClockwise),
            ];
            for (lobe, (area, sense)) in lobes.iter().zip(expected) {
                assert!(relative(lobe.area, area) < AREA_TOLERANCE, "{}", lobe.area);
                assert_eq!(lobe.sense, sense);
            }
            // Zero: every term of the shoelace sum is a sine of a multiple of t, summing to
            // zero over equal steps. At the second phase, moving the samples that lie on a
            // crossing (by ~4 tolerances) changes it by about 1e-10 s^2.
            assert!(shape.signed_area.abs() < 1e-9 * s * s);
            assert_lobes_add_up(&shape, s * s);
        }
    }

    #[test]
    fn trefoil_lobes_sum_to_the_path() {
        // The trefoil knot's shadow: three crossings that interleave along the path, so one
        // cut leaves two loops that cross each other twice and themselves not at all.
        let s = 0.01;
        let shape = analyze_path(&sample(N, PHASE, |t| {
            Vec2::new(
                s * (t.sin() + 2.0 * (2.0 * t).sin()),
                s * (t.cos() - 2.0 * (2.0 * t).cos()),
            )
        }));
        assert_eq!(shape.crossings.len(), 3);
        assert_eq!(shape.lobes.len(), 2);
        assert!(!shape.is_figure_eight);
        assert_lobes_add_up(&shape, s * s);
        // Green's theorem on the parametrisation: x y' - y x' = s^2 (7 - 2 cos 3t), so the
        // signed area is 7 pi s^2.
        assert!(relative(shape.signed_area, 7.0 * PI * s * s) < AREA_TOLERANCE);
    }

    /// A rocker point swings along an arc and back: its samples on the way back fall between
    /// those on the way out, so chords of the two passes interleave and meet at angles of a
    /// fraction of a degree. That is no crossing, and the path encloses nothing.
    #[test]
    fn a_swing_back_along_an_arc_does_not_cross_itself() {
        let arc = |t: f64| {
            // Swing of 60 deg about 10 deg, radius 0.12 m, its two passes at unequal speeds.
            let angle = 10f64.to_radians() + 30f64.to_radians() * (t.sin() + 0.2 * (2.0 * t).cos());
            Vec2::new(0.12 * angle.cos(), 0.12 * angle.sin())
        };
        let shape = analyze_path(&sample(360, 0.3, arc));
        assert!(
            shape.crossings.is_empty(),
            "{} crossings",
            shape.crossings.len()
        );
        assert!(!shape.is_figure_eight);
        assert!(shape.signed_area.abs() < 1e-9, "area {}", shape.signed_area);
    }

    /// The same swing sampled coarsely, its fast middle in chords of several degrees: chords
    /// of the two passes meet at angles well past the grazing angle, yet no more than the
    /// path turns at their ends, so the samples resolve no crossing.
    #[test]
    fn a_coarsely_sampled_swing_back_does_not_cross_itself() {
        let arc = |t: f64| {
            // Swing of 95 deg, the return twice as fast as the way out.
            let s = t + 0.5 * t.sin();
            let angle = 47.5f64.to_radians() * s.cos();
            Vec2::new(0.2 * angle.cos(), 0.2 * angle.sin())
        };
        for n in [60, 90, 360] {
            let path = sample(n, 0.1, arc);
            let m = path.len();
            let turning = (0..m)
                .map(|k| {
                    let (u, v) = (path[k] - path[pred(k, m)], path[succ(k, m)] - path[k]);
                    cross(&u, &v).abs().atan2(u.dot(&v))
                })
                .filter(|t| *t < 1.0)
                .fold(0.0, f64::max);
            assert!(turning.sin() > GRAZING_SINE, "n = {n}: turning {turning}");
            let shape = analyze_path(&path);
            assert!(
                shape.crossings.is_empty(),
                "n = {n}: {} crossings",
                shape.crossings.len()
            );
            assert!(
                shape.signed_area.abs() < 1e-9,
                "n = {n}: area {}",
                shape.signed_area
            );
        }
    }

    #[test]
    fn touching_without_crossing_is_not_a_crossing() {
        // A polygon whose sample (2, 0) lies on its edge from (0, 0) to (4, 0), from above.
        let s = 0.01;
        let touch: Vec<Vec2> = [(0.0, 0.0), (4.0, 0.0), (4.0, 4.0), (2.0, 0.0), (0.0, 4.0)]
            .iter()
            .map(|&(x, y)| Vec2::new(s * x, s * y))
            .collect();
        let shape = analyze_path(&touch);
        assert!(shape.crossings.is_empty());
        assert_eq!(shape.lobes.len(), 1);
        // Two triangles of area 4 s^2; the contact move changes that by ~1e-8 s^2.
        assert!(relative(shape.lobes[0].area, 8.0 * s * s) < 1e-7);

        // r = 1 + cos 2 theta: two lobes, both counter-clockwise, whose cusps meet at the
        // pole, one from above and one from below. Area (1/2) integral r^2 = 3 pi / 2.
        for phase in [PHASE, 0.0] {
            let shape = analyze_path(&sample(N, phase, |t| {
                let r = s * (1.0 + (2.0 * t).cos());
                Vec2::new(r * t.cos(), r * t.sin())
            }));
            assert!(shape.crossings.is_empty(), "phase {phase}");
            assert!(!shape.is_figure_eight);
            assert_eq!(shape.lobes.len(), 1);
            assert!(relative(shape.lobes[0].area, 1.5 * PI * s * s) < AREA_TOLERANCE);
        }
    }

    #[test]
    fn scale_does_not_matter() {
        // The tolerances are relative: the same lemniscate at 1e-6 m and at 1e6 m.
        let plain = analyze_path(&sample(N, PHASE, lemniscate(1.0)));
        for a in [1e-6, 1e6] {
            let shape = analyze_path(&sample(N, PHASE, lemniscate(a)));
            assert!(shape.is_figure_eight);
            for (p, q) in plain.lobes.iter().zip(&shape.lobes) {
                assert!(relative(q.area / (a * a), p.area) < 1e-12);
            }
        }
    }

    #[test]
    fn a_speck_of_a_lobe_does_not_make_a_figure_eight() {
        // A bowtie: triangles (-1, -1), (-1, 1), (0, 0), area 1, clockwise, and (0, 0),
        // (e, -e), (e, e), area e^2, counter-clockwise, crossing at the origin. The box is
        // (1 + e) x 2, so the small one counts once e^2 > 2e-6 (1 + e).
        for (e, eight) in [(0.1, true), (1e-4, false)] {
            let bowtie = [(-1.0, -1.0), (-1.0, 1.0), (e, -e), (e, e)].map(|(x, y)| Vec2::new(x, y));
            let shape = analyze_path(&bowtie);
            assert_eq!(shape.crossings.len(), 1);
            assert!(shape.crossings[0].point.norm() < 1e-15);
            assert_eq!(shape.is_figure_eight, eight, "e = {e}");
            let mut areas: Vec<f64> = shape.lobes.iter().map(|l| l.signed_area).collect();
            areas.sort_by(f64::total_cmp);
            // To rounding, which is relative to the path's size, not to the lobe's.
            assert!((areas[0] + 1.0).abs() < 1e-14 && (areas[1] - e * e).abs() < 1e-14);
        }
    }

    /// Proper crossings of non-adjacent segments that the sampling resolves, every pair tried.
    fn crossings_by_brute_force(path: &[Vec2]) -> usize {
        let m = path.len();
        let mut count = 0;
        for i in 0..m {
            for j in i + 1..m {
                if !adjacent(i, j, m)
                    && proper_crossing(&path[i], &path[succ(i, m)], &path[j], &path[succ(j, m)])
                        .is_some()
                    && resolves(path, i, j)
                {
                    count += 1;
                }
            }
        }
        count
    }

    #[test]
    fn grid_finds_what_trying_every_pair_finds() {
        // Random polygons (samples in general position) and random smooth epicycle curves
        // (a unit circle plus four random circles of whole frequencies: drawn once).
        let mut state = 0x2545_f491_4f6c_dd1du64;
        let mut uniform = move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        for case in 0..60 {
            let path: Vec<Vec2> = if case % 2 == 0 {
                let m = 4 + (uniform() * 150.0) as usize;
                (0..m)
                    .map(|_| Vec2::new(uniform(), 0.3 * uniform()))
                    .collect()
            } else {
                let terms: Vec<(f64, f64, f64)> = (0..4)
                    .map(|k| {
                        let frequency = (uniform() * 9.0) as i32 - 4;
                        (
                            f64::from(frequency),
                            uniform() / (1.0 + k as f64),
                            TAU * uniform(),
                        )
                    })
                    .collect();
                sample(2000, 0.0, |t| {
                    let circle = Vec2::new(t.cos(), t.sin());
                    terms.iter().fold(circle, |sum, &(f, r, phi)| {
                        let (s, c) = (f * t + phi).sin_cos();
                        sum + Vec2::new(r * c, r * s)
                    })
                })
            };
            // The grid's crossings, before any is dropped for the lobes it bounds.
            let found = Sampled::new(&path).map_or(0, |s| s.crossings.len());
            assert_eq!(found, crossings_by_brute_force(&path), "case {case}");
            let shape = analyze_path(&path);
            let steps: f64 = shape
                .lobes
                .iter()
                .flat_map(|l| l.spans.iter().map(|s| s.length))
                .sum();
            if shape.crossings.len() == found && !shape.lobes.is_empty() {
                // No crossing dropped, so every lobe is resolved (only the whole path, with
                // no crossing on it, could be left out): together they run over the whole
                // path once, and their areas add up to the path's.
                assert_lobes_add_up(&shape, shape.width * shape.height);
                assert!((steps - path.len() as f64).abs() < 1e-6 * path.len() as f64);
            } else {
                // Lobes left out (those enclosing no more than the sampling accounts for)
                // leave their stretches out.
                assert!(steps < path.len() as f64 * (1.0 + 1e-6), "case {case}");
            }
        }
    }

    #[test]
    fn degenerate_paths_do_not_panic() {
        let p = Vec2::new(0.1, -0.2);
        let nan = Vec2::new(f64::NAN, 1.0);
        let inf = Vec2::new(0.0, f64::INFINITY);
        let huge = Vec2::new(f64::MAX, -f64::MAX);
        let cases: Vec<Vec<Vec2>> = vec![
            vec![],
            vec![p],
            vec![p; 1000],
            vec![p, p + Vec2::new(1.0, 0.0)],
            vec![nan, inf],
            vec![nan, p, inf, p],
            vec![huge, -huge, Vec2::zeros()],
            // Back and forth along a line: every sample touches another segment.
            (0..20)
                .map(|k| Vec2::new((k as f64 - 10.0).abs(), 0.0))
                .collect(),
            // A circle drawn twice: every sample lies on the other turn.
            sample(720, 0.0, |t| Vec2::new((2.0 * t).cos(), (2.0 * t).sin())),
        ];
        for path in &cases {
            let shape = analyze_path(path);
            assert!(shape.width.is_finite() || path.contains(&huge));
            assert!(shape.signed_area.is_finite());
            assert!(!shape.is_figure_eight);
            for lobe in &shape.lobes {
                assert!(lobe.area.is_finite() && lobe.centroid.iter().all(|v| v.is_finite()));
            }
            if path.len() < 3 || path.iter().all(|q| q == &path[0]) {
                assert!(shape.crossings.is_empty() && shape.lobes.is_empty());
                assert_eq!(shape.signed_area, 0.0);
            }
        }
    }
}
