use super::outcome::{classify, Outcome, OutcomeRules};
use super::trim::{TrimBounds, TRIM_TOLERANCE};
use super::*;
use crate::dynamics::STANDARD_GRAVITY;
use std::f64::consts::PI;

/// Seed 003 Table 7.2 as `problems/seed003_flight_example.toml` reads it: C_D,0 0.02, the
/// wing's spar 60 mm ahead of the centre of mass.
pub(crate) fn seed_bird(frequency: f64, tail_elevation_deg: f64) -> Ornithopter {
    let inertia = Matrix3::new(
        0.0283, 0.0, -0.000094, 0.0, 0.0546, 0.0, -0.000094, 0.0, 0.0437,
    );
    let airframe = Airframe {
        mass: 0.390,
        inertia,
        wing_length: 0.55,
        root_chord: 0.32,
        strips: 51,
        hinge: Vector3::new(0.06, 0.0, 0.0),
        tail_area: 0.3324,
        tail_centre: Vector3::new(-0.16, 0.0, 0.0),
    };
    let (up, down) = (55.34f64.to_radians(), 6.2f64.to_radians());
    let beat = Beat {
        flap: FlapLaw::Sinusoid {
            amplitude: 0.5 * (up + down),
            offset: 0.5 * (up - down),
        },
        pitch: PitchLaw {
            offset: 0.0,
            amplitude: 10f64.to_radians(),
            phase: PI / 2.0,
        },
        frequency,
        mask_rate: 0.5,
    };
    Ornithopter::new(
        airframe,
        beat,
        tail_elevation_deg.to_radians(),
        0.0,
        FlightCoefficients::Plate {
            lift_max: 1.2,
            drag_90: 2.0,
            drag_0: 0.02,
        },
        1.25,
        STANDARD_GRAVITY,
        Switches::default(),
    )
    .unwrap()
}

fn no_air(bird: &Ornithopter) -> Ornithopter {
    let mut b = bird.clone();
    b.switches.wings = false;
    b.switches.tail = false;
    b
}

fn at_rest(altitude: f64) -> FlightState {
    FlightState {
        position: Vector3::new(0.0, 0.0, -altitude),
        velocity: Vector3::zeros(),
        attitude: UnitQuaternion::identity(),
        rate: Vector3::zeros(),
    }
}

#[test]
fn free_fall_is_half_g_t_squared() {
    // Without air, Dopri5 integrates a quadratic exactly: to rounding.
    let bird = no_air(&seed_bird(4.0, 10.0));
    let run = bird.fly(at_rest(100.0), 2.0, 1e-8).unwrap();
    for s in &run.samples {
        let want = 100.0 - 0.5 * STANDARD_GRAVITY * s.time * s.time;
        assert!(
            (s.altitude - want).abs() < 1e-9,
            "t {}: {} vs {want}",
            s.time,
            s.altitude
        );
        assert!(s.distance.abs() < 1e-12);
    }
}

#[test]
fn a_spinning_body_flies_the_ballistic_parabola() {
    // Thrown at 9 m/s on a 10 deg path, pitching at 2 rad/s about y (a principal axis: the
    // product of inertia is in x-z), so its body-axis velocity turns all the while: the
    // earth-frame path is still the parabola, to 1e-7 m at a 1e-10 tolerance.
    let bird = no_air(&seed_bird(4.0, 10.0));
    let (speed, path) = (9.0, 10f64.to_radians());
    let mut start = FlightState::thrown(50.0, speed, path, path);
    start.rate = Vector3::new(0.0, 2.0, 0.0);
    let run = bird.fly(start, 1.5, 1e-10).unwrap();
    for s in &run.samples {
        let t = s.time;
        let x = speed * path.cos() * t;
        let h = 50.0 + speed * path.sin() * t - 0.5 * STANDARD_GRAVITY * t * t;
        assert!(
            (s.distance - x).abs() < 1e-7 && (s.altitude - h).abs() < 1e-7,
            "t {t}"
        );
        let turned = UnitQuaternion::from_euler_angles(0.0, path + 2.0 * t, 0.0);
        assert!(s.state.attitude.angle_to(&turned) < 1e-7, "t {t}");
    }
}

