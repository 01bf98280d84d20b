//! Properties of the four-bar solver and its analysis over random dimensions: every link
//! keeps its length over the cycle, velocities and accelerations are the derivatives of the
//! positions, the Grashof class predicts whether the crank turns fully, and the refined flap
//! and transmission extremes agree with a dense scan of the cycle.
//!
//! Designs are drawn in file units (mm, deg) so that a failing case prints readably. Failures
//! are not persisted to a file; `PROPTEST_RNG_SEED` reproduces a run.

use flapsynth::analysis::{analyze_cycle, AnalysisError, Figures, GrashofClass, GrashofTerms};
use flapsynth::linkage::fourbar::{Circuit, FourBar, FourBarMechanism};
use flapsynth::linkage::mechanism::CrankState;
use flapsynth::linkage::{cross, Mechanism, PointId, Pose, Vec2};
use flapsynth::problem::kinds::four_bar;
use proptest::prelude::*;
use std::f64::consts::TAU;

const MM: f64 = 1e-3;

/// Relative margin (of the perimeter) by which every Grashof term must clear zero: keeps the
/// designs away from the change point, where the crank's reach is decided by rounding.
const CHANGE_POINT_MARGIN: f64 = 1e-3;

/// A four-bar in file units.
#[derive(Debug, Clone)]
struct Design {
    crank_mm: f64,
    coupler_mm: f64,
    rocker_mm: f64,
    ground_mm: f64,
    ground_angle_deg: f64,
    circuit: Circuit,
    spar_offset_deg: f64,
    wing_length_mm: f64,
}

impl Design {
    fn bar(&self) -> FourBar {
        let mut bar = FourBar::new(
            self.crank_mm * MM,
            self.coupler_mm * MM,
            self.rocker_mm * MM,
            self.ground_mm * MM,
            self.ground_angle_deg.to_radians(),
            self.circuit,
        );
        bar.spar_offset = self.spar_offset_deg.to_radians();
        bar.wing_length = self.wing_length_mm * MM;
        bar
    }

    fn terms(&self) -> GrashofTerms {
        GrashofTerms::new(
            self.crank_mm,
            self.coupler_mm,
            self.rocker_mm,
            self.ground_mm,
        )
    }

    fn class(&self) -> GrashofClass {
        self.terms().class()
    }

    fn away_from_change_point(&self) -> bool {
        let t = self.terms();
        let smallest = t
            .terms()
            .iter()
            .map(|x| x.abs())
            .fold(f64::INFINITY, f64::min);
        smallest > CHANGE_POINT_MARGIN * t.perimeter
    }
}

/// Size of the mechanism, metres: every point lies within this distance of O2.
fn scale(bar: &FourBar) -> f64 {
    bar.crank + bar.coupler + bar.rocker + bar.ground + bar.wing_length
}

fn circuit() -> impl Strategy<Value = Circuit> {
    prop_oneof![Just(Circuit::Open), Just(Circuit::Crossed)]
}

/// A design with the given (crank, coupler, rocker, ground) lengths, mm, and a random ground
/// direction, circuit and wing spar.
fn design_with(lengths: impl Strategy<Value = [f64; 4]>) -> impl Strategy<Value = Design> {
    (
        lengths,
        -180.0..180.0f64,
        circuit(),
        -180.0..180.0f64,
        5.0..150.0f64,
    )
        .prop_map(
            |(l, ground_angle_deg, circuit, spar_offset_deg, wing_length_mm)| Design {
                crank_mm: l[0],
                coupler_mm: l[1],
                rocker_mm: l[2],
                ground_mm: l[3],
                ground_angle_deg,
                circuit,
                spar_offset_deg,
                wing_length_mm,
            },
        )
}

/// Four independent lengths, 5-100 mm.
fn lengths() -> impl Strategy<Value = [f64; 4]> {
    prop::array::uniform4(5.0..100.0f64)
}

