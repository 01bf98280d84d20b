//! The `[tolerance]` section: how far each built dimension may miss its drawing, and how the
//! builds are drawn.
//!
//! A tolerance `t` is in the key's own unit (mm for `_mm` keys, deg for `_deg` keys). Its
//! meaning depends on the distribution:
//!
//! - `normal` (the default): each built dimension is the drawn one plus a normal deviation of
//!   standard deviation `t / 3`, so `t` is three standard deviations (99.73 % of builds within
//!   +-t);
//! - `uniform`: the deviation is uniform on `-t..=t` (standard deviation `t / sqrt(3)`).
//!
//! Every dimension is drawn independently of the others. `[tolerance.keys]` gives one key a
//! tolerance (any key a design variable may set); `lengths_mm` gives one to every `_mm` key the
//! keys table does not name, and `angles_deg` to every `_deg` key.

use super::kinds::MechanismSpec;
use super::{field, limits, FieldError};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// Builds drawn when the section does not say.
pub const DEFAULT_SAMPLES: usize = 1000;

/// The most builds one tolerance analysis may draw.
pub const MAX_SAMPLES: usize = limits::MAX_TOLERANCE_SAMPLES;

/// A tolerance of a length or any other key that is not an angle may be at most this fraction
/// of the dimension's size...
pub const MAX_RELATIVE_TOLERANCE: f64 = 0.1;

/// ... or, for a length, at most this many mm whatever its size (a coordinate of 0 mm still
/// places a hole).
pub const MAX_LENGTH_TOLERANCE_MM: f64 = 1.0;

/// A tolerance of an angle (a `_deg` key) may be at most this many degrees.
pub const MAX_ANGLE_TOLERANCE_DEG: f64 = 5.0;

/// The largest number of standard deviations a robust search may hold its margins at.
pub const MAX_ROBUST_K: f64 = 10.0;

/// How a built dimension's deviation from its drawing is distributed.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Distribution {
    /// Normal with standard deviation `t / 3` (the tolerance is three standard deviations).
    #[default]
    Normal,
    /// Uniform on `-t..=t` (standard deviation `t / sqrt(3)`).
    Uniform,
}

/// The number of standard deviations a `normal` tolerance spans.
pub const NORMAL_SIGMAS: f64 = 3.0;

impl Distribution {
    /// The standard deviation of a deviation of tolerance `t`.
    pub fn sigma(self, t: f64) -> f64 {
        match self {
            Distribution::Normal => t / NORMAL_SIGMAS,
            Distribution::Uniform => t / 3f64.sqrt(),
        }
    }

    /// The name in files.
    pub fn name(self) -> &'static str {
        match self {
            Distribution::Normal => "normal",
            Distribution::Uniform => "uniform",
        }
    }

    /// What a tolerance means under this distribution, in words.
    pub fn meaning(self) -> &'static str {
        match self {
            Distribution::Normal => {
                "normal deviations, the tolerance t being 3 standard deviations (sigma = t/3)"
            }
            Distribution::Uniform => "deviations uniform on -t..+t (sigma = t/sqrt(3))",
        }
    }
}

/// The section as written.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ToleranceFile {
    /// Tolerance of single keys, in each key's unit.
    #[serde(default)]
    pub keys: BTreeMap<String, f64>,
    /// Tolerance of every `_mm` key not in `keys`, mm.
    pub lengths_mm: Option<f64>,
    /// Tolerance of every `_deg` key not in `keys`, deg.
    pub angles_deg: Option<f64>,
    /// How deviations are distributed; default normal.
    #[serde(default)]
    pub distribution: Distribution,
    /// Builds drawn; default [`DEFAULT_SAMPLES`].
    #[serde(default = "default_samples")]
    pub samples: usize,
    /// Seed of the draws; default 0.
    #[serde(default)]
    pub seed: u64,
    /// With `[optimize]`: hold every constraint margin at this many (linearised) standard
    /// deviations during the search.
    pub robust_k: Option<f64>,
}

fn default_samples() -> usize {
    DEFAULT_SAMPLES
}

/// One toleranced dimension.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Dimension {
    /// The mechanism key.
    pub key: String,
    /// Its tolerance, in the key's unit.
    pub tolerance: f64,
}

/// The validated section.
#[derive(Debug, Clone, PartialEq)]
pub struct ToleranceSpec {
    /// The toleranced dimensions, in the kind's key order.
    pub dimensions: Vec<Dimension>,
    /// How deviations are distributed.
    pub distribution: Distribution,
    /// Builds drawn.
    pub samples: usize,
    /// Seed of the draws.
    pub seed: u64,
    /// The number of standard deviations a search holds every margin at, if any.
    pub robust_k: Option<f64>,
}

