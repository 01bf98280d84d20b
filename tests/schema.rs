//! The JSON contract: every committed `reports/*/design.json` and the `analyze --json` output
//! of every committed problem file validate against the JSON Schemas in `schema/`; documents
//! that break the contract are rejected; and the poses agree with the mechanism they are
//! written beside: every point where its placement puts it, every link rigid, a four-bar's
//! joints as far apart as its link lengths and its ground pivots where `mechanism` says.

use flapsynth::problem::Problem;
use flapsynth::report::animation_samples;
use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;

/// How close a pose must satisfy the geometry it is checked against, mm.
const TOLERANCE_MM: f64 = 1e-9;

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn read_json(path: &Path) -> Value {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// The schema `schema/<name>.schema.json`.
fn schema(name: &str) -> Value {
    read_json(&root().join("schema").join(format!("{name}.schema.json")))
}

fn validator(name: &str) -> jsonschema::Validator {
    jsonschema::draft202012::new(&schema(name))
        .unwrap_or_else(|e| panic!("schema/{name}.schema.json does not compile: {e}"))
}

fn design_validator() -> &'static jsonschema::Validator {
    static V: OnceLock<jsonschema::Validator> = OnceLock::new();
    V.get_or_init(|| validator("design"))
}

fn analyze_validator() -> &'static jsonschema::Validator {
    static V: OnceLock<jsonschema::Validator> = OnceLock::new();
    V.get_or_init(|| validator("analyze"))
}

/// Every error of `document` against `validator`, as "path: message" (at most 8).
fn errors(validator: &jsonschema::Validator, document: &Value) -> Vec<String> {
    validator
        .iter_errors(document)
        .take(8)
        .map(|e| format!("{}: {e}", e.instance_path()))
        .collect()
}

/// The committed problem files, sorted.
fn problem_files() -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(root().join("problems"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    files.sort();
    files
}

/// Every committed `reports/*/design.json`, by folder name, sorted.
fn committed_designs() -> &'static [(String, Value)] {
    static DOCS: OnceLock<Vec<(String, Value)>> = OnceLock::new();
    DOCS.get_or_init(|| {
        let mut docs: Vec<(String, Value)> = std::fs::read_dir(root().join("reports"))
            .unwrap()
            .map(|e| e.unwrap().path())
            .filter(|p| p.join("design.json").is_file())
            .map(|p| {
                let name = p.file_name().unwrap().to_string_lossy().into_owned();
                (name, read_json(&p.join("design.json")))
            })
            .collect();
        docs.sort_by(|a, b| a.0.cmp(&b.0));
        docs
    })
}

/// `flapsynth analyze FILE --json` of every committed problem, by file stem, run on two
/// threads.
fn analyze_documents() -> &'static [(String, Value)] {
    static DOCS: OnceLock<Vec<(String, Value)>> = OnceLock::new();
    DOCS.get_or_init(|| {
        let files = problem_files();
        let run = |path: &PathBuf| {
            let output = Command::new(env!("CARGO_BIN_EXE_flapsynth"))
                .args(["analyze", path.to_str().unwrap(), "--json"])
                .output()
                .unwrap();
            assert_eq!(
                output.status.code(),
                Some(0),
                "{}: {output:?}",
                path.display()
            );
            let stem = path.file_stem().unwrap().to_string_lossy().into_owned();
            let doc: Value = serde_json::from_slice(&output.stdout)
                .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
            (stem, doc)
        };
        let (even, odd): (Vec<_>, Vec<_>) = files.iter().enumerate().partition(|(i, _)| i % 2 == 0);
        let (mut docs, other) = std::thread::scope(|s| {
            let other = s.spawn(|| odd.iter().map(|(_, p)| run(p)).collect::<Vec<_>>());
            let mine: Vec<_> = even.iter().map(|(_, p)| run(p)).collect();
            (mine, other.join().unwrap())
        });
        docs.extend(other);
        docs.sort_by(|a, b| a.0.cmp(&b.0));
        docs
    })
}

