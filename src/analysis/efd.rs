//! Elliptic Fourier descriptors of a closed polygon (Kuhl & Giardina 1982) and their
//! normalisation for position, size, rotation and starting point.
//!
//! A closed contour `(x(t), y(t))`, `t` its arc length from a starting vertex over the
//! perimeter `T`, is `x(t) = A0 + sum_n a_n cos(2 pi n t / T) + b_n sin(2 pi n t / T)` and
//! the same in `y` with `c_n`, `d_n`. For a polygon, `x'(t)` is constant on each side, so
//! the coefficients are exact finite sums (Kuhl & Giardina's eqs. 6-7): with side `p` running
//! from arc length `t_{p-1}` to `t_p` and moving `dx_p`, `dy_p` over its length `dt_p`,
//! `phi_p = 2 pi n t_p / T`,
//!
//! ```text
//! a_n = T / (2 n^2 pi^2) sum_p (dx_p / dt_p) (cos phi_p - cos phi_{p-1})
//! b_n = T / (2 n^2 pi^2) sum_p (dx_p / dt_p) (sin phi_p - sin phi_{p-1})
//! ```
//!
//! and `c_n`, `d_n` with `dy_p`. Summed by parts, each vertex `p` contributes
//! `e^{i n phi_p}` times the jump of the slope there, so the work is one `sin_cos` per vertex
//! and a complex multiplication per vertex and harmonic.
//!
//! Normalisation (their section 4): the starting point is moved to an end of the first
//! harmonic's major axis (`theta_1 = atan2(2 (a_1 b_1 + c_1 d_1), a_1^2 + c_1^2 - b_1^2 -
//! d_1^2) / 2`, each harmonic `n` turned by `n theta_1`), the contour is rotated so that major
//! axis lies along +x and scaled so it has unit length. The major axis has two ends, so a
//! contour has two normal forms: the second is the first with every even harmonic negated.
//! Travelled the other way round, a contour's `b_n` and `d_n` change sign before
//! normalisation. The first harmonic of a circle has no major axis: its normal form is not
//! defined ([`normalise`] returns `None` when the axes are within [`ROUND`] of each other).

use crate::linkage::Vec2;
use std::f64::consts::PI;

/// The coefficients `[a_n, b_n, c_n, d_n]` of harmonics `1..=N`, in order.
pub type Descriptors = Vec<[f64; 4]>;

/// A first harmonic whose minor axis is this close to its major axis (relative) counts as a
/// circle: its starting point and rotation are then undefined.
pub const ROUND: f64 = 1e-6;

/// The descriptors of harmonics `1..=harmonics` of the closed polygon through `points` (the
/// last joined back to the first), with its perimeter; `None` when it has no length or a
/// point is not finite. Sides of zero length are skipped.
pub fn descriptors(points: &[Vec2], harmonics: usize) -> Option<(Descriptors, f64)> {
    let mut out = vec![[0.0; 4]; harmonics];
    descriptors_into(points, &mut out).map(|t| (out, t))
}

/// [`descriptors`] into `out` (its length is the number of harmonics), returning the
/// perimeter. Allocates nothing.
pub fn descriptors_into(points: &[Vec2], out: &mut [[f64; 4]]) -> Option<f64> {
    let n = points.len();
    if n < 2 || points.iter().any(|p| !(p.x.is_finite() && p.y.is_finite())) {
        return None;
    }
    // The perimeter first, then each vertex's slope jump at its arc length.
    let side = |p: usize| points[(p + 1) % n] - points[p];
    let perimeter: f64 = (0..n).map(|p| side(p).norm()).sum();
    if !(perimeter > 0.0 && perimeter.is_finite()) {
        return None;
    }
    for c in out.iter_mut() {
        *c = [0.0; 4];
    }
    // The slope of the last side of positive length, going in (vertex 0's incoming side).
    let slope = |d: Vec2| {
        let l = d.norm();
        (l > 0.0).then(|| (d.x / l, d.y / l))
    };
    let mut incoming = (0..n).rev().find_map(|p| slope(side(p)))?;
    let mut t = 0.0;
    let scale = 2.0 * PI / perimeter;
    for p in 0..n {
        let d = side(p);
        let Some(outgoing) = slope(d) else {
            continue;
        };
        // Vertex p, at arc length t: the slope jumps from `incoming` to `outgoing`. Summed by
        // parts, sum_p k_p (e(t_p) - e(t_{p-1})) = sum_p e(t_p) (k_p - k_{p+1}): each vertex
        // weighs in with the slope it leaves minus the one it takes.
        let (wx, wy) = (incoming.0 - outgoing.0, incoming.1 - outgoing.1);
        let (s1, c1) = (scale * t).sin_cos();
        let (mut c, mut s) = (c1, s1);
        for h in out.iter_mut() {
            h[0] += wx * c;
            h[1] += wx * s;
            h[2] += wy * c;
            h[3] += wy * s;
            let next = c * c1 - s * s1;
            s = s * c1 + c * s1;
            c = next;
        }
        incoming = outgoing;
        t += d.norm();
    }
    for (k, h) in out.iter_mut().enumerate() {
        let m = (k + 1) as f64;
        let f = perimeter / (2.0 * m * m * PI * PI);
        for v in h.iter_mut() {
            *v *= f;
        }
    }
    Some(perimeter)
}

