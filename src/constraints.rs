//! Constraints as named signed margins: each margin is >= 0 when satisfied and is measured in
//! the constraint's own unit (degrees, millimetres, newtons or a plain ratio), so that a
//! report can say how far a design is from every limit and an optimiser can tell which ones
//! are active. A constraint is data bound to figures: it names the quantities it reads
//! ([`Constraint::quantities`]), and its margins are computed from the figure table alone.

use crate::analysis::figure_eight::PathShape;
use crate::analysis::{Figures, GrashofClass, GrashofTerms, TracedPath};
use serde::{Deserialize, Serialize};

/// Which link of a four-bar a length constraint reads.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FourBarLink {
    /// O2-A.
    Crank,
    /// A-B.
    Coupler,
    /// O4-B.
    Rocker,
    /// O2-O4.
    Ground,
}

impl FourBarLink {
    /// The four links.
    pub const ALL: [FourBarLink; 4] = [
        FourBarLink::Crank,
        FourBarLink::Coupler,
        FourBarLink::Rocker,
        FourBarLink::Ground,
    ];

    /// The link's name in files.
    pub fn name(self) -> &'static str {
        match self {
            FourBarLink::Crank => "crank",
            FourBarLink::Coupler => "coupler",
            FourBarLink::Rocker => "rocker",
            FourBarLink::Ground => "ground",
        }
    }

    /// The quantity of its length.
    pub fn quantity(self) -> &'static str {
        match self {
            FourBarLink::Crank => "crank_length",
            FourBarLink::Coupler => "coupler_length",
            FourBarLink::Rocker => "rocker_length",
            FourBarLink::Ground => "ground_length",
        }
    }
}

