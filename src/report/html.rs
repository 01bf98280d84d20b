//! `report.html`: a folder's Markdown (`report.md`, `comparison.md` or `beside.md`) as one
//! self-contained page, for a browser with no network and no other file.
//!
//! The Markdown is parsed by pulldown-cmark (CommonMark with tables; no math, so formulas
//! stay as written) and rendered by its HTML writer, with these changes made on its events:
//!
//! - every heading gets an id, GitHub's way (lower case, spaces to `-`, punctuation dropped,
//!   `-1`, `-2`, ... on repeats), so `#links` written for GitHub work here too, and the page
//!   opens with a list of its sections;
//! - an image whose file is an SVG among the folder's files is inlined (its prolog dropped,
//!   its ids prefixed so that every id in the page is unique, their references with them); any
//!   other image becomes a plain link to its file (text only, if it names another site);
//! - a link to another site is shown as its text and address, not as a link (the page never
//!   leads the browser out); a relative link is kept, except that a link to a folder's
//!   Markdown ([`MARKDOWN_FILES`]) goes to that folder's page instead; `#anchors` are kept;
//! - raw HTML in the Markdown is shown as text (inline) or as code (a block), never passed
//!   through.
//!
//! The page carries its own small stylesheet and a content-security policy that forbids
//! loading anything. Rendering never fails: the page is a pure function of the Markdown and
//! the folder's files ([`page`]).

use super::File;
use pulldown_cmark::{
    CodeBlockKind, CowStr, Event, HeadingLevel, LinkType, Options, Parser, Tag, TagEnd,
};
use std::collections::{HashMap, HashSet};
use std::fmt::Write;

/// The page's file name in every report folder.
pub const PAGE: &str = "report.html";

/// The Markdown files flapsynth writes, one per folder: a relative link to one of them is a
/// link to its folder's page.
pub const MARKDOWN_FILES: [&str; 3] = ["report.md", "comparison.md", "beside.md"];

/// The page's stylesheet.
const STYLE: &str = "\
body { font-family: system-ui, -apple-system, 'Segoe UI', Roboto, Helvetica, Arial, sans-serif;
  line-height: 1.5; color: #1e1e1e; background: #fff; max-width: 62rem; margin: 0 auto;
  padding: 1rem 1.25rem 4rem; overflow-wrap: break-word; }
