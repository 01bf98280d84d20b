//! The fuzz harness's mutator: seeded, hand-rolled edits of a problem file's text, each
//! described in words so that a failing case can be read and reproduced.
//!
//! The text is handled as bytes split into lines (an inserted byte may make it invalid UTF-8);
//! the line-level operators read a line through a lossy conversion only to find its key, and
//! write back the original bytes of every line they do not change.

use rand::rngs::StdRng;
use rand::seq::IndexedRandom;
use rand::Rng;

/// Values that break a number's assumptions: zero and signed zero, negatives, the extremes of
/// `f64`, non-finite values, an integer-looking float, and values of the wrong type.
pub const HOSTILE_VALUES: &[&str] = &[
    "0",
    "-0.0",
    "-1",
    "1e-300",
    "1e300",
    "-1e300",
    "nan",
    "-nan",
    "inf",
    "-inf",
    "1e9",
    "1000000000",
    "40.0",
    "\"x\"",
    "\"\"",
    "true",
    "[]",
    "{}",
    "[1, 2]",
    "{ a = 1 }",
    "1e-9",
    "-1e-9",
    "0.5",
    "360",
    "-360",
    "720",
    "1e15",
];

/// Values for keys that count something (samples, starts, particles, strips, a seed, ...):
/// zero, one, huge, past the integer types' ranges, and a float where an integer is expected.
pub const HOSTILE_COUNTS: &[&str] = &[
    "0",
    "1",
    "2",
    "-1",
    "1e9",
    "1000000000",
    "40.0",
    "2.5",
    "100001",
    "4294967296",
    "9223372036854775807",
    "18446744073709551615",
    "-9223372036854775808",
    "\"x\"",
    "true",
    "[]",
    "{}",
    "nan",
    "inf",
];

/// Keys whose value is a count.
pub const COUNT_KEYS: &[&str] = &[
    "steps",
    "starts",
    "max_iterations",
    "particles",
    "iterations",
    "points_per_variable",
    "strips",
    "wings",
    "points",
    "seed",
];

/// The search-budget keys of `[optimize.optimizer]` and the small values a run case gives
/// them ([`shrink_budget`]).
pub const BUDGET: &[(&str, u64)] = &[
    ("starts", 1),
    ("max_iterations", 20),
    ("particles", 4),
    ("iterations", 3),
    ("points_per_variable", 3),
    ("population", 4),
    ("generations", 2),
    ("front_points", 2),
];

