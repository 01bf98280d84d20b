//! What the fuzz harness asks of every run of the binary: how it ended, and what a failure
//! message and a JSON document must look like.

use serde_json::Value;
use std::fmt;

/// How a command ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Exit {
    /// Exit code 0.
    Ok,
    /// Exit code 2: the input was refused.
    BadInput,
    /// Exit code 3 (`run` only): no feasible design.
    NoFeasible,
    /// Any other exit code.
    Other(i32),
    /// Ended by a signal (an abort, a crash, the out-of-memory killer).
    Signal(i32),
    /// Did not end within its time bound and was killed.
    Hang,
}

impl fmt::Display for Exit {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Exit::Ok => write!(f, "ok (exit 0)"),
            Exit::BadInput => write!(f, "bad input (exit 2)"),
            Exit::NoFeasible => write!(f, "no feasible design (exit 3)"),
            Exit::Other(c) => write!(f, "exit {c}"),
            Exit::Signal(s) => write!(f, "signal {s}"),
            Exit::Hang => write!(f, "hang (killed)"),
        }
    }
}

/// A way of failing. The harness fails when any class has a member.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Class {
    /// Standard error shows a panic (`internal error`, `panicked`) or the exit code is 101.
    Panic,
    /// Ended by a signal, without an exit code (an abort, a crash, memory exhausted).
    AbortOrSignal,
    /// Killed after its time bound.
    Hang,
    /// An exit code other than 0, 2 and (for `run`) 3.
    OtherExitCode,
    /// A committed problem file, unmutated, not accepted (exit code not 0).
    OriginalRefused,
    /// Exit 2 whose standard error is not exactly one line starting `error: `.
    StderrNotOneErrorLine,
    /// An error line whose message (after the location, or after the key) is empty.
    EmptyMessage,
    /// An error about the file that does not start `FILE:LINE:` (or `FILE:LINE:COL:`), and is
    /// not one of the exceptions ([`FILE_LEVEL_EXCEPTIONS`]).
    NoLine,
    /// An error with a line but no `key: message` after it, about a file that is valid TOML
    /// (a schema or validation error), and not one of the exceptions
    /// ([`FILE_LEVEL_EXCEPTIONS`]).
    NoKey,
    /// An error with a line but no `key: message` after it, about a file that is not valid
    /// TOML (a syntax error or a duplicate key, as the `toml` crate parses it).
    NoKeySyntax,
    /// Exit 2 that left the `--out` folder or a file in it, or a command that wrote files
    /// outside `--out` (`analyze` writes nothing).
    OutputLeft,
    /// Something on standard output with exit 2.
    StdoutOnError,
    /// `analyze --json` output or `design.json` that does not parse as JSON.
    JsonInvalid,
    /// A number written as NaN or Infinity (or another bare word) in the JSON.
    JsonNonFinite,
    /// A `null` (or a null inside an array) that the object's `null_reasons` does not explain.
    UnexplainedNull,
    /// `run` exited 0 without writing a `design.json` under `--out`.
    RunWithoutDesignJson,
    /// `run --quiet` printed on standard output.
    QuietPrinted,
}

impl Class {
    /// Every class, in the order of the summary.
    pub const ALL: [Class; 17] = [
        Class::Panic,
        Class::AbortOrSignal,
        Class::Hang,
        Class::OtherExitCode,
        Class::OriginalRefused,
        Class::StderrNotOneErrorLine,
        Class::EmptyMessage,
        Class::NoLine,
        Class::NoKey,
        Class::NoKeySyntax,
        Class::OutputLeft,
        Class::StdoutOnError,
        Class::JsonInvalid,
        Class::JsonNonFinite,
        Class::UnexplainedNull,
        Class::RunWithoutDesignJson,
        Class::QuietPrinted,
    ];

    /// The class's name in the summary.
    pub fn name(self) -> &'static str {
        match self {
            Class::Panic => "panic",
            Class::AbortOrSignal => "abort/signal",
            Class::Hang => "hang",
            Class::OtherExitCode => "other exit code",
            Class::OriginalRefused => "committed file refused",
            Class::StderrNotOneErrorLine => "stderr not one 'error: ' line",
            Class::EmptyMessage => "empty error message",
            Class::NoLine => "error without FILE:LINE:",
            Class::NoKey => "no 'key: message' (valid TOML)",
            Class::NoKeySyntax => "no 'key: message' (TOML syntax)",
            Class::OutputLeft => "output left / files written",
            Class::StdoutOnError => "stdout non-empty on exit 2",
            Class::JsonInvalid => "JSON does not parse",
            Class::JsonNonFinite => "JSON NaN/Infinity",
            Class::UnexplainedNull => "unexplained null",
            Class::RunWithoutDesignJson => "run ok without design.json",
            Class::QuietPrinted => "run --quiet printed",
        }
    }
}

