//! The figures of each kind of output, read off the sampled motion and refined between
//! samples: a wing's flap limits and strokes, a joint angle's extremes over the cycle and over
//! each stroke, an extent's reach (a largest-of-several, refined piece by piece), an area, a
//! coordinate, their values at a prescribed beat's phases, a mirror gap, a mirror error.

use super::extrema::{local_extremum, periodic_range, Extremum, Range};
use super::figures::{Figure, Figures};
use super::grashof::{GrashofClass, GrashofTerms};
use super::AnalysisError;
use crate::linkage::crank_loop::CrankLoop;
use crate::linkage::signals::{coordinate_signal, signed_area, signed_area_signal};
use crate::linkage::LineAngle;
use crate::linkage::{CrankState, Mechanism, Placement, PointId, Pose, Vec2};
use crate::model::{Beat, Flap, Model, Unit, Wing};
use crate::motion::Motion;
use std::cell::RefCell;
use std::f64::consts::TAU;

/// The strokes of the primary wing: the downstroke runs from flap up (`top`) to flap down in
/// the crank's sense, over `downstroke` radians of crank angle; the upstroke is the rest.
#[derive(Debug, Clone, Copy)]
pub(super) struct Strokes {
    top: f64,
    downstroke: f64,
}

impl Strokes {
    fn in_downstroke(&self, angle: f64) -> bool {
        (angle - self.top).rem_euclid(TAU) <= self.downstroke
    }
}

/// The model and its motion, read output by output.
pub(super) struct Reading<'a> {
    model: &'a Model,
    motion: &'a Motion,
    mechanism: &'a Mechanism,
    /// Working space of the refinements' solves.
    pose: RefCell<Pose>,
}

impl<'a> Reading<'a> {
    pub(super) fn new(model: &'a Model, motion: &'a Motion) -> Self {
        Reading {
            model,
            motion,
            mechanism: &model.mechanism,
            pose: RefCell::new(Pose::default()),
        }
    }

    /// `read` of the pose at crank angle `angle` (rates per radian); `None` where the
    /// mechanism cannot be placed there.
    pub(super) fn at<T>(&self, angle: f64, read: impl FnOnce(&Pose) -> T) -> Option<T> {
        let mut pose = self.pose.borrow_mut();
        let crank = CrankState::per_radian(angle);
        self.mechanism.solve(crank, &mut pose).ok()?;
        Some(read(&pose))
    }

    /// `read` at every sample.
    fn samples(&self, read: impl Fn(&[Vec2]) -> f64) -> Vec<f64> {
        self.motion.samples().map(read).collect()
    }

    /// The positions at `angle`, or the error naming the point that cannot be placed.
    fn positions_at(&self, angle: f64) -> Result<Vec<Vec2>, AnalysisError> {
        let mut position = vec![Vec2::zeros(); self.mechanism.point_count()];
        self.mechanism
            .solve_positions(angle, &mut position)
            .map_err(|e| self.mechanism.unassembled(&e, angle))?;
        Ok(position)
    }