#[test]
fn torque_free_tumbling_keeps_energy_and_angular_momentum() {
    let mut bird = no_air(&seed_bird(4.0, 10.0));
    bird.switches.gravity = false;
    let mut start = at_rest(10.0);
    start.rate = Vector3::new(3.0, 1.0, 2.0);
    start.velocity = Vector3::new(1.0, -0.5, 0.2);
    let (m, inertia) = (bird.airframe.mass, bird.airframe.inertia);
    let energy = start.kinetic_energy(m, &inertia);
    let momentum = start.angular_momentum(&inertia);
    let run = bird.fly(start, 5.0, 1e-10).unwrap();
    let mut worst = (0.0f64, 0.0f64);
    for s in &run.samples {
        let e = s.state.kinetic_energy(m, &inertia);
        let l = s.state.angular_momentum(&inertia);
        worst.0 = worst.0.max((e / energy - 1.0).abs());
        worst.1 = worst.1.max((l - momentum).norm() / momentum.norm());
    }
    // The body turns about all three axes (the intermediate axis is y here, unstable).
    let last = run.samples.last().unwrap();
    assert!(last.state.rate.x.abs() > 0.1 && last.state.rate.z.abs() > 0.1);
    assert!(worst.0 < 1e-8 && worst.1 < 1e-8, "{worst:?}");
}

#[test]
fn strip_velocities_are_the_rates_of_their_points() {
    // The flap and pitch velocity of every quarter chord, against a central difference of
    // its position (step 1e-6 s, error about 1e-10 m/s).
    let bird = seed_bird(6.0, 0.0);
    let points = |t: f64| {
        let mut v = Vec::new();
        bird.for_each_strip(t, |_, point, own, _, _| v.push((point, own)));
        v
    };
    for t in [0.05, 0.4, 1.3] {
        let h = 1e-6;
        let (before, now, after) = (points(t - h), points(t), points(t + h));
        for ((b, n), a) in before.iter().zip(&now).zip(&after) {
            let fd = (a.0 - b.0) / (2.0 * h);
            assert!((fd - n.1).norm() < 1e-7, "t {t}: {fd:?} vs {:?}", n.1);
        }
    }
}

#[test]
fn the_seed_beat_flaps_between_its_limits() {
    let bird = seed_bird(4.0, 0.0);
    let mut beat = bird.beat.clone();
    beat.mask_rate = 0.0;
    let (mut low, mut high) = (f64::INFINITY, f64::NEG_INFINITY);
    for k in 0..4000 {
        let g = beat.angles(k as f64 / 16000.0)[0];
        low = low.min(g);
        high = high.max(g);
    }
    assert!((high.to_degrees() - 55.34).abs() < 1e-6 && (low.to_degrees() + 6.2).abs() < 1e-6);
    // The masked angles' rates against central differences.
    let h = 1e-6;
    for t in [0.1, 0.7, 2.2] {
        let (a, b, n) = (
            bird.beat.angles(t + h),
            bird.beat.angles(t - h),
            bird.beat.angles(t),
        );
        assert!(((a[0] - b[0]) / (2.0 * h) - n[1]).abs() < 1e-6);
        assert!(((a[2] - b[2]) / (2.0 * h) - n[3]).abs() < 1e-6);
    }
}

