//! Where a field sits in a problem file: a dotted path (`constraints[2].min_deg`) resolved to
//! a 1-based line number through toml_edit's spans.

use toml_edit::{ImDocument, Item};

/// 1-based line of byte `offset` in `text`.
pub fn line_of(text: &str, offset: usize) -> usize {
    text[..offset.min(text.len())]
        .bytes()
        .filter(|&b| b == b'\n')
        .count()
        + 1
}

/// One step of a field path.
#[derive(Debug, Clone, PartialEq)]
pub enum Step {
    Key(String),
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
                let table = item.as_table_like()?;
                let (key, next) = table.get_key_value(&k)?;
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
}
