//! A catalogue of the mistakes people make with flapsynth, each with the exact line it must
//! print: wrong units, typos in keys, missing sections, files that are not problem files,
//! output places that cannot be used, bad command lines. Every case must exit 2 with exactly
//! one `error: ` line on standard error, print nothing on standard output and write nothing.

mod common;

use common::flapsynth;
use std::fs;
use std::path::Path;

/// A valid problem, small enough to run in a moment; each case changes one thing.
const GOOD: &str = r#"name = "wing"

[mechanism]
kind = "four_bar"
crank_mm = 13
coupler_mm = 64
rocker_mm = 31
ground_mm = 58
ground_angle_deg = 90
circuit = "crossed"

[analysis]
steps = 90

[[constraints]]
kind = "transmission_angle"
min_deg = 40
max_deg = 140

[[constraints]]
kind = "flap_up"
target_deg = 26
tolerance_deg = 1

[optimize]
objective = "maximize_flap_range"

[optimize.optimizer]
kind = "particle_swarm"
particles = 8
iterations = 5

[[optimize.variables]]
name = "coupler_mm"
min = 40
max = 80
"#;

/// How a case is run: on a problem text (written to `p.toml`) with these arguments after the
/// command (`FILE` stands for the file, `DIR` for the case's folder), or on a path of its own.
enum Input {
    /// `GOOD` with `from` replaced by `to` (once; `from` must occur).
    Edit(&'static str, &'static str),
    /// This text as the whole file.
    Text(&'static str),
    /// These bytes as the whole file.
    Bytes(&'static [u8]),
    /// No file: the arguments name what they name.
    Nothing,
}

struct Case {
    what: &'static str,
    input: Input,
    /// The command line, `FILE` and `DIR` substituted.
    args: &'static [&'static str],
    /// The exact standard error, `DIR` substituted.
    expected: &'static str,
}

const ANALYZE: &[&str] = &["analyze", "FILE"];

/// The objective and optimiser of `GOOD`, which the Pareto cases replace.
const PARETO_FROM: &str = "objective = \"maximize_flap_range\"\n\n[optimize.optimizer]\nkind = \"particle_swarm\"\nparticles = 8\niterations = 5";

fn cases() -> Vec<Case> {
    use Input::*;
    let case = |what, input, args, expected| Case {
        what,
        input,
        args,
        expected,
    };
    vec![
        // Files that are not problem files.
        case("a file that is not there", Nothing, &["analyze", "DIR/missing.toml"],
            "error: DIR/missing.toml: cannot read: no such file"),
        case("a folder given as the file", Nothing, &["analyze", "DIR"],
            "error: DIR: cannot read: it is a folder, not a problem file"),
        case("an empty file", Text(""), ANALYZE,
            "error: DIR/p.toml:1: name: is required but missing"),
        case("a binary file", Bytes(b"\x89PNG\r\n\x1a\n\0\0\0\rIHDR\xff\xfe"), ANALYZE,
            "error: DIR/p.toml:1: not a text file: this line holds bytes that are not UTF-8, and a problem file is TOML text"),
        case("JSON instead of TOML", Text("{\n  \"name\": \"wing\",\n  \"mechanism\": {\"kind\": \"four_bar\"}\n}\n"), ANALYZE,
            "error: DIR/p.toml:1:1: invalid key"),
        case("YAML instead of TOML", Text("name: wing\nmechanism:\n  kind: four_bar\n"), ANALYZE,
            "error: DIR/p.toml:1:5: name: expected `.`, `=`"),
        // Syntax.
        case("a value left out", Edit("crank_mm = 13", "crank_mm ="), ANALYZE,
            "error: DIR/p.toml:5:11: mechanism.crank_mm: a value is missing after '='"),
        case("a string not closed", Edit("\"crossed\"", "\"crossed"), ANALYZE,
            "error: DIR/p.toml:10:19: mechanism.circuit: invalid basic string"),
        case("a key given twice", Edit("rocker_mm = 31", "rocker_mm = 31\nrocker_mm = 32"), ANALYZE,
            "error: DIR/p.toml:8:1: mechanism.rocker_mm: duplicate key `rocker_mm` in table `mechanism`"),
        case("a NUL byte in a comment", Edit("[analysis]", "[analysis] # \0"), ANALYZE,
            "error: DIR/p.toml:12:14: analysis: the control character U+0000 is not allowed in a TOML file, not even in a comment"),
        case("a section header not closed", Edit("[analysis]", "[analysis"), ANALYZE,
            "error: DIR/p.toml:12:10: analysis: invalid table header expected `.`, `]`"),
        // Keys and sections.
        case("a typo in a key", Edit("crank_mm", "crank_nm"), ANALYZE,
            "error: DIR/p.toml:5: mechanism.crank_nm: unknown field `crank_nm`, expected one of `crank_mm`, `coupler_mm`, `rocker_mm`, `ground_mm`, `ground_angle_deg`, `circuit`, `spar_offset_deg`, `wing_length_mm`, `coupler_points`, `rocker_points`"),
        case("a length in metres under a key in millimetres", Edit("crank_mm = 13", "crank_m = 0.013"), ANALYZE,
            "error: DIR/p.toml:5: mechanism.crank_m: unknown field `crank_m`, expected one of `crank_mm`, `coupler_mm`, `rocker_mm`, `ground_mm`, `ground_angle_deg`, `circuit`, `spar_offset_deg`, `wing_length_mm`, `coupler_points`, `rocker_points`"),
        case("a unit written into the value", Edit("crank_mm = 13", "crank_mm = \"13 mm\""), ANALYZE,
            "error: DIR/p.toml:5: mechanism.crank_mm: invalid type: string \"13 mm\", expected f64"),
        case("a misspelt section", Edit("[optimize]", "[optimise]"), ANALYZE,
            "error: DIR/p.toml:25: optimise: unknown field `optimise`, expected one of `name`, `description`, `mechanism`, `analysis`, `constraints`, `optimize`, `wing`, `flight`, `spring`, `strip_theory`, `motor`, `battery`, `sweep`, `synthesis`, `map`, `unfold_sweep`, `simulation`, `tolerance`, `target_path`"),
        case("no mechanism section", Edit("[mechanism]\nkind = \"four_bar\"", "[linkage]\nkind = \"four_bar\""), ANALYZE,
            "error: DIR/p.toml:3: linkage: unknown field `linkage`, expected one of `name`, `description`, `mechanism`, `analysis`, `constraints`, `optimize`, `wing`, `flight`, `spring`, `strip_theory`, `motor`, `battery`, `sweep`, `synthesis`, `map`, `unfold_sweep`, `simulation`, `tolerance`, `target_path`"),
        case("no name", Edit("name = \"wing\"\n", ""), ANALYZE,
            "error: DIR/p.toml:1: name: is required but missing"),
        case("no kind of mechanism", Edit("kind = \"four_bar\"\n", ""), ANALYZE,
            "error: DIR/p.toml:3: mechanism.kind: is required but missing"),
        case("an unknown kind of mechanism", Edit("\"four_bar\"", "\"fourbar\""), ANALYZE,
            "error: DIR/p.toml:4: mechanism.kind: unknown variant `fourbar`, expected one of `four_bar`, `fold_wing`, `bat_wing`, `linkage`, `spring_wing`, `unfolding_wing`"),
        case("constraints written as one table", Edit("[[constraints]]\nkind = \"transmission_angle\"", "[constraints]\nkind = \"transmission_angle\""), ANALYZE,
            "error: DIR/p.toml:20:1: constraints: invalid table header duplicate key `constraints` in document root"),
        // Numbers.
        case("a negative length", Edit("crank_mm = 13", "crank_mm = -13"), ANALYZE,
            "error: DIR/p.toml:5: mechanism.crank_mm: must be a positive length in mm, got -13"),
        case("a zero length", Edit("crank_mm = 13", "crank_mm = 0"), ANALYZE,
            "error: DIR/p.toml:5: mechanism.crank_mm: must be a positive length in mm, got 0"),
        case("not a number", Edit("crank_mm = 13", "crank_mm = nan"), ANALYZE,
            "error: DIR/p.toml:5: mechanism.crank_mm: must be a finite number, got NaN"),
        case("an absurdly large number", Edit("rocker_mm = 31", "rocker_mm = 1e300"), ANALYZE,
            "error: DIR/p.toml:7: mechanism.rocker_mm: 1e300 is outside the sizes flapsynth accepts for any number (0, or 1e-9 to 1e9 in size, in the key's unit)"),
        case("lengths a million times apart", Edit("crank_mm = 13", "crank_mm = 1e-5"), ANALYZE,
            "error: DIR/p.toml:3: mechanism: lengths 1.000e-8 m (at point 'A') and 6.400e-2 m (at point 'B') are more than 1e6 times apart: the solver cannot resolve such a geometry"),
        case("a linkage that cannot close", Edit("coupler_mm = 64", "coupler_mm = 6"), ANALYZE,
            "error: DIR/p.toml:3: mechanism: nominal design: point B cannot be assembled at crank angle 0.00 deg: its links reach 37.000 mm but the joints are 45.000 mm apart"),
        case("too few samples", Edit("steps = 90", "steps = 2"), ANALYZE,
            "error: DIR/p.toml:13: analysis.steps: must be between 3 and 100000, got 2"),
        case("a frequency of zero", Edit("steps = 90", "steps = 90\nfrequency_hz = 0"), ANALYZE,
            "error: DIR/p.toml:14: analysis.frequency_hz: must be a positive frequency in Hz, got 0"),
        // Constraints.
        case("an unknown constraint", Edit("\"transmission_angle\"", "\"transmision_angle\""), ANALYZE,
            "error: DIR/p.toml:16: constraints[0].kind: unknown variant `transmision_angle`, expected one of `grashof`, `transmission_angle`, `shortest_link`, `longest_link`, `length`, `length_ratio`, `clash`, `flap_up`, `flap_down`, `min_flap_range`, `max_stroke_amplitude`, `max_unfold_wingbeats`, `min_mean_lift`, `fold_upstroke`, `fold_downstroke`, `figure_eight`, `side_clearance`, `lift_supports_weight`, `thrust_overcomes_drag`, `motor_current_peak`, `motor_current_rms`, `battery_current`, `motor_voltage`, `path_error`"),
        case("a constraint without its target", Edit("target_deg = 26\n", ""), ANALYZE,
            "error: DIR/p.toml:20: constraints[1].target_deg: is required but missing"),
        case("a transmission window upside down", Edit("min_deg = 40\nmax_deg = 140", "min_deg = 140\nmax_deg = 40"), ANALYZE,
            "error: DIR/p.toml:15: constraints[0]: min_deg 140 is above max_deg 40"),
        case("a loads constraint without loads", Edit("kind = \"flap_up\"\ntarget_deg = 26\ntolerance_deg = 1", "kind = \"lift_supports_weight\""), ANALYZE,
            "error: DIR/p.toml:21: constraints[1].kind: 'mean lift at least the weight' needs the loads: give [wing] and [flight] sections"),
        // The search.
        case("an unknown objective", Edit("\"maximize_flap_range\"", "\"maximise_flap_range\""), ANALYZE,
            "error: DIR/p.toml:26: optimize.objective: unknown variant `maximise_flap_range`, expected one of `maximize_flap_range`, `minimize_transmission_deviation`, `minimize_mean_positive_power`, `minimize_peak_torque`, `maximize_mean_lift`, `minimize_electrical_power`, `maximize_endurance`, `maximize_lift_per_power`, `minimize_flap_amplitude`, `minimize_wrist_spring`, `minimize_path_error`"),
        case("an objective that needs loads", Edit("\"maximize_flap_range\"", "\"minimize_peak_torque\""), ANALYZE,
            "error: DIR/p.toml:26: optimize.objective: needs the loads: give [wing] and [flight] sections"),
        case("a variable that is not a key", Edit("name = \"coupler_mm\"", "name = \"coupler\""), ANALYZE,
            "error: DIR/p.toml:34: optimize.variables[0].name: unknown design variable 'coupler' (one of: crank_mm, coupler_mm, rocker_mm, ground_mm, ground_angle_deg, spar_offset_deg, wing_length_mm, frequency_hz)"),
        case("bounds upside down", Edit("min = 40\nmax = 80", "min = 80\nmax = 40"), ANALYZE,
            "error: DIR/p.toml:35: optimize.variables[0].min: lower bound 80 is above upper bound 40"),
        case("a bound that is not a valid value", Edit("min = 40", "min = -40"), ANALYZE,
            "error: DIR/p.toml:35: optimize.variables[0].min: coupler_mm at this bound: must be a positive length in mm, got -40"),
        case("a count written with a decimal point", Edit("particles = 8", "particles = 8.0"), ANALYZE,
            "error: DIR/p.toml:30: optimize.optimizer.particles: invalid type: floating point `8.0`, expected usize"),
        case("a swarm of one", Edit("particles = 8", "particles = 1"), ANALYZE,
            "error: DIR/p.toml:30: optimize.optimizer.particles: must be between 2 and 10000, got 1"),
        case("a swarm of a billion", Edit("particles = 8", "particles = 1000000000"), ANALYZE,
            "error: DIR/p.toml:30: optimize.optimizer.particles: must be between 2 and 10000, got 1000000000"),
        case("a search of years", Edit("iterations = 5", "iterations = 100000\nstarts = 1000"), ANALYZE,
            "error: DIR/p.toml:28: optimize.optimizer: this search may make 8.012e8 evaluations of 4.500e2 sample-evaluations each, 3.61e11 in all, more than the 1e11 one run may do: lower its particles, iterations, starts or grid points, or analysis.steps"),
        case("an unknown optimiser", Edit("\"particle_swarm\"", "\"pso\""), ANALYZE,
            "error: DIR/p.toml:29: optimize.optimizer.kind: unknown variant `pso`, expected one of `grid`, `nelder_mead`, `sqp`, `particle_swarm`, `gpso`, `nsga2`"),
        // A Pareto search.
        case("four objectives", Edit("objective = \"maximize_flap_range\"", "objectives = [\"maximize_flap_range\", \"minimize_transmission_deviation\", \"minimize_flap_amplitude\", \"minimize_peak_torque\"]"), ANALYZE,
            "error: DIR/p.toml:26: optimize.objectives: a Pareto search takes at most 3 objectives, got 4"),
        case("a Pareto search of one objective", Edit("objective = \"maximize_flap_range\"", "objectives = [\"maximize_flap_range\"]"), ANALYZE,
            "error: DIR/p.toml:26: optimize.objectives: a Pareto search needs two or three objectives, got 1 (for one, write objective = \"...\")"),
        case("objective and objectives both", Edit("objective = \"maximize_flap_range\"", "objective = \"maximize_flap_range\"\nobjectives = [\"maximize_flap_range\", \"minimize_transmission_deviation\"]"), ANALYZE,
            "error: DIR/p.toml:27: optimize.objectives: give either objective = \"...\" or objectives = [...], not both"),
        case("an objective listed twice", Edit("objective = \"maximize_flap_range\"", "objectives = [\"maximize_flap_range\", \"minimize_transmission_deviation\",\n  \"maximize_flap_range\"]"), ANALYZE,
            "error: DIR/p.toml:27: optimize.objectives[2]: 'maximise the flap range (deg)' is listed twice"),
        case("nsga2 for one objective", Edit("kind = \"particle_swarm\"\nparticles = 8\niterations = 5", "kind = \"nsga2\""), ANALYZE,
            "error: DIR/p.toml:29: optimize.optimizer.kind: nsga2 searches two or three objectives: write objectives = [...] (for one objective, use gpso, particle_swarm, nelder_mead or grid)"),
        case("two objectives for a swarm", Edit("objective = \"maximize_flap_range\"", "objectives = [\"maximize_flap_range\", \"minimize_transmission_deviation\"]"), ANALYZE,
            "error: DIR/p.toml:29: optimize.optimizer.kind: particle_swarm searches one objective: several objectives need kind = \"nsga2\""),
        case("a population of none", Edit(PARETO_FROM, "objectives = [\"maximize_flap_range\", \"minimize_transmission_deviation\"]\n\n[optimize.optimizer]\nkind = \"nsga2\"\npopulation = 0"), ANALYZE,
            "error: DIR/p.toml:30: optimize.optimizer.population: must be between 4 and 1000, got 0"),
        case("a population of a million", Edit(PARETO_FROM, "objectives = [\"maximize_flap_range\", \"minimize_transmission_deviation\"]\n\n[optimize.optimizer]\nkind = \"nsga2\"\npopulation = 1000000"), ANALYZE,
            "error: DIR/p.toml:30: optimize.optimizer.population: must be between 4 and 1000, got 1000000"),
        case("no generations", Edit(PARETO_FROM, "objectives = [\"maximize_flap_range\", \"minimize_transmission_deviation\"]\n\n[optimize.optimizer]\nkind = \"nsga2\"\ngenerations = 0"), ANALYZE,
            "error: DIR/p.toml:30: optimize.optimizer.generations: must be between 1 and 100000, got 0"),
        case("a million generations", Edit(PARETO_FROM, "objectives = [\"maximize_flap_range\", \"minimize_transmission_deviation\"]\n\n[optimize.optimizer]\nkind = \"nsga2\"\ngenerations = 1000000"), ANALYZE,
            "error: DIR/p.toml:30: optimize.optimizer.generations: must be between 1 and 100000, got 1000000"),
        case("more front designs than the population", Edit(PARETO_FROM, "objectives = [\"maximize_flap_range\", \"minimize_transmission_deviation\"]\n\n[optimize.optimizer]\nkind = \"nsga2\"\npopulation = 10\nfront_points = 11"), ANALYZE,
            "error: DIR/p.toml:31: optimize.optimizer.front_points: must be between 2 and 10, got 11"),
        case("compare on a Pareto search", Edit(PARETO_FROM, "objectives = [\"maximize_flap_range\", \"minimize_transmission_deviation\"]\n\n[optimize.optimizer]\nkind = \"nsga2\""), &["compare", "FILE", "--out", "DIR/out"],
            "error: DIR/p.toml:25: optimize: the problem searches a Pareto front (optimize.objectives): compare ranks optimisers on one objective"),
        case("a Pareto search of years", Edit(PARETO_FROM, "objectives = [\"maximize_flap_range\", \"minimize_transmission_deviation\"]\n\n[optimize.optimizer]\nkind = \"nsga2\"\npopulation = 1000\ngenerations = 100000"), ANALYZE,
            "error: DIR/p.toml:28: optimize.optimizer: this search may make 1.000e8 evaluations of 4.500e2 sample-evaluations each and sort its generations, 8.45e11 in all, more than the 1e11 one run may do: lower its population or generations, or analysis.steps"),
        // Loads sections.
        case("a wing without a flight", Edit("[optimize]", "[wing]\nplanform = \"rectangular\"\nlength_mm = 100\nchord_mm = 30\n\n[optimize]"), ANALYZE,
            "error: DIR/p.toml:25: wing: a [wing] needs a [flight] section"),
        case("a flight without a wing", Edit("[optimize]", "[flight]\nspeed_m_s = 5\n\n[optimize]"), ANALYZE,
            "error: DIR/p.toml:25: flight: a [flight] needs a [wing] section"),
        // Target paths.
        case("a target path of three points", Edit("[optimize]", "[target_path]\nmatch = \"position\"\npoints = [[0, 0], [10, 0], [10, 10]]\n\n[optimize]"), ANALYZE,
            "error: DIR/p.toml:27: target_path.points: has 3 points: a target path needs at least 4 (and at most 1000)"),
        case("more harmonics than the target's points carry", Edit("[optimize]", "[target_path]\nmatch = \"shape\"\nharmonics = 3\npoints = [[0, 0], [10, 0], [20, 5], [10, 10], [0, 10], [-5, 5]]\n\n[optimize]"), ANALYZE,
            "error: DIR/p.toml:27: target_path.harmonics: 3 harmonics need at least 7 points (2 N + 1); target points gives 6"),
        case("a shape match without harmonics", Edit("[optimize]", "[target_path]\nmatch = \"shape\"\npoints = [[0, 0], [10, 0], [10, 10], [0, 10]]\n\n[optimize]"), ANALYZE,
            "error: DIR/p.toml:25: target_path.harmonics: a shape match needs harmonics = N, the Fourier harmonics it compares"),
        case("harmonics beyond the bound", Edit("[optimize]", "[target_path]\nmatch = \"shape\"\nharmonics = 1000\nfigure_eight = { centre_mm = [0, 0], width_mm = 40, height_mm = 10, samples = 72 }\n\n[optimize]"), ANALYZE,
            "error: DIR/p.toml:27: target_path.harmonics: must be between 1 and 100, got 1000"),
        case("a target path for a point that is not traced", Edit("[optimize]", "[target_path]\npoint = \"H1\"\nmatch = \"position\"\npoints = [[0, 0], [10, 0], [10, 10], [0, 10]]\n\n[optimize]"), ANALYZE,
            "error: DIR/p.toml:26: target_path.point: 'H1' is not a traced point (traced: T)"),
        case("a target point of absurd size", Edit("[optimize]", "[target_path]\nmatch = \"position\"\npoints = [[0, 0], [1e300, 0], [10, 10], [0, 10]]\n\n[optimize]"), ANALYZE,
            "error: DIR/p.toml:27: target_path.points[1][0]: 1e300 is outside the sizes flapsynth accepts for any number (0, or 1e-9 to 1e9 in size, in the key's unit)"),
        case("a figure-eight of three samples", Edit("[optimize]", "[target_path]\nmatch = \"position\"\nfigure_eight = { centre_mm = [0, 0], width_mm = 40, height_mm = 10, samples = 3 }\n\n[optimize]"), ANALYZE,
            "error: DIR/p.toml:27: target_path.figure_eight.samples: must be between 4 and 1000, got 3"),
        case("a path error without a target path", Edit("kind = \"flap_up\"\ntarget_deg = 26\ntolerance_deg = 1", "kind = \"path_error\"\nmax_mm = 1"), ANALYZE,
            "error: DIR/p.toml:21: constraints[1].kind: 'target path within 1 mm RMS' needs a [target_path] section"),
        // Names and output places.
        case("an empty name", Edit("name = \"wing\"", "name = \"\""), ANALYZE,
            "error: DIR/p.toml:1: name: must not be empty (it names the report folder)"),
        case("a name with a slash", Edit("name = \"wing\"", "name = \"wings/left\""), ANALYZE,
            "error: DIR/p.toml:1: name: must not contain '/' (it names the report folder, and no system allows all of / \\ : * ? \" < > | in one)"),
        case("a name with a newline", Edit("name = \"wing\"", "name = \"wing\\nleft\""), ANALYZE,
            "error: DIR/p.toml:1: name: must not contain control characters such as '\\n' (it names the report folder)"),
        case("a name too long for a folder", Edit("name = \"wing\"", "name = \"wwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwwww\""), ANALYZE,
            "error: DIR/p.toml:1: name: is 226 bytes long, more than 120 (it names the report folder)"),
        case("--out on a file", Edit("", ""), &["run", "FILE", "--out", "DIR/p.toml"],
            "error: --out: DIR/p.toml is a file, not a folder to write reports in"),
        case("a name that is a folder of the user's", Edit("name = \"wing\"", "name = \"mine\""), &["run", "FILE", "--out", "DIR"],
            "error: DIR/p.toml:1: name: DIR/mine is a folder without flapsynth's .flapsynth-report marker, so flapsynth did not write it; flapsynth replaces only its own reports: move it, or choose another --out or problem name"),
        case("a read-only output place", Edit("", ""), &["run", "FILE", "--out", "/sys/flapsynth-reports"],
            "error: --out: cannot write in /sys: operation not permitted"),
        case("compare without a search", Edit("[optimize]\nobjective = \"maximize_flap_range\"\n\n[optimize.optimizer]\nkind = \"particle_swarm\"\nparticles = 8\niterations = 5\n\n[[optimize.variables]]\nname = \"coupler_mm\"\nmin = 40\nmax = 80\n", ""), &["compare", "FILE", "--out", "DIR/out"],
            "error: DIR/p.toml: optimize: the problem has no [optimize] section: there is nothing to search"),
        // Manufacturing tolerance.
        case("a tolerance of zero", Edit("max = 80\n", "max = 80\n\n[tolerance]\nlengths_mm = 0\n"), ANALYZE,
            "error: DIR/p.toml:39: tolerance.lengths_mm: a tolerance must be a finite number above 0, got 0"),
        case("a tolerance that is not a number", Edit("max = 80\n", "max = 80\n\n[tolerance]\nlengths_mm = nan\n"), ANALYZE,
            "error: DIR/p.toml:39: tolerance.lengths_mm: must be a finite number, got NaN"),
        case("a tolerance as large as a crank", Edit("max = 80\n", "max = 80\n\n[tolerance.keys]\ncrank_mm = 2\n"), ANALYZE,
            "error: DIR/p.toml:39: tolerance.keys.crank_mm: a tolerance of 2 mm on crank_mm (13 mm) is not small beside it: at most 1.3 mm (10 % of the dimension, or 1 mm)"),
        case("a tolerance of a key the kind lacks", Edit("max = 80\n", "max = 80\n\n[tolerance.keys]\ncoupler = 0.1\n"), ANALYZE,
            "error: DIR/p.toml:39: tolerance.keys.coupler: is not a dimension of a four_bar mechanism; its dimensions are crank_mm, coupler_mm, rocker_mm, ground_mm, ground_angle_deg, spar_offset_deg, wing_length_mm"),
        case("no builds", Edit("max = 80\n", "max = 80\n\n[tolerance]\nlengths_mm = 0.1\nsamples = 0\n"), ANALYZE,
            "error: DIR/p.toml:40: tolerance.samples: must be between 1 and 1000000, got 0"),
        case("builds beyond the bound", Edit("max = 80\n", "max = 80\n\n[tolerance]\nlengths_mm = 0.1\nsamples = 2000000\n"), ANALYZE,
            "error: DIR/p.toml:40: tolerance.samples: must be between 1 and 1000000, got 2000000"),
        case("no builds on the command line", Edit("max = 80\n", "max = 80\n\n[tolerance]\nlengths_mm = 0.1\n"), &["tolerance", "FILE", "--samples", "0", "--out", "DIR/out"],
            "error: invalid value '0' for '--samples <N>': 0 is not in 1..=1000000 (see 'flapsynth --help')"),
        case("a tolerance run without a tolerance section", Edit("", ""), &["tolerance", "FILE", "--out", "DIR/out"],
            "error: tolerance: DIR/p.toml has no [tolerance] section: add one with the dimensions' tolerances"),
        case("the optimum's tolerance without a search", Edit("[optimize]\nobjective = \"maximize_flap_range\"\n\n[optimize.optimizer]\nkind = \"particle_swarm\"\nparticles = 8\niterations = 5\n\n[[optimize.variables]]\nname = \"coupler_mm\"\nmin = 40\nmax = 80\n", "[tolerance]\nlengths_mm = 0.1\n"), &["tolerance", "FILE", "--design", "optimum", "--out", "DIR/out"],
            "error: --design optimum: DIR/p.toml has no [optimize] section to search: analyse its nominal design (--design nominal, the default) or add one"),
        case("a robust search without a search", Edit("[optimize]\nobjective = \"maximize_flap_range\"\n\n[optimize.optimizer]\nkind = \"particle_swarm\"\nparticles = 8\niterations = 5\n\n[[optimize.variables]]\nname = \"coupler_mm\"\nmin = 40\nmax = 80\n", "[tolerance]\nlengths_mm = 0.1\nrobust_k = 3\n"), ANALYZE,
            "error: DIR/p.toml:27: tolerance.robust_k: holds a search's margins, and the problem has no [optimize] section: add one or leave this out"),
        // Command lines.
        case("an unknown command", Nothing, &["optimise", "problems/target_flap.toml"],
            "error: unrecognized subcommand 'optimise' (see 'flapsynth --help')"),
        case("no command", Nothing, &[],
            "error: no command given: use analyze, run, merge, compare, beside, export, tolerance or init (see 'flapsynth --help')"),
        case("a frequency the design does not read", Text("name = \"hand\"\n\n[mechanism]\nkind = \"unfolding_wing\"\n\n[analysis]\nsteps = 60\nfrequency_hz = 14\n"), ANALYZE,
            "error: DIR/p.toml:8: analysis.frequency_hz: this design runs at its own frequency (14 Hz, from [mechanism]): leave this out"),
        case("a starter of an unknown kind", Nothing, &["init", "six_bar", "--out", "DIR"],
            "error: init: unknown kind \"six_bar\": use one of four_bar, fold_wing, bat_wing, linkage, spring_wing, unfolding_wing"),
        case("a starter over an existing file", Edit("", ""), &["init", "four_bar", "p", "--out", "DIR"],
            "error: init: DIR/p.toml: exists already, and init never replaces a file"),
        case("a starter with a slash in its name", Nothing, &["init", "four_bar", "wings/left", "--out", "DIR"],
            "error: init: name \"wings/left\": must not contain '/' (it names the report folder, and no system allows all of / \\ : * ? \" < > | in one)"),
        case("a starter in a folder that is not there", Nothing, &["init", "four_bar", "--out", "DIR/nowhere"],
            "error: --out: DIR/nowhere is not an existing folder to write the starter in"),
        case("no file", Nothing, &["run"],
            "error: the following required arguments were not provided: <FILE> (see 'flapsynth --help')"),
        case("an unknown option", Nothing, &["analyze", "problems/target_flap.toml", "--jsn"],
            "error: unexpected argument '--jsn' found (see 'flapsynth --help')"),
        case("a comparison of days", Nothing, &["compare", "problems/seed003_min_power.toml", "--seeds", "100", "--out", "DIR/out"],
            "error: --seeds 100: the comparison may do 2.59e11 sample-evaluations, more than the 1e11 one run may do: give fewer seeds or a smaller search"),
        case("zero seeds to compare", Nothing, &["compare", "problems/target_flap.toml", "--seeds", "0"],
            "error: invalid value '0' for '--seeds <N>': 0 is not in 1..=100 (see 'flapsynth --help')"),
    ]
}

/// What `dir` holds, recursively, as sorted relative paths.
fn listing(dir: &Path) -> Vec<String> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for entry in fs::read_dir(&d).unwrap() {
            let path = entry.unwrap().path();
            out.push(path.strip_prefix(dir).unwrap().display().to_string());
            if path.is_dir() {
                stack.push(path);
            }
        }
    }
    out.sort();
    out
}