/// The descriptors of the same contour travelled the other way round.
pub fn reversed(d: &[[f64; 4]]) -> Descriptors {
    d.iter().map(|&[a, b, c, e]| [a, -b, c, -e]).collect()
}

/// The normal form of `d` (see the module's notes), or `None` when the first harmonic is a
/// circle (or a point), whose major axis is undefined.
pub fn normalise(d: &[[f64; 4]]) -> Option<Descriptors> {
    let mut out = d.to_vec();
    normalise_in_place(&mut out).then_some(out)
}

/// How far the first harmonic's ellipse is from a circle: the difference of its axes'
/// squared lengths over their sum, (a^2 - b^2) / (a^2 + b^2) for semi-axes a >= b (0 for a
/// circle, 1 for a line; NaN for a point).
pub fn axis_spread(first: &[f64; 4]) -> f64 {
    let [a1, b1, c1, d1] = *first;
    let major2 = a1 * a1 + c1 * c1;
    let minor2 = b1 * b1 + d1 * d1;
    let cross = a1 * b1 + c1 * d1;
    // The axes' squared lengths are the eigenvalues of [[A, C], [C, B]]: they differ by
    // sqrt((A - B)^2 + 4 C^2).
    ((major2 - minor2).powi(2) + 4.0 * cross * cross).sqrt() / (major2 + minor2)
}

/// [`normalise`] in place; `false` (and `d` unspecified) where the normal form is undefined.
pub fn normalise_in_place(d: &mut [[f64; 4]]) -> bool {
    let Some(&[a1, b1, c1, d1]) = d.first() else {
        return false;
    };
    let major2 = a1 * a1 + c1 * c1;
    let minor2 = b1 * b1 + d1 * d1;
    let cross = a1 * b1 + c1 * d1;
    let spread = axis_spread(&[a1, b1, c1, d1]);
    if spread.is_nan() || spread <= ROUND {
        return false;
    }
    let theta = 0.5 * (2.0 * cross).atan2(major2 - minor2);
    // The start at the major axis' end: harmonic n turned by n theta.
    let (s1, c1t) = theta.sin_cos();
    let (mut c, mut s) = (c1t, s1);
    for h in d.iter_mut() {
        let [a, b, cc, dd] = *h;
        *h = [
            a * c + b * s,
            -a * s + b * c,
            cc * c + dd * s,
            -cc * s + dd * c,
        ];
        let next = c * c1t - s * s1;
        s = s * c1t + c * s1;
        c = next;
    }
    let [a1, _, c1, _] = d[0];
    let psi = c1.atan2(a1);
    let e = a1.hypot(c1);
    if !(e > 0.0 && e.is_finite()) {
        return false;
    }
    let (sp, cp) = psi.sin_cos();
    for h in d.iter_mut() {
        let [a, b, cc, dd] = *h;
        *h = [
            (cp * a + sp * cc) / e,
            (cp * b + sp * dd) / e,
            (-sp * a + cp * cc) / e,
            (-sp * b + cp * dd) / e,
        ];
    }
    true
}

/// The second normal form: the first with every even harmonic negated (the start at the
/// major axis' other end).
pub fn other_end(d: &[[f64; 4]]) -> Descriptors {
    d.iter()
        .enumerate()
        .map(|(k, h)| if (k + 1) % 2 == 0 { h.map(|v| -v) } else { *h })
        .collect()
}