impl ToleranceSpec {
    /// Each dimension's standard deviation, in its key's unit.
    pub fn sigmas(&self) -> Vec<f64> {
        self.dimensions
            .iter()
            .map(|d| self.distribution.sigma(d.tolerance))
            .collect()
    }
}

/// The unit of a mechanism key, from its name.
pub fn key_unit(key: &str) -> &'static str {
    if key.ends_with("_mm") {
        "mm"
    } else if key.ends_with("_deg") {
        "deg"
    } else {
        ""
    }
}

/// Validate the section against the nominal mechanism; `searched` tells whether the problem
/// has an `[optimize]` section (which `robust_k` needs), and `variables` are its design
/// variables: a searched key's tolerance must be small beside the smallest size its bounds
/// allow, since the design analysed may be any of them.
pub fn tolerance_spec(
    file: &ToleranceFile,
    mechanism: &MechanismSpec,
    searched: bool,
    variables: &[super::search::Variable],
) -> Result<ToleranceSpec, FieldError> {
    let keys = mechanism.parameter_keys();
    for key in file.keys.keys() {
        if !keys.contains(key) {
            return Err(field(
                format!("tolerance.keys.{key}"),
                format!(
                    "is not a dimension of a {} mechanism; its dimensions are {}",
                    mechanism.kind(),
                    keys.join(", ")
                ),
            ));
        }
    }
    for (at, value) in [
        ("tolerance.lengths_mm", file.lengths_mm),
        ("tolerance.angles_deg", file.angles_deg),
    ] {
        if let Some(t) = value {
            positive_tolerance(at, t)?;
        }
    }
    let mut dimensions = Vec::new();
    for key in &keys {
        let (at, t) = match file.keys.get(key) {
            Some(&t) => (format!("tolerance.keys.{key}"), t),
            None => match (key_unit(key), file.lengths_mm, file.angles_deg) {
                ("mm", Some(t), _) => ("tolerance.lengths_mm".to_string(), t),
                ("deg", _, Some(t)) => ("tolerance.angles_deg".to_string(), t),
                _ => continue,
            },
        };
        positive_tolerance(&at, t)?;
        let nominal = mechanism.parameter(key).unwrap_or(0.0);
        let bounds = variables
            .iter()
            .find(|v| &v.name == key)
            .map(|v| (v.min, v.max));
        let value = match bounds {
            Some((min, max)) if min <= 0.0 && max >= 0.0 => 0.0,
            Some((min, max)) => min.abs().min(max.abs()),
            None => nominal,
        };
        let most = match key_unit(key) {
            "deg" => MAX_ANGLE_TOLERANCE_DEG,
            "mm" => (MAX_RELATIVE_TOLERANCE * value.abs()).max(MAX_LENGTH_TOLERANCE_MM),
            _ => MAX_RELATIVE_TOLERANCE * value.abs(),
        };
        if t > most {
            let unit = key_unit(key);
            // Printed to a millionth: 10 % of 13 is 1.3, not 1.3000000000000003.
            let most = (most * 1e6).round() / 1e6;
            return Err(field(
                at,
                format!(
                    "a tolerance of {t} {unit} on {key} ({value} {unit}{}) is not small \
                     beside it: at most {most} {unit} ({} % of the dimension{})",
                    if bounds.is_some() {
                        " at the smallest its search allows"
                    } else {
                        ""
                    },
                    MAX_RELATIVE_TOLERANCE * 100.0,
                    match unit {
                        "deg" =>
                            format!(", and at most {MAX_ANGLE_TOLERANCE_DEG} deg for an angle"),
                        "mm" => format!(", or {MAX_LENGTH_TOLERANCE_MM} mm"),
                        _ => String::new(),
                    }
                ),
            ));
        }
        dimensions.push(Dimension {
            key: key.clone(),
            tolerance: t,
        });
    }
    if dimensions.is_empty() {
        return Err(field(
            "tolerance",
            "gives no dimension a tolerance: name keys in [tolerance.keys], or give lengths_mm \
             or angles_deg",
        ));
    }
    let samples = limits::count("tolerance.samples", file.samples, 1, MAX_SAMPLES)?;
    if let Some(k) = file.robust_k {
        if !(k.is_finite() && k > 0.0 && k <= MAX_ROBUST_K) {
            return Err(field(
                "tolerance.robust_k",
                format!("must be a number of standard deviations above 0 and at most {MAX_ROBUST_K}, got {k}"),
            ));
        }
        if !searched {
            return Err(field(
                "tolerance.robust_k",
                "holds a search's margins, and the problem has no [optimize] section: add one \
                 or leave this out",
            ));
        }
    }
    Ok(ToleranceSpec {
        dimensions,
        distribution: file.distribution,
        samples,
        seed: file.seed,
        robust_k: file.robust_k,
    })
}

