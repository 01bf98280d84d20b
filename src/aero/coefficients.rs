//! Two-dimensional force-coefficient models of a flat wing strip: lift and drag coefficients
//! as functions of the strip's angle of attack, published for 0-90 degrees and extended here
//! to the whole circle.
//!
//! The models, in terms of the angle of attack α in the first quadrant [0°, 90°]:
//!
//! - [`CoefficientModel::Dickinson`]: the fits to a revolving fly wing (Dickinson, Lehmann &
//!   Sane 1999), C_L = 0.225 + 1.58 sin(2.13α − 7.20°), C_D = 1.92 − 1.55 cos(2.04α − 9.82°),
//!   the angles in degrees as published.
//! - [`CoefficientModel::ThinPlate`]: C_L = 1.2 sin 2α, C_D = 2 sin²α + 0.2 cos²α (seed 003
//!   §7.3: C_L,max = 1.2, C_D,90° = 2, C_D,0° = 0.2).
//! - [`CoefficientModel::RoboFlapper`]: seed 004 §3.2 writes C_L = 1.8 sin 2φ and
//!   C_D = 1.9 − 1.5 cos 2(π/2 − φ) in its pitch angle φ, which is measured from the normal of
//!   the stroke plane: φ = π/2 − α. In α this is C_L = 1.8 sin 2α, C_D = 1.9 − 1.5 cos 2α
//!   (C_D = 0.4 at 0°, 3.4 at 90°, as a revolving-wing drag curve should be).
//!
//! Extension beyond the first quadrant. The strip is treated as a flat plate that is the same
//! seen from either face and from either edge: with α_e the acute angle between the flow and
//! the chord line (α_e = |α| for |α| <= 90°, 180° − |α| beyond), C_D(α) = C_D(α_e) and
//! C_L(α) = sign(sin 2α) · C_L(α_e). So lift is odd in α, drag is even, and both repeat every
//! 180° (flow arriving at the trailing edge acts as on a plate whose edges are swapped). For
//! the thin plate and the RoboFlapper this reproduces their formulas at every angle. The
//! Dickinson lift fit does not vanish at 0° (0.027) or at 90° (0.101), so its odd extension
//! jumps there; at 0° and ±90° (and within 1e-12 rad of them, so that rounding does not
//! choose a side) the value is the mean of the two sides, zero.

use serde::{Deserialize, Serialize};
use std::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI};
use std::sync::OnceLock;

/// Which lift and drag coefficient model a strip uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum CoefficientModel {
    /// Dickinson et al. 1999 revolving-wing fits (seed 002 eq. 2, seed 000 §3.1).
    Dickinson,
    /// Thin-plate coefficients of seed 003 §7.3.
    ThinPlate,
    /// The RoboFlapper coefficients of seed 004 §3.2.
    RoboFlapper,
}

