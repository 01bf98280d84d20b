//! Where a field sits in a problem file: a dotted path (`constraints[2].min_deg`) resolved to
//! a 1-based line number through toml_edit's spans, and back: the field a byte range of the
//! file (a deserialisation error's span) is about.

use std::ops::Range;
use toml_edit::{ImDocument, Item, TableLike, Value};

/// 1-based line of byte `offset` in `text`.
pub fn line_of(text: &str, offset: usize) -> usize {
    text.as_bytes()[..offset.min(text.len())]
        .iter()
        .filter(|&&b| b == b'\n')
        .count()
        + 1
}

/// 1-based column (in characters) of byte `offset` in its line of `text`.
pub fn column_of(text: &str, offset: usize) -> usize {
    let mut offset = offset.min(text.len());
    while !text.is_char_boundary(offset) {
        offset -= 1;
    }
    let start = text[..offset].rfind('\n').map_or(0, |i| i + 1);
    text[start..offset].chars().count() + 1
}

/// The key a syntax error at byte `offset` is about, as well as the text shows it: the table
/// whose header is above the line (or on it), and the key the line assigns, if any
/// (`mechanism.crank_mm`).
pub fn syntax_error_key(text: &str, offset: usize) -> String {
    let line = line_of(text, offset);
    let lines: Vec<&str> = text.split('\n').take(line).collect();
    let bare = |s: &str| {
        !s.is_empty()
            && s.split('.').all(|part| {
                let part = part.trim();
                !part.is_empty()
                    && part
                        .chars()
                        .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-')
            })
    };
    let tidy = |s: &str| s.split('.').map(str::trim).collect::<Vec<_>>().join(".");
    let key_of = |raw: &str| {
        let trimmed = raw.trim();
        trimmed
            .split_once('=')
            .map(|(k, _)| k.trim())
            .filter(|k| bare(k))
            .map(tidy)
    };
    let mut table = String::new();
    let mut open_string: Option<String> = None;
    let mut key = None;
    for (i, raw) in lines.iter().enumerate() {
        let trimmed = raw.trim();
        let here = i + 1 == line;
        if let Some(holder) = &open_string {
            // Inside a multi-line string: the error belongs to its key.
            if here {
                key = Some(holder.clone());
            }
            if raw.matches("\"\"\"").count() % 2 == 1 || raw.matches("\'\'\'").count() % 2 == 1 {
                open_string = None;
            }
            continue;
        }
        let leading = |s: &str| -> Option<String> {
            let token: String = s
                .chars()
                .take_while(|c| c.is_ascii_alphanumeric() || matches!(c, '_' | '-' | '.'))
                .collect();
            let token = token.trim_matches('.');
            let word = token.starts_with(|c: char| c.is_ascii_alphabetic() || c == '_');
            word.then(|| token.to_string())
        };
        if here && trimmed.starts_with('[') && !trimmed.contains(']') {
            // A header the error cuts short: the words of it that were read.
            table = leading(trimmed.trim_start_matches('[').trim_start()).unwrap_or_default();
            continue;
        }
        if trimmed.starts_with('[') {
            let header = trimmed
                .trim_start_matches('[')
                .split(']')
                .next()
                .unwrap_or("")
                .trim();
            table = if bare(header) {
                tidy(header)
            } else {
                leading(header).unwrap_or_default()
            };
            continue;
        }
        if here {
            // A line that is not `key = value`: the first word, which the parser read as a key.
            key = key_of(raw).or_else(|| leading(trimmed));
        } else if raw.matches("\"\"\"").count() % 2 == 1 || raw.matches("\'\'\'").count() % 2 == 1 {
            open_string = key_of(raw);
        }
    }
    match (table.is_empty(), key) {
        (false, Some(key)) => format!("{table}.{key}"),
        (true, Some(key)) => key,
        (false, None) => table,
        (true, None) => String::new(),
    }
}

/// A syntax error's message in plain words where what stands at byte `offset` says more than
/// the parser's `message` (which may be empty): a control character, or a key with nothing
/// after its `=`.
pub fn syntax_error_message(text: &str, offset: usize, message: &str) -> String {
    let rest = text.get(offset..).unwrap_or("");
    if let Some(c) = rest
        .chars()
        .next()
        .filter(|c| c.is_control() && !matches!(c, '\n' | '\t' | '\r'))
    {
        return format!(
            "the control character U+{:04X} is not allowed in a TOML file, not even in a comment",
            c as u32
        );
    }
    let offset = offset.min(text.len());
    let line_start = text[..offset].rfind('\n').map_or(0, |i| i + 1);
    let line_end = text[offset..].find('\n').map_or(text.len(), |i| offset + i);
    let line = &text[line_start..line_end];
    let after_equals = line
        .split_once('=')
        .map(|(key, value)| (key.trim(), value.trim()));
    if let Some((key, "")) = after_equals {
        if !key.is_empty() && !key.starts_with(['#', '[']) {
            return "a value is missing after '='".to_string();
        }
    }
    if message.is_empty() {
        "this is not valid TOML".to_string()
    } else {
        message.to_string()
    }
}

