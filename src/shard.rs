//! Sharded runs: the report's embarrassingly parallel work split over separate processes
//! (`flapsynth run FILE --shard I/N`) and put back together (`flapsynth merge DIR`).
//!
//! Every shard repeats the study's serial part ([`Study::design_only`] with its search: the
//! nominal evaluation and the search are deterministic, so every shard reports the same
//! design) and then computes only its block of each stage's work units: the sweep's operating
//! points, the map's lines (their points and each line's refined resonance), the unfold
//! sweeps' values, the safe-zone chart's cells, the tolerance builds and the sensitivities'
//! central-difference sides. Block `I` of `N` of a list of `M` units is
//! `I M / N .. (I + 1) M / N`: contiguous, sizes differing by at most one. A shard's results go
//! into one JSON file ([`ShardFile`]), written aside and renamed into place, holding the
//! problem file's text, so that [`merge`] needs nothing else: it checks that the shards are
//! one whole set of one problem, makes the serial part again (its search too: the search's
//! record, every evaluation and the front, is what the report shows of it, and repeating the
//! search reproduces it exactly), checks that it reports the design every shard reported, and
//! fills each stage from the units in order with the stages' own assembly, so the study is
//! the one an unsharded run makes, number for number.
//!
//! Every number of a unit is written as [`Exact`]: a JSON number that reads back to the same
//! bits (serde_json's `float_roundtrip`), a non-finite value as a string.

use crate::dynamics::free_flight::outcome::Outcome;
use crate::dynamics::unfolding::{FoldTerms, Impact, UnfoldingRun, UnfoldingSample};
use crate::evaluate::tolerance::Build;
use crate::evaluate::{free_flight, map, sweep, tolerance, unfold_sweep, Evaluation};
use crate::optimize::{Study, StudyError};
use crate::problem::{name_problem, Problem};
use rayon::prelude::*;
use serde::{Deserialize, Deserializer, Serialize, Serializer};
use std::fs;
use std::ops::Range;
use std::path::{Path, PathBuf};

/// The `format` every shard file carries.
pub const FORMAT: &str = "flapsynth shard";
/// The version of the shard file's layout.
pub const FORMAT_VERSION: u32 = 1;
/// The most shards a run may be split into.
pub const MAX_SHARDS: usize = 10_000;
/// The largest shard file read, bytes.
pub const MAX_SHARD_FILE_BYTES: u64 = 1 << 32;

/// Shard `index` (from 0) of `count`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    /// Which shard, from 0.
    pub index: usize,
    /// How many shards in all, 1 to [`MAX_SHARDS`].
    pub count: usize,
}

impl Shard {
    /// This shard's block of a list of `units`: `index units / count .. (index + 1) units /
    /// count`.
    pub fn block(self, units: usize) -> Range<usize> {
        self.index * units / self.count..(self.index + 1) * units / self.count
    }

    /// The name of this shard's file of the problem `name`: `<name>.shard-<I>-of-<N>.json`.
    pub fn file_name(self, name: &str) -> String {
        format!("{name}.shard-{}-of-{}.json", self.index, self.count)
    }
}

/// `I/N` as a [`Shard`]: I from 0 to N - 1, N from 1 to [`MAX_SHARDS`].
pub fn parse_shard(text: &str) -> Result<Shard, String> {
    let usage = "give I/N, shard I of N with I from 0 to N - 1 (as 0/4, 1/4, 2/4, 3/4)";
    let Some((i, n)) = text.split_once('/') else {
        return Err(format!("{text:?} is not I/N: {usage}"));
    };
    let whole = |s: &str| s.parse::<usize>().ok().filter(|_| !s.starts_with('+'));
    let (Some(index), Some(count)) = (whole(i), whole(n)) else {
        return Err(format!("{text:?}: I and N must be whole numbers: {usage}"));
    };
    if count == 0 || count > MAX_SHARDS {
        return Err(format!(
            "{text:?}: N must be from 1 to {MAX_SHARDS} shards: {usage}"
        ));
    }
    if index >= count {
        return Err(format!(
            "{text:?}: I must be below N (the shards of {count} are 0 to {}): {usage}",
            count - 1
        ));
    }
    Ok(Shard { index, count })
}

/// A number that reads back to the same bits: finite as a JSON number, else the string
/// `"NaN"`, `"inf"` or `"-inf"`.
#[derive(Debug, Clone, Copy)]
pub struct Exact(pub f64);

impl PartialEq for Exact {
    fn eq(&self, other: &Exact) -> bool {
        self.0.to_bits() == other.0.to_bits() || (self.0.is_nan() && other.0.is_nan())
    }
}

impl Serialize for Exact {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let x = self.0;
        if x.is_finite() {
            serializer.serialize_f64(x)
        } else if x.is_nan() {
            serializer.serialize_str("NaN")
        } else if x > 0.0 {
            serializer.serialize_str("inf")
        } else {
            serializer.serialize_str("-inf")
        }
    }
}