/// Names (as TOML values) that a report folder cannot or should not take.
pub fn hostile_names() -> Vec<String> {
    let mut names: Vec<String> = [
        "\"\"",
        "\" \"",
        "\"a/b\"",
        "\"../escape\"",
        "\"..\"",
        "\".\"",
        "\"a\\nb\"",
        "\"a\\tb\"",
        "\"\\u0000\"",
        "\"a\\u0000b\"",
        "\".hidden\"",
        "\"problems\"",
        "\"reports\"",
        "\"a\\\\b\"",
        "\"\\r\"",
        "\"\\u007f\"",
        "\"\\u202e\"",
        "\" lead\"",
        "\"trail \"",
        "\"*\"",
        "\"-rf\"",
        "\"out\"",
        "''",
        "3",
        "[]",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    names.push(format!("\"{}\"", "a".repeat(300)));
    names.push(format!("\"{}\"", "a".repeat(250)));
    names.push(format!("\"{}\"", "\u{e9}".repeat(150)));
    names
}

/// Strings a `kind = "..."` may be changed to besides the kinds the files use.
pub const HOSTILE_KINDS: &[&str] = &[
    "",
    "x",
    "FOUR_BAR",
    "four-bar",
    " four_bar",
    "four_bar ",
    "Grid",
    "\\u0000",
];

/// Bytes inserted at a random place: NUL, control characters, bytes that are never valid
/// UTF-8 or start a sequence that is not finished, and TOML's structural characters.
pub const BYTES: &[u8] = &[
    0x00, 0x01, 0x07, 0x08, 0x0b, 0x0c, 0x1b, 0x7f, 0x80, 0xbf, 0xc0, 0xc3, 0xe2, 0xf0, 0xfe, 0xff,
    b'"', b'\'', b'[', b']', b'{', b'}', b'=', b'.', b',', b'\n', b'\r', b'\t', b'#', b'\\', b' ',
    b'-', b'0', b'e',
];

/// Strings seen in the committed files, which a mutation may put where they do not belong.
#[derive(Debug, Clone, Default)]
pub struct Pool {
    /// Every `kind = "..."` value.
    pub kinds: Vec<String>,
    /// Every other short one-line string value.
    pub strings: Vec<String>,
}

impl Pool {
    /// The pool of the files' texts.
    pub fn of(texts: &[String]) -> Pool {
        let mut pool = Pool::default();
        for text in texts {
            let lines: Vec<Vec<u8>> = split_lines(text.as_bytes());
            let inside = multiline_mask(&lines);
            for (i, line) in lines.iter().enumerate() {
                if inside[i] {
                    continue;
                }
                let Some(a) = assignment(line) else { continue };
                let value = String::from_utf8_lossy(&line[a.value..]).trim().to_string();
                let Some(s) = simple_string(&value) else {
                    continue;
                };
                let list = if a.key == "kind" {
                    &mut pool.kinds
                } else {
                    &mut pool.strings
                };
                if s.len() <= 40 && !list.contains(&s) {
                    list.push(s);
                }
            }
        }
        pool.kinds.sort();
        pool.strings.sort();
        pool
    }
}

/// `"abc"` (a basic string with no escapes and nothing after it) as `abc`.
fn simple_string(value: &str) -> Option<String> {
    let v = value.strip_prefix('"')?;
    if v.starts_with('"') {
        return None;
    }
    let end = v.find('"')?;
    let inner = &v[..end];
    if inner.contains('\\') {
        return None;
    }
    Some(inner.to_string())
}

/// A mutated file and what was done to it.
#[derive(Debug, Clone)]
pub struct Mutated {
    /// The mutated text (possibly invalid UTF-8).
    pub text: Vec<u8>,
    /// Each edit, in words, in the order applied.
    pub edits: Vec<String>,
    /// Each edit's operator ([`OPERATORS`]).
    pub operators: Vec<&'static str>,
}

/// The text split at `\n` (joining with `\n` gives it back byte for byte).
pub fn split_lines(text: &[u8]) -> Vec<Vec<u8>> {
    text.split(|&b| b == b'\n').map(<[u8]>::to_vec).collect()
}

fn join_lines(lines: &[Vec<u8>]) -> Vec<u8> {
    lines.join(&b'\n')
}

/// For each line, whether it starts inside a multi-line string (`"""` or `'''`).
fn multiline_mask(lines: &[Vec<u8>]) -> Vec<bool> {
    let mut inside = false;
    let mut mask = Vec::with_capacity(lines.len());
    for line in lines {
        mask.push(inside);
        let s = String::from_utf8_lossy(line);
        let n = s.matches("\"\"\"").count() + s.matches("'''").count();
        if n % 2 == 1 {
            inside = !inside;
        }
    }
    mask
}

/// A `key = value` line: its key and where its value starts.
#[derive(Debug, Clone)]
struct Assignment {
    key: String,
    key_start: usize,
    key_end: usize,
    value: usize,
}

fn assignment(line: &[u8]) -> Option<Assignment> {
    let eq = line.iter().position(|&b| b == b'=')?;
    let key_part = &line[..eq];
    let key_start = key_part.iter().position(|b| !b.is_ascii_whitespace())?;
    let key_end = key_part.iter().rposition(|b| !b.is_ascii_whitespace())? + 1;
    let key = std::str::from_utf8(&key_part[key_start..key_end]).ok()?;
    if key.is_empty()
        || key.starts_with('#')
        || key.starts_with('[')
        || !key
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || "_-.\"".contains(c))
    {
        return None;
    }
    let mut value = eq + 1;
    while value < line.len() && line[value].is_ascii_whitespace() {
        value += 1;
    }
    Some(Assignment {
        key: key.to_string(),
        key_start,
        key_end,
        value,
    })
}

