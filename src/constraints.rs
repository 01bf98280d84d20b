//! Constraints as named signed margins: each margin is >= 0 when satisfied and is measured in
//! the constraint's own unit (degrees, millimetres, or a plain ratio), so that a report can
//! say how far a design is from every limit and an optimiser can tell which ones are active.

use crate::analysis::bat::BatWingAnalysis;
use crate::analysis::figure_eight::PathShape;
use crate::analysis::fold::FoldWingAnalysis;
use crate::analysis::linkage::LinkageAnalysis;
use crate::analysis::{FourBarAnalysis, GrashofClass};
use crate::evaluate::Detail;
use crate::linkage::fourbar::{FourBar, FourBarLink};
use serde::{Deserialize, Serialize};

/// One requirement on a design, as written in a problem file (`kind = "..."`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum Constraint {
    /// The lengths must form this Grashof class (margin: smallest signed Grashof term, mm).
    Grashof { class: GrashofClass },
    /// The transmission angle stays within the window over the whole cycle (deg).
    TransmissionAngle {
        #[serde(default = "default_mu_min")]
        min_deg: f64,
        #[serde(default = "default_mu_max")]
        max_deg: f64,
    },
    /// This link is the shortest (margin: next-shortest minus this, mm).
    ShortestLink { link: FourBarLink },
    /// This link is the longest (margin: this minus next-longest, mm).
    LongestLink { link: FourBarLink },
    /// Bounds on one link's length (mm).
    Length {
        link: FourBarLink,
        min_mm: Option<f64>,
        max_mm: Option<f64>,
    },
    /// Bounds on the ratio of two links' lengths.
    LengthRatio {
        numerator: FourBarLink,
        denominator: FourBarLink,
        min: Option<f64>,
        max: Option<f64>,
    },
    /// Mirrored dual-crank layout: the rocker (O4 and B) must stay on its own side of the mirror
    /// plane, which lies `mirror_offset_mm` on the -x side of the crank pivot O2 (mm).
    Clash {
        #[serde(default)]
        mirror_offset_mm: f64,
    },
    /// Highest flap angle within `tolerance_deg` of the target (deg).
    FlapUp { target_deg: f64, tolerance_deg: f64 },
    /// Lowest flap angle (positive below horizontal) within `tolerance_deg` of the target (deg).
    FlapDown { target_deg: f64, tolerance_deg: f64 },
    /// At least this much flap range (deg).
    MinFlapRange { min_deg: f64 },
    /// Folding wing: the outer wing folds by at least this much during the upstroke (deg).
    FoldUpstroke { min_deg: f64 },
    /// Folding wing: the outer wing stays within this much of fully extended during the
    /// downstroke (deg).
    FoldDownstroke { max_deg: f64 },
    /// Folding wing: the wing-tip path is a figure-eight whose smaller lobe covers at least
    /// `min_lobe_fraction` of the path's bounding box (margin in that fraction).
    FigureEight {
        #[serde(default = "default_lobe_fraction")]
        min_lobe_fraction: f64,
    },
    /// Folding wing: the two wings' links stay at least `min_gap_mm` apart across the body
    /// centreline over the whole cycle (margin: smallest gap minus `min_gap_mm`, mm).
    SideClearance { min_gap_mm: f64 },
    /// With a `[wing]` and `[flight]`: the wings' cycle-mean lift at least carries the flying
    /// weight (margin: mean lift minus weight, N).
    LiftSupportsWeight,
    /// With a `[wing]` and `[flight]`: the wings' cycle-mean thrust at least overcomes the
    /// body drag (margin: mean thrust minus body drag, N).
    ThrustOvercomesDrag,
}

fn default_lobe_fraction() -> f64 {
    0.01
}

fn default_mu_min() -> f64 {
    40.0
}

fn default_mu_max() -> f64 {
    140.0
}

/// The value of one constraint for one design.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Margin {
    pub name: String,
    /// >= 0 when satisfied, in `unit`.
    pub margin: f64,
    pub unit: &'static str,
    pub satisfied: bool,
}

impl Margin {
    fn new(name: impl Into<String>, margin: f64, unit: &'static str) -> Self {
        Margin {
            name: name.into(),
            margin,
            unit,
            satisfied: margin >= 0.0,
        }
    }