/// One committed design.json and one analyze output, for the tests that break them.
fn samples() -> (Value, Value) {
    let design = committed_designs()
        .iter()
        .find(|(n, _)| n == "seed003_single_crank")
        .unwrap()
        .1
        .clone();
    let analyze = analyze_documents()
        .iter()
        .find(|(n, _)| n == "seed003_min_power")
        .unwrap()
        .1
        .clone();
    (design, analyze)
}

#[test]
fn the_schemas_are_draft_2020_12_schemas() {
    for name in ["design", "analyze"] {
        let s = schema(name);
        assert_eq!(
            s["$schema"], "https://json-schema.org/draft/2020-12/schema",
            "{name}"
        );
        jsonschema::meta::validate(&s).unwrap_or_else(|e| panic!("schema/{name}.schema.json: {e}"));
    }
    // A schema that breaks the meta-schema is caught, so the check above can fail.
    assert!(jsonschema::meta::validate(&serde_json::json!({"type": 12})).is_err());
}

#[test]
fn the_schemas_share_their_definitions() {
    // Both documents hold one design's figures the same way: one set of definitions, kept
    // alike in both files.
    assert_eq!(schema("design")["$defs"], schema("analyze")["$defs"]);
}

#[test]
fn every_committed_design_json_follows_the_schema() {
    let docs = committed_designs();
    assert_eq!(docs.len(), problem_files().len(), "one report per problem");
    for (name, doc) in docs {
        let found = errors(design_validator(), doc);
        assert!(found.is_empty(), "reports/{name}/design.json: {found:#?}");
        assert_eq!(
            doc["schema_version"],
            flapsynth::report::json::SCHEMA_VERSION
        );
    }
}

#[test]
fn every_analyze_json_follows_the_schema() {
    let docs = analyze_documents();
    assert_eq!(docs.len(), problem_files().len());
    for (name, doc) in docs {
        let found = errors(analyze_validator(), doc);
        assert!(
            found.is_empty(),
            "analyze problems/{name}.toml --json: {found:#?}"
        );
        assert_eq!(
            doc["schema_version"],
            flapsynth::report::json::SCHEMA_VERSION
        );
    }
}

#[test]
fn the_version_is_major_dot_minor_from_1_0() {
    let version = flapsynth::report::json::SCHEMA_VERSION;
    let parts: Vec<u32> = version.split('.').map(|p| p.parse().unwrap()).collect();
    assert_eq!(parts.len(), 2, "{version}");
    assert_eq!(parts[0], 1, "{version}");
}

#[test]
fn a_document_without_schema_version_is_rejected() {
    let (mut design, mut analyze) = samples();
    assert!(design_validator().is_valid(&design));
    assert!(analyze_validator().is_valid(&analyze));
    design.as_object_mut().unwrap().remove("schema_version");
    analyze.as_object_mut().unwrap().remove("schema_version");
    assert!(!design_validator().is_valid(&design));
    assert!(!analyze_validator().is_valid(&analyze));
}

#[test]
fn a_schema_version_of_another_major_or_form_is_rejected() {
    let (design, _) = samples();
    for (version, valid) in [
        ("1.0", true),
        ("1.7", true),
        ("1.12", true),
        ("2.0", false),
        ("0.9", false),
        ("1", false),
        ("1.0.0", false),
        ("1.01", false),
        ("v1.0", false),
    ] {
        let mut doc = design.clone();
        doc["schema_version"] = Value::from(version);
        assert_eq!(design_validator().is_valid(&doc), valid, "{version}");
    }
    let mut doc = design.clone();
    doc["schema_version"] = Value::from(1.0);
    assert!(!design_validator().is_valid(&doc), "a number");
}

