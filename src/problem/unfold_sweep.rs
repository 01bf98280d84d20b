//! `[[unfold_sweep]]`: one key of a passive hand wing's section varied over listed values,
//! the rest held at the file's, each sweep a table and a plot of the unfolding beside what
//! the paper says of that key (seed 002's frequency, fold-ratio, amplitude, release-phase,
//! aerodynamics and gravity studies).

use super::kinds::unfolding_wing::FlapSource;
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
/// lists, and every value a valid design whose flap can be read (a linkage's assembles over
/// its turn); the sweeps' work in sample-evaluations, each design at its own cost, sampled
/// at `steps`.
pub(super) fn validate(
    sweeps: &[UnfoldSweepSpec],
    mechanism: &MechanismSpec,
    steps: usize,
) -> Result<f64, FieldError> {
    if sweeps.is_empty() {
        return Ok(0.0);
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
    let flap_from_linkage = match mechanism {
        MechanismSpec::UnfoldingWing(spec) => spec.flap == FlapSource::Linkage,
        _ => false,
    };
    let mut work = 0.0;
    for (i, sweep) in sweeps.iter().enumerate() {
        if flap_from_linkage
            && ["flap_amplitude_deg", "flap_offset_deg"].contains(&sweep.key.as_str())
        {
            return Err(field(
                format!("unfold_sweep[{i}].key"),
                format!(
                    "'{}' sets the sinusoid, which a flap from the linkage does not use: sweep \
                     a key of the linkage (linkage.<key>) instead",
                    sweep.key
                ),
            ));
        }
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
            let invalid = |e: String| {
                field(
                    &at,
                    format!(
                        "{} = {value} does not make a valid mechanism: {e}",
                        sweep.key
                    ),
                )
            };
            design.validate().map_err(|e| invalid(e.message))?;
            let model = design.build().map_err(|e| invalid(e.message))?;
            if let Some(hand) = &model.outputs.passive_hand {
                crate::analysis::unfolding::driven_wing(&model, hand)
                    .map_err(|e| invalid(e.to_string()))?;
                work += super::limits::evaluation_cost(steps, model.mechanism.point_count(), None)
                    + hand.wing.work();
            }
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
    Ok(work)
}

/// Designs the sweeps evaluate.
pub fn points(sweeps: &[UnfoldSweepSpec]) -> usize {
    sweeps.iter().map(|s| s.values.len()).sum()
}