    /// Within `tolerance` (in the margin's unit) of its limit.
    pub fn is_active(&self, tolerance: f64) -> bool {
        self.margin.abs() <= tolerance
    }
}

const MM: f64 = 1e3;

impl Constraint {
    /// A short label for tables.
    pub fn label(&self) -> String {
        match self {
            Constraint::Grashof { class } => format!("Grashof class {class}"),
            Constraint::TransmissionAngle { min_deg, max_deg } => {
                format!("transmission angle in {min_deg}..{max_deg} deg")
            }
            Constraint::ShortestLink { link } => format!("{} is the shortest link", link.name()),
            Constraint::LongestLink { link } => format!("{} is the longest link", link.name()),
            Constraint::Length { link, .. } => format!("{} length bounds", link.name()),
            Constraint::LengthRatio {
                numerator,
                denominator,
                ..
            } => {
                format!("{}/{} ratio bounds", numerator.name(), denominator.name())
            }
            Constraint::Clash { mirror_offset_mm } => format!(
                "no clash with the mirrored rocker (plane {mirror_offset_mm} mm inboard of O2)"
            ),
            Constraint::FlapUp {
                target_deg,
                tolerance_deg,
            } => format!("flap up {target_deg} +- {tolerance_deg} deg"),
            Constraint::FlapDown {
                target_deg,
                tolerance_deg,
            } => format!("flap down {target_deg} +- {tolerance_deg} deg"),
            Constraint::MinFlapRange { min_deg } => format!("flap range at least {min_deg} deg"),
            Constraint::FoldUpstroke { min_deg } => {
                format!("outer wing folds at least {min_deg} deg on the upstroke")
            }
            Constraint::FoldDownstroke { max_deg } => {
                format!("outer wing within {max_deg} deg of extended on the downstroke")
            }
            Constraint::FigureEight { min_lobe_fraction } => {
                format!("wing-tip path a figure-eight, smaller lobe at least {min_lobe_fraction} of its box")
            }
            Constraint::SideClearance { min_gap_mm } => {
                format!("wings at least {min_gap_mm} mm apart across the centreline")
            }
            Constraint::LiftSupportsWeight => "mean lift at least the weight".into(),
            Constraint::ThrustOvercomesDrag => "mean thrust at least the body drag".into(),
        }
    }

    /// Whether the constraint means anything for a mechanism of this kind.
    pub fn applies_to(&self, kind: &str) -> bool {
        match self {
            Constraint::TransmissionAngle { .. } => true,
            // The bat wing's flapping is prescribed, not a linkage output.
            Constraint::FlapUp { .. }
            | Constraint::FlapDown { .. }
            | Constraint::MinFlapRange { .. } => kind != "bat_wing",
            Constraint::Grashof { .. }
            | Constraint::ShortestLink { .. }
            | Constraint::LongestLink { .. }
            | Constraint::Length { .. }
            | Constraint::LengthRatio { .. }
            | Constraint::Clash { .. } => kind == "four_bar",
            Constraint::FigureEight { .. } => kind == "fold_wing" || kind == "linkage",
            Constraint::FoldUpstroke { .. }
            | Constraint::FoldDownstroke { .. }
            | Constraint::SideClearance { .. } => kind == "fold_wing",
            Constraint::LiftSupportsWeight | Constraint::ThrustOvercomesDrag => true,
        }
    }

    /// The margins of this constraint for an evaluated design (none where it does not apply).
    pub fn margins(&self, detail: &Detail) -> Vec<Margin> {
        match detail {
            Detail::FourBar(e) => self.four_bar_margins(&e.bar, &e.analysis),
            Detail::FoldWing(e) => self.fold_wing_margins(&e.analysis),
            Detail::BatWing(e) => self.bat_wing_margins(&e.analysis),
            Detail::Linkage(e) => self.linkage_margins(&e.analysis),
        }
    }