#[test]
fn a_glide_with_the_wings_held_matches_the_polar() {
    // Wings held flat (no flap, no pitch), so every strip meets the air at the body's angle
    // of attack alpha and the tail at alpha - delta_e. In a steady glide the path angle is
    // -atan(D/L) and |(L, D)| is the weight, with L and D from the plate's formulas and the
    // areas alone: an equilibrium the simulation must reach by itself.
    let mut bird = seed_bird(0.0, 5.0);
    bird.beat.flap = FlapLaw::Sinusoid {
        amplitude: 0.0,
        offset: 0.0,
    };
    bird.beat.pitch.amplitude = 0.0;
    bird.beat.mask_rate = 0.0;
    let run = bird
        .fly(
            FlightState::thrown(400.0, 9.0, -5f64.to_radians(), 0.0),
            60.0,
            1e-9,
        )
        .unwrap();
    let last = run.samples.last().unwrap();
    let alpha = last.alpha;
    let plate = |a: f64| {
        let (s, c) = a.sin_cos();
        (1.2 * 2.0 * s * c, 2.0 * s * s + 0.02 * c * c)
    };
    let wings = 2.0 * bird.airframe.strip_area();
    let tail = bird.airframe.tail_area;
    let (cw, ct) = (plate(alpha), plate(alpha - 5f64.to_radians()));
    let (lift, drag) = (wings * cw.0 + tail * ct.0, wings * cw.1 + tail * ct.1);
    let glide = -(drag / lift).atan();
    let speed = (2.0 * bird.airframe.mass * STANDARD_GRAVITY / (1.25 * lift.hypot(drag))).sqrt();
    assert!(
        (last.path_angle - glide).abs() < 1e-5,
        "path {} deg vs polar {} deg",
        last.path_angle.to_degrees(),
        glide.to_degrees()
    );
    assert!(
        (last.speed - speed).abs() < 1e-4,
        "{} vs {speed}",
        last.speed
    );
    // The strips' area is the ellipse's within the midpoint rule's error.
    assert!((bird.airframe.strip_area() / bird.airframe.wing_area() - 1.0).abs() < 2e-3);
}

fn seed_bounds() -> TrimBounds {
    TrimBounds {
        frequency: (0.0, 12.0),
        tail_elevation: (-40f64.to_radians(), 70f64.to_radians()),
        pitch: (-45f64.to_radians(), 45f64.to_radians()),
    }
}

#[test]
fn the_trim_zeroes_the_beat_averaged_loads() {
    let bird = seed_bird(4.0, 10.0);
    let trim = bird.trim(9.0, &seed_bounds()).unwrap();
    assert!(
        trim.residual.iter().all(|r| r.abs() < TRIM_TOLERANCE),
        "{:?}",
        trim.residual
    );
    // The same point averaged on 4 times as many samples: the quadrature has converged, to
    // 1e-9 m/s^2.
    let x = Vector3::new(
        trim.frequency_hz,
        trim.tail_elevation_deg.to_radians(),
        trim.pitch_deg.to_radians(),
    );
    let fine = bird.with_frequency(x[0]).with_tail_elevation(x[1]);
    let v = Vector3::new(9.0 * x[2].cos(), 0.0, 9.0 * x[2].sin());
    let l = fine.mean_loads(&v, &Vector3::zeros(), 192);
    let g = STANDARD_GRAVITY;
    let m = bird.airframe.mass;
    assert!((l.force().x / m - g * x[2].sin()).abs() < 1e-9);
    assert!((l.force().z / m + g * x[2].cos()).abs() < 1e-9);
    assert!((l.moment().y / (m * 0.32)).abs() < 1e-9);
}