fn is_header(line: &[u8]) -> bool {
    String::from_utf8_lossy(line).trim_start().starts_with('[')
}

fn is_blank_or_comment(line: &[u8]) -> bool {
    let s = String::from_utf8_lossy(line);
    let t = s.trim();
    t.is_empty() || t.starts_with('#')
}

/// The table header in force at each line (`""` before the first header).
fn tables(lines: &[Vec<u8>], inside: &[bool]) -> Vec<String> {
    let mut current = String::new();
    lines
        .iter()
        .zip(inside)
        .map(|(line, &inside)| {
            if !inside && is_header(line) {
                current = String::from_utf8_lossy(line)
                    .trim()
                    .trim_matches(|c| c == '[' || c == ']')
                    .to_string();
            }
            current.clone()
        })
        .collect()
}

/// A view of the text's lines for the operators.
struct Lines {
    lines: Vec<Vec<u8>>,
    inside: Vec<bool>,
    tables: Vec<String>,
}

impl Lines {
    fn new(text: &[u8]) -> Lines {
        let lines = split_lines(text);
        let inside = multiline_mask(&lines);
        let tables = tables(&lines, &inside);
        Lines {
            lines,
            inside,
            tables,
        }
    }

    /// Lines `key = value` outside multi-line strings, with their assignment.
    fn assignments(&self) -> Vec<(usize, Assignment)> {
        self.lines
            .iter()
            .enumerate()
            .filter(|(i, _)| !self.inside[*i])
            .filter_map(|(i, l)| assignment(l).map(|a| (i, a)))
            .collect()
    }

    fn headers(&self) -> Vec<usize> {
        (0..self.lines.len())
            .filter(|&i| !self.inside[i] && is_header(&self.lines[i]))
            .collect()
    }

    /// Where `key` of line `i` sits: `table.key (line n)`.
    fn place(&self, i: usize, key: &str) -> String {
        let t = &self.tables[i];
        if t.is_empty() {
            format!("{key} (line {})", i + 1)
        } else {
            format!("[{t}] {key} (line {})", i + 1)
        }
    }

    /// The end (exclusive) of the table whose header is line `h`: the next header.
    fn block_end(&self, h: usize) -> usize {
        (h + 1..self.lines.len())
            .find(|&i| !self.inside[i] && is_header(&self.lines[i]))
            .unwrap_or(self.lines.len())
    }

    fn text(&self) -> Vec<u8> {
        join_lines(&self.lines)
    }
}

