//! Analyse one four-bar flapping mechanism: once in problem-file units (mm, degrees), once in
//! SI, and print its figure table.
//!
//! Run with `cargo run --example analyze_four_bar`.

use flapsynth::linkage::fourbar::{Circuit, FourBar};
use flapsynth::problem::kinds::{four_bar, FourBarSpec};
use flapsynth::{analyze_cycle, Kind};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    // Seed 003's single-crank four-bar in file units: crank, coupler, rocker, ground (mm),
    // ground angle (deg) and circuit.
    let model = FourBarSpec::new(13.0, 64.0, 31.0, 58.0, 90.0, Circuit::Crossed).build()?;
    let (motion, analysis) = analyze_cycle(&model, 360)?;
    println!("{} ({} crank samples)", model.description, motion.steps());
    for figure in &analysis.figures {
        println!("  {figure}");
    }

    // The same linkage in SI (m, rad): the figure table is the same.
    let bar = FourBar::new(
        0.013,
        0.064,
        0.031,
        0.058,
        90f64.to_radians(),
        Circuit::Crossed,
    );
    let (_, si) = analyze_cycle(&four_bar::model(&bar)?, 360)?;
    let range = si.figures.shown("flap_range").unwrap_or(f64::NAN);
    println!("flap range from the SI model: {range:.2} deg (seed 003 gives 55.14 deg)");
    Ok(())
}
