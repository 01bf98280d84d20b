//! Every committed SVG of `reports/` rendered in headless Chromium and measured there: it
//! parses as XML and has a size; no two visible text boxes overlap (by more than
//! [`TOLERANCE_PX`] on each side); every key (`<g class="legend">`) lies outside every plot
//! area (`<rect class="plot-area">`) and every group of plotted data (`class="data"`); and an
//! animated SVG shows something else at two times of its cycle.
//!
//! The SVGs are parsed with the browser's strict XML parser and inlined into an HTML page
//! whose script measures them and writes the measurements into the page as JSON; Chromium's
//! `--dump-dom` prints the page, and the checks run here on what it measured. Without a
//! `chromium` on the `PATH` the tests say so and pass. Each Chromium run is stopped after
//! [`CHROMIUM_TIMEOUT`].

use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// How far two text boxes (or a key and a plot area) may run into each other, px, on each side
/// (the browser's boxes include the font's ascent and descent, which neighbours may share).
const TOLERANCE_PX: f64 = 1.0;

/// The longest one Chromium run may take.
const CHROMIUM_TIMEOUT: Duration = Duration::from_secs(120);

/// The most SVG text inlined into one page, bytes.
const BATCH_BYTES: usize = 3_000_000;

/// The browser, if there is one on the `PATH`.
fn chromium() -> Option<PathBuf> {
    let path = std::env::var_os("PATH")?;
    std::env::split_paths(&path)
        .map(|dir| dir.join("chromium"))
        .find(|p| p.is_file())
}

/// Every `.svg` under `dir`, sorted.
fn svgs_under(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        let Ok(entries) = std::fs::read_dir(&d) else {
            continue;
        };
        for entry in entries.flatten() {
            let p = entry.path();
            if p.is_dir() {
                stack.push(p);
            } else if p.extension().is_some_and(|e| e == "svg") {
                out.push(p);
            }
        }
    }
    out.sort();
    out
}

/// The script that measures every SVG of the page (`SOURCES`: name and text) and writes the
/// results as JSON into `#result`.
const SCRIPT: &str = r#"
const box = (r) => [r.left, r.top, r.right, r.bottom];
function visible(el) {
  for (let e = el; e && e.nodeType === 1; e = e.parentNode) {
    const s = getComputedStyle(e);
    if (s.display === 'none' || s.visibility === 'hidden' || parseFloat(s.opacity) === 0) {
      return false;
    }
  }
  return true;
}
function texts(svg) {
  return Array.from(svg.querySelectorAll('text'))
    .filter((t) => t.textContent.trim() !== '' && visible(t))
    .map((t) => ({ text: t.textContent.trim(), box: box(t.getBoundingClientRect()) }));
}
function shapes(svg) {
  return Array.from(svg.querySelectorAll('polyline, polygon, circle, rect, text, line, path'))
    .map((e) => box(e.getBoundingClientRect()).map((v) => v.toFixed(2)).join(','))
    .join(';');
}
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));
async function measure(name, source, host) {
  const out = { name };
  const doc = new DOMParser().parseFromString(source, 'image/svg+xml');
  const error = doc.querySelector('parsererror');
  if (error || !doc.documentElement || doc.documentElement.localName !== 'svg') {
    out.error = error ? error.textContent.slice(0, 200) : 'not an SVG';
    return out;
  }
  const svg = document.importNode(doc.documentElement, true);
  host.appendChild(svg);
  const animated = svg.querySelector('animate, set, animateTransform, animateMotion') !== null;
  if (animated) {
    svg.pauseAnimations();
    svg.setCurrentTime(0);
    await sleep(20);
  }
  const size = svg.getBoundingClientRect();
  out.size = [size.width, size.height];
  out.texts = texts(svg);
  out.legends = Array.from(svg.querySelectorAll('.legend')).map((g) => box(g.getBoundingClientRect()));
  out.areas = Array.from(svg.querySelectorAll('.plot-area')).map((r) => box(r.getBoundingClientRect()));
  out.data = Array.from(svg.querySelectorAll('.data'))
    .map((g) => box(g.getBoundingClientRect()))
    .filter((b) => b[2] > b[0] && b[3] > b[1]);
  out.animated = animated;
  if (animated) {
    const first = shapes(svg);
    svg.setCurrentTime(0.37);
    await sleep(20);
    out.moved = shapes(svg) !== first;
  }
  host.removeChild(svg);
  return out;
}
(async () => {
  const host = document.getElementById('host');
  const results = [];
  for (const [name, source] of SOURCES) {
    try {
      results.push(await measure(name, source, host));
    } catch (e) {
      results.push({ name, error: 'script: ' + e });
    }
  }
  // The markers are written in two pieces, so that the script's own text never holds them.
  document.getElementById('result').textContent =
    '@@MEAS' + 'URED@@' + JSON.stringify(results) + '@@MEAS' + 'URED-END@@';
})();
"#;