/// The Euclidean norm of the difference of two descriptor sets over their common harmonics.
pub fn distance(a: &[[f64; 4]], b: &[[f64; 4]]) -> f64 {
    a.iter()
        .zip(b)
        .flat_map(|(x, y)| (0..4).map(move |i| (x[i] - y[i]).powi(2)))
        .sum::<f64>()
        .sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn regular(k: usize, r: f64, start: f64) -> Vec<Vec2> {
        (0..k)
            .map(|i| {
                let a = start + 2.0 * PI * i as f64 / k as f64;
                Vec2::new(r * a.cos(), r * a.sin())
            })
            .collect()
    }

    /// A regular K-gon of circumradius R, travelled counter-clockwise: its first harmonic is a
    /// circle of radius R (K sin(pi/K) / pi)^2 (the side's velocity e^{i alpha_p} integrated
    /// against e^{-i 2 pi t / T} over each side gives 2 sin(pi/K) / omega per side), and by its
    /// K-fold symmetry only harmonics n = 1 (mod K) and n = -1 (mod K) are not zero.
    #[test]
    fn a_regular_polygon_has_the_harmonics_its_symmetry_allows() {
        let (k, r) = (7, 3.0);
        let (d, t) = descriptors(&regular(k, r, 0.4), 12).unwrap();
        let side = 2.0 * r * (PI / k as f64).sin();
        assert!((t - k as f64 * side).abs() < 1e-12);
        let radius = r * (k as f64 * (PI / k as f64).sin() / PI).powi(2);
        let [a, b, c, e] = d[0];
        // A counter-clockwise circle: a = d, b = -c, a^2 + c^2 = radius^2.
        assert!((a - e).abs() < 1e-12 && (b + c).abs() < 1e-12);
        assert!((a.hypot(c) - radius).abs() < 1e-12, "{}", a.hypot(c));
        for (n, h) in d.iter().enumerate().map(|(i, h)| (i + 1, h)) {
            let allowed = n % k == 1 || n % k == k - 1;
            if !allowed {
                assert!(h.iter().all(|v| v.abs() < 1e-12), "harmonic {n}: {h:?}");
            } else {
                assert!(h.iter().any(|v| v.abs() > 1e-6), "harmonic {n}: {h:?}");
            }
        }
    }

    /// A square of side 2 (perimeter 8) is the regular 4-gon of circumradius sqrt(2): its first
    /// harmonic a circle of radius sqrt(2) (4 sin(pi/4) / pi)^2, its second zero.
    #[test]
    fn a_square_is_the_regular_four_gon() {
        let square = [
            Vec2::new(1.0, 1.0),
            Vec2::new(-1.0, 1.0),
            Vec2::new(-1.0, -1.0),
            Vec2::new(1.0, -1.0),
        ];
        let (d, t) = descriptors(&square, 3).unwrap();
        assert!((t - 8.0).abs() < 1e-12);
        let radius = 2f64.sqrt() * (4.0 * (PI / 4.0).sin() / PI).powi(2);
        assert!((d[0][0].hypot(d[0][2]) - radius).abs() < 1e-12);
        assert!(d[1].iter().all(|v| v.abs() < 1e-12));
        // Harmonic 3 = -1 (mod 4): not zero, a circle of radius R (4 sin(pi/4))^2 / (3 pi)^2
        // turned the other way (the same integral with n = 3 over sides of the same length).
        let third = 2f64.sqrt() * (4.0 * (PI / 4.0).sin() / (3.0 * PI)).powi(2);
        assert!((d[2][0].hypot(d[2][2]) - third).abs() < 1e-12);
    }

    /// A circle's first harmonic has no major axis, so it has no normal form.
    #[test]
    fn a_circle_has_no_normal_form() {
        let (d, _) = descriptors(&regular(64, 1.0, 0.0), 4).unwrap();
        assert!(normalise(&d).is_none());
    }

    /// Normalised descriptors do not change when the polygon is moved, turned, scaled, started
    /// at another vertex (up to the other end of the major axis).
    #[test]
    fn normal_forms_are_invariant() {
        let shape: Vec<Vec2> = (0..40)
            .map(|i| {
                let t = 2.0 * PI * i as f64 / 40.0;
                Vec2::new(2.0 * t.cos() + 0.3 * (2.0 * t).sin(), t.sin() * 0.8)
            })
            .collect();
        let base = normalise(&descriptors(&shape, 8).unwrap().0).unwrap();
        let (s, c) = 0.7f64.sin_cos();
        let mut moved: Vec<Vec2> = shape
            .iter()
            .map(|p| {
                Vec2::new(
                    5.0 + 3.0 * (c * p.x - s * p.y),
                    -2.0 + 3.0 * (s * p.x + c * p.y),
                )
            })
            .collect();
        moved.rotate_left(13);
        let other = normalise(&descriptors(&moved, 8).unwrap().0).unwrap();
        let d = distance(&base, &other).min(distance(&other_end(&base), &other));
        assert!(d < 1e-12, "{d}");
        // Backwards: the reversed descriptors' normal form.
        moved.reverse();
        let back = normalise(&descriptors(&moved, 8).unwrap().0).unwrap();
        let forward = normalise(&reversed(&descriptors(&shape, 8).unwrap().0)).unwrap();
        let d = distance(&forward, &back).min(distance(&other_end(&forward), &back));
        assert!(d < 1e-12, "{d}");
    }
}
