//! The fold equation against independent computations: the kinetic and potential energy of a
//! cloud of point masses placed by rotation matrices, the centrifugal pendulum's closed-form
//! frequency and energy integral, the energy lost at a damped stop, and eq. (11) of seed 002.

use super::*;
use std::f64::consts::PI;

const ARM: f64 = 0.08;
const HAND: f64 = 0.12;
const CHORD: f64 = 0.08;

/// The seed's hand (2/3 leading edge, 1/6 membrane, 1/12 in each of two spars) of 0.3 g.
fn seed_hand() -> MassMoments {
    let m = 0.3e-3;
    MassMoments::leading_edge(m * 2.0 / 3.0, HAND)
        .plus(MassMoments::membrane(m / 6.0, HAND, CHORD))
        .plus(MassMoments::spar(m / 12.0, HAND / 3.0, CHORD))
        .plus(MassMoments::spar(m / 12.0, 2.0 * HAND / 3.0, CHORD))
}

/// The same hand as point masses (u, v, mass), for the brute-force sums.
fn hand_cloud() -> Vec<(f64, f64, f64)> {
    let m = 0.3e-3;
    let n = 400;
    let mut cloud = Vec::new();
    for i in 0..n {
        let u = (i as f64 + 0.5) / n as f64 * HAND;
        cloud.push((u, 0.0, m * 2.0 / 3.0 / n as f64));
    }
    let (nu, nv) = (200, 200);
    for i in 0..nu {
        for j in 0..nv {
            let u = (i as f64 + 0.5) / nu as f64 * HAND;
            let v = -(j as f64 + 0.5) / nv as f64 * CHORD;
            cloud.push((u, v, m / 6.0 / (nu * nv) as f64));
        }
    }
    for station in [HAND / 3.0, 2.0 * HAND / 3.0] {
        for j in 0..n {
            let v = -(j as f64 + 0.5) / n as f64 * CHORD;
            cloud.push((station, v, m / 12.0 / n as f64));
        }
    }
    cloud
}

/// A point of the hand in body axes, by rotation matrices: `R_x(phi) [L_a Y + R_z(theta)
/// (v X + u Y)]`.
fn place(phi: f64, theta: f64, u: f64, v: f64) -> [f64; 3] {
    let (st, ct) = theta.sin_cos();
    // R_z(theta) (v, u, 0).
    let x = ct * v - st * u;
    let y = st * v + ct * u + ARM;
    let (sp, cp) = phi.sin_cos();
    [x, cp * y, sp * y]
}

fn wing(hand: MassMoments, flap: FlapLaw, frequency_hz: f64) -> UnfoldingWing {
    UnfoldingWing::bare((ARM, HAND, CHORD), hand, flap, frequency_hz)
}

#[test]
fn mass_moments_match_a_point_cloud() {
    let hand = seed_hand();
    let cloud = hand_cloud();
    let sum = |f: &dyn Fn(f64, f64) -> f64| cloud.iter().map(|&(u, v, m)| m * f(u, v)).sum();
    let brute = MassMoments {
        mass: sum(&|_, _| 1.0),
        first_u: sum(&|u, _| u),
        first_v: sum(&|_, v| v),
        second_uu: sum(&|u, _| u * u),
        second_vv: sum(&|_, v| v * v),
        second_uv: sum(&|u, v| u * v),
    };
    // Midpoint sums of 200-400 cells: second moments exact to (1/400)^2 / 12 relative.
    let close = |a: f64, b: f64, scale: f64| (a - b).abs() <= 1e-5 * scale;
    assert!(close(hand.mass, brute.mass, hand.mass));
    assert!(close(hand.first_u, brute.first_u, hand.first_u));
    assert!(close(hand.first_v, brute.first_v, hand.first_u));
    assert!(close(hand.second_uu, brute.second_uu, hand.second_uu));
    assert!(close(hand.second_vv, brute.second_vv, hand.second_uu));
    assert!(close(hand.second_uv, brute.second_uv, hand.second_uu));
}

