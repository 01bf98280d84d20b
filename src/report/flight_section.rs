//! The report's free-flight section: the case the `[simulation]` sets, flown and classed;
//! the level-flight trim with its modes beside Lanchester's phugoid; the safe-zone chart as
//! a table beside what the paper says of it; and the section's plots.

use super::flight_plots;
use super::markdown::num;
use super::{File, ReportError};
use crate::dynamics::free_flight::outcome::Outcome;
use crate::evaluate::free_flight::FreeFlight;
use crate::optimize::Study;
use std::fmt::Write;

/// The plots the section writes, with their captions.
pub const FILES: [(&str, &str); 4] = [
    (
        "flight_trajectory.svg",
        "Free flight: altitude against distance, the fuselage drawn at its pitch",
    ),
    (
        "flight_time.svg",
        "Free flight: airspeed, pitch and angle of attack, altitude",
    ),
    ("flight_side_view.svg", "Free flight: animated side view"),
    ("flight_safe_zone.svg", "Safe-zone chart"),
];

/// The section's SVG files.
pub fn files(study: &Study) -> Result<Vec<File>, ReportError> {
    let Some(flight) = &study.flight else {
        return Ok(Vec::new());
    };
    let name = &study.problem.name;
    let case = &flight.case;
    let label = format!(
        "{name}: {} Hz, tail {} deg",
        num(case.frequency_hz, 1),
        num(case.tail_elevation_deg, 1)
    );
    let mut files = vec![
        (
            FILES[0].0,
            flight_plots::trajectory(FILES[0].0, &format!("{label}: trajectory"), case)?,
        ),
        (
            FILES[1].0,
            flight_plots::time_history(FILES[1].0, &format!("{label}: time history"), case)?,
        ),
        (
            FILES[2].0,
            flight_plots::side_view_animation(FILES[2].0, &format!("{label}: side view"), case)?,
        ),
    ];
    if !flight.safe_zone.is_empty() {
        files.push((
            FILES[3].0,
            flight_plots::safe_zone_chart(FILES[3].0, &format!("{name}: safe-zone chart"), flight)?,
        ));
    }
    Ok(files)
}

/// A short mark for a class in the chart's table.
fn mark(outcome: Outcome) -> &'static str {
    match outcome {
        Outcome::Climb => "climb",
        Outcome::Glide => "glide",
        Outcome::PitchOscillation => "osc",
        Outcome::Flip => "flip",
        Outcome::Crash => "crash",
    }
}

/// The section, when the study flew the design.
pub fn section(out: &mut String, study: &Study) -> std::fmt::Result {
    let Some(flight) = &study.flight else {
        return Ok(());
    };
    let Some(spec) = &study.problem.simulation else {
        return Ok(());
    };
    let a = &spec.airframe;
    writeln!(out, "## Free flight\n")?;
    writeln!(
        out,
        "The whole ornithopter is a rigid body of {} kg (Newton-Euler equations in body axes, \
         attitude as a quaternion, the full inertia matrix with its product term), carried by \
         two wings of {} strips each and a tail plate of {} m^2, {} mm behind the centre of \
         mass. Each strip's force is quasi-steady at its quarter chord, from the velocity of \
         that point: the body's motion, the flap and the pitch. The beat is {}; it flaps from \
         {} deg to {} deg (above horizontal), and grows under the start mask 1 - exp(-{} t). \
         ode_solvers' Dopri5 integrates it at relative tolerance {:.0e}. Wings and tail \
         are massless: only their forces act on the body.\n",
        num(a.mass_kg, 3),
        a.strips,
        num(a.tail_area_m2, 5),
        num(-a.tail_centre_mm[0], 0),
        match spec.flap {
            crate::problem::simulation::FlapSource::Sinusoid =>
                "the sinusoid of Sarda 2022 section 7.3.1",
            crate::problem::simulation::FlapSource::Linkage =>
                "the mechanism's own flap, its crank turned at the beat frequency",
        },
        num(flight.flap_range_deg.0, 2),
        num(flight.flap_range_deg.1, 2),
        num(spec.start_mask_rate_per_s, 2),
        spec.tolerance,
    )?;
    let case = &flight.case;
    let o = &spec.outcome;
    writeln!(
        out,
        "The classes are decided in this order, over the last {} s of the flight. **Flip**: \
         the body's z axis points up at any time. **Crash**: the ground is met, or the mean \
         path descends steeper than {} deg. **Pitch oscillation**: the pitch swings more \
         than {} deg. **Climb**: the mean climb rate is above {} m/s. **Glide**: anything \
         else.\n",
        num(o.judge_window_s, 1),
        num(o.crash_path_angle_deg, 1),
        num(o.max_pitch_swing_deg, 1),
        num(o.climb_rate_m_s, 2),
    )?;
    writeln!(out, "| the flight | value |\n| --- | ---: |")?;
    let rows = [
        ("beat frequency (Hz)", num(case.frequency_hz, 2)),
        ("tail elevation (deg)", num(case.tail_elevation_deg, 2)),
        (
            "outcome",
            format!("{} ({})", case.verdict.outcome.name(), case.verdict.reason),
        ),
        ("final airspeed (m/s)", num(case.final_speed(), 3)),
        (
            "mean climb rate, judged window (m/s)",
            num(case.verdict.mean_climb_rate, 3),
        ),
        (
            "pitch swing, judged window (deg)",
            num(case.verdict.pitch_swing.to_degrees(), 2),
        ),
        ("largest pitch (deg)", num(case.max_pitch_deg(), 2)),
        ("lowest altitude (m)", num(case.min_altitude(), 2)),
    ];
    for (k, v) in rows {
        writeln!(out, "| {k} | {v} |")?;
    }
    writeln!(out)?;
    example_beside_paper(out, flight, spec.paper.as_deref())?;
    trim(out, flight)?;
    chart(
        out,
        flight,
        spec.safe_zone.as_ref().and_then(|z| z.paper.as_deref()),
    )?;
    for (file, caption) in FILES {
        if file != FILES[3].0 || !flight.safe_zone.is_empty() {
            writeln!(out, "![{caption}]({file})\n")?;
        }
    }
    Ok(())
}

