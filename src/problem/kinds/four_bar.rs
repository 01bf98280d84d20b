//! The four-bar flapping linkage (`kind = "four_bar"`, seed 003): its section in mm and deg
//! and its model. Points O2 (crank pivot, at the origin), A (crank pin), B (coupler-rocker
//! joint), O4 (rocker pivot) and T (the wing-spar point on the rocker); the flap angle is the
//! direction of O4 -> T above horizontal.

use super::{definition, field, finite, positive, DesignParameters, FieldError, Kind};
use crate::linkage::fourbar::{AttachedPoint, Circuit, FourBar};
use crate::linkage::LineAngle;
use crate::model::{Constant, Flap, MirrorGap, Model, Outputs, Panel, PanelLength, Unit, Wing};
use serde::{Deserialize, Serialize};

/// A four-bar flapping linkage, file units. The four lengths may be left out (read as NaN)
/// only where a `[synthesis]` section fits them.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FourBarSpec {
    /// O2-A, mm.
    #[serde(default = "unset_length")]
    pub crank_mm: f64,
    /// A-B, mm.
    #[serde(default = "unset_length")]
    pub coupler_mm: f64,
    /// O4-B, mm.
    #[serde(default = "unset_length")]
    pub rocker_mm: f64,
    /// O2-O4, mm.
    #[serde(default = "unset_length")]
    pub ground_mm: f64,
    /// Direction of the ground line O2 -> O4 from horizontal (toward the wing tip), deg.
    #[serde(default)]
    pub ground_angle_deg: f64,
    /// Which side of A -> O4 the joint B takes.
    #[serde(default = "default_circuit")]
    pub circuit: Circuit,
    /// Direction of the wing spar relative to the rocker line O4 -> B, deg.
    #[serde(default)]
    pub spar_offset_deg: f64,
    /// Distance from O4 to the wing-spar point T (default: the rocker length), mm.
    #[serde(default)]
    pub wing_length_mm: Option<f64>,
    /// Points fixed to the coupler (their paths are traced).
    #[serde(default)]
    pub coupler_points: Vec<PointSpec>,
    /// Points fixed to the rocker.
    #[serde(default)]
    pub rocker_points: Vec<PointSpec>,
}

fn unset_length() -> f64 {
    f64::NAN
}

fn default_circuit() -> Circuit {
    Circuit::Open
}

/// A named point fixed to a link: `along_mm` on the link's line, `across_mm` to its left.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PointSpec {
    /// The point's name.
    pub name: String,
    /// Along the link's line, mm.
    pub along_mm: f64,
    /// To the line's left, mm.
    #[serde(default)]
    pub across_mm: f64,
}

impl FourBarSpec {
    /// The keys a design variable may set.
    pub const PARAMETERS: [&'static str; 7] = [
        "crank_mm",
        "coupler_mm",
        "rocker_mm",
        "ground_mm",
        "ground_angle_deg",
        "spar_offset_deg",
        "wing_length_mm",
    ];

    /// A plain four-bar in mm and deg: the spar along the rocker, as long as it.
    pub fn new(
        crank_mm: f64,
        coupler_mm: f64,
        rocker_mm: f64,
        ground_mm: f64,
        ground_angle_deg: f64,
        circuit: Circuit,
    ) -> Self {
        FourBarSpec {
            crank_mm,
            coupler_mm,
            rocker_mm,
            ground_mm,
            ground_angle_deg,
            circuit,
            spar_offset_deg: 0.0,
            wing_length_mm: None,
            coupler_points: Vec::new(),
            rocker_points: Vec::new(),
        }
    }

