use super::*;
use crate::linkage::Vec2;

/// A crank-rocker (20 / 50 / 40 / 55 mm: s + l = 75 <= 90).
const KNOWN: Lengths = Lengths {
    crank: 0.020,
    coupler: 0.050,
    rocker: 0.040,
    ground: 0.055,
};

/// Rocker angle O4 -> B of the known four-bar at crank angle `phi`, from the project's solver.
fn known_output(phi: f64, circuit: Circuit) -> f64 {
    let linkage = FourBar::new(
        KNOWN.crank,
        KNOWN.coupler,
        KNOWN.rocker,
        KNOWN.ground,
        0.0,
        circuit,
    )
    .mechanism()
    .unwrap();
    let mut x = vec![Vec2::zeros(); linkage.mechanism.point_count()];
    linkage.mechanism.solve_positions(phi, &mut x).unwrap();
    angle_of(&(x[linkage.b.0] - x[linkage.o4.0]))
}

fn known_points(count: usize, circuit: Circuit) -> Vec<PrecisionPoint> {
    (0..count)
        .map(|i| {
            let input = (30.0 + 120.0 * i as f64 / (count - 1) as f64).to_radians();
            PrecisionPoint {
                input,
                output: known_output(input, circuit),
            }
        })
        .collect()
}

/// Expected coefficients of the known four-bar, by hand from the definitions.
fn known_k() -> [f64; 3] {
    let (a, b, c, d) = (KNOWN.crank, KNOWN.coupler, KNOWN.rocker, KNOWN.ground);
    // 55/20, 55/40, (400 - 2500 + 1600 + 3025) / (2 * 20 * 40) = 2525 / 1600.
    let k = [
        d / a,
        d / c,
        (a * a - b * b + c * c + d * d) / (2.0 * a * c),
    ];
    assert!((k[0] - 2.75).abs() < 1e-15 && (k[1] - 1.375).abs() < 1e-15);
    assert!((k[2] - 2525.0 / 1600.0).abs() < 1e-12);
    k
}

#[test]
fn pairs_from_a_known_four_bar_recover_it() {
    for circuit in [Circuit::Open, Circuit::Crossed] {
        let points = known_points(7, circuit);
        let s = synthesize(&points, &CoefficientBounds::UNBOUNDED, KNOWN.ground).unwrap();
        for (got, want) in s.fit.k.iter().zip(known_k()) {
            assert!((got - want).abs() < 1e-9, "{circuit:?}: {got} vs {want}");
        }
        assert!(s.fit.residuals.iter().all(|r| r.abs() < 1e-12));
        assert_eq!(s.circuit, circuit);
        let l = s.lengths;
        for (got, want) in [
            (l.crank, KNOWN.crank),
            (l.coupler, KNOWN.coupler),
            (l.rocker, KNOWN.rocker),
        ] {
            assert!((got - want).abs() < 1e-9 * want, "{got} vs {want}");
        }
        let curve = s
            .structural_error(|phi| known_output(phi, circuit), 0.5, 2.7, 200)
            .unwrap();
        for sample in curve {
            assert!(sample.error().unwrap().abs() < 1e-9, "{sample:?}");
        }
    }
}

#[test]
fn a_coefficient_pinned_by_equal_bounds_is_held() {
    // K3 held at 1.5 (the known four-bar has 2525 / 1600): K1 and K2 by least squares.
    let points = known_points(7, Circuit::Open);
    let bounds = CoefficientBounds {
        k3: Interval::new(1.5, 1.5),
        ..CoefficientBounds::UNBOUNDED
    };
    let f = fit(&points, &bounds).unwrap();
    assert_eq!(f.active, [false, false, true]);
    assert_eq!(f.k[2], 1.5);
    // Normal equations in (K1, K2) for the target w - 1.5, columns u = cos psi, -v = -cos phi.
    let (mut suu, mut suv, mut svv, mut sut, mut svt) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for p in &points {
        let (u, v) = (p.output.cos(), -p.input.cos());
        let t = (p.input - p.output).cos() - 1.5;
        suu += u * u;
        suv += u * v;
        svv += v * v;
        sut += u * t;
        svt += v * t;
    }
    let det = suu * svv - suv * suv;
    let k1 = (sut * svv - suv * svt) / det;
    let k2 = (suu * svt - suv * sut) / det;
    assert!(
        (f.k[0] - k1).abs() < 1e-10 && (f.k[1] - k2).abs() < 1e-10,
        "{:?}",
        f.k
    );
}

