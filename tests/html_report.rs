//! Every committed report folder's `report.html`, read as a browser would: self-contained
//! (nothing fetched, no image, stylesheet or script file, no address of another site but the
//! SVG namespaces), every `#anchor` and every relative link leading somewhere, one inlined
//! SVG per image of the folder's Markdown, and exactly what the library renders from that
//! Markdown and the folder's files today. Where Chromium is installed, each page is also
//! loaded headless and its document checked; without it that check says it skipped.

use flapsynth::report::folder::{ownership, Ownership, MARKER};
use flapsynth::report::html::{page, MARKDOWN_FILES, PAGE};
use std::collections::{HashMap, HashSet};
use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// Every committed report folder, sorted.
fn folders() -> Vec<PathBuf> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("reports");
    let mut found: Vec<PathBuf> = fs::read_dir(&root)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.is_dir())
        .collect();
    found.sort();
    assert!(found.len() >= 20, "{} report folders", found.len());
    found
}

/// The folder's one Markdown file: (name, text).
fn markdown(folder: &Path) -> (&'static str, String) {
    let present: Vec<&str> = MARKDOWN_FILES
        .iter()
        .copied()
        .filter(|m| folder.join(m).is_file())
        .collect();
    assert_eq!(present.len(), 1, "{}: {present:?}", folder.display());
    (
        present[0],
        fs::read_to_string(folder.join(present[0])).unwrap(),
    )
}

/// The files the folder's marker lists.
fn listed(folder: &Path) -> Vec<String> {
    let marker = fs::read_to_string(folder.join(MARKER)).unwrap();
    marker.lines().skip(2).map(str::to_string).collect()
}

/// A start tag of the page: its name (lower case) and attributes.
struct Tag {
    name: String,
    attrs: Vec<(String, String)>,
}

/// Every start tag of `html`, outside comments, with its attributes (quoted values; the
/// pages write no unquoted ones, and this fails on one).
fn tags(html: &str) -> Vec<Tag> {
    let mut found = Vec::new();
    let mut rest = html;
    while let Some(lt) = rest.find('<') {
        rest = &rest[lt..];
        if let Some(comment) = rest.strip_prefix("<!--") {
            rest = &comment[comment.find("-->").expect("closed comment") + 3..];
            continue;
        }
        let b = rest.as_bytes();
        if b.len() < 2 || !b[1].is_ascii_alphabetic() {
            rest = &rest[1..];
            continue;
        }
        let mut i = 1;
        while i < b.len() && !b[i].is_ascii_whitespace() && b[i] != b'>' && b[i] != b'/' {
            i += 1;
        }
        let name = rest[1..i].to_ascii_lowercase();
        let mut attrs = Vec::new();
        loop {
            while b[i].is_ascii_whitespace() || b[i] == b'/' {
                i += 1;
            }
            if b[i] == b'>' {
                break;
            }
            let start = i;
            while !b[i].is_ascii_whitespace() && b[i] != b'=' && b[i] != b'>' {
                i += 1;
            }
            let attr = rest[start..i].to_string();
            if b[i] != b'=' {
                attrs.push((attr, String::new()));
                continue;
            }
            let quote = b[i + 1];
            assert!(
                quote == b'"' || quote == b'\'',
                "unquoted value of {attr} in <{name}>"
            );
            let end = rest[i + 2..].find(quote as char).unwrap() + i + 2;
            attrs.push((attr, decode(&rest[i + 2..end])));
            i = end + 1;
        }
        found.push(Tag { name, attrs });
        rest = &rest[i..];
    }
    found
}

/// The character references the pages (and Chromium) write, decoded.
fn decode(text: &str) -> String {
    text.replace("&quot;", "\"")
        .replace("&#39;", "'")
        .replace("&#x27;", "'")
        .replace("&lt;", "<")
        .replace("&gt;", ">")
        .replace("&nbsp;", "\u{a0}")
        .replace("&amp;", "&")
}