/// The kinetic energy of the cloud from finite differences of its placed points equals
/// `1/2 phi'^2 F + 1/2 J theta'^2` (no cross term), and F, F' and the gravity moment equal the
/// cloud's sums and their finite differences.
#[test]
fn energies_of_the_derivation_match_the_cloud() {
    let hand = seed_hand();
    let cloud = hand_cloud();
    let (phi, theta, phi_rate, theta_rate) = (0.3, 0.9, 41.0, -23.0);
    let h = 1e-6;
    let mut kinetic = 0.0;
    for &(u, v, m) in &cloud {
        let a = place(phi - phi_rate * h, theta - theta_rate * h, u, v);
        let b = place(phi + phi_rate * h, theta + theta_rate * h, u, v);
        let speed2: f64 = (0..3).map(|i| ((b[i] - a[i]) / (2.0 * h)).powi(2)).sum();
        kinetic += 0.5 * m * speed2;
    }
    let [f, slope, curvature] = hand.reach(ARM, theta);
    let formula = 0.5 * phi_rate * phi_rate * f + 0.5 * hand.polar() * theta_rate * theta_rate;
    assert!(
        (kinetic - formula).abs() < 1e-5 * formula,
        "{kinetic} vs {formula}"
    );
    // F(theta) = sum m rho^2, with rho the distance from the X axis.
    let reach = |th: f64| -> f64 {
        cloud
            .iter()
            .map(|&(u, v, m)| {
                let p = place(0.0, th, u, v);
                m * (p[1] * p[1] + p[2] * p[2])
            })
            .sum()
    };
    let d = 1e-4;
    assert!((reach(theta) - f).abs() < 1e-5 * f);
    let fd_slope = (reach(theta + d) - reach(theta - d)) / (2.0 * d);
    assert!((fd_slope - slope).abs() < 1e-5 * f, "{fd_slope} vs {slope}");
    let fd_curv = (reach(theta + d) - 2.0 * reach(theta) + reach(theta - d)) / (d * d);
    assert!(
        (fd_curv - curvature).abs() < 1e-4 * f,
        "{fd_curv} vs {curvature}"
    );
    // Gravity: V = -sum m g . r for a body pitched nose-up by beta; the fold acceleration's
    // gravity term is -dV/dtheta / J.
    let mut w = wing(hand, FlapLaw::ConstantRate(0.0), 10.0);
    w.gravity = 9.81;
    w.body_pitch = 0.4;
    let g_body = [-9.81 * 0.4f64.sin(), 0.0, -9.81 * 0.4f64.cos()];
    let potential = |th: f64| -> f64 {
        cloud
            .iter()
            .map(|&(u, v, m)| {
                let p = place(phi, th, u, v);
                -m * (g_body[0] * p[0] + g_body[1] * p[1] + g_body[2] * p[2])
            })
            .sum()
    };
    let system = FoldSystem {
        wing: &w,
        moments: hand,
        polar: hand.polar(),
        omega: 0.0,
        peak_rate: 0.0,
        pitch: w.body_pitch.sin_cos(),
        regime: Regime::Free,
    };
    // The flap law is phi = 0 t: evaluate gravity at flap phi by a constant law instead.
    let mut w_phi = w.clone();
    w_phi.flap = FlapLaw::Sinusoid {
        amplitude: 0.0,
        offset: phi,
    };
    let system_phi = FoldSystem {
        wing: &w_phi,
        ..system
    };
    let terms = system_phi.terms(0.0, theta, 0.0);
    let fd = -(potential(theta + d) - potential(theta - d)) / (2.0 * d) / hand.polar();
    assert!(
        (terms.gravity - fd).abs() < 1e-5 * fd.abs().max(1.0),
        "{} vs {fd}",
        terms.gravity
    );
}