/// The errors that may lack a line or a key, and why. Each is decided from the case itself
/// (its text, the line named), not from the wording of the message, so a rewording neither
/// hides a failure nor makes one. Nothing else may lack them.
pub const FILE_LEVEL_EXCEPTIONS: &[&str] = &[
    // Missing or unreadable: there is no text to point into.
    "the file cannot be read (a message 'cannot read: ...'): no line, no key",
    // Not UTF-8 ("stream did not contain valid UTF-8"): not TOML text at all, so no key; a
    // line (of the first bad byte) is welcome but not required.
    "the file is not UTF-8: no key, the line optional",
    // A control character in a comment, say: the line holds no key to name. (Not for a file
    // that is valid TOML: its errors are about keys, wherever they point.)
    "a file that is not TOML, whose error names a line without a word (blank, a comment, a \
     lone quote, a header cut short): no key",
];

/// What is wrong with the standard error of a command that exited 2, where `file` is the path
/// the command was given and `text` the case file's content: one failure at most.
pub fn check_error_stderr(stderr: &str, file: &str, text: &[u8]) -> Option<(Class, String)> {
    let lines: Vec<&str> = stderr.lines().collect();
    if lines.len() != 1 || !lines[0].starts_with("error: ") {
        return Some((
            Class::StderrNotOneErrorLine,
            format!("{} line(s): {:?}", lines.len(), clip(stderr, 400)),
        ));
    }
    let line = lines[0];
    let not_utf8 = std::str::from_utf8(text).is_err();
    let rest = &line["error: ".len()..];
    let Some(after_file) = rest.strip_prefix(file).and_then(|r| r.strip_prefix(':')) else {
        return Some((
            Class::NoLine,
            format!("does not start with {file}: : {}", clip(line, 400)),
        ));
    };
    // FILE:LINE: or FILE:LINE:COL:
    let Some((line_number, after_location)) = strip_location(after_file) else {
        let message = after_file.trim();
        if message.is_empty() {
            return Some((Class::EmptyMessage, clip(line, 400)));
        }
        if message.starts_with("cannot read: ") || not_utf8 {
            return None;
        }
        return Some((Class::NoLine, clip(line, 400)));
    };
    let message = after_location.trim();
    if message.is_empty() {
        return Some((Class::EmptyMessage, clip(line, 400)));
    }
    let keyless_line = text
        .split(|&b| b == b'\n')
        .nth(line_number.saturating_sub(1))
        .is_some_and(|l| {
            let l = String::from_utf8_lossy(l);
            let l = l.trim();
            // No word to name: blank, a comment, or a line that starts with no letter (a
            // lone quote, `[[` cut short, `= 3`).
            let word = l
                .trim_start_matches('[')
                .trim_start()
                .starts_with(|c: char| c.is_ascii_alphabetic() || c == '_');
            l.is_empty() || l.starts_with('#') || !word
        });
    // Only a file that is not TOML can have its error in a comment: a valid file's errors
    // (a missing field, say) are about keys, wherever the message points.
    let is_toml = std::str::from_utf8(text).is_ok_and(|t| t.parse::<toml::Table>().is_ok());
    let no_key_allowed = not_utf8 || (keyless_line && !is_toml);
    let Some((key, rest)) = message
        .split_once(": ")
        .or_else(|| message.strip_suffix(':').map(|k| (k, "")))
    else {
        return (!no_key_allowed).then(|| (Class::NoKey, clip(line, 400)));
    };
    if !is_key(key) {
        return (!no_key_allowed).then(|| (Class::NoKey, clip(line, 400)));
    }
    if rest.trim().is_empty() {
        return Some((Class::EmptyMessage, clip(line, 400)));
    }
    None
}

/// `LINE: rest` or `LINE:COL: rest` (after `FILE:`) as the line and `rest`.
fn strip_location(s: &str) -> Option<(usize, &str)> {
    let digits = |s: &str| s.bytes().take_while(u8::is_ascii_digit).count();
    let n = digits(s);
    if n == 0 || !s[n..].starts_with(':') {
        return None;
    }
    let line = s[..n].parse().ok()?;
    let s = &s[n + 1..];
    let m = digits(s);
    if m > 0 && s[m..].starts_with(':') {
        return Some((line, &s[m + 1..]));
    }
    Some((line, s))
}

/// A field path such as `mechanism.crank_mm`, `constraints[2].kind` or `name`.
fn is_key(key: &str) -> bool {
    !key.is_empty()
        && key
            .chars()
            .next()
            .is_some_and(|c| c.is_ascii_alphabetic() || c == '_')
        && key
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || "_.[]-".contains(c))
}

