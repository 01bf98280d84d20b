//! Level flight and its stability. Trim: at a given airspeed `V`, the beat frequency `f`,
//! the tail elevation `delta_e` and the pitch `theta` (the angle of attack, in level flight)
//! at which the wingbeat-averaged forces and pitching moment, with gravity, vanish:
//!
//! ```text
//! X(f, delta_e, theta) / m - g sin(theta) = 0
//! Z(f, delta_e, theta) / m + g cos(theta) = 0
//! M(f, delta_e, theta) = 0
//! ```
//!
//! with `(X, Z, M)` the loads averaged over one beat on a body moving steadily at
//! `(V cos theta, 0, V sin theta)` in body axes ([`Ornithopter::mean_loads`]), solved by
//! Levenberg-Marquardt steps (projected onto the box) on a central-difference Jacobian from
//! 24 starts spread over the box. Stability: the
//! averaged longitudinal equations in `(u, w, q, theta)`,
//!
//! ```text
//! u' = X/m - q w - g sin(theta)    w' = Z/m + q u + g cos(theta)
//! q' = M / I_yy                    theta' = q
//! ```
//!
//! (exact for a symmetric body: the inertia's product term couples roll and yaw only)
//! linearised at the trim by central differences; its eigenvalues, paired by magnitude,
//! are the short period (the larger pair) and the phugoid. Averaging is the first term of
//! the method of averaging: it holds while the beat is much faster than the modes.

use super::Ornithopter;
use nalgebra::{Matrix3, Matrix4, Vector3, Vector4};
use rayon::prelude::*;
use serde::Serialize;

/// Samples of a beat in the averaged loads.
pub const TRIM_SAMPLES_PER_BEAT: usize = 48;

/// Largest residual (m/s^2, the moment as `M / (m c_0)`) of a converged trim.
pub const TRIM_TOLERANCE: f64 = 1e-9;

/// Level flight found, and its modes.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Trim {
    /// m/s.
    pub speed_m_s: f64,
    /// Hz.
    pub frequency_hz: f64,
    /// deg.
    pub tail_elevation_deg: f64,
    /// Pitch and angle of attack, deg.
    pub pitch_deg: f64,
    /// The averaged residuals at the trim: X/m - g sin(theta), Z/m + g cos(theta) (m/s^2)
    /// and M / (m c_0) (m/s^2).
    pub residual: [f64; 3],
    /// Mean wing force (x, z) and tail force (x, z) in body axes, N.
    pub wing_force_n: [f64; 2],
    /// N.
    pub tail_force_n: [f64; 2],
    /// The short period and the phugoid.
    pub modes: Vec<Mode>,
}

/// One pair of the linearisation's eigenvalues.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Mode {
    /// `short_period` or `phugoid`.
    pub name: &'static str,
    /// Both roots (real, imaginary), 1/s.
    pub roots: [[f64; 2]; 2],
    /// Undamped natural frequency |lambda| (the geometric mean of two real roots of one
    /// sign), rad/s; absent for real roots of opposite signs.
    pub natural_frequency_rad_s: Option<f64>,
    /// Damping ratio -Re(lambda)/|lambda|; absent where the frequency is.
    pub damping_ratio: Option<f64>,
    /// Period of an oscillating pair, s.
    pub period_s: Option<f64>,
    /// Both roots in the left half-plane.
    pub stable: bool,
}

/// Why no trim was found.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{0}")]
pub struct TrimError(pub String);

/// Where the search looks.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrimBounds {
    /// Hz.
    pub frequency: (f64, f64),
    /// rad.
    pub tail_elevation: (f64, f64),
    /// rad.
    pub pitch: (f64, f64),
}

impl Ornithopter {
    /// The averaged residuals at `x = (f, delta_e, theta)` and speed `speed`.
    pub(crate) fn trim_residual(&self, speed: f64, x: &Vector3<f64>) -> Vector3<f64> {
        let bird = self.with_frequency(x[0]).with_tail_elevation(x[1]);
        let theta = x[2];
        let velocity = Vector3::new(speed * theta.cos(), 0.0, speed * theta.sin());
        let l = bird.mean_loads(&velocity, &Vector3::zeros(), TRIM_SAMPLES_PER_BEAT);
        let f = l.force();
        let m = self.airframe.mass;
        let g = self.gravity_on();
        Vector3::new(
            f.x / m - g * theta.sin(),
            f.z / m + g * theta.cos(),
            l.moment().y / (m * self.airframe.root_chord),
        )
    }

