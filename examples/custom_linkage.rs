//! Build a linkage of your own point by point — a crank, dyads and rigid points — name what
//! to read off it, and analyse it like any built-in kind.
//!
//! The linkage here is a six-bar: seed 003's crank-rocker four-bar, whose rocker drives a
//! second rocker (the wing) through a link, amplifying the flap.
//!
//! Run with `cargo run --example custom_linkage`.

use flapsynth::linkage::signals::LineAngle;
use flapsynth::linkage::Branch;
use flapsynth::model::{Flap, Outputs, Wing};
use flapsynth::{analyze_cycle, MechanismBuilder, Model, Vec2};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mm = 1e-3;
    let mut b = MechanismBuilder::new();
    b.fixed("O2", Vec2::new(0.0, 0.0))?;
    b.fixed("O4", Vec2::new(0.0, 58.0 * mm))?;
    b.fixed("O6", Vec2::new(34.0 * mm, 83.0 * mm))?;
    b.crank("A", "O2", 13.0 * mm, 1.0, 0.0)?;
    b.dyad("B", "A", 64.0 * mm, "O4", 31.0 * mm, Branch::Left)?;
    // C on the rocker, 20 mm past O4 from B, pushes the wing's root D up and down through a
    // 25 mm link; the wing turns about O6, D 15 mm inboard of it, the tip T 100 mm outboard.
    b.rigid("C", "O4", "B", -20.0 * mm, 0.0)?;
    let d = b.dyad("D", "C", 25.0 * mm, "O6", 15.0 * mm, Branch::Left)?;
    let tip = b.rigid("T", "O6", "D", -100.0 * mm, 0.0)?;
    b.link("ground", &["O2", "O4", "O6"])
        .link("crank", &["O2", "A"])
        .link("coupler", &["A", "B"])
        .link("rocker", &["O4", "B", "C"])
        .link("drag link", &["C", "D"])
        .link("wing", &["O6", "D", "T"]);
    let mechanism = b.build()?;
    let o6 = mechanism.id("O6").ok_or("no O6")?;

    let outputs = Outputs {
        wings: vec![Wing {
            prefix: String::new(),
            label: "the wing O6 -> T".into(),
            flap: Flap::Line(LineAngle::new(o6, tip, 0.0)),
            mirror_hint: None,
        }],
        traces: vec![d, tip],
        ..Outputs::default()
    };
    let model = Model::new(mechanism, outputs, "a six-bar flapping linkage");
    let (_, analysis) = analyze_cycle(&model, 720)?;
    for figure in &analysis.figures {
        println!("{figure}");
    }
    Ok(())
}