/// One requirement on a design, as written in a problem file (`kind = "..."`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum Constraint {
    /// The lengths must form this Grashof class (margin: smallest signed Grashof term, mm).
    Grashof {
        /// The class the lengths must form.
        class: GrashofClass,
    },
    /// The transmission angle stays within the window over the whole cycle (deg).
    TransmissionAngle {
        /// Smallest allowed transmission angle (deg); default 40.
        #[serde(default = "default_mu_min")]
        min_deg: f64,
        /// Largest allowed transmission angle (deg); default 140.
        #[serde(default = "default_mu_max")]
        max_deg: f64,
    },
    /// This link is the shortest (margin: next-shortest minus this, mm).
    ShortestLink {
        /// The link that must be the shortest.
        link: FourBarLink,
    },
    /// This link is the longest (margin: this minus next-longest, mm).
    LongestLink {
        /// The link that must be the longest.
        link: FourBarLink,
    },
    /// Bounds on one link's length (mm).
    Length {
        /// The link whose length is bounded.
        link: FourBarLink,
        /// Shortest allowed length (mm); at least one of the two bounds is given.
        min_mm: Option<f64>,
        /// Longest allowed length (mm).
        max_mm: Option<f64>,
    },
    /// Bounds on the ratio of two links' lengths.
    LengthRatio {
        /// The link whose length is divided.
        numerator: FourBarLink,
        /// The link whose length divides it; not the numerator.
        denominator: FourBarLink,
        /// Smallest allowed ratio; at least one of the two bounds is given.
        min: Option<f64>,
        /// Largest allowed ratio.
        max: Option<f64>,
    },
    /// Mirrored dual-crank layout: the rocker (O4 and B) must stay on its own side of the mirror
    /// plane, which lies `mirror_offset_mm` on the -x side of the crank pivot O2 (mm).
    Clash {
        /// How far the mirror plane lies on the -x side of O2 (mm); default 0.
        #[serde(default)]
        mirror_offset_mm: f64,
    },
    /// Highest flap angle within `tolerance_deg` of the target (deg).
    FlapUp {
        /// The wanted highest flap angle, above horizontal (deg).
        target_deg: f64,
        /// How far either side of the target the angle may lie (deg); not negative.
        tolerance_deg: f64,
    },
    /// Lowest flap angle (positive below horizontal) within `tolerance_deg` of the target (deg).
    FlapDown {
        /// The wanted lowest flap angle, below horizontal (deg).
        target_deg: f64,
        /// How far either side of the target the angle may lie (deg); not negative.
        tolerance_deg: f64,
    },
    /// At least this much flap range (deg).
    MinFlapRange {
        /// The smallest allowed flap range (deg).
        min_deg: f64,
    },
    /// The peak-to-peak stroke of an integrated wing at most `max_deg` (deg): the stops of
    /// the stroke, or where the blade-element model is trusted.
    MaxStrokeAmplitude {
        /// The largest allowed peak-to-peak stroke (deg).
        max_deg: f64,
    },
    /// A passive hand wing unfolds within `max_wingbeats` of release (a design that never
    /// comes within 1 deg of its stop breaks it).
    MaxUnfoldWingbeats {
        /// The most wingbeats from release to unfolded.
        max_wingbeats: f64,
    },
    /// The cycle-mean lift at least `min_n` (N): of every wing with `[wing]` and `[flight]`,
    /// or of an integrated wing.
    MinMeanLift {
        /// The least allowed cycle-mean lift (N).
        min_n: f64,
    },
    /// Folding wing: the outer wing folds by at least this much during the upstroke (deg).
    FoldUpstroke {
        /// The smallest allowed largest fold on the upstroke (deg).
        min_deg: f64,
    },
    /// Folding wing: the outer wing stays within this much of fully extended during the
    /// downstroke (deg).
    FoldDownstroke {
        /// The largest fold allowed on the downstroke (deg).
        max_deg: f64,
    },
    /// Folding wing: the wing-tip path is a figure-eight whose smaller lobe covers at least
    /// `min_lobe_fraction` of the path's bounding box (margin in that fraction).
    FigureEight {
        /// The smallest fraction of the bounding box the smaller lobe must cover, in (0, 1);
        /// default 0.01.
        #[serde(default = "default_lobe_fraction")]
        min_lobe_fraction: f64,
    },
    /// Folding wing: the two wings' links stay at least `min_gap_mm` apart across the body
    /// centreline over the whole cycle (margin: smallest gap minus `min_gap_mm`, mm).
    SideClearance {
        /// The smallest allowed gap between the two wings across the centreline (mm); not
        /// negative.
        min_gap_mm: f64,
    },
    /// With a `[wing]` and `[flight]`: the wings' cycle-mean lift at least carries the flying
    /// weight (margin: mean lift minus weight, N).
    LiftSupportsWeight,
    /// With a `[wing]` and `[flight]`: the wings' cycle-mean thrust at least overcomes the
    /// body drag (margin: mean thrust minus body drag, N).
    ThrustOvercomesDrag,
    /// With a `[motor]`: the largest motor current over the cycle within the motor's peak
    /// current (margin: limit minus peak, A).
    MotorCurrentPeak,
    /// With a `[motor]`: the RMS motor current (what heats the winding) within the motor's
    /// continuous current (margin: limit minus RMS, A).
    MotorCurrentRms,
    /// With a `[motor]` and a `[battery]`: the largest battery current within the battery's
    /// C rating and the controller's current (margin: limit minus peak, A).
    BatteryCurrent,
    /// With a `[motor]` (and a `[battery]`, else its open-circuit voltage is unknown): the
    /// voltage the motor needs at every instant within what the battery gives under load
    /// (margin: the smallest headroom, V).
    MotorVoltage,
    /// With a `[target_path]`: the traced path within `max_mm` of the target points, RMS (a
    /// positional match; margin in mm), or within a shape error of `max` (a shape match);
    /// the targets of an ordered positional match also passed in their order (margin
    /// `path_order`: 1 minus the turns the matched crank angles make, 0 in order).
    PathError {
        /// The largest RMS distance of the target points to the path (mm); position only.
        max_mm: Option<f64>,
        /// The largest shape error; shape only.
        max: Option<f64>,
    },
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
    /// The margin's name in reports and JSON (`transmission_angle_min`, `crank_max_mm`).
    pub name: String,
    /// >= 0 when satisfied, in `unit`.
    pub margin: f64,
    /// The margin's unit (`mm`, `deg`, `N`, `ratio`, `fraction`).
    pub unit: &'static str,
    /// Whether the margin is >= 0.
    pub satisfied: bool,
}

