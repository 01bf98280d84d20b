//! `[[unfold_sweep]]`: one key of a passive hand wing's section varied over listed values,
//! the rest held at the file's, each sweep a table and a plot of the unfolding beside what
//! the paper says of that key (seed 002's frequency, fold-ratio, amplitude, release-phase,
//! aerodynamics and gravity studies).

use super::{field, FieldError, MechanismSpec};
use serde::{Deserialize, Serialize};

/// Most sweeps a file may ask for.
pub const MAX_UNFOLD_SWEEPS: usize = 16;

/// Most values one sweep may list.
pub const MAX_UNFOLD_SWEEP_VALUES: usize = 64;

/// One sweep, file units.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct UnfoldSweepSpec {
    /// A numeric key of the `[mechanism]` section (`flap_frequency_hz`, `fold_ratio`, ...).
    pub key: String,
    /// Its values, in the key's unit.
    pub values: Vec<f64>,
    /// What the sweep studies, for the report's heading (default: the key).
    #[serde(default)]
    pub label: Option<String>,
    /// What the paper says of this key, set beside the sweep (at most 600 bytes).
    #[serde(default)]
    pub paper: Option<String>,
}

impl UnfoldSweepSpec {
    /// The heading of the sweep.
    pub fn title(&self) -> &str {
        self.label.as_deref().unwrap_or(&self.key)
    }
}

/// Check every sweep against the mechanism: a passive hand to sweep, known keys, bounded
/// lists, and every value a valid mechanism.
pub(super) fn validate(
    sweeps: &[UnfoldSweepSpec],
    mechanism: &MechanismSpec,
) -> Result<(), FieldError> {
    if sweeps.is_empty() {
        return Ok(());
    }
    if !matches!(mechanism, MechanismSpec::UnfoldingWing(_)) {
        return Err(field(
            "unfold_sweep",
            format!(
                "sweeps the unfolding of a passive hand wing: the mechanism must be \
                 \"unfolding_wing\", not \"{}\"",
                mechanism.kind()
            ),
        ));
    }
    if sweeps.len() > MAX_UNFOLD_SWEEPS {
        return Err(field(
            format!("unfold_sweep[{MAX_UNFOLD_SWEEPS}]"),
            format!(
                "a file may have at most {MAX_UNFOLD_SWEEPS} unfold sweeps, got {}",
                sweeps.len()
            ),
        ));
    }
    let keys = mechanism.parameter_keys();
    for (i, sweep) in sweeps.iter().enumerate() {
        if !keys.contains(&sweep.key) {
            return Err(field(
                format!("unfold_sweep[{i}].key"),
                format!(
                    "'{}' is not a numeric key of this mechanism: use one of {}",
                    sweep.key,
                    keys.join(", ")
                ),
            ));
        }
        if !(1..=MAX_UNFOLD_SWEEP_VALUES).contains(&sweep.values.len()) {
            return Err(field(
                format!("unfold_sweep[{i}].values"),
                format!(
                    "must list 1 to {MAX_UNFOLD_SWEEP_VALUES} values, got {}",
                    sweep.values.len()
                ),
            ));
        }
        for (j, &value) in sweep.values.iter().enumerate() {
            let at = format!("unfold_sweep[{i}].values[{j}]");
            if !value.is_finite() {
                return Err(field(at, format!("must be a finite number, got {value}")));
            }
            let design = mechanism
                .with_parameter(&sweep.key, value)
                .ok_or_else(|| field(format!("unfold_sweep[{i}].key"), "not a numeric key"))?;
            design.validate().map_err(|e| {
                field(
                    &at,
                    format!(
                        "{} = {value} does not make a valid mechanism: {}",
                        sweep.key, e.message
                    ),
                )
            })?;
        }
        for (key, text, most) in [("label", &sweep.label, 100), ("paper", &sweep.paper, 600)] {
            if text.as_ref().is_some_and(|t| t.len() > most) {
                return Err(field(
                    format!("unfold_sweep[{i}].{key}"),
                    format!("must be at most {most} bytes"),
                ));
            }
        }
    }
    Ok(())
}

/// Designs the sweeps evaluate.
pub fn points(sweeps: &[UnfoldSweepSpec]) -> usize {
    sweeps.iter().map(|s| s.values.len()).sum()
}
