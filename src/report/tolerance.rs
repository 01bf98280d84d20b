//! The manufacturing tolerance of one design in words and tables: the report's "Manufacturing
//! tolerance" section, the whole `tolerance.md` of `flapsynth tolerance`, and its one-screen
//! summary. Everything is read off a [`ToleranceAnalysis`].

use super::markdown::{cell, num, written};
use crate::evaluate::tolerance::{Fraction, Method, Stats, ToleranceAnalysis, STEP_FRACTION};
use crate::optimize::Study;
use std::fmt::Write;

/// The report's section, when the study has a tolerance analysis.
pub fn section(out: &mut String, study: &Study) -> std::fmt::Result {
    match &study.tolerance {
        Some(a) => body(out, a, "##"),
        None => Ok(()),
    }
}

/// `tolerance.md`: the problem's name, then the analysis.
pub fn document(name: &str, analysis: &ToleranceAnalysis) -> String {
    written(|out| {
        writeln!(out, "# Tolerance analysis: {name}\n")?;
        body(out, analysis, "##")
    })
}

fn percent(p: f64) -> String {
    format!("{} %", num(100.0 * p, 2))
}

fn fraction_cells(f: &Fraction) -> String {
    format!(
        "{} ({} of {}) | {} | {} to {}",
        percent(f.fraction),
        f.count,
        f.of,
        percent(f.standard_error),
        percent(f.wilson_low),
        percent(f.wilson_high)
    )
}

fn stats_cells(s: Option<&Stats>, decimals: usize) -> String {
    match s {
        Some(s) => format!(
            "{} | {} | {} | {}",
            num(s.mean, decimals),
            num(s.std, decimals + 1),
            num(s.p01, decimals),
            num(s.p99, decimals)
        ),
        None => "n/a | n/a | n/a | n/a".into(),
    }
}

fn opt(value: Option<f64>, decimals: usize) -> String {
    value.map_or("n/a".into(), |v| num(v, decimals))
}

/// The section's text, under headings of `level` ("##").
pub fn body(out: &mut String, a: &ToleranceAnalysis, level: &str) -> std::fmt::Result {
    writeln!(out, "{level} Manufacturing tolerance\n")?;
    writeln!(
        out,
        "Of the {}: {} builds, each toleranced dimension drawn independently with {}; seed {}. \
         Build i draws from a random stream seeded by (seed, i) alone, so the numbers are the \
         same for any number of threads.\n",
        a.design,
        a.samples,
        a.distribution.meaning(),
        a.seed
    )?;
    writeln!(out, "| dimension | unit | drawn | tolerance t | sigma | mean drawn deviation | its standard deviation |")?;
    writeln!(out, "| --- | --- | ---: | ---: | ---: | ---: | ---: |")?;
    for d in &a.dimensions {
        writeln!(
            out,
            "| `{}` | {} | {} | {} | {} | {} | {} |",
            d.key,
            d.unit,
            num(d.drawn, 3),
            num(d.tolerance, 4),
            num(d.sigma, 5),
            num(d.sample_mean, 5),
            num(d.sample_std, 5)
        )?;
    }
    writeln!(out)?;
    let u = &a.unassembled;
    writeln!(
        out,
        "Builds that cannot be assembled over the whole turn: {} of {} ({}, Wilson 95 % {} to \
         {}). They are failures: each counts as breaking every margin below, and the \
         statistics of figures and margins are those of the {} builds that assemble.{}\n",
        u.count,
        u.of,
        percent(u.fraction),
        percent(u.wilson_low),
        percent(u.wilson_high),
        u.of - u.count,
        a.first_failure.as_ref().map_or(String::new(), |f| format!(
            " The first failure: {}.",
            cell(f)
        ))
    )?;
    writeln!(out, "{level}# Constraint margins\n")?;
    let robust = a.robust_k;
    write!(
        out,
        "| margin | unit | nominal | mean | std | 1st pct | 99th pct | broken | s.e. | Wilson 95 % \
         | linearised std | linearised broken | gap (s.e.) |"
    )?;
    if let Some(k) = robust {
        write!(out, " robust margin m - {} sigma |", num(k, 2))?;
    }
    writeln!(out)?;
    write!(
        out,
        "| --- | --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | --- | ---: | ---: | ---: |"
    )?;
    if robust.is_some() {
        write!(out, " ---: |")?;
    }
    writeln!(out)?;
    for m in &a.margins {
        write!(
            out,
            "| `{}` | {} | {} | {} | {} | {} | {} | {} |",
            m.name,
            m.unit,
            num(m.nominal, 4),
            stats_cells(m.stats.as_ref(), 4),
            fraction_cells(&m.broken),
            opt(m.linear_std, 5),
            m.linear_broken.map_or("n/a".into(), percent),
            opt(m.gap_standard_errors, 2)
        )?;
        if robust.is_some() {
            write!(out, " {} |", opt(m.robust_margin, 4))?;
        }
        writeln!(out)?;
    }
    write!(
        out,
        "| any margin | | | | | | | {} | | {} | |",
        fraction_cells(&a.any_broken),
        a.linear_any_broken.map_or("n/a".into(), |(lo, hi)| format!(
            "{} to {}",
            percent(lo),
            percent(hi)
        ))
    )?;
    if robust.is_some() {
        write!(out, " |")?;
    }
    writeln!(out, "\n")?;
    writeln!(
        out,
        "A margin is broken when it is below zero or the build cannot be assembled. The \
         standard error is sqrt(p (1 - p) / n) of the fraction p of n builds; the Wilson \
         interval is the 95 % score interval. Percentiles interpolate linearly between the \
         sorted values x_0..x_(n-1) at rank (n - 1) p; the standard deviation divides by \
         n - 1. The linearised prediction is independent of the builds: sigma_m^2 = sum_i \
         (dm/dd_i)^2 sigma_i^2 from the sensitivities below, and the margin taken as normal \
         breaks in Phi(-m / sigma_m) of builds; the gap is the builds' fraction less that, in \
         standard errors. For any margin, the linearisation bounds the fraction between the \
         largest single fraction and the sum of all.{}\n",
        match robust {
            Some(k) => format!(
                " The search held every margin at m - {} sigma_m >= 0 (robust_k), so these \
                 robust margins are its constraints.",
                num(k, 2)
            ),
            None => String::new(),
        }
    )?;
    writeln!(out, "{level}# Figures\n")?;
    writeln!(
        out,
        "| figure | unit | nominal | mean | std | 1st pct | 99th pct | linearised std |"
    )?;
    writeln!(
        out,
        "| --- | --- | ---: | ---: | ---: | ---: | ---: | ---: |"
    )?;
    for f in &a.figures {
        writeln!(
            out,
            "| {} | {} | {} | {} | {} |",
            cell(&f.label),
            f.unit,
            num(f.nominal, 4),
            stats_cells(f.stats.as_ref(), 4),
            opt(f.linear_std, 5)
        )?;
    }
    writeln!(out)?;
    writeln!(out, "{level}# Sensitivities\n")?;
    writeln!(
        out,
        "Per unit of each dimension (a margin's or figure's unit per mm or deg). Marked * where \
         the closed form gives it (the four-bar's transmission-angle extremes, at crank angles \
         0 and 180 deg, from cos mu = (b^2 + c^2 - (d -+ a)^2) / (2 b c)); otherwise central \
         differences with the step {STEP_FRACTION} t of each dimension.\n"
    )?;
    write!(out, "| quantity |")?;
    for d in &a.dimensions {
        write!(out, " `{}` |", d.key)?;
    }
    writeln!(out)?;
    write!(out, "| --- |")?;
    for _ in &a.dimensions {
        write!(out, " ---: |")?;
    }
    writeln!(out)?;
    let rows = a
        .margins
        .iter()
        .map(|m| (format!("margin `{}`", m.name), &m.sensitivities))
        .chain(a.figures.iter().map(|f| (cell(&f.label), &f.sensitivities)));
    for (label, row) in rows {
        // Figures that no dimension moves are left out.
        if row.iter().all(|s| s.value.is_some_and(|v| v.abs() < 1e-12)) {
            continue;
        }
        write!(out, "| {label} |")?;
        for s in row {
            let mark = if s.method == Method::Analytic {
                "*"
            } else {
                ""
            };
            write!(out, " {}{mark} |", opt(s.value, 5))?;
        }
        writeln!(out)?;
    }
    writeln!(out)
}

