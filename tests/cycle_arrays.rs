//! The whole-turn structure-of-arrays sweep and the crank loop's closed forms against the
//! point-by-point solver, which stays the reference:
//!
//! - every point's position, velocity and acceleration per radian from
//!   `Mechanism::sweep_arrays` equals `Mechanism::solve` at the same crank angle to 1e-12 of
//!   the mechanism's size (random four-bars, and every committed problem's mechanism);
//! - the transmission extremes at the crank angles along the ground line (law of cosines) and
//!   the flap limits at the crank-coupler collinear positions equal the extremes the general
//!   analysis locates on 360 samples and refines by Newton steps on the analytic rates, to
//!   1e-12 rad.
//!
//! Designs are drawn in mm and deg; `PROPTEST_RNG_SEED` reproduces a run.

use flapsynth::analysis::extrema::{periodic_range, Range};
use flapsynth::analysis::{GrashofClass, GrashofTerms};
use flapsynth::linkage::crank_loop::CrankLoop;
use flapsynth::linkage::cycle::{CrankTable, CycleArrays, Rates};
use flapsynth::linkage::fourbar::{Circuit, FourBar};
use flapsynth::linkage::mechanism::CrankState;
use flapsynth::linkage::signals::{dyad_transmission_key, dyad_transmission_signal};
use flapsynth::linkage::{LineAngle, Mechanism, Pose, Vec2};
use flapsynth::problem::Problem;
use proptest::prelude::*;
use std::path::Path;

const MM: f64 = 1e-3;
/// Agreement of the arrays with the point-by-point solver, as a fraction of the mechanism's
/// size (positions) or of that size plus the rate's own magnitude (rates).
const SWEEP_AGREEMENT: f64 = 1e-12;
/// Agreement of the closed forms with the general refined extremes, rad.
const EXTREME_AGREEMENT: f64 = 1e-12;

/// Every position (and rate, when swept) of `arrays` against `solve` at the table's angles.
fn check_against_solver(
    mechanism: &Mechanism,
    table: &CrankTable,
    arrays: &CycleArrays,
    rates: Rates,
    size: f64,
) -> Result<(), String> {
    let steps = table.steps();
    let mut pose = Pose::default();
    for k in 0..steps {
        let angle = table.angle(k);
        mechanism
            .solve(CrankState::per_radian(angle), &mut pose)
            .map_err(|e| mechanism.unassembled(&e, angle).to_string())?;
        for i in 0..mechanism.point_count() {
            let j = i * steps + k;
            let mut pairs = vec![(
                "position",
                Vec2::new(arrays.x[j], arrays.y[j]),
                pose.position[i],
            )];
            if rates >= Rates::Velocities {
                pairs.push((
                    "velocity",
                    Vec2::new(arrays.vx[j], arrays.vy[j]),
                    pose.velocity[i],
                ));
            }
            if rates >= Rates::Accelerations {
                pairs.push((
                    "acceleration",
                    Vec2::new(arrays.ax[j], arrays.ay[j]),
                    pose.acceleration[i],
                ));
            }
            for (what, swept, solved) in pairs {
                let allowed = SWEEP_AGREEMENT * (size + solved.norm());
                let off = (swept - solved).norm();
                if off > allowed {
                    return Err(format!(
                        "{} {what} at sample {k}: swept {swept:?}, solved {solved:?} ({off:e} \
                         apart, {allowed:e} allowed)",
                        mechanism.name(flapsynth::linkage::PointId(i))
                    ));
                }
            }
        }
    }
    Ok(())
}

fn circuit() -> impl Strategy<Value = Circuit> {
    prop_oneof![Just(Circuit::Open), Just(Circuit::Crossed)]
}

/// A four-bar with random lengths (5-100 mm), ground direction, circuit and spar, and a
/// coupler point.
fn any_bar() -> impl Strategy<Value = FourBar> {
    (
        prop::array::uniform4(5.0..100.0f64),
        -180.0..180.0f64,
        circuit(),
        -180.0..180.0f64,
        5.0..150.0f64,
    )
        .prop_map(|(l, ground_angle, circuit, spar, wing)| {
            let mut bar = FourBar::new(
                l[0] * MM,
                l[1] * MM,
                l[2] * MM,
                l[3] * MM,
                ground_angle.to_radians(),
                circuit,
            );
            bar.spar_offset = spar.to_radians();
            bar.wing_length = wing * MM;
            bar.coupler_points
                .push(flapsynth::linkage::fourbar::AttachedPoint {
                    name: "P".into(),
                    along: 0.5 * l[1] * MM,
                    across: 0.3 * l[1] * MM,
                });
            bar
        })
}

fn class(bar: &FourBar) -> GrashofTerms {
    GrashofTerms::new(bar.crank, bar.coupler, bar.rocker, bar.ground)
}

