//! The report's section on a passive hand wing and its files: the unfolding of the shown
//! design beside a first-principles estimate, the fold equation against seed 002's eq. (3),
//! the acceleration terms, the dimensionless groups (eqs. 9-11) checked against their own
//! printed numbers, every `[[unfold_sweep]]` as a table beside what the paper says, and the
//! simulated unfold time against pi_1 over all sweeps.

use super::markdown::num;
use super::{unfolding_plots, File, ReportError};
use crate::analysis::unfolding::driven_wing;
use crate::dynamics::unfolding::{seed_groups, Inertia, UnfoldingRun, UnfoldingWing};
use crate::evaluate::unfold_sweep::UnfoldSweep;
use crate::evaluate::Evaluation;
use crate::optimize::Study;
use std::f64::consts::PI;
use std::fmt::Write;

/// File names of the sweeps' plots, one pair per sweep: unfold time against the key, and the
/// fold curves overlaid.
pub const SWEEP_FILES: [(&str, &str); crate::problem::unfold_sweep::MAX_UNFOLD_SWEEPS] = [
    ("unfold_sweep_01.svg", "unfold_sweep_01_folds.svg"),
    ("unfold_sweep_02.svg", "unfold_sweep_02_folds.svg"),
    ("unfold_sweep_03.svg", "unfold_sweep_03_folds.svg"),
    ("unfold_sweep_04.svg", "unfold_sweep_04_folds.svg"),
    ("unfold_sweep_05.svg", "unfold_sweep_05_folds.svg"),
    ("unfold_sweep_06.svg", "unfold_sweep_06_folds.svg"),
    ("unfold_sweep_07.svg", "unfold_sweep_07_folds.svg"),
    ("unfold_sweep_08.svg", "unfold_sweep_08_folds.svg"),
    ("unfold_sweep_09.svg", "unfold_sweep_09_folds.svg"),
    ("unfold_sweep_10.svg", "unfold_sweep_10_folds.svg"),
    ("unfold_sweep_11.svg", "unfold_sweep_11_folds.svg"),
    ("unfold_sweep_12.svg", "unfold_sweep_12_folds.svg"),
    ("unfold_sweep_13.svg", "unfold_sweep_13_folds.svg"),
    ("unfold_sweep_14.svg", "unfold_sweep_14_folds.svg"),
    ("unfold_sweep_15.svg", "unfold_sweep_15_folds.svg"),
    ("unfold_sweep_16.svg", "unfold_sweep_16_folds.svg"),
];

/// The design the report shows in front.
fn shown(study: &Study) -> &Evaluation {
    study.search.as_ref().map_or(&study.nominal, |s| &s.best)
}

/// The shown design's hand wing (driven by its flap) and run, when it has one.
fn hand_of(eval: &Evaluation) -> Option<(UnfoldingWing, &UnfoldingRun)> {
    let hand = eval.model.outputs.passive_hand.as_ref()?;
    let run = eval.analysis.unfolding.as_deref()?;
    let wing = driven_wing(&eval.model, hand).ok()?;
    Some((wing, run))
}

/// Wingbeats with three decimals, or that there are none.
fn beats(value: Option<f64>) -> String {
    value.map_or("did not unfold".into(), |v| num(v, 3))
}

/// The steady fold range in degrees, or why there is none.
fn fold_range(run: &UnfoldingRun) -> String {
    match run.steady_fold_range() {
        Some((low, high)) => format!(
            "{} to {}",
            num(low.to_degrees(), 2),
            num(high.to_degrees(), 2)
        ),
        None => "not yet steady".into(),
    }
}

/// "in N wingbeats", or that it did not unfold.
fn in_beats(value: Option<f64>) -> String {
    value.map_or("does not unfold in the simulated wingbeats".into(), |v| {
        format!("unfolds in {} wingbeats", num(v, 3))
    })
}