#[test]
fn a_mechanism_reduced_to_its_kind_string_is_rejected() {
    let (design, analyze) = samples();
    for (validator, doc) in [
        (design_validator(), &design),
        (analyze_validator(), &analyze),
    ] {
        let mut broken = doc.clone();
        broken["mechanism"] = broken["mechanism"]["kind"].clone();
        assert!(broken["mechanism"].is_string());
        assert!(!validator.is_valid(&broken));
    }
    // In the nominal design's figures too.
    let mut broken = design.clone();
    broken["nominal"]["mechanism"] = Value::from("four_bar");
    assert!(!design_validator().is_valid(&broken));
}

/// A change that breaks a document.
type Breakage = fn(&mut Value);

#[test]
fn a_mechanism_or_poses_missing_a_part_is_rejected() {
    let (design, _) = samples();
    let breakages: [(&str, Breakage); 12] = [
        ("no poses", |d| {
            d.as_object_mut().unwrap().remove("poses");
        }),
        ("no dimensions", |d| {
            d["mechanism"].as_object_mut().unwrap().remove("dimensions");
        }),
        ("no ground pivots", |d| {
            d["mechanism"]
                .as_object_mut()
                .unwrap()
                .remove("ground_pivots");
        }),
        ("a dimension without its unit", |d| {
            d["mechanism"]["dimensions"]["crank_mm"]
                .as_object_mut()
                .unwrap()
                .remove("unit");
        }),
        ("a design variable without its bounds", |d| {
            d["mechanism"]["dimensions"]["coupler_mm"]
                .as_object_mut()
                .unwrap()
                .remove("min");
        }),
        ("a dyad without its branch", |d| {
            d["mechanism"]["points"][3]
                .as_object_mut()
                .unwrap()
                .remove("branch");
        }),
        ("a branch that is neither side", |d| {
            d["mechanism"]["points"][3]["branch"] = Value::from("up");
        }),
        ("an unknown placement", |d| {
            d["mechanism"]["points"][0]["placement"] = Value::from("floating");
        }),
        ("a pose coordinate as text", |d| {
            d["poses"]["points"]["B"]["x_mm"][0] = Value::from("12.5");
        }),
        ("more poses than the bound", |d| {
            let list = d["poses"]["points"]["B"]["x_mm"].as_array_mut().unwrap();
            let first = list[0].clone();
            list.resize(73, first);
        }),
        ("a number beyond any finite reading", |d| {
            d["poses"]["points"]["B"]["y_mm"][1] = serde_json::json!(1e301);
        }),
        ("a null objective with no reason", |d| {
            d["objective"] = Value::Null;
        }),
    ];
    for (what, breaking) in breakages {
        let mut doc = design.clone();
        breaking(&mut doc);
        assert_ne!(doc, design, "{what}: nothing changed");
        assert!(!design_validator().is_valid(&doc), "{what} is accepted");
    }
}

/// Every design in a document: the reported one and, in design.json, the nominal one.
fn designs_of(doc: &Value) -> Vec<&Value> {
    let mut designs = vec![doc];
    if doc["nominal"].is_object() {
        designs.push(&doc["nominal"]);
    }
    designs
}

/// Every document: each committed design.json and each analyze output, named.
fn every_document() -> Vec<(String, &'static Value)> {
    committed_designs()
        .iter()
        .map(|(n, d)| (format!("reports/{n}/design.json"), d))
        .chain(
            analyze_documents()
                .iter()
                .map(|(n, d)| (format!("analyze {n}"), d)),
        )
        .collect()
}

fn f(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"))
}

/// The position of `point` at pose `i`, mm.
fn at(poses: &Value, point: &str, i: usize) -> [f64; 2] {
    let p = &poses["points"][point];
    [f(&p["x_mm"][i]), f(&p["y_mm"][i])]
}

fn distance(a: [f64; 2], b: [f64; 2]) -> f64 {
    (a[0] - b[0]).hypot(a[1] - b[1])
}

fn assert_near(what: &str, got: f64, want: f64) {
    assert!(
        (got - want).abs() <= TOLERANCE_MM,
        "{what}: {got} vs {want} ({:e} apart)",
        (got - want).abs()
    );
}