/// Away from the change point (every Grashof term clears zero by 1e-3 of the perimeter).
fn away_from_change_point(bar: &FourBar) -> bool {
    let t = class(bar);
    t.terms().iter().all(|x| x.abs() > 1e-3 * t.perimeter)
}

fn size(bar: &FourBar) -> f64 {
    bar.crank + bar.coupler + bar.rocker + bar.ground + bar.wing_length
}

/// The general analysis's extremes of `signal` over 360 samples, refined (the path every
/// signal without a closed form takes).
fn refined(
    mechanism: &Mechanism,
    key: impl Fn(&[Vec2]) -> f64,
    signal: impl Fn(&Pose) -> Option<flapsynth::linkage::Signal>,
) -> Range {
    let steps = 360;
    let angles: Vec<f64> = (0..steps)
        .map(|k| std::f64::consts::TAU * k as f64 / steps as f64)
        .collect();
    let mut position = vec![Vec2::zeros(); mechanism.point_count()];
    let keys: Vec<f64> = angles
        .iter()
        .map(|&a| {
            mechanism.solve_positions(a, &mut position).unwrap();
            key(&position)
        })
        .collect();
    periodic_range(&angles, &keys, |a| {
        let mut pose = Pose::default();
        mechanism.solve(CrankState::per_radian(a), &mut pose).ok()?;
        signal(&pose)
    })
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 512,
        max_global_rejects: 20_000,
        failure_persistence: None,
        ..ProptestConfig::default()
    })]

    /// Positions, velocities and accelerations of every point of a turning four-bar.
    #[test]
    fn four_bar_arrays_match_the_solver(bar in any_bar(), steps in 3usize..400) {
        prop_assume!(class(&bar).class().input_turns_fully() && away_from_change_point(&bar));
        let linkage = bar.mechanism().unwrap();
        let table = CrankTable::new(steps);
        let mut arrays = CycleArrays::default();
        linkage.mechanism.sweep_arrays(&table, Rates::Accelerations, &mut arrays)
            .map_err(|e| TestCaseError::fail(format!("{e:?}")))?;
        check_against_solver(&linkage.mechanism, &table, &arrays, Rates::Accelerations, size(&bar))
            .map_err(TestCaseError::fail)?;
    }

    /// A four-bar whose crank cannot turn fully fails the sweep as it fails the solver: at
    /// some sample of a fine table.
    #[test]
    fn a_crank_that_cannot_turn_fails_the_sweep(bar in any_bar()) {
        prop_assume!(!class(&bar).class().input_turns_fully() && away_from_change_point(&bar));
        let linkage = bar.mechanism().unwrap();
        let table = CrankTable::new(3600);
        let mut arrays = CycleArrays::default();
        let swept = linkage.mechanism.sweep_arrays(&table, Rates::None, &mut arrays);
        let mut position = vec![Vec2::zeros(); linkage.mechanism.point_count()];
        let solved = (0..3600).all(|k| linkage.mechanism.solve_positions(table.angle(k), &mut position).is_ok());
        prop_assert_eq!(swept.is_ok(), solved);
    }

    /// The transmission extremes at the crank angles along the ground line, and the flap
    /// limits of the spar (fixed to the rocker) at the collinear positions, against the
    /// general refined extremes.
    #[test]
    fn closed_forms_match_the_refined_extremes(bar in any_bar()) {
        prop_assume!(class(&bar).class() == GrashofClass::CrankRocker && away_from_change_point(&bar));
        let linkage = bar.mechanism().unwrap();
        let mechanism = &linkage.mechanism;
        let crank_loop = CrankLoop::of(mechanism, linkage.b).expect("B closes a crank loop");

        let [least, largest] = crank_loop.transmission_extremes().expect("the crank turns once a turn");
        let general = refined(
            mechanism,
            |x| dyad_transmission_key(mechanism, linkage.b, x),
            |pose| dyad_transmission_signal(mechanism, linkage.b, pose),
        );
        prop_assert!((least.1 - general.min.value).abs() <= EXTREME_AGREEMENT,
            "least transmission {} closed, {} refined", least.1, general.min.value);
        prop_assert!((largest.1 - general.max.value).abs() <= EXTREME_AGREEMENT,
            "largest transmission {} closed, {} refined", largest.1, general.max.value);

        // The spar measured from its own direction at crank angle 0: its swing (less than
        // half a turn) never meets the angle's branch cut.
        let mut start = vec![Vec2::zeros(); mechanism.point_count()];
        mechanism.solve_positions(0.0, &mut start).unwrap();
        let spar = LineAngle::at(linkage.o4, linkage.tip, &start);
        let limits = crank_loop.limit_angles().expect("a crank-rocker has limit positions");
        let value_at = |angle: f64| {
            let mut pose = Pose::default();
            mechanism.solve(CrankState::per_radian(angle), &mut pose).unwrap();
            spar.signal(&pose).value
        };
        let (a, b) = (value_at(limits[0]), value_at(limits[1]));
        let general = refined(mechanism, |x| spar.key(x), |pose| Some(spar.signal(pose)));
        prop_assert!((a.max(b) - general.max.value).abs() <= EXTREME_AGREEMENT,
            "flap up {} closed, {} refined", a.max(b), general.max.value);
        prop_assert!((a.min(b) - general.min.value).abs() <= EXTREME_AGREEMENT,
            "flap down {} closed, {} refined", a.min(b), general.min.value);
        // The two limit positions are where the rocker's rate vanishes.
        for angle in limits {
            let mut pose = Pose::default();
            mechanism.solve(CrankState::per_radian(angle), &mut pose).unwrap();
            let rate = spar.signal(&pose).rate;
            prop_assert!(rate.abs() <= 1e-9, "rocker rate {rate} at a limit position");
        }
    }
}