    /// Every wing's flap figures (a prescribed beat's amplitude and phase); the strokes of
    /// the primary wing when the linkage drives it.
    pub(super) fn wings(&self, figures: &mut Figures) -> Result<Option<Strokes>, AnalysisError> {
        let mut strokes = None;
        for (i, wing) in self.model.outputs.wings.iter().enumerate() {
            let primary = i == 0;
            let name = wing.prefix.replace('_', " ");
            let flap = |key: &'static str, what: &str, value: f64| {
                Figure::number(key, format!("{name}flap {what}"), Unit::Angle, value)
                    .prefixed(&wing.prefix)
            };
            match wing.flap {
                Flap::Line(line) => {
                    let shortest = self
                        .motion
                        .samples()
                        .map(|x| (x[line.to.0] - x[line.from.0]).norm_squared())
                        .fold(f64::INFINITY, f64::min);
                    if shortest.is_nan() || shortest <= 0.0 {
                        return Err(AnalysisError::WingLineVanishes {
                            wing: wing.label.clone(),
                            from: self.mechanism.name(line.from).to_string(),
                            to: self.mechanism.name(line.to).to_string(),
                        });
                    }
                    let range = match self.limits_in_closed_form(line) {
                        Some(range) => range,
                        None => {
                            let keys = self.samples(|x| line.key(x));
                            self.turns_fully(wing, &keys)?;
                            periodic_range(self.motion.angles(), &keys, |a| {
                                self.at(a, |p| line.signal(p))
                            })
                        }
                    };
                    let middle = 0.5 * (range.max.value + range.min.value);
                    if middle.cos() < 0.0 {
                        return Err(AnalysisError::WingPointsInboard {
                            wing: wing.label.clone(),
                            middle_deg: middle.to_degrees(),
                            hint: wing
                                .mirror_hint
                                .as_ref()
                                .map_or(String::new(), |h| format!(" ({h})")),
                        });
                    }
                    figures.push(
                        flap("flap_up", "up, above horizontal", range.max.value)
                            .at(range.max.angle),
                    );
                    figures.push(
                        flap("flap_down", "down, below horizontal", -range.min.value)
                            .at(range.min.angle),
                    );
                    figures.push(flap(
                        "flap_range",
                        "range",
                        range.max.value - range.min.value,
                    ));
                    if primary {
                        let downstroke = (range.min.angle - range.max.angle).rem_euclid(TAU);
                        let flaps = range.max.value - range.min.value > STILL_WING
                            && downstroke > 0.0
                            && downstroke < TAU;
                        if flaps {
                            stroke_figures(figures, Some(downstroke), None);
                            strokes = Some(Strokes {
                                top: range.max.angle,
                                downstroke,
                            });
                        } else {
                            stroke_figures(figures, None, Some(STILL_WING_HINT));
                        }
                    }
                }
                Flap::Undeclared(hint) => {
                    let hint = Some(hint);
                    let up = flap("flap_up", "up, above horizontal", 0.0).at(f64::NAN);
                    let down = flap("flap_down", "down, below horizontal", 0.0).at(f64::NAN);
                    figures.push(up.missing(hint));
                    figures.push(down.missing(hint));
                    figures.push(flap("flap_range", "range", 0.0).missing(hint));
                    if primary {
                        stroke_figures(figures, None, hint);
                    }
                }
                Flap::Beat(beat) => beat_figures(figures, &beat),
            }
        }
        Ok(strokes)
    }

    /// The extremes of a line fixed to the rocker of a crank-rocker loop whose crank turns
    /// steadily over the whole cycle: at the rocker's limit positions ([`CrankLoop::limit_angles`]), so nothing is located on samples.
    /// `None` for any other line.
    fn limits_in_closed_form(&self, line: LineAngle) -> Option<Range> {
        // Only a crank turning over the whole turn reaches both limit positions.
        if self.motion.angles_are_phases() {
            return None;
        }
        let mechanism = self.mechanism;
        let on_rocker = |l: &CrankLoop| {
            mechanism.links().iter().any(|link| {
                [l.rocker_pivot, l.dyad, line.from, line.to]
                    .iter()
                    .all(|p| link.points.contains(p))
            })
        };
        let crank_rocker = |l: &CrankLoop| {
            let [a, h, b, g] = l.lengths();
            GrashofTerms::new(a, h, b, g).class() == GrashofClass::CrankRocker
        };
        let found = (0..mechanism.point_count())
            .filter_map(|p| CrankLoop::of(mechanism, PointId(p)))
            .find(|l| crank_rocker(l) && on_rocker(l))?;
        let [first, second] = found.limit_angles()?.map(|angle| {
            self.at(angle, |p| line.signal(p).value)
                .map(|value| Extremum { angle, value })
        });
        let (first, mut second) = (first?, second?);
        // A rocker swings less than half a turn: read both limits on one side of the line
        // angle's branch cut.
        if (first.value - second.value).abs() > std::f64::consts::PI {
            second.value += TAU.copysign(first.value - second.value);
        }
        let (max, min) = if first.value >= second.value {
            (first, second)
        } else {
            (second, first)
        };
        Some(Range { max, min })
    }

    /// A wing line that turns fully over the cycle has no flap limits: its direction winds
    /// once round, seen in the samples of its direction key (a pseudo-angle, whose period is
    /// 4 and which changes by less than 2 over any step of less than half a turn).
    fn turns_fully(&self, wing: &Wing, keys: &[f64]) -> Result<(), AnalysisError> {
        let n = keys.len();
        let winding: f64 = (0..n)
            .map(|k| {
                let d = keys[(k + 1) % n] - keys[k];
                d - 4.0 * ((d + 2.0) / 4.0).floor()
            })
            .sum();
        if winding.abs() > 2.0 {
            return Err(AnalysisError::NoFlapLimits {
                wing: wing.label.clone(),
            });
        }
        Ok(())
    }

    /// Each joint angle's extremes over the cycle, and with strokes its largest magnitude over
    /// each: that is at one of the stroke's two ends (the exact flap extremes, which belong to
    /// both strokes) or at an interior extreme of the angle, refined from the samples.
    pub(super) fn joint_angles(&self, figures: &mut Figures, strokes: Option<Strokes>) {
        let angles = self.motion.angles();
        for joint in &self.model.outputs.joint_angles {
            let angle = joint.angle;
            let values = self.samples(|x| angle.value(x));
            let signal = |a: f64| self.at(a, |p| angle.signal(p));
            let range = periodic_range(angles, &values, signal);
            let key = |s: &str| format!("{}_{s}", joint.key);
            let label = |s: &str| format!("{} {s}", joint.label);
            figures.push(
                Figure::number(key("min"), label("least"), Unit::Angle, range.min.value)
                    .at(range.min.angle),
            );
            figures.push(
                Figure::number(key("max"), label("largest"), Unit::Angle, range.max.value)
                    .at(range.max.angle),
            );
            let Some(strokes) = strokes else { continue };
            let bottom = strokes.top + strokes.downstroke;
            let ends = [strokes.top, bottom].map(|a| signal(a).map_or(0.0, |s| s.value.abs()));
            let (mut up, mut down) = (ends[0].max(ends[1]), ends[0].max(ends[1]));
            let n = values.len();
            let step = TAU / n as f64;
            for k in 0..n {
                let (prev, here, next) = (values[(k + n - 1) % n], values[k], values[(k + 1) % n]);
                let extreme = (here >= prev && here >= next) || (here <= prev && here <= next);
                if !extreme {
                    continue;
                }
                // Newton on the angle's rate, kept within the neighbouring samples.
                let (lo, hi) = (angles[k] - step, angles[k] + step);
                let mut x = angles[k];
                for _ in 0..8 {
                    let Some(s) = signal(x) else { break };
                    let next = x - s.rate / s.curvature;
                    if !(next.is_finite() && next > lo && next < hi) || (next - x).abs() < 1e-13 {
                        break;
                    }
                    x = next;
                }
                let value = signal(x).map_or(here, |s| s.value).abs().max(here.abs());
                if strokes.in_downstroke(x) {
                    down = down.max(value);
                } else {
                    up = up.max(value);
                }
            }
            for e in [range.min, range.max] {
                if strokes.in_downstroke(e.angle) {
                    down = down.max(e.value.abs());
                } else {
                    up = up.max(e.value.abs());
                }
            }
            figures.push(Figure::number(
                key("upstroke"),
                label("on the upstroke, largest |value|"),
                Unit::Angle,
                up,
            ));
            figures.push(Figure::number(
                key("downstroke"),
                label("on the downstroke, largest |value|"),
                Unit::Angle,
                down,
            ));
        }
    }

    /// Each extent's largest and least reach, their ratio and the points that set them, and
    /// the primary wing's flap angle there. The reach is the largest of the points' x: its
    /// maximum is the largest refined maximum of any point that is outermost somewhere; at
    /// each local minimum of the sampled reach the outermost point's x is refined, and kept
    /// while that point stays outermost.
    pub(super) fn extents(&self, figures: &mut Figures) -> Result<(), AnalysisError> {
        let angles = self.motion.angles();
        for extent in &self.model.outputs.extents {
            let points = &extent.points;
            let steps = self.motion.steps();
            let mut reach = Vec::with_capacity(steps);
            let mut outermost = Vec::with_capacity(steps);
            let mut xs = vec![Vec::with_capacity(steps); points.len()];
            for k in 0..steps {
                let x = self.motion.positions(k);
                let mut best = (f64::NEG_INFINITY, 0);
                for (j, &p) in points.iter().enumerate() {
                    xs[j].push(x[p.0].x);
                    if x[p.0].x > best.0 {
                        best = (x[p.0].x, j);
                    }
                }
                reach.push(best.0);
                outermost.push(best.1);
            }
            let coordinate =
                |p: PointId| move |a: f64| self.at(a, |pose| coordinate_signal(p, 0, pose));
            let mut max = Extremum {
                angle: 0.0,
                value: f64::NEG_INFINITY,
            };
            let mut max_point = points[0];
            for (j, &p) in points.iter().enumerate() {
                if !outermost.contains(&j) {
                    continue;
                }
                let range = periodic_range(angles, &xs[j], coordinate(p));
                if range.max.value > max.value {
                    max = range.max;
                    max_point = p;
                }
            }
            let n = reach.len();
            let (lo, hi) = reach
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &s| {
                    (a.min(s), b.max(s))
                });
            let near = 0.05 * (hi - lo);
            let mut min = Extremum {
                angle: 0.0,
                value: f64::INFINITY,
            };
            let mut min_point = points[0];
            let mut position = vec![Vec2::zeros(); self.mechanism.point_count()];
            for k in 0..n {
                let (prev, here, next) = (reach[(k + n - 1) % n], reach[k], reach[(k + 1) % n]);
                if !(here <= prev && here <= next && here <= lo + near) {
                    continue;
                }
                let p = points[outermost[k]];
                let mut candidate = (
                    Extremum {
                        angle: angles[k],
                        value: here,
                    },
                    p,
                );
                if let Some(e) =
                    local_extremum(angles, k, coordinate(p)).filter(|e| e.value <= here)
                {
                    let still_outermost = self
                        .mechanism
                        .solve_positions(e.angle, &mut position)
                        .is_ok()
                        && reach_of(points, &position) <= e.value;
                    if still_outermost {
                        candidate = (e, p);
                    }
                }
                if candidate.0.value < min.value {
                    (min, min_point) = candidate;
                }
            }
            push_extremes(
                figures,
                &extent.key,
                &extent.label,
                Unit::Length,
                min,
                max,
                true,
            )?;
            let key = |s: &str| format!("{}_{s}", extent.key);
            let label = |s: &str| format!("{} {s}", extent.label);
            let name = |p: PointId| self.mechanism.name(p).to_string();
            figures.push(Figure::text(
                key("point"),
                label("largest, at"),
                name(max_point),
            ));
            figures.push(Figure::text(
                key("min_point"),
                label("least, at"),
                name(min_point),
            ));
            if let Some(wing) = self.model.outputs.primary_wing() {
                for (s, e) in [("max", max), ("min", min)] {
                    let value = match wing.flap {
                        Flap::Undeclared(_) => None,
                        flap => flap.value(&self.positions_at(e.angle)?, e.angle),
                    };
                    figures.push(Figure::optional(
                        format!("flap_angle_at_{}_{s}", extent.key),
                        format!(
                            "flap angle at the {} {}",
                            if s == "max" { "largest" } else { "least" },
                            extent.label
                        ),
                        Unit::Angle,
                        value,
                    ));
                }
            }
        }
        Ok(())
    }

    /// Each area's extremes and their ratio: refined as one smooth signal while the polygon
    /// keeps its orientation over the cycle, else the sampled extremes of its size.
    pub(super) fn areas(&self, figures: &mut Figures) -> Result<(), AnalysisError> {
        let angles = self.motion.angles();
        for area in &self.model.outputs.areas {
            let outline = &area.outline;
            let areas = self.samples(|x| signed_area(outline, x));
            let orientation = areas[0].signum();
            let smooth = areas.iter().all(|a| a.signum() == orientation && *a != 0.0);
            let (max, min) = if smooth {
                let oriented: Vec<f64> = areas.iter().map(|a| a * orientation).collect();
                let range = periodic_range(angles, &oriented, |a| {
                    self.at(a, |pose| {
                        signed_area_signal(outline, pose).scaled(orientation)
                    })
                });
                (range.max, range.min)
            } else {
                let sampled = |better: fn(f64, f64) -> bool| {
                    let mut best = Extremum {
                        angle: angles[0],
                        value: areas[0].abs(),
                    };
                    for (&angle, a) in angles.iter().zip(&areas) {
                        if better(a.abs(), best.value) {
                            best = Extremum {
                                angle,
                                value: a.abs(),
                            };
                        }
                    }
                    best
                };
                (sampled(|a, b| a > b), sampled(|a, b| a < b))
            };
            push_extremes(figures, &area.key, &area.label, Unit::Area, min, max, true)?;
        }
        Ok(())
    }

    /// Each coordinate's extremes and range.
    pub(super) fn coordinates(&self, figures: &mut Figures) -> Result<(), AnalysisError> {
        for c in &self.model.outputs.coordinates {
            let (point, axis) = (c.point, c.axis);
            let values = self.samples(|x| x[point.0][axis]);
            let range = periodic_range(self.motion.angles(), &values, |a| {
                self.at(a, |pose| coordinate_signal(point, axis, pose))
            });
            push_extremes(
                figures,
                &c.key,
                &c.label,
                Unit::Length,
                range.min,
                range.max,
                false,
            )?;
            figures.push(Figure::number(
                format!("{}_range", c.key),
                format!("{} range", c.label),
                Unit::Length,
                range.max.value - range.min.value,
            ));
        }
        Ok(())
    }

    /// With a prescribed beat, every extent, area and coordinate at each of the beat's phases.
    pub(super) fn phases(&self, figures: &mut Figures) -> Result<(), AnalysisError> {
        let outputs = &self.model.outputs;
        let Some(Flap::Beat(beat)) = outputs.primary_wing().map(|w| w.flap) else {
            return Ok(());
        };
        for (phase, at) in Beat::PHASES {
            let angle = beat.crank_angle_at(at);
            let position = self.positions_at(angle)?;
            let words = phase.replace('_', "-");
            for e in &outputs.extents {
                figures.push(Figure::number(
                    format!("{}_{phase}", e.key),
                    format!("{} at {words}", e.label),
                    Unit::Length,
                    reach_of(&e.points, &position),
                ));
            }
            for a in &outputs.areas {
                figures.push(Figure::number(
                    format!("{}_{phase}", a.key),
                    format!("{} at {words}", a.label),
                    Unit::Area,
                    signed_area(&a.outline, &position).abs(),
                ));
            }
            for c in &outputs.coordinates {
                figures.push(Figure::number(
                    format!("{}_{phase}", c.key),
                    format!("{} at {words}", c.label),
                    Unit::Length,
                    position[c.point.0][c.axis],
                ));
            }
        }
        Ok(())
    }

    /// Each mirror gap: twice the smallest x of its points over the cycle, the point that sets
    /// it and the crank angle where it does (0 for a ground point, which never moves). Every
    /// link is the convex hull of its joints, so a link's nearest point to the centreline is
    /// one of them. A moving point's smallest x is refined between samples as the root of its
    /// analytic v_x, so the gap is exact and smooth in the dimensions; only points whose
    /// sampled minimum could be the overall one are refined: between samples a minimum lies at
    /// most M h^2 / 8 below the nearest sample (h the sample spacing, M the largest |a_x|), M
    /// h^2 is estimated from the samples' second differences, and the window allowed is eight
    /// times that.
    pub(super) fn gaps(&self, figures: &mut Figures) {
        for gap in &self.model.outputs.gaps {
            let mut nearest = (f64::INFINITY, gap.points[0], 0.0);
            for &p in &gap.points {
                if let Placement::Fixed(at) = *self.mechanism.placement(p) {
                    if at.x < nearest.0 {
                        nearest = (at.x, p, 0.0);
                    }
                }
            }
            let moving: Vec<PointId> = gap
                .points
                .iter()
                .copied()
                .filter(|&p| !matches!(self.mechanism.placement(p), Placement::Fixed(_)))
                .collect();
            let moving_x: Vec<Vec<f64>> =
                moving.iter().map(|&p| self.samples(|x| x[p.0].x)).collect();
            let sampled: Vec<(f64, usize, f64)> = moving_x
                .iter()
                .map(|x| {
                    let (k, min) =
                        x.iter()
                            .copied()
                            .enumerate()
                            .fold(
                                (0, f64::INFINITY),
                                |b, (k, v)| if v < b.1 { (k, v) } else { b },
                            );
                    let bend = largest_second_difference(x);
                    (min, k, bend)
                })
                .collect();
            let lowest = sampled.iter().map(|s| s.0).fold(nearest.0, f64::min);
            let angles = self.motion.angles();
            for (j, &(min, k, bend)) in sampled.iter().enumerate() {
                if min - bend > lowest {
                    continue;
                }
                let p = moving[j];
                let refined = periodic_range(angles, &moving_x[j], |a| {
                    self.at(a, |pose| coordinate_signal(p, 0, pose))
                })
                .min;
                let (value, angle) = if refined.value <= min {
                    (refined.value, refined.angle)
                } else {
                    (min, angles[k])
                };
                if value < nearest.0 {
                    nearest = (value, p, angle);
                }
            }
            let key = |s: &str| format!("{}_{s}", gap.key);
            figures.push(Figure::number(
                key("min"),
                format!("{}, least", gap.label),
                Unit::Length,
                2.0 * nearest.0,
            ));
            figures.push(Figure::text(
                key("point"),
                format!("{}, at point", gap.label),
                self.mechanism.name(nearest.1),
            ));
            figures.push(Figure::number(
                key("crank"),
                format!("{}, at crank angle", gap.label),
                Unit::Angle,
                nearest.2,
            ));
        }
    }

    /// The largest distance between a point and the mirror image of its twin, over the cycle.
    pub(super) fn mirror(&self, figures: &mut Figures) {
        let pairs = &self.model.outputs.mirror_pairs;
        if pairs.is_empty() {
            return;
        }
        let mut error: f64 = 0.0;
        for k in 0..self.motion.steps() {
            let x = self.motion.positions(k);
            for &(r, l) in pairs {
                let m = Vec2::new(-x[r.0].x, x[r.0].y);
                error = error.max((x[l.0] - m).norm());
            }
        }
        figures.push(Figure::number(
            "mirror_error",
            "mirror error",
            Unit::Length,
            error,
        ));
    }
}