/// Seed 002's eq. (3) as printed, with `I_yy` the moment about the wrist axis and
/// `I_zz - I_xx = J_uu - J_vv`, is the derived equation for a hand whose mass lies on its
/// leading-edge line with its centre at mid-length.
#[test]
fn eq3_is_the_derivation_for_a_leading_edge_hand() {
    let hand = seed_hand().as_seed_eq3(HAND);
    for (theta, phi, phi_rate) in [(1.4, 0.2, 30.0), (0.5, -0.3, -50.0), (0.1, 0.35, 10.0)] {
        let mut w = wing(hand, FlapLaw::ConstantRate(phi_rate), 10.0);
        w.gravity = 9.81;
        w.flap = FlapLaw::ConstantRate(phi_rate);
        let t = phi / phi_rate;
        let system = FoldSystem {
            wing: &w,
            moments: hand,
            polar: hand.polar(),
            omega: 0.0,
            peak_rate: phi_rate.abs(),
            pitch: (0.0, 1.0),
            regime: Regime::Free,
        };
        let terms = system.terms(t, theta, 0.0);
        let i_yy = hand.polar();
        let eq3 = -theta.sin() / (2.0 * i_yy)
            * ((ARM * HAND * hand.mass + 2.0 * (hand.second_uu - hand.second_vv) * theta.cos())
                * phi_rate
                * phi_rate
                - HAND * hand.mass * 9.81 * phi.sin());
        let ours = terms.flapping + terms.gravity;
        assert!((ours - eq3).abs() < 1e-9 * eq3.abs(), "{ours} vs {eq3}");
    }
}

/// Gravity, air and stops off, a steady spin `Omega`: the fold is a pendulum in a
/// centrifugal field. About the equilibrium where F' = 0 its small oscillations have
/// `omega_n^2 = -Omega^2 F''/(2 J)`; for a leading-edge rod alone that is
/// `Omega^2 (1 + 3 L_a / (2 L_h))`.
#[test]
fn small_oscillations_of_the_centrifugal_pendulum() {
    let spin = 2.0 * PI * 10.0;
    let rod = MassMoments::leading_edge(0.2e-3, HAND);
    let closed = spin * (1.0 + 1.5 * ARM / HAND).sqrt();
    for (hand, expected) in [(rod, Some(closed)), (seed_hand(), None)] {
        // The equilibrium: Newton on F'.
        let mut eq = 0.0;
        for _ in 0..50 {
            let [_, s, c] = hand.reach(ARM, eq);
            eq -= s / c;
        }
        let [_, _, curvature] = hand.reach(ARM, eq);
        let omega_n = (-spin * spin * curvature / (2.0 * hand.polar())).sqrt();
        if let Some(expected) = expected {
            assert!((omega_n - expected).abs() < 1e-12 * expected);
        }
        let mut w = wing(hand, FlapLaw::ConstantRate(spin), 10.0);
        w.folded = eq + 0.002;
        w.stop = eq - 1.0;
        w.wingbeats = 6.0;
        let run = w.simulate().unwrap();
        // Upward crossings of the equilibrium, by linear interpolation between samples.
        let crossings: Vec<f64> = run
            .samples
            .windows(2)
            .filter(|p| p[0].fold < eq && p[1].fold >= eq)
            .map(|p| {
                let s = (eq - p[0].fold) / (p[1].fold - p[0].fold);
                p[0].time + s * (p[1].time - p[0].time)
            })
            .collect();
        assert!(crossings.len() >= 5);
        let period = (crossings[crossings.len() - 1] - crossings[0]) / (crossings.len() - 1) as f64;
        let measured = TAU / period;
        // Linear interpolation of 128 samples per turn: 1e-4 relative; amplitude 0.002 rad
        // shifts the frequency by (0.002)^2 / 16.
        assert!(
            (measured - omega_n).abs() < 2e-4 * omega_n,
            "{measured} vs {omega_n}"
        );
    }
}