    /// The flap margins (`flap_up`, `flap_down`, `flap_range_min`, deg) of a wing whose flap
    /// limits are `up` above and `down` below horizontal (rad); `None` for other constraints.
    fn flap_margins(&self, up: f64, down: f64) -> Option<Vec<Margin>> {
        let deg = f64::to_degrees;
        let near = |name, value: f64, target: f64, tolerance: f64| {
            Margin::new(name, tolerance - (deg(value) - target).abs(), "deg")
        };
        Some(vec![match *self {
            Constraint::FlapUp {
                target_deg,
                tolerance_deg,
            } => near("flap_up", up, target_deg, tolerance_deg),
            Constraint::FlapDown {
                target_deg,
                tolerance_deg,
            } => near("flap_down", down, target_deg, tolerance_deg),
            Constraint::MinFlapRange { min_deg } => {
                Margin::new("flap_range_min", deg(up + down) - min_deg, "deg")
            }
            _ => return None,
        }])
    }

    /// The margins of this constraint for a linkage written point by point: the transmission
    /// window over every loop, the flap limits of its wing line, the figure-eight shape of its
    /// first traced point.
    pub fn linkage_margins(&self, a: &LinkageAnalysis) -> Vec<Margin> {
        match *self {
            Constraint::TransmissionAngle { min_deg, max_deg } => {
                let (lo, hi) = a.transmission_extremes();
                transmission_margins(lo, hi, min_deg, max_deg)
            }
            Constraint::FlapUp { .. }
            | Constraint::FlapDown { .. }
            | Constraint::MinFlapRange { .. } => a
                .wing
                .and_then(|w| self.flap_margins(w.up.value, w.down.value))
                .unwrap_or_default(),
            Constraint::FigureEight { min_lobe_fraction } => a
                .traces
                .first()
                .map(|t| {
                    vec![Margin::new(
                        "figure_eight",
                        figure_eight_margin(&t.shape, min_lobe_fraction),
                        "fraction",
                    )]
                })
                .unwrap_or_default(),
            _ => Vec::new(),
        }
    }

    /// Whether the constraint reads the loads (and so needs `[wing]` and `[flight]`).
    pub fn needs_loads(&self) -> bool {
        matches!(
            self,
            Constraint::LiftSupportsWeight | Constraint::ThrustOvercomesDrag
        )
    }

    /// The margins of this constraint that come from the loads (none for the others).
    pub fn load_margins(
        &self,
        loads: &crate::evaluate::Loads,
        spec: &crate::problem::LoadSpec,
    ) -> Vec<Margin> {
        match self {
            Constraint::LiftSupportsWeight => vec![Margin::new(
                "lift_supports_weight",
                loads.mean_lift() - spec.weight,
                "N",
            )],
            Constraint::ThrustOvercomesDrag => vec![Margin::new(
                "thrust_overcomes_drag",
                loads.mean_thrust() - spec.body_drag,
                "N",
            )],
            _ => Vec::new(),
        }
    }

    /// The margins of this constraint for a bat wing: the transmission window over both
    /// loops (the others do not apply).
    pub fn bat_wing_margins(&self, a: &BatWingAnalysis) -> Vec<Margin> {
        match *self {
            Constraint::TransmissionAngle { min_deg, max_deg } => {
                let (lo, hi) = a.transmission_extremes();
                transmission_margins(lo, hi, min_deg, max_deg)
            }
            _ => Vec::new(),
        }
    }

    /// The margins of this constraint for a folding wing.
    pub fn fold_wing_margins(&self, a: &FoldWingAnalysis) -> Vec<Margin> {
        let deg = f64::to_degrees;
        match *self {
            Constraint::TransmissionAngle { min_deg, max_deg } => {
                let (lo, hi) = a.transmission_extremes();
                transmission_margins(lo, hi, min_deg, max_deg)
            }
            Constraint::FlapUp { .. }
            | Constraint::FlapDown { .. }
            | Constraint::MinFlapRange { .. } => self
                .flap_margins(a.inner_flap_up.value, a.inner_flap_down.value)
                .unwrap_or_default(),
            Constraint::FoldUpstroke { min_deg } => {
                vec![Margin::new(
                    "fold_upstroke",
                    deg(a.fold_upstroke) - min_deg,
                    "deg",
                )]
            }
            Constraint::FoldDownstroke { max_deg } => {
                vec![Margin::new(
                    "fold_downstroke",
                    max_deg - deg(a.fold_downstroke),
                    "deg",
                )]
            }
            Constraint::FigureEight { min_lobe_fraction } => {
                vec![Margin::new(
                    "figure_eight",
                    figure_eight_margin(&a.tip_path, min_lobe_fraction),
                    "fraction",
                )]
            }
            Constraint::SideClearance { min_gap_mm } => vec![Margin::new(
                "side_clearance",
                a.side_gap.gap * MM - min_gap_mm,
                "mm",
            )],
            _ => Vec::new(),
        }
    }