/// `svg` with its ids (and the references to them) prefixed by `prefix`, so that many SVGs
/// share one page without one's `url(#...)` finding another's element.
fn prefixed_ids(svg: &str, prefix: &str) -> String {
    svg.replace("id=\"", &format!("id=\"{prefix}"))
        .replace("url(#", &format!("url(#{prefix}"))
        .replace("href=\"#", &format!("href=\"#{prefix}"))
}

/// Render `svgs` (name, text) in one Chromium page and return what its script measured,
/// one JSON object per SVG, in order.
fn measure(browser: &Path, svgs: &[(String, String)]) -> Vec<Value> {
    let dir = std::env::temp_dir().join(format!(
        "flapsynth-render-{}-{}",
        std::process::id(),
        svgs.first().map_or(0, |s| s.1.len())
    ));
    std::fs::create_dir_all(&dir).unwrap();
    let sources: Vec<Value> = svgs
        .iter()
        .enumerate()
        .map(|(k, (name, text))| {
            Value::from(vec![name.clone(), prefixed_ids(text, &format!("s{k}-"))])
        })
        .collect();
    // Inside a <script>, "</" must not appear: JSON lets it be written "<\/".
    let json = Value::from(sources).to_string().replace("</", "<\\/");
    let page = format!(
        "<!DOCTYPE html><html><head><meta charset=\"utf-8\"></head><body style=\"margin:0\">\
         <div id=\"host\"></div><pre id=\"result\"></pre><script>const SOURCES = {json};\n{SCRIPT}</script>\
         </body></html>"
    );
    let html = dir.join("page.html");
    std::fs::write(&html, page).unwrap();
    let mut child = Command::new(browser)
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--no-first-run",
            "--disable-extensions",
            "--window-size=1200,1200",
            "--virtual-time-budget=60000",
            &format!("--user-data-dir={}", dir.join("profile").display()),
            "--dump-dom",
        ])
        .arg(format!("file://{}", html.display()))
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        .spawn()
        .expect("chromium starts");
    let mut stdout = child.stdout.take().unwrap();
    let reader = std::thread::spawn(move || {
        let mut s = String::new();
        std::io::Read::read_to_string(&mut stdout, &mut s).ok();
        s
    });
    let start = Instant::now();
    loop {
        if child.try_wait().unwrap().is_some() {
            break;
        }
        if start.elapsed() > CHROMIUM_TIMEOUT {
            child.kill().ok();
            child.wait().ok();
            panic!(
                "chromium took longer than {CHROMIUM_TIMEOUT:?} on {} SVGs",
                svgs.len()
            );
        }
        std::thread::sleep(Duration::from_millis(50));
    }
    let dom = reader.join().unwrap();
    std::fs::remove_dir_all(&dir).ok();
    let (begin, end) = ("@@MEASURED@@", "@@MEASURED-END@@");
    let (Some(a), Some(b)) = (dom.find(begin), dom.find(end)) else {
        panic!("chromium wrote no measurements (the page's script did not finish)");
    };
    let text = dom[a + begin.len()..b]
        .replace("&lt;", "<")
        .replace("&gt;", ">")
        .replace("&nbsp;", "\u{a0}")
        .replace("&amp;", "&");
    let Value::Array(results) = serde_json::from_str(&text).expect("measurements are JSON") else {
        panic!("measurements are not a list");
    };
    assert_eq!(results.len(), svgs.len());
    results
}