/// The first number or list of `text` that a check refuses: its dotted path, its 1-based line
/// and the complaint. `number` judges every number (integers as well as floats), `list` every
/// array and array of tables by its length.
pub fn first_refused(
    text: &str,
    number: impl Fn(&str, f64) -> Option<String>,
    list: impl Fn(usize) -> Option<String>,
) -> Option<(String, usize, String)> {
    let doc = ImDocument::parse(text).ok()?;
    let mut all = Vec::new();
    entries(doc.as_table(), "", &mut all);
    let refused_number = all.iter().find_map(|e| {
        let complaint = match e.value {
            Some(Value::Float(f)) => number(&e.path, f.value().to_owned()),
            Some(Value::Integer(i)) => number(&e.path, i.value().to_owned() as f64),
            _ => None,
        }?;
        let start = e
            .key_span
            .as_ref()
            .or(e.span.as_ref())
            .map_or(0, |s| s.start);
        Some((e.path.clone(), line_of(text, start), complaint))
    });
    refused_number.or_else(|| {
        lengths(doc.as_table(), "")
            .into_iter()
            .find_map(|(path, n)| {
                let complaint = list(n)?;
                let line = line_of_path(text, &path).unwrap_or(1);
                Some((path, line, complaint))
            })
    })
}

/// The length of every array and array of tables under `table`, by dotted path.
fn lengths(table: &dyn TableLike, prefix: &str) -> Vec<(String, usize)> {
    let mut out = Vec::new();
    for (name, item) in table.iter() {
        let path = if prefix.is_empty() {
            name.to_string()
        } else {
            format!("{prefix}.{name}")
        };
        match item {
            Item::Table(t) => out.extend(lengths(t, &path)),
            Item::ArrayOfTables(tables) => {
                out.push((path.clone(), tables.len()));
                for (i, t) in tables.iter().enumerate() {
                    out.extend(lengths(t, &format!("{path}[{i}]")));
                }
            }
            Item::Value(v) => value_lengths(v, &path, &mut out),
            Item::None => {}
        }
    }
    out
}

fn value_lengths(value: &Value, path: &str, out: &mut Vec<(String, usize)>) {
    match value {
        Value::Array(a) => {
            out.push((path.to_string(), a.len()));
            for (i, v) in a.iter().enumerate() {
                value_lengths(v, &format!("{path}[{i}]"), out);
            }
        }
        Value::InlineTable(t) => out.extend(lengths(t, path)),
        _ => {}
    }
}

/// One step of a field path.
#[derive(Debug, Clone, PartialEq)]
pub enum Step {
    /// A table key (`constraints`, `min_deg`).
    Key(String),
    /// A 0-based array index (`[2]`).
    Index(usize),
}

/// Parse `a.b[3].c` into steps.
pub fn parse_path(path: &str) -> Vec<Step> {
    let mut steps = Vec::new();
    for part in path.split('.') {
        let (key, rest) = part.split_once('[').unwrap_or((part, ""));
        if !key.is_empty() {
            steps.push(Step::Key(key.to_string()));
        }
        for index in rest.split('[') {
            if let Ok(i) = index.trim_end_matches(']').parse() {
                steps.push(Step::Index(i));
            }
        }
    }
    steps
}

/// The line of the deepest part of `path` that exists in the document.
pub fn line_of_path(text: &str, path: &str) -> Option<usize> {
    let doc = ImDocument::parse(text).ok()?;
    let mut item: &Item = doc.as_item();
    let mut best: Option<usize> = None;
    for step in parse_path(path) {
        match step {
            Step::Key(k) => {
                // A key the file lacks is reported on the table that lacks it.
                let Some((key, next)) = item.as_table_like().and_then(|t| t.get_key_value(&k))
                else {
                    break;
                };
                let span = key
                    .span()
                    .or_else(|| next.span())
                    .or_else(|| next.as_table().and_then(|t| t.span()));
                if let Some(s) = span {
                    best = Some(s.start);
                }
                item = next;
            }
            Step::Index(i) => {
                if let Some(tables) = item.as_array_of_tables() {
                    let t = tables.get(i)?;
                    if let Some(s) = t.span() {
                        best = Some(s.start);
                    }
                    // Descend through the table as an item.
                    return descend_table(text, t, &parse_path(path), i, best);
                }
                let array = item.as_array()?;
                let value = array.get(i)?;
                if let Some(s) = value.span() {
                    best = Some(s.start);
                }
                return best.map(|o| line_of(text, o));
            }
        }
    }
    best.map(|o| line_of(text, o))
}