/// The section (nothing without a passive hand).
pub fn section(out: &mut String, study: &Study) -> std::fmt::Result {
    let eval = shown(study);
    let Some((wing, run)) = hand_of(eval) else {
        return Ok(());
    };
    let f = wing.frequency_hz;
    writeln!(out, "## Passive unfolding\n")?;
    writeln!(
        out,
        "The hand wing is released at rest on its folded stop ({} deg) {} wingbeats after \
         the top of the stroke, and its fold is integrated for {} wingbeats (ode_solvers' \
         Dopri5, relative tolerance 1e-6; every entry into and exit from a stop, and the \
         moment it counts as unfolded, located as roots by the Illinois method). **Unfolded** \
         means the fold angle first within 1 deg of the stop ({} deg). Fold 0 is the hand \
         straight out; 90 deg folded back along the body.\n",
        num(wing.folded.to_degrees(), 1),
        num(wing.release_phase, 3),
        num(wing.wingbeats, 1),
        num(wing.stop.to_degrees(), 1),
    )?;
    let estimate = wing.averaged_unfold_time().map(|t| t * f);
    writeln!(out, "| figure | value |\n| --- | ---: |")?;
    writeln!(
        out,
        "| unfold time (s) | {} |",
        run.unfold_time
            .map_or("did not unfold".into(), |t| num(t, 4))
    )?;
    writeln!(
        out,
        "| unfold time (wingbeats) | {} |",
        beats(run.unfold_wingbeats())
    )?;
    writeln!(
        out,
        "| first-principles estimate (wingbeats) | {} |",
        beats(estimate)
    )?;
    writeln!(
        out,
        "| steady fold: over the last wingbeat, unfolded a wingbeat before it (deg) | {} |",
        fold_range(run)
    )?;
    writeln!(
        out,
        "| deepest excursion past a stop (deg) | {} |",
        num(run.max_penetration.to_degrees(), 3)
    )?;
    writeln!(out, "| impacts on the stops | {} |\n", run.impacts.len())?;
    if let (Some(sim), Some(est)) = (run.unfold_wingbeats(), estimate) {
        writeln!(
            out,
            "**Beside a first-principles estimate.** Driven by the cycle-mean centrifugal \
             moment 1/2 <phi'^2> F'(theta) alone and released at rest, the energy integral \
             1/2 J theta'^2 = 1/2 <phi'^2> (F(theta) - F(theta_0)) gives {} wingbeats; the \
             simulation gives {} ({:+.1} %). The estimate holds the flap rate at its mean \
             square, so it knows nothing of the stroke reversals, where the centrifugal push \
             vanishes, nor of gravity, the air or the release phase; it is the scale the \
             simulation should land near, not a bound.\n",
            num(est, 3),
            num(sim, 3),
            100.0 * (sim - est) / est
        )?;
    }
    equation(out, &wing)?;
    terms(out, run)?;
    air_note(out, &wing, run)?;
    groups(out, &wing, eval)?;
    sweeps(out, study)?;
    writeln!(
        out,
        "![Fold and flap against wingbeats](unfold_fold.svg)\n\n\
         ![Fold acceleration by cause](unfold_terms.svg)\n\n\
         ![Top and front view, animated](unfold_animation.svg)\n"
    )
}

/// The fold equation against seed 002's eq. (3), with both simulated.
fn equation(out: &mut String, wing: &UnfoldingWing) -> std::fmt::Result {
    let m = wing.hand;
    let seed = m.as_seed_eq3(wing.hand_length);
    let slope = |moments: crate::dynamics::unfolding::MassMoments| {
        moments.reach(wing.arm_length, wing.folded)[1]
    };
    write!(
        out,
        "**The fold equation against Stowers & Lentink 2015's eq. (3).** The kinetic energy of the hand is \
         T = 1/2 phi'^2 F(theta) + 1/2 J theta'^2 with F the integral of the squared distance \
         from the flap axis (derivation in `src/dynamics/unfolding.rs`); there is no phi' \
         theta' term, so the flap's angular acceleration does not drive the fold. Lagrange's \
         equation gives J theta'' = 1/2 phi'^2 F'(theta) + gravity + air + stops. With the \
         hand's mass on its leading-edge line, centred at mid-length, and I_yy = J, \
         I_zz - I_xx = J_uu - J_vv about the wrist, this is eq. (3) term for term (checked in \
         the tests). The membrane and spars behind the leading edge add what eq. (3) lacks: \
         a chordwise first moment S_v = {} g mm and a product J_uv = {} g mm², which change \
         F' at the folded angle from {} to {} g mm² (per rad); eq. (3) also has no body \
         pitch.",
        num(m.first_v * 1e6, 3),
        num(m.second_uv * 1e9, 1),
        num(slope(seed) * 1e9, 1),
        num(slope(m) * 1e9, 1),
    )?;
    let mut as_seed = wing.clone();
    as_seed.inertia = Inertia::SeedEq3;
    let mut derived = wing.clone();
    derived.inertia = Inertia::Derived;
    match (derived.simulate(), as_seed.simulate()) {
        (Ok(a), Ok(b)) => writeln!(
            out,
            " Simulated with the derived moments the hand {}; with eq. (3)'s it {}.\n",
            in_beats(a.unfold_wingbeats()),
            in_beats(b.unfold_wingbeats())
        ),
        _ => writeln!(out, "\n"),
    }
}