fn lossy(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

/// Apply one to three seeded edits to `text`; `pool` holds the strings a string or kind may
/// become. The same `rng` state gives the same edits.
pub fn mutate(text: &[u8], rng: &mut StdRng, pool: &Pool) -> Mutated {
    let n = match rng.random_range(0..10) {
        0..=6 => 1,
        7 | 8 => 2,
        _ => 3,
    };
    let mut text = text.to_vec();
    let mut edits = Vec::new();
    let mut operators = Vec::new();
    for _ in 0..n {
        // Try a few operators until one applies (a file may lack what one needs).
        for _ in 0..8 {
            if let Some((next, what, operator)) = one_edit(&text, rng, pool) {
                text = next;
                edits.push(what);
                operators.push(operator);
                break;
            }
        }
    }
    Mutated {
        text,
        edits,
        operators,
    }
}

/// The mutation operators, by the name the summary counts them under.
pub const OPERATORS: &[&str] = &[
    "replace value",
    "delete line",
    "duplicate line",
    "rename key",
    "delete header",
    "truncate",
    "insert byte",
    "change kind",
    "change string",
    "set name",
    "duplicate constraint without target",
    "duplicate table",
    "move line",
];

fn one_edit(text: &[u8], rng: &mut StdRng, pool: &Pool) -> Option<(Vec<u8>, String, &'static str)> {
    // Weights: values are replaced most often; the byte-level operators less, as almost
    // anything they do is a syntax error.
    let op = rng.random_range(0..100);
    let (k, edit) = match op {
        0..=29 => (0, replace_value(text, rng)),
        30..=36 => (1, delete_line(text, rng)),
        37..=43 => (2, duplicate_line(text, rng)),
        44..=50 => (3, rename_key(text, rng)),
        51..=54 => (4, delete_header(text, rng)),
        55..=58 => (5, truncate(text, rng)),
        59..=64 => (6, insert_byte(text, rng)),
        65..=72 => (7, change_kind(text, rng, pool)),
        73..=77 => (8, change_string(text, rng, pool)),
        78..=85 => (9, set_name(text, rng)),
        86..=91 => (10, duplicate_constraint_without_target(text, rng)),
        92..=95 => (11, duplicate_table(text, rng)),
        _ => (12, move_line(text, rng)),
    };
    edit.map(|(text, what)| (text, what, OPERATORS[k]))
}

/// Replace a value (the whole value, or one number inside an inline table or array) with a
/// hostile one; counts get the count list.
fn replace_value(text: &[u8], rng: &mut StdRng) -> Option<(Vec<u8>, String)> {
    let mut l = Lines::new(text);
    let candidates = l.assignments();
    let (i, a) = candidates.choose(rng)?.clone();
    let line = l.lines[i].clone();
    let old = lossy(&line[a.value..]);
    let base_key = a.key.rsplit('.').next().unwrap_or(&a.key);
    let list = if COUNT_KEYS.contains(&base_key) || rng.random_bool(0.1) {
        HOSTILE_COUNTS
    } else {
        HOSTILE_VALUES
    };
    let new_value = *list.choose(rng)?;
    let numbers = number_tokens(&line[a.value..]);
    if (old.trim_start().starts_with('{') || old.trim_start().starts_with('['))
        && !numbers.is_empty()
        && rng.random_bool(0.7)
    {
        let (s, e) = *numbers.choose(rng)?;
        let (s, e) = (a.value + s, a.value + e);
        let mut next = line[..s].to_vec();
        next.extend_from_slice(new_value.as_bytes());
        next.extend_from_slice(&line[e..]);
        let what = format!(
            "replace the number {:?} inside the value of {} with {new_value}",
            lossy(&line[s..e]),
            l.place(i, &a.key)
        );
        l.lines[i] = next;
        return Some((l.text(), what));
    }
    let mut next = line[..a.value].to_vec();
    next.extend_from_slice(new_value.as_bytes());
    let what = format!(
        "replace the value of {} ({}) with {new_value}",
        l.place(i, &a.key),
        old.trim()
    );
    l.lines[i] = next;
    Some((l.text(), what))
}

/// Byte ranges of the numbers in `value` (outside strings).
fn number_tokens(value: &[u8]) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    let mut i = 0;
    let mut in_string = false;
    while i < value.len() {
        let b = value[i];
        if b == b'"' {
            in_string = !in_string;
            i += 1;
            continue;
        }
        let starts = !in_string
            && (b.is_ascii_digit()
                || (b == b'-' && value.get(i + 1).is_some_and(u8::is_ascii_digit)))
            && (i == 0 || !(value[i - 1].is_ascii_alphanumeric() || value[i - 1] == b'_'));
        if starts {
            let s = i;
            i += 1;
            while i < value.len() && (value[i].is_ascii_digit() || b".eE+-_".contains(&value[i])) {
                i += 1;
            }
            out.push((s, i));
        } else {
            i += 1;
        }
    }
    out
}

fn delete_line(text: &[u8], rng: &mut StdRng) -> Option<(Vec<u8>, String)> {
    let mut l = Lines::new(text);
    let candidates: Vec<usize> = (0..l.lines.len())
        .filter(|&i| !is_blank_or_comment(&l.lines[i]))
        .collect();
    let &i = candidates.choose(rng)?;
    let what = format!("delete line {} ({})", i + 1, lossy(&l.lines[i]).trim());
    l.lines.remove(i);
    Some((l.text(), what))
}

fn duplicate_line(text: &[u8], rng: &mut StdRng) -> Option<(Vec<u8>, String)> {
    let mut l = Lines::new(text);
    let mut candidates: Vec<usize> = l.assignments().into_iter().map(|(i, _)| i).collect();
    candidates.extend(l.headers());
    let &i = candidates.choose(rng)?;
    let what = format!(
        "duplicate line {} ({}), a duplicate key or table",
        i + 1,
        lossy(&l.lines[i]).trim()
    );
    let copy = l.lines[i].clone();
    l.lines.insert(i + 1, copy);
    Some((l.text(), what))
}

