//! Seed 003 (chapter 3): the published flap figures of its two four-bar designs, and the
//! closed-form limit-position formulas they come from, checked against the general solver.

use flapsynth::analysis::{analyze_cycle, Figures, Value};
use flapsynth::linkage::fourbar::{Circuit, FourBar};
use flapsynth::problem::kinds::four_bar;

const MM: f64 = 1e-3;

fn design(l: [f64; 4], ground_deg: f64, circuit: Circuit, spar_offset_deg: f64) -> FourBar {
    let mut bar = FourBar::new(
        l[0] * MM,
        l[1] * MM,
        l[2] * MM,
        l[3] * MM,
        ground_deg.to_radians(),
        circuit,
    );
    bar.spar_offset = spar_offset_deg.to_radians();
    bar
}

/// The figures of `bar` over 360 crank angles.
fn figures(bar: &FourBar) -> Figures {
    let model = four_bar::model(bar).unwrap();
    analyze_cycle(&model, 360).unwrap().1.figures
}

/// The SI number of the first figure of `quantity`.
fn si(figures: &Figures, quantity: &str) -> f64 {
    figures
        .si(quantity)
        .unwrap_or_else(|| panic!("no figure {quantity}"))
}

/// Angle at O4 between the ground line and the rocker when O2-B measures `d` (law of cosines).
fn rocker_angle(d: f64, rocker: f64, ground: f64) -> f64 {
    ((ground * ground + rocker * rocker - d * d) / (2.0 * ground * rocker))
        .acos()
        .to_degrees()
}

#[test]
fn single_crank_base_vertical_matches_seed() {
    // Section 3.3: 13 / 64 / 31 / 58 mm, base vertical (O4 straight above O2).
    let bar = design([13.0, 64.0, 31.0, 58.0], 90.0, Circuit::Crossed, 0.0);
    let f = figures(&bar);
    let (up, down) = (
        si(&f, "flap_up").to_degrees(),
        si(&f, "flap_down").to_degrees(),
    );
    assert!((up - 26.49).abs() < 0.005, "flap up {up}");
    assert!((down - 28.65).abs() < 0.005, "flap down {down}");
    assert!((si(&f, "flap_range").to_degrees() - 55.14).abs() < 0.005);
    // Closed form of section 3.3 to 1e-9 degrees.
    assert!((up - (rocker_angle(77.0, 31.0, 58.0) - 90.0)).abs() < 1e-9);
    assert!((down - (90.0 - rocker_angle(51.0, 31.0, 58.0))).abs() < 1e-9);
    assert_eq!(
        f.get("grashof").map(|g| &g.value),
        Some(&Value::Text("crank-rocker".into()))
    );
}

#[test]
fn dual_crank_base_at_67_deg_matches_seed() {
    // Section 3.5: 15 / 29 / 30 / 42 mm, base 67 deg from horizontal, the wing spar on the far
    // side of the rocker pivot.
    let bar = design([15.0, 29.0, 30.0, 42.0], 67.0, Circuit::Open, 180.0);
    let f = figures(&bar);
    let (up, down) = (
        si(&f, "flap_up").to_degrees(),
        si(&f, "flap_down").to_degrees(),
    );
    assert!((up - 55.34).abs() < 0.005, "flap up {up}");
    assert!((down - 6.21).abs() < 0.005, "flap down {down}");
    assert!((si(&f, "flap_range").to_degrees() - 61.55).abs() < 0.005);
    assert!((up - (67.0 - rocker_angle(14.0, 30.0, 42.0))).abs() < 1e-9);
    assert!((down - (rocker_angle(44.0, 30.0, 42.0) - 67.0)).abs() < 1e-9);
}

#[test]
fn transmission_extremes_and_time_ratio_match_closed_form() {
    let (l1, l2, l3, l4) = (13.0, 64.0, 31.0, 58.0);
    let bar = design([l1, l2, l3, l4], 90.0, Circuit::Crossed, 0.0);
    let f = figures(&bar);
    // mu is extreme where the crank lies along the ground line: |A O4| = l4 -+ l1.
    let mu = |d: f64| {
        ((l2 * l2 + l3 * l3 - d * d) / (2.0 * l2 * l3))
            .acos()
            .to_degrees()
    };
    assert!((si(&f, "transmission_angle_min").to_degrees() - mu(l4 - l1)).abs() < 1e-9);
    assert!((si(&f, "transmission_angle_max").to_degrees() - mu(l4 + l1)).abs() < 1e-9);
    // Limit positions: crank along O2->B (extended) and against it (folded). The crank angle
    // between them, from the triangles O2-O4-B, gives the time ratio (180 + d) / (180 - d).
    let angle_at_o2 = |d: f64| {
        ((l4 * l4 + d * d - l3 * l3) / (2.0 * l4 * d))
            .acos()
            .to_degrees()
    };
    let delta = (angle_at_o2(l2 - l1) - angle_at_o2(l2 + l1)).abs();
    let q = (180.0 + delta) / (180.0 - delta);
    let time_ratio = si(&f, "time_ratio");
    assert!(
        (time_ratio - q).abs() < 1e-9,
        "time ratio {time_ratio} vs {q}"
    );
}
