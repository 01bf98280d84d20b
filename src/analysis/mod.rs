//! Analysis figures of a mechanism: Grashof class, limit positions and flap range, time
//! ratio, transmission angle extremes, mobility. Everything here reads a mechanism or a
//! [`crate::linkage::Cycle`]; nothing here changes one.

pub mod bat;
pub mod extrema;
pub mod figure_eight;
pub mod flapping;
pub mod fold;
pub mod grashof;
pub mod linkage;
pub mod mobility;
pub mod signals;

pub use flapping::{analyze_four_bar, FourBarAnalysis};
pub use grashof::{GrashofClass, GrashofTerms};