/// A box [left, top, right, bottom], px.
fn boxed(v: &Value) -> [f64; 4] {
    let n = |i: usize| v[i].as_f64().unwrap_or(f64::NAN);
    [n(0), n(1), n(2), n(3)]
}

/// Whether `a` and `b` overlap by more than `tolerance` px in both directions.
fn overlap(a: &[f64; 4], b: &[f64; 4], tolerance: f64) -> bool {
    let x = a[2].min(b[2]) - a[0].max(b[0]);
    let y = a[3].min(b[3]) - a[1].max(b[1]);
    x > 2.0 * tolerance && y > 2.0 * tolerance
}

/// What is wrong with one measured SVG, each problem a line.
fn problems(m: &Value) -> Vec<String> {
    let name = m["name"].as_str().unwrap_or("?");
    let mut out = Vec::new();
    if let Some(e) = m["error"].as_str() {
        return vec![format!("{name}: does not parse: {e}")];
    }
    let size = boxed(&Value::from(vec![
        0.0,
        0.0,
        m["size"][0].as_f64().unwrap_or(0.0),
        m["size"][1].as_f64().unwrap_or(0.0),
    ]));
    if !(size[2] > 0.0 && size[3] > 0.0) {
        out.push(format!("{name}: renders with no size"));
    }
    let texts: Vec<(&str, [f64; 4])> = m["texts"]
        .as_array()
        .map(|a| {
            a.iter()
                .map(|t| (t["text"].as_str().unwrap_or(""), boxed(&t["box"])))
                .collect()
        })
        .unwrap_or_default();
    for (i, (a, ba)) in texts.iter().enumerate() {
        for (b, bb) in &texts[i + 1..] {
            if overlap(ba, bb, TOLERANCE_PX) {
                out.push(format!("{name}: text \"{a}\" overlaps \"{b}\""));
            }
        }
    }
    let boxes = |key: &str| -> Vec<[f64; 4]> {
        m[key]
            .as_array()
            .map(|a| a.iter().map(boxed).collect())
            .unwrap_or_default()
    };
    for legend in boxes("legends") {
        for area in boxes("areas") {
            if overlap(&legend, &area, TOLERANCE_PX) {
                out.push(format!("{name}: a key lies on a plot area"));
            }
        }
        for data in boxes("data") {
            if overlap(&legend, &data, TOLERANCE_PX) {
                out.push(format!("{name}: a key lies on the plotted data"));
            }
        }
    }
    if m["animated"].as_bool() == Some(true) && m["moved"].as_bool() != Some(true) {
        out.push(format!("{name}: the animation shows the same at two times"));
    }
    out
}

/// Measure `svgs` in pages of at most [`BATCH_BYTES`].
fn measure_all(browser: &Path, svgs: &[(String, String)]) -> Vec<Value> {
    let mut results = Vec::new();
    let mut start = 0;
    while start < svgs.len() {
        let mut end = start;
        let mut bytes = 0;
        while end < svgs.len() && (end == start || bytes + svgs[end].1.len() <= BATCH_BYTES) {
            bytes += svgs[end].1.len();
            end += 1;
        }
        results.extend(measure(browser, &svgs[start..end]));
        start = end;
    }
    results
}

#[test]
fn every_committed_svg_renders_cleanly() {
    let Some(browser) = chromium() else {
        println!("skipped: no chromium on the PATH");
        return;
    };
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let files = svgs_under(&root.join("reports"));
    assert!(!files.is_empty(), "no SVGs under reports/");
    let svgs: Vec<(String, String)> = files
        .iter()
        .map(|p| {
            let name = p.strip_prefix(root).unwrap_or(p).display().to_string();
            (name, std::fs::read_to_string(p).unwrap())
        })
        .collect();
    let started = Instant::now();
    let results = measure_all(&browser, &svgs);
    let found: Vec<String> = results.iter().flat_map(problems).collect();
    let animations = results
        .iter()
        .filter(|m| m["animated"].as_bool() == Some(true))
        .count();
    println!(
        "{} SVGs ({animations} animated) measured in {:.1} s",
        results.len(),
        started.elapsed().as_secs_f64()
    );
    assert!(animations > 0, "no animation among the reports");
    assert!(
        found.is_empty(),
        "{} problems:\n{}",
        found.len(),
        found.join("\n")
    );
}

