//! Linkages written point by point, lock and toggle positions: the general problem section
//! against the seed's published four-bar figures, lock positions against the closed-form crank
//! angle where the coupler and rocker become collinear, toggles of a change-point linkage.

use flapsynth::analysis::{analyze_cycle, AnalysisError, TOGGLE_TOLERANCE};
use flapsynth::linkage::signals::dyads;
use flapsynth::linkage::{Branch, Mechanism, MechanismBuilder, Vec2};
use flapsynth::model::{Flap, Model, Outputs};
use flapsynth::problem::{Kind, MechanismSpec, Problem};

/// A four-bar crank O2-A, coupler A-B, rocker O4-B, ground O2-O4 along +x (metres).
fn four_bar(crank: f64, coupler: f64, rocker: f64, ground: f64, branch: Branch) -> Mechanism {
    let mut b = MechanismBuilder::new();
    b.fixed("O2", Vec2::new(0.0, 0.0)).unwrap();
    b.fixed("O4", Vec2::new(ground, 0.0)).unwrap();
    b.crank("A", "O2", crank, 1.0, 0.0).unwrap();
    b.dyad("B", "A", coupler, "O4", rocker, branch).unwrap();
    b.link("ground", &["O2", "O4"])
        .link("crank", &["O2", "A"])
        .link("coupler", &["A", "B"])
        .link("rocker", &["O4", "B"]);
    b.build().unwrap()
}

/// `mechanism` with nothing to read off it but its loops.
fn bare(mechanism: Mechanism) -> Model {
    Model::new(mechanism, Outputs::default(), "a linkage")
}

/// A crank of 40 with coupler and rocker of 20 over a ground of 50 cannot turn: it locks where
/// |A - O4| = coupler + rocker, i.e. a^2 + d^2 - 2 a d cos(theta) = (b + c)^2, which gives
/// cos(theta) = 0.625. The sweep brackets the lock to 1e-12 rad; the message names it.
#[test]
fn lock_position_is_the_closed_form_crank_angle() {
    let (a, b, c, d) = (0.040, 0.020, 0.020, 0.050);
    let mechanism = four_bar(a, b, c, d, Branch::Left);
    let lock = mechanism
        .sweep_positions(360, |_, _, _| {})
        .expect_err("the crank cannot turn fully");
    let expected = ((a * a + d * d - (b + c) * (b + c)) / (2.0 * a * d)).acos();
    assert!((expected.to_degrees() - 51.317_812_546).abs() < 1e-8);
    let (onset, error) = lock.onset.expect("the sample at 0 deg assembles");
    assert!(
        (onset - expected).abs() < 1e-10,
        "onset {onset} vs closed form {expected}"
    );
    assert_eq!(mechanism.name(error.point), "B");
    assert!((lock.sample_angle.to_degrees() - 52.0).abs() < 1e-9);
    let message = mechanism.lock_error(&lock).to_string();
    assert!(
        message.starts_with("point B locks at crank angle 51.3178 deg"),
        "{message}"
    );
}