impl CoefficientModel {
    /// The model's name as a file writes it (`thin_plate`).
    pub fn name(self) -> &'static str {
        match self {
            CoefficientModel::Dickinson => "dickinson",
            CoefficientModel::ThinPlate => "thin_plate",
            CoefficientModel::RoboFlapper => "robo_flapper",
        }
    }

    /// (C_L, C_D) at angle of attack `alpha` (radians, any value), extended from the first
    /// quadrant as the module documentation describes.
    pub fn coefficients(self, alpha: f64) -> (f64, f64) {
        // Onto (-pi, pi] (angles already there are kept bit for bit).
        let a = if alpha > -PI && alpha <= PI {
            alpha
        } else {
            let r = alpha.rem_euclid(2.0 * PI);
            if r > PI {
                r - 2.0 * PI
            } else {
                r
            }
        };
        let magnitude = a.abs();
        let (acute, sign) = if magnitude <= FRAC_PI_2 {
            (magnitude, a.signum())
        } else {
            (PI - magnitude, -a.signum())
        };
        // At (or within rounding of) a jump of the extended lift curve, its mean: zero.
        let near_jump = acute <= JUMP_BAND || FRAC_PI_2 - acute <= JUMP_BAND;
        let sign = if near_jump { 0.0 } else { sign };
        let (lift, drag) = self.first_quadrant(acute);
        (sign * lift, drag)
    }

    /// (C_L, C_D) as published, for `alpha` in [0, π/2] (radians).
    pub fn first_quadrant(self, alpha: f64) -> (f64, f64) {
        match self {
            CoefficientModel::Dickinson => (
                0.225 + 1.58 * (2.13 * alpha - 7.20f64.to_radians()).sin(),
                1.92 - 1.55 * (2.04 * alpha - 9.82f64.to_radians()).cos(),
            ),
            CoefficientModel::ThinPlate => {
                let (s, c) = alpha.sin_cos();
                (1.2 * (2.0 * alpha).sin(), 2.0 * s * s + 0.2 * c * c)
            }
            CoefficientModel::RoboFlapper => {
                // In the seed's pitch angle phi = pi/2 - alpha.
                let phi = FRAC_PI_2 - alpha;
                (
                    1.8 * (2.0 * phi).sin(),
                    1.9 - 1.5 * (2.0 * (FRAC_PI_2 - phi)).cos(),
                )
            }
        }
    }

    /// (C_L, C_D) for a flow whose components along and across the chord are `along` and
    /// `across` (any signs): what [`coefficients`](Self::coefficients) gives at the flow's
    /// angle `atan2(across, along)`, without forming the angle.
    pub(crate) fn of_components(self, along: f64, across: f64) -> (f64, f64) {
        let speed = (along * along + across * across).sqrt();
        let (a, c) = (along.abs(), across.abs());
        let (lift, drag) = match self.component_evaluator() {
            ComponentCoefficients::Dickinson(f) => f.first_quadrant::<Separate>(a, c, speed),
            ComponentCoefficients::ThinPlate(f) => f.first_quadrant::<Separate>(a, c, speed),
            ComponentCoefficients::RoboFlapper(f) => f.first_quadrant::<Separate>(a, c, speed),
        };
        (lift_sign(along, across, speed) * lift, drag)
    }

    /// The evaluator that works from the flow's components along and across the chord
    /// instead of from the angle itself (see [`FromComponents`]).
    pub(crate) fn component_evaluator(self) -> ComponentCoefficients {
        match self {
            CoefficientModel::Dickinson => ComponentCoefficients::Dickinson(dickinson_fit()),
            CoefficientModel::ThinPlate => ComponentCoefficients::ThinPlate(ThinPlate),
            CoefficientModel::RoboFlapper => ComponentCoefficients::RoboFlapper(RoboFlapper),
        }
    }
}

/// Half-width (rad) of the band around 0 and ±90° within which the extended lift curve takes
/// the mean of its two sides: rounding must not decide which side of a jump a strip is on.
pub(crate) const JUMP_BAND: f64 = 1e-12;

/// The sign of sin 2α for the flow components along and across the chord (+1, −1, or 0
/// within [`JUMP_BAND`] of a jump of the extended lift curve).
#[inline(always)]
pub(crate) fn lift_sign(along: f64, across: f64, speed: f64) -> f64 {
    let band = JUMP_BAND * speed;
    let sign = along.signum() * across.signum();
    if along.abs() <= band || across.abs() <= band {
        0.0
    } else {
        sign
    }
}

/// Degree of the Dickinson polynomials in the half-angle variable (see [`DickinsonFit`]).
pub(crate) const DICKINSON_DEGREE: usize = 18;

/// The Dickinson fits as polynomials in x = tan((α_e − π/4)/2) / tan(π/8), which maps the
/// first quadrant onto [−1, 1] and is one division away from the flow components. Both fits
/// are analytic in x well beyond the interval (the nearest singularities, those of
/// α = π/4 + 2 atan(x tan(π/8)), lie at x = ±i / tan(π/8)), so Chebyshev interpolation
/// converges geometrically, by a factor of about 5 per degree: degree 18 leaves an error
/// below 2e-11 in either coefficient (checked in the tests against the published formula).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct DickinsonFit {
    /// Monomial coefficients in x, lowest power first.
    pub lift: [f64; DICKINSON_DEGREE + 1],
    pub drag: [f64; DICKINSON_DEGREE + 1],
}