/// The Jacobi integral `1/2 J theta'^2 - 1/2 Omega^2 F + 1/2 k depth^2` of a steady spin is
/// conserved through elastic stops, and falls across every contact when the stop is damped.
#[test]
fn energy_integral_and_damped_impacts() {
    let spin = 2.0 * PI * 14.0;
    let hand = seed_hand();
    let k = 0.5;
    // At the integrator's own steps (time, fold, fold rate).
    let energy = |w: &UnfoldingWing, &(_, fold, rate): &(f64, f64, f64)| {
        let depth = (w.stop - fold).max(fold - w.folded).max(0.0);
        0.5 * hand.polar() * rate * rate - 0.5 * spin * spin * hand.reach(ARM, fold)[0]
            + 0.5 * k * depth * depth
    };
    let mut w = wing(hand, FlapLaw::ConstantRate(spin), 14.0);
    w.contact_stiffness = k;
    w.wingbeats = 4.0;
    let run = w.simulate().unwrap();
    assert!(run.impacts.len() >= 2, "{:?}", run.impacts);
    let e0 = energy(&w, &run.steps[0]);
    let scale = 0.5 * spin * spin * hand.reach(ARM, 0.0)[0];
    let drift = run
        .steps
        .iter()
        .map(|s| (energy(&w, s) - e0).abs())
        .fold(0.0, f64::max);
    // The integrator keeps 1e-6 relative per step; over four turns the drift stays within
    // 1e-5 of the centrifugal energy at the stop.
    assert!(drift < 1e-5 * scale, "drift {}", drift / scale);
    // Elastic contact: the deepest penetration is where the energy integral stops the hand,
    // 1/2 k d^2 = E + 1/2 Omega^2 F(stop - d) (found by bisection).
    let depth_of = |f: &dyn Fn(f64) -> f64| {
        let (mut lo, mut hi) = (0.0, 1.0);
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if f(mid) > 0.0 {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        0.5 * (lo + hi)
    };
    let depth = depth_of(&|d: f64| {
        0.5 * k * d * d - e0 - 0.5 * spin * spin * hand.reach(ARM, w.stop - d)[0]
    });
    assert!(
        (run.max_penetration - depth).abs() < 0.02 * depth,
        "{} vs {depth}",
        run.max_penetration
    );
    // Damped: energy is lost across each contact and kept between contacts.
    w.contact_damping = 2e-4;
    let run = w.simulate().unwrap();
    let mut last = e0;
    let mut drops = 0;
    for s in &run.steps {
        let inside = s.1 < w.stop || s.1 > w.folded;
        let e = energy(&w, s);
        if !inside {
            assert!(
                e <= last + 1e-5 * scale,
                "energy rose between contacts: {} > {}",
                e,
                last
            );
            if e < last - 1e-4 * scale {
                drops += 1;
            }
            last = e;
        }
    }
    assert!(drops >= 1);
    assert!(run.max_penetration < depth);
}

/// Event location: the time a steady spin takes from rest at 90 degrees to one degree from
/// the stop is the energy integral's quadrature exactly (1e-6).
#[test]
fn located_unfold_time_matches_the_energy_integral() {
    let spin = 2.0 * PI * 14.0;
    let w = wing(seed_hand(), FlapLaw::ConstantRate(spin), 14.0);
    let run = w.simulate().unwrap();
    let expected = w.averaged_unfold_time().unwrap();
    let got = run.unfold_time.unwrap();
    assert!(
        (got - expected).abs() < 1e-6 * expected,
        "{got} vs {expected}"
    );
}

/// A linkage's flap read from a table of 360 samples reproduces the sinusoid it sampled, and
/// the unfolding it drives.
#[test]
fn flap_table_reproduces_a_sinusoid() {
    let (amplitude, offset) = (0.35, 0.11);
    let samples: Vec<[f64; 3]> = (0..360)
        .map(|k| {
            let p = TAU * k as f64 / 360.0;
            [
                offset + amplitude * p.sin(),
                amplitude * p.cos(),
                -amplitude * p.sin(),
            ]
        })
        .collect();
    let table = FlapTable::new(&samples).unwrap();
    for k in 0..1000 {
        let p = 0.0137 + TAU * k as f64 / 1000.0;
        let [v, d, c] = table.at(p);
        assert!((v - offset - amplitude * p.sin()).abs() < 1e-12);
        assert!((d - amplitude * p.cos()).abs() < 1e-9);
        assert!((c + amplitude * p.sin()).abs() < 1e-6);
    }
    assert!((table.top() - FRAC_PI_2).abs() < 1e-9);
    let mut w = wing(seed_hand(), FlapLaw::Sinusoid { amplitude, offset }, 14.0);
    w.contact_stiffness = 2.0;
    w.contact_damping = 1e-3;
    let a = w.simulate().unwrap();
    w.flap = FlapLaw::Table(Arc::new(table));
    let b = w.simulate().unwrap();
    let (ta, tb) = (a.unfold_time.unwrap(), b.unfold_time.unwrap());
    // The two runs take different steps; each is good to the integrator's 1e-6.
    assert!((ta - tb).abs() < 1e-5 * ta, "{ta} vs {tb}");
}

/// Eq. (11): for FR = 2 and 1/AR = 1 at 20 degrees amplitude, pi_1 = -3.9 (f_flap/f_fold)^2;
/// by hand, -576 (pi/9)^2 / (14 pi) x 22/9 = -3.9006.
#[test]
fn eq11_coefficient() {
    let (pi1, _) = seed_groups(2.0, 1.0, 0.1, PI / 9.0, 14.0, 14.0);
    let by_hand = -576.0 * (PI / 9.0).powi(2) / (14.0 * PI) * 22.0 / 9.0;
    assert!((pi1 - by_hand).abs() < 1e-12);
    assert!((pi1 - -3.9).abs() < 0.005, "{pi1}");
}

/// An untwisted strip whose flow is within 3 degrees of across its chord feels a chordwise
/// force along that flow (it damps the fold), for every coefficient model, and the force is
/// continuous through the flow straight across the chord. (Further off the normal the fits
/// lean the resultant ahead of the normal; the module documentation says so.)
#[test]
fn chordwise_force_near_normal_flow_damps() {
    for model in [
        CoefficientModel::Dickinson,
        CoefficientModel::ThinPlate,
        CoefficientModel::RoboFlapper,
    ] {
        let mut w = wing(seed_hand(), FlapLaw::ConstantRate(1.0), 10.0);
        w.air_density = 1.2;
        w.aero_scale = 1.0;
        w.coefficients = model;
        for wn in [-4.0, 4.0] {
            for k in 1..=30 {
                let w2 = 4.0 * (k as f64 * 0.1f64.to_radians()).tan();
                for w2 in [w2, -w2] {
                    let (f2, _) = w.strip_force(w2, wn, (0.0, 1.0));
                    assert!(f2 * w2 > 0.0, "{model:?}: w2 {w2}, wn {wn}: f2 {f2}");
                }
            }
            let (a, _) = w.strip_force(1e-9, wn, (0.0, 1.0));
            let (b, _) = w.strip_force(-1e-9, wn, (0.0, 1.0));
            assert!((a - b).abs() < 1e-6, "{model:?}: {a} vs {b}");
        }
    }
}

#[test]
fn reach_slope_is_the_reach_s_slope() {
    let hand = seed_hand();
    for theta in [0.0, 0.3, 1.2, 1.7, -0.4] {
        let (s, c) = f64::sin_cos(theta);
        let slope = hand.reach(ARM, theta)[1];
        assert!((hand.reach_slope(ARM, s, c) - slope).abs() < 1e-15 * hand.reach(ARM, 0.0)[0]);
    }
}
