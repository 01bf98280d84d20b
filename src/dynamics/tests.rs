use super::*;
use crate::linkage::fourbar::{Circuit, FourBar, FourBarMechanism};
use crate::linkage::mechanism::CrankState;
use crate::linkage::{cross, LineAngle, Pose, Vec2};
use std::f64::consts::{PI, TAU};

const MM: f64 = 1e-3;
/// Seed 003's crank speed: 5 Hz.
const OMEGA: f64 = TAU * 5.0;
const WING_INERTIA: f64 = 2.0e-4;
const WING_MASS_MOMENT: f64 = 0.02 * 0.12;

/// Seed 003's dual-crank four-bar (15 / 29 / 30 / 42 mm, base 67 deg from horizontal, open
/// circuit), its 120 mm wing spar continuing the rocker beyond O4 as in
/// `problems/seed003_dual_crank.toml`: flap angle from -6.2 to 55.3 deg.
fn seed_linkage() -> FourBarMechanism {
    let mut bar = FourBar::new(
        15.0 * MM,
        29.0 * MM,
        30.0 * MM,
        42.0 * MM,
        67f64.to_radians(),
        Circuit::Open,
    );
    bar.spar_offset = PI;
    bar.wing_length = 120.0 * MM;
    bar.mechanism().expect("well-defined four-bar")
}

/// The flap angle, the spar O4 -> T's direction measured from its direction at crank angle 0,
/// with its derivatives per radian of crank angle.
fn flap_signal(linkage: &FourBarMechanism, angle: f64, pose: &mut Pose) -> Signal {
    let mut first = vec![Vec2::zeros(); linkage.mechanism.point_count()];
    linkage.mechanism.solve_positions(0.0, &mut first).unwrap();
    let spar = LineAngle::at(linkage.o4, linkage.tip, &first);
    linkage
        .mechanism
        .solve(CrankState::per_radian(angle), pose)
        .expect("a crank-rocker assembles at every crank angle");
    spar.signal(pose)
}

fn crank_angles(steps: usize) -> Vec<f64> {
    (0..steps).map(|k| TAU * k as f64 / steps as f64).collect()
}

/// The seed four-bar's wing sampled at `steps` crank angles, with no aerodynamic moment.
fn seed_wing(steps: usize) -> WingDrive {
    let linkage = seed_linkage();
    let mut pose = Pose::default();
    let signals: Vec<Signal> = crank_angles(steps)
        .into_iter()
        .map(|a| flap_signal(&linkage, a, &mut pose))
        .collect();
    WingDrive::from_signals(&signals, OMEGA, WING_INERTIA, WING_MASS_MOMENT)
}

/// A crank driving theta = centre + amplitude sin(phi) (a Scotch yoke): ratio and acceleration
/// in closed form.
fn sinusoidal_wing(steps: usize, centre: f64, amplitude: f64, omega: f64) -> WingDrive {
    let phi = crank_angles(steps);
    WingDrive {
        angle: phi.iter().map(|p| centre + amplitude * p.sin()).collect(),
        ratio: phi.iter().map(|p| amplitude * p.cos()).collect(),
        acceleration: phi
            .iter()
            .map(|p| -amplitude * omega * omega * p.sin())
            .collect(),
        aero_moment: vec![0.0; steps],
        inertia: WING_INERTIA,
        mass_moment: WING_MASS_MOMENT,
        root: None,
    }
}

/// Quadratic damping `M = -c theta' |theta'|`.
fn quadratic_drag(wing: &mut WingDrive, c: f64, omega: f64) {
    wing.aero_moment = wing
        .velocity(omega)
        .iter()
        .map(|w| -c * w * w.abs())
        .collect();
}