/// tan(π/8) = √2 − 1.
pub(crate) const TAN_PI_8: f64 = std::f64::consts::SQRT_2 - 1.0;

fn dickinson_fit() -> &'static DickinsonFit {
    static FIT: OnceLock<DickinsonFit> = OnceLock::new();
    FIT.get_or_init(|| {
        let alpha_of = |x: f64| FRAC_PI_4 + 2.0 * (x * TAN_PI_8).atan();
        let model = CoefficientModel::Dickinson;
        DickinsonFit {
            lift: chebyshev_monomials(|x| model.first_quadrant(alpha_of(x)).0),
            drag: chebyshev_monomials(|x| model.first_quadrant(alpha_of(x)).1),
        }
    })
}

/// Monomial coefficients (lowest power first) of the degree-`DICKINSON_DEGREE` polynomial
/// interpolating `f` at the Chebyshev points of [−1, 1].
fn chebyshev_monomials(f: impl Fn(f64) -> f64) -> [f64; DICKINSON_DEGREE + 1] {
    const N: usize = DICKINSON_DEGREE + 1;
    let node = |k: usize| (PI * (k as f64 + 0.5) / N as f64).cos();
    let values: Vec<f64> = (0..N).map(|k| f(node(k))).collect();
    // Chebyshev coefficients by the discrete orthogonality of T_j at the nodes.
    let mut chebyshev = [0.0; N];
    for (j, cj) in chebyshev.iter_mut().enumerate() {
        let sum: f64 = values
            .iter()
            .enumerate()
            .map(|(k, v)| v * (PI * j as f64 * (k as f64 + 0.5) / N as f64).cos())
            .sum();
        *cj = sum * if j == 0 { 1.0 } else { 2.0 } / N as f64;
    }
    // Sum c_j T_j in the monomial basis.
    let mut monomial = [0.0; N];
    let mut previous = [0.0; N]; // T_{j-1}
    let mut current = [0.0; N]; // T_j
    current[0] = 1.0;
    for (j, cj) in chebyshev.iter().enumerate() {
        for (m, t) in monomial.iter_mut().zip(&current) {
            *m += cj * t;
        }
        if j + 1 < N {
            let mut next = [0.0; N];
            // T_1 = x; beyond, T_{j+1} = 2x T_j − T_{j−1}.
            let factor = if j == 0 { 1.0 } else { 2.0 };
            for i in 1..N {
                next[i] = factor * current[i - 1];
            }
            for (n, p) in next.iter_mut().zip(&previous) {
                *n -= p;
            }
            previous = current;
            current = next;
        }
    }
    monomial
}

/// A coefficient model evaluated from the flow relative to a strip, written as its
/// components along the chord, `along = |w| cos α_e >= 0`, and across it,
/// `across = |w| sin α_e >= 0`, with `speed = |w|`: no angle and no trigonometric call.
/// The thin plate and the RoboFlapper are exact in these components (sin 2α, cos 2α, sin²α
/// are quadratic forms over |w|²); the Dickinson fits are the polynomials of [`DickinsonFit`].
pub(crate) trait FromComponents: Copy {
    /// First-quadrant (C_L, C_D) at the acute angle whose cosine and sine are
    /// `along / speed` and `across / speed`. A zero speed gives the values at α_e = 0.
    fn first_quadrant<A: Arithmetic>(self, along: f64, across: f64, speed: f64) -> (f64, f64);
}

/// How a multiply-add a·b + c is computed: fused (one rounding; one instruction where the
/// CPU has FMA) or as a multiply and an add.
pub(crate) trait Arithmetic: Copy {
    fn mul_add(a: f64, b: f64, c: f64) -> f64;
}

/// a·b + c rounded once.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Fused;

/// a·b, rounded, plus c, rounded.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Separate;

impl Arithmetic for Fused {
    #[inline(always)]
    fn mul_add(a: f64, b: f64, c: f64) -> f64 {
        a.mul_add(b, c)
    }
}