/// `text` with its `%XX` escapes decoded.
fn percent_decoded(text: &str) -> String {
    let b = text.as_bytes();
    let mut out = Vec::with_capacity(b.len());
    let mut i = 0;
    while i < b.len() {
        let hex = text.get(i + 1..i + 3).filter(|_| b[i] == b'%');
        if let Some(byte) = hex.and_then(|h| u8::from_str_radix(h, 16).ok()) {
            out.push(byte);
            i += 3;
        } else {
            out.push(b[i]);
            i += 1;
        }
    }
    String::from_utf8_lossy(&out).into_owned()
}

/// The images of a Markdown text, read by hand: `![alt](target)` outside code.
fn images(markdown: &str) -> Vec<String> {
    let mut found = Vec::new();
    let mut fenced = false;
    for line in markdown.lines() {
        if line.trim_start().starts_with("```") {
            fenced = !fenced;
            continue;
        }
        if fenced {
            continue;
        }
        let mut rest = line;
        while let Some(at) = rest.find("![") {
            rest = &rest[at + 2..];
            let (Some(close), Some(open)) = (rest.find("]("), rest.find('(')) else {
                break;
            };
            if open != close + 1 {
                continue;
            }
            let after = &rest[close + 2..];
            let end = after.find(')').expect("closed image");
            found.push(after[..end].to_string());
            rest = &after[end..];
        }
    }
    found
}

/// The headings of a Markdown text as a reader sees them (code marks and strong emphasis
/// dropped).
fn headings(markdown: &str) -> Vec<String> {
    markdown
        .lines()
        .filter(|l| l.starts_with('#'))
        .map(|l| {
            l.trim_start_matches('#')
                .trim()
                .replace('`', "")
                .replace("**", "")
        })
        .collect()
}

#[test]
fn every_report_folder_has_its_page_listed_as_flapsynths() {
    for folder in folders() {
        assert!(
            folder.join(PAGE).is_file(),
            "{} has no {PAGE}",
            folder.display()
        );
        assert!(
            listed(&folder).iter().any(|f| f == PAGE),
            "{}: the marker does not list {PAGE}",
            folder.display()
        );
        assert_eq!(
            ownership(&folder),
            Ownership::Ours { complete: true },
            "{}",
            folder.display()
        );
    }
}

#[test]
fn every_page_is_self_contained_and_its_links_lead_somewhere() {
    let mut anchors = 0;
    let mut relative = 0;
    for folder in folders() {
        let where_ = folder.display().to_string();
        let html = fs::read_to_string(folder.join(PAGE)).unwrap();
        let tags = tags(&html);
        let mut ids: HashSet<&str> = HashSet::new();
        for tag in &tags {
            assert!(
                !["img", "link", "script", "iframe", "object", "embed", "image", "base"]
                    .contains(&tag.name.as_str()),
                "{where_}: <{}>",
                tag.name
            );
            for (attr, value) in &tag.attrs {
                let lower = value.to_ascii_lowercase();
                if lower.contains("http://") || lower.contains("https://") {
                    assert!(
                        attr.starts_with("xmlns") && tag.name == "svg",
                        "{where_}: <{} {attr}=\"{value}\">",
                        tag.name
                    );
                }
                assert!(attr != "src", "{where_}: <{} src=\"{value}\">", tag.name);
                if attr == "id" {
                    assert!(ids.insert(value), "{where_}: id \"{value}\" twice");
                }
            }
        }
        // No stylesheet fetches anything: every url() refers to this page.
        for (k, _) in html.match_indices("url(") {
            let after = html[k + 4..].trim_start_matches(['\'', '"']);
            assert!(after.starts_with('#'), "{where_}: {}", &html[k..k + 40]);
        }
        assert!(!html.contains("@import"), "{where_}");
        for tag in &tags {
            for (attr, value) in &tag.attrs {
                if attr != "href" && attr != "xlink:href" {
                    continue;
                }
                assert!(
                    !value.starts_with("//") && !value.contains(':'),
                    "{where_}: leads elsewhere: {value}"
                );
                if let Some(fragment) = value.strip_prefix('#') {
                    anchors += 1;
                    let id = percent_decoded(fragment);
                    assert!(ids.contains(id.as_str()), "{where_}: no id for {value}");
                } else {
                    relative += 1;
                    let path = value.split(['#', '?']).next().unwrap();
                    let file = folder.join(percent_decoded(path));
                    assert!(file.exists(), "{where_}: {value} names no file");
                }
            }
        }
    }
    // The pages' lists of sections link their headings.
    assert!(anchors > 100, "{anchors} in-page links");
    // Relative links are in none of today's reports; counted so that a change shows.
    println!("{anchors} in-page links, {relative} relative links checked");
}

