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
}