impl Arithmetic for Separate {
    #[inline(always)]
    fn mul_add(a: f64, b: f64, c: f64) -> f64 {
        a * b + c
    }
}

/// The component evaluator of each model, for a caller to match once and then run code
/// specialised to it.
#[derive(Debug, Clone, Copy)]
pub(crate) enum ComponentCoefficients {
    Dickinson(&'static DickinsonFit),
    ThinPlate(ThinPlate),
    RoboFlapper(RoboFlapper),
}

#[derive(Debug, Clone, Copy)]
pub(crate) struct ThinPlate;

#[derive(Debug, Clone, Copy)]
pub(crate) struct RoboFlapper;

impl FromComponents for &DickinsonFit {
    #[inline(always)]
    fn first_quadrant<A: Arithmetic>(self, along: f64, across: f64, speed: f64) -> (f64, f64) {
        // Rotated by -pi/4, (along', across') / speed is (cos, sin) of alpha_e - pi/4, whose
        // half-angle tangent is across' / (speed + along'). along' >= 0 since along and
        // across are, so the denominator vanishes only at zero speed.
        let along_r = (along + across) * std::f64::consts::FRAC_1_SQRT_2;
        let across_r = (across - along) * std::f64::consts::FRAC_1_SQRT_2;
        let denominator = (speed + along_r) * TAN_PI_8;
        let ratio = across_r / denominator;
        let x = if denominator > 0.0 { ratio } else { -1.0 };
        (
            polynomial::<A>(&self.lift, x),
            polynomial::<A>(&self.drag, x),
        )
    }
}

impl FromComponents for ThinPlate {
    #[inline(always)]
    fn first_quadrant<A: Arithmetic>(self, along: f64, across: f64, speed: f64) -> (f64, f64) {
        let inv = inverse_square(speed);
        let drag = if speed > 0.0 {
            (2.0 * across * across + 0.2 * along * along) * inv
        } else {
            0.2
        };
        (2.4 * along * across * inv, drag)
    }
}

impl FromComponents for RoboFlapper {
    #[inline(always)]
    fn first_quadrant<A: Arithmetic>(self, along: f64, across: f64, speed: f64) -> (f64, f64) {
        let inv = inverse_square(speed);
        let cos2 = if speed > 0.0 {
            (along * along - across * across) * inv
        } else {
            1.0
        };
        (3.6 * along * across * inv, 1.9 - 1.5 * cos2)
    }
}

#[inline(always)]
fn inverse_square(speed: f64) -> f64 {
    if speed > 0.0 {
        1.0 / (speed * speed)
    } else {
        0.0
    }
}

/// Σ c_i x^i by Estrin's scheme: pairs c_2i + c_2i+1 x, then pairs of those with x², x⁴,
/// x⁸ and x¹⁶. The same work as Horner's rule but a dependency chain of five multiply-adds
/// instead of eighteen.
#[inline(always)]
fn polynomial<A: Arithmetic>(c: &[f64; DICKINSON_DEGREE + 1], x: f64) -> f64 {
    const _: () = assert!(DICKINSON_DEGREE == 18);
    let f = A::mul_add;
    let x2 = x * x;
    let x4 = x2 * x2;
    let x8 = x4 * x4;
    let x16 = x8 * x8;
    let p = |i: usize| f(c[2 * i + 1], x, c[2 * i]);
    let q0 = f(p(1), x2, p(0));
    let q1 = f(p(3), x2, p(2));
    let q2 = f(p(5), x2, p(4));
    let q3 = f(p(7), x2, p(6));
    let q4 = f(c[18], x2, p(8));
    let r0 = f(q1, x4, q0);
    let r1 = f(q3, x4, q2);
    let s0 = f(r1, x8, r0);
    f(q4, x16, s0)
}

#[cfg(test)]
mod tests {
    use super::*;

    const MODELS: [CoefficientModel; 3] = [
        CoefficientModel::Dickinson,
        CoefficientModel::ThinPlate,
        CoefficientModel::RoboFlapper,
    ];

