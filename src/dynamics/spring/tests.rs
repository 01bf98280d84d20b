use super::*;
use crate::dynamics::{crank_torque, Terms};
use crate::linkage::fourbar::{Circuit, FourBar};
use crate::linkage::mechanism::CrankState;
use crate::linkage::{LineAngle, Pose, Vec2};
use std::f64::consts::TAU;

const OMEGA: f64 = TAU * 5.0;
const INERTIA: f64 = 2.0e-4;
const MASS_MOMENT: f64 = 0.02 * 0.12;
/// The spring that resonates with a wing flapping once per crank turn: k = I omega^2.
const RESONANT: f64 = INERTIA * OMEGA * OMEGA;

fn angles(steps: usize) -> Vec<f64> {
    (0..steps).map(|k| TAU * k as f64 / steps as f64).collect()
}

/// theta = centre + amplitude sin(phi), ratio and acceleration in closed form.
fn sinusoidal_wing(steps: usize, centre: f64, amplitude: f64) -> WingDrive {
    let phi = angles(steps);
    WingDrive {
        angle: phi.iter().map(|p| centre + amplitude * p.sin()).collect(),
        ratio: phi.iter().map(|p| amplitude * p.cos()).collect(),
        acceleration: phi
            .iter()
            .map(|p| -amplitude * OMEGA * OMEGA * p.sin())
            .collect(),
        aero_moment: vec![0.0; steps],
        inertia: INERTIA,
        mass_moment: MASS_MOMENT,
        root: None,
    }
}

/// Seed 003's dual-crank four-bar wing (spar continuing the rocker beyond O4, as in
/// `problems/seed003_dual_crank.toml`) with quadratic aerodynamic damping.
fn seed_wing(steps: usize) -> WingDrive {
    let mut bar = FourBar::new(
        0.015,
        0.029,
        0.030,
        0.042,
        67f64.to_radians(),
        Circuit::Open,
    );
    bar.spar_offset = std::f64::consts::PI;
    bar.wing_length = 0.12;
    let linkage = bar.mechanism().unwrap();
    let mut first = vec![Vec2::zeros(); linkage.mechanism.point_count()];
    linkage.mechanism.solve_positions(0.0, &mut first).unwrap();
    let spar = LineAngle::at(linkage.o4, linkage.tip, &first);
    let mut pose = Pose::default();
    let signals: Vec<_> = angles(steps)
        .into_iter()
        .map(|a| {
            linkage
                .mechanism
                .solve(CrankState::per_radian(a), &mut pose)
                .unwrap();
            spar.signal(&pose)
        })
        .collect();
    let mut wing = WingDrive::from_signals(&signals, OMEGA, INERTIA, MASS_MOMENT);
    wing.aero_moment = wing
        .velocity(OMEGA)
        .iter()
        .map(|w| -2.0e-5 * w * w.abs())
        .collect();
    wing
}

/// Crank torque with a spring, straight from the definition of the spring moment.
fn with_spring(wing: &WingDrive, base: &[f64], k: f64, rest_angle: f64) -> Vec<f64> {
    (0..base.len())
        .map(|i| base[i] + k * (wing.angle[i] - rest_angle) * wing.ratio[i])
        .collect()
}

fn peak(torque: &[f64]) -> f64 {
    torque.iter().fold(0.0, |m, t| m.max(t.abs()))
}

fn mean_positive_power(torque: &[f64]) -> f64 {
    torque.iter().map(|t| (t * OMEGA).max(0.0)).sum::<f64>() / torque.len() as f64
}

fn bounds(k_min: f64, k_max: f64, angle_min: f64, angle_max: f64) -> SpringBounds {
    SpringBounds {
        stiffness_min: k_min,
        stiffness_max: k_max,
        rest_angle_min: angle_min,
        rest_angle_max: angle_max,
    }
}

/// Minimum over theta0 in [lo, hi] of a convex function, by ternary search.
fn convex_min(f: impl Fn(f64) -> f64, mut lo: f64, mut hi: f64) -> f64 {
    for _ in 0..200 {
        let (a, b) = (lo + (hi - lo) / 3.0, hi - (hi - lo) / 3.0);
        if f(a) <= f(b) {
            hi = b;
        } else {
            lo = a;
        }
    }
    f(0.5 * (lo + hi))
}