/// `s` cut to at most `n` characters, control characters but newlines escaped.
pub fn clip(s: &str, n: usize) -> String {
    let printable: String = s
        .chars()
        .take(n)
        .map(|c| {
            if c.is_control() && c != '\n' {
                c.escape_debug().to_string()
            } else {
                c.to_string()
            }
        })
        .collect();
    if s.chars().count() <= n {
        printable
    } else {
        format!("{printable}...")
    }
}

/// What is wrong with a JSON document (`analyze --json` output, a `design.json`).
pub fn check_json(text: &str, what: &str) -> Vec<(Class, String)> {
    let words = bare_words(text);
    let mut out = Vec::new();
    if !words.is_empty() {
        out.push((
            Class::JsonNonFinite,
            format!("{what}: bare words {words:?} (NaN/Infinity are not JSON)"),
        ));
    }
    match serde_json::from_str::<Value>(text) {
        Err(e) => {
            if words.is_empty() {
                out.push((
                    Class::JsonInvalid,
                    format!("{what}: {e}; text {:?}", clip(text, 200)),
                ));
            }
        }
        Ok(value) => {
            let mut nulls = Vec::new();
            unexplained_nulls(&value, "", false, &mut nulls);
            if !nulls.is_empty() {
                // Array elements counted under their array: `cycle.lift_N[] x360`.
                let mut grouped: Vec<(String, usize)> = Vec::new();
                for path in &nulls {
                    let key = without_indexes(path);
                    match grouped.iter_mut().find(|(k, _)| *k == key) {
                        Some((_, n)) => *n += 1,
                        None => grouped.push((key, 1)),
                    }
                }
                let listed: Vec<String> = grouped
                    .iter()
                    .map(|(k, n)| {
                        if *n > 1 {
                            format!("{k} x{n}")
                        } else {
                            k.clone()
                        }
                    })
                    .collect();
                out.push((
                    Class::UnexplainedNull,
                    format!(
                        "{what}: {} unexplained null(s): {}",
                        nulls.len(),
                        listed.join(", ")
                    ),
                ));
            }
        }
    }
    out
}

/// `a[3].b[0]` as `a[].b[]`.
fn without_indexes(path: &str) -> String {
    let mut out = String::new();
    let mut in_index = false;
    for c in path.chars() {
        match c {
            '[' => {
                in_index = true;
                out.push('[');
            }
            ']' => {
                in_index = false;
                out.push(']');
            }
            _ if in_index => {}
            _ => out.push(c),
        }
    }
    out
}

/// Words outside strings other than `true`, `false` and `null` (a `NaN`, an `Infinity`).
fn bare_words(text: &str) -> Vec<String> {
    let mut words = Vec::new();
    let mut in_string = false;
    let mut escaped = false;
    let mut word = String::new();
    let flush = |word: &mut String, words: &mut Vec<String>| {
        // A word is letters, possibly signed, not part of a number's exponent.
        if !word.is_empty() {
            let w = word.trim_start_matches(['-', '+']);
            let is_number_part = w.eq_ignore_ascii_case("e");
            if !matches!(w, "true" | "false" | "null") && !is_number_part && !words.contains(word) {
                words.push(word.clone());
            }
            word.clear();
        }
    };
    let mut prev = ' ';
    for c in text.chars() {
        if in_string {
            if escaped {
                escaped = false;
            } else if c == '\\' {
                escaped = true;
            } else if c == '"' {
                in_string = false;
            }
            prev = c;
            continue;
        }
        if c == '"' {
            flush(&mut word, &mut words);
            in_string = true;
        } else if c.is_ascii_alphabetic()
            && !(c.eq_ignore_ascii_case(&'e') && prev.is_ascii_digit() && word.is_empty())
        {
            if word.is_empty() && (prev == '-' || prev == '+') {
                word.push(prev);
            }
            word.push(c);
        } else {
            flush(&mut word, &mut words);
        }
        prev = c;
    }
    flush(&mut word, &mut words);
    words
}

