//! flapsynth: synthesis and optimisation of flapping-wing robot mechanisms.
//!
//! Data flows one way: [`problem`] (a validated problem file) -> [`linkage`] (mechanism and
//! sampled cycle) -> [`analysis`] and [`constraints`] (figures and signed margins) ->
//! [`evaluate`] (one design, everything about it) -> [`optimize`] (design search) ->
//! [`report`] (Markdown, SVG, JSON). See ARCHITECTURE.md.

pub mod aero;
pub mod analysis;
pub mod cli;
pub mod constraints;
pub mod dynamics;
pub mod evaluate;
pub mod linkage;
pub mod optimize;
pub mod problem;
pub mod report;
pub mod synthesis;