/// Every committed problem's mechanism (four-bars, fold wings, bat wings, point-by-point
/// linkages, spring and hand wings): its arrays against the solver over 360 samples.
#[test]
fn every_committed_mechanism_sweeps_as_it_solves() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("problems");
    let mut checked = 0;
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    files.sort();
    for file in files {
        let problem = Problem::load(&file).unwrap_or_else(|e| panic!("{e}"));
        let model = problem.mechanism.build().unwrap();
        let mechanism = &model.mechanism;
        let table = CrankTable::new(360);
        let mut arrays = CycleArrays::default();
        // A rocking or integrated drive's crank does not turn fully: its mechanism need not
        // close over a whole turn.
        if mechanism
            .sweep_arrays(&table, Rates::Accelerations, &mut arrays)
            .is_err()
        {
            continue;
        }
        let size: f64 = (0..mechanism.point_count())
            .map(|i| Vec2::new(arrays.x[i * 360], arrays.y[i * 360]).norm())
            .fold(0.0, f64::max);
        check_against_solver(mechanism, &table, &arrays, Rates::Accelerations, size)
            .unwrap_or_else(|e| panic!("{}: {e}", file.display()));
        checked += 1;
    }
    assert!(checked >= 20, "only {checked} committed mechanisms swept");
}

/// A hand case of the closed forms: crank 13, coupler 64, rocker 31, ground 58 mm (seed
/// 003's single crank), where the law of cosines gives the extremes directly.
#[test]
fn seed_single_crank_closed_forms_by_hand() {
    let bar = FourBar::new(
        13.0 * MM,
        64.0 * MM,
        31.0 * MM,
        58.0 * MM,
        90f64.to_radians(),
        Circuit::Crossed,
    );
    let linkage = bar.mechanism().unwrap();
    let l = CrankLoop::of(&linkage.mechanism, linkage.b).unwrap();
    let [least, largest] = l.transmission_extremes().unwrap();
    let mu = |d: f64| ((64.0f64.powi(2) + 31.0f64.powi(2) - d * d) / (2.0 * 64.0 * 31.0)).acos();
    assert!(
        (least.1 - mu(45.0)).abs() < 1e-15,
        "{}",
        least.1.to_degrees()
    );
    assert!(
        (largest.1 - mu(71.0)).abs() < 1e-15,
        "{}",
        largest.1.to_degrees()
    );
    // The crank points at O4 at crank angle 0 (angles are measured from the ground line).
    assert!(least.0.abs() < 1e-15 && (largest.0 - std::f64::consts::PI).abs() < 1e-15);
    // Rocker angle from the ground line at the limit positions (law of cosines on the
    // triangle O2 O4 B with O2 B = 64 +- 13 mm), as the exhaustive search of tests/optimum.rs
    // computes the flap range: 55.138 deg.
    let rocker =
        |d: f64| ((58.0f64.powi(2) + 31.0f64.powi(2) - d * d) / (2.0 * 58.0 * 31.0)).acos();
    let range = (rocker(77.0) - rocker(51.0)).to_degrees();
    let limits = l.limit_angles().unwrap();
    let spar = LineAngle::new(linkage.o4, linkage.tip, 0.0);
    let at = |a: f64| {
        let mut pose = Pose::default();
        linkage
            .mechanism
            .solve(CrankState::per_radian(a), &mut pose)
            .unwrap();
        spar.signal(&pose).value
    };
    let closed = (at(limits[0]) - at(limits[1])).abs().to_degrees();
    assert!((closed - range).abs() < 1e-12, "{closed} against {range}");
    assert!((range - 55.138).abs() < 1e-3, "{range}");
}