/// Continue a path inside one table of an array of tables.
fn descend_table(
    text: &str,
    table: &toml_edit::Table,
    path: &[Step],
    index: usize,
    mut best: Option<usize>,
) -> Option<usize> {
    // Skip the steps up to and including this index.
    let after = path
        .iter()
        .position(|s| *s == Step::Index(index))
        .map(|p| p + 1)
        .unwrap_or(path.len());
    let mut current = table as &dyn toml_edit::TableLike;
    for step in &path[after..] {
        let Step::Key(k) = step else { break };
        let Some((key, next)) = current.get_key_value(k) else {
            break;
        };
        if let Some(s) = key.span() {
            best = Some(s.start);
        }
        match next.as_table_like() {
            Some(t) => current = t,
            None => break,
        }
    }
    best.map(|o| line_of(text, o))
}

/// One key or array element of a document, found by [`entries`].
struct Entry<'a> {
    /// Dotted path, `constraints[1].kind`.
    path: String,
    /// The last key of the path (empty for an array element).
    key: String,
    key_span: Option<Range<usize>>,
    /// The span of the value or table (a table's covers its header and its own keys).
    span: Option<Range<usize>>,
    value: Option<&'a Value>,
    /// A table, an array of tables or an array.
    is_container: bool,
}

/// Every key and array element of `table`, depth first.
fn entries<'a>(table: &'a dyn TableLike, prefix: &str, out: &mut Vec<Entry<'a>>) {
    for (name, _) in table.iter() {
        let Some((key, item)) = table.get_key_value(name) else {
            continue;
        };
        let path = if prefix.is_empty() {
            name.to_string()
        } else {
            format!("{prefix}.{name}")
        };
        match item {
            Item::Table(t) => {
                out.push(Entry {
                    path: path.clone(),
                    key: name.to_string(),
                    key_span: key.span(),
                    span: t.span(),
                    value: None,
                    is_container: true,
                });
                entries(t, &path, out);
            }
            Item::ArrayOfTables(tables) => {
                out.push(Entry {
                    path: path.clone(),
                    key: name.to_string(),
                    key_span: key.span(),
                    span: tables.span(),
                    value: None,
                    is_container: true,
                });
                for (i, t) in tables.iter().enumerate() {
                    let path = format!("{path}[{i}]");
                    out.push(Entry {
                        path: path.clone(),
                        key: String::new(),
                        key_span: None,
                        span: t.span(),
                        value: None,
                        is_container: true,
                    });
                    entries(t, &path, out);
                }
            }
            Item::Value(v) => {
                out.push(Entry {
                    path: path.clone(),
                    key: name.to_string(),
                    key_span: key.span(),
                    span: v.span(),
                    value: Some(v),
                    is_container: v.is_inline_table() || v.is_array(),
                });
                value_entries(v, &path, out);
            }
            Item::None => {}
        }
    }
}

fn value_entries<'a>(value: &'a Value, path: &str, out: &mut Vec<Entry<'a>>) {
    match value {
        Value::InlineTable(t) => entries(t, path, out),
        Value::Array(a) => {
            for (i, v) in a.iter().enumerate() {
                let path = format!("{path}[{i}]");
                out.push(Entry {
                    path: path.clone(),
                    key: String::new(),
                    key_span: None,
                    span: v.span(),
                    value: Some(v),
                    is_container: v.is_inline_table() || v.is_array(),
                });
                value_entries(v, &path, out);
            }
        }
        _ => {}
    }
}

fn contains(outer: &Option<Range<usize>>, inner: &Range<usize>) -> bool {
    outer
        .as_ref()
        .is_some_and(|o| o.start <= inner.start && inner.end <= o.end)
}

/// The dotted path (`constraints[1].kind`) of the deepest key, value or table that holds the
/// byte range `span` whole; none for the document root (or an empty range, which is how the
/// root is reported).
pub fn path_at(text: &str, span: Range<usize>) -> Option<String> {
    if span.is_empty() {
        return None;
    }
    let doc = ImDocument::parse(text).ok()?;
    let mut all = Vec::new();
    entries(doc.as_table(), "", &mut all);
    deepest(&all, &span).map(|e| e.path.clone())
}