#[test]
fn loose_bounds_change_nothing() {
    let points = known_points(5, Circuit::Open);
    let bounds = CoefficientBounds::from_lengths(
        KNOWN.ground,
        Interval::new(0.01, 0.03),
        Interval::new(0.02, 0.06),
        Interval::new(0.0, 5.0),
    );
    let f = fit(&points, &bounds).unwrap();
    assert_eq!(f.active, [false; 3]);
    for (got, want) in f.k.iter().zip(known_k()) {
        assert!((got - want).abs() < 1e-9, "{got} vs {want}");
    }
}

/// Sum of squared Freudenstein residuals of `k` over `points`.
fn objective(points: &[PrecisionPoint], k: [f64; 3]) -> f64 {
    points
        .iter()
        .map(|p| {
            let r =
                k[0] * p.output.cos() - k[1] * p.input.cos() + k[2] - (p.input - p.output).cos();
            r * r
        })
        .sum()
}

/// Least squares in (K2, K3) with K1 held: the 2 x 2 normal equations by Cramer's rule.
fn best_with_k1(points: &[PrecisionPoint], k1: f64) -> [f64; 3] {
    // Residual = k1 u - K2 v + K3 - w with u = cos psi, v = cos phi, w = cos(phi - psi):
    // columns (-v, 1) against the target w - k1 u.
    let (mut svv, mut sv, mut n, mut svt, mut st) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for p in points {
        let (u, v, w) = (p.output.cos(), p.input.cos(), (p.input - p.output).cos());
        let t = w - k1 * u;
        svv += v * v;
        sv -= v;
        n += 1.0;
        svt -= v * t;
        st += t;
    }
    let det = svv * n - sv * sv;
    [k1, (svt * n - sv * st) / det, (svv * st - sv * svt) / det]
}

#[test]
fn an_active_bound_is_honoured_and_satisfies_kkt() {
    // The known crank is 20 mm; require at least 25 mm: K1 = d / a <= 55 / 25 = 2.2.
    let points = known_points(7, Circuit::Open);
    let bounds = CoefficientBounds::from_lengths(
        KNOWN.ground,
        Interval::new(0.025, 0.1),
        Interval::new(0.001, 1.0),
        Interval::ALL,
    );
    assert!((bounds.k1.max - 2.2).abs() < 1e-15);
    let s = synthesize(&points, &bounds, KNOWN.ground).unwrap();
    assert_eq!(s.fit.active, [true, false, false]);
    assert_eq!(s.fit.k[0], bounds.k1.max);
    assert!((s.lengths.crank - 0.025).abs() < 1e-15);
    // Stationary in the free coefficients...
    let reduced = best_with_k1(&points, bounds.k1.max);
    for j in 1..3 {
        assert!(
            (s.fit.k[j] - reduced[j]).abs() < 1e-10,
            "{:?} vs {reduced:?}",
            s.fit.k
        );
    }
    // ... and the objective falls as K1 rises through the bound (a non-negative multiplier).
    let h = 1e-6;
    let slope = (objective(&points, [bounds.k1.max + h, reduced[1], reduced[2]])
        - objective(&points, [bounds.k1.max - h, reduced[1], reduced[2]]))
        / (2.0 * h);
    assert!(slope < -1e-3, "slope {slope}");
    // A dense scan of the best objective over the feasible K1: least at the bound.
    let samples = 1001;
    let (lo, hi) = (bounds.k1.min, bounds.k1.max);
    let scan: Vec<f64> = (0..samples)
        .map(|i| {
            objective(
                &points,
                best_with_k1(&points, lo + (hi - lo) * i as f64 / (samples - 1) as f64),
            )
        })
        .collect();
    let best = scan.iter().copied().fold(f64::INFINITY, f64::min);
    assert_eq!(best, scan[samples - 1]);
    assert!((s.fit.residual_norm_squared() - best).abs() < 1e-12 * best.max(1e-12));
    // Clipping the unconstrained optimum onto the bound is worse.
    let clipped = [bounds.k1.max, known_k()[1], known_k()[2]];
    assert!(objective(&points, clipped) > 1.5 * best);
}

/// y = log10 x over 1 <= x <= 2 as a four-bar: crank from 90 deg over 60 deg, rocker from
/// -10 deg over 90 deg.
fn log10_generator(phi: f64) -> f64 {
    let x = 1.0 + (phi.to_degrees() - 90.0) / 60.0;
    (-10.0 + 90.0 * x.log10() / 2f64.log10()).to_radians()
}

