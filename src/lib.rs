//! flapsynth: synthesis and optimisation of flapping-wing robot mechanisms.
//!
//! Data flows one way: [`problem`] (a validated problem file, whose mechanism section is built
//! into a [`model::Model`] by its kind) -> [`motion`] (one sampled cycle) -> [`analysis`] (the
//! figure table) -> [`constraints`] (signed margins bound to figures) -> [`evaluate`](mod@evaluate) (one
//! design, everything about it) -> [`optimize`] (design search) -> [`report`] (Markdown,
//! SVG, JSON); [`shard`] splits a run's parallel work over processes and merges it back;
//! [`export`] writes one design's workshop files (DXF, CSV, SVG). See
//! ARCHITECTURE.md.

#![warn(missing_docs)]

pub mod aero;
pub mod analysis;
pub mod constraints;
pub mod convex;
pub mod dynamics;
pub mod evaluate;
pub mod export;
pub mod linkage;
pub mod model;
pub mod motion;
pub mod optimize;
pub mod problem;
pub mod report;
pub mod shard;
pub mod synthesis;

pub use analysis::{analyze, analyze_cycle, Analysis, Figure, Figures, Shapes};
pub use evaluate::{evaluate, evaluate_in, Evaluation};
pub use linkage::{Mechanism, MechanismBuilder, Vec2};
pub use model::Model;
pub use motion::Motion;
pub use optimize::Study;
pub use problem::{Kind, MechanismSpec, Problem};
