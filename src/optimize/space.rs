//! The design space: named variables with bounds in file units, mapped to the unit box the
//! optimisers work in.

use crate::problem::{AnalysisSettings, MechanismSpec, Variable, FREQUENCY_VARIABLE};

/// Design variables and their bounds.
#[derive(Debug, Clone, PartialEq)]
pub struct SearchSpace {
    /// The variables, in the order of the unit box's coordinates.
    pub variables: Vec<Variable>,
}

impl SearchSpace {
    /// The space of `variables`.
    pub fn new(variables: &[Variable]) -> Self {
        SearchSpace {
            variables: variables.to_vec(),
        }
    }

    /// The number of variables.
    pub fn dimension(&self) -> usize {
        self.variables.len()
    }

    /// File-unit values of a unit-box point.
    pub fn values(&self, unit: &[f64]) -> Vec<f64> {
        self.variables
            .iter()
            .zip(unit)
            .map(|(v, u)| v.min + u * (v.max - v.min))
            .collect()
    }

    /// Unit-box coordinates of file-unit values (0 for a fixed variable).
    pub fn unit(&self, values: &[f64]) -> Vec<f64> {
        self.variables
            .iter()
            .zip(values)
            .map(|(v, x)| {
                if v.max > v.min {
                    (x - v.min) / (v.max - v.min)
                } else {
                    0.0
                }
            })
            .collect()
    }

    /// A unit-box point moved into the box, coordinate by coordinate.
    pub fn clamp(&self, unit: &[f64]) -> Vec<f64> {
        unit.iter().map(|u| u.clamp(0.0, 1.0)).collect()
    }

    /// The mechanism with every mechanism variable set from a unit-box point.
    pub fn spec(&self, nominal: &MechanismSpec, unit: &[f64]) -> MechanismSpec {
        let mut spec = nominal.clone();
        for (v, x) in self.variables.iter().zip(self.values(unit)) {
            if v.name != FREQUENCY_VARIABLE {
                spec = spec
                    .with_parameter(&v.name, x)
                    .expect("variable names are validated");
            }
        }
        spec
    }

    /// The sampling settings with the frequency variable, if there is one, set from a
    /// unit-box point.
    pub fn settings(&self, nominal: &AnalysisSettings, unit: &[f64]) -> AnalysisSettings {
        let mut settings = nominal.clone();
        for (v, x) in self.variables.iter().zip(self.values(unit)) {
            if v.name == FREQUENCY_VARIABLE {
                settings.frequency_hz = x;
            }
        }
        settings
    }

    /// A variable's nominal value: the mechanism's key, or the problem's frequency.
    fn nominal_value(&self, v: &Variable, nominal: &MechanismSpec, frequency: f64) -> f64 {
        if v.name == FREQUENCY_VARIABLE {
            frequency
        } else {
            nominal.parameter(&v.name).unwrap_or(f64::NAN)
        }
    }

    /// The nominal design's unit-box point, if it lies within the bounds.
    pub fn nominal_unit(&self, nominal: &MechanismSpec, frequency: f64) -> Option<Vec<f64>> {
        let values: Vec<f64> = self
            .variables
            .iter()
            .map(|v| self.nominal_value(v, nominal, frequency))
            .collect();
        let inside = self
            .variables
            .iter()
            .zip(&values)
            .all(|(v, x)| (v.min..=v.max).contains(x));
        inside.then(|| self.unit(&values))
    }
}