/// Four lengths with the crank the shortest (about half of them Grashof crank-rockers, the
/// rest non-Grashof), so that both outcomes of the full-turn check are common.
fn lengths_crank_shortest() -> impl Strategy<Value = [f64; 4]> {
    lengths().prop_map(|mut l| {
        let k = (0..4).min_by(|&i, &j| l[i].total_cmp(&l[j])).unwrap();
        l.swap(0, k);
        l
    })
}

/// Designs whose crank turns fully (crank-rockers and crank-cranks), away from the change
/// point.
fn turning_design() -> impl Strategy<Value = Design> {
    design_with(lengths()).prop_filter("crank turns fully, away from the change point", |d| {
        d.class().input_turns_fully() && d.away_from_change_point()
    })
}

/// Crank-rockers away from the change point.
fn crank_rocker() -> impl Strategy<Value = Design> {
    design_with(lengths()).prop_filter("crank-rocker, away from the change point", |d| {
        d.class() == GrashofClass::CrankRocker && d.away_from_change_point()
    })
}

fn config(cases: u32) -> ProptestConfig {
    ProptestConfig {
        cases,
        failure_persistence: None,
        ..ProptestConfig::default()
    }
}

fn positions(mechanism: &Mechanism, angle: f64) -> Vec<Vec2> {
    let mut p = vec![Vec2::zeros(); mechanism.point_count()];
    mechanism
        .solve_positions(angle, &mut p)
        .unwrap_or_else(|e| panic!("{}", mechanism.unassembled(&e, angle)));
    p
}

/// Transmission angle at B, between the coupler B -> A and the rocker B -> O4, radians in
/// [0, pi] (law of cosines on the solved positions, not the library's signal).
fn transmission_angle(bar: &FourBar, linkage: &FourBarMechanism, p: &[Vec2]) -> f64 {
    let b = p[linkage.b.0];
    let cos = (p[linkage.a.0] - b).dot(&(p[linkage.o4.0] - b)) / (bar.coupler * bar.rocker);
    cos.clamp(-1.0, 1.0).acos()
}

/// Flap angle: direction of the spar O4 -> T above horizontal, radians, continuous over the
/// swing: within half a turn of the spar's direction at crank angle 0.
struct FlapAngle {
    o4: usize,
    tip: usize,
    reference: Vec2,
}

impl FlapAngle {
    fn new(linkage: &FourBarMechanism) -> Self {
        let (o4, tip) = (linkage.o4.0, linkage.tip.0);
        let p = positions(&linkage.mechanism, 0.0);
        FlapAngle {
            o4,
            tip,
            reference: p[tip] - p[o4],
        }
    }

    fn spar(&self, p: &[Vec2]) -> Vec2 {
        p[self.tip] - p[self.o4]
    }

    fn value(&self, p: &[Vec2]) -> f64 {
        let (r, s) = (self.reference, self.spar(p));
        r.y.atan2(r.x) + cross(&r, &s).atan2(r.dot(&s))
    }
}

/// The figures of `bar` from the analysis over 360 crank angles; a spar swinging toward -x is
/// refused (flap angles are for a wing pointing toward +x).
fn figures(bar: &FourBar) -> Result<Figures, TestCaseError> {
    let model = four_bar::model(bar).map_err(|e| TestCaseError::fail(e.to_string()))?;
    match analyze_cycle(&model, 360) {
        Err(AnalysisError::WingPointsInboard { .. }) => {
            Err(TestCaseError::reject("left-pointing spar"))
        }
        other => other
            .map(|(_, analysis)| analysis.figures)
            .map_err(|e| TestCaseError::fail(e.to_string())),
    }
}

/// The SI number of the first figure of `quantity`.
fn si(figures: &Figures, quantity: &str) -> Result<f64, TestCaseError> {
    figures
        .si(quantity)
        .ok_or_else(|| TestCaseError::fail(format!("no figure {quantity}")))
}

