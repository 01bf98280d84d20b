//! Loads on the folding wing (problems/seed001_fold_lift.toml): the crank's work against the
//! aerodynamic work of both panels, the crank torque of the wings' inertia and weight against
//! the rate of change of their energy computed point by point from the linkage's own motion,
//! and a wing length the linkage sets refused from the file.

mod common;

use common::{committed, edited};
use flapsynth::dynamics::STANDARD_GRAVITY;
use flapsynth::evaluate::evaluate_in;
use flapsynth::linkage::{CrankState, PointId, Pose, Vec2};
use flapsynth::problem::Problem;
use std::f64::consts::TAU;

fn problem(edits: &[(&str, &str)]) -> Result<Problem, String> {
    let text = edited(&committed("seed001_fold_lift.toml"), edits);
    Problem::parse(&text, "seed001_fold_lift.toml").map_err(|e| e.to_string())
}

/// With inertia and gravity off the crank supplies what the air takes from both panels of
/// both wings, their hinge included (1e-6 relative).
#[test]
fn crank_work_is_the_aerodynamic_work_of_both_panels() {
    let p = problem(&[("[flight]", "[flight]\ninertia = false\ngravity = false")]).unwrap();
    let l = evaluate_in(&p.mechanism, &p).unwrap().loads.unwrap();
    assert_eq!(l.panels.len(), 2);
    let aero = l.wings as f64 * l.aero.total.mean.power;
    let panels: f64 = l
        .panels
        .iter()
        .map(|p| l.wings as f64 * p.aero.total.mean.power)
        .sum();
    let crank = l.crank.as_ref().unwrap().mean_power();
    assert!(aero > 0.0);
    assert!((crank - aero).abs() < 1e-6 * aero, "{crank} vs {aero}");
    assert!((panels - aero).abs() < 1e-12 * aero);
}

/// The crank torque of inertia and gravity is dE/d(crank angle) of the wings' kinetic and
/// potential energy. The energy here is summed over 2000 point masses along each link of
/// each wing, left and right, placed and moved by the mechanism's own position and velocity
/// solution, and differentiated by central differences (step 1e-4 rad): independent of the
/// virtual-work formula. Tolerance 1e-5 of the peak torque (the point masses' midpoint error
/// is about 1e-7, the difference's about 1e-8).
#[test]
fn inertia_and_gravity_torque_is_the_rate_of_the_wings_energy() {
    let p = problem(&[]).unwrap();
    let e = evaluate_in(&p.mechanism, &p).unwrap();
    let crank = e.loads.as_ref().unwrap().crank.clone().unwrap();
    let mechanism = &e.model.mechanism;
    let id = |name: &str| {
        mechanism
            .id(name)
            .unwrap_or_else(|| panic!("no point {name}"))
    };
    // The inner wing D-E and the outer wing E-H of each side, right (1) and left (2).
    let sides: Vec<[PointId; 3]> = ["1", "2"]
        .iter()
        .map(|s| ["D", "E", "H"].map(|p| id(&format!("{p}{s}"))))
        .collect();
    let omega = crank.crank_speed;
    let mass = 0.008; // mass_g = 8, uniform along the 195 + 80 mm span
    let energy = |angle: f64| {
        let mut pose = Pose::default();
        mechanism
            .solve(CrankState::per_radian(angle), &mut pose)
            .unwrap();
        let mut total = 0.0;
        for &[d, e, h] in &sides {
            let links = [(d, e), (e, h)];
            let length =
                |(a, b): (PointId, PointId)| (pose.position[b.0] - pose.position[a.0]).norm();
            let span: f64 = links.iter().map(|&l| length(l)).sum();
            for (a, b) in links {
                let n = 2000;
                let dm = mass * length((a, b)) / span / n as f64;
                for j in 0..n {
                    let u = (j as f64 + 0.5) / n as f64;
                    let at = |v: &[Vec2]| v[a.0] + (v[b.0] - v[a.0]) * u;
                    let (x, v) = (at(&pose.position), at(&pose.velocity) * omega);
                    total += dm * (0.5 * v.norm_squared() + STANDARD_GRAVITY * x.y);
                }
            }
        }
        total
    };
    let steps = crank.steps();
    let peak = (0..steps)
        .map(|k| (crank.inertia[k] + crank.gravity[k]).abs())
        .fold(0.0, f64::max);
    let h = 1e-4;
    for k in (0..steps).step_by(9) {
        let angle = TAU * k as f64 / steps as f64;
        let rate = (energy(angle + h) - energy(angle - h)) / (2.0 * h);
        let torque = crank.inertia[k] + crank.gravity[k];
        assert!(
            (torque - rate).abs() < 1e-5 * peak,
            "crank angle {angle}: {torque} vs {rate} (peak {peak})"
        );
    }
}

/// The folding wing's span is its links': a length in `[wing]` is refused, naming the field.
#[test]
fn a_folding_wing_length_in_the_file_is_refused() {
    let err = problem(&[(
        "planform = \"rectangular\"",
        "planform = \"rectangular\"\nlength_mm = 275",
    )])
    .unwrap_err();
    assert!(err.contains("wing.length_mm"), "{err}");
    assert!(err.contains("leave it out"), "{err}");
    assert_eq!(err.lines().count(), 1);
}

/// Load constraints and power objectives apply to the folding wing: the lift margin is the
/// mean lift of both wings less the weight (1e-12 N), and a power objective is accepted.
#[test]
fn load_constraints_and_power_objectives_apply_to_the_folding_wing() {
    let p = problem(&[
        ("wings = 2", "wings = 2\nbody_mass_g = 10"),
        (
            "[sweep]",
            "[[constraints]]\nkind = \"lift_supports_weight\"\n\n[optimize]\nobjective = \
             \"minimize_mean_positive_power\"\n\n[optimize.optimizer]\nkind = \"nelder_mead\"\n\n\
             [[optimize.variables]]\nname = \"crank_mm\"\nmin = 7\nmax = 9\n\n[sweep]",
        ),
    ])
    .unwrap();
    let e = evaluate_in(&p.mechanism, &p).unwrap();
    let lift = e.loads.as_ref().unwrap().mean_lift();
    let margin = e
        .margins
        .iter()
        .find(|m| m.name == "lift_supports_weight")
        .unwrap()
        .margin;
    assert!(
        (margin - (lift - 0.010 * 9.80665)).abs() < 1e-12,
        "{margin} vs {lift}"
    );
}
