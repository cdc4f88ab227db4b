//! Text mutations for the loaders' fuzz-style property tests (`dh-model`'s
//! `tests/mutated_files.rs` for TOML/JSON robot files, `tests/urdf_mutated.rs` for URDF): the
//! primitive edits on a file's text, each safe on any UTF-8 text (positions move back to a
//! character boundary, out-of-range indices wrap or do nothing), so that a strategy of random
//! edits never panics in the test itself.

/// Byte offset of the relative position `at` (0..1) in `text`, moved back to a character
/// boundary.
#[must_use]
pub fn offset(text: &str, at: f64) -> usize {
    let mut i = ((text.len() as f64) * at) as usize;
    i = i.min(text.len());
    while i > 0 && !text.is_char_boundary(i) {
        i -= 1;
    }
    i
}

/// Byte ranges of the numbers in `text` (digits with an optional leading `-`, then digits,
/// `.`, `e`, `E`, `+`, `-`).
#[must_use]
pub fn numbers(text: &str) -> Vec<(usize, usize)> {
    let b = text.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < b.len() {
        let starts = b[i].is_ascii_digit() || (b[i] == b'-' && b.get(i + 1).is_some_and(u8::is_ascii_digit));
        if starts {
            let s = i;
            i += 1;
            while i < b.len() && (b[i].is_ascii_digit() || matches!(b[i], b'.' | b'e' | b'E' | b'-' | b'+')) {
                i += 1;
            }
            out.push((s, i));
        } else {
            i += 1;
        }
    }
    out
}

/// Byte ranges of the quoted values (`"…"`, quotes excluded) in `text`.
#[must_use]
pub fn quoted(text: &str) -> Vec<(usize, usize)> {
    let quotes: Vec<usize> = text.match_indices('"').map(|(i, _)| i).collect();
    quotes.chunks_exact(2).map(|q| (q[0] + 1, q[1])).collect()
}

/// Replaces the `which`-th range (modulo their number) of `ranges` in `text` by `with`;
/// nothing when there is none.
pub fn replace_nth(text: &mut String, ranges: &[(usize, usize)], which: usize, with: &str) {
    if !ranges.is_empty() {
        let (s, e) = ranges[which % ranges.len()];
        text.replace_range(s..e, with);
    }
}

/// Deletes `len` bytes (extended to a character boundary) at the relative position `at`.
pub fn delete(text: &mut String, at: f64, len: usize) {
    let s = offset(text, at);
    let mut e = (s + len).min(text.len());
    while !text.is_char_boundary(e) {
        e += 1;
    }
    text.replace_range(s..e, "");
}

/// Inserts `what` at the relative position `at`.
pub fn insert(text: &mut String, at: f64, what: &str) {
    let s = offset(text, at);
    text.insert_str(s, what);
}

/// Keeps only the first fraction `keep` (0..1) of `text`.
pub fn truncate(text: &mut String, keep: f64) {
    let s = offset(text, keep);
    text.truncate(s);
}

/// `text` without its line `which` (modulo the line count); lines joined by `\n`.
#[must_use]
pub fn drop_line(text: &str, which: usize) -> String {
    let lines: Vec<&str> = text.lines().collect();
    if lines.is_empty() {
        return text.to_string();
    }
    let k = which % lines.len();
    lines.iter().enumerate().filter(|&(i, _)| i != k).map(|(_, l)| *l).collect::<Vec<_>>().join("\n")
}

/// `text` with its line `which` (modulo the line count) twice; lines joined by `\n`.
#[must_use]
pub fn duplicate_line(text: &str, which: usize) -> String {
    let lines: Vec<&str> = text.lines().collect();
    if lines.is_empty() {
        return text.to_string();
    }
    let k = which % lines.len();
    let mut out: Vec<&str> = lines[..=k].to_vec();
    out.extend_from_slice(&lines[k..]);
    out.join("\n")
}

/// One edit of a file's text: what the loaders' property tests draw at random.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Edit {
    /// Delete bytes at a relative position.
    Delete {
        /// Relative position (0..1).
        at: f64,
        /// Bytes to delete.
        len: usize,
    },
    /// Insert a string at a relative position.
    Insert {
        /// Relative position (0..1).
        at: f64,
        /// What to insert.
        text: &'static str,
    },
    /// Replace one character at a relative position.
    Replace {
        /// Relative position (0..1).
        at: f64,
        /// The new character.
        with: char,
    },
    /// Replace a number of the text by another text.
    Number {
        /// Which number (wraps around).
        which: usize,
        /// The new text.
        with: &'static str,
    },
    /// Replace an attribute value (between double quotes) by another text.
    Attribute {
        /// Which attribute value (wraps around).
        which: usize,
        /// The new text.
        with: &'static str,
    },
    /// Drop a line.
    DropLine {
        /// Which line (wraps around).
        which: usize,
    },
    /// Drop a `key = value` line or `"key": value` pair (TOML, JSON).
    DropKey {
        /// Which of the keyed lines (wraps around).
        which: usize,
    },
    /// Duplicate a line.
    DuplicateLine {
        /// Which line (wraps around).
        which: usize,
    },
    /// Keep only the first fraction of the text.
    Truncate {
        /// The fraction kept (0..1).
        keep: f64,
    },
}