/// Every link of `linkage` has its length in `p`, to `RELATIVE` of that length.
fn check_lengths(bar: &FourBar, linkage: &FourBarMechanism, p: &[Vec2], at: &str) {
    const RELATIVE: f64 = 1e-9;
    let (o2, a, b, o4, t) = (
        p[linkage.o2.0],
        p[linkage.a.0],
        p[linkage.b.0],
        p[linkage.o4.0],
        p[linkage.tip.0],
    );
    for (what, measured, length) in [
        ("crank |A - O2|", (a - o2).norm(), bar.crank),
        ("coupler |B - A|", (b - a).norm(), bar.coupler),
        ("rocker |B - O4|", (b - o4).norm(), bar.rocker),
        ("wing |T - O4|", (t - o4).norm(), bar.wing_length),
        ("ground |O4 - O2|", (o4 - o2).norm(), bar.ground),
    ] {
        assert!(
            (measured - length).abs() <= RELATIVE * length,
            "{what} = {measured:e} m, expected {length:e} m ({at})"
        );
    }
}

proptest! {
    #![proptest_config(config(1024))]

    /// Property 1: at each of 360 steps, from both the sweep (crank directions advanced by a
    /// rotation recurrence) and the one-angle solver, every link keeps its length to 1e-9
    /// relative.
    #[test]
    fn link_lengths_are_kept_over_the_cycle(d in turning_design()) {
        const STEPS: usize = 360;
        let bar = d.bar();
        let linkage = bar.mechanism().unwrap();
        let m = &linkage.mechanism;
        let mut visited = 0;
        m.sweep_positions(STEPS, |k, angle, p| {
            visited += 1;
            check_lengths(&bar, &linkage, p, &format!("sweep step {k}, crank angle {angle}"));
        })
        .map_err(|lock| TestCaseError::fail(m.lock_error(&lock).to_string()))?;
        prop_assert_eq!(visited, STEPS);
        for k in 0..STEPS {
            let angle = TAU * k as f64 / STEPS as f64;
            check_lengths(&bar, &linkage, &positions(m, angle), &format!("crank angle {angle}"));
        }
    }
}

/// Central finite differences of every point's position P in crank angle theta, with the
/// error each one is allowed.
///
/// Error model, per point, with L the mechanism's size ([`scale`]) and eps the machine
/// epsilon. Rounding: the crank pin is computed to within `4 eps L`; the dyad point B, an
/// intersection of two circles meeting at the transmission angle mu, to within
/// `16 eps L / sin mu`; the wing point T, carried on the rocker line O4 -> B, to within B's
/// error amplified by `1 + wing / rocker` (plus `4 eps L`); the ground pivots are exact. Call
/// that `delta`. The first difference `(P(theta + h) - P(theta - h)) / 2h` is then off by at
/// most `h^2/6 |P'''| + delta/h` (truncation plus rounding), the second difference
/// `(P(theta + h) - 2 P(theta) + P(theta - h)) / h^2` by at most
/// `h^2/12 |P''''| + 4 delta/h^2`. With h = 1e-5 rad (first) and 1e-4 rad (second) both
/// terms are about 1e-11 L and 1e-8 L where the derivatives are moderate, but |P'''| and
/// |P''''| grow as the transmission angle nears 0 or 180 deg (up to ~1e3 L and ~1e5 L at
/// 5 deg), so they are estimated for each point from wider five-point differences of the same
/// positions (k = 2e-3 rad: their own rounding error, 16 delta/k^4, is below 1e-3 L per unit
/// of amplification). Both terms are allowed with a factor of 4, for the variation of the
/// derivatives over the stencil and for rounding errors that add up. Over 300 000 random
/// designs and angles the largest error seen was a fifth of its tolerance.
struct Differences {
    first: Vec<Vec2>,
    second: Vec<Vec2>,
    first_tolerance: Vec<f64>,
    second_tolerance: Vec<f64>,
}

impl Differences {
    const H_FIRST: f64 = 1e-5;
    const H_SECOND: f64 = 1e-4;
    const K_WIDE: f64 = 2e-3;
    const SAFETY: f64 = 4.0;