fn relative(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

#[test]
fn aero_work_on_a_sinusoid_matches_the_closed_form() {
    // W = c * int |theta'|^3 dt = c A^3 omega^2 * int_0^2pi |cos|^3 dphi = (8/3) c A^3 omega^2.
    let (a, c) = (0.6, 3.0e-4);
    let mut wing = sinusoidal_wing(3600, 0.1, a, OMEGA);
    quadratic_drag(&mut wing, c, OMEGA);
    let loads = crank_torque(&[wing], OMEGA, Terms::AERO).unwrap();
    let expected = 8.0 / 3.0 * c * a.powi(3) * OMEGA * OMEGA;
    assert!(
        relative(loads.cycle_work(), expected) < 1e-6,
        "{} vs {expected}",
        loads.cycle_work()
    );
}

#[test]
fn aero_work_on_the_four_bar_matches_the_line_integral_along_the_flap_angle() {
    // The crank's work sum_k tau_k omega dt against -closed integral M d theta, the latter by
    // the trapezoid rule over the sampled flap angle's increments (no velocity ratio used).
    let steps = 4000;
    let c = 3.0e-4;
    let mut wing = seed_wing(steps);
    quadratic_drag(&mut wing, c, OMEGA);
    let loads = crank_torque(std::slice::from_ref(&wing), OMEGA, Terms::AERO).unwrap();
    let dt = loads.period() / steps as f64;
    let crank_work: f64 = loads.power().iter().map(|p| p * dt).sum();
    let direct: f64 = wing
        .velocity(OMEGA)
        .iter()
        .map(|w| c * w.abs().powi(3) * dt)
        .sum();
    let along_angle: f64 = (0..steps)
        .map(|k| {
            let next = (k + 1) % steps;
            let m = 0.5 * (wing.aero_moment[k] + wing.aero_moment[next]);
            -m * (wing.angle[next] - wing.angle[k])
        })
        .sum();
    assert!(crank_work > 0.0);
    assert!(relative(crank_work, direct) < 1e-12);
    assert!(
        relative(crank_work, along_angle) < 1e-6,
        "{crank_work} vs {along_angle}"
    );
}

#[test]
fn inertia_does_no_net_work_over_a_turn() {
    // P = I theta'' theta' = d/dt (I theta'^2 / 2): the mean over equally spaced samples of a
    // whole period is the periodic rectangle rule, exact for harmonics below the sample count.
    let loads = crank_torque(&[seed_wing(360)], OMEGA, Terms::INERTIA).unwrap();
    let scale = mean(loads.power().iter().map(|p| p.abs()));
    assert!(scale > 1e-3);
    assert!(loads.mean_power().abs() < 1e-12 * scale);
    assert!(loads.mean_positive_power() > 0.4 * scale);
    // A pure sinusoid theta = c + A sin(phi): P = -(I A^2 omega^3 / 2) sin(2 phi), summed
    // exactly to zero by as few as three samples (five here, none at a zero of P).
    let (a, n) = (0.5, 5);
    let loads = crank_torque(&[sinusoidal_wing(n, 0.2, a, OMEGA)], OMEGA, Terms::INERTIA).unwrap();
    let amplitude = WING_INERTIA * a * a * OMEGA.powi(3) / 2.0;
    for (k, p) in loads.power().iter().enumerate() {
        let expected = -amplitude * (2.0 * TAU * k as f64 / n as f64).sin();
        assert!((p - expected).abs() < 1e-12 * amplitude);
    }
    assert!(loads.mean_power().abs() < 1e-14 * amplitude);
    // Resolved harmonics only: with four samples the four-bar's higher harmonics alias, and the
    // sampled mean is off by far more than rounding.
    let coarse = crank_torque(&[seed_wing(4)], OMEGA, Terms::INERTIA).unwrap();
    assert!(coarse.mean_power().abs() > 1e-6 * scale);
}

#[test]
fn gravity_does_no_net_work_over_a_turn() {
    let loads = crank_torque(&[seed_wing(360)], OMEGA, Terms::GRAVITY).unwrap();
    let scale = mean(loads.power().iter().map(|p| p.abs()));
    assert!(scale > 1e-3);
    assert!(loads.mean_power().abs() < 1e-12 * scale);
    assert!(loads.aero.iter().chain(&loads.inertia).all(|&t| t == 0.0));
}

#[test]
fn gravity_torque_is_the_crank_derivative_of_the_potential_energy() {
    // V(phi) = m g r_cg sin(theta(phi)); the crank torque against gravity is dV/dphi.
    let steps = 72;
    let loads = crank_torque(&[seed_wing(steps)], OMEGA, Terms::GRAVITY).unwrap();
    let linkage = seed_linkage();
    let mut pose = Pose::default();
    let mut potential = |phi: f64| {
        WING_MASS_MOMENT * STANDARD_GRAVITY * flap_signal(&linkage, phi, &mut pose).value.sin()
    };
    let h = 1e-5;
    let scale = loads.peak_torque();
    for (k, phi) in crank_angles(steps).into_iter().enumerate() {
        let derivative = (potential(phi + h) - potential(phi - h)) / (2.0 * h);
        assert!(
            (loads.gravity[k] - derivative).abs() < 1e-8 * scale,
            "step {k}: {} vs {derivative}",
            loads.gravity[k]
        );
    }
}

#[test]
fn virtual_work_matches_the_statics_of_the_coupler_force() {
    // A moment M on the rocker; the coupler is a two-force member. Rocker about O4:
    // (B - O4) x (f u) + M = 0 with u the unit vector B -> A; the crank carries -f u at A, so
    // the crank torque is f (A - O2) x u.
    let linkage = seed_linkage();
    let mut pose = Pose::default();
    let moment = 0.05;
    for k in 0..12 {
        let phi = TAU * k as f64 / 12.0 + 0.1;
        let signal = flap_signal(&linkage, phi, &mut pose);
        let x = &pose.position;
        let (o2, a, b, o4) = (
            x[linkage.o2.0],
            x[linkage.a.0],
            x[linkage.b.0],
            x[linkage.o4.0],
        );
        let u = (a - b).normalize();
        let f = -moment / cross(&(b - o4), &u);
        let statics = f * cross(&(a - o2), &u);
        // The same in closed form: |tau_wing / tau_crank| = L3 sin(mu) / (L1 sin(gamma)), mu
        // the transmission angle (coupler-rocker) and gamma the crank-coupler angle.
        let sin_mu = cross(&(a - b), &(o4 - b)).abs() / (29.0 * MM * 30.0 * MM);
        let sin_gamma = cross(&(o2 - a), &(b - a)).abs() / (15.0 * MM * 29.0 * MM);
        let lever = 30.0 * sin_mu / (15.0 * sin_gamma);
        assert!(((moment / statics).abs() - lever).abs() < 1e-9 * lever);
        assert!(((1.0 / signal.rate).abs() - lever).abs() < 1e-9 * lever);
        let wing = WingDrive {
            angle: vec![signal.value],
            ratio: vec![signal.rate],
            acceleration: vec![0.0],
            aero_moment: vec![moment],
            inertia: 0.0,
            mass_moment: 0.0,
            root: None,
        };
        let loads = crank_torque(&[wing], OMEGA, Terms::ALL).unwrap();
        assert!(
            (loads.total[0] - statics).abs() < 1e-12 * statics.abs().max(1e-3),
            "phi {phi}: {} vs {statics}",
            loads.total[0]
        );
    }
}

#[test]
fn terms_add_up_and_two_mirrored_wings_double_the_load() {
    let mut wing = seed_wing(90);
    quadratic_drag(&mut wing, 3.0e-4, OMEGA);
    let all = crank_torque(std::slice::from_ref(&wing), OMEGA, Terms::ALL).unwrap();
    let parts = [Terms::AERO, Terms::INERTIA, Terms::GRAVITY]
        .map(|t| crank_torque(std::slice::from_ref(&wing), OMEGA, t).unwrap());
    for k in 0..90 {
        let sum: f64 = parts.iter().map(|p| p.total[k]).sum();
        assert!((all.total[k] - sum).abs() < 1e-15 * all.peak_torque());
    }
    let pair = crank_torque(&[wing.clone(), wing], OMEGA, Terms::ALL).unwrap();
    assert!((pair.peak_torque() - 2.0 * all.peak_torque()).abs() < 1e-15);
    assert!((pair.mean_power() - 2.0 * all.mean_power()).abs() < 1e-12);
}

#[test]
fn figures_and_motor_loads_by_hand() {
    // Two samples with crank torques 2 and -1 N m at omega = 10 rad/s.
    let wing = WingDrive {
        angle: vec![0.0, 0.0],
        ratio: vec![1.0, -1.0],
        acceleration: vec![0.0, 0.0],
        aero_moment: vec![-2.0, -1.0],
        inertia: 0.0,
        mass_moment: 0.0,
        root: None,
    };
    let loads = crank_torque(&[wing], 10.0, Terms::ALL).unwrap();
    assert_eq!(loads.total, vec![2.0, -1.0]);
    assert_eq!(loads.peak_torque(), 2.0);
    assert!((loads.rms_torque() - 2.5f64.sqrt()).abs() < 1e-15);
    assert!((loads.mean_power() - 5.0).abs() < 1e-15);
    assert!((loads.mean_positive_power() - 10.0).abs() < 1e-15);
    assert!((loads.period() - PI / 5.0).abs() < 1e-15);
    let ideal = loads.motor(27.0).unwrap();
    assert_eq!(ideal.speed, 270.0);
    assert!((ideal.torque[0] - 2.0 / 27.0).abs() < 1e-15);
    assert!((ideal.mean_power() - 5.0).abs() < 1e-13);
    assert!((ideal.speed_rpm() - 270.0 * 60.0 / TAU).abs() < 1e-9);
    // 80 % efficient: the motor supplies 20 / 0.8 = 25 W, then receives 10 * 0.8 = 8 W.
    let lossy = loads.motor_with_efficiency(27.0, 0.8).unwrap();
    assert!((lossy.torque[0] - 2.0 / (27.0 * 0.8)).abs() < 1e-15);
    assert!((lossy.torque[1] + 0.8 / 27.0).abs() < 1e-15);
    assert!((lossy.mean_power() - 8.5).abs() < 1e-13);
    assert!((lossy.mean_positive_power() - 12.5).abs() < 1e-13);
}

#[test]
fn bad_input_is_an_error_not_a_panic() {
    let good = sinusoidal_wing(8, 0.0, 0.5, OMEGA);
    assert_eq!(
        crank_torque(&[], OMEGA, Terms::ALL),
        Err(DynamicsError::NoSamples)
    );
    assert_eq!(
        crank_torque(std::slice::from_ref(&good), 0.0, Terms::ALL),
        Err(DynamicsError::CrankSpeed(0.0))
    );
    let mut short = good.clone();
    short.ratio.pop();
    assert_eq!(
        crank_torque(&[good.clone(), short], OMEGA, Terms::ALL),
        Err(DynamicsError::LengthMismatch {
            wing: 1,
            field: "ratio",
            found: 7,
            expected: 8
        })
    );
    let mut nan = good.clone();
    nan.aero_moment[3] = f64::NAN;
    let error = crank_torque(&[nan], OMEGA, Terms::ALL).unwrap_err();
    assert_eq!(
        error.to_string(),
        "wing 0: aero_moment is not finite at sample 3"
    );
    let mut negative = good.clone();
    negative.inertia = -1.0;
    assert!(matches!(
        crank_torque(&[negative], OMEGA, Terms::ALL),
        Err(DynamicsError::NegativeInertia { wing: 0, .. })
    ));
    let loads = crank_torque(&[good], OMEGA, Terms::ALL).unwrap();
    assert_eq!(loads.motor(0.0), Err(DynamicsError::GearRatio(0.0)));
    assert_eq!(
        loads.motor_with_efficiency(27.0, 1.5),
        Err(DynamicsError::Efficiency(1.5))
    );
    assert!(loads.motor_with_efficiency(27.0, f64::NAN).is_err());
}

/// The seed four-bar's wing cut at a hinge into an inner wing on the flap axis and an outer
/// wing on the moving hinge, carried round rigidly (hinge velocity ratio r_h theta' n,
/// acceleration r_h (theta'' n - theta_dot^2 s)): with the outer panel's force and moment about
/// the hinge making up the whole wing's moment (M = M_in + M_out + r_h F . n), the crank torque
/// of the two panels equals the whole wing's, term by term, to rounding.
#[test]
fn a_wing_cut_at_a_hinge_needs_the_torque_of_the_whole_wing() {
    use crate::aero::{MassDistribution, PitchLaw, Planform, Wing};
    let steps = 180;
    let wing = Wing {
        length: 0.12,
        root_offset: 0.01,
        planform: Planform::Elliptic { root_chord: 0.06 },
        mass: 0.02,
        mass_distribution: MassDistribution::ProportionalToChord,
        pitch_axis: 0.25,
        pitch: PitchLaw::default(),
    };
    let cut = 0.07;
    let hinge = wing.root_offset + cut;
    let whole_mass = wing.mass_properties(0.0..wing.length, -wing.root_offset);
    let inner_mass = wing.mass_properties(0.0..cut, -wing.root_offset);
    let outer_mass = wing.mass_properties(cut..wing.length, cut);
    let base = seed_wing(steps);
    let phi = crank_angles(steps);
    // Made-up aerodynamic loads: the inner moment, the outer moment about the hinge and the
    // outer force.
    let inner_moment: Vec<f64> = phi.iter().map(|p| 0.03 * (p + 0.4).sin()).collect();
    let outer_moment: Vec<f64> = phi.iter().map(|p| -0.01 * (2.0 * p).cos()).collect();
    let outer_force: Vec<[f64; 2]> = phi
        .iter()
        .map(|p| [0.2 * p.cos(), -0.7 + 0.5 * (p - 1.0).sin()])
        .collect();
    let mut whole = WingDrive {
        inertia: whole_mass.inertia,
        mass_moment: whole_mass.first_moment,
        ..base.clone()
    };
    let mut inner = WingDrive {
        inertia: inner_mass.inertia,
        mass_moment: inner_mass.first_moment,
        aero_moment: inner_moment.clone(),
        ..base.clone()
    };
    let (mut ratio, mut acceleration) = (vec![], vec![]);
    for k in 0..steps {
        let (st, ct) = base.angle[k].sin_cos();
        let (r, accel) = (base.ratio[k], base.acceleration[k]);
        let rate = r * OMEGA;
        ratio.push([-hinge * r * st, hinge * r * ct]);
        acceleration.push([
            hinge * (-accel * st - rate * rate * ct),
            hinge * (accel * ct - rate * rate * st),
        ]);
        let normal_force = -outer_force[k][0] * st + outer_force[k][1] * ct;
        whole.aero_moment[k] = inner_moment[k] + outer_moment[k] + hinge * normal_force;
    }
    let outer = WingDrive {
        inertia: outer_mass.inertia,
        mass_moment: outer_mass.first_moment,
        aero_moment: outer_moment,
        root: Some(RootDrive {
            ratio,
            acceleration,
            aero_force: outer_force,
            mass: outer_mass.mass,
        }),
        ..base.clone()
    };
    inner.root = None;
    let expected = crank_torque(&[whole], OMEGA, Terms::ALL).unwrap();
    let split = crank_torque(&[inner, outer], OMEGA, Terms::ALL).unwrap();
    for (what, a, b) in [
        ("aero", &split.aero, &expected.aero),
        ("inertia", &split.inertia, &expected.inertia),
        ("gravity", &split.gravity, &expected.gravity),
        ("total", &split.total, &expected.total),
    ] {
        let scale = b.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let worst = a
            .iter()
            .zip(b)
            .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
        assert!(worst <= 1e-12 * scale, "{what}: {:e}", worst / scale);
    }
}