/// A typo in a key: a letter dropped, doubled, swapped or changed in case, a suffix, `-` for
/// `_`.
fn rename_key(text: &[u8], rng: &mut StdRng) -> Option<(Vec<u8>, String)> {
    let mut l = Lines::new(text);
    let candidates = l.assignments();
    let (i, a) = candidates.choose(rng)?.clone();
    let key: Vec<char> = a.key.chars().collect();
    let mut new: Vec<char> = key.clone();
    match rng.random_range(0..6) {
        0 if key.len() > 1 => {
            new.remove(rng.random_range(0..key.len()));
        }
        1 => {
            let k = rng.random_range(0..key.len());
            new.insert(k, key[k]);
        }
        2 if key.len() > 1 => {
            let k = rng.random_range(0..key.len() - 1);
            new.swap(k, k + 1);
        }
        3 => new = a.key.to_uppercase().chars().collect(),
        4 if a.key.contains('_') => new = a.key.replace('_', "-").chars().collect(),
        _ => new.extend("_x".chars()),
    }
    let new: String = new.into_iter().collect();
    if new == a.key {
        return None;
    }
    let line = &l.lines[i];
    let mut next = line[..a.key_start].to_vec();
    next.extend_from_slice(new.as_bytes());
    next.extend_from_slice(&line[a.key_end..]);
    let what = format!("rename {} to {new:?}", l.place(i, &a.key));
    l.lines[i] = next;
    Some((l.text(), what))
}

fn delete_header(text: &[u8], rng: &mut StdRng) -> Option<(Vec<u8>, String)> {
    let mut l = Lines::new(text);
    let &i = l.headers().choose(rng)?;
    let what = format!(
        "delete the section header {} (line {})",
        lossy(&l.lines[i]).trim(),
        i + 1
    );
    l.lines.remove(i);
    Some((l.text(), what))
}

fn truncate(text: &[u8], rng: &mut StdRng) -> Option<(Vec<u8>, String)> {
    if text.is_empty() {
        return None;
    }
    let at = rng.random_range(0..text.len());
    let line = text[..at].iter().filter(|&&b| b == b'\n').count() + 1;
    Some((
        text[..at].to_vec(),
        format!("truncate at byte {at} of {} (line {line})", text.len()),
    ))
}

fn insert_byte(text: &[u8], rng: &mut StdRng) -> Option<(Vec<u8>, String)> {
    let at = rng.random_range(0..=text.len());
    let byte = if rng.random_bool(0.15) {
        rng.random::<u8>()
    } else {
        *BYTES.choose(rng)?
    };
    let line = text[..at].iter().filter(|&&b| b == b'\n').count() + 1;
    let mut next = text[..at].to_vec();
    next.push(byte);
    next.extend_from_slice(&text[at..]);
    Some((
        next,
        format!("insert byte 0x{byte:02x} at byte {at} (line {line})"),
    ))
}

fn replace_string_value(
    text: &[u8],
    rng: &mut StdRng,
    want: impl Fn(&str) -> bool,
    choices: &[String],
    label: &str,
) -> Option<(Vec<u8>, String)> {
    let mut l = Lines::new(text);
    let candidates: Vec<(usize, Assignment)> = l
        .assignments()
        .into_iter()
        .filter(|(i, a)| {
            want(&a.key) && {
                let v = lossy(&l.lines[*i][a.value..]);
                v.starts_with('"') && !v.starts_with("\"\"\"")
            }
        })
        .collect();
    let (i, a) = candidates.choose(rng)?.clone();
    let new = choices.choose(rng)?;
    let old = lossy(&l.lines[i][a.value..]);
    let mut next = l.lines[i][..a.value].to_vec();
    next.extend_from_slice(format!("\"{new}\"").as_bytes());
    let what = format!(
        "{label} {} from {} to \"{new}\"",
        l.place(i, &a.key),
        old.trim()
    );
    l.lines[i] = next;
    Some((l.text(), what))
}

