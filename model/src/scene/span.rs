//! Map a byte offset of a TOML error back to a line, a column and a key path.

/// 1-based (line, column) of byte `offset` in `src`.
pub fn line_column(src: &str, offset: usize) -> (usize, usize) {
    let offset = offset.min(src.len());
    let before = &src[..floor_char_boundary(src, offset)];
    let line = before.matches('\n').count() + 1;
    let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, column)
}

fn floor_char_boundary(s: &str, mut i: usize) -> usize {
    while i > 0 && !s.is_char_boundary(i) {
        i -= 1;
    }
    i
}

/// Best-effort dotted key path at byte `offset`: the enclosing `[table]` / `[[array]]`
/// header (arrays with their 0-based index, e.g. `body[1]`) followed by the key of the
/// line holding the offset. Inline tables are not descended into.
pub fn key_path_at(src: &str, offset: usize) -> String {
    let offset = floor_char_boundary(src, offset.min(src.len()));
    let mut header = String::new();
    let mut array_counts: std::collections::BTreeMap<String, usize> = Default::default();
    let mut pos = 0usize;
    let mut key_on_line = String::new();
    for line in src.split_inclusive('\n') {
        pos += line.len();
        let t = line.trim();
        if let Some(name) = t.strip_prefix("[[").and_then(|r| r.split("]]").next()) {
            let name = name.trim().to_string();
            let n = array_counts.entry(name.clone()).or_insert(0);
            header = format!("{name}[{n}]");
            *n += 1;
            // nested tables of an earlier array element lose their meaning: fine here
        } else if let Some(name) = t.strip_prefix('[').and_then(|r| r.split(']').next()) {
            let name = name.trim();
            header = indexed_header(name, &array_counts);
        }
        if offset < pos || pos == src.len() {
            key_on_line = line_key(line);
            break;
        }
    }
    match (header.is_empty(), key_on_line.is_empty()) {
        (true, true) => "<top level>".to_string(),
        (true, false) => key_on_line,
        (false, true) => header,
        (false, false) => format!("{header}.{key_on_line}"),
    }
}

/// `body.shape` after two `[[body]]` headers -> `body[1].shape`.
fn indexed_header(name: &str, array_counts: &std::collections::BTreeMap<String, usize>) -> String {
    for (array, count) in array_counts.iter().rev() {
        if let Some(rest) = name.strip_prefix(array.as_str()) {
            if rest.starts_with('.') && *count > 0 {
                return format!("{array}[{}]{rest}", count - 1);
            }
        }
    }
    name.to_string()
}

fn line_key(line: &str) -> String {
    let t = line.trim_start();
    if t.starts_with('[') || t.starts_with('#') {
        return String::new();
    }
    match t.split_once('=') {
        Some((k, _)) => k.trim().trim_matches('"').to_string(),
        None => String::new(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn key_path_of_array_element_subtable() {
        let src = "name = \"x\"\n[[body]]\nname = \"a\"\n[[body]]\nname = \"b\"\n[body.shape]\nradius = -1\n";
        let off = src.find("radius").unwrap() + 3;
        assert_eq!(key_path_at(src, off), "body[1].shape.radius");
        assert_eq!(line_column(src, off), (7, 4));
    }

    #[test]
    fn key_path_of_plain_table() {
        let src = "[limits.ee]\nv0 = \"fast\"\n";
        let off = src.find("fast").unwrap();
        assert_eq!(key_path_at(src, off), "limits.ee.v0");
    }
}