/// A flap range (rad) at or below which a wing is taken not to flap: it has no strokes, so no
/// time ratio.
const STILL_WING: f64 = 1e-12;

/// Why a wing that does not flap has no time ratio, as the figure's hint.
const STILL_WING_HINT: &str =
    "a wing that flaps (this design's flap range is zero, so it has no strokes)";

/// The time ratio and the downstroke's share of the turn (missing without a downstroke, for
/// want of `hint`).
fn stroke_figures(figures: &mut Figures, downstroke: Option<f64>, hint: Option<&'static str>) {
    let (fraction, ratio) = match downstroke {
        Some(d) => {
            let upstroke = TAU - d;
            (d / TAU, d.max(upstroke) / d.min(upstroke))
        }
        None => (0.0, 0.0),
    };
    for figure in [
        Figure::number(
            "time_ratio",
            "time ratio, slower stroke to faster",
            Unit::Ratio,
            ratio,
        ),
        Figure::number(
            "downstroke_fraction",
            "downstroke's share of the cycle",
            Unit::Ratio,
            fraction,
        ),
    ] {
        figures.push(if downstroke.is_some() {
            figure
        } else {
            figure.missing(hint)
        });
    }
}

/// A prescribed beat's amplitude, its phase and the crank angles of its phases.
fn beat_figures(figures: &mut Figures, beat: &Beat) {
    figures.push(Figure::number(
        "beat_amplitude",
        "beat amplitude (prescribed)",
        Unit::Angle,
        beat.amplitude,
    ));
    figures.push(Figure::number(
        "crank_phase",
        "crank angle where the beat rises through zero",
        Unit::Angle,
        beat.phase,
    ));
    for (phase, at) in Beat::PHASES {
        figures.push(Figure::number(
            format!("crank_angle_{phase}"),
            format!("crank angle at {}", phase.replace('_', "-")),
            Unit::Angle,
            beat.crank_angle_at(at),
        ));
    }
}