#[test]
fn the_phugoid_of_the_linearisation_is_the_flown_one() {
    // From the trim, 0.5 m/s faster and without the start mask: the beat-averaged airspeed
    // oscillates at the linearised phugoid's period. Averaging over a beat of 5.8 Hz against
    // a mode of 0.26 Hz: agreement to 3 %.
    let bird = seed_bird(4.0, 10.0);
    let trim = bird.trim(9.0, &seed_bounds()).unwrap();
    let mut flown = bird
        .with_frequency(trim.frequency_hz)
        .with_tail_elevation(trim.tail_elevation_deg.to_radians());
    flown.beat.mask_rate = 0.0;
    let theta = trim.pitch_deg.to_radians();
    let start = FlightState::thrown(200.0, 9.5, 0.0, theta);
    let run = flown.fly(start, 24.0, 1e-8).unwrap();
    let beat = SAMPLES_PER_BEAT as usize;
    let smooth: Vec<(f64, f64)> = run
        .samples
        .windows(beat)
        .map(|w| {
            let mid = &w[beat / 2];
            (
                mid.time,
                w.iter().map(|s| s.speed).sum::<f64>() / beat as f64,
            )
        })
        .collect();
    let mean = smooth.iter().map(|s| s.1).sum::<f64>() / smooth.len() as f64;
    let mut ups = Vec::new();
    for w in smooth.windows(2) {
        let (a, b) = (w[0].1 - mean, w[1].1 - mean);
        if a < 0.0 && b >= 0.0 {
            ups.push(w[0].0 + (w[1].0 - w[0].0) * (-a / (b - a)));
        }
    }
    assert!(ups.len() >= 4, "{ups:?}");
    let flown_period = (ups[ups.len() - 1] - ups[1]) / (ups.len() - 2) as f64;
    let phugoid = trim.modes.iter().find(|m| m.name == "phugoid").unwrap();
    let linear = phugoid.period_s.unwrap();
    assert!(
        (flown_period / linear - 1.0).abs() < 0.03,
        "flown {flown_period} s, linearised {linear} s"
    );
}

fn sample(time: f64, distance: f64, altitude: f64, pitch: f64) -> FlightSample {
    FlightSample {
        time,
        distance,
        lateral: 0.0,
        altitude,
        speed: 9.0,
        climb_rate: 0.0,
        path_angle: 0.0,
        alpha: 0.0,
        sideslip: 0.0,
        roll: 0.0,
        pitch,
        yaw: 0.0,
        upside_down: false,
        flap: 0.0,
        tip_pitch: 0.0,
        loads: Loads::default(),
        state: at_rest(altitude),
    }
}

/// A run along a straight path at `path_deg` whose pitch swings `swing_deg`.
fn straight_run(path_deg: f64, swing_deg: f64) -> FlightRun {
    let slope = path_deg.to_radians().tan();
    let samples = (0..=100)
        .map(|k| {
            let t = 0.1 * k as f64;
            let pitch = 0.5 * swing_deg.to_radians() * (if k % 2 == 0 { 1.0 } else { -1.0 });
            sample(t, 9.0 * t, 100.0 + 9.0 * t * slope, pitch)
        })
        .collect();
    FlightRun {
        samples,
        ground_contact: None,
        final_state: at_rest(100.0),
    }
}

#[test]
fn each_class_has_its_threshold() {
    let rules = OutcomeRules {
        judge_window: 4.0,
        max_pitch_swing: 30f64.to_radians(),
        crash_path_angle: 45f64.to_radians(),
        climb_rate: 0.5,
    };
    let class = |run: &FlightRun| classify(run, &rules).outcome;
    // The climb rate: 9 m/s along 3.5 deg is 0.55 m/s, along 2.9 deg 0.456 m/s.
    assert_eq!(class(&straight_run(3.5, 0.0)), Outcome::Climb);
    assert_eq!(class(&straight_run(2.9, 0.0)), Outcome::Glide);
    // The dive: 44.9 deg glides, 45.1 deg crashes.
    assert_eq!(class(&straight_run(-44.9, 0.0)), Outcome::Glide);
    assert_eq!(class(&straight_run(-45.1, 0.0)), Outcome::Crash);
    // The pitch swing: 29.9 deg is not an oscillation, 30.1 deg is.
    assert_eq!(class(&straight_run(0.0, 29.9)), Outcome::Glide);
    assert_eq!(class(&straight_run(0.0, 30.1)), Outcome::PitchOscillation);
    // The swing counts only in the judged window.
    let mut early = straight_run(0.0, 0.0);
    early.samples[10].pitch = 1.0;
    assert_eq!(class(&early), Outcome::Glide);
    // Ground contact crashes; a flip anywhere outranks everything.
    let mut landed = straight_run(0.0, 0.0);
    landed.ground_contact = Some(9.9);
    assert_eq!(class(&landed), Outcome::Crash);
    let mut flipped = straight_run(0.0, 40.0);
    flipped.ground_contact = Some(9.9);
    flipped.samples[3].upside_down = true;
    assert_eq!(class(&flipped), Outcome::Flip);
}