    /// Level flight at `speed` within `bounds`, from a grid of starts; the converged trim of
    /// least frequency.
    pub fn trim(&self, speed: f64, bounds: &TrimBounds) -> Result<Trim, TrimError> {
        let mut best: Option<Vector3<f64>> = None;
        let (f0, f1) = bounds.frequency;
        let (e0, e1) = bounds.tail_elevation;
        let lower = Vector3::new(f0, e0, bounds.pitch.0);
        let upper = Vector3::new(f1, e1, bounds.pitch.1);
        // Starts spread over the box: 4 frequencies, 3 tail settings, 2 pitches, each run
        // on its own core and collected in order (the same trim for any thread count).
        let starts: Vec<Vector3<f64>> = (0..24)
            .map(|n| {
                let (i, j, k) = (n / 6, (n / 2) % 3, n % 2);
                Vector3::new(
                    f0 + (f1 - f0) * (i as f64 + 0.5) / 4.0,
                    e0 + (e1 - e0) * (j as f64 + 0.5) / 3.0,
                    bounds.pitch.0 + (bounds.pitch.1 - bounds.pitch.0) * (k as f64 + 1.0) / 3.0,
                )
            })
            .collect();
        let runs: Vec<Result<Vector3<f64>, f64>> = starts
            .par_iter()
            .map(|start| self.levenberg_marquardt(speed, *start, &lower, &upper))
            .collect();
        let mut closest = f64::INFINITY;
        for run in runs {
            match run {
                Ok(x) => {
                    if best.is_none_or(|b| x[0] < b[0]) {
                        best = Some(x);
                    }
                }
                Err(r) => closest = closest.min(r),
            }
        }
        let x = best.ok_or_else(|| {
            TrimError(format!(
                "no level flight found at {speed:.2} m/s with the beat between {f0:.1} and \
                 {f1:.1} Hz and the tail between {:.0} and {:.0} deg from 24 starts (least \
                 residual {closest:.3e} m/s^2)",
                e0.to_degrees(),
                e1.to_degrees()
            ))
        })?;
        let bird = self.with_frequency(x[0]).with_tail_elevation(x[1]);
        let theta = x[2];
        let velocity = Vector3::new(speed * theta.cos(), 0.0, speed * theta.sin());
        let loads = bird.mean_loads(&velocity, &Vector3::zeros(), TRIM_SAMPLES_PER_BEAT);
        let residual = self.trim_residual(speed, &x);
        Ok(Trim {
            speed_m_s: speed,
            frequency_hz: x[0],
            tail_elevation_deg: x[1].to_degrees(),
            pitch_deg: theta.to_degrees(),
            residual: residual.into(),
            wing_force_n: [loads.wing_force.x, loads.wing_force.z],
            tail_force_n: [loads.tail_force.x, loads.tail_force.z],
            modes: bird.longitudinal_modes(&velocity, theta),
        })
    }

    /// Levenberg-Marquardt steps from `start`, each projected onto the box, in variables
    /// scaled by the box's widths; the root, or the least residual norm reached.
    fn levenberg_marquardt(
        &self,
        speed: f64,
        start: Vector3<f64>,
        lower: &Vector3<f64>,
        upper: &Vector3<f64>,
    ) -> Result<Vector3<f64>, f64> {
        let width = (upper - lower).map(|w| w.max(1e-9));
        let residual = |x: &Vector3<f64>| self.trim_residual(speed, x);
        let mut x = start;
        let mut r = residual(&x);
        let mut damping = 1e-3;
        let mut jacobian = self.trim_jacobian(speed, &x, &width);
        for _ in 0..60 {
            if r.norm() < TRIM_TOLERANCE {
                return Ok(x);
            }
            let normal = jacobian.transpose() * jacobian;
            let gradient = jacobian.transpose() * r;
            let scaled = normal + Matrix3::from_diagonal(&normal.diagonal()) * damping;
            let Some(step) = scaled.lu().solve(&(-gradient)) else {
                return Err(r.norm());
            };
            let trial = (x + step.component_mul(&width)).sup(lower).inf(upper);
            let rt = residual(&trial);
            if rt.norm() < r.norm() {
                x = trial;
                r = rt;
                damping = (damping / 3.0).max(1e-12);
                jacobian = self.trim_jacobian(speed, &x, &width);
            } else {
                damping *= 4.0;
                if damping > 1e8 {
                    return Err(r.norm());
                }
            }
        }
        if r.norm() < TRIM_TOLERANCE {
            Ok(x)
        } else {
            Err(r.norm())
        }
    }

    /// The residual's Jacobian in the box-scaled variables, by central differences.
    fn trim_jacobian(&self, speed: f64, x: &Vector3<f64>, width: &Vector3<f64>) -> Matrix3<f64> {
        let steps = Vector3::new(1e-4, 1e-6, 1e-6);
        let mut jacobian = Matrix3::zeros();
        for k in 0..3 {
            let (mut hi, mut lo) = (*x, *x);
            hi[k] += steps[k];
            lo[k] -= steps[k];
            let column = (self.trim_residual(speed, &hi) - self.trim_residual(speed, &lo))
                / (2.0 * steps[k])
                * width[k];
            jacobian.set_column(k, &column);
        }
        jacobian
    }