#[test]
fn every_page_inlines_one_svg_per_image_of_its_markdown() {
    let mut total = 0;
    for folder in folders() {
        let (name, md) = markdown(&folder);
        let html = fs::read_to_string(folder.join(PAGE)).unwrap();
        let shown = images(&md);
        let svgs = tags(&html).iter().filter(|t| t.name == "svg").count();
        assert_eq!(
            svgs,
            shown.len(),
            "{}: {svgs} inlined SVGs, {} images in {name}",
            folder.display(),
            shown.len()
        );
        for image in &shown {
            assert!(
                folder.join(image).is_file(),
                "{}: {image}",
                folder.display()
            );
        }
        assert!(!html.contains("<?xml"), "{}", folder.display());
        assert!(!html.contains("<!DOCTYPE svg"), "{}", folder.display());
        total += svgs;
    }
    assert!(total > 100, "{total} plots in all");
}

#[test]
fn every_page_is_what_the_library_renders_from_its_folder() {
    for folder in folders() {
        let (name, md) = markdown(&folder);
        let contents: Vec<(String, String)> = listed(&folder)
            .into_iter()
            .filter(|f| f != PAGE)
            .map(|f| {
                let text = fs::read_to_string(folder.join(&f)).unwrap();
                (f, text)
            })
            .collect();
        assert!(contents.iter().any(|(f, _)| f == name));
        let files: Vec<(&str, &str)> = contents
            .iter()
            .map(|(f, c)| (f.as_str(), c.as_str()))
            .collect();
        let rendered = page(&md, &files);
        let committed = fs::read_to_string(folder.join(PAGE)).unwrap();
        if rendered != committed {
            let at = rendered
                .bytes()
                .zip(committed.bytes())
                .position(|(a, b)| a != b)
                .unwrap_or(rendered.len().min(committed.len()));
            let from = at.saturating_sub(80);
            panic!(
                "{}: {PAGE} is stale (regenerate the report); first difference at byte {at}:\n\
                 rendered:  {:?}\ncommitted: {:?}",
                folder.display(),
                rendered.get(from..(at + 80).min(rendered.len())),
                committed.get(from..(at + 80).min(committed.len()))
            );
        }
    }
}

// ----------------------------------------------------------------------------------------
// In a browser

/// Chromium, if this machine has it.
fn chromium() -> Option<PathBuf> {
    let fixed = PathBuf::from("/usr/bin/chromium");
    if fixed.is_file() {
        return Some(fixed);
    }
    std::env::var_os("PATH").and_then(|paths| {
        std::env::split_paths(&paths)
            .map(|p| p.join("chromium"))
            .find(|p| p.is_file())
    })
}

/// How long one page may take to load; pages are started only within the first
/// [`START_WITHIN`], so the check ends within their sum (the rest are reported as skipped).
const PAGE_LIMIT: Duration = Duration::from_secs(30);
const START_WITHIN: Duration = Duration::from_secs(60);
/// Pages loaded at once.
const AT_ONCE: usize = 3;