#[test]
fn the_seed_plate_is_the_project_thin_plate() {
    let seed = FlightCoefficients::Plate {
        lift_max: 1.2,
        drag_90: 2.0,
        drag_0: 0.2,
    };
    let project = FlightCoefficients::Model(CoefficientModel::ThinPlate);
    for k in -180..=180 {
        let a = (k as f64 + 0.37).to_radians();
        let (p, q) = (seed.at(a), project.at(a));
        assert!(
            (p.0 - q.0).abs() < 1e-12 && (p.1 - q.1).abs() < 1e-12,
            "{k}"
        );
    }
}

#[test]
fn bad_bodies_are_refused() {
    let mut airframe = seed_bird(4.0, 0.0).airframe;
    airframe.inertia[(0, 0)] = -0.01;
    assert!(inertia_problem(&airframe.inertia)
        .unwrap()
        .contains("positive definite"));
    airframe.inertia = Matrix3::from_diagonal(&Vector3::new(0.01, 0.01, 0.05));
    assert!(inertia_problem(&airframe.inertia)
        .unwrap()
        .contains("triangle"));
    airframe.inertia = Matrix3::from_diagonal(&Vector3::new(0.01, 0.02, 0.03));
    assert!(inertia_problem(&airframe.inertia).is_none());
}

#[test]
fn the_conventions_point_the_right_way() {
    // Flap up lifts the right tip (z down) and the left tip alike.
    let mut bird = seed_bird(0.0, 10.0);
    bird.beat.mask_rate = 0.0;
    bird.beat.flap = FlapLaw::Sinusoid {
        amplitude: 0.0,
        offset: 0.5,
    };
    let mut tips = Vec::new();
    bird.for_each_strip(0.0, |_, point, _, _, _| tips.push(point));
    let (right, left) = (tips[50], tips[101]);
    assert!(right.y > 0.4 && left.y < -0.4 && right.z < -0.2 && (left.z - right.z).abs() < 1e-12);
    // A positive tail elevation raises the trailing edge: a nose-up moment at zero incidence.
    let v = Vector3::new(9.0, 0.0, 0.0);
    let tail = bird.loads(0.0, &v, &Vector3::zeros());
    assert!(tail.tail_moment.y > 0.0 && tail.tail_force.z > 0.0);
    // Pitching nose up is damped, and a rise in angle of attack pitches the nose down.
    let flat = seed_bird(4.0, 10.0);
    let m = |w: f64, q: f64| {
        flat.mean_loads(&Vector3::new(9.0, 0.0, w), &Vector3::new(0.0, q, 0.0), 48)
            .moment()
            .y
    };
    assert!(m(0.5, 0.0) < m(0.0, 0.0) && m(0.0, 0.5) < m(0.0, 0.0));
}

#[test]
fn modes_pair_conjugates_before_real_roots() {
    // A short period of two real roots and an oscillating phugoid: the conjugates stay
    // together whatever their modulus.
    let p = super::trim::pairs(vec![[-20.0, 0.0], [-0.1, 1.5], [-1.0, 0.0], [-0.1, -1.5]]);
    assert_eq!(p[0], ([-20.0, 0.0], [-1.0, 0.0]));
    assert_eq!(p[1], ([-0.1, 1.5], [-0.1, -1.5]));
}