fn deepest<'e, 'a>(all: &'e [Entry<'a>], span: &Range<usize>) -> Option<&'e Entry<'a>> {
    // Entries come parents first, so the last one that holds the range is the deepest.
    all.iter()
        .rev()
        .find(|e| contains(&e.key_span, span) || contains(&e.span, span))
}

/// What a deserialisation message complains about, to look for inside the table it was
/// reported on (tagged tables are read as a whole, so their errors carry the table's span).
#[derive(Debug, PartialEq)]
enum Culprit {
    /// `unknown field `x``: a key.
    Key(String),
    /// `unknown variant `x``: a string value.
    Variant(String),
    /// `invalid type: string "x", ...` / `invalid value: integer `3`, ...`: a value.
    Value(String),
}

fn culprit(message: &str) -> Option<Culprit> {
    let quoted = |rest: &str| rest.split_once('`').map(|(x, _)| x.to_string());
    if let Some(rest) = message.strip_prefix("unknown field `") {
        return quoted(rest).map(Culprit::Key);
    }
    if let Some(rest) = message.strip_prefix("unknown variant `") {
        return quoted(rest).map(Culprit::Variant);
    }
    let rest = message
        .strip_prefix("invalid type: ")
        .or_else(|| message.strip_prefix("invalid value: "))?;
    let (unexpected, _) = rest.rsplit_once(", expected")?;
    Some(Culprit::Value(unexpected.to_string()))
}

/// `value` as serde names an unexpected value in its messages.
fn unexpected(value: &Value) -> Option<String> {
    Some(match value {
        Value::String(s) => format!("string {:?}", s.value()),
        Value::Integer(i) => format!("integer `{}`", i.value()),
        Value::Float(f) => {
            // As serde writes it: with a decimal point when the number has none.
            let shown = f.value().to_string();
            let plain = shown.chars().all(|c| c.is_ascii_digit() || c == '-');
            format!("floating point `{shown}{}`", if plain { ".0" } else { "" })
        }
        Value::Boolean(b) => format!("boolean `{}`", b.value()),
        Value::Array(_) => "sequence".to_string(),
        Value::InlineTable(_) => "map".to_string(),
        Value::Datetime(_) => return None,
    })
}

fn matches(entry: &Entry, culprit: &Culprit) -> bool {
    match culprit {
        Culprit::Key(k) => !entry.key.is_empty() && entry.key == *k,
        Culprit::Variant(v) => entry.value.and_then(Value::as_str).is_some_and(|s| s == v),
        Culprit::Value(u) => entry.value.and_then(unexpected).is_some_and(|s| s == *u),
    }
}

/// The field a deserialisation error with byte range `span` is about, and its line. An error
/// reported on a whole table or array of tables ("unknown field `x`", "unknown variant `x`",
/// "invalid type: string "x"") is moved onto the one key or value inside it that the
/// message names, when there is exactly one.
pub fn error_field(text: &str, span: Range<usize>, message: &str) -> (String, usize) {
    error_field_within(text, span, message, "")
}

/// A deserialiser's path (`constraints[1].target_deg`, `.` for the root, `?` for a step it
/// could not name) cut at its first unnamed step.
pub fn known_path(path: &str) -> String {
    if path == "." {
        return String::new();
    }
    let cut = path.find('?').map_or(path, |i| &path[..i]);
    cut.trim_end_matches(['.', '[']).to_string()
}