fn trim(out: &mut String, flight: &FreeFlight) -> std::fmt::Result {
    match &flight.trim {
        None => Ok(()),
        Some(Err(reason)) => writeln!(out, "### Level flight\n\nNo trim: {reason}.\n"),
        Some(Ok(t)) => {
            writeln!(out, "### Level flight\n")?;
            writeln!(
                out,
                "At {} m/s the beat-averaged forces and pitching moment vanish at **{} Hz**, \
                 tail elevation **{} deg** and pitch (angle of attack) **{} deg**. \
                 Levenberg-Marquardt steps from 24 starts find this root; the averages are over {} samples of a beat. The \
                 residuals are {}, {} and {} m/s^2 (X/m - g sin theta, Z/m + g cos theta, \
                 M/(m c_0)). Beat-averaged, the wings pull {} and {}; the tail pulls {} \
                 and {}.\n",
                num(t.speed_m_s, 2),
                num(t.frequency_hz, 3),
                num(t.tail_elevation_deg, 2),
                num(t.pitch_deg, 2),
                crate::dynamics::free_flight::trim::TRIM_SAMPLES_PER_BEAT,
                sci(t.residual[0]),
                sci(t.residual[1]),
                sci(t.residual[2]),
                newtons(t.wing_force_n[0], "forward", "back"),
                newtons(-t.wing_force_n[1], "up", "down"),
                newtons(t.tail_force_n[0], "forward", "back"),
                newtons(-t.tail_force_n[1], "up", "down"),
            )?;
            writeln!(
                out,
                "| mode | roots (1/s) | natural frequency (rad/s) | damping ratio | period (s) | stable |"
            )?;
            writeln!(out, "| --- | --- | ---: | ---: | ---: | --- |")?;
            for m in &t.modes {
                let root = |r: [f64; 2]| {
                    format!(
                        "{} {} {}i",
                        num(r[0], 4),
                        if r[1] < 0.0 { "-" } else { "+" },
                        num(r[1].abs(), 4)
                    )
                };
                writeln!(
                    out,
                    "| {} | {}, {} | {} | {} | {} | {} |",
                    m.name.replace('_', " "),
                    root(m.roots[0]),
                    root(m.roots[1]),
                    m.natural_frequency_rad_s.map_or("-".into(), |x| num(x, 3)),
                    m.damping_ratio.map_or("-".into(), |x| num(x, 3)),
                    m.period_s.map_or("-".into(), |x| num(x, 3)),
                    if m.stable { "yes" } else { "no" },
                )?;
            }
            let lanchester = std::f64::consts::PI * 2f64.sqrt() * t.speed_m_s
                / crate::dynamics::STANDARD_GRAVITY;
            if let Some(p) = t
                .modes
                .iter()
                .find(|m| m.name == "phugoid")
                .and_then(|m| m.period_s)
            {
                writeln!(
                    out,
                    "\nLanchester's phugoid, which holds speed times lift constant and has no \
                     drag or pitch dynamics, has the period pi sqrt(2) V/g = {} s. The \
                     linearisation's {} s is {}% from it. The difference is the drag, the \
                     beat's thrust changing with speed, and the coupling to the short \
                     period.\n",
                    num(lanchester, 3),
                    num(p, 3),
                    num(100.0 * (p / lanchester - 1.0), 1)
                )?;
            } else {
                writeln!(out)?;
            }
            Ok(())
        }
    }
}

/// `|x|` N with the word for its sign.
fn newtons(x: f64, positive: &str, negative: &str) -> String {
    format!(
        "{} N {}",
        num(x.abs(), 3),
        if x >= 0.0 { positive } else { negative }
    )
}

fn sci(x: f64) -> String {
    format!("{x:.1e}")
}