    /// Check the constraint's own numbers (a window with min above max, a negative tolerance).
    pub fn validate(&self) -> Result<(), String> {
        let finite = |v: f64, what: &str| {
            if v.is_finite() {
                Ok(())
            } else {
                Err(format!("{what} must be finite"))
            }
        };
        let ordered = |lo: Option<f64>, hi: Option<f64>, what: &str| match (lo, hi) {
            (Some(v), _) | (_, Some(v)) if !v.is_finite() => {
                Err(format!("{what}: bounds must be finite, got {v}"))
            }
            (Some(l), Some(h)) if l > h => Err(format!("{what}: min {l} is above max {h}")),
            (None, None) => Err(format!("{what}: give min, max or both")),
            _ => Ok(()),
        };
        match *self {
            Constraint::TransmissionAngle { min_deg, max_deg } => {
                finite(min_deg, "min_deg")?;
                finite(max_deg, "max_deg")?;
                if min_deg > max_deg {
                    return Err(format!("min_deg {min_deg} is above max_deg {max_deg}"));
                }
                Ok(())
            }
            Constraint::Length { min_mm, max_mm, .. } => ordered(min_mm, max_mm, "length"),
            Constraint::LengthRatio {
                min,
                max,
                numerator,
                denominator,
            } => {
                if numerator == denominator {
                    return Err("numerator and denominator are the same link".into());
                }
                ordered(min, max, "ratio")
            }
            Constraint::Clash { mirror_offset_mm } => finite(mirror_offset_mm, "mirror_offset_mm"),
            Constraint::FlapUp {
                target_deg,
                tolerance_deg,
            }
            | Constraint::FlapDown {
                target_deg,
                tolerance_deg,
            } => {
                finite(target_deg, "target_deg")?;
                if !(tolerance_deg.is_finite() && tolerance_deg >= 0.0) {
                    return Err(format!(
                        "tolerance_deg must be a non-negative number, got {tolerance_deg}"
                    ));
                }
                Ok(())
            }
            Constraint::MinFlapRange { min_deg } => finite(min_deg, "min_deg"),
            Constraint::FoldUpstroke { min_deg } => finite(min_deg, "min_deg"),
            Constraint::FoldDownstroke { max_deg } => finite(max_deg, "max_deg"),
            Constraint::FigureEight { min_lobe_fraction } => {
                // Zero would let a path that winds one way only pass: the margin is then 0.
                if min_lobe_fraction.is_finite()
                    && min_lobe_fraction > 0.0
                    && min_lobe_fraction < 1.0
                {
                    Ok(())
                } else {
                    Err(format!(
                        "min_lobe_fraction must be in (0, 1), got {min_lobe_fraction}"
                    ))
                }
            }
            Constraint::SideClearance { min_gap_mm } => {
                // A negative gap would let the wings cross each other.
                if min_gap_mm.is_finite() && min_gap_mm >= 0.0 {
                    Ok(())
                } else {
                    Err(format!(
                        "min_gap_mm must be a non-negative number, got {min_gap_mm}"
                    ))
                }
            }
            Constraint::Grashof { .. }
            | Constraint::ShortestLink { .. }
            | Constraint::LongestLink { .. }
            | Constraint::LiftSupportsWeight
            | Constraint::ThrustOvercomesDrag => Ok(()),
        }
    }