/// What the air does, in this model, and why it can differ from the seed's.
fn air_note(out: &mut String, wing: &UnfoldingWing, run: &UnfoldingRun) -> std::fmt::Result {
    let air = run.mean_terms_while_unfolding().aero;
    let effect = if air < 0.0 {
        "helps the hand unfold"
    } else {
        "holds the hand back"
    };
    writeln!(
        out,
        "**The air.** Only the air's force along the hand's chord has a moment about the \
         wrist. Here the air {effect} (mean {} rad/s² while unfolding). The hand's twist is {} \
         deg at the fastest flap (the source drives one out of phase with the flap and does not \
         print it). Untwisted, the flap's flow is across the chord and the chordwise force \
         comes from the fold's own motion; Dickinson's fits lean a plate's resultant a little \
         ahead of its normal from about 35 to 87 deg off the chord (C_D cos a - C_L sin a \
         about -0.1 against a C_D of 3), so the drag that should hold a sweeping hand back is \
         outweighed by the fit's lift: the sign of this small term rests on a residual of the \
         fits, which is why it can differ from the source's (which finds the air hinders \
         slightly). Twisted, the hand's lift points along the chord in both half-strokes and \
         sweeps it forward; its moment is then of the order of the centrifugal one (see a \
         twist sweep), because the hand weighs only {} g against the air it moves. Within 5 \
         deg of the flow straight across the chord the lift is tapered to zero (Dickinson's \
         fit leaves 0.10 there, and its jump would act as a negative damper).\n",
        num(air, 1),
        num(wing.twist_amplitude.to_degrees(), 1),
        num(wing.hand.mass * 1e3, 3),
    )
}

/// The mean of each acceleration term while unfolding.
fn terms(out: &mut String, run: &UnfoldingRun) -> std::fmt::Result {
    let t = run.mean_terms_while_unfolding();
    let parts = [
        ("flapping (centrifugal)", t.flapping),
        ("gravity", t.gravity),
        ("air", t.aero),
        ("stops", t.contact),
        ("wrist spring and damper", t.wrist),
    ];
    let scale: f64 = parts.iter().map(|p| p.1.abs()).sum();
    writeln!(
        out,
        "**What unfolds the hand.** Mean fold acceleration of each cause from release to \
         unfolded (negative unfolds):\n\n| cause | mean (rad/s²) | share of the sum of \
         magnitudes |\n| --- | ---: | ---: |"
    )?;
    for (name, value) in parts {
        let share = if scale > 0.0 {
            100.0 * value.abs() / scale
        } else {
            0.0
        };
        writeln!(out, "| {name} | {} | {} % |", num(value, 1), num(share, 1))?;
    }
    writeln!(out)
}