/// `text` with `edit` applied.
#[must_use]
pub fn apply(text: &str, edit: &Edit) -> String {
    let mut t = text.to_string();
    match *edit {
        Edit::Delete { at, len } => delete(&mut t, at, len),
        Edit::Insert { at, text } => insert(&mut t, at, text),
        Edit::Replace { at, with } => {
            let s = offset(&t, at);
            if let Some(c) = t[s..].chars().next() {
                t.replace_range(s..s + c.len_utf8(), with.encode_utf8(&mut [0; 4]));
            }
        }
        Edit::Number { which, with } => {
            let r = numbers(&t);
            replace_nth(&mut t, &r, which, with);
        }
        Edit::Attribute { which, with } => {
            let r = quoted(&t);
            replace_nth(&mut t, &r, which, with);
        }
        Edit::DropLine { which } => t = drop_line(&t, which),
        Edit::DropKey { which } => {
            let lines: Vec<&str> = t.lines().collect();
            let keyed: Vec<usize> =
                (0..lines.len()).filter(|&i| lines[i].contains('=') || lines[i].contains("\": ")).collect();
            if !keyed.is_empty() {
                t = drop_line(&t, keyed[which % keyed.len()]);
            }
        }
        Edit::DuplicateLine { which } => t = duplicate_line(&t, which),
        Edit::Truncate { keep } => truncate(&mut t, keep),
    }
    t
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn edits_respect_character_boundaries() {
        let mut t = String::from("aé1.5e-3 \"x\" -2");
        assert_eq!(offset(&t, 0.1), 1);
        assert_eq!(offset("é", 0.5), 0);
        assert_eq!(numbers(&t), vec![(3, 9), (14, 16)]);
        assert_eq!(quoted(&t), vec![(11, 12)]);
        replace_nth(&mut t, &numbers("aé1.5e-3 \"x\" -2"), 1, "nan");
        assert_eq!(t, "aé1.5e-3 \"x\" nan");
        delete(&mut t, 0.1, 1);
        assert_eq!(t, "a1.5e-3 \"x\" nan");
        insert(&mut t, 0.0, "<");
        truncate(&mut t, 0.5);
        assert_eq!(t, "<a1.5e-3");
        assert_eq!(drop_line("a\nb\nc", 4), "a\nc");
        assert_eq!(duplicate_line("a\nb", 1), "a\nb\nb");
        assert_eq!(drop_line("", 3), "");
    }

    #[test]
    fn each_edit_applies_its_primitive() {
        let t = "a = 1\n\"b\": \"x\"\nc";
        assert_eq!(apply(t, &Edit::Delete { at: 0.0, len: 4 }), "1\n\"b\": \"x\"\nc");
        assert_eq!(apply(t, &Edit::Insert { at: 0.0, text: "<" }), format!("<{t}"));
        assert_eq!(apply(t, &Edit::Replace { at: 0.0, with: 'é' }), "é = 1\n\"b\": \"x\"\nc");
        assert_eq!(apply(t, &Edit::Number { which: 0, with: "nan" }), "a = nan\n\"b\": \"x\"\nc");
        // two quoted values: which = 3 wraps to the second
        assert_eq!(apply(t, &Edit::Attribute { which: 3, with: "y" }), "a = 1\n\"b\": \"y\"\nc");
        assert_eq!(apply(t, &Edit::DropLine { which: 2 }), "a = 1\n\"b\": \"x\"");
        // the keyed lines are the first two: which = 3 wraps to the second
        assert_eq!(apply(t, &Edit::DropKey { which: 3 }), "a = 1\nc");
        assert_eq!(apply("c", &Edit::DropKey { which: 0 }), "c");
        assert_eq!(apply(t, &Edit::DuplicateLine { which: 0 }), format!("a = 1\n{t}"));
        assert_eq!(apply(t, &Edit::Truncate { keep: 0.0 }), "");
    }
}