impl Margin {
    /// A margin; a number that is not one (a figure missing) counts as minus infinity.
    pub fn new(name: impl Into<String>, margin: f64, unit: &'static str) -> Self {
        let margin = if margin.is_nan() {
            f64::NEG_INFINITY
        } else {
            margin
        };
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
            Constraint::MaxStrokeAmplitude { max_deg } => {
                format!("stroke amplitude at most {max_deg} deg")
            }
            Constraint::MaxUnfoldWingbeats { max_wingbeats } => {
                format!("hand unfolds within {max_wingbeats} wingbeats")
            }
            Constraint::MinMeanLift { min_n } => format!("mean lift at least {min_n} N"),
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
            Constraint::MotorCurrentPeak => "peak motor current within the motor's".into(),
            Constraint::MotorCurrentRms => {
                "RMS motor current within the motor's continuous current".into()
            }
            Constraint::BatteryCurrent => "peak battery current within its rating".into(),
            Constraint::MotorVoltage => "motor voltage within the battery's under load".into(),
            Constraint::PathError { max_mm, max } => match (max_mm, max) {
                (Some(mm), _) => format!("target path within {mm} mm RMS"),
                (None, Some(e)) => format!("target path's shape error at most {e}"),
                (None, None) => "target path error".into(),
            },
        }
    }

    /// The quantities of the motion analysis whose figures the constraint reads. The two load
    /// constraints read the loads' figures (`mean_lift`, `weight`, `mean_thrust`,
    /// `body_drag`) instead, which exist whenever [`Constraint::needs_loads`] is met.
    pub fn quantities(&self) -> Vec<&'static str> {
        let lengths = || FourBarLink::ALL.map(FourBarLink::quantity).to_vec();
        match self {
            Constraint::Grashof { .. }
            | Constraint::ShortestLink { .. }
            | Constraint::LongestLink { .. } => lengths(),
            Constraint::Length { link, .. } => vec![link.quantity()],
            Constraint::LengthRatio {
                numerator,
                denominator,
                ..
            } => vec![numerator.quantity(), denominator.quantity()],
            Constraint::TransmissionAngle { .. } => {
                vec!["transmission_angle_min", "transmission_angle_max"]
            }
            Constraint::Clash { .. } => vec!["rocker_gap_min"],
            Constraint::FlapUp { .. } => vec!["flap_up"],
            Constraint::FlapDown { .. } => vec!["flap_down"],
            Constraint::MinFlapRange { .. } => vec!["flap_range"],
            Constraint::MaxStrokeAmplitude { .. } => vec!["stroke_amplitude"],
            Constraint::MaxUnfoldWingbeats { .. } => vec!["unfold_wingbeats"],
            Constraint::MinMeanLift { .. } => vec!["mean_lift"],
            Constraint::FoldUpstroke { .. } => vec!["fold_upstroke"],
            Constraint::FoldDownstroke { .. } => vec!["fold_downstroke"],
            Constraint::FigureEight { .. } => vec!["figure_eight"],
            Constraint::SideClearance { .. } => vec!["side_gap_min"],
            Constraint::PathError { max_mm, .. } => {
                if max_mm.is_some() {
                    vec!["path_error_rms"]
                } else {
                    vec!["shape_error"]
                }
            }
            Constraint::LiftSupportsWeight
            | Constraint::ThrustOvercomesDrag
            | Constraint::MotorCurrentPeak
            | Constraint::MotorCurrentRms
            | Constraint::BatteryCurrent
            | Constraint::MotorVoltage => Vec::new(),
        }
    }

    /// Whether the constraint reads the loads (and so needs `[wing]` and `[flight]`).
    pub fn needs_loads(&self) -> bool {
        matches!(
            self,
            Constraint::LiftSupportsWeight
                | Constraint::ThrustOvercomesDrag
                | Constraint::MotorCurrentPeak
                | Constraint::MotorCurrentRms
                | Constraint::BatteryCurrent
                | Constraint::MotorVoltage
        )
    }

    /// What of the drive train the constraint reads, as a problem must give it (`None`:
    /// nothing).
    pub fn needs_drive_train(&self) -> Option<&'static str> {
        match self {
            Constraint::MotorCurrentPeak | Constraint::MotorCurrentRms => Some("a [motor] section"),
            Constraint::BatteryCurrent | Constraint::MotorVoltage => {
                Some("[motor] and [battery] sections")
            }
            _ => None,
        }
    }

    /// Whether it reads the shape of the first traced path.
    pub fn reads_path_shape(&self) -> bool {
        matches!(self, Constraint::FigureEight { .. })
    }

    /// The margins of this constraint for a design with `figures` and traced paths `traces`.
    /// A figure the constraint reads that is missing gives a margin of minus infinity: the
    /// design is never called feasible for want of it.
    pub fn margins(&self, figures: &Figures, traces: &[TracedPath]) -> Vec<Margin> {
        let si = |q: &str| figures.si(q).unwrap_or(f64::NAN);
        let deg = |q: &str| si(q).to_degrees();
        let length = |link: FourBarLink| si(link.quantity());
        match *self {
            Constraint::Grashof { class } => {
                let [a, h, b, g] = FourBarLink::ALL.map(length);
                vec![Margin::new(
                    format!("grashof_{}", class_key(class)),
                    GrashofTerms::new(a, h, b, g).margin_to(class) * MM,
                    "mm",
                )]
            }
            Constraint::TransmissionAngle { min_deg, max_deg } => vec![
                Margin::new(
                    "transmission_angle_min",
                    deg("transmission_angle_min") - min_deg,
                    "deg",
                ),
                Margin::new(
                    "transmission_angle_max",
                    max_deg - deg("transmission_angle_max"),
                    "deg",
                ),
            ],
            Constraint::ShortestLink { link } | Constraint::LongestLink { link } => {
                let others = FourBarLink::ALL
                    .into_iter()
                    .filter(|&l| l != link)
                    .map(length);
                let (name, value) = if matches!(self, Constraint::ShortestLink { .. }) {
                    let next = others.fold(f64::INFINITY, f64::min);
                    ("shortest", next - length(link))
                } else {
                    let next = others.fold(f64::NEG_INFINITY, f64::max);
                    ("longest", length(link) - next)
                };
                vec![Margin::new(
                    format!("{name}_{}", link.name()),
                    value * MM,
                    "mm",
                )]
            }
            Constraint::Length {
                link,
                min_mm,
                max_mm,
            } => {
                let l = length(link) * MM;
                let name = |bound: &str| format!("{}_{bound}_mm", link.name());
                min_mm
                    .map(|min| Margin::new(name("min"), l - min, "mm"))
                    .into_iter()
                    .chain(max_mm.map(|max| Margin::new(name("max"), max - l, "mm")))
                    .collect()
            }
            Constraint::LengthRatio {
                numerator,
                denominator,
                min,
                max,
            } => {
                let r = length(numerator) / length(denominator);
                let name = format!("{}_over_{}", numerator.name(), denominator.name());
                min.map(|min| Margin::new(format!("{name}_min"), r - min, "ratio"))
                    .into_iter()
                    .chain(max.map(|max| Margin::new(format!("{name}_max"), max - r, "ratio")))
                    .collect()
            }
            Constraint::Clash { mirror_offset_mm } => {
                // The crank pivot O2 sits at the origin and the plane at x = -offset; the
                // rocker comes nearest it at half its gap to its own mirror image across x = 0.
                let plane = -mirror_offset_mm / MM;
                let nearest = 0.5 * si("rocker_gap_min");
                vec![Margin::new("clash", (nearest - plane) * MM, "mm")]
            }
            Constraint::FlapUp {
                target_deg,
                tolerance_deg,
            } => vec![Margin::new(
                "flap_up",
                tolerance_deg - (deg("flap_up") - target_deg).abs(),
                "deg",
            )],
            Constraint::FlapDown {
                target_deg,
                tolerance_deg,
            } => vec![Margin::new(
                "flap_down",
                tolerance_deg - (deg("flap_down") - target_deg).abs(),
                "deg",
            )],
            Constraint::MinFlapRange { min_deg } => {
                vec![Margin::new(
                    "flap_range_min",
                    deg("flap_range") - min_deg,
                    "deg",
                )]
            }
            Constraint::MaxStrokeAmplitude { max_deg } => vec![Margin::new(
                "stroke_amplitude_max",
                max_deg - deg("stroke_amplitude"),
                "deg",
            )],
            Constraint::MaxUnfoldWingbeats { max_wingbeats } => vec![Margin::new(
                "unfold_wingbeats_max",
                max_wingbeats - si("unfold_wingbeats"),
                "wingbeats",
            )],
            Constraint::MinMeanLift { min_n } => {
                vec![Margin::new("mean_lift_min", si("mean_lift") - min_n, "N")]
            }
            Constraint::FoldUpstroke { min_deg } => {
                vec![Margin::new(
                    "fold_upstroke",
                    deg("fold_upstroke") - min_deg,
                    "deg",
                )]
            }
            Constraint::FoldDownstroke { max_deg } => vec![Margin::new(
                "fold_downstroke",
                max_deg - deg("fold_downstroke"),
                "deg",
            )],
            Constraint::FigureEight { min_lobe_fraction } => {
                let shape = traces.first().and_then(|t| t.shape.as_ref());
                vec![Margin::new(
                    "figure_eight",
                    shape.map_or(f64::NAN, |s| figure_eight_margin(s, min_lobe_fraction)),
                    "fraction",
                )]
            }
            Constraint::SideClearance { min_gap_mm } => vec![Margin::new(
                "side_clearance",
                si("side_gap_min") * MM - min_gap_mm,
                "mm",
            )],
            Constraint::LiftSupportsWeight => vec![Margin::new(
                "lift_supports_weight",
                si("mean_lift") - si("weight"),
                "N",
            )],
            Constraint::ThrustOvercomesDrag => vec![Margin::new(
                "thrust_overcomes_drag",
                si("mean_thrust") - si("body_drag"),
                "N",
            )],
            Constraint::MotorCurrentPeak => vec![Margin::new(
                "motor_current_peak",
                si("motor_peak_current_limit") - si("peak_motor_current"),
                "A",
            )],
            Constraint::MotorCurrentRms => vec![Margin::new(
                "motor_current_rms",
                si("motor_continuous_current_limit") - si("rms_motor_current"),
                "A",
            )],
            Constraint::BatteryCurrent => vec![Margin::new(
                "battery_current",
                si("battery_current_limit") - si("peak_battery_current"),
                "A",
            )],
            Constraint::MotorVoltage => {
                vec![Margin::new("motor_voltage", si("voltage_headroom"), "V")]
            }
            Constraint::PathError { max_mm, max } => {
                let mut v = Vec::new();
                if let Some(limit) = max_mm {
                    v.push(Margin::new(
                        "path_error",
                        limit - si("path_error_rms") * MM,
                        "mm",
                    ));
                } else if let Some(limit) = max {
                    v.push(Margin::new(
                        "shape_error",
                        limit - si("shape_error"),
                        "ratio",
                    ));
                }
                if let Some(turns) = figures.si("path_order_turns") {
                    v.push(Margin::new("path_order", -(turns - 1.0).abs(), "turns"));
                }
                v
            }
        }
    }

    /// Check the constraint's own numbers (a window with min above max, a negative tolerance).
    pub fn validate(&self) -> Result<(), InvalidConstraint> {
        use InvalidConstraint::*;
        let finite = |key: &'static str, value: f64| {
            if value.is_finite() {
                Ok(())
            } else {
                Err(NotFinite { key, value })
            }
        };
        let ordered = |lo: Option<f64>, hi: Option<f64>, what: &'static str| match (lo, hi) {
            (Some(value), _) | (_, Some(value)) if !value.is_finite() => {
                Err(BoundNotFinite { what, value })
            }
            (Some(min), Some(max)) if min > max => Err(BoundsReversed { what, min, max }),
            (None, None) => Err(NoBound { what }),
            _ => Ok(()),
        };
        match *self {
            Constraint::TransmissionAngle { min_deg, max_deg } => {
                finite("min_deg", min_deg)?;
                finite("max_deg", max_deg)?;
                if min_deg > max_deg {
                    return Err(WindowReversed { min_deg, max_deg });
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
                    return Err(SameLink);
                }
                ordered(min, max, "ratio")
            }
            Constraint::Clash { mirror_offset_mm } => finite("mirror_offset_mm", mirror_offset_mm),
            Constraint::FlapUp {
                target_deg,
                tolerance_deg,
            }
            | Constraint::FlapDown {
                target_deg,
                tolerance_deg,
            } => {
                finite("target_deg", target_deg)?;
                if !(tolerance_deg.is_finite() && tolerance_deg >= 0.0) {
                    return Err(Negative {
                        key: "tolerance_deg",
                        value: tolerance_deg,
                    });
                }
                Ok(())
            }
            Constraint::MinFlapRange { min_deg } | Constraint::FoldUpstroke { min_deg } => {
                finite("min_deg", min_deg)
            }
            Constraint::FoldDownstroke { max_deg } => finite("max_deg", max_deg),
            Constraint::MinMeanLift { min_n } => finite("min_n", min_n),
            Constraint::MaxUnfoldWingbeats { max_wingbeats } => {
                if max_wingbeats.is_finite() && max_wingbeats > 0.0 {
                    Ok(())
                } else {
                    Err(Negative {
                        key: "max_wingbeats",
                        value: max_wingbeats,
                    })
                }
            }
            Constraint::MaxStrokeAmplitude { max_deg } => {
                if max_deg.is_finite() && max_deg > 0.0 {
                    Ok(())
                } else {
                    Err(Negative {
                        key: "max_deg",
                        value: max_deg,
                    })
                }
            }
            Constraint::FigureEight { min_lobe_fraction } => {
                // Zero would let a path that winds one way only pass: the margin is then 0.
                if min_lobe_fraction.is_finite()
                    && min_lobe_fraction > 0.0
                    && min_lobe_fraction < 1.0
                {
                    Ok(())
                } else {
                    Err(LobeFraction(min_lobe_fraction))
                }
            }
            Constraint::SideClearance { min_gap_mm } => {
                // A negative gap would let the wings cross each other.
                if min_gap_mm.is_finite() && min_gap_mm >= 0.0 {
                    Ok(())
                } else {
                    Err(Negative {
                        key: "min_gap_mm",
                        value: min_gap_mm,
                    })
                }
            }
            Constraint::PathError { max_mm, max } => match (max_mm, max) {
                (Some(_), Some(_)) | (None, None) => Err(PathBound),
                (Some(value), None) | (None, Some(value)) => {
                    if value.is_finite() && value >= 0.0 {
                        Ok(())
                    } else {
                        Err(Negative {
                            key: if max_mm.is_some() { "max_mm" } else { "max" },
                            value,
                        })
                    }
                }
            },
            Constraint::Grashof { .. }
            | Constraint::ShortestLink { .. }
            | Constraint::LongestLink { .. }
            | Constraint::LiftSupportsWeight
            | Constraint::ThrustOvercomesDrag
            | Constraint::MotorCurrentPeak
            | Constraint::MotorCurrentRms
            | Constraint::BatteryCurrent
            | Constraint::MotorVoltage => Ok(()),
        }
    }
}