impl<'de> Deserialize<'de> for Exact {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Exact, D::Error> {
        struct Visitor;
        impl serde::de::Visitor<'_> for Visitor {
            type Value = Exact;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a number, or \"NaN\", \"inf\" or \"-inf\"")
            }
            fn visit_f64<E: serde::de::Error>(self, v: f64) -> Result<Exact, E> {
                Ok(Exact(v))
            }
            fn visit_u64<E: serde::de::Error>(self, v: u64) -> Result<Exact, E> {
                Ok(Exact(v as f64))
            }
            fn visit_i64<E: serde::de::Error>(self, v: i64) -> Result<Exact, E> {
                Ok(Exact(v as f64))
            }
            fn visit_str<E: serde::de::Error>(self, v: &str) -> Result<Exact, E> {
                match v {
                    "NaN" => Ok(Exact(f64::NAN)),
                    "inf" => Ok(Exact(f64::INFINITY)),
                    "-inf" => Ok(Exact(f64::NEG_INFINITY)),
                    _ => Err(E::invalid_value(serde::de::Unexpected::Str(v), &self)),
                }
            }
        }
        deserializer.deserialize_any(Visitor)
    }
}

fn exact(x: f64) -> Exact {
    Exact(x)
}

fn exact_option(x: Option<f64>) -> Option<Exact> {
    x.map(Exact)
}

/// One shard's results of one stage: its block of the stage's unit list.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Slice<T> {
    /// The units of the whole stage.
    pub units: usize,
    /// The first unit of the block.
    pub first: usize,
    /// The block's results, in order.
    pub results: Vec<T>,
}

/// One operating point of the sweep.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(non_snake_case)]
pub struct SweepUnit {
    /// N.
    pub mean_lift_N: Exact,
    /// N.
    pub peak_lift_N: Exact,
    /// N.
    pub mean_thrust_N: Exact,
}

/// One line of the map: its points (figures, or why the point failed) and its resonance.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MapLineUnit {
    /// Stroke amplitude, mean lift, mean input power and kinematic phase of each point.
    pub points: Vec<Result<[Option<Exact>; 4], String>>,
    /// The line's refined resonance: (other key's value, frequency, amplitude, refined).
    pub resonance: Option<(Exact, Exact, Exact, bool)>,
}

/// One value of an unfold sweep: its hand's run, or why the value is not a valid design.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum UnfoldUnit {
    /// The run.
    Run(RunUnit),
    /// Why the value was skipped.
    Skipped(String),
}

/// An [`UnfoldingRun`], every number exact. A sample is (time, flap, flap rate, twist, fold,
/// fold rate, the five fold terms: flapping, gravity, aero, contact, wrist; axial force).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RunUnit {
    /// Hz.
    pub frequency_hz: Exact,
    /// rad.
    pub stop: Exact,
    /// The output samples.
    pub samples: Vec<[Exact; 12]>,
    /// The integrator's steps: (time, fold, fold rate).
    pub steps: Vec<[Exact; 3]>,
    /// The impacts: (time, fold rate, whether at the unfolded stop).
    pub impacts: Vec<(Exact, Exact, bool)>,
    /// s.
    pub unfold_time: Option<Exact>,
    /// rad.
    pub max_penetration: Exact,
    /// Regime changes.
    pub events: usize,
}

impl RunUnit {
    fn of(run: &UnfoldingRun) -> RunUnit {
        RunUnit {
            frequency_hz: exact(run.frequency_hz),
            stop: exact(run.stop),
            samples: run
                .samples
                .iter()
                .map(|s| {
                    let t = &s.terms;
                    [
                        s.time,
                        s.flap,
                        s.flap_rate,
                        s.twist,
                        s.fold,
                        s.fold_rate,
                        t.flapping,
                        t.gravity,
                        t.aero,
                        t.contact,
                        t.wrist,
                        s.axial_force,
                    ]
                    .map(Exact)
                })
                .collect(),
            steps: run
                .steps
                .iter()
                .map(|&(t, f, r)| [t, f, r].map(Exact))
                .collect(),
            impacts: run
                .impacts
                .iter()
                .map(|i| (exact(i.time), exact(i.fold_rate), i.unfolded_stop))
                .collect(),
            unfold_time: exact_option(run.unfold_time),
            max_penetration: exact(run.max_penetration),
            events: run.events,
        }
    }

    fn run(&self) -> UnfoldingRun {
        UnfoldingRun {
            frequency_hz: self.frequency_hz.0,
            stop: self.stop.0,
            samples: self
                .samples
                .iter()
                .map(|s| {
                    let v = s.map(|x| x.0);
                    UnfoldingSample {
                        time: v[0],
                        flap: v[1],
                        flap_rate: v[2],
                        twist: v[3],
                        fold: v[4],
                        fold_rate: v[5],
                        terms: FoldTerms {
                            flapping: v[6],
                            gravity: v[7],
                            aero: v[8],
                            contact: v[9],
                            wrist: v[10],
                        },
                        axial_force: v[11],
                    }
                })
                .collect(),
            steps: self
                .steps
                .iter()
                .map(|s| (s[0].0, s[1].0, s[2].0))
                .collect(),
            impacts: self
                .impacts
                .iter()
                .map(|&(time, fold_rate, unfolded_stop)| Impact {
                    time: time.0,
                    fold_rate: fold_rate.0,
                    unfolded_stop,
                })
                .collect(),
            unfold_time: self.unfold_time.map(|t| t.0),
            max_penetration: self.max_penetration.0,
            events: self.events,
        }
    }
}

/// A flight's class by its JSON name.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct OutcomeName(pub Outcome);

impl Serialize for OutcomeName {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        serializer.serialize_str(self.0.name())
    }
}

impl<'de> Deserialize<'de> for OutcomeName {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<OutcomeName, D::Error> {
        let name = String::deserialize(deserializer)?;
        Outcome::ALL
            .into_iter()
            .find(|o| o.name() == name)
            .map(OutcomeName)
            .ok_or_else(|| serde::de::Error::custom(format!("{name:?} is not a flight's class")))
    }
}