#[test]
fn every_pose_puts_each_point_where_its_placement_says() {
    let mut checked = 0;
    for (name, doc) in every_document() {
        for design in designs_of(doc) {
            let (m, poses) = (&design["mechanism"], &design["poses"]);
            let count = poses["count"].as_u64().unwrap() as usize;
            for i in 0..count {
                let crank = f(&poses["crank_angle_deg"][i]).to_radians();
                for p in m["points"].as_array().unwrap() {
                    let point = p["name"].as_str().unwrap();
                    let x = at(poses, point, i);
                    let what = |part: &str| format!("{name}: pose {i}, {point} {part}");
                    let of = |key: &str| at(poses, p[key].as_str().unwrap(), i);
                    match p["placement"].as_str().unwrap() {
                        "fixed" => {
                            assert_near(&what("x"), x[0], f(&p["x_mm"]));
                            assert_near(&what("y"), x[1], f(&p["y_mm"]));
                        }
                        "crank" => {
                            let (o, r) = (of("pivot"), f(&p["radius_mm"]));
                            let angle = f(&p["ratio"]) * crank + f(&p["phase_deg"]).to_radians();
                            assert_near(&what("x"), x[0], o[0] + r * angle.cos());
                            assert_near(&what("y"), x[1], o[1] + r * angle.sin());
                        }
                        "dyad" => {
                            let (a, b) = (of("first"), of("second"));
                            assert_near(&what("to first"), distance(x, a), f(&p["first_mm"]));
                            assert_near(&what("to second"), distance(x, b), f(&p["second_mm"]));
                            let side =
                                (b[0] - a[0]) * (x[1] - a[1]) - (b[1] - a[1]) * (x[0] - a[0]);
                            let left = p["branch"] == "left";
                            assert!(
                                side > 0.0 && left || side < 0.0 && !left,
                                "{}",
                                what("side")
                            );
                        }
                        "rigid" => {
                            let (o, t) = (of("origin"), of("toward"));
                            let length = distance(o, t);
                            let e = [(t[0] - o[0]) / length, (t[1] - o[1]) / length];
                            let (along, across) = (f(&p["along_mm"]), f(&p["across_mm"]));
                            assert_near(&what("x"), x[0], o[0] + along * e[0] - across * e[1]);
                            assert_near(&what("y"), x[1], o[1] + along * e[1] + across * e[0]);
                        }
                        other => panic!("{}: placement {other}", what("")),
                    }
                    checked += 1;
                }
            }
        }
    }
    assert!(checked > 10_000, "{checked} point poses checked");
}

#[test]
fn every_link_keeps_its_shape_and_every_ground_pivot_stays_put() {
    for (name, doc) in every_document() {
        for design in designs_of(doc) {
            let (m, poses) = (&design["mechanism"], &design["poses"]);
            let count = poses["count"].as_u64().unwrap() as usize;
            for link in m["links"].as_array().unwrap() {
                let points: Vec<&str> = link["points"]
                    .as_array()
                    .unwrap()
                    .iter()
                    .map(|p| p.as_str().unwrap())
                    .collect();
                for (k, a) in points.iter().enumerate() {
                    for b in &points[k + 1..] {
                        let first = distance(at(poses, a, 0), at(poses, b, 0));
                        for i in 1..count {
                            assert_near(
                                &format!("{name}: link {} {a}-{b} at pose {i}", link["name"]),
                                distance(at(poses, a, i), at(poses, b, i)),
                                first,
                            );
                        }
                    }
                }
            }
            for pivot in m["ground_pivots"].as_array().unwrap() {
                let point = pivot["name"].as_str().unwrap();
                for i in 0..count {
                    let x = at(poses, point, i);
                    assert_near(&format!("{name}: {point} x"), x[0], f(&pivot["x_mm"]));
                    assert_near(&format!("{name}: {point} y"), x[1], f(&pivot["y_mm"]));
                }
            }
        }
    }
}