    fn at(bar: &FourBar, linkage: &FourBarMechanism, angle: f64) -> Differences {
        let mechanism = &linkage.mechanism;
        let at = |offset: f64| positions(mechanism, angle + offset);
        let (h1, h2, k) = (Self::H_FIRST, Self::H_SECOND, Self::K_WIDE);
        let p0 = at(0.0);
        let (p1p, p1m) = (at(h1), at(-h1));
        let (p2p, p2m) = (at(h2), at(-h2));
        let (wp, wm, wpp, wmm) = (at(k), at(-k), at(2.0 * k), at(-2.0 * k));
        let unit = f64::EPSILON * scale(bar);
        let mut delta = vec![0.0; p0.len()];
        delta[linkage.a.0] = 4.0 * unit;
        delta[linkage.b.0] = 16.0 * unit / transmission_angle(bar, linkage, &p0).sin();
        delta[linkage.tip.0] =
            delta[linkage.b.0] * (1.0 + bar.wing_length / bar.rocker) + 4.0 * unit;
        let n = p0.len();
        let mut d = Differences {
            first: Vec::with_capacity(n),
            second: Vec::with_capacity(n),
            first_tolerance: Vec::with_capacity(n),
            second_tolerance: Vec::with_capacity(n),
        };
        for i in 0..n {
            let third = ((wpp[i] - wmm[i]) - (wp[i] - wm[i]) * 2.0).norm() / (2.0 * k.powi(3));
            let fourth = (wpp[i] + wmm[i] - (wp[i] + wm[i]) * 4.0 + p0[i] * 6.0).norm() / k.powi(4);
            d.first.push((p1p[i] - p1m[i]) / (2.0 * h1));
            d.second.push((p2p[i] - p0[i] * 2.0 + p2m[i]) / (h2 * h2));
            d.first_tolerance
                .push(Self::SAFETY * (h1 * h1 / 6.0 * third + delta[i] / h1));
            d.second_tolerance
                .push(Self::SAFETY * (h2 * h2 / 12.0 * fourth + 4.0 * delta[i] / (h2 * h2)));
        }
        d
    }
}

proptest! {
    #![proptest_config(config(1024))]

    /// Property 2: velocities and accelerations from `Mechanism::solve` are the derivatives
    /// of the positions in crank angle theta: at unit crank speed and no crank acceleration,
    /// v = dP/dtheta and a = d2P/dtheta2; at crank speed w and acceleration alpha,
    /// v = w dP/dtheta and a = w^2 d2P/dtheta2 + alpha dP/dtheta. Angles where the
    /// transmission angle is outside 5-175 deg (near a toggle of the dyad) are skipped.
    #[test]
    fn velocities_and_accelerations_are_derivatives_of_positions(
        d in turning_design(),
        angle in 0.0..TAU,
        speed in -200.0..200.0f64,
        acceleration in -2.0e4..2.0e4f64,
    ) {
        let bar = d.bar();
        let linkage = bar.mechanism().unwrap();
        let m = &linkage.mechanism;
        let mu = transmission_angle(&bar, &linkage, &positions(m, angle)).to_degrees();
        prop_assume!((5.0..=175.0).contains(&mu), "near a toggle: transmission angle {} deg", mu);
        let fd = Differences::at(&bar, &linkage, angle);
        let mut pose = Pose::default();
        for (w, alpha) in [(1.0, 0.0), (speed, acceleration)] {
            let state = CrankState { angle, speed: w, acceleration: alpha };
            m.solve(state, &mut pose)
                .map_err(|e| TestCaseError::fail(m.unassembled(&e, angle).to_string()))?;
            for i in 0..m.point_count() {
                let name = m.name(PointId(i));
                let v = fd.first[i] * w;
                let a = fd.second[i] * (w * w) + fd.first[i] * alpha;
                let tv = fd.first_tolerance[i] * w.abs();
                let ta = fd.second_tolerance[i] * (w * w) + fd.first_tolerance[i] * alpha.abs();
                let (ev, ea) = ((pose.velocity[i] - v).norm(), (pose.acceleration[i] - a).norm());
                prop_assert!(
                    ev <= tv,
                    "{} velocity at {} rad/s, {} rad/s^2: {:?} vs {:?}, off {:e} > {:e}",
                    name, w, alpha, pose.velocity[i], v, ev, tv
                );
                prop_assert!(
                    ea <= ta,
                    "{} acceleration at {} rad/s, {} rad/s^2: {:?} vs {:?}, off {:e} > {:e}",
                    name, w, alpha, pose.acceleration[i], a, ea, ta
                );
            }
        }
    }
}