/// Change a `kind = "..."`: to a kind of another section, or to a string that is no kind.
fn change_kind(text: &[u8], rng: &mut StdRng, pool: &Pool) -> Option<(Vec<u8>, String)> {
    let mut choices = pool.kinds.clone();
    choices.extend(HOSTILE_KINDS.iter().map(|s| s.to_string()));
    choices.push("grid".into());
    replace_string_value(text, rng, |k| k == "kind", &choices, "change the kind")
}

/// Change any other one-line string (a circuit, a branch, a planform, an objective, a link
/// name, a point name, ...) to another string seen in the files, or to a hostile one.
fn change_string(text: &[u8], rng: &mut StdRng, pool: &Pool) -> Option<(Vec<u8>, String)> {
    let mut choices = pool.strings.clone();
    choices.extend(HOSTILE_KINDS.iter().map(|s| s.to_string()));
    replace_string_value(
        text,
        rng,
        |k| k != "kind" && k != "name",
        &choices,
        "change the string",
    )
    .or_else(|| replace_string_value(text, rng, |k| k == "name", &choices, "change the string"))
}

/// Set the top-level `name` to a hostile value (inserting it when the file has none).
fn set_name(text: &[u8], rng: &mut StdRng) -> Option<(Vec<u8>, String)> {
    let mut l = Lines::new(text);
    let names = hostile_names();
    let new = names.choose(rng)?.clone();
    let found = l
        .assignments()
        .into_iter()
        .find(|(i, a)| a.key == "name" && l.tables[*i].is_empty());
    match found {
        Some((i, a)) => {
            let old = lossy(&l.lines[i][a.value..]);
            let mut next = l.lines[i][..a.value].to_vec();
            next.extend_from_slice(new.as_bytes());
            let what = format!(
                "set name (line {}) from {} to {}",
                i + 1,
                old.trim(),
                short(&new)
            );
            l.lines[i] = next;
            Some((l.text(), what))
        }
        None => {
            l.lines.insert(0, format!("name = {new}").into_bytes());
            Some((l.text(), format!("insert name = {} as line 1", short(&new))))
        }
    }
}

/// A long value as its start and its length.
fn short(value: &str) -> String {
    if value.len() <= 40 {
        value.to_string()
    } else {
        let start: String = value.chars().take(12).collect();
        format!("{start}... ({} bytes)", value.len())
    }
}

/// Duplicate a `[[constraints]]` table, the copy without one of its keys other than `kind`
/// (its target, bound or link).
fn duplicate_constraint_without_target(text: &[u8], rng: &mut StdRng) -> Option<(Vec<u8>, String)> {
    let mut l = Lines::new(text);
    let constraints: Vec<usize> = l
        .headers()
        .into_iter()
        .filter(|&h| lossy(&l.lines[h]).trim() == "[[constraints]]")
        .collect();
    let &h = constraints.choose(rng)?;
    let end = l.block_end(h);
    let mut block: Vec<Vec<u8>> = l.lines[h..end].to_vec();
    let keys: Vec<(usize, String)> = block
        .iter()
        .enumerate()
        .filter_map(|(k, line)| assignment(line).map(|a| (k, a.key)))
        .filter(|(_, key)| key != "kind")
        .collect();
    let kind = block
        .iter()
        .find_map(|line| {
            assignment(line)
                .filter(|a| a.key == "kind")
                .map(|a| lossy(&line[a.value..]).trim().to_string())
        })
        .unwrap_or_else(|| "?".into());
    let removed = match keys.choose(rng) {
        Some((k, key)) => {
            block.remove(*k);
            format!("without its {key}")
        }
        None => "(it has no key but kind)".into(),
    };
    let what = format!(
        "duplicate the [[constraints]] table of line {} (kind = {kind}) {removed}",
        h + 1
    );
    for (k, line) in block.into_iter().enumerate() {
        l.lines.insert(end + k, line);
    }
    Some((l.text(), what))
}