/// Collect into `out` the paths of nulls not explained by the `null_reasons` of the object that
/// holds them (a null inside an array is explained by the reason of the array's key).
/// `explained` says whether the enclosing key has a reason (for arrays).
fn unexplained_nulls(value: &Value, path: &str, explained: bool, out: &mut Vec<String>) {
    match value {
        Value::Null if !explained => out.push(if path.is_empty() {
            "(top)".into()
        } else {
            path.into()
        }),
        Value::Array(items) => {
            for (i, item) in items.iter().enumerate() {
                unexplained_nulls(item, &format!("{path}[{i}]"), explained, out);
            }
        }
        Value::Object(map) => {
            let reasons = map.get("null_reasons");
            if let Some(r) = reasons {
                if !r.is_object() {
                    out.push(format!("{path}.null_reasons (not an object: {r})"));
                }
            }
            let reason = |key: &str| {
                reasons
                    .and_then(Value::as_object)
                    .and_then(|r| r.get(key))
                    .and_then(Value::as_str)
                    .is_some_and(|s| !s.trim().is_empty())
            };
            for (key, item) in map {
                let p = if path.is_empty() {
                    key.clone()
                } else {
                    format!("{path}.{key}")
                };
                if key == "null_reasons" {
                    if let Some(r) = item.as_object() {
                        for (k, v) in r {
                            if v.as_str().is_none_or(|s| s.trim().is_empty()) {
                                out.push(format!("{p}.{k} (reason not a non-empty string)"));
                            }
                        }
                    }
                    continue;
                }
                match item {
                    Value::Object(_) => unexplained_nulls(item, &p, false, out),
                    _ => unexplained_nulls(item, &p, reason(key), out),
                }
            }
        }
        _ => {}
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn error_lines() {
        let f = "case.toml";
        let text = b"name = 1\n# comment\n\n[mechanism]\nkind = 1\n";
        let class = |s: &str| check_error_stderr(s, f, text).map(|(c, _)| c);
        assert_eq!(
            class("error: case.toml:5: mechanism.crank_mm: must be > 0\n"),
            None
        );
        assert_eq!(
            class("error: case.toml:5:3: constraints[1].kind: unknown\n"),
            None
        );
        assert_eq!(
            class("error: case.toml: cannot read: permission denied\n"),
            None
        );
        assert_eq!(
            class("error: case.toml:5: duplicate key `a`\n"),
            Some(Class::NoKey)
        );
        // A comment or blank line has no key to name, in a file that is not TOML.
        let not_toml = b"name = 1\n# comment \x01\n\n[mechanism]\nkind = \n";
        let class_nt = |s: &str| check_error_stderr(s, f, not_toml).map(|(c, _)| c);
        assert_eq!(class_nt("error: case.toml:2:5: control character\n"), None);
        assert_eq!(class_nt("error: case.toml:3: control character\n"), None);
        assert_eq!(
            class_nt("error: case.toml:5: no value\n"),
            Some(Class::NoKey)
        );
        assert_eq!(
            class("error: case.toml:2: missing field `name`\n"),
            Some(Class::NoKey)
        );
        assert_eq!(
            class("error: case.toml:4: bad header\n"),
            Some(Class::NoKey)
        );
        assert_eq!(
            class("error: case.toml:5: a b c: bad\n"),
            Some(Class::NoKey)
        );
        assert_eq!(class("error: case.toml: name: bad\n"), Some(Class::NoLine));
        assert_eq!(
            class("error: other.toml:5: name: bad\n"),
            Some(Class::NoLine)
        );
        assert_eq!(class("error: case.toml:5: \n"), Some(Class::EmptyMessage));
        assert_eq!(
            class("error: case.toml:5: name: \n"),
            Some(Class::EmptyMessage)
        );
        assert_eq!(
            class("error: a\nerror: b\n"),
            Some(Class::StderrNotOneErrorLine)
        );
        assert_eq!(class(""), Some(Class::StderrNotOneErrorLine));
        // Not UTF-8: neither key nor line needed, a message is.
        let bad = b"name = \xff\n";
        let class = |s: &str| check_error_stderr(s, f, bad).map(|(c, _)| c);
        assert_eq!(
            class("error: case.toml: stream did not contain valid UTF-8\n"),
            None
        );
        assert_eq!(class("error: case.toml:1: not UTF-8\n"), None);
        assert_eq!(class("error: case.toml:1: \n"), Some(Class::EmptyMessage));
    }

    #[test]
    fn nulls_need_reasons() {
        let check = |s: &str| check_json(s, "t");
        assert!(check(r#"{"a": 1, "b": [1, 2e-5, -3E+2], "c": "NaN"}"#).is_empty());
        assert!(check(r#"{"a": null, "null_reasons": {"a": "no wing"}}"#).is_empty());
        assert!(check(r#"{"a": [1, null], "null_reasons": {"a": "no wing"}}"#).is_empty());
        assert_eq!(check(r#"{"a": null}"#)[0].0, Class::UnexplainedNull);
        assert_eq!(
            check(r#"{"x": {"a": null}, "null_reasons": {"a": "r"}}"#)[0].0,
            Class::UnexplainedNull
        );
        assert_eq!(check(r#"{"a": [1, null]}"#)[0].0, Class::UnexplainedNull);
        assert_eq!(
            check(r#"{"a": null, "null_reasons": {"a": ""}}"#)[0].0,
            Class::UnexplainedNull
        );
        assert_eq!(check(r#"{"a": NaN}"#)[0].0, Class::JsonNonFinite);
        assert_eq!(check(r#"{"a": -Infinity}"#)[0].0, Class::JsonNonFinite);
        assert_eq!(check(r#"{"a": 1"#)[0].0, Class::JsonInvalid);
    }
}