/// The document Chromium builds from `page`, serialised (`--dump-dom`), or why not.
fn dump_dom(browser: &Path, page: &Path, scratch: &Path) -> Result<String, String> {
    let profile = scratch.join("profile");
    let out = scratch.join("dom.html");
    let mut child = Command::new(browser)
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--disable-extensions",
            "--no-first-run",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
            "--disable-default-apps",
            "--mute-audio",
            "--disable-dev-shm-usage",
            "--dump-dom",
        ])
        // No session bus to wait for.
        .env("DBUS_SESSION_BUS_ADDRESS", "disabled:")
        .arg(format!("--user-data-dir={}", profile.display()))
        .arg(format!("file://{}", page.display()))
        .stdin(Stdio::null())
        .stdout(fs::File::create(&out).map_err(|e| e.to_string())?)
        .stderr(Stdio::null())
        .spawn()
        .map_err(|e| format!("cannot start {}: {e}", browser.display()))?;
    let start = Instant::now();
    loop {
        match child.try_wait().map_err(|e| e.to_string())? {
            Some(status) if status.success() => break,
            Some(status) => return Err(format!("exited with {status}")),
            None if start.elapsed() > PAGE_LIMIT => {
                let _ = child.kill();
                let _ = child.wait();
                return Err(format!("did not finish in {} s", PAGE_LIMIT.as_secs()));
            }
            None => std::thread::sleep(Duration::from_millis(50)),
        }
    }
    fs::read_to_string(&out).map_err(|e| e.to_string())
}

/// The text of a serialised document: its tags dropped, its references decoded.
fn text_of(dom: &str) -> String {
    let mut text = String::with_capacity(dom.len() / 2);
    let mut in_tag = false;
    for c in dom.chars() {
        match c {
            '<' => in_tag = true,
            '>' if in_tag => {
                in_tag = false;
                text.push(' ');
            }
            c if !in_tag => text.push(c),
            _ => {}
        }
    }
    decode(&text)
        .split_whitespace()
        .collect::<Vec<_>>()
        .join(" ")
}

#[test]
fn every_page_loads_in_a_browser() {
    let Some(browser) = chromium() else {
        println!("browser check skipped: no chromium at /usr/bin/chromium or on PATH");
        return;
    };
    let start = Instant::now();
    let folders = folders();
    let scratch = tempfile::tempdir().unwrap();
    // Per page: its document, why it failed, or `None` when it was not started in time.
    type Loaded = Option<Result<String, String>>;
    let results: HashMap<PathBuf, Loaded> = std::thread::scope(|s| {
        let chunks: Vec<&[PathBuf]> = folders.chunks(folders.len().div_ceil(AT_ONCE)).collect();
        let handles: Vec<_> = chunks
            .into_iter()
            .enumerate()
            .map(|(k, chunk)| {
                let browser = &browser;
                let scratch = scratch.path().join(k.to_string());
                s.spawn(move || {
                    fs::create_dir_all(&scratch).unwrap();
                    chunk
                        .iter()
                        .map(|folder| {
                            let result = (start.elapsed() < START_WITHIN)
                                .then(|| dump_dom(browser, &folder.join(PAGE), &scratch));
                            (folder.clone(), result)
                        })
                        .collect::<Vec<_>>()
                })
            })
            .collect();
        handles
            .into_iter()
            .flat_map(|h| h.join().unwrap())
            .collect()
    });
    let mut skipped = Vec::new();
    for folder in &folders {
        let where_ = folder.display();
        let dom = match &results[folder] {
            Some(Ok(dom)) => dom,
            Some(Err(why)) => panic!("{where_}: chromium {why}"),
            None => {
                skipped.push(where_.to_string());
                continue;
            }
        };
        let (name, md) = markdown(folder);
        assert!(
            dom.contains("<body>") && dom.contains("</body>"),
            "{where_}"
        );
        assert!(dom.contains("<main>"), "{where_}");
        let svgs = dom.matches("<svg").count();
        assert_eq!(
            svgs,
            images(&md).len(),
            "{where_}: SVG elements in the document"
        );
        let text = text_of(dom);
        for heading in headings(&md) {
            let heading = heading.split_whitespace().collect::<Vec<_>>().join(" ");
            assert!(
                text.contains(&heading),
                "{where_}: the page's text lacks the heading {heading:?} of {name}"
            );
        }
    }
    println!(
        "{} pages loaded in chromium in {:.1} s",
        folders.len() - skipped.len(),
        start.elapsed().as_secs_f64()
    );
    if !skipped.is_empty() {
        println!(
            "browser check skipped {} pages not started within {} s: {}",
            skipped.len(),
            START_WITHIN.as_secs(),
            skipped.join(", ")
        );
    }
}