#[test]
fn every_mistake_in_the_catalogue_gets_its_line() {
    let cases = cases();
    assert!(cases.len() >= 40, "{} cases", cases.len());
    let mut wrong = Vec::new();
    for case in &cases {
        let dir = tempfile::tempdir().unwrap();
        let root = dir.path().display().to_string();
        let file = dir.path().join("p.toml");
        match case.input {
            Input::Edit(from, to) => {
                assert!(
                    GOOD.contains(from),
                    "{}: {from:?} is not in GOOD",
                    case.what
                );
                fs::write(&file, GOOD.replacen(from, to, 1)).unwrap();
            }
            Input::Text(text) => fs::write(&file, text).unwrap(),
            Input::Bytes(bytes) => fs::write(&file, bytes).unwrap(),
            Input::Nothing => {}
        }
        if case.what == "a name that is a folder of the user's" {
            fs::create_dir(dir.path().join("mine")).unwrap();
            fs::write(dir.path().join("mine/notes.txt"), "mine").unwrap();
        }
        let before = listing(dir.path());
        let args: Vec<String> = case
            .args
            .iter()
            .map(|a| {
                a.replace("FILE", &file.display().to_string())
                    .replace("DIR", &root)
            })
            .collect();
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        let output = flapsynth(&args);
        let stderr = String::from_utf8_lossy(&output.stderr).replace(&root, "DIR");
        let expected = format!("{}\n", case.expected);
        if stderr != expected || output.status.code() != Some(2) || !output.stdout.is_empty() {
            wrong.push(format!(
                "{}: exit {:?}, stdout {:?}\n  got      {:?}\n  expected {:?}",
                case.what,
                output.status.code(),
                String::from_utf8_lossy(&output.stdout),
                stderr,
                expected
            ));
        }
        assert_eq!(
            listing(dir.path()),
            before,
            "{}: wrote something",
            case.what
        );
    }
    assert!(
        wrong.is_empty(),
        "{} of {} cases:\n{}",
        wrong.len(),
        cases.len(),
        wrong.join("\n")
    );
}