/// [`error_field`], given also the path the deserialiser was at (`known`, possibly empty):
/// when it lies inside the entry the span points to (an array of tables is reported with the
/// whole array's span, the path names the entry), the field is looked for inside it.
pub fn error_field_within(
    text: &str,
    span: Range<usize>,
    message: &str,
    known: &str,
) -> (String, usize) {
    let line = line_of(text, span.start);
    let Ok(doc) = ImDocument::parse(text) else {
        return (String::new(), line);
    };
    let mut all = Vec::new();
    entries(doc.as_table(), "", &mut all);
    let from_span = if span.is_empty() {
        None
    } else {
        deepest(&all, &span)
    };
    let inside = |e: &&Entry| {
        from_span.is_none_or(|s| {
            e.path
                .strip_prefix(s.path.as_str())
                .is_some_and(|rest| rest.starts_with(['.', '[']))
        })
    };
    let deeper = (!known.is_empty())
        .then(|| all.iter().filter(inside).find(|e| e.path == known))
        .flatten();
    let at = deeper.or(from_span);
    let line = match (
        deeper,
        at.and_then(|e| e.key_span.as_ref().or(e.span.as_ref())),
    ) {
        (Some(_), Some(s)) => line_of(text, s.start),
        (Some(e), None) => line_of_path(text, &e.path).unwrap_or(line),
        _ => line,
    };
    let on_table = at.is_none_or(|e| e.is_container && !contains(&e.key_span, &span));
    if on_table {
        if let Some(c) = culprit(message) {
            let prefix = at.map(|e| e.path.as_str()).unwrap_or("");
            let inside = |e: &&Entry| {
                prefix.is_empty()
                    || e.path
                        .strip_prefix(prefix)
                        .is_some_and(|rest| rest.starts_with(['.', '[']))
            };
            let mut found = all.iter().filter(inside).filter(|e| matches(e, &c));
            if let (Some(e), None) = (found.next(), found.next()) {
                let start = e.key_span.as_ref().or(e.span.as_ref()).map(|s| s.start);
                return (e.path.clone(), start.map_or(line, |s| line_of(text, s)));
            }
        }
    }
    (at.map(|e| e.path.clone()).unwrap_or_default(), line)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_keys_tables_and_array_entries() {
        let text = "name = \"x\"\n\n[mechanism]\nkind = \"four_bar\"\ncrank_mm = -1\n\n[[constraints]]\nkind = \"a\"\n\n[[constraints]]\nkind = \"b\"\nmin_deg = 3\n";
        assert_eq!(line_of_path(text, "mechanism.crank_mm"), Some(5));
        assert_eq!(line_of_path(text, "mechanism"), Some(3));
        assert_eq!(line_of_path(text, "constraints[1].min_deg"), Some(12));
        assert_eq!(line_of_path(text, "constraints[1]"), Some(10));
        assert_eq!(line_of_path(text, "nothing.here"), None);
    }

    #[test]
    fn finds_the_field_at_an_offset() {
        let text = "name = \"x\"\n\n[mechanism]\nkind = \"four_bar\"\ncrank_mm = -1\n\n[[constraints]]\nkind = \"a\"\n\n[[constraints]]\nkind = \"b\"\nlimits = { min_deg = 3 }\n";
        let at = |needle: &str| {
            let start = text.find(needle).unwrap();
            path_at(text, start..start + needle.len())
        };
        assert_eq!(at("name").as_deref(), Some("name"));
        assert_eq!(at("[mechanism]").as_deref(), Some("mechanism"));
        assert_eq!(at("-1").as_deref(), Some("mechanism.crank_mm"));
        assert_eq!(at("\"b\"").as_deref(), Some("constraints[1].kind"));
        assert_eq!(at("3").as_deref(), Some("constraints[1].limits.min_deg"));
        assert_eq!(path_at(text, 0..0), None);
    }

    #[test]
    fn moves_unknown_fields_onto_their_key() {
        let text = "name = \"x\"\n\n[mechanism]\nkind = \"four_bar\"\ncolour = 3\ncircuit = \"wide\"\npoints = [{ along_mm = true }]\n";
        let table = text.find("[mechanism]").unwrap()..text.len() - 1;
        let field = |message: &str| error_field(text, table.clone(), message);
        assert_eq!(
            field("unknown field `colour`, expected one of `a`"),
            ("mechanism.colour".to_string(), 5)
        );
        assert_eq!(
            field("unknown variant `wide`, expected `open`"),
            ("mechanism.circuit".to_string(), 6)
        );
        assert_eq!(
            field("invalid type: boolean `true`, expected f64"),
            ("mechanism.points[0].along_mm".to_string(), 7)
        );
        assert_eq!(
            field("invalid type: integer `3`, expected a string"),
            ("mechanism.colour".to_string(), 5)
        );
        // Nothing inside names it: the table.
        assert_eq!(
            field("missing field `crank_mm`"),
            ("mechanism".to_string(), 3)
        );
        assert_eq!(
            field("invalid type: string \"abc\", expected f64"),
            ("mechanism".to_string(), 3)
        );
        // The root.
        assert_eq!(
            error_field(text, 0..0, "missing field `name`"),
            (String::new(), 1)
        );
    }

    #[test]
    fn finds_unknown_fields_in_an_array_of_tables() {
        // Tagged tables in an array are reported with the span of the whole array.
        let text = "[[constraints]]\nkind = \"a\"\n\n[[constraints]]\nkind = \"b\"\nmean_deg = 3\n";
        let span = 0..text.len() - 1;
        assert_eq!(
            error_field(
                text,
                span.clone(),
                "unknown field `mean_deg`, expected `min_deg`"
            ),
            ("constraints[1].mean_deg".to_string(), 6)
        );
        assert_eq!(
            error_field(text, span, "missing field `class`"),
            ("constraints".to_string(), 1)
        );
    }
}