fn chart(out: &mut String, flight: &FreeFlight, paper: Option<&str>) -> std::fmt::Result {
    if flight.safe_zone.is_empty() {
        return Ok(());
    }
    let (frequencies, tails) = &flight.axes;
    writeln!(out, "### Safe-zone chart\n")?;
    writeln!(
        out,
        "Each cell is one flight from the same throw, with the frequency of its row and the \
         tail elevation of its column (deg). The cells are flown in parallel.\n"
    )?;
    write!(out, "| f (Hz) \\ tail (deg) |")?;
    for e in tails {
        write!(out, " {} |", num(*e, 0))?;
    }
    writeln!(out)?;
    writeln!(out, "| --- |{}", " :---: |".repeat(tails.len()))?;
    for (i, f) in frequencies.iter().enumerate() {
        write!(out, "| {} |", num(*f, 1))?;
        for j in 0..tails.len() {
            let cell = &flight.safe_zone[i * tails.len() + j];
            let m = mark(cell.outcome);
            if cell.outcome.is_safe() {
                write!(out, " **{m}** |")?;
            } else {
                write!(out, " {m} |")?;
            }
        }
        writeln!(out)?;
    }
    let count = |o: Outcome| flight.safe_zone.iter().filter(|c| c.outcome == o).count();
    writeln!(
        out,
        "\n{} cells: {} climb, {} glide (safe, in bold), {} pitch oscillation (osc), {} flip, \
         {} crash.\n",
        flight.safe_zone.len(),
        count(Outcome::Climb),
        count(Outcome::Glide),
        count(Outcome::PitchOscillation),
        count(Outcome::Flip),
        count(Outcome::Crash),
    )?;
    if let Some(paper) = paper {
        writeln!(out, "The paper: {paper}\n")?;
    }
    beside_paper(out, flight)
}

/// The chart against what the paper's text says of it: whether unsafe cells surround the
/// safe ones, and the example case's class beside the seed's level flight and the trim.
fn beside_paper(out: &mut String, flight: &FreeFlight) -> std::fmt::Result {
    let (frequencies, tails) = &flight.axes;
    let columns = tails.len();
    let safe = |i: usize, j: usize| flight.safe_zone[i * columns + j].outcome.is_safe();
    let any_safe = (0..frequencies.len()).any(|i| (0..columns).any(|j| safe(i, j)));
    if !any_safe {
        writeln!(out, "No cell is safe, unlike the paper's chart.\n")?;
    } else {
        // A safe cell is enclosed when an unsafe cell lies beyond it in each of the four
        // directions along its row and column.
        let open: Vec<String> = (0..frequencies.len())
            .flat_map(|i| (0..columns).map(move |j| (i, j)))
            .filter(|&(i, j)| safe(i, j))
            .filter(|&(i, j)| {
                let left = (0..j).any(|k| !safe(i, k));
                let right = (j + 1..columns).any(|k| !safe(i, k));
                let below = (0..i).any(|k| !safe(k, j));
                let above = (i + 1..frequencies.len()).any(|k| !safe(k, j));
                !(left && right && below && above)
            })
            .map(|(i, j)| format!("{} Hz / {} deg", num(frequencies[i], 1), num(tails[j], 0)))
            .collect();
        if open.is_empty() {
            writeln!(
                out,
                "Beside the paper: as in its chart, every safe cell has unsafe cells beyond \
                 it along its row and its column.\n"
            )?;
        } else {
            writeln!(
                out,
                "Beside the paper: its chart has unsafe cases all around the safe ones. Here \
                 {} of the safe cells {} no unsafe cell beyond {} along its row or column, up \
                 to the chart's edge: {}.\n",
                open.len(),
                if open.len() == 1 { "has" } else { "have" },
                if open.len() == 1 { "it" } else { "them" },
                open.join(", ")
            )?;
        }
    }
    Ok(())
}

/// The flown case beside what the paper says of it, and beside the trim.
fn example_beside_paper(
    out: &mut String,
    flight: &FreeFlight,
    paper: Option<&str>,
) -> std::fmt::Result {
    let case = &flight.case;
    if let Some(paper) = paper {
        write!(out, "The paper: {paper} ")?;
    }
    let level = case.verdict.mean_path_angle.to_degrees();
    write!(
        out,
        "Here the flown case, {} Hz with the tail at {} deg, is a {} ({}), on a mean path of \
         {} deg over the judged window. ",
        num(case.frequency_hz, 1),
        num(case.tail_elevation_deg, 0),
        case.verdict.outcome.name().replace('_', " "),
        case.verdict.reason,
        num(level, 1),
    )?;
    if let Some(Ok(t)) = &flight.trim {
        write!(
            out,
            "Level flight at {} m/s needs {} Hz with the tail at {} deg; the flown case \
             ends at {} m/s. ",
            num(t.speed_m_s, 1),
            num(t.frequency_hz, 3),
            num(t.tail_elevation_deg, 2),
            num(case.final_speed(), 2),
        )?;
    }
    writeln!(out, "\n")
}