    /// The margins of this constraint (one or two) for a four-bar and its analysis.
    pub fn four_bar_margins(&self, bar: &FourBar, analysis: &FourBarAnalysis) -> Vec<Margin> {
        let others = |link: FourBarLink| {
            FourBarLink::ALL
                .into_iter()
                .filter(move |&l| l != link)
                .map(|l| bar.length(l))
        };
        match *self {
            Constraint::Grashof { class } => {
                vec![Margin::new(
                    format!("grashof_{}", class_key(class)),
                    analysis.grashof_terms.margin_to(class) * MM,
                    "mm",
                )]
            }
            Constraint::TransmissionAngle { min_deg, max_deg } => {
                let t = &analysis.transmission;
                transmission_margins(t.min.value, t.max.value, min_deg, max_deg)
            }
            Constraint::ShortestLink { link } => {
                let next = others(link).fold(f64::INFINITY, f64::min);
                vec![Margin::new(
                    format!("shortest_{}", link.name()),
                    (next - bar.length(link)) * MM,
                    "mm",
                )]
            }
            Constraint::LongestLink { link } => {
                let next = others(link).fold(f64::NEG_INFINITY, f64::max);
                vec![Margin::new(
                    format!("longest_{}", link.name()),
                    (bar.length(link) - next) * MM,
                    "mm",
                )]
            }
            Constraint::Length {
                link,
                min_mm,
                max_mm,
            } => {
                let l = bar.length(link) * MM;
                let mut v = Vec::new();
                if let Some(min) = min_mm {
                    v.push(Margin::new(
                        format!("{}_min_mm", link.name()),
                        l - min,
                        "mm",
                    ));
                }
                if let Some(max) = max_mm {
                    v.push(Margin::new(
                        format!("{}_max_mm", link.name()),
                        max - l,
                        "mm",
                    ));
                }
                v
            }
            Constraint::LengthRatio {
                numerator,
                denominator,
                min,
                max,
            } => {
                let r = bar.length(numerator) / bar.length(denominator);
                let name = format!("{}_over_{}", numerator.name(), denominator.name());
                let mut v = Vec::new();
                if let Some(min) = min {
                    v.push(Margin::new(format!("{name}_min"), r - min, "ratio"));
                }
                if let Some(max) = max {
                    v.push(Margin::new(format!("{name}_max"), max - r, "ratio"));
                }
                v
            }
            Constraint::Clash { mirror_offset_mm } => {
                // O2 sits at the origin; the plane is at x = -offset.
                let plane = -mirror_offset_mm / MM;
                let o4_x = bar.ground * bar.ground_angle.cos();
                let nearest = o4_x.min(analysis.rocker_joint_min_x.value);
                vec![Margin::new("clash", (nearest - plane) * MM, "mm")]
            }
            Constraint::FlapUp { .. }
            | Constraint::FlapDown { .. }
            | Constraint::MinFlapRange { .. } => self
                .flap_margins(analysis.flap_up.value, analysis.flap_down.value)
                .unwrap_or_default(),
            Constraint::FoldUpstroke { .. }
            | Constraint::FoldDownstroke { .. }
            | Constraint::FigureEight { .. }
            | Constraint::SideClearance { .. }
            | Constraint::LiftSupportsWeight
            | Constraint::ThrustOvercomesDrag => Vec::new(),
        }
    }
}

/// The two margins of a transmission-angle window, for extremes `lo` and `hi` (radians).
fn transmission_margins(lo: f64, hi: f64, min_deg: f64, max_deg: f64) -> Vec<Margin> {
    vec![
        Margin::new("transmission_angle_min", lo.to_degrees() - min_deg, "deg"),
        Margin::new("transmission_angle_max", max_deg - hi.to_degrees(), "deg"),
    ]
}

/// How far a closed path is from being a figure-eight whose smaller lobe covers
/// `min_fraction` of its bounding box. The area enclosed in opposite senses,
/// (sum |lobe| - |signed area|) / 2, equals the smaller lobe of a figure-eight and vanishes for a
/// path that winds one way only, so the margin rises continuously as the second lobe opens.
/// Two or more crossings count against it, one `min_fraction` per extra crossing.
pub fn figure_eight_margin(path: &PathShape, min_fraction: f64) -> f64 {
    let bbox = path.width * path.height;
    if bbox <= 0.0 {
        return -min_fraction;
    }
    let total: f64 = path.lobes.iter().map(|l| l.area.abs()).sum();
    let opposite = 0.5 * (total - path.signed_area.abs()).max(0.0);
    let extra = path.crossings.len().saturating_sub(1) as f64;
    opposite / bbox - min_fraction - extra * min_fraction
}

fn class_key(class: GrashofClass) -> String {
    serde_json::to_value(class)
        .ok()
        .and_then(|v| v.as_str().map(String::from))
        .unwrap_or_default()
}