/// Four-bars of every Grashof class, half of them with the crank the shortest link, away from
/// the change point.
fn any_class_design() -> impl Strategy<Value = Design> {
    prop_oneof![
        design_with(lengths()),
        design_with(lengths_crank_shortest())
    ]
    .prop_filter("away from the change point", Design::away_from_change_point)
}

proptest! {
    #![proptest_config(config(1024))]

    /// Property 3: the Grashof class says the crank turns fully exactly when the mechanism
    /// assembles at all of 3600 equally spaced crank angles.
    ///
    /// A sampled check could miss a thin gap in the crank's range; that is why designs near
    /// the change point (where the gap closes) are excluded. With crank a, coupler h, rocker b
    /// and ground g, |A - O4| is extreme with the crank along the ground line (crank angle 0
    /// or pi, both sampled), and a gap is centred there: of half-width at least
    /// sqrt(2 |T3| (1/a + 1/g)) >= sqrt(8e-3) ~ 0.09 rad about pi and at least
    /// sqrt(|T1 T2| / (a g)) >= 2e-3 rad about 0, when every |T_i| exceeds 1e-3 of the
    /// perimeter; the step is 1.7e-3 rad. The margin also keeps the outcome clear of rounding
    /// and of the solver's 1e-12 stretch tolerance.
    #[test]
    fn grashof_class_predicts_a_full_crank_turn(d in any_class_design()) {
        const STEPS: usize = 3600;
        let class = d.class();
        let linkage = d.bar().mechanism().unwrap();
        let m = &linkage.mechanism;
        let mut p = vec![Vec2::zeros(); m.point_count()];
        let first_failure = (0..STEPS)
            .map(|k| TAU * k as f64 / STEPS as f64)
            .find(|&angle| m.solve_positions(angle, &mut p).is_err());
        prop_assert_eq!(
            class.input_turns_fully(),
            first_failure.is_none(),
            "class {} (terms {:?}); first crank angle not assembled: {:?}",
            class,
            d.terms().terms(),
            first_failure
        );
    }
}

/// Maximum and minimum of a signal over a dense scan of the cycle, with the most the true
/// extremes can lie beyond them: each extreme is within half a step `s/2` of a sample, so it
/// exceeds that sample by at most `max|f''| (s/2)^2 / 2`, with `max|f''|` taken from the
/// scan's own second differences (of the increments, so that an angle wrapping from +pi to
/// -pi does not count as curvature).
struct Scan {
    max: f64,
    min: f64,
    resolution: f64,
    /// Largest difference between the change of the value and the increment over one step
    /// (zero for a continuous value).
    jump: f64,
}

const SCAN_STEPS: usize = 200_000;