/// Why a constraint's own numbers are refused.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum InvalidConstraint {
    /// A number that must be finite is not.
    #[error("{key} must be finite")]
    NotFinite {
        /// The key.
        key: &'static str,
        /// Its value.
        value: f64,
    },
    /// A bound that must be finite is not.
    #[error("{what}: bounds must be finite, got {value}")]
    BoundNotFinite {
        /// What is bounded.
        what: &'static str,
        /// The bound.
        value: f64,
    },
    /// The lower bound is above the upper.
    #[error("{what}: min {min} is above max {max}")]
    BoundsReversed {
        /// What is bounded.
        what: &'static str,
        /// The lower bound.
        min: f64,
        /// The upper bound.
        max: f64,
    },
    /// Neither bound is given.
    #[error("{what}: give min, max or both")]
    NoBound {
        /// What is bounded.
        what: &'static str,
    },
    /// A transmission window whose minimum is above its maximum.
    #[error("min_deg {min_deg} is above max_deg {max_deg}")]
    WindowReversed {
        /// The window's minimum.
        min_deg: f64,
        /// The window's maximum.
        max_deg: f64,
    },
    /// A ratio of a link to itself.
    #[error("numerator and denominator are the same link")]
    SameLink,
    /// A number that must not be negative is.
    #[error("{key} must be a non-negative number, got {value}")]
    Negative {
        /// The key.
        key: &'static str,
        /// Its value.
        value: f64,
    },
    /// A lobe fraction outside (0, 1).
    #[error("min_lobe_fraction must be in (0, 1), got {0}")]
    LobeFraction(f64),
    /// A path-error bound other than exactly one of `max_mm` and `max`.
    #[error(
        "give max_mm (a positional match's RMS distance) or max (a shape match's error), not both"
    )]
    PathBound,
}

/// How far a closed path is from being a figure-eight whose smaller lobe covers
/// `min_fraction` of its bounding box: [`PathShape::figure_eight_margin`], the one definition
/// of a figure-eight, which the path's own verdict and the summary's use too. The area enclosed
/// in opposite senses, (sum |lobe| - |signed area|) / 2, equals the smaller lobe of a
/// figure-eight and vanishes for a path that winds one way only, so the margin rises
/// continuously as the second lobe opens; a path with other than one crossing never reaches
/// zero, and each crossing past the first costs one `min_fraction` more.
pub fn figure_eight_margin(path: &PathShape, min_fraction: f64) -> f64 {
    path.figure_eight_margin(min_fraction)
}

fn class_key(class: GrashofClass) -> String {
    serde_json::to_value(class)
        .ok()
        .and_then(|v| v.as_str().map(String::from))
        .unwrap_or_default()
}