/// Seed 002's groups at the design and in the paper's own two cases.
fn groups(out: &mut String, wing: &UnfoldingWing, eval: &Evaluation) -> std::fmt::Result {
    let figure = |key: &str| eval.figures().si(key);
    let (pi1, pi2) = (figure("pi1"), figure("pi2"));
    let (eq11, _) = seed_groups(2.0, 1.0, 0.1, PI / 9.0, 1.0, 1.0);
    let (r1, r2) = seed_groups(2.5, 2.0 / 3.0, 0.12, PI / 9.0, 14.0, 14.0);
    writeln!(
        out,
        "**Dimensionless groups (Stowers & Lentink 2015, eqs. 9-11).** Eq. (10) as printed, with f_fold = \
         f_flap (the pair then reads as coefficients of (f_flap/f_fold)^2 and 1/f_fold^2), \
         1/AR = chord / hand length = {}: pi_1 = {}, pi_2 = {}, pi_1/pi_2 = {} (f_fold \
         cancels in the ratio). Eq. (11)'s typical case (FR = 2, 1/AR = 1, 20 deg) gives \
         pi_1 = {} (f_flap/f_fold)^2, as printed (-3.9). The representative case of section \
         3.4 (20 deg, 14 Hz, L_hand = 0.12 m, FR = 2.5, 1/AR = 2/3) gives pi_1/pi_2 = {}: the \
         paper prints \"approximately 14\", which does not follow from its own eq. (10); \
         the conclusion it draws (gravity an order of magnitude below flapping) holds the \
         more.\n",
        num(wing.chord / wing.hand_length, 4),
        pi1.map_or("-".into(), |v| num(v, 4)),
        pi2.map_or("-".into(), |v| num(v, 4)),
        match (pi1, pi2) {
            (Some(a), Some(b)) => num(a / b, 2),
            _ => "-".into(),
        },
        num(eq11, 4),
        num(r1 / r2, 2),
    )
}

/// Every sweep as a table beside the paper, and the dimensionless check over all of them.
fn sweeps(out: &mut String, study: &Study) -> std::fmt::Result {
    for (k, sweep) in study.unfold_sweeps.iter().enumerate() {
        let spec = &sweep.spec;
        writeln!(out, "### Sweep: {}\n", spec.title())?;
        if let Some(paper) = &spec.paper {
            let paper = paper.split_whitespace().collect::<Vec<_>>().join(" ");
            writeln!(out, "> Stowers & Lentink 2015: {paper}\n")?;
        }
        writeln!(
            out,
            "| `{}` | unfold time (s) | unfold (wingbeats) | estimate (wingbeats) | steady fold \
             (deg) | pi_1 |\n| ---: | ---: | ---: | ---: | ---: | ---: |",
            spec.key
        )?;
        for p in &sweep.points {
            writeln!(
                out,
                "| {} | {} | {} | {} | {} | {} |",
                num(p.value, 3),
                p.run.unfold_time.map_or("-".into(), |t| num(t, 4)),
                beats(p.run.unfold_wingbeats()),
                beats(p.averaged_wingbeats),
                fold_range(&p.run),
                num(p.groups.0, 3),
            )?;
        }
        writeln!(out)?;
        for (value, why) in &sweep.skipped {
            writeln!(
                out,
                "`{}` = {} is left out: on this design it is not valid ({why}).\n",
                spec.key,
                num(*value, 3)
            )?;
        }
        finding(out, sweep)?;
        let (plot, folds) = SWEEP_FILES[k];
        writeln!(
            out,
            "![{}]({plot})\n\n![fold curves]({folds})\n",
            spec.title()
        )?;
    }
    let points = dimensionless_points(study);
    if points.len() >= 2 {
        let (c, worst) = scaling_fit(&points);
        writeln!(
            out,
            "### Unfold time against pi_1\n\nIf the unfold time is a fixed share of a fold \
             period and f_fold/f_flap grows as sqrt(|pi_1|) (eq. 9 with the fold's \
             acceleration of order one), the wingbeats to unfold go as C / sqrt(|pi_1|). Over \
             the {} sweep points that unfolded, the least-squares C is {} and the worst point \
             departs from it by {} % of its own simulated value.\n\n![Unfold wingbeats against pi_1](unfold_dimensionless.svg)\n",
            points.len(),
            num(c, 3),
            num(100.0 * worst, 1)
        )?;
    }
    Ok(())
}

/// What a sweep shows, in numbers: how far absolute and relative unfold times move.
fn finding(out: &mut String, sweep: &UnfoldSweep) -> std::fmt::Result {
    let done: Vec<(f64, f64, f64)> = sweep
        .points
        .iter()
        .filter_map(|p| Some((p.value, p.run.unfold_time?, p.run.unfold_wingbeats()?)))
        .collect();
    let missing = sweep.points.len() - done.len();
    if done.len() < 2 {
        return writeln!(out, "Fewer than two points unfolded: nothing to compare.\n");
    }
    let span = |f: fn(&(f64, f64, f64)) -> f64| {
        done.iter()
            .map(f)
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
                (lo.min(v), hi.max(v))
            })
    };
    let (t_lo, t_hi) = span(|p| p.1);
    let (b_lo, b_hi) = span(|p| p.2);
    writeln!(
        out,
        "Over this sweep the absolute unfold time runs from {} to {} s (a factor {}) and the \
         relative one from {} to {} wingbeats (a factor {}){}.\n",
        num(t_lo, 4),
        num(t_hi, 4),
        num(t_hi / t_lo, 2),
        num(b_lo, 3),
        num(b_hi, 3),
        num(b_hi / b_lo, 2),
        if missing > 0 {
            format!("; {missing} of its designs did not unfold in the simulated wingbeats")
        } else {
            String::new()
        }
    )
}

