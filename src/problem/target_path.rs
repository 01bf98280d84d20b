//! The `[target_path]` section: the wanted closed path of one traced point, as points in mm or
//! as a sampled figure-eight or ellipse, and how it is matched (`match = "position"` or
//! `"shape"`, see [`crate::analysis::path_match`]).
//!
//! The figure-eight is the lemniscate of Gerono scaled to a box `width_mm` by `height_mm`
//! about `centre_mm`, turned by `rotation_deg` counter-clockwise:
//! `x = (width / 2) sin t`, `y = height sin t cos t = (height / 2) sin 2t` before the turn,
//! sampled at `t = 2 pi k / samples` (`k = 0..samples`): it crosses itself at the centre, its
//! lobes lie either side of the centre along the width, the one on the +x side travelled
//! clockwise and the other counter-clockwise. The ellipse is `x = a cos t`, `y = b sin t` with `semi_axes_mm = [a, b]`,
//! turned and centred the same way, sampled the same way (counter-clockwise from the end of
//! its `a` axis).

use super::limits::{self, count};
use super::{field, FieldError};
use crate::analysis::path_match::{MatchMode, TargetPath};
use crate::linkage::Vec2;
use serde::{Deserialize, Serialize};

/// What a match compares, as written.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum MatchKind {
    /// Each target point's distance to the path, timing free.
    Position,
    /// Normalised elliptic Fourier descriptors.
    Shape,
}

/// The section as written (mm, deg).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TargetPathSpec {
    /// The traced point it applies to (default: the first traced point).
    #[serde(default)]
    pub point: Option<String>,
    /// What is compared.
    #[serde(rename = "match")]
    pub mode: MatchKind,
    /// Harmonics a shape match compares (shape only).
    #[serde(default)]
    pub harmonics: Option<usize>,
    /// Whether the order given is the order of travel; default false.
    #[serde(default)]
    pub ordered: bool,
    /// The points, mm (a closed path).
    #[serde(default)]
    pub points: Option<Vec<[f64; 2]>>,
    /// A lemniscate of Gerono.
    #[serde(default)]
    pub figure_eight: Option<FigureEightSpec>,
    /// An ellipse.
    #[serde(default)]
    pub ellipse: Option<EllipseSpec>,
}

/// A lemniscate of Gerono in a `width_mm` by `height_mm` box (see the module's notes).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FigureEightSpec {
    /// Its centre (the crossing), mm.
    pub centre_mm: [f64; 2],
    /// Its extent along its lobes, mm.
    pub width_mm: f64,
    /// Its extent across them, mm.
    pub height_mm: f64,
    /// Its turn counter-clockwise, deg; default 0.
    #[serde(default)]
    pub rotation_deg: f64,
    /// Points sampled.
    pub samples: usize,
}

/// An ellipse (see the module's notes).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EllipseSpec {
    /// Its centre, mm.
    pub centre_mm: [f64; 2],
    /// Its semi-axes `[a, b]`, mm.
    pub semi_axes_mm: [f64; 2],
    /// Its turn counter-clockwise, deg; default 0.
    #[serde(default)]
    pub rotation_deg: f64,
    /// Points sampled.
    pub samples: usize,
}

/// `centre + R(rotation) (x, y)`, mm.
fn placed(centre: [f64; 2], rotation_deg: f64, x: f64, y: f64) -> [f64; 2] {
    let (s, c) = rotation_deg.to_radians().sin_cos();
    [centre[0] + c * x - s * y, centre[1] + s * x + c * y]
}

fn positive(at: &str, value: f64) -> Result<(), FieldError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(field(
            at,
            format!("must be a positive length in mm, got {value}"),
        ))
    }
}