/// One cell of the safe-zone chart.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ChartUnit {
    /// The class.
    pub outcome: OutcomeName,
    /// Why, in words.
    pub reason: String,
    /// m/s.
    pub final_speed_m_s: Exact,
    /// m/s.
    pub mean_climb_rate_m_s: Exact,
}

/// A tolerance build's (or a central-difference side's) figures and margins.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BuildUnit {
    /// The figures, each where the build gives it.
    pub figures: Vec<Option<Exact>>,
    /// The margins.
    pub margins: Vec<Exact>,
}

impl BuildUnit {
    fn of(b: &Build) -> BuildUnit {
        BuildUnit {
            figures: b.figures.iter().map(|&f| exact_option(f)).collect(),
            margins: b.margins.iter().map(|&m| Exact(m)).collect(),
        }
    }

    fn build(&self) -> Build {
        Build {
            figures: self.figures.iter().map(|f| f.map(|x| x.0)).collect(),
            margins: self.margins.iter().map(|m| m.0).collect(),
        }
    }
}

/// Every stage's slice of one shard.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Stages {
    /// The sweep's operating points.
    pub sweep: Slice<SweepUnit>,
    /// The map's lines.
    pub map: Slice<MapLineUnit>,
    /// The unfold sweeps' values.
    pub unfold_sweep: Slice<UnfoldUnit>,
    /// The safe-zone chart's cells.
    pub safe_zone: Slice<ChartUnit>,
    /// The tolerance builds: figures and margins, or why the build cannot be evaluated.
    pub tolerance_builds: Slice<Result<BuildUnit, String>>,
    /// The sensitivities' central-difference sides (none where a side cannot be evaluated).
    pub tolerance_sides: Slice<Option<BuildUnit>>,
}

/// The design a study reports, by its design variables' exact values (none without a search),
/// so that a merge can check every shard reported the same.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DesignDigest {
    /// "optimum" or "nominal design".
    pub design: String,
    /// Each design variable's name and value, in the problem's order.
    pub variables: Vec<(String, Exact)>,
}

impl DesignDigest {
    /// The digest of the design `study` reports.
    pub fn of(study: &Study) -> DesignDigest {
        match &study.search {
            Some(search) => DesignDigest {
                design: "optimum".into(),
                variables: search
                    .variables
                    .iter()
                    .map(|v| (v.name.clone(), Exact(v.value)))
                    .collect(),
            },
            None => DesignDigest {
                design: "nominal design".into(),
                variables: Vec::new(),
            },
        }
    }
}

/// One shard's file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ShardFile {
    /// [`FORMAT`].
    pub format: String,
    /// [`FORMAT_VERSION`].
    pub format_version: u32,
    /// The version of flapsynth that wrote it.
    pub flapsynth_version: String,
    /// The problem file's path, as given on the command line.
    pub problem_path: String,
    /// The problem file's text.
    pub problem_text: String,
    /// This shard, from 0.
    pub shard: usize,
    /// Shards in all.
    pub shards: usize,
    /// The design every shard reports.
    pub design: DesignDigest,
    /// This shard's results.
    pub stages: Stages,
}

/// Why shards cannot be written or merged.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ShardError {
    /// A file or folder could not be read or written.
    #[error("cannot {action} {path}: {reason}")]
    Io {
        /// What was being done.
        action: &'static str,
        /// Where.
        path: PathBuf,
        /// Why, in words.
        reason: String,
    },
    /// The problem's name cannot name a shard file.
    #[error("the name {name:?} {why}")]
    Name {
        /// The name.
        name: String,
        /// Why not.
        why: String,
    },
    /// Something that is not a flapsynth shard file stands where the shard file would go.
    #[error(
        "{path} {why}; flapsynth replaces only its own shard files: move it, or choose another \
         --out"
    )]
    Occupied {
        /// The shard file's place.
        path: PathBuf,
        /// What stands there.
        why: String,
    },
    /// The shards in a folder are not one whole set of one problem, or one is not a shard.
    #[error("merge: {0}")]
    Merge(String),
}

fn io_error<'a>(
    action: &'static str,
    path: &'a Path,
) -> impl FnOnce(std::io::Error) -> ShardError + 'a {
    move |e| ShardError::Io {
        action,
        path: path.to_path_buf(),
        reason: plain_reason(&e),
    }
}

/// An I/O error in words, without the operating system's error number.
fn plain_reason(e: &std::io::Error) -> String {
    let text = e.to_string();
    text.split(" (os error")
        .next()
        .unwrap_or(&text)
        .to_lowercase()
}