/// Extremes over the dense scan of `value(positions)`, whose increments between neighbouring
/// samples are `increment(previous, next)`.
fn scan(
    linkage: &FourBarMechanism,
    value: impl Fn(&[Vec2]) -> f64,
    increment: impl Fn(&[Vec2], &[Vec2]) -> f64,
) -> Scan {
    // increments[k]: from sample k to sample k + 1 (the last one back to sample 0).
    let mut increments = Vec::with_capacity(SCAN_STEPS);
    let (mut first, mut previous) = (Vec::new(), Vec::new());
    let (mut max, mut min) = (f64::NEG_INFINITY, f64::INFINITY);
    let (mut first_value, mut previous_value, mut jump) = (0.0, 0.0, 0.0f64);
    linkage
        .mechanism
        .sweep_positions(SCAN_STEPS, |k, _, p| {
            let v = value(p);
            max = max.max(v);
            min = min.min(v);
            if k == 0 {
                first = p.to_vec();
                first_value = v;
            } else {
                let d = increment(&previous, p);
                increments.push(d);
                jump = jump.max((v - previous_value - d).abs());
            }
            previous_value = v;
            previous.clear();
            previous.extend_from_slice(p);
        })
        .expect("a crank-rocker assembles over the whole turn");
    let d = increment(&previous, &first);
    increments.push(d);
    jump = jump.max((first_value - previous_value - d).abs());
    let n = increments.len();
    let step = TAU / n as f64;
    let curvature = (0..n)
        .map(|k| ((increments[k] - increments[(k + n - 1) % n]) / (step * step)).abs())
        .fold(0.0, f64::max);
    Scan {
        max,
        min,
        resolution: curvature * (step / 2.0).powi(2) / 2.0,
        jump,
    }
}

/// How far a refined extreme may fall short of a sample (rounding of the refinement).
const EXCEEDED_BY: f64 = 1e-12;

/// `refined` is the maximum of the scan (`sign` = 1) or its minimum (`sign` = -1): no sample
/// beyond it by more than [`EXCEEDED_BY`], and within the scan's resolution of the best one.
fn check_extreme(what: &str, refined: f64, scan: &Scan, sign: f64) -> Result<(), TestCaseError> {
    let best = if sign > 0.0 { scan.max } else { scan.min };
    let beyond = sign * (refined - best);
    prop_assert!(
        beyond >= -EXCEEDED_BY,
        "{} = {} rad, but a sample reaches {} rad ({:e} rad beyond)",
        what,
        refined,
        best,
        -beyond
    );
    prop_assert!(
        beyond <= scan.resolution + EXCEEDED_BY,
        "{} = {} rad lies {:e} rad beyond the best sample {} rad; the scan resolves {:e} rad",
        what,
        refined,
        beyond,
        best,
        scan.resolution
    );
    Ok(())
}

proptest! {
    #![proptest_config(config(128))]

    /// Property 4a: the flap up and down angles of the analysis (`analyze_cycle`) are the
    /// maximum and the minimum of the flap angle over 200 000 crank angles, to within the
    /// scan's resolution, and no sample exceeds them by more than 1e-12 rad.
    #[test]
    fn flap_extremes_match_a_dense_scan(d in crank_rocker()) {
        let bar = d.bar();
        let linkage = bar.mechanism().unwrap();
        // A spar swinging toward -x is refused (flap angles are for a wing pointing toward +x).
        let f = figures(&bar)?;
        let flap = FlapAngle::new(&linkage);
        let turn = |p: &[Vec2], q: &[Vec2]| {
            let (u, v) = (flap.spar(p), flap.spar(q));
            cross(&u, &v).atan2(u.dot(&v))
        };
        let s = scan(&linkage, |p| flap.value(p), turn);
        // The flap angle follows the spar without a jump over the whole swing, so its extremes
        // are those of the spar's direction.
        prop_assert!(s.jump <= 1e-9, "the flap angle jumps by {} rad between samples", s.jump);
        check_extreme("flap up", si(&f, "flap_up")?, &s, 1.0)?;
        check_extreme("flap down (as a signed angle)", -si(&f, "flap_down")?, &s, -1.0)?;
    }

    /// Property 4b: the same for the transmission angle's maximum and minimum.
    #[test]
    fn transmission_extremes_match_a_dense_scan(d in crank_rocker()) {
        let bar = d.bar();
        let linkage = bar.mechanism().unwrap();
        let f = figures(&bar)?;
        let mu = |p: &[Vec2]| transmission_angle(&bar, &linkage, p);
        let s = scan(&linkage, mu, |p, q| mu(q) - mu(p));
        check_extreme("transmission max", si(&f, "transmission_angle_max")?, &s, 1.0)?;
        check_extreme("transmission min", si(&f, "transmission_angle_min")?, &s, -1.0)?;
    }
}