/// A Grashof change-point four-bar (crank + ground = coupler + rocker) passes through a toggle
/// at crank angle 180 deg, where A is farthest from O4 and the coupler and rocker lie along the
/// ground line: the transmission angle there is 180 deg. A design a millimetre away keeps a
/// clearance from the toggle of 180 deg less its closed-form transmission angle there.
#[test]
fn toggle_of_a_change_point_linkage_is_found_at_its_crank_angle() {
    let (a, d) = (0.010, 0.040);
    let toggled = four_bar(a, 0.030, 0.020, d, Branch::Left);
    let error = analyze_cycle(&bare(toggled), 360).expect_err("a toggle");
    assert!(
        matches!(&error, AnalysisError::ChangePoint { pin, dyad, .. } if pin == "A" && dyad == "B"),
        "{error:?}"
    );
    let message = error.to_string();
    assert!(
        message.starts_with("the crank A passes a toggle at crank angle 180.00 deg"),
        "{message}"
    );
    // Its mirror image about the crank pivot toggles half a turn earlier.
    let mut b = MechanismBuilder::new();
    b.fixed("O2", Vec2::new(0.0, 0.0)).unwrap();
    b.fixed("O4", Vec2::new(-d, 0.0)).unwrap();
    b.crank("A", "O2", a, 1.0, 0.0).unwrap();
    b.dyad("B", "A", 0.030, "O4", 0.020, Branch::Left).unwrap();
    b.link("ground", &["O2", "O4"])
        .link("crank", &["O2", "A"])
        .link("coupler", &["A", "B"])
        .link("rocker", &["O4", "B"]);
    let message = analyze_cycle(&bare(b.build().unwrap()), 360)
        .expect_err("a toggle")
        .to_string();
    assert!(
        message.contains("toggle at crank angle 0.00 deg"),
        "{message}"
    );

    let (b, c) = (0.031, 0.020);
    let clear = four_bar(a, b, c, d, Branch::Left);
    let (_, analysis) = analyze_cycle(&bare(clear.clone()), 360).unwrap();
    assert_eq!(analysis.figures.loops(), ["B"]);
    let toggle = analysis.figures.of_loop("B", "toggle_clearance").unwrap();
    // No toggle: the loop stays clear of one by more than the tolerance.
    let (clearance, at) = (toggle.si().unwrap(), toggle.at.unwrap());
    assert!(clearance > TOGGLE_TOLERANCE);
    // At crank angle 180 deg, |A - O4| = d + a: the angle at B opposite that side (156.7 deg;
    // the other extreme, 68.2 deg at crank angle 0, is farther from a toggle).
    let side = d + a;
    let mu = ((b * b + c * c - side * side) / (2.0 * b * c)).acos();
    assert!(
        (clearance - (std::f64::consts::PI - mu)).abs() < 1e-12,
        "clearance {clearance} vs {mu}"
    );
    assert!((at - std::f64::consts::PI).abs() < 1e-9, "at {at}");
    assert!(clearance > TOGGLE_TOLERANCE);
    assert_eq!(dyads(&clear).len(), 1);
}

const SEED003_BY_POINTS: &str = include_str!("../problems/seed003_linkage.toml");

/// The seed-003 single-crank design written point by point reproduces the seed's published
/// figures (section 3.3: up 26.49, down 28.65, range 55.14 deg; to 0.01 deg) through the
/// general analysis, and the four-bar's closed forms to 1e-9 deg.
#[test]
fn four_bar_written_point_by_point_gives_the_seed_figures() {
    let problem = Problem::parse(SEED003_BY_POINTS, "seed003_linkage.toml").unwrap();
    let MechanismSpec::Linkage(spec) = &problem.mechanism else {
        panic!("a linkage section")
    };
    // The file's wing line O4 -> T and traced point T.
    let model = spec.build().unwrap();
    let id = |n: &str| model.mechanism.id(n).unwrap();
    let Flap::Line(line) = model.outputs.wings[0].flap else {
        panic!("a wing line")
    };
    assert_eq!((line.from, line.to), (id("O4"), id("T")));
    assert_eq!(model.outputs.traces, [id("T")]);
    let (_, analysis) = analyze_cycle(&model, 360).unwrap();
    let figure = |q: &str| analysis.figures.si(q).unwrap().to_degrees();
    let (up, down) = (figure("flap_up"), figure("flap_down"));
    assert!((up - 26.49).abs() < 0.01, "up {up}");
    assert!((down - 28.65).abs() < 0.01, "down {down}");
    assert!((up + down - 55.14).abs() < 0.01);
    // Closed form: the rocker's limits are where crank and coupler are collinear, |A - O4| =
    // coupler +- crank; the rocker angle there follows from the triangle O2 O4 B.
    let (a, b, c, d) = (13.0, 64.0, 31.0, 58.0f64);
    let rocker_angle = |side: f64| {
        // Angle at O4 between O4 -> O2 (straight down) and O4 -> B.
        let at_o4 = ((c * c + d * d - side * side) / (2.0 * c * d)).acos();
        // B lies to the right of O2 -> O4 (+x): direction measured from -y toward +x.
        (at_o4 - std::f64::consts::FRAC_PI_2).to_degrees()
    };
    let (extended, folded) = (rocker_angle(b + a), rocker_angle(b - a));
    assert!(
        (up - extended.max(folded)).abs() < 1e-9,
        "{up} vs {extended} {folded}"
    );
    assert!((down + extended.min(folded)).abs() < 1e-9, "{down}");
    assert_eq!(analysis.mobility.degrees_of_freedom(), 1);
    assert_eq!(analysis.traces[0].name, "T");
}