/// Why a merge fails: the shards, or the study made again from them.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum MergeError {
    /// The shards.
    #[error("{0}")]
    Shards(#[from] ShardError),
    /// The study.
    #[error("{0}")]
    Study(#[from] StudyError),
}

/// The design `study` reports.
fn shown(study: &Study) -> &Evaluation {
    study.search.as_ref().map_or(&study.nominal, |s| &s.best)
}

/// The results of `shard`'s block of a stage of `units` units, each computed by `unit` in
/// parallel and collected in order (the first failure in that order, when one fails).
fn slice<T: Send, E: Send>(
    units: usize,
    shard: Shard,
    unit: impl Fn(usize) -> Result<T, E> + Sync + Send,
) -> Result<Slice<T>, E> {
    let block = shard.block(units);
    let results: Vec<Result<T, E>> = block.clone().into_par_iter().map(unit).collect();
    Ok(Slice {
        units,
        first: block.start,
        results: results.into_iter().collect::<Result<_, _>>()?,
    })
}

/// Shard `shard` of the study of `problem` (read from `path`, whose text is `text`): the
/// serial part, then the shard's block of every stage, in the order a run makes the stages
/// (the first failure in that order is the error a run of the whole study gives).
pub fn run_shard(
    problem: &Problem,
    path: &str,
    text: &str,
    shard: Shard,
) -> Result<ShardFile, StudyError> {
    let study = Study::design_only(problem, true)?;
    let stages = compute(&study, shard)?;
    Ok(ShardFile {
        format: FORMAT.into(),
        format_version: FORMAT_VERSION,
        flapsynth_version: env!("CARGO_PKG_VERSION").into(),
        problem_path: path.into(),
        problem_text: text.into(),
        shard: shard.index,
        shards: shard.count,
        design: DesignDigest::of(&study),
        stages,
    })
}

/// `shard`'s block of every stage of the study whose serial part is `study`.
fn compute(study: &Study, shard: Shard) -> Result<Stages, StudyError> {
    let problem = &study.problem;
    let spec = &shown(study).spec;
    let cases = sweep::cases_of(problem);
    let sweep = slice(cases.len(), shard, |k| {
        sweep::point(spec, problem, cases[k]).map(|p| SweepUnit {
            mean_lift_N: exact(p.mean_lift_N),
            peak_lift_N: exact(p.peak_lift_N),
            mean_thrust_N: exact(p.mean_thrust_N),
        })
    })
    .map_err(StudyError::Sweep)?;
    let lines = problem.map.as_ref().map_or(0, map::line_count);
    let map = slice(lines, shard, |line| {
        let spec_of_map = problem.map.as_ref().expect("a map has lines");
        let l = map::map_line(problem, spec, spec_of_map, line);
        Ok::<_, StudyError>(MapLineUnit {
            points: l
                .points
                .into_iter()
                .map(|p| p.map(|v| v.map(exact_option)))
                .collect(),
            resonance: l.resonance.map(|r| {
                (
                    exact(r.at),
                    exact(r.frequency_hz),
                    exact(r.stroke_amplitude_deg),
                    r.refined,
                )
            }),
        })
    })?;
    let jobs = unfold_sweep::jobs(&problem.unfold_sweeps);
    let unfold_sweep = slice(jobs.len(), shard, |k| {
        let (i, value) = jobs[k];
        unfold_sweep::point(spec, &problem.unfold_sweeps[i].key, value).map(|p| match p {
            Ok(p) => UnfoldUnit::Run(RunUnit::of(&p.run)),
            Err(why) => UnfoldUnit::Skipped(why),
        })
    })
    .map_err(StudyError::Nominal)?;
    let safe_zone = match &problem.simulation {
        Some(simulation) => {
            let bird = free_flight::ornithopter(simulation, &shown(study).model)
                .map_err(StudyError::Nominal)?;
            let cells = free_flight::chart_cells(simulation);
            slice(cells.len(), shard, |k| {
                free_flight::chart_cell(simulation, &bird, cells[k]).map(|c| ChartUnit {
                    outcome: OutcomeName(c.outcome),
                    reason: c.reason,
                    final_speed_m_s: exact(c.final_speed_m_s),
                    mean_climb_rate_m_s: exact(c.mean_climb_rate_m_s),
                })
            })
            .map_err(|e| StudyError::Nominal(crate::evaluate::EvaluationError::Flight(e)))?
        }
        None => empty(shard),
    };
    let (tolerance_builds, tolerance_sides) = match &problem.tolerance {
        Some(spec_of_tolerance) => {
            let (settings, design, _) = study.tolerance_design();
            let setting = tolerance::Setting::of(problem, &settings);
            let plan = tolerance::plan(&setting, design).map_err(StudyError::Nominal)?;
            let builds = slice(spec_of_tolerance.samples, shard, |i| {
                Ok::<_, StudyError>(
                    tolerance::build(&setting, design, spec_of_tolerance, &plan, i as u64)
                        .map(|b| BuildUnit::of(&b)),
                )
            })?;
            let sides = slice(tolerance::side_count(spec_of_tolerance), shard, |k| {
                Ok::<_, StudyError>(
                    tolerance::difference_side(
                        &setting,
                        design,
                        spec_of_tolerance,
                        &plan.keys,
                        &plan.margin_names,
                        k,
                    )
                    .map(|b| BuildUnit::of(&b)),
                )
            })?;
            (builds, sides)
        }
        None => (empty(shard), empty(shard)),
    };
    Ok(Stages {
        sweep,
        map,
        unfold_sweep,
        safe_zone,
        tolerance_builds,
        tolerance_sides,
    })
}

/// The slice of a stage the problem does not have.
fn empty<T>(shard: Shard) -> Slice<T> {
    Slice {
        units: 0,
        first: shard.block(0).start,
        results: Vec::new(),
    }
}

/// Check before any work that shard `shard` of the problem `name` can be written in `dir`: a
/// plain name, nothing but a flapsynth shard file at its place, and a folder that can be
/// written (`dir`, or the nearest folder above it, where it would be made). Returns the
/// shard file's path.
pub fn preflight(dir: &Path, name: &str, shard: Shard) -> Result<PathBuf, ShardError> {
    if let Some(why) = name_problem(name) {
        return Err(ShardError::Name {
            name: name.to_string(),
            why,
        });
    }
    let target = dir.join(shard.file_name(name));
    let mut existing = dir;
    loop {
        match fs::metadata(existing) {
            Ok(meta) if meta.is_dir() => break,
            Ok(_) => {
                return Err(ShardError::Io {
                    action: "write in",
                    path: existing.to_path_buf(),
                    reason: "it is a file, not a folder (--out)".into(),
                })
            }
            Err(_) => match existing.parent() {
                Some(parent) if !parent.as_os_str().is_empty() => existing = parent,
                _ => {
                    existing = Path::new(".");
                    break;
                }
            },
        }
    }
    if let Some(why) = foreign(&target) {
        return Err(ShardError::Occupied { path: target, why });
    }
    let probe = existing.join(format!(".{name}.probe-{}", std::process::id()));
    fs::create_dir(&probe).map_err(io_error("write in", existing))?;
    let _ = fs::remove_dir(&probe);
    Ok(target)
}

/// Why what stands at `path` is not a flapsynth shard file (`None`: nothing, or a shard).
fn foreign(path: &Path) -> Option<String> {
    let meta = match fs::symlink_metadata(path) {
        Ok(meta) => meta,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return None,
        Err(e) => return Some(format!("cannot be inspected ({})", plain_reason(&e))),
    };
    if !meta.is_file() {
        return Some("is not a file".into());
    }
    match read_shard(path) {
        Ok(_) => None,
        Err(_) => Some("is not a flapsynth shard file".into()),
    }
}

/// Write `file` as its shard file of the problem `name` in `dir` (made when missing): written
/// aside as a hidden file, then renamed into place, never replacing anything but a flapsynth
/// shard file. Returns its path.
pub fn write_shard(dir: &Path, name: &str, file: &ShardFile) -> Result<PathBuf, ShardError> {
    let shard = Shard {
        index: file.shard,
        count: file.shards,
    };
    let target = preflight(dir, name, shard)?;
    fs::create_dir_all(dir).map_err(io_error("make", dir))?;
    let text = serde_json::to_string(file).map_err(|e| ShardError::Io {
        action: "write",
        path: target.clone(),
        reason: e.to_string(),
    })?;
    let aside = dir.join(format!(
        ".{}.partial-{}",
        shard.file_name(name),
        std::process::id()
    ));
    let written = fs::write(&aside, text.as_bytes())
        .map_err(io_error("write", &aside))
        .and_then(|_| {
            if let Some(why) = foreign(&target) {
                return Err(ShardError::Occupied {
                    path: target.clone(),
                    why,
                });
            }
            fs::rename(&aside, &target).map_err(io_error("write", &target))
        });
    if written.is_err() {
        let _ = fs::remove_file(&aside);
    }
    written.map(|_| target)
}

/// The shard file at `path`, read and parsed (its own errors in words).
fn read_shard(path: &Path) -> Result<ShardFile, String> {
    let meta = fs::metadata(path).map_err(|e| plain_reason(&e))?;
    if meta.len() > MAX_SHARD_FILE_BYTES {
        return Err(format!(
            "larger than {MAX_SHARD_FILE_BYTES} bytes, too large for a shard file"
        ));
    }
    let text = fs::read_to_string(path).map_err(|e| plain_reason(&e))?;
    let file: ShardFile = serde_json::from_str(&text).map_err(|e| e.to_string())?;
    if file.format != FORMAT {
        return Err(format!("its format is {:?}, not {FORMAT:?}", file.format));
    }
    Ok(file)
}

/// Whether `name` is a shard file's name: `<name>.shard-<I>-of-<N>.json`, not hidden.
fn is_shard_name(name: &str) -> bool {
    let Some(stem) = name.strip_suffix(".json") else {
        return false;
    };
    let Some((problem, numbers)) = stem.rsplit_once(".shard-") else {
        return false;
    };
    let digits = |s: &str| !s.is_empty() && s.bytes().all(|b| b.is_ascii_digit());
    !problem.is_empty()
        && !name.starts_with('.')
        && numbers
            .split_once("-of-")
            .is_some_and(|(i, n)| digits(i) && digits(n))
}

/// A whole set of shards of one problem, in shard order, with their files.
#[derive(Debug, Clone)]
pub struct ShardSet {
    /// The shards, shard 0 first.
    pub shards: Vec<ShardFile>,
    /// Their files.
    pub files: Vec<PathBuf>,
}

impl ShardSet {
    /// The problem file's path, as given to the shards.
    pub fn problem_path(&self) -> &str {
        &self.shards[0].problem_path
    }

    /// The problem file's text.
    pub fn problem_text(&self) -> &str {
        &self.shards[0].problem_text
    }
}

/// Read every `*.shard-*-of-*.json` in `dir` and check they are one whole set: every one a
/// shard file of this version of flapsynth, all of one problem text and path, one `N`, each
/// `I` in `0..N` exactly once, all reporting one design, each holding its blocks. The first
/// fault found is the error, naming its file.
pub fn read_shards(dir: &Path) -> Result<ShardSet, ShardError> {
    let entries = fs::read_dir(dir).map_err(io_error("read the folder", dir))?;
    let mut paths = Vec::new();
    for entry in entries {
        let entry = entry.map_err(io_error("read the folder", dir))?;
        let name = entry.file_name();
        if name.to_str().is_some_and(is_shard_name) {
            paths.push(entry.path());
            if paths.len() > MAX_SHARDS {
                return Err(ShardError::Merge(format!(
                    "{} holds more than {MAX_SHARDS} shard files, more than a run may be split \
                     into",
                    dir.display()
                )));
            }
        }
    }
    paths.sort();
    let Some(first_path) = paths.first().cloned() else {
        return Err(ShardError::Merge(format!(
            "{} holds no shard file (<name>.shard-<I>-of-<N>.json)",
            dir.display()
        )));
    };
    let mut shards = Vec::with_capacity(paths.len());
    for path in &paths {
        let file = read_shard(path).map_err(|why| {
            ShardError::Merge(format!(
                "{} is not a flapsynth shard file: {why}",
                path.display()
            ))
        })?;
        shards.push(file);
    }
    let first = &shards[0];
    let version = env!("CARGO_PKG_VERSION");
    for (path, s) in paths.iter().zip(&shards) {
        let fault = if s.format_version != FORMAT_VERSION || s.flapsynth_version != version {
            Some(format!(
                "was written by flapsynth {} (shard format {}), and this is flapsynth {version} \
                 (format {FORMAT_VERSION}): run every shard with the flapsynth that merges",
                s.flapsynth_version, s.format_version
            ))
        } else if s.problem_text.len() as u64 > crate::problem::limits::MAX_FILE_BYTES {
            Some(format!(
                "holds a problem text of {} bytes, more than a problem file may hold",
                s.problem_text.len()
            ))
        } else if s.problem_path == first.problem_path && s.problem_text != first.problem_text {
            Some(format!(
                "holds another text of {} than {}: the file changed between the shards' runs; \
                 run every shard on one text",
                s.problem_path,
                first_path.display()
            ))
        } else if s.problem_text != first.problem_text || s.problem_path != first.problem_path {
            Some(format!(
                "is a shard of {}, and {} one of {}: merge one problem's shards at a time",
                s.problem_path,
                first_path.display(),
                first.problem_path
            ))
        } else if s.shards != first.shards {
            Some(format!(
                "is a shard of {} shards, and {} one of {}: merge one run's shards at a time",
                s.shards,
                first_path.display(),
                first.shards
            ))
        } else if s.shards == 0 || s.shards > MAX_SHARDS || s.shard >= s.shards {
            Some(format!(
                "names itself shard {} of {}, which no run writes",
                s.shard, s.shards
            ))
        } else {
            None
        };
        if let Some(fault) = fault {
            return Err(ShardError::Merge(format!("{} {fault}", path.display())));
        }
    }
    let count = first.shards;
    let mut order: Vec<Option<usize>> = vec![None; count];
    for (k, s) in shards.iter().enumerate() {
        if let Some(other) = order[s.shard] {
            return Err(ShardError::Merge(format!(
                "{} and {} are both shard {} of {count}: remove one",
                paths[other].display(),
                paths[k].display(),
                s.shard
            )));
        }
        order[s.shard] = Some(k);
    }
    if let Some(missing) = order.iter().position(Option::is_none) {
        let name = Problem::parse(&first.problem_text, &first.problem_path)
            .map(|p| p.name)
            .unwrap_or_else(|_| "<name>".into());
        let expected = Shard {
            index: missing,
            count,
        }
        .file_name(&name);
        return Err(ShardError::Merge(format!(
            "shard {missing} of {count} is missing: {} holds no {expected}",
            dir.display()
        )));
    }
    let mut ordered = Vec::with_capacity(count);
    let mut files = Vec::with_capacity(count);
    let mut by_shard: Vec<Option<ShardFile>> = shards.into_iter().map(Some).collect();
    for k in order.into_iter().flatten() {
        ordered.push(by_shard[k].take().expect("each shard taken once"));
        files.push(paths[k].clone());
    }
    for (s, path) in ordered.iter().zip(&files) {
        if s.design != ordered[0].design {
            return Err(ShardError::Merge(format!(
                "{} reports another design than {}: every shard must make the same search \
                 (run them all with the same flapsynth on the same file)",
                path.display(),
                files[0].display()
            )));
        }
        check_blocks(s, path, &ordered[0].stages)?;
    }
    Ok(ShardSet {
        shards: ordered,
        files,
    })
}

/// Check that every stage of shard `s` (file `path`) holds exactly its block of a stage as
/// long as shard 0's (`reference`).
fn check_blocks(s: &ShardFile, path: &Path, reference: &Stages) -> Result<(), ShardError> {
    let shard = Shard {
        index: s.shard,
        count: s.shards,
    };
    let stages = &s.stages;
    let shapes = [
        ("sweep", shape(&stages.sweep), reference.sweep.units),
        ("map", shape(&stages.map), reference.map.units),
        (
            "unfold_sweep",
            shape(&stages.unfold_sweep),
            reference.unfold_sweep.units,
        ),
        (
            "safe_zone",
            shape(&stages.safe_zone),
            reference.safe_zone.units,
        ),
        (
            "tolerance_builds",
            shape(&stages.tolerance_builds),
            reference.tolerance_builds.units,
        ),
        (
            "tolerance_sides",
            shape(&stages.tolerance_sides),
            reference.tolerance_sides.units,
        ),
    ];
    for (stage, (units, first, length), expected_units) in shapes {
        let block = shard.block(expected_units);
        if units != expected_units || first != block.start || length != block.len() {
            return Err(ShardError::Merge(format!(
                "{} is not a whole shard: its {stage} holds units {first}..{} of {units}, and \
                 shard {} of {} holds {}..{} of {expected_units}",
                path.display(),
                first + length,
                s.shard,
                s.shards,
                block.start,
                block.end
            )));
        }
    }
    Ok(())
}

/// (units, first, results) of a slice.
fn shape<T>(slice: &Slice<T>) -> (usize, usize, usize) {
    (slice.units, slice.first, slice.results.len())
}

/// Every stage's results of the whole set, in unit order.
fn concatenated(set: ShardSet) -> Stages {
    let mut shards = set.shards.into_iter().map(|s| s.stages);
    let mut all = shards.next().expect("a set holds shard 0");
    for s in shards {
        all.sweep.results.extend(s.sweep.results);
        all.map.results.extend(s.map.results);
        all.unfold_sweep.results.extend(s.unfold_sweep.results);
        all.safe_zone.results.extend(s.safe_zone.results);
        all.tolerance_builds
            .results
            .extend(s.tolerance_builds.results);
        all.tolerance_sides
            .results
            .extend(s.tolerance_sides.results);
    }
    all
}

/// The study of `problem` (parsed from the set's text and path) made from the shards `set`:
/// the serial part made again and checked against the shards' design, then every stage filled
/// from the shards' units with the stage's own assembly.
pub fn merge(problem: &Problem, set: ShardSet) -> Result<Study, MergeError> {
    let mut study = Study::design_only(problem, true)?;
    let digest = DesignDigest::of(&study);
    if digest != set.shards[0].design {
        return Err(ShardError::Merge(format!(
            "the design found here is not the one the shards report ({}): run every shard and \
             the merge with the same flapsynth",
            set.files[0].display()
        ))
        .into());
    }
    let stages = concatenated(set);
    fill(&mut study, stages)?;
    Ok(study)
}

/// A stage whose unit count is not what this problem gives.
fn wrong_count(stage: &str, shards: usize, here: usize) -> MergeError {
    ShardError::Merge(format!(
        "the shards' {stage} has {shards} units, and this problem's has {here}"
    ))
    .into()
}

/// A unit whose numbers do not fit its stage.
fn malformed(stage: &str, unit: usize) -> MergeError {
    ShardError::Merge(format!(
        "unit {unit} of the shards' {stage} does not fit this problem's {stage}"
    ))
    .into()
}

/// Fill the stages of `study` (its serial part made) from `stages`, in the order a run makes
/// them.
fn fill(study: &mut Study, stages: Stages) -> Result<(), MergeError> {
    let problem = study.problem.clone();
    let shown = shown(study).clone();

    let cases = sweep::cases_of(&problem);
    if cases.len() != stages.sweep.units {
        return Err(wrong_count("sweep", stages.sweep.units, cases.len()));
    }
    study.sweep = cases
        .iter()
        .zip(stages.sweep.results)
        .map(|(&(parameter, value), u)| sweep::SweepPoint {
            parameter,
            value,
            mean_lift_N: u.mean_lift_N.0,
            peak_lift_N: u.peak_lift_N.0,
            mean_thrust_N: u.mean_thrust_N.0,
        })
        .collect();

    let lines = problem.map.as_ref().map_or(0, map::line_count);
    if lines != stages.map.units {
        return Err(wrong_count("map", stages.map.units, lines));
    }
    study.map = match &problem.map {
        Some(spec) => {
            let length = map::line_length(spec);
            let mut assembled = Vec::with_capacity(lines);
            for (k, u) in stages.map.results.into_iter().enumerate() {
                if u.points.len() != length {
                    return Err(malformed("map", k));
                }
                assembled.push(map::MapLine {
                    points: u
                        .points
                        .into_iter()
                        .map(|p| p.map(|v| v.map(|x| x.map(|x| x.0))))
                        .collect(),
                    resonance: u.resonance.map(|(at, f, a, refined)| map::Resonance {
                        at: at.0,
                        frequency_hz: f.0,
                        stroke_amplitude_deg: a.0,
                        refined,
                    }),
                });
            }
            Some(map::assemble(spec, assembled))
        }
        None => None,
    };

    let jobs = unfold_sweep::jobs(&problem.unfold_sweeps);
    if jobs.len() != stages.unfold_sweep.units {
        return Err(wrong_count(
            "unfold_sweep",
            stages.unfold_sweep.units,
            jobs.len(),
        ));
    }
    let outcomes: Vec<unfold_sweep::Outcome> = jobs
        .par_iter()
        .zip(stages.unfold_sweep.results)
        .map(|(&(i, value), u)| {
            let key = &problem.unfold_sweeps[i].key;
            Ok(match u {
                UnfoldUnit::Skipped(why) => Err(why),
                UnfoldUnit::Run(run) => match unfold_sweep::prepare(&shown.spec, key, value)? {
                    Ok(prepared) => Ok(prepared.with_run(run.run())),
                    Err(why) => Err(why),
                },
            })
        })
        .collect();
    study.unfold_sweeps =
        unfold_sweep::assemble(&problem.unfold_sweeps, outcomes).map_err(StudyError::Nominal)?;

    let cells = problem
        .simulation
        .as_ref()
        .map_or_else(Vec::new, free_flight::chart_cells);
    if cells.len() != stages.safe_zone.units {
        return Err(wrong_count(
            "safe_zone",
            stages.safe_zone.units,
            cells.len(),
        ));
    }
    study.flight = match &problem.simulation {
        Some(simulation) => {
            let bird =
                free_flight::ornithopter(simulation, &shown.model).map_err(StudyError::Nominal)?;
            let cells = cells
                .iter()
                .zip(stages.safe_zone.results)
                .map(|(&(f, e), u)| {
                    Ok::<_, String>(free_flight::SafeZoneCell {
                        frequency_hz: f,
                        tail_elevation_deg: e,
                        outcome: u.outcome.0,
                        reason: u.reason,
                        final_speed_m_s: u.final_speed_m_s.0,
                        mean_climb_rate_m_s: u.mean_climb_rate_m_s.0,
                    })
                })
                .collect();
            Some(free_flight::assemble(simulation, &bird, cells).map_err(StudyError::Nominal)?)
        }
        None => None,
    };

    study.tolerance = match &problem.tolerance {
        Some(spec) => {
            let (builds, sides) = (stages.tolerance_builds, stages.tolerance_sides);
            if builds.units != spec.samples {
                return Err(wrong_count("tolerance_builds", builds.units, spec.samples));
            }
            if sides.units != tolerance::side_count(spec) {
                return Err(wrong_count(
                    "tolerance_sides",
                    sides.units,
                    tolerance::side_count(spec),
                ));
            }
            let (settings, design, name) = study.tolerance_design();
            let setting = tolerance::Setting::of(&problem, &settings);
            let plan = tolerance::plan(&setting, design).map_err(StudyError::Nominal)?;
            let fits = |b: &BuildUnit| {
                b.figures.len() == plan.keys.len() && b.margins.len() == plan.margin_names.len()
            };
            let mut drawn = Vec::with_capacity(builds.results.len());
            for (k, b) in builds.results.into_iter().enumerate() {
                drawn.push(match b {
                    Ok(b) if !fits(&b) => return Err(malformed("tolerance_builds", k)),
                    Ok(b) => Ok(b.build()),
                    Err(why) => Err(why),
                });
            }
            let mut moved = Vec::with_capacity(sides.results.len());
            for (k, b) in sides.results.into_iter().enumerate() {
                moved.push(match b {
                    Some(b) if !fits(&b) => return Err(malformed("tolerance_sides", k)),
                    b => b.map(|b| b.build()),
                });
            }
            Some(tolerance::assemble(
                &setting, design, spec, &plan, drawn, &moved, name,
            ))
        }
        None => None,
    };
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::rngs::StdRng;
    use rand::{Rng, SeedableRng};

    /// Every block of every split covers the list once, in order, sizes at most one apart.
    #[test]
    fn blocks_cover_the_list_once_in_order() {
        for units in [0, 1, 2, 5, 17, 100] {
            for count in [1, 2, 3, 7, 150] {
                let blocks: Vec<Range<usize>> = (0..count)
                    .map(|index| Shard { index, count }.block(units))
                    .collect();
                assert_eq!(blocks[0].start, 0);
                assert_eq!(blocks[count - 1].end, units);
                assert!(blocks.windows(2).all(|w| w[0].end == w[1].start));
                let sizes: Vec<usize> = blocks.iter().map(|b| b.len()).collect();
                let (least, most) = (sizes.iter().min().unwrap(), sizes.iter().max().unwrap());
                assert!(most - least <= 1, "{units} in {count}: {sizes:?}");
            }
        }
    }

    #[test]
    fn shard_arguments_are_checked() {
        assert_eq!(parse_shard("2/3"), Ok(Shard { index: 2, count: 3 }));
        assert_eq!(
            parse_shard("9999/10000"),
            Ok(Shard {
                index: 9999,
                count: 10_000
            })
        );
        for bad in [
            "3/3", "0/0", "x", "1", "1/", "/2", "-1/2", "+1/2", "1/2/3", " 1/2", "0/10001",
        ] {
            assert!(parse_shard(bad).is_err(), "{bad}");
        }
    }

    /// A number written by serde_json reads back with the same bits: random bit patterns
    /// (every exponent, subnormals included), the signed zeros, the extremes, and the
    /// non-finite values as their strings.
    #[test]
    fn numbers_read_back_bit_identical() {
        let mut rng = StdRng::seed_from_u64(7);
        let mut values: Vec<f64> = (0..200_000)
            .map(|_| f64::from_bits(rng.random::<u64>()))
            .collect();
        values.extend((0..20_000).map(|_| rng.random::<f64>()));
        values.extend([
            0.0,
            -0.0,
            f64::MIN_POSITIVE,
            f64::MAX,
            f64::MIN,
            f64::EPSILON,
            5e-324,
            0.1,
            1.0 / 3.0,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NAN,
        ]);
        let wrapped: Vec<Exact> = values.iter().map(|&v| Exact(v)).collect();
        let text = serde_json::to_string(&wrapped).unwrap();
        let back: Vec<Exact> = serde_json::from_str(&text).unwrap();
        assert_eq!(back.len(), values.len());
        for (v, b) in values.iter().zip(&back) {
            if v.is_nan() {
                assert!(b.0.is_nan());
            } else {
                assert_eq!(v.to_bits(), b.0.to_bits(), "{v:e} read back as {:e}", b.0);
            }
        }
    }

    #[test]
    fn shard_file_names_are_recognised() {
        assert!(is_shard_name("wing.shard-0-of-3.json"));
        assert!(is_shard_name("a.b.shard-12-of-300.json"));
        for name in [
            ".wing.shard-0-of-3.json",
            ".wing.shard-0-of-3.json.partial-12",
            "wing.shard-x-of-3.json",
            "wing.shard-0-of-.json",
            ".shard-0-of-1.json",
            "wing.json",
        ] {
            assert!(!is_shard_name(name), "{name}");
        }
    }
}