#[test]
fn resonant_spring_cancels_a_pure_inertia_load() {
    // tau0 = I theta'' ratio = -I omega^2 A sin(phi) ratio; the spring adds
    // k (theta - theta0) ratio = k (A sin(phi) + centre - theta0) ratio: zero for
    // k = I omega^2, theta0 = centre.
    let centre = 0.2;
    let wing = sinusoidal_wing(360, centre, 0.6);
    let base = crank_torque(std::slice::from_ref(&wing), OMEGA, Terms::INERTIA).unwrap();
    let b = bounds(0.0, 10.0 * RESONANT, -1.0, 1.0);
    for objective in [
        SpringObjective::PeakTorque,
        SpringObjective::MeanPositivePower,
    ] {
        let design = size_spring(std::slice::from_ref(&wing), &base, &b, objective).unwrap();
        assert_eq!(design.status, SolverStatus::Solved);
        assert!(
            (design.stiffness - RESONANT).abs() < 1e-10 * RESONANT,
            "{objective:?}: k = {} vs {RESONANT}",
            design.stiffness
        );
        assert!((design.rest_angle - centre).abs() < 1e-10);
        assert!(
            peak(&design.torque) < 1e-10 * base.peak_torque(),
            "{objective:?}: peak {} of {}",
            peak(&design.torque),
            base.peak_torque()
        );
    }
}

#[test]
fn stiffness_bound_below_resonance_is_active_and_matches_a_dense_scan() {
    let wing = seed_wing(180);
    let base = crank_torque(std::slice::from_ref(&wing), OMEGA, Terms::ALL).unwrap();
    let k_max = 0.3 * RESONANT;
    let b = bounds(0.0, k_max, -1.5, 1.5);
    let design = size_spring(
        std::slice::from_ref(&wing),
        &base,
        &b,
        SpringObjective::PeakTorque,
    )
    .unwrap();
    // The objective of each stiffness, minimised over the rest angle (convex in it).
    let best_over_rest_angle = |k: f64| {
        convex_min(
            |t0| peak(&with_spring(&wing, &base.total, k, t0)),
            b.rest_angle_min,
            b.rest_angle_max,
        )
    };
    let samples = 2001;
    let scan: Vec<f64> = (0..samples)
        .map(|i| best_over_rest_angle(k_max * i as f64 / (samples - 1) as f64))
        .collect();
    let (arg, min) =
        scan.iter().enumerate().fold(
            (0, f64::INFINITY),
            |(a, m), (i, &v)| {
                if v < m {
                    (i, v)
                } else {
                    (a, m)
                }
            },
        );
    assert_eq!(arg, samples - 1, "the scan's best stiffness is the bound");
    assert!(scan[samples - 2] > scan[samples - 1]);
    assert!((design.stiffness - k_max).abs() < 1e-9 * k_max);
    assert!(
        (design.value - min).abs() < 1e-7 * min,
        "LP {} vs scan {min}",
        design.value
    );
    assert!(design.value < 0.9 * base.peak_torque());
    let direct = peak(&with_spring(
        &wing,
        &base.total,
        design.stiffness,
        design.rest_angle,
    ));
    assert!((direct - design.value).abs() < 1e-12 * direct);
}

#[test]
fn mean_positive_power_matches_a_brute_force_grid() {
    let wing = seed_wing(120);
    let base = crank_torque(std::slice::from_ref(&wing), OMEGA, Terms::ALL).unwrap();
    let (lo, hi) = wing
        .angle
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), &t| {
            (l.min(t), h.max(t))
        });
    let b = bounds(0.0, 2.0 * RESONANT, lo - 0.3, hi + 0.3);
    let design = size_spring(
        std::slice::from_ref(&wing),
        &base,
        &b,
        SpringObjective::MeanPositivePower,
    )
    .unwrap();
    let grid = 301;
    let mut grid_min = f64::INFINITY;
    for i in 0..grid {
        let k = b.stiffness_max * i as f64 / (grid - 1) as f64;
        for j in 0..grid {
            let t0 = b.rest_angle_min
                + (b.rest_angle_max - b.rest_angle_min) * j as f64 / (grid - 1) as f64;
            grid_min = grid_min.min(mean_positive_power(&with_spring(&wing, &base.total, k, t0)));
        }
    }
    let direct = mean_positive_power(&with_spring(
        &wing,
        &base.total,
        design.stiffness,
        design.rest_angle,
    ));
    assert!((direct - design.value).abs() < 1e-12 * direct);
    // Optimal: no grid point does better, and the grid comes close.
    assert!(
        design.value <= grid_min * (1.0 + 1e-9),
        "LP {} vs grid {grid_min}",
        design.value
    );
    assert!(
        grid_min - design.value < 2e-3 * design.value,
        "LP {} vs grid {grid_min}",
        design.value
    );
    // And it beats no spring by a wide margin; it cannot beat the aerodynamic dissipation.
    assert!(design.value < 0.8 * base.mean_positive_power());
    assert!(design.value >= base.mean_power() * (1.0 - 1e-9));
}