/// A four-bar's poses against its own dimensions: O2 at the origin and O4 at `ground_mm` in
/// the direction `ground_angle_deg`; A on its crank circle at the crank angle from the
/// ground line; B at `coupler_mm` from A and `rocker_mm` from O4; T at `wing_length_mm`
/// from O4, `spar_offset_deg` from the rocker line O4 -> B.
#[test]
fn four_bar_poses_have_the_link_lengths_of_its_dimensions() {
    let mut four_bars = 0;
    for (name, doc) in every_document() {
        for design in designs_of(doc) {
            let (m, poses) = (&design["mechanism"], &design["poses"]);
            if m["kind"] != "four_bar" {
                continue;
            }
            four_bars += 1;
            let dim = |key: &str| f(&m["dimensions"][key]["value"]);
            let ground = dim("ground_angle_deg").to_radians();
            let o4 = [
                dim("ground_mm") * ground.cos(),
                dim("ground_mm") * ground.sin(),
            ];
            let pivot = |point: &str| {
                let p = m["ground_pivots"]
                    .as_array()
                    .unwrap()
                    .iter()
                    .find(|p| p["name"] == point)
                    .unwrap_or_else(|| panic!("{name}: no ground pivot {point}"));
                [f(&p["x_mm"]), f(&p["y_mm"])]
            };
            assert_near(&format!("{name}: O2 x"), pivot("O2")[0], 0.0);
            assert_near(&format!("{name}: O2 y"), pivot("O2")[1], 0.0);
            assert_near(&format!("{name}: O4 x"), pivot("O4")[0], o4[0]);
            assert_near(&format!("{name}: O4 y"), pivot("O4")[1], o4[1]);
            let count = poses["count"].as_u64().unwrap() as usize;
            assert!(count > 1, "{name}");
            for i in 0..count {
                let p = |point: &str| at(poses, point, i);
                let what = |part: &str| format!("{name}: pose {i}, {part}");
                assert_near(&what("O2 x"), p("O2")[0], 0.0);
                assert_near(&what("O2 y"), p("O2")[1], 0.0);
                assert_near(&what("O4 x"), p("O4")[0], o4[0]);
                assert_near(&what("O4 y"), p("O4")[1], o4[1]);
                assert_near(&what("O2-A"), distance(p("O2"), p("A")), dim("crank_mm"));
                assert_near(&what("A-B"), distance(p("A"), p("B")), dim("coupler_mm"));
                assert_near(&what("O4-B"), distance(p("O4"), p("B")), dim("rocker_mm"));
                assert_near(&what("O2-O4"), distance(p("O2"), p("O4")), dim("ground_mm"));
                let crank = f(&poses["crank_angle_deg"][i]).to_radians() + ground;
                assert_near(&what("A x"), p("A")[0], dim("crank_mm") * crank.cos());
                assert_near(&what("A y"), p("A")[1], dim("crank_mm") * crank.sin());
                let (b, o) = (p("B"), p("O4"));
                let spar = (b[1] - o[1]).atan2(b[0] - o[0]) + dim("spar_offset_deg").to_radians();
                let wing = m["dimensions"]["wing_length_mm"]["value"]
                    .as_f64()
                    .unwrap_or(dim("rocker_mm"));
                assert_near(&what("T x"), p("T")[0], o[0] + wing * spar.cos());
                assert_near(&what("T y"), p("T")[1], o[1] + wing * spar.sin());
            }
        }
    }
    assert!(four_bars >= 20, "{four_bars} four-bar designs");
}