    fn deg(d: f64) -> f64 {
        d.to_radians()
    }

    #[test]
    fn first_quadrant_values_match_the_published_formulas() {
        // Hand-evaluated in degrees, as the fits are written.
        for a_deg in [0.0f64, 10.0, 25.0, 45.0, 60.0, 90.0] {
            let (l, d) = CoefficientModel::Dickinson.first_quadrant(deg(a_deg));
            let l_ref = 0.225 + 1.58 * deg(2.13 * a_deg - 7.20).sin();
            let d_ref = 1.92 - 1.55 * deg(2.04 * a_deg - 9.82).cos();
            assert!((l - l_ref).abs() < 1e-15 && (d - d_ref).abs() < 1e-15);
        }
        // Landmarks: thin-plate C_L,max 1.2 at 45 degrees, C_D 0.2 and 2 at 0 and 90.
        let (l, d) = CoefficientModel::ThinPlate.first_quadrant(deg(45.0));
        assert!((l - 1.2).abs() < 1e-15 && (d - 1.1).abs() < 1e-15);
        let (_, d0) = CoefficientModel::ThinPlate.first_quadrant(0.0);
        let (_, d90) = CoefficientModel::ThinPlate.first_quadrant(deg(90.0));
        assert!((d0 - 0.2).abs() < 1e-15 && (d90 - 2.0).abs() < 1e-15);
        // RoboFlapper in alpha: C_D 0.4 at 0, 3.4 at 90; C_L 1.8 at 45.
        let (l, _) = CoefficientModel::RoboFlapper.first_quadrant(deg(45.0));
        let (_, d0) = CoefficientModel::RoboFlapper.first_quadrant(0.0);
        let (_, d90) = CoefficientModel::RoboFlapper.first_quadrant(deg(90.0));
        assert!((l - 1.8).abs() < 1e-15);
        assert!((d0 - 0.4).abs() < 1e-15 && (d90 - 3.4).abs() < 1e-15);
    }

    #[test]
    fn extension_is_odd_in_lift_even_in_drag_and_repeats_every_half_turn() {
        for model in MODELS {
            for k in 1..180 {
                let a = deg(k as f64 - 0.37);
                let (l, d) = model.coefficients(a);
                let (ln, dn) = model.coefficients(-a);
                let (lp, dp) = model.coefficients(a + PI);
                let (lr, dr) = model.coefficients(PI - a);
                assert!((l + ln).abs() < 1e-14 && (d - dn).abs() < 1e-14);
                assert!((l - lp).abs() < 1e-13 && (d - dp).abs() < 1e-13);
                // Flow from the trailing edge: the mirror about 90 degrees.
                assert!((l + lr).abs() < 1e-13 && (d - dr).abs() < 1e-13);
            }
        }
    }

    #[test]
    fn thin_plate_and_roboflapper_formulas_hold_on_the_whole_circle() {
        for k in -720..=720 {
            let a = deg(0.5 * k as f64 + 0.13);
            let (l, d) = CoefficientModel::ThinPlate.coefficients(a);
            assert!((l - 1.2 * (2.0 * a).sin()).abs() < 1e-13);
            assert!((d - (2.0 * a.sin().powi(2) + 0.2 * a.cos().powi(2))).abs() < 1e-13);
            let (l, d) = CoefficientModel::RoboFlapper.coefficients(a);
            assert!((l - 1.8 * (2.0 * a).sin()).abs() < 1e-13);
            assert!((d - (1.9 - 1.5 * (2.0 * a).cos())).abs() < 1e-13);
        }
    }

    /// To the component evaluators' own precision (the Dickinson polynomials: 2e-11).
    #[test]
    fn components_give_the_angles_coefficients_all_round() {
        for model in [
            CoefficientModel::Dickinson,
            CoefficientModel::ThinPlate,
            CoefficientModel::RoboFlapper,
        ] {
            for k in 0..3600 {
                let a = -PI + 0.3 + (2.0 * PI) * k as f64 / 3600.0;
                let (along, across) = (2.7 * a.cos(), 2.7 * a.sin());
                let (l, d) = model.of_components(along, across);
                let (lr, dr) = model.coefficients(across.atan2(along));
                assert!(
                    (l - lr).abs() < 5e-11 && (d - dr).abs() < 5e-11,
                    "{model:?} {a}: {l} {lr} {d} {dr}"
                );
            }
        }
    }