/// The page every synthetic case is drawn on: a 300 by 200 px SVG holding `body`.
fn page(body: &str) -> String {
    format!(
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="300" height="200" viewBox="0 0 300 200">{body}</svg>"#
    )
}

#[test]
fn the_checks_fail_on_svgs_with_each_fault() {
    let Some(browser) = chromium() else {
        println!("skipped: no chromium on the PATH");
        return;
    };
    let text = |x: u32, y: u32, s: &str| {
        format!(r#"<text x="{x}" y="{y}" font-family="sans-serif" font-size="14">{s}</text>"#)
    };
    let area = r#"<rect class="plot-area" x="20" y="20" width="200" height="120" fill="none"/>"#;
    let data = r#"<g class="data"><polyline points="20,130 120,40 220,130" fill="none" stroke="black"/></g>"#;
    let legend = |x: u32, y: u32| {
        format!(
            r#"<g class="legend"><polyline points="{x},{y} {},{y}" stroke="red"/>{}</g>"#,
            x + 20,
            text(x + 24, y + 4, "curve")
        )
    };
    let moving = |to: u32| {
        format!(
            r#"<circle cx="50" cy="50" r="5"><animate attributeName="cx" dur="1s" repeatCount="indefinite" values="50;{to}"/></circle>"#
        )
    };
    let cases: Vec<(&str, String, Option<&str>)> = vec![
        (
            "clean",
            page(&format!(
                "{area}{data}{}{}{}{}",
                legend(20, 170),
                text(230, 30, "apart"),
                text(230, 60, "words"),
                moving(150)
            )),
            None,
        ),
        (
            "overlapping texts",
            page(&format!(
                "{}{}",
                text(20, 30, "overlapping"),
                text(30, 34, "texts")
            )),
            Some("overlaps"),
        ),
        (
            "key on the plot area",
            page(&format!("{area}{}", legend(60, 100))),
            Some("on a plot area"),
        ),
        (
            "key on the data",
            page(&format!("{data}{}", legend(100, 50))),
            Some("on the plotted data"),
        ),
        (
            "frozen animation",
            page(&moving(50)),
            Some("same at two times"),
        ),
        (
            "not XML",
            "<svg xmlns=\"http://www.w3.org/2000/svg\"><g></svg>".to_string(),
            Some("does not parse"),
        ),
        (
            "no size",
            r#"<svg xmlns="http://www.w3.org/2000/svg" width="0" height="0"/>"#.to_string(),
            Some("no size"),
        ),
    ];
    let svgs: Vec<(String, String)> = cases
        .iter()
        .map(|(name, svg, _)| (name.to_string(), svg.clone()))
        .collect();
    let results = measure(&browser, &svgs);
    for ((name, _, expected), m) in cases.iter().zip(&results) {
        let found = problems(m);
        match expected {
            None => assert!(found.is_empty(), "{name}: {found:?}"),
            Some(what) => assert!(
                found.iter().any(|p| p.contains(what)),
                "{name}: expected a problem with \"{what}\", found {found:?}"
            ),
        }
    }
}

#[test]
fn overlap_allows_the_tolerance_and_no_more() {
    let a = [0.0, 0.0, 10.0, 10.0];
    assert!(
        !overlap(&a, &[9.0, 0.0, 20.0, 10.0], 1.0),
        "1 px is allowed"
    );
    assert!(overlap(&a, &[7.0, 0.0, 20.0, 10.0], 1.0), "3 px is not");
    assert!(!overlap(&a, &[10.5, 10.5, 20.0, 20.0], 1.0));
}