    /// The keys a design variable may set on the first coupler point, when there is one: its
    /// offsets along the coupler line A -> B and to its left, mm.
    pub const COUPLER_POINT_PARAMETERS: [&'static str; 2] =
        ["coupler_point_along_mm", "coupler_point_across_mm"];

    /// The four link lengths with their keys.
    pub fn lengths(&self) -> [(&'static str, f64); 4] {
        [
            ("crank_mm", self.crank_mm),
            ("coupler_mm", self.coupler_mm),
            ("rocker_mm", self.rocker_mm),
            ("ground_mm", self.ground_mm),
        ]
    }

    /// SI dimensions.
    pub fn to_four_bar(&self) -> FourBar {
        let mm = 1e-3;
        let points = |v: &[PointSpec]| {
            v.iter()
                .map(|p| AttachedPoint {
                    name: p.name.clone(),
                    along: p.along_mm * mm,
                    across: p.across_mm * mm,
                })
                .collect()
        };
        FourBar {
            crank: self.crank_mm * mm,
            coupler: self.coupler_mm * mm,
            rocker: self.rocker_mm * mm,
            ground: self.ground_mm * mm,
            ground_angle: self.ground_angle_deg.to_radians(),
            circuit: self.circuit,
            spar_offset: self.spar_offset_deg.to_radians(),
            wing_length: self.wing_length_mm.unwrap_or(self.rocker_mm) * mm,
            coupler_points: points(&self.coupler_points),
            rocker_points: points(&self.rocker_points),
        }
    }
}

impl DesignParameters for FourBarSpec {
    fn parameter_keys(&self) -> Vec<String> {
        let point = if self.coupler_points.is_empty() {
            &[][..]
        } else {
            &Self::COUPLER_POINT_PARAMETERS[..]
        };
        Self::PARAMETERS
            .iter()
            .chain(point)
            .map(|k| k.to_string())
            .collect()
    }

    fn parameter(&self, name: &str) -> Option<f64> {
        Some(match name {
            "coupler_point_along_mm" => self.coupler_points.first()?.along_mm,
            "coupler_point_across_mm" => self.coupler_points.first()?.across_mm,
            "crank_mm" => self.crank_mm,
            "coupler_mm" => self.coupler_mm,
            "rocker_mm" => self.rocker_mm,
            "ground_mm" => self.ground_mm,
            "ground_angle_deg" => self.ground_angle_deg,
            "spar_offset_deg" => self.spar_offset_deg,
            "wing_length_mm" => self.wing_length_mm.unwrap_or(self.rocker_mm),
            _ => return None,
        })
    }

    fn parameter_mut(&mut self, name: &str) -> Option<&mut f64> {
        Some(match name {
            "coupler_point_along_mm" => &mut self.coupler_points.first_mut()?.along_mm,
            "coupler_point_across_mm" => &mut self.coupler_points.first_mut()?.across_mm,
            "crank_mm" => &mut self.crank_mm,
            "coupler_mm" => &mut self.coupler_mm,
            "rocker_mm" => &mut self.rocker_mm,
            "ground_mm" => &mut self.ground_mm,
            "ground_angle_deg" => &mut self.ground_angle_deg,
            "spar_offset_deg" => &mut self.spar_offset_deg,
            "wing_length_mm" => {
                let current = self.wing_length_mm.unwrap_or(self.rocker_mm);
                self.wing_length_mm.insert(current)
            }
            _ => return None,
        })
    }
}

impl Kind for FourBarSpec {
    fn name(&self) -> &'static str {
        "four_bar"
    }

    fn validate(&self) -> Result<(), FieldError> {
        for (key, value) in self.lengths() {
            if value.is_nan() {
                return Err(field(
                    format!("mechanism.{key}"),
                    "missing or NaN: give the length in mm (or a [synthesis] section that \
                     fits it)",
                ));
            }
            positive(key, value)?;
        }
        finite("ground_angle_deg", self.ground_angle_deg)?;
        finite("spar_offset_deg", self.spar_offset_deg)?;
        if let Some(w) = self.wing_length_mm {
            positive("wing_length_mm", w)?;
        }
        let mut names: Vec<String> = ["O2", "O4", "A", "B", "T"].map(String::from).to_vec();
        for (list, points) in [
            ("coupler_points", &self.coupler_points),
            ("rocker_points", &self.rocker_points),
        ] {
            for (i, p) in points.iter().enumerate() {
                let at = |k: &str| format!("mechanism.{list}[{i}].{k}");
                if names.contains(&p.name) {
                    return Err(field(
                        at("name"),
                        format!("duplicate point name '{}'", p.name),
                    ));
                }
                names.push(p.name.clone());
                if !p.along_mm.is_finite() {
                    return Err(field(at("along_mm"), "must be finite"));
                }
                if !p.across_mm.is_finite() {
                    return Err(field(at("across_mm"), "must be finite"));
                }
            }
        }
        Ok(())
    }

    fn build(&self) -> Result<Model, FieldError> {
        model(&self.to_four_bar()).map_err(definition)
    }
}

/// The model of a four-bar in SI units: its flap angle (the spar O4 -> T), the gap between
/// its rocker and the rocker's mirror image (for a mirrored dual-crank layout), the coupler
/// points' and T's paths traced, the wing as one panel, and its link lengths as constants.
pub fn model(bar: &FourBar) -> Result<Model, crate::linkage::DefinitionError> {
    let m = bar.mechanism()?;
    let spar = LineAngle::new(m.o4, m.tip, 0.0);
    let coupler_points = bar
        .coupler_points
        .iter()
        .filter_map(|p| m.mechanism.id(&p.name));
    let outputs = Outputs {
        wings: vec![Wing {
            prefix: String::new(),
            label: "the wing spar O4 -> T".into(),
            flap: Flap::Line(spar),
            mirror_hint: Some(
                "ground_angle_deg -> 180 - ground_angle_deg, the other circuit".into(),
            ),
        }],
        gaps: vec![MirrorGap {
            key: "rocker_gap".into(),
            label: "rocker's gap to its mirror image".into(),
            points: vec![m.o4, m.b],
        }],
        traces: coupler_points.chain([m.tip]).collect(),
        panels: vec![Panel {
            name: "wing".into(),
            flap: Flap::Line(spar),
            length: PanelLength::Wing,
            hinged: false,
        }],
        ..Outputs::default()
    };
    let circuit = bar.circuit.name();
    let length =
        |key: &str, label: &str, value: f64| Constant::new(key, label, Unit::Length, value);
    Ok(Model::new(
        m.mechanism,
        outputs,
        format!("a four-bar flapping linkage ({circuit} circuit)"),
    )
    .with_fact("circuit", circuit)
    .with_note(
        "Crank angles are in degrees, counter-clockwise from the ground line O2 -> O4; the flap \
         angle is the wing spar O4 -> T above horizontal, flap down a depth below it.",
    )
    .with_constant(length("crank_length", "crank O2-A", bar.crank))
    .with_constant(length("coupler_length", "coupler A-B", bar.coupler))
    .with_constant(length("rocker_length", "rocker O4-B", bar.rocker))
    .with_constant(length("ground_length", "ground O2-O4", bar.ground))
    .with_constant(length("wing_length", "wing spar O4-T", bar.wing_length)))
}