h1, h2, h3, h4 { line-height: 1.25; margin: 1.6em 0 0.5em; }
h1 { font-size: 1.9rem; border-bottom: 2px solid #ddd; padding-bottom: 0.25em; }
h2 { font-size: 1.45rem; border-bottom: 1px solid #e4e4e4; padding-bottom: 0.2em; }
h3 { font-size: 1.15rem; }
code, pre { font-family: ui-monospace, SFMono-Regular, Menlo, Consolas, 'Liberation Mono',
  monospace; font-size: 0.9em; }
code { background: #f3f3f3; border-radius: 3px; padding: 0.05em 0.3em; }
pre { background: #f6f6f6; border: 1px solid #e2e2e2; border-radius: 4px; padding: 0.6em 0.8em;
  overflow-x: auto; }
pre code { background: none; padding: 0; }
blockquote { margin: 1em 0; padding: 0.1em 1em; border-left: 4px solid #c8d3e0;
  background: #f8f9fb; color: #333; }
div.table { overflow-x: auto; margin: 1em 0; }
table { border-collapse: collapse; font-variant-numeric: tabular-nums; }
th, td { border: 1px solid #c8c8c8; padding: 0.25em 0.6em; vertical-align: top; }
th { background: #f0f0f0; }
tbody tr:nth-child(even) { background: #fafafa; }
svg.plot { display: block; max-width: 100%; height: auto; margin: 1em auto; }
nav.contents { background: #f7f7f7; border: 1px solid #e2e2e2; border-radius: 4px;
  padding: 0.4em 1em; margin: 1em 0; }
nav.contents ol { margin: 0.3em 0; padding-left: 1.5em; columns: 2 16rem; }
a { color: #1f64be; }
";

/// What a page's links may not do: load anything, from anywhere.
const POLICY: &str = "default-src 'none'; style-src 'unsafe-inline'";

/// The page of a report folder whose Markdown is the file `markdown` among `files`
/// (`("report.html", page)`; an empty page if it is not among them).
pub fn file(files: &[File], markdown: &str) -> File {
    let list: Vec<(&str, &str)> = files.iter().map(|(n, c)| (*n, c.as_str())).collect();
    let text = list
        .iter()
        .find(|(name, _)| *name == markdown)
        .map_or("", |(_, c)| *c);
    (PAGE, page(text, &list))
}

/// The page of `markdown`, its images inlined from `files` ((file name, contents) of the
/// report folder).
pub fn page(markdown: &str, files: &[(&str, &str)]) -> String {
    let events: Vec<Event> = Parser::new_ext(markdown, Options::ENABLE_TABLES).collect();
    let headings = headings(&events);
    let mut ids = Ids::default();
    let heading_ids: Vec<String> = headings.iter().map(|h| ids.heading(&h.text)).collect();
    let title = headings
        .first()
        .map_or("flapsynth report", |h| h.text.as_str());
    let contents = contents(&headings, &heading_ids);

    let mut out: Vec<Event> = Vec::with_capacity(events.len());
    let mut next_heading = 0;
    let mut contents_placed = contents.is_empty();
    // Per open link: `None` when it stays a link, else the text that replaces its end.
    let mut links: Vec<Option<String>> = Vec::new();
    let mut events = events.into_iter();
    while let Some(event) = events.next() {
        match event {
            Event::Start(Tag::Heading {
                level,
                classes,
                attrs,
                ..
            }) => {
                let id = heading_ids.get(next_heading).cloned();
                next_heading += 1;
                out.push(Event::Start(Tag::Heading {
                    level,
                    id: id.map(CowStr::from),
                    classes,
                    attrs,
                }));
            }
            Event::End(TagEnd::Heading(level)) => {
                out.push(Event::End(TagEnd::Heading(level)));
                if !contents_placed && level == HeadingLevel::H1 {
                    out.push(Event::Html(contents.clone().into()));
                    contents_placed = true;
                }
            }
            Event::Start(Tag::Image { dest_url, .. }) => {
                let alt = alt_text(&mut events);
                out.push(Event::Html(image(&dest_url, &alt, files, &mut ids).into()));
            }
            Event::Start(Tag::Link {
                link_type,
                dest_url,
                title,
                id,
            }) => match target(&dest_url) {
                Target::Here(href) if link_type != LinkType::Email => {
                    links.push(None);
                    out.push(Event::Start(Tag::Link {
                        link_type,
                        dest_url: href.into(),
                        title,
                        id,
                    }));
                }
                // Its text stays; the address follows it unless the text is the address.
                _ => links.push(Some(match link_type {
                    LinkType::Autolink | LinkType::Email => String::new(),
                    _ => format!(" ({dest_url})"),
                })),
            },
            Event::End(TagEnd::Link) => match links.pop().flatten() {
                None => out.push(Event::End(TagEnd::Link)),
                Some(address) if address.is_empty() => {}
                Some(address) => out.push(Event::Text(address.into())),
            },
            Event::Start(Tag::Table(alignments)) => {
                out.push(Event::Html("<div class=\"table\">\n".into()));
                out.push(Event::Start(Tag::Table(alignments)));
            }
            Event::End(TagEnd::Table) => {
                out.push(Event::End(TagEnd::Table));
                out.push(Event::Html("</div>\n".into()));
            }
            Event::Start(Tag::HtmlBlock) => {
                out.push(Event::Start(Tag::CodeBlock(CodeBlockKind::Indented)));
            }
            Event::End(TagEnd::HtmlBlock) => out.push(Event::End(TagEnd::CodeBlock)),
            Event::Html(text) | Event::InlineHtml(text) => out.push(Event::Text(text)),
            other => out.push(other),
        }
    }

    let mut body = String::with_capacity(markdown.len() * 2);
    if !contents_placed {
        body.push_str(&contents);
    }
    pulldown_cmark::html::push_html(&mut body, out.into_iter());
    let mut html = String::with_capacity(body.len() + STYLE.len() + 512);
    // Writing to a String cannot fail.
    let _ = write!(
        html,
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n\
         <meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n\
         <meta http-equiv=\"Content-Security-Policy\" content=\"{POLICY}\">\n\
         <meta name=\"generator\" content=\"flapsynth\">\n\
         <title>{}</title>\n<style>\n{STYLE}</style>\n</head>\n<body>\n<main>\n{body}</main>\n\
         </body>\n</html>\n",
        escape(title)
    );
    html
}

/// A heading of the Markdown: its level and its text (code spans included).
struct Heading {
    level: HeadingLevel,
    text: String,
}

/// Every heading of `events`, in order.
fn headings(events: &[Event]) -> Vec<Heading> {
    let mut found = Vec::new();
    let mut current: Option<Heading> = None;
    for event in events {
        match event {
            Event::Start(Tag::Heading { level, .. }) => {
                current = Some(Heading {
                    level: *level,
                    text: String::new(),
                });
            }
            Event::End(TagEnd::Heading(_)) => found.extend(current.take()),
            Event::Text(t) | Event::Code(t) | Event::InlineHtml(t) => {
                if let Some(h) = current.as_mut() {
                    h.text.push_str(t);
                }
            }
            Event::SoftBreak | Event::HardBreak => {
                if let Some(h) = current.as_mut() {
                    h.text.push(' ');
                }
            }
            _ => {}
        }
    }
    found
}

/// The list of sections (the second-level headings) when there are at least two, else empty.
fn contents(headings: &[Heading], ids: &[String]) -> String {
    let sections: Vec<(&Heading, &String)> = headings
        .iter()
        .zip(ids)
        .filter(|(h, _)| h.level == HeadingLevel::H2)
        .collect();
    if sections.len() < 2 {
        return String::new();
    }
    let mut nav = String::from("<nav class=\"contents\" aria-label=\"Sections\">\n<ol>\n");
    for (heading, id) in sections {
        let _ = writeln!(
            nav,
            "<li><a href=\"#{}\">{}</a></li>",
            escape(&percent_fragment(id)),
            escape(&heading.text)
        );
    }
    nav.push_str("</ol>\n</nav>\n");
    nav
}

/// An id as a URL fragment: what a browser percent-decodes back to it.
fn percent_fragment(id: &str) -> String {
    let mut out = String::with_capacity(id.len());
    for byte in id.bytes() {
        if byte.is_ascii_alphanumeric() || b"-_.~".contains(&byte) {
            out.push(byte as char);
        } else {
            let _ = write!(out, "%{byte:02X}");
        }
    }
    out
}

/// Consume an image's events up to its end; its alternative text.
fn alt_text<'a>(events: &mut impl Iterator<Item = Event<'a>>) -> String {
    let mut alt = String::new();
    let mut depth = 0usize;
    for event in events {
        match event {
            Event::Start(_) => depth += 1,
            Event::End(TagEnd::Image) if depth == 0 => break,
            Event::End(_) => depth = depth.saturating_sub(1),
            Event::Text(t) | Event::Code(t) | Event::InlineHtml(t) | Event::Html(t) => {
                alt.push_str(&t)
            }
            Event::SoftBreak | Event::HardBreak => alt.push(' '),
            _ => {}
        }
    }
    alt
}

/// Where a link leads.
#[derive(Debug, PartialEq, Eq)]
enum Target {
    /// Another site, or anything with a scheme (`https:`, `mailto:`, `data:`, `//host`).
    Elsewhere,
    /// This page (`#anchor`), or a file beside it or in another report folder: the href.
    Here(String),
}

/// Where `url` leads, a link to a folder's Markdown turned into one to its page.
fn target(url: &str) -> Target {
    if url.starts_with("//") || scheme(url) {
        return Target::Elsewhere;
    }
    let cut = url.find(['#', '?']).unwrap_or(url.len());
    let (path, rest) = url.split_at(cut);
    let (folder, name) = path.rsplit_once('/').map_or(("", path), |(f, n)| (f, n));
    if MARKDOWN_FILES.contains(&name) {
        let folder = if folder.is_empty() && path.contains('/') {
            "/".to_string()
        } else if folder.is_empty() {
            String::new()
        } else {
            format!("{folder}/")
        };
        return Target::Here(format!("{folder}{PAGE}{rest}"));
    }
    Target::Here(url.to_string())
}

/// Whether `url` starts with a scheme (`letter (letter | digit | + | - | .)* :`).
fn scheme(url: &str) -> bool {
    let Some(colon) = url.find(':') else {
        return false;
    };
    let name = &url[..colon];
    let mut chars = name.chars();
    chars.next().is_some_and(|c| c.is_ascii_alphabetic())
        && chars.all(|c| c.is_ascii_alphanumeric() || "+-.".contains(c))
}

/// An image of the Markdown: its SVG inlined when `url` names an SVG among `files`, else a
/// plain link to it (or its text and address, when it is elsewhere).
fn image(url: &str, alt: &str, files: &[(&str, &str)], ids: &mut Ids) -> String {
    let name = url.strip_prefix("./").unwrap_or(url);
    let svg = files
        .iter()
        .find(|(file, _)| *file == name && file.ends_with(".svg"))
        .and_then(|(file, contents)| inline_svg(contents, file, alt, ids));
    if let Some(svg) = svg {
        return svg;
    }
    let shown = if alt.is_empty() { url } else { alt };
    match target(url) {
        Target::Elsewhere if alt.is_empty() => escape(url),
        Target::Elsewhere => escape(&format!("{alt} ({url})")),
        Target::Here(href) => format!(
            "<a href=\"{}\">{}</a>",
            escape(&percent_href(&href)),
            escape(shown)
        ),
    }
}

/// A relative URL with the bytes an href may not hold raw percent-encoded (spaces, quotes,
/// non-ASCII), as pulldown-cmark's writer does for links.
fn percent_href(url: &str) -> String {
    let mut out = String::with_capacity(url.len());
    for byte in url.bytes() {
        if byte.is_ascii_graphic() && !b"\"'<>\\^`{|}".contains(&byte) {
            out.push(byte as char);
        } else {
            let _ = write!(out, "%{byte:02X}");
        }
    }
    out
}

/// The ids of one page: every one given out once.
#[derive(Default)]
struct Ids {
    used: HashSet<String>,
}

impl Ids {
    /// The id of a heading of text `text`: its GitHub slug, `-1`, `-2`, ... added on repeats.
    fn heading(&mut self, text: &str) -> String {
        let mut base = slug(text);
        if base.is_empty() {
            base = "section".into();
        }
        let mut id = base.clone();
        let mut n = 0;
        while self.used.contains(&id) {
            n += 1;
            id = format!("{base}-{n}");
        }
        self.used.insert(id.clone());
        id
    }

    /// Whether `id` is free.
    fn free(&self, id: &str) -> bool {
        !self.used.contains(id)
    }

    /// Take `id`.
    fn take(&mut self, id: String) {
        self.used.insert(id);
    }
}

/// GitHub's anchor of a heading: lower case, letters, digits, `-` and `_` kept, spaces to
/// `-`, everything else dropped.
pub fn slug(text: &str) -> String {
    text.trim()
        .chars()
        .flat_map(char::to_lowercase)
        .filter_map(|c| match c {
            ' ' => Some('-'),
            '-' | '_' => Some(c),
            c if c.is_alphanumeric() => Some(c),
            _ => None,
        })
        .collect()
}

/// `text` safe in HTML text and in a quoted attribute value.
pub fn escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            c => out.push(c),
        }
    }
    out
}

// ----------------------------------------------------------------------------------------
// SVG

/// A piece of an SVG document.
#[derive(Debug)]
enum Piece<'a> {
    /// A start tag (or an empty element `<x/>`).
    Start {
        name: &'a str,
        attrs: Vec<(&'a str, &'a str)>,
        empty: bool,
    },
    /// An end tag.
    End(&'a str),
    /// Character data, a comment or a CDATA section: copied as it is (but for the references
    /// in a stylesheet).
    Text(&'a str),
    /// An XML declaration, processing instruction or document type: dropped.
    Prolog,
}

/// `svg` in pieces, or `None` when it is not well-formed enough to be read.
fn pieces(svg: &str) -> Option<Vec<Piece<'_>>> {
    let mut out = Vec::new();
    let mut rest = svg.strip_prefix('\u{feff}').unwrap_or(svg);
    while !rest.is_empty() {
        let Some(lt) = rest.find('<') else {
            out.push(Piece::Text(rest));
            break;
        };
        if lt > 0 {
            out.push(Piece::Text(&rest[..lt]));
            rest = &rest[lt..];
        }
        let (piece, len) = if rest.starts_with("<!--") {
            let end = rest.find("-->")? + 3;
            (Piece::Text(&rest[..end]), end)
        } else if rest.starts_with("<![CDATA[") {
            let end = rest.find("]]>")? + 3;
            (Piece::Text(&rest[..end]), end)
        } else if rest.starts_with("<?") {
            (Piece::Prolog, rest.find("?>")? + 2)
        } else if rest.starts_with("<!") {
            (Piece::Prolog, doctype_len(rest)?)
        } else if let Some(tail) = rest.strip_prefix("</") {
            let end = tail.find('>')?;
            (Piece::End(tail[..end].trim()), end + 3)
        } else {
            start_tag(rest)?
        };
        out.push(piece);
        rest = &rest[len..];
    }
    Some(out)
}

/// The length of a `<!DOCTYPE ...>` at the start of `text`, internal subset included.
fn doctype_len(text: &str) -> Option<usize> {
    let mut depth = 0usize;
    let mut quote: Option<char> = None;
    for (i, c) in text.char_indices().skip(2) {
        match (quote, c) {
            (Some(q), c) if c == q => quote = None,
            (Some(_), _) => {}
            (None, '"' | '\'') => quote = Some(c),
            (None, '[') => depth += 1,
            (None, ']') => depth = depth.checked_sub(1)?,
            (None, '>') if depth == 0 => return Some(i + 1),
            _ => {}
        }
    }
    None
}

/// The start tag at the start of `text` and its length.
fn start_tag(text: &str) -> Option<(Piece<'_>, usize)> {
    let bytes = text.as_bytes();
    let name_end = text[1..]
        .find(|c: char| c.is_whitespace() || c == '/' || c == '>')
        .map(|i| i + 1)?;
    let name = &text[1..name_end];
    if name.is_empty() {
        return None;
    }
    let mut attrs = Vec::new();
    let mut i = name_end;
    loop {
        while bytes.get(i)?.is_ascii_whitespace() {
            i += 1;
        }
        match bytes.get(i)? {
            b'>' => {
                return Some((
                    Piece::Start {
                        name,
                        attrs,
                        empty: false,
                    },
                    i + 1,
                ))
            }
            b'/' if bytes.get(i + 1) == Some(&b'>') => {
                return Some((
                    Piece::Start {
                        name,
                        attrs,
                        empty: true,
                    },
                    i + 2,
                ))
            }
            _ => {}
        }
        let attr_end = text[i..]
            .find(|c: char| c.is_whitespace() || c == '=' || c == '/' || c == '>')
            .map(|k| k + i)?;
        let attr = &text[i..attr_end];
        i = attr_end;
        while bytes.get(i)?.is_ascii_whitespace() {
            i += 1;
        }
        if bytes.get(i)? != &b'=' || attr.is_empty() {
            return None;
        }
        i += 1;
        while bytes.get(i)?.is_ascii_whitespace() {
            i += 1;
        }
        let quote = *bytes.get(i)?;
        if quote != b'"' && quote != b'\'' {
            return None;
        }
        let close = text[i + 1..].find(quote as char)? + i + 1;
        attrs.push((attr, &text[i + 1..close]));
        i = close + 1;
    }
}

/// `svg` (the file `file`, shown for the text `alt`) ready to stand in a page: its prolog
/// dropped, its ids (and every reference to them: `href="#x"`, `url(#x)`, an animation's
/// `x.end`, an `aria-labelledby` list, `#x` in a stylesheet) given a prefix that makes them
/// unique in the page, and its root marked as a plot (`class="plot"`, `role="img"`, the
/// alternative text as its label, a `viewBox` from its size when it has none). `None` when
/// the file is not an SVG document this can read.
fn inline_svg(svg: &str, file: &str, alt: &str, ids: &mut Ids) -> Option<String> {
    let pieces = pieces(svg)?;
    // The root: the first element, which must be an <svg>.
    let root = pieces
        .iter()
        .position(|p| matches!(p, Piece::Start { .. }))?;
    if pieces[..root]
        .iter()
        .any(|p| matches!(p, Piece::Text(t) if !t.trim().is_empty() && !t.trim_start().starts_with("<!--")))
    {
        return None;
    }
    let Piece::Start { name: "svg", .. } = pieces[root] else {
        return None;
    };
    // The ids the document declares, in order.
    let mut declared: Vec<&str> = Vec::new();
    for piece in &pieces[root..] {
        if let Piece::Start { attrs, .. } = piece {
            declared.extend(attrs.iter().filter(|(a, _)| *a == "id").map(|(_, v)| *v));
        }
    }
    let stem: String = file
        .strip_suffix(".svg")
        .unwrap_or(file)
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '_' || c == '-' {
                c
            } else {
                '-'
            }
        })
        .collect();
    let mut prefix = format!("{stem}-");
    let mut n = 1;
    while !declared.iter().all(|id| ids.free(&format!("{prefix}{id}"))) {
        n += 1;
        prefix = format!("{stem}-{n}-");
    }
    // Old id -> new id; a repeated id gets one of its own (references go to the first).
    let mut renamed: HashMap<&str, String> = HashMap::new();
    let mut repeats: Vec<String> = Vec::new();
    for &id in &declared {
        let base = format!("{prefix}{id}");
        let mut new = base.clone();
        let mut k = 1;
        while !ids.free(&new) {
            k += 1;
            new = format!("{base}-{k}");
        }
        ids.take(new.clone());
        if renamed.contains_key(id) {
            repeats.push(new);
        } else {
            renamed.insert(id, new);
        }
    }
    let mut repeats = repeats.into_iter();
    let mut seen: HashSet<&str> = HashSet::new();

    let mut out = String::with_capacity(svg.len() + prefix.len() * declared.len() + 128);
    let mut depth = 0usize;
    let mut in_style = false;
    for piece in &pieces[root..] {
        match piece {
            Piece::Start { name, attrs, empty } => {
                out.push('<');
                out.push_str(name);
                let is_root = depth == 0;
                let mut has = (false, false, false, false);
                for &(attr, value) in attrs {
                    let value = match attr {
                        "id" if !seen.insert(value) => {
                            repeats.next().unwrap_or_else(|| value.to_string())
                        }
                        "id" => renamed
                            .get(value)
                            .cloned()
                            .unwrap_or_else(|| value.to_string()),
                        "href" | "xlink:href" => match value.strip_prefix('#') {
                            Some(id) => renamed
                                .get(id)
                                .map_or_else(|| value.to_string(), |new| format!("#{new}")),
                            None => value.to_string(),
                        },
                        "begin" | "end" => timing(value, &renamed),
                        "aria-labelledby" | "aria-describedby" => value
                            .split_whitespace()
                            .map(|id| renamed.get(id).map_or(id, String::as_str))
                            .collect::<Vec<_>>()
                            .join(" "),
                        _ => urls(value, &renamed),
                    };
                    let value = if is_root && attr == "class" {
                        has.0 = true;
                        format!("plot {value}")
                    } else {
                        value
                    };
                    has.1 |= is_root && attr == "role";
                    has.2 |= is_root && (attr == "aria-label" || attr == "aria-labelledby");
                    has.3 |= is_root && attr == "viewBox";
                    let _ = write!(out, " {attr}=\"{}\"", value.replace('"', "&quot;"));
                }
                if is_root {
                    if !has.0 {
                        out.push_str(" class=\"plot\"");
                    }
                    if !has.1 {
                        out.push_str(" role=\"img\"");
                    }
                    if !has.2 && !alt.is_empty() {
                        let _ = write!(out, " aria-label=\"{}\"", escape(alt));
                    }
                    if !has.3 {
                        if let Some(view) = view_box(attrs) {
                            let _ = write!(out, " viewBox=\"{view}\"");
                        }
                    }
                }
                if *empty {
                    out.push_str("/>");
                    if is_root {
                        break;
                    }
                } else {
                    out.push('>');
                    depth += 1;
                    in_style = *name == "style";
                }
            }
            Piece::End(name) => {
                let _ = write!(out, "</{name}>");
                in_style = false;
                depth = depth.saturating_sub(1);
                if depth == 0 {
                    break;
                }
            }
            Piece::Text(text) if in_style => out.push_str(&stylesheet(text, &renamed)),
            Piece::Text(text) => out.push_str(text),
            Piece::Prolog => {}
        }
    }
    if depth != 0 {
        return None;
    }
    Some(out)
}

/// A root's `viewBox` from its plain `width` and `height` (numbers, or in px).
fn view_box(attrs: &[(&str, &str)]) -> Option<String> {
    let size = |key: &str| -> Option<f64> {
        let (_, v) = attrs.iter().find(|(a, _)| *a == key)?;
        let v: f64 = v.trim().trim_end_matches("px").trim().parse().ok()?;
        (v.is_finite() && v > 0.0).then_some(v)
    };
    Some(format!("0 0 {} {}", size("width")?, size("height")?))
}

/// An animation's `begin` or `end` list with its element references (`x.end`, `x.click`,
/// `x.repeat(1)`) renamed.
fn timing(value: &str, renamed: &HashMap<&str, String>) -> String {
    value
        .split(';')
        .map(|item| {
            let lead = item.len() - item.trim_start().len();
            let (space, body) = item.split_at(lead);
            match body.split_once('.') {
                Some((id, event)) if renamed.contains_key(id) => {
                    format!("{space}{}.{event}", renamed[id])
                }
                _ => item.to_string(),
            }
        })
        .collect::<Vec<_>>()
        .join(";")
}

/// `text` with every `url(#x)` (quoted or not) of a renamed `x` renamed.
fn urls(text: &str, renamed: &HashMap<&str, String>) -> String {
    if !text.contains("url(") {
        return text.to_string();
    }
    let mut out = String::with_capacity(text.len());
    let mut rest = text;
    while let Some(at) = rest.find("url(") {
        let (before, after) = rest.split_at(at + 4);
        out.push_str(before);
        let quote_len = after.len() - after.trim_start_matches(['\'', '"', ' ']).len();
        let (quote, inner) = after.split_at(quote_len);
        out.push_str(quote);
        rest = inner;
        if let Some(reference) = rest.strip_prefix('#') {
            let end = reference
                .find(|c: char| c == ')' || c == '\'' || c == '"' || c.is_whitespace())
                .unwrap_or(reference.len());
            let id = &reference[..end];
            out.push('#');
            out.push_str(renamed.get(id).map_or(id, String::as_str));
            rest = &reference[end..];
        }
    }
    out.push_str(rest);
    out
}

/// A stylesheet's text with its `url(#x)` and `#x` selectors of renamed ids renamed.
fn stylesheet(text: &str, renamed: &HashMap<&str, String>) -> String {
    let text = urls(text, renamed);
    let mut out = String::with_capacity(text.len());
    let mut rest = text.as_str();
    while let Some(at) = rest.find('#') {
        out.push_str(&rest[..=at]);
        let after = &rest[at + 1..];
        let end = after
            .find(|c: char| !(c.is_alphanumeric() || c == '-' || c == '_'))
            .unwrap_or(after.len());
        let id = &after[..end];
        out.push_str(renamed.get(id).map_or(id, String::as_str));
        rest = &after[end..];
    }
    out.push_str(rest);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    const PLOT: &str = "<svg width=\"10\" height=\"5\" xmlns=\"http://www.w3.org/2000/svg\">\
        <rect id=\"box\" width=\"10\" height=\"5\"/></svg>\n";

    fn render(markdown: &str, files: &[(&str, &str)]) -> String {
        page(markdown, files)
    }

    /// The part of a page between `<main>` and `</main>`.
    fn body(page: &str) -> String {
        let start = page.find("<main>\n").unwrap() + 7;
        let end = page.rfind("</main>").unwrap();
        page[start..end].to_string()
    }

    #[test]
    fn text_is_escaped_and_raw_html_is_shown_not_passed() {
        let md = "# A <b>bold</b> & \"quoted\" title\n\nx < y && 1/2 <phi'^2> \
                  <script>alert(1)</script>\n\n<div onclick=\"x\">\nblock\n</div>\n";
        let html = render(md, &[]);
        assert!(
            html.contains(
                "<title>A &lt;b&gt;bold&lt;/b&gt; &amp; &quot;quoted&quot; title</title>"
            ),
            "{html}"
        );
        let main = body(&html);
        assert!(
            main.contains("x &lt; y &amp;&amp; 1/2 &lt;phi'^2&gt;"),
            "{main}"
        );
        assert!(
            main.contains("&lt;script&gt;alert(1)&lt;/script&gt;"),
            "{main}"
        );
        assert!(!main.contains("<script"), "{main}");
        assert!(!main.contains("<b>"), "{main}");
        assert!(
            main.contains(
                "<pre><code>&lt;div onclick=\"x\"&gt;\nblock\n&lt;/div&gt;\n</code></pre>"
            ),
            "{main}"
        );
        assert!(!main.contains("<div onclick"), "{main}");
    }

    #[test]
    fn math_like_text_and_entities_stay_as_written() {
        let html = render(
            "F = 3 (4 - 1) - 2 × 4, $x^2$ and a_b_c, ~5~ Hz\n\n| a |\n| --- |\n| &nbsp;&nbsp;x |\n",
            &[],
        );
        let main = body(&html);
        assert!(
            main.contains("F = 3 (4 - 1) - 2 × 4, $x^2$ and a_b_c, ~5~ Hz"),
            "{main}"
        );
        assert!(main.contains("<td>\u{a0}\u{a0}x</td>"), "{main}");
    }

    #[test]
    fn headings_get_unique_github_ids_and_a_list_of_sections() {
        let md = "# Report: `seed`\n\n## Loads and power\n\ntext\n\n## Loads and power\n\n\
                  ### Path of T (mm)\n\n## Δ-figures, über\n\n## ???\n";
        let html = render(md, &[]);
        let main = body(&html);
        for id in [
            "report-seed",
            "loads-and-power",
            "loads-and-power-1",
            "path-of-t-mm",
            "δ-figures-über",
            "section",
        ] {
            assert_eq!(
                main.matches(&format!(" id=\"{id}\"")).count(),
                1,
                "{id}: {main}"
            );
        }
        // The sections' list follows the title and links the second-level headings.
        let nav = main.find("<nav class=\"contents\"").unwrap();
        assert!(main.find("</h1>").unwrap() < nav);
        assert!(main.contains("<li><a href=\"#loads-and-power-1\">Loads and power</a></li>"));
        assert!(main.contains("<a href=\"#%CE%B4-figures-%C3%BCber\">Δ-figures, über</a>"));
        let nav_end = nav + main[nav..].find("</nav>").unwrap();
        assert!(main[nav..nav_end].contains("#loads-and-power\""));
        assert!(
            !main[nav..nav_end].contains("path-of-t-mm"),
            "third level is not listed"
        );
        // One section: no list.
        assert!(!render("# A\n\n## B\n", &[]).contains("<nav"));
    }

    #[test]
    fn a_table_renders_as_a_table_with_aligned_cells() {
        let md = "| figure | nominal |\n| --- | ---: |\n| flap range (deg) | 61.549 |\n";
        let main = body(&render(md, &[]));
        assert!(main.contains("<div class=\"table\">\n<table>"), "{main}");
        assert!(
            main.contains("<th style=\"text-align: right\">nominal</th>"),
            "{main}"
        );
        assert!(
            main.contains("<td style=\"text-align: right\">61.549</td>"),
            "{main}"
        );
        assert!(main.contains("</table>\n</div>"), "{main}");
    }

    #[test]
    fn code_emphasis_and_lists_render() {
        let main = body(&render(
            "- **bold** and *it* `a<b`\n- two\n\n1. one\n\n```text\nx < 1\n```\n",
            &[],
        ));
        for part in [
            "<ul>",
            "<strong>bold</strong>",
            "<em>it</em>",
            "<code>a&lt;b</code>",
            "<ol>",
            "<pre><code class=\"language-text\">x &lt; 1\n</code></pre>",
        ] {
            assert!(main.contains(part), "{part}: {main}");
        }
    }

    #[test]
    fn links_stay_relative_go_to_pages_and_never_leave() {
        let md = "[json](design.json) [other](../seed003_min_power/report.md#outcome) \
                  [here](#loads) [cmp](../x/comparison.md) [b](beside.md) \
                  [site](https://example.org/a?b=1) <https://example.org/> \
                  [mail](mailto:a@b.c) [s](/abs/report.md) [sp](my file.json)\n";
        let main = body(&render(md, &[]));
        for part in [
            "<a href=\"design.json\">json</a>",
            "<a href=\"../seed003_min_power/report.html#outcome\">other</a>",
            "<a href=\"#loads\">here</a>",
            "<a href=\"../x/report.html\">cmp</a>",
            "<a href=\"report.html\">b</a>",
            "site (https://example.org/a?b=1)",
            "<a href=\"/abs/report.html\">s</a>",
        ] {
            assert!(main.contains(part), "{part}: {main}");
        }
        // An autolink shows its address once.
        assert!(main.contains(" https://example.org/ "), "{main}");
        assert!(!main.contains("https://example.org/ (https"), "{main}");
        assert!(main.contains("mail (mailto:a@b.c)"), "{main}");
        assert!(!main.contains("href=\"http"), "{main}");
        assert!(!main.contains("href=\"mailto"), "{main}");
        assert_eq!(
            target("my%20file.json"),
            Target::Here("my%20file.json".into())
        );
        assert!(scheme("data:image/svg+xml,x") && !scheme("a/b:c") && !scheme("dir/x.svg"));
    }

    #[test]
    fn an_svg_in_the_list_is_inlined_and_one_not_in_it_is_a_link() {
        let svg = format!(
            "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<!DOCTYPE svg PUBLIC \
             \"-//W3C//DTD SVG 1.1//EN\" \"http://www.w3.org/Graphics/SVG/1.1/DTD/svg11.dtd\" \
             [ <!ENTITY x \"y\"> ]>\n<!-- made by hand -->\n{PLOT}"
        );
        let files = [("plot.svg", svg.as_str()), ("design.json", "{}")];
        let md = "![The plot](plot.svg)\n\n![Missing](gone.svg)\n\n![Data](design.json)\n\n\
                  ![Far](https://example.org/x.svg)\n";
        let html = render(md, &files);
        let main = body(&html);
        assert_eq!(main.matches("<svg").count(), 1, "{main}");
        assert!(
            main.contains(
                "<p><svg width=\"10\" height=\"5\" xmlns=\"http://www.w3.org/2000/svg\" \
                 class=\"plot\" role=\"img\" aria-label=\"The plot\" viewBox=\"0 0 10 5\">\
                 <rect id=\"plot-box\" width=\"10\" height=\"5\"/></svg></p>"
            ),
            "{main}"
        );
        assert!(
            !html.contains("<?xml") && !html.contains("DOCTYPE svg") && !html.contains("ENTITY")
        );
        assert!(!html.contains("made by hand"));
        assert!(main.contains("<a href=\"gone.svg\">Missing</a>"), "{main}");
        assert!(main.contains("<a href=\"design.json\">Data</a>"), "{main}");
        assert!(main.contains("Far (https://example.org/x.svg)"), "{main}");
        assert!(!html.contains("<img"), "{html}");
        // A file that is not an SVG document is a link too.
        let broken = [("bad.svg", "<svg><g></svg"), ("html.svg", "<html></html>")];
        let main = render("![b](bad.svg) ![h](html.svg)", &broken);
        assert!(body(&main).contains("<a href=\"bad.svg\">b</a> <a href=\"html.svg\">h</a>"));
    }

    #[test]
    fn svg_ids_and_their_references_are_unique_in_the_page() {
        let svg = "<svg xmlns=\"http://www.w3.org/2000/svg\" xmlns:xlink=\"http://www.w3.org/1999/xlink\" \
             viewBox=\"0 0 1 1\" aria-labelledby=\"t\" class=\"big\">\
             <title id=\"t\">T</title><style>#dot { fill: url(#grad); } .x{fill:#FFF}</style>\
             <defs><linearGradient id='grad'/><path id=\"dot\" d=\"M0 0\"/></defs>\
             <rect fill=\"url(#grad)\" style=\"stroke: url('#grad')\"/>\
             <use href=\"#dot\"/><use xlink:href=\"#dot\"/><use href=\"#elsewhere\"/>\
             <rect id=\"progress\"><animate id=\"a1\" begin=\"0s; a1.end + 1s\" end=\"dot.click\"/></rect>\
             <circle id=\"dot\"/></svg>";
        // A heading whose slug is what the first plot's ids would be.
        let md = "# plot-dot\n\n![one](plot.svg) ![two](plot.svg)\n";
        let html = render(md, &[("plot.svg", svg)]);
        let main = body(&html);
        assert_eq!(main.matches("<svg").count(), 2);
        let ids: Vec<&str> = main
            .split(" id=\"")
            .skip(1)
            .map(|s| &s[..s.find('"').unwrap()])
            .collect();
        let unique: HashSet<&&str> = ids.iter().collect();
        assert_eq!(unique.len(), ids.len(), "{ids:?}");
        assert!(
            ids.contains(&"plot-dot"),
            "the heading keeps its slug: {ids:?}"
        );
        // The first plot moves to the next free prefix; the second to the one after.
        for prefix in ["plot-2-", "plot-3-"] {
            for id in ["t", "grad", "dot", "progress", "a1", "dot-2"] {
                assert!(
                    ids.contains(&format!("{prefix}{id}").as_str()),
                    "{prefix}{id}: {ids:?}"
                );
            }
        }
        let first = &main[..main.find("</svg>").unwrap()];
        for part in [
            "aria-labelledby=\"plot-2-t\"",
            "class=\"plot big\"",
            "#plot-2-dot { fill: url(#plot-2-grad); } .x{fill:#FFF}",
            "fill=\"url(#plot-2-grad)\"",
            "style=\"stroke: url('#plot-2-grad')\"",
            "<use href=\"#plot-2-dot\"/>",
            "<use xlink:href=\"#plot-2-dot\"/>",
            "<use href=\"#elsewhere\"/>",
            "begin=\"0s; plot-2-a1.end + 1s\"",
            "end=\"plot-2-dot.click\"",
            "<linearGradient id=\"plot-2-grad\"/>",
        ] {
            assert!(first.contains(part), "{part}: {first}");
        }
        // It had a viewBox and a label of its own: neither is added.
        assert_eq!(first.matches("viewBox").count(), 1);
        assert!(!first.contains("aria-label=\"one\""));
    }

    #[test]
    fn the_page_is_self_contained() {
        let html = render("# T\n\n![p](p.svg)\n", &[("p.svg", PLOT)]);
        assert!(html.starts_with("<!DOCTYPE html>\n<html lang=\"en\">"));
        assert!(html.contains("<meta charset=\"utf-8\">"));
        assert!(html.contains("default-src 'none'"));
        assert!(html.contains("<style>\nbody {"));
        for banned in ["<img", "<link", "<script", "src=", "@import", "url("] {
            assert!(!html.contains(banned), "{banned}");
        }
        assert!(html.ends_with("</main>\n</body>\n</html>\n"));
    }

    #[test]
    fn the_file_hook_reads_the_named_markdown() {
        let files: Vec<File> = vec![
            ("plot.svg", PLOT.to_string()),
            (
                "comparison.md",
                "# Compared\n\n![x](plot.svg)\n".to_string(),
            ),
        ];
        let (name, html) = file(&files, "comparison.md");
        assert_eq!(name, PAGE);
        assert!(html.contains("<title>Compared</title>"));
        assert_eq!(html.matches("<svg").count(), 1);
        assert_eq!(
            html,
            page(
                &files[1].1,
                &[("plot.svg", PLOT), ("comparison.md", &files[1].1)]
            )
        );
        let (_, empty) = file(&files, "report.md");
        assert!(empty.contains("<title>flapsynth report</title>"));
    }
}