#[test]
fn three_chebyshev_pairs_interpolate_exactly() {
    // Chebyshev spacing of three points over [1, 2]: 1.5 -/+ 0.5 cos 30 deg, and 1.5.
    let x = chebyshev_spacing(1.0, 2.0, 3);
    let half_root3 = 0.75f64.sqrt();
    for (got, want) in x
        .iter()
        .zip([1.5 - 0.5 * half_root3, 1.5, 1.5 + 0.5 * half_root3])
    {
        assert!((got - want).abs() < 1e-15, "{got} vs {want}");
    }
    let inputs = chebyshev_spacing(90f64.to_radians(), 150f64.to_radians(), 3);
    let points: Vec<PrecisionPoint> = inputs
        .iter()
        .map(|&phi| PrecisionPoint {
            input: phi,
            output: log10_generator(phi),
        })
        .collect();
    let s = synthesize(&points, &CoefficientBounds::UNBOUNDED, 1.0).unwrap();
    assert!(
        s.fit.residuals.iter().all(|r| r.abs() < 1e-13),
        "{:?}",
        s.fit.residuals
    );
    let direct = interpolate_three(&[points[0], points[1], points[2]]).unwrap();
    for (got, want) in s.fit.k.iter().zip(direct) {
        assert!((got - want).abs() < 1e-12 * want.abs(), "{got} vs {want}");
    }
    // The solved linkage passes through the precision points...
    let at_points = s
        .structural_error(log10_generator, inputs[0], inputs[2], 2)
        .unwrap();
    for sample in at_points {
        assert!(sample.error().unwrap().abs() < 1e-10, "{sample:?}");
    }
    let middle = s
        .structural_error(log10_generator, inputs[1], inputs[1] + 1.0, 2)
        .unwrap();
    assert!(middle[0].error().unwrap().abs() < 1e-10);
    // ... and the error changes sign at each of them.
    let (start, end) = (90f64.to_radians(), 150f64.to_radians());
    let curve = s
        .structural_error(log10_generator, start, end, 601)
        .unwrap();
    let errors: Vec<f64> = curve.iter().map(|c| c.error().unwrap()).collect();
    let crossings: Vec<f64> = (1..errors.len())
        .filter(|&i| errors[i - 1].signum() != errors[i].signum())
        .map(|i| curve[i].input)
        .collect();
    // Each precision point is a simple zero (one more, near 99 deg, comes free with this
    // linkage: nothing limits the error to three zeros).
    let step = (end - start) / 600.0;
    for p in &inputs {
        assert!(
            crossings.iter().any(|c| (c - p).abs() <= step),
            "{p} not among {crossings:?}"
        );
    }
    // The error is small where it is not zero: under 0.2 deg over the whole range.
    let worst = errors.iter().fold(0.0f64, |m, e| m.max(e.abs()));
    assert!(worst > 1e-4 && worst < 0.2f64.to_radians(), "{worst}");
}

#[test]
fn bad_input_is_an_error_not_a_panic() {
    let points = known_points(4, Circuit::Open);
    let unbounded = CoefficientBounds::UNBOUNDED;
    assert_eq!(
        fit(&points[..2], &unbounded),
        Err(SynthesisError::TooFewPoints(2))
    );
    let mut nan = points.clone();
    nan[1].output = f64::NAN;
    assert_eq!(fit(&nan, &unbounded), Err(SynthesisError::NotFinite(1)));
    let empty = CoefficientBounds {
        k2: Interval::new(1.0, 0.5),
        ..unbounded
    };
    assert_eq!(
        fit(&points, &empty).unwrap_err().to_string(),
        "bounds on K2: [1, 0.5] is empty or not a number"
    );
    let negative = CoefficientBounds {
        k1: Interval::new(-2.0, -1.0),
        ..unbounded
    };
    assert!(matches!(
        synthesize(&points, &negative, 0.055),
        Err(SynthesisError::NonPositiveLength {
            coefficient: "K1",
            ..
        })
    ));
    assert_eq!(
        synthesize(&points, &unbounded, 0.0),
        Err(SynthesisError::InvalidGround(0.0))
    );
    // K3 large enough makes b^2 = a^2 + c^2 + d^2 - 2 a c K3 negative.
    assert!(matches!(
        Lengths::from_coefficients([1.0, 1.0, 2.0], 1.0),
        Err(SynthesisError::ImaginaryCoupler(_))
    ));
    let s = synthesize(&points, &unbounded, KNOWN.ground).unwrap();
    assert_eq!(
        s.structural_error(|p| p, 0.0, f64::NAN, 10),
        Err(SynthesisError::InvalidRange)
    );
    assert_eq!(
        s.structural_error(|p| p, 0.0, 1.0, 1),
        Err(SynthesisError::InvalidRange)
    );
}