    #[test]
    fn dickinson_lift_is_zero_exactly_at_its_jumps() {
        for a in [0.0, FRAC_PI_2, -FRAC_PI_2, PI, FRAC_PI_2 + 1e-13, -1e-13] {
            assert_eq!(CoefficientModel::Dickinson.coefficients(a).0, 0.0);
        }
        // Either side of 90 degrees: +-C_L(90) of the fit, 0.225 + 1.58 sin(184.5 degrees).
        let l90 = 0.225 + 1.58 * deg(2.13 * 90.0 - 7.20).sin();
        let (below, _) = CoefficientModel::Dickinson.coefficients(deg(90.0 - 1e-9));
        let (above, _) = CoefficientModel::Dickinson.coefficients(deg(90.0 + 1e-9));
        assert!((below - l90).abs() < 1e-9 && (above + l90).abs() < 1e-9);
        assert!((l90 - 0.1010).abs() < 1e-4);
    }

    fn evaluate<A: Arithmetic>(
        model: CoefficientModel,
        along: f64,
        across: f64,
        speed: f64,
    ) -> (f64, f64) {
        match model.component_evaluator() {
            ComponentCoefficients::Dickinson(f) => f.first_quadrant::<A>(along, across, speed),
            ComponentCoefficients::ThinPlate(f) => f.first_quadrant::<A>(along, across, speed),
            ComponentCoefficients::RoboFlapper(f) => f.first_quadrant::<A>(along, across, speed),
        }
    }

    /// Largest difference over a dense scan of the first quadrant at several speeds.
    fn worst_component_error<A: Arithmetic>(model: CoefficientModel) -> f64 {
        let mut worst: f64 = 0.0;
        for k in 0..=20000 {
            let a = FRAC_PI_2 * k as f64 / 20000.0;
            for speed in [1e-3, 1.0, 37.0] {
                let (along, across) = (speed * a.cos(), speed * a.sin());
                let (l, d) = evaluate::<A>(model, along, across, speed);
                let (lr, dr) = model.first_quadrant(a);
                worst = worst.max((l - lr).abs()).max((d - dr).abs());
            }
        }
        worst
    }

    #[test]
    fn component_evaluation_matches_the_angle_formulas() {
        // The polynomial's stated bound is 2e-11; the exact forms agree to rounding. Fused
        // and separate multiply-adds differ only by rounding.
        for model in MODELS {
            let tolerance = match model {
                CoefficientModel::Dickinson => 2e-11,
                _ => 1e-14,
            };
            let separate = worst_component_error::<Separate>(model);
            let fused = worst_component_error::<Fused>(model);
            assert!(separate < tolerance, "{model:?}: {separate:e}");
            assert!(fused < tolerance, "{model:?}: {fused:e}");
        }
    }

    #[test]
    fn component_evaluation_at_zero_speed_gives_the_zero_angle_values() {
        for model in MODELS {
            let (l, d) = evaluate::<Separate>(model, 0.0, 0.0, 0.0);
            let (l0, d0) = model.first_quadrant(0.0);
            assert!(
                (l - l0).abs() < 2e-11 && (d - d0).abs() < 2e-11,
                "{model:?}"
            );
        }
    }

    #[test]
    fn serde_names_are_snake_case() {
        let names: Vec<String> = MODELS
            .iter()
            .map(|m| serde_json::to_string(m).unwrap())
            .collect();
        assert_eq!(
            names,
            ["\"dickinson\"", "\"thin_plate\"", "\"robo_flapper\""]
        );
        let back: CoefficientModel = serde_json::from_str("\"robo_flapper\"").unwrap();
        assert_eq!(back, CoefficientModel::RoboFlapper);
    }
}
