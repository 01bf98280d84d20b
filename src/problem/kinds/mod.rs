//! The mechanism kinds. Each kind is one file: its `[mechanism]` section as written (file
//! units, validated) and the builder that turns it into a [`Model`]. [`MechanismSpec`] is the
//! one enum over them; everything past the builder sees only the model.
//!
//! Adding a kind: write its file (a section struct implementing [`Kind`]) and add one line to
//! the `kinds!` list below.

pub mod bat_wing;
pub mod fold_wing;
pub mod four_bar;
pub mod linkage;
pub mod spring_wing;
pub mod unfolding_wing;

pub use bat_wing::{BatWing, BatWingSpec};
pub use fold_wing::{FoldAnchor, FoldWing, FoldWingSpec};
pub use four_bar::{FourBarSpec, PointSpec};
pub use linkage::LinkageSpec;
pub use spring_wing::SpringWingSpec;
pub use unfolding_wing::UnfoldingWingSpec;

use super::{field, FieldError};
use crate::model::Model;
use serde::{Deserialize, Serialize};

/// The numbers of a section that a design variable may set, by key, in file units.
pub trait DesignParameters {
    /// Keys a design variable may set.
    fn parameter_keys(&self) -> Vec<String>;

    /// A key's value, file units.
    fn parameter(&self, key: &str) -> Option<f64>;

    /// A key's value to change, file units.
    fn parameter_mut(&mut self, key: &str) -> Option<&mut f64>;
}

/// What every kind's section does.
pub trait Kind: DesignParameters {
    /// The kind's name in files (`kind = "four_bar"`).
    fn name(&self) -> &'static str;

    /// Check the section's numbers (errors name the field).
    fn validate(&self) -> Result<(), FieldError>;

    /// The model of this design (errors name the field they come from).
    fn build(&self) -> Result<Model, FieldError>;
}