#[test]
fn poses_are_the_reports_samples_of_the_cycle() {
    for (name, doc) in every_document() {
        for design in designs_of(doc) {
            let (m, poses) = (&design["mechanism"], &design["poses"]);
            let steps = poses["samples_per_cycle"].as_u64().unwrap() as usize;
            let picked = animation_samples(steps);
            let count = poses["count"].as_u64().unwrap() as usize;
            assert_eq!(count, picked.len(), "{name}");
            assert!(count <= flapsynth::report::animation::FRAMES, "{name}");
            let sample: Vec<usize> = poses["sample"]
                .as_array()
                .unwrap()
                .iter()
                .map(|k| k.as_u64().unwrap() as usize)
                .collect();
            assert_eq!(sample, picked, "{name}");
            for key in ["phase_deg", "time_s", "crank_angle_deg"] {
                assert_eq!(poses[key].as_array().unwrap().len(), count, "{name}: {key}");
            }
            let period = f(&poses["time_s"][1]) / (sample[1] as f64 / steps as f64);
            for (i, &k) in sample.iter().enumerate() {
                let phase = 360.0 * k as f64 / steps as f64;
                assert!(
                    (f(&poses["phase_deg"][i]) - phase).abs() < 1e-9,
                    "{name}: {i}"
                );
                let time = period * k as f64 / steps as f64;
                assert!((f(&poses["time_s"][i]) - time).abs() < 1e-12 * period.max(1.0));
            }
            // Every point of the mechanism has a pose, and nothing else does.
            let mut named: Vec<&str> = m["points"]
                .as_array()
                .unwrap()
                .iter()
                .map(|p| p["name"].as_str().unwrap())
                .collect();
            let listed: Vec<&str> = design["points"]
                .as_array()
                .unwrap()
                .iter()
                .map(|p| p.as_str().unwrap())
                .collect();
            assert_eq!(named, listed, "{name}: points in solving order");
            named.sort();
            let mut posed: Vec<&str> = poses["points"]
                .as_object()
                .unwrap()
                .keys()
                .map(String::as_str)
                .collect();
            posed.sort();
            assert_eq!(named, posed, "{name}");
            for p in poses["points"].as_object().unwrap().values() {
                assert_eq!(p["x_mm"].as_array().unwrap().len(), count, "{name}");
                assert_eq!(p["y_mm"].as_array().unwrap().len(), count, "{name}");
            }
        }
    }
}

/// The unit a key's suffix names: the report's own table (the JSON must say what the
/// report's tables say).
fn unit_by_suffix(key: &str) -> Option<&'static str> {
    flapsynth::report::markdown::KEY_UNITS
        .into_iter()
        .find(|(suffix, _)| key.ends_with(suffix))
        .map(|(_, unit)| unit)
}

#[test]
fn dimensions_are_the_mechanism_keys_with_units_and_the_search_variables_marked() {
    let mut in_section = 0;
    for path in problem_files() {
        let problem = Problem::load(&path).unwrap();
        let stem = path.file_stem().unwrap().to_string_lossy().into_owned();
        let (_, design) = committed_designs()
            .iter()
            .find(|(n, _)| *n == problem.name)
            .unwrap();
        let (_, analyze) = analyze_documents()
            .iter()
            .find(|(n, _)| *n == stem)
            .unwrap();
        let variables: Vec<(&str, f64, f64)> = problem
            .optimize
            .as_ref()
            .map(|o| {
                o.variables
                    .iter()
                    .map(|v| (v.name.as_str(), v.min, v.max))
                    .collect()
            })
            .unwrap_or_default();
        let keys = problem.mechanism.parameter_keys();
        for (what, figures) in [
            ("design.json", design),
            ("design.json nominal", &design["nominal"]),
            ("analyze", analyze),
        ] {
            let m = &figures["mechanism"];
            let what = format!("{stem} {what}");
            assert_eq!(m["kind"], problem.mechanism.kind(), "{what}");
            assert_eq!(m["section"]["kind"], problem.mechanism.kind(), "{what}");
            let dims = m["dimensions"].as_object().unwrap();
            let mut listed: Vec<&String> = dims.keys().collect();
            let mut wanted: Vec<&String> = keys.iter().collect();
            listed.sort();
            wanted.sort();
            assert_eq!(listed, wanted, "{what}");
            for (key, d) in dims {
                if let Some(unit) = unit_by_suffix(key) {
                    assert_eq!(d["unit"], unit, "{what}: {key}");
                } else {
                    assert_eq!(d["unit"], "", "{what}: {key}");
                }
                let variable = variables.iter().find(|v| v.0 == key);
                assert_eq!(d["design_variable"], variable.is_some(), "{what}: {key}");
                if let Some(&(_, min, max)) = variable {
                    assert_eq!((f(&d["min"]), f(&d["max"])), (min, max), "{what}: {key}");
                }
                // The section holds the same number under the same key, unless it leaves the
                // key at its default.
                if let Some(written) = m["section"].get(key) {
                    assert_eq!(written, &d["value"], "{what}: section.{key}");
                    in_section += 1;
                }
            }
        }
        // The nominal design and the analysis are the file's own design; the reported one
        // has the search's values.
        for key in &keys {
            let file = problem.mechanism.parameter(key).unwrap();
            for figures in [&design["nominal"], analyze] {
                assert_eq!(
                    f(&figures["mechanism"]["dimensions"][key]["value"]),
                    file,
                    "{stem}: {key}"
                );
            }
            if let Some(value) = design["design"][key].as_f64() {
                assert_eq!(
                    f(&design["mechanism"]["dimensions"][key]["value"]),
                    value,
                    "{stem}: {key}"
                );
            }
        }
    }
    assert!(
        in_section > 500,
        "{in_section} dimensions found in their sections"
    );
}