/// (|pi_1|, wingbeats, sweep) of every sweep point that unfolded.
fn dimensionless_points(study: &Study) -> Vec<(f64, f64, String)> {
    study
        .unfold_sweeps
        .iter()
        .flat_map(|s| {
            s.points.iter().filter_map(|p| {
                Some((
                    p.groups.0.abs(),
                    p.run.unfold_wingbeats()?,
                    s.spec.title().to_string(),
                ))
            })
        })
        .filter(|p| p.0 > 0.0 && p.0.is_finite())
        .collect()
}

/// The least-squares C of wingbeats = C / sqrt(|pi_1|), and the largest relative departure.
pub fn scaling_fit(points: &[(f64, f64, String)]) -> (f64, f64) {
    let (num_sum, den_sum) = points.iter().fold((0.0, 0.0), |(n, d), p| {
        let x = 1.0 / p.0.sqrt();
        (n + p.1 * x, d + x * x)
    });
    let c = num_sum / den_sum;
    let worst = points
        .iter()
        .map(|p| ((p.1 - c / p.0.sqrt()) / p.1).abs())
        .fold(0.0, f64::max);
    (c, worst)
}

/// The section's plots.
pub fn files(study: &Study) -> Result<Vec<File>, ReportError> {
    let eval = shown(study);
    let Some((wing, run)) = hand_of(eval) else {
        return Ok(Vec::new());
    };
    let name = &study.problem.name;
    let mut files = Vec::new();
    let mut overlaid: Vec<(String, &UnfoldingRun)> = vec![("this design".into(), run)];
    if let Some(nominal) = study
        .search
        .as_ref()
        .and(study.nominal.analysis.unfolding.as_deref())
    {
        overlaid.push(("nominal design".into(), nominal));
    }
    files.push((
        "unfold_fold.svg",
        unfolding_plots::fold_curves(
            "unfold_fold.svg",
            &format!("{name}: fold and flap after release"),
            &overlaid,
        )?,
    ));
    files.push((
        "unfold_terms.svg",
        unfolding_plots::fold_terms(
            "unfold_terms.svg",
            &format!("{name}: fold acceleration by cause"),
            run,
        )?,
    ));
    files.push((
        "unfold_animation.svg",
        unfolding_plots::unfolding_animation(
            "unfold_animation.svg",
            &format!("{name}: the hand unfolding, top and front view"),
            &wing,
            run,
        )?,
    ));
    for (k, sweep) in study.unfold_sweeps.iter().enumerate() {
        let (plot, folds) = SWEEP_FILES[k];
        let points: Vec<(f64, Option<f64>, Option<f64>)> = sweep
            .points
            .iter()
            .map(|p| (p.value, p.run.unfold_wingbeats(), p.averaged_wingbeats))
            .collect();
        files.push((
            plot,
            unfolding_plots::sweep_plot(
                plot,
                &format!("{name}: unfold time against {}", sweep.spec.title()),
                &sweep.spec.key,
                &points,
            )?,
        ));
        let runs: Vec<(String, &UnfoldingRun)> = sweep
            .points
            .iter()
            .map(|p| (format!("{} = {}", sweep.spec.key, num(p.value, 3)), &*p.run))
            .collect();
        files.push((
            folds,
            unfolding_plots::fold_curves(
                folds,
                &format!("{name}: fold after release, {}", sweep.spec.title()),
                &runs,
            )?,
        ));
    }
    let points = dimensionless_points(study);
    if points.len() >= 2 {
        files.push((
            "unfold_dimensionless.svg",
            unfolding_plots::dimensionless(
                "unfold_dimensionless.svg",
                &format!("{name}: simulated unfold time against pi_1"),
                &points,
            )?,
        ));
    }
    Ok(files)
}