/// Duplicate any table (header and keys) right after itself.
fn duplicate_table(text: &[u8], rng: &mut StdRng) -> Option<(Vec<u8>, String)> {
    let mut l = Lines::new(text);
    let &h = l.headers().choose(rng)?;
    let end = l.block_end(h);
    let block: Vec<Vec<u8>> = l.lines[h..end].to_vec();
    let what = format!(
        "duplicate the table {} of line {} (lines {}-{})",
        lossy(&l.lines[h]).trim(),
        h + 1,
        h + 1,
        end
    );
    for (k, line) in block.into_iter().enumerate() {
        l.lines.insert(end + k, line);
    }
    Some((l.text(), what))
}

/// Move a `key = value` line into another table (just after a header chosen at random).
fn move_line(text: &[u8], rng: &mut StdRng) -> Option<(Vec<u8>, String)> {
    let mut l = Lines::new(text);
    let (i, a) = l.assignments().choose(rng)?.clone();
    let &h = l.headers().choose(rng)?;
    let what = format!(
        "move {} under {} (line {})",
        l.place(i, &a.key),
        lossy(&l.lines[h]).trim(),
        h + 1
    );
    let line = l.lines.remove(i);
    let at = if h < i { h + 1 } else { h };
    l.lines.insert(at, line);
    Some((l.text(), what))
}

/// `text` with the search budget of `[optimize.optimizer]` made small ([`BUDGET`]) and, for
/// the optimisers that polish, the polish turned off, so that a run case takes a moment in a
/// debug build. Text outside that section is unchanged.
pub fn shrink_budget(text: &str) -> String {
    let mut out = Vec::new();
    let mut in_optimizer = false;
    let mut polishes = false;
    let mut has_polish = false;
    for line in text.lines() {
        let t = line.trim();
        if t.starts_with('[') {
            if in_optimizer && polishes && !has_polish {
                out.push("polish = false".to_string());
            }
            in_optimizer = t == "[optimize.optimizer]";
            polishes = false;
            has_polish = false;
        }
        if in_optimizer {
            if let Some((key, value)) = t.split_once('=') {
                let key = key.trim();
                let value = value.trim();
                if key == "kind" {
                    polishes = value.contains("particle_swarm")
                        || value.contains("gpso")
                        || value.contains("grid")
                        || value.contains("nsga2");
                }
                if key == "polish" {
                    has_polish = true;
                    out.push("polish = false".to_string());
                    continue;
                }
                if let Some((_, small)) = BUDGET.iter().find(|(k, _)| *k == key) {
                    out.push(format!("{key} = {small}"));
                    continue;
                }
            }
        }
        out.push(line.to_string());
    }
    if in_optimizer && polishes && !has_polish {
        out.push("polish = false".to_string());
    }
    let mut s = out.join("\n");
    if text.ends_with('\n') {
        s.push('\n');
    }
    s
}

/// Whether the mutated `text` asks a search for more than [`shrink_budget`] gave it (a budget
/// key raised above its small value): such a run is long because the file asks for it, so
/// the harness does not run it.
pub fn budget_raised(text: &[u8]) -> Option<String> {
    let l = Lines::new(text);
    for (i, a) in l.assignments() {
        if !l.tables[i].starts_with("optimize") {
            continue;
        }
        let Some((_, small)) = BUDGET.iter().find(|(k, _)| *k == a.key) else {
            continue;
        };
        let value = lossy(&l.lines[i][a.value..]);
        let value = value
            .split('#')
            .next()
            .unwrap_or("")
            .trim()
            .replace('_', "");
        if let Ok(v) = value.parse::<f64>() {
            if v > *small as f64 {
                return Some(format!("{} = {value}", a.key));
            }
        }
    }
    None
}