macro_rules! kinds {
    ($($(#[$doc:meta])* $variant:ident($spec:ty)),* $(,)?) => {
        /// A mechanism's nominal dimensions in file units (`kind = "..."`).
        #[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
        #[serde(tag = "kind", rename_all = "snake_case")]
        pub enum MechanismSpec {
            $($(#[$doc])* $variant($spec)),*
        }

        impl MechanismSpec {
            fn as_kind(&self) -> &dyn Kind {
                match self {
                    $(MechanismSpec::$variant(spec) => spec),*
                }
            }

            fn as_kind_mut(&mut self) -> &mut dyn Kind {
                match self {
                    $(MechanismSpec::$variant(spec) => spec),*
                }
            }
        }
    };
}

kinds! {
    /// The four-bar flapping linkage (seed 003).
    FourBar(FourBarSpec),
    /// The two-sided folding wing (seed 001).
    FoldWing(FoldWingSpec),
    /// The Watt six-bar bat wing (seed 000).
    BatWing(BatWingSpec),
    /// Any linkage, written point by point.
    Linkage(LinkageSpec),
    /// The resonant spring wing, its stroke integrated (seed 004).
    SpringWing(SpringWingSpec),
    /// A flapped arm with a passive hand wing on a free wrist (seed 002).
    UnfoldingWing(UnfoldingWingSpec),
}

impl MechanismSpec {
    /// The kind's name in files.
    pub fn kind(&self) -> &'static str {
        self.as_kind().name()
    }

    /// Keys a design variable may set.
    pub fn parameter_keys(&self) -> Vec<String> {
        self.as_kind().parameter_keys()
    }

    /// A key's value in file units.
    pub fn parameter(&self, key: &str) -> Option<f64> {
        self.as_kind().parameter(key)
    }

    /// A key's value to change, file units.
    pub(crate) fn parameter_mut(&mut self, key: &str) -> Option<&mut f64> {
        self.as_kind_mut().parameter_mut(key)
    }

    /// The same mechanism with one key changed.
    pub fn with_parameter(&self, key: &str, value: f64) -> Option<MechanismSpec> {
        let mut spec = self.clone();
        *spec.as_kind_mut().parameter_mut(key)? = value;
        Some(spec)
    }

    /// Check the section's numbers.
    pub fn validate(&self) -> Result<(), FieldError> {
        self.as_kind().validate()
    }

    /// The model of this design.
    pub fn build(&self) -> Result<Model, FieldError> {
        self.as_kind().build()
    }

    /// The four-bar section, when the mechanism is a four-bar (function generation fits one).
    pub fn four_bar(&self) -> Option<&FourBarSpec> {
        match self {
            MechanismSpec::FourBar(spec) => Some(spec),
            _ => None,
        }
    }
}

/// The design parameters of a section whose parameters are plain `f64` fields, declared once
/// with the check each must pass (`positive` for a length, `finite` for any other number):
/// its [`DesignParameters`], `PARAMETERS` and `check_parameters`.
macro_rules! design_parameters {
    ($spec:ty { $($name:ident: $check:ident),* $(,)? } $(nested $nested:ident)?) => {
        impl super::DesignParameters for $spec {
            fn parameter_keys(&self) -> Vec<String> {
                #[allow(unused_mut)]
                let mut keys: Vec<String> = Self::PARAMETERS.iter().map(|k| k.to_string()).collect();
                $(if let Some(inner) = &self.$nested {
                    keys.extend(
                        inner
                            .parameter_keys()
                            .into_iter()
                            .map(|k| format!(concat!(stringify!($nested), ".{}"), k)),
                    );
                })?
                keys
            }

            fn parameter(&self, name: &str) -> Option<f64> {
                match name {
                    $(stringify!($name) => Some(self.$name),)*
                    _ => {
                        $(if let Some(rest) = name.strip_prefix(concat!(stringify!($nested), ".")) {
                            return self.$nested.as_ref()?.parameter(rest);
                        })?
                        None
                    }
                }
            }

            fn parameter_mut(&mut self, name: &str) -> Option<&mut f64> {
                match name {
                    $(stringify!($name) => Some(&mut self.$name),)*
                    _ => {
                        $(if let Some(rest) = name.strip_prefix(concat!(stringify!($nested), ".")) {
                            return self.$nested.as_mut()?.parameter_mut(rest);
                        })?
                        None
                    }
                }
            }
        }

        impl $spec {
            /// The keys of the section itself a design variable may set.
            pub const PARAMETERS: &'static [&'static str] = &[$(stringify!($name)),*];

            /// Each parameter passes its declared check.
            fn check_parameters(&self) -> Result<(), FieldError> {
                $(super::$check(stringify!($name), self.$name)?;)*
                Ok(())
            }
        }
    };
}
pub(crate) use design_parameters;

/// `value` of the mechanism key `name` is a positive length in mm.
fn positive(name: &str, value: f64) -> Result<f64, FieldError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(field(
            format!("mechanism.{name}"),
            format!("must be a positive length in mm, got {value}"),
        ))
    }
}

/// `value` of the mechanism key `name` is finite.
fn finite(name: &str, value: f64) -> Result<f64, FieldError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(field(
            format!("mechanism.{name}"),
            format!("must be a finite number, got {value}"),
        ))
    }
}

/// `value` of `key` lies within `[low, high]` (or `(low, high]` when `open_low`).
pub(super) fn within(
    key: &str,
    value: f64,
    low: f64,
    high: f64,
    open_low: bool,
    what: &str,
) -> Result<(), FieldError> {
    let above = if open_low { value > low } else { value >= low };
    if above && value <= high {
        Ok(())
    } else {
        let bracket = if open_low { "(" } else { "[" };
        Err(field(
            format!("mechanism.{key}"),
            format!("must be {what} in {bracket}{low}, {high}], got {value}"),
        ))
    }
}

/// A definition error of a built-in kind's mechanism, as an error of its section.
fn definition(e: crate::linkage::DefinitionError) -> FieldError {
    field("mechanism", e.to_string())
}

/// The name of a dyad's branch.
fn branch_name(b: crate::linkage::Branch) -> &'static str {
    match b {
        crate::linkage::Branch::Left => "left",
        crate::linkage::Branch::Right => "right",
    }
}