#[test]
fn infeasible_bounds_are_errors_naming_them() {
    let wing = sinusoidal_wing(36, 0.0, 0.5);
    let wings = std::slice::from_ref(&wing);
    let base = crank_torque(wings, OMEGA, Terms::INERTIA).unwrap();
    let objective = SpringObjective::PeakTorque;
    let error = size_spring(wings, &base, &bounds(2.0, 1.0, -1.0, 1.0), objective).unwrap_err();
    assert_eq!(
        error.to_string(),
        "spring bounds are infeasible: the least stiffness exceeds the greatest \
         (stiffness 2 to 1 N m/rad, rest angle -1 to 1 rad)"
    );
    for bad in [
        bounds(0.0, 1.0, 0.5, -0.5),
        bounds(-1.0, 1.0, -1.0, 1.0),
        bounds(0.0, 1.0, f64::NEG_INFINITY, 1.0),
        bounds(f64::NAN, 1.0, -1.0, 1.0),
    ] {
        assert!(matches!(
            size_spring(wings, &base, &bad, objective),
            Err(SpringError::InvalidBounds { .. })
        ));
    }
    // The same bounds handed straight to the solver: it proves them infeasible.
    let c = coefficients(wings, &base).unwrap();
    for (bad, objective) in [
        (bounds(2.0, 1.0, -1.0, 1.0), SpringObjective::PeakTorque),
        (
            bounds(1.0, 2.0, 0.5, -0.5),
            SpringObjective::MeanPositivePower,
        ),
    ] {
        match solve_program(&c, OMEGA, &bad, objective) {
            Err(SpringError::Solver { status, bounds }) => {
                assert!(
                    matches!(
                        status,
                        SolverStatus::PrimalInfeasible | SolverStatus::AlmostPrimalInfeasible
                    ),
                    "{status:?}"
                );
                assert_eq!(bounds, bad);
            }
            other => panic!("expected a solver error, got {other:?}"),
        }
    }
    // The bounds alone: infeasible as above; an empty rest-angle interval is feasible when
    // zero stiffness is allowed (a spring of k = 0 has no rest angle to place).
    for (b, feasible) in [
        (bounds(2.0, 1.0, -1.0, 1.0), false),
        (bounds(1.0, 2.0, 0.5, -0.5), false),
        (bounds(0.0, 1.0, 0.5, -0.5), true),
        (bounds(0.5, 3.0, -1.0, 1.0), true),
    ] {
        let status = bounds_status(&b).unwrap();
        let solved = matches!(status, SolverStatus::Solved | SolverStatus::AlmostSolved);
        assert_eq!(solved, feasible, "{b:?}: {status:?}");
    }
    // A wing panel on a moving hinge carries no spring: alone it leaves nothing to size.
    let hinged = WingDrive {
        root: Some(crate::dynamics::RootDrive {
            ratio: vec![[0.0, 0.01]; 36],
            acceleration: vec![[0.0; 2]; 36],
            aero_force: vec![[0.0; 2]; 36],
            mass: 0.001,
        }),
        ..wing.clone()
    };
    assert!(matches!(
        size_spring(
            std::slice::from_ref(&hinged),
            &base,
            &bounds(0.0, 1.0, -1.0, 1.0),
            objective
        ),
        Err(SpringError::NoWings)
    ));
    // Beside a wing on a fixed axis it changes nothing in the spring's program.
    let alone = size_spring(wings, &base, &bounds(0.0, 1.0, -1.0, 1.0), objective).unwrap();
    let both = size_spring(
        &[wing.clone(), hinged],
        &base,
        &bounds(0.0, 1.0, -1.0, 1.0),
        objective,
    )
    .unwrap();
    assert_eq!(alone.torque, both.torque);
    // Unbounded stiffness is allowed; wings must match the loads.
    assert!(size_spring(
        wings,
        &base,
        &bounds(0.0, f64::INFINITY, -1.0, 1.0),
        objective
    )
    .is_ok());
    let short = sinusoidal_wing(35, 0.0, 0.5);
    assert!(matches!(
        size_spring(&[short], &base, &bounds(0.0, 1.0, -1.0, 1.0), objective),
        Err(SpringError::LengthMismatch {
            found: 35,
            expected: 36,
            ..
        })
    ));
    assert_eq!(
        size_spring(&[], &base, &bounds(0.0, 1.0, -1.0, 1.0), objective),
        Err(SpringError::NoWings)
    );
}