    /// The averaged longitudinal rates `(u', w', q', theta')` at body velocity `(u, w)`,
    /// pitch rate `q` and pitch `theta`.
    fn averaged_rates(&self, x: &Vector4<f64>) -> Vector4<f64> {
        let (u, w, q, theta) = (x[0], x[1], x[2], x[3]);
        let l = self.mean_loads(
            &Vector3::new(u, 0.0, w),
            &Vector3::new(0.0, q, 0.0),
            TRIM_SAMPLES_PER_BEAT,
        );
        let (f, m) = (l.force(), l.moment());
        let mass = self.airframe.mass;
        let g = self.gravity_on();
        Vector4::new(
            f.x / mass - q * w - g * theta.sin(),
            f.z / mass + q * u + g * theta.cos(),
            m.y / self.airframe.inertia[(1, 1)],
            q,
        )
    }

    /// The averaged longitudinal Jacobian at a steady `velocity` (body) and `theta`.
    pub fn longitudinal_jacobian(&self, velocity: &Vector3<f64>, theta: f64) -> Matrix4<f64> {
        let x0 = Vector4::new(velocity.x, velocity.z, 0.0, theta);
        let scale = velocity.norm().max(1.0);
        let steps = Vector4::new(1e-5 * scale, 1e-5 * scale, 1e-5, 1e-6);
        let mut a = Matrix4::zeros();
        for k in 0..4 {
            let mut hi = x0;
            let mut lo = x0;
            hi[k] += steps[k];
            lo[k] -= steps[k];
            a.set_column(
                k,
                &((self.averaged_rates(&hi) - self.averaged_rates(&lo)) / (2.0 * steps[k])),
            );
        }
        a
    }

    /// The short period and phugoid at a steady `velocity` and `theta`.
    pub fn longitudinal_modes(&self, velocity: &Vector3<f64>, theta: f64) -> Vec<Mode> {
        let a = self.longitudinal_jacobian(velocity, theta);
        let roots: Vec<[f64; 2]> = a
            .complex_eigenvalues()
            .iter()
            .map(|l| [l.re, l.im])
            .collect();
        let pairs = pairs(roots);
        ["short_period", "phugoid"]
            .iter()
            .zip(pairs)
            .map(|(&name, (a, b))| mode(name, a, b))
            .collect()
    }
}

/// The four roots in two pairs, the larger in modulus first: each complex conjugate pair
/// together, then the real roots two by two in order of size.
pub(super) fn pairs(mut roots: Vec<[f64; 2]>) -> Vec<([f64; 2], [f64; 2])> {
    let modulus = |r: &[f64; 2]| r[0].hypot(r[1]);
    let mut pairs = Vec::new();
    // Each root with positive imaginary part and its conjugate (the one nearest it).
    while let Some(i) = roots.iter().position(|r| r[1] > 0.0) {
        let a = roots.remove(i);
        let j = (0..roots.len())
            .min_by(|&p, &q| {
                let d = |r: &[f64; 2]| (r[0] - a[0]).hypot(r[1] + a[1]);
                d(&roots[p]).total_cmp(&d(&roots[q]))
            })
            .unwrap_or(0);
        let b = if roots.is_empty() {
            [a[0], -a[1]]
        } else {
            roots.remove(j)
        };
        pairs.push((a, b));
    }
    roots.sort_by(|p, q| modulus(q).total_cmp(&modulus(p)));
    for chunk in roots.chunks(2) {
        let b = chunk.get(1).copied().unwrap_or(chunk[0]);
        pairs.push((chunk[0], b));
    }
    pairs.sort_by(|p, q| {
        let size = |(a, b): &([f64; 2], [f64; 2])| modulus(a).max(modulus(b));
        size(q).total_cmp(&size(p))
    });
    pairs
}

fn mode(name: &'static str, a: [f64; 2], b: [f64; 2]) -> Mode {
    let oscillating = a[1].abs() > 0.0;
    let (natural, damping) = if oscillating {
        let n = a[0].hypot(a[1]);
        (Some(n), Some(-a[0] / n))
    } else if a[0] * b[0] > 0.0 {
        let n = (a[0] * b[0]).sqrt();
        (Some(n), Some(-(a[0] + b[0]) / (2.0 * n)))
    } else {
        (None, None)
    };
    Mode {
        name,
        roots: [a, b],
        natural_frequency_rad_s: natural,
        damping_ratio: damping,
        period_s: oscillating.then(|| std::f64::consts::TAU / a[1].abs()),
        stable: a[0] < 0.0 && b[0] < 0.0,
    }
}