impl TargetPathSpec {
    /// The target points, mm, as written or sampled.
    pub fn points_mm(&self) -> Result<Vec<[f64; 2]>, FieldError> {
        let given = [
            self.points.is_some(),
            self.figure_eight.is_some(),
            self.ellipse.is_some(),
        ];
        if given.iter().filter(|g| **g).count() != 1 {
            return Err(field(
                "target_path",
                "give exactly one of points, figure_eight or ellipse",
            ));
        }
        let turn = |k: usize, n: usize| std::f64::consts::TAU * k as f64 / n as f64;
        if let Some(points) = &self.points {
            return Ok(points.clone());
        }
        if let Some(f) = &self.figure_eight {
            positive("target_path.figure_eight.width_mm", f.width_mm)?;
            positive("target_path.figure_eight.height_mm", f.height_mm)?;
            let n = count(
                "target_path.figure_eight.samples",
                f.samples,
                4,
                limits::MAX_TARGET_POINTS,
            )?;
            return Ok((0..n)
                .map(|k| {
                    let t = turn(k, n);
                    placed(
                        f.centre_mm,
                        f.rotation_deg,
                        0.5 * f.width_mm * t.sin(),
                        0.5 * f.height_mm * (2.0 * t).sin(),
                    )
                })
                .collect());
        }
        let e = self.ellipse.as_ref().expect("one of the three is given");
        positive("target_path.ellipse.semi_axes_mm", e.semi_axes_mm[0])?;
        positive("target_path.ellipse.semi_axes_mm", e.semi_axes_mm[1])?;
        let n = count(
            "target_path.ellipse.samples",
            e.samples,
            4,
            limits::MAX_TARGET_POINTS,
        )?;
        Ok((0..n)
            .map(|k| {
                let t = turn(k, n);
                placed(
                    e.centre_mm,
                    e.rotation_deg,
                    e.semi_axes_mm[0] * t.cos(),
                    e.semi_axes_mm[1] * t.sin(),
                )
            })
            .collect())
    }

    /// The points' field, for errors about their count.
    fn points_field(&self) -> &'static str {
        if self.points.is_some() {
            "target_path.points"
        } else if self.figure_eight.is_some() {
            "target_path.figure_eight.samples"
        } else {
            "target_path.ellipse.samples"
        }
    }

    /// The SI target, checked: at least 4 points, harmonics for a shape match only and no
    /// more than the points carry (N harmonics need 2 N + 1 points, and as many samples of
    /// the cycle, `steps`).
    pub fn target(&self, steps: usize) -> Result<TargetPath, FieldError> {
        let points = self.points_mm()?;
        count(
            self.points_field(),
            points.len(),
            4,
            limits::MAX_TARGET_POINTS,
        )
        .map_err(|_| {
            field(
                self.points_field(),
                format!(
                    "has {} points: a target path needs at least 4 (and at most {})",
                    points.len(),
                    limits::MAX_TARGET_POINTS
                ),
            )
        })?;
        let mode = match (self.mode, self.harmonics) {
            (MatchKind::Position, None) => MatchMode::Position,
            (MatchKind::Position, Some(_)) => {
                return Err(field(
                    "target_path.harmonics",
                    "harmonics apply to match = \"shape\" only",
                ))
            }
            (MatchKind::Shape, None) => {
                return Err(field(
                    "target_path.harmonics",
                    "a shape match needs harmonics = N, the Fourier harmonics it compares",
                ))
            }
            (MatchKind::Shape, Some(h)) => {
                count("target_path.harmonics", h, 1, limits::MAX_HARMONICS)?;
                for (what, n) in [("target points", points.len()), ("analysis.steps", steps)] {
                    if n < 2 * h + 1 {
                        return Err(field(
                            "target_path.harmonics",
                            format!(
                                "{h} harmonics need at least {} points (2 N + 1); {what} gives {n}",
                                2 * h + 1
                            ),
                        ));
                    }
                }
                MatchMode::Shape { harmonics: h }
            }
        };
        let si: Vec<Vec2> = points
            .iter()
            .map(|p| Vec2::new(p[0] * 1e-3, p[1] * 1e-3))
            .collect();
        TargetPath::new(self.point.clone(), si, self.ordered, mode).map_err(|e| {
            let at = match e {
                crate::analysis::path_match::TargetError::TooManyHarmonics { .. } => {
                    "target_path.harmonics"
                }
                _ => self.points_field(),
            };
            field(at, e.to_string())
        })
    }
}