/// The largest x of `points` at `position`.
/// `<key>_min` and `<key>_max` at their crank angles and, with `ratio`, `<key>_ratio` of
/// largest to least, which needs a least above zero.
fn push_extremes(
    figures: &mut Figures,
    key: &str,
    label: &str,
    unit: Unit,
    min: Extremum,
    max: Extremum,
    ratio: bool,
) -> Result<(), AnalysisError> {
    // Zero, negative or not a number: no ratio.
    if ratio && min.value.partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater) {
        return Err(AnalysisError::NoRatio {
            what: label.into(),
            least: format!("{:.3} {}", unit.shown(min.value), unit.symbol()),
        });
    }
    let key = |s: &str| format!("{key}_{s}");
    let label = |s: &str| format!("{label} {s}");
    figures.push(Figure::number(key("min"), label("least"), unit, min.value).at(min.angle));
    figures.push(Figure::number(key("max"), label("largest"), unit, max.value).at(max.angle));
    if ratio {
        figures.push(Figure::number(
            key("ratio"),
            label("ratio, largest to least"),
            Unit::Ratio,
            max.value / min.value,
        ));
    }
    Ok(())
}

fn reach_of(points: &[PointId], position: &[Vec2]) -> f64 {
    points
        .iter()
        .map(|p| position[p.0].x)
        .fold(f64::NEG_INFINITY, f64::max)
}

/// The largest second difference `|x[k+1] - 2 x[k] + x[k-1]|` of a periodic sequence (its
/// ends wrap round), with no division or remainder per sample.
fn largest_second_difference(x: &[f64]) -> f64 {
    let n = x.len();
    if n < 3 {
        return (0..n)
            .map(|k| (x[(k + 1) % n] - 2.0 * x[k] + x[(k + n - 1) % n]).abs())
            .fold(0.0, f64::max);
    }
    let inner = x
        .windows(3)
        .map(|w| (w[2] - 2.0 * w[1] + w[0]).abs())
        .fold(0.0, f64::max);
    let first = (x[1] - 2.0 * x[0] + x[n - 1]).abs();
    let last = (x[0] - 2.0 * x[n - 1] + x[n - 2]).abs();
    inner.max(first).max(last)
}