/// The lines where `a` and `b` differ (a longest-common-subsequence line diff: `-` lines of
/// `a`, `+` lines of `b`, each with its line number), for a report.
pub fn diff(a: &[u8], b: &[u8]) -> String {
    let la = split_lines(a);
    let lb = split_lines(b);
    // Common first and last lines first, so the table below stays small.
    let mut start = 0;
    while start < la.len() && start < lb.len() && la[start] == lb[start] {
        start += 1;
    }
    let (mut end_a, mut end_b) = (la.len(), lb.len());
    while end_a > start && end_b > start && la[end_a - 1] == lb[end_b - 1] {
        end_a -= 1;
        end_b -= 1;
    }
    let (xa, xb) = (&la[start..end_a], &lb[start..end_b]);
    // lcs[i][j]: the longest common subsequence of xa[i..] and xb[j..].
    let mut lcs = vec![vec![0usize; xb.len() + 1]; xa.len() + 1];
    for i in (0..xa.len()).rev() {
        for j in (0..xb.len()).rev() {
            lcs[i][j] = if xa[i] == xb[j] {
                lcs[i + 1][j + 1] + 1
            } else {
                lcs[i + 1][j].max(lcs[i][j + 1])
            };
        }
    }
    let mut out = Vec::new();
    let (mut i, mut j) = (0, 0);
    while i < xa.len() || j < xb.len() {
        if i < xa.len() && j < xb.len() && xa[i] == xb[j] {
            i += 1;
            j += 1;
        } else if i < xa.len() && (j == xb.len() || lcs[i + 1][j] >= lcs[i][j + 1]) {
            out.push(format!("-{:>4} {:?}", start + i + 1, lossy_escaped(&xa[i])));
            i += 1;
        } else {
            out.push(format!("+{:>4} {:?}", start + j + 1, lossy_escaped(&xb[j])));
            j += 1;
        }
    }
    const MAX: usize = 8;
    let mut text = String::new();
    for line in out.iter().take(MAX) {
        text.push_str(&format!("        {}\n", clip_line(line, 240)));
    }
    if out.len() > MAX {
        text.push_str(&format!(
            "        ... ({} more changed lines)\n",
            out.len() - MAX
        ));
    }
    if text.is_empty() {
        text.push_str("        (no change)\n");
    }
    text
}

fn clip_line(s: &str, n: usize) -> String {
    if s.chars().count() <= n {
        s.to_string()
    } else {
        format!("{}...", s.chars().take(n).collect::<String>())
    }
}

/// A line as text, invalid bytes shown as `\xNN`.
fn lossy_escaped(line: &[u8]) -> String {
    let mut s = String::new();
    for chunk in line.utf8_chunks() {
        s.push_str(chunk.valid());
        for b in chunk.invalid() {
            s.push_str(&format!("\\x{b:02x}"));
        }
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    const TEXT: &str = "name = \"n\"\ndescription = \"\"\"\na = b\n\"\"\"\n\n[mechanism]\nkind = \"four_bar\"\ncrank_mm = 13\n\n[[constraints]]\nkind = \"grashof\"\nclass = \"crank_rocker\"\n\n[optimize.optimizer]\nkind = \"particle_swarm\"\nparticles = 56\niterations = 120\n";

    #[test]
    fn the_same_seed_gives_the_same_edits() {
        let pool = Pool::of(&[TEXT.to_string()]);
        for seed in 0..50 {
            let a = mutate(TEXT.as_bytes(), &mut StdRng::seed_from_u64(seed), &pool);
            let b = mutate(TEXT.as_bytes(), &mut StdRng::seed_from_u64(seed), &pool);
            assert_eq!(a.text, b.text);
            assert_eq!(a.edits, b.edits);
            assert!(!a.edits.is_empty());
        }
    }

    #[test]
    fn multi_line_strings_are_not_keys() {
        let l = Lines::new(TEXT.as_bytes());
        assert!(l.assignments().iter().all(|(_, a)| a.key != "a"));
    }

    #[test]
    fn diffs_show_only_changed_lines() {
        let d = diff(b"a\nb\nc\nd\n", b"a\nb\nb\nc\nx\n");
        assert_eq!(
            d,
            "        +   3 \"b\"\n        -   4 \"d\"\n        +   5 \"x\"\n"
        );
    }

    #[test]
    fn the_budget_shrinks() {
        let s = shrink_budget(TEXT);
        assert!(
            s.contains("particles = 4\niterations = 3\npolish = false\n"),
            "{s}"
        );
        assert!(budget_raised(s.as_bytes()).is_none());
        assert!(budget_raised(TEXT.as_bytes()).is_some());
    }
}