/// The one-screen summary printed by `flapsynth tolerance`.
pub fn summary(name: &str, a: &ToleranceAnalysis) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "{name}: tolerance of the {}, {} builds ({}), seed {}",
        a.design,
        a.samples,
        a.distribution.meaning(),
        a.seed
    );
    let dims: Vec<String> = a
        .dimensions
        .iter()
        .map(|d| format!("{} ±{} {}", d.key, d.tolerance, d.unit))
        .collect();
    let _ = writeln!(s, "dimensions: {}", dims.join(", "));
    let _ = writeln!(
        s,
        "cannot be assembled: {} of {} ({})",
        a.unassembled.count,
        a.unassembled.of,
        percent(a.unassembled.fraction)
    );
    let _ = writeln!(
        s,
        "{:<28} {:>10} {:>10} {:>18} {:>12} {:>11}",
        "margin", "nominal", "std", "broken (± s.e.)", "linearised", "lin. std"
    );
    for m in &a.margins {
        let _ = writeln!(
            s,
            "{:<28} {:>10} {:>10} {:>18} {:>12} {:>11}",
            m.name,
            num(m.nominal, 4),
            m.stats.as_ref().map_or("n/a".into(), |st| num(st.std, 5)),
            format!(
                "{} ± {}",
                percent(m.broken.fraction),
                percent(m.broken.standard_error)
            ),
            m.linear_broken.map_or("n/a".into(), percent),
            opt(m.linear_std, 5)
        );
    }
    let _ = writeln!(
        s,
        "{:<28} {:>10} {:>10} {:>18} {:>12}",
        "any margin",
        "",
        "",
        format!(
            "{} ± {}",
            percent(a.any_broken.fraction),
            percent(a.any_broken.standard_error)
        ),
        a.linear_any_broken.map_or("n/a".into(), |(lo, hi)| format!(
            "{}..{}",
            num(100.0 * lo, 1),
            num(100.0 * hi, 1)
        ))
    );
    if let Some(k) = a.robust_k {
        let held: Vec<String> = a
            .margins
            .iter()
            .map(|m| format!("{} {}", m.name, opt(m.robust_margin, 4)))
            .collect();
        let _ = writeln!(s, "robust margins (m - {k} sigma): {}", held.join(", "));
    }
    s
}

/// `tolerance.json`: `schema_version`, the problem's `name`, and the analysis
/// ([`crate::evaluate::tolerance::to_json`]), pretty-printed.
pub fn json(study: &Study, analysis: &ToleranceAnalysis) -> String {
    let mut value = crate::evaluate::tolerance::to_json(analysis);
    if let serde_json::Value::Object(object) = &mut value {
        object.insert(
            "schema_version".into(),
            serde_json::Value::from(super::json::SCHEMA_VERSION),
        );
        object.insert(
            "name".into(),
            serde_json::Value::from(study.problem.name.clone()),
        );
    }
    serde_json::to_string_pretty(&value).unwrap_or_else(|_| "{}".into())
}