#[test]
fn a_four_bars_circuit_is_among_its_facts_and_its_dyads_branch_follows_it() {
    let mut seen = [false; 2];
    for (name, doc) in every_document() {
        for design in designs_of(doc) {
            let m = &design["mechanism"];
            if m["kind"] != "four_bar" {
                continue;
            }
            let circuit = m["section"]["circuit"].as_str().unwrap();
            assert_eq!(m["facts"]["circuit"], circuit, "{name}");
            let b = m["points"]
                .as_array()
                .unwrap()
                .iter()
                .find(|p| p["name"] == "B")
                .unwrap();
            // B closes the dyad A -> O4: the open circuit takes one side, the crossed the other.
            let branch = b["branch"].as_str().unwrap();
            match circuit {
                "open" => {
                    assert_eq!(branch, "left", "{name}");
                    seen[0] = true;
                }
                "crossed" => {
                    assert_eq!(branch, "right", "{name}");
                    seen[1] = true;
                }
                other => panic!("{name}: circuit {other}"),
            }
        }
    }
    assert_eq!(
        seen,
        [true, true],
        "both circuits among the committed files"
    );
}

/// Paths of nulls that no `null_reasons` of their object explains.
fn unexplained(value: &Value, path: &str, explained: bool, out: &mut Vec<String>) {
    match value {
        Value::Null if !explained => out.push(path.to_string()),
        Value::Array(items) => {
            for (i, item) in items.iter().enumerate() {
                unexplained(item, &format!("{path}[{i}]"), explained, out);
            }
        }
        Value::Object(map) => {
            for (key, item) in map {
                if key == "null_reasons" {
                    continue;
                }
                let reason = map
                    .get("null_reasons")
                    .and_then(|r| r.get(key))
                    .and_then(Value::as_str)
                    .is_some_and(|r| !r.trim().is_empty());
                let explained = reason && !item.is_object();
                unexplained(item, &format!("{path}.{key}"), explained, out);
            }
        }
        _ => {}
    }
}

#[test]
fn every_null_in_every_document_is_explained() {
    for (name, doc) in every_document() {
        let mut found = Vec::new();
        unexplained(doc, "", false, &mut found);
        assert!(
            found.is_empty(),
            "{name}: {:?}",
            &found[..found.len().min(8)]
        );
    }
    // The check finds a null without a reason.
    let mut found = Vec::new();
    unexplained(
        &serde_json::json!({"a": {"b": null, "c": [1, null]}}),
        "",
        false,
        &mut found,
    );
    assert_eq!(found, [".a.b", ".a.c[1]"]);
}
