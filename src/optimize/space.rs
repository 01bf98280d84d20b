//! The design space: named variables with bounds in file units, mapped to the unit box the
//! optimisers work in.

use crate::problem::{MechanismSpec, Variable};

/// Design variables and their bounds.
#[derive(Debug, Clone, PartialEq)]
pub struct SearchSpace {
    pub variables: Vec<Variable>,
}

impl SearchSpace {
    pub fn new(variables: &[Variable]) -> Self {
        SearchSpace {
            variables: variables.to_vec(),
        }
    }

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

    pub fn clamp(&self, unit: &[f64]) -> Vec<f64> {
        unit.iter().map(|u| u.clamp(0.0, 1.0)).collect()
    }

    /// The mechanism with every variable set from a unit-box point.
    pub fn spec(&self, nominal: &MechanismSpec, unit: &[f64]) -> MechanismSpec {
        let mut spec = nominal.clone();
        for (v, x) in self.variables.iter().zip(self.values(unit)) {
            spec = spec
                .with_parameter(&v.name, x)
                .expect("variable names are validated");
        }
        spec
    }

    /// The nominal design's unit-box point, if it lies within the bounds.
    pub fn nominal_unit(&self, nominal: &MechanismSpec) -> Option<Vec<f64>> {
        let values: Vec<f64> = self
            .variables
            .iter()
            .map(|v| nominal.parameter(&v.name).unwrap_or(f64::NAN))
            .collect();
        let inside = self
            .variables
            .iter()
            .zip(&values)
            .all(|(v, x)| (v.min..=v.max).contains(x));
        inside.then(|| self.unit(&values))
    }
}