/// A tolerance is a finite number above zero.
fn positive_tolerance(at: &str, t: f64) -> Result<(), FieldError> {
    if t.is_finite() && t > 0.0 {
        Ok(())
    } else {
        Err(field(
            at,
            format!("a tolerance must be a finite number above 0, got {t}"),
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn four_bar() -> MechanismSpec {
        MechanismSpec::FourBar(crate::problem::kinds::FourBarSpec::new(
            13.0,
            64.0,
            31.0,
            58.0,
            90.0,
            crate::linkage::fourbar::Circuit::Crossed,
        ))
    }

    fn file(text: &str) -> ToleranceFile {
        toml::from_str(text).unwrap()
    }

    /// The 13 mm crank takes 1.3 mm (10 %); searched down to 5 mm it takes only 1 mm (the
    /// larger of 10 % of 5 mm and 1 mm).
    #[test]
    fn a_searched_key_is_held_at_the_smallest_size_its_bounds_allow() {
        let section = file("[keys]\ncrank_mm = 1.2\n");
        assert!(tolerance_spec(&section, &four_bar(), false, &[]).is_ok());
        let crank = crate::problem::search::Variable {
            name: "crank_mm".into(),
            min: 5.0,
            max: 20.0,
        };
        let e = tolerance_spec(&section, &four_bar(), true, &[crank]).unwrap_err();
        assert!(
            e.message
                .contains("(5 mm at the smallest its search allows)")
                && e.message.contains("at most 1 mm"),
            "{}",
            e.message
        );
    }

    #[test]
    fn lengths_and_angles_cover_their_keys_and_keys_override() {
        let spec = tolerance_spec(
            &file("lengths_mm = 0.1\nangles_deg = 0.5\n[keys]\ncoupler_mm = 0.05\n"),
            &four_bar(),
            false,
            &[],
        )
        .unwrap();
        let got: Vec<(&str, f64)> = spec
            .dimensions
            .iter()
            .map(|d| (d.key.as_str(), d.tolerance))
            .collect();
        assert_eq!(
            got,
            [
                ("crank_mm", 0.1),
                ("coupler_mm", 0.05),
                ("rocker_mm", 0.1),
                ("ground_mm", 0.1),
                ("ground_angle_deg", 0.5),
                ("spar_offset_deg", 0.5),
                ("wing_length_mm", 0.1),
            ]
        );
        assert_eq!(spec.samples, DEFAULT_SAMPLES);
        // sigma: t/3 for normal, t/sqrt(3) for uniform.
        assert!((Distribution::Normal.sigma(0.3) - 0.1).abs() < 1e-15);
        assert!((Distribution::Uniform.sigma(3f64.sqrt()) - 1.0).abs() < 1e-15);
    }

    #[test]
    fn bad_sections_name_their_field() {
        let cases = [
            ("lengths_mm = 0", "tolerance.lengths_mm"),
            ("lengths_mm = -0.1", "tolerance.lengths_mm"),
            ("[keys]\nbogus_mm = 0.1", "tolerance.keys.bogus_mm"),
            ("[keys]\ncrank_mm = 2", "tolerance.keys.crank_mm"),
            ("angles_deg = 6", "tolerance.angles_deg"),
            ("lengths_mm = 0.1\nsamples = 0", "tolerance.samples"),
            ("lengths_mm = 0.1\nsamples = 1000001", "tolerance.samples"),
            ("lengths_mm = 0.1\nrobust_k = 3", "tolerance.robust_k"),
            ("seed = 1", "tolerance"),
        ];
        for (text, at) in cases {
            let e = tolerance_spec(&file(text), &four_bar(), false, &[]).unwrap_err();
            assert_eq!(e.field, at, "{text}: {e}");
        }
        let e = tolerance_spec(
            &file("lengths_mm = 0.1\nrobust_k = 0"),
            &four_bar(),
            true,
            &[],
        )
        .unwrap_err();
        assert_eq!(e.field, "tolerance.robust_k");
    }
}
