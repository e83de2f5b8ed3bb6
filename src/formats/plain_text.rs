//! Names and titles are plain text. Markup in them (`<b>`, `<script>`) is kept as the characters
//! it is: the page only ever sets names with `textContent`, so it never becomes markup. What is
//! refused in a share link — and replaced when one is made — are characters that are not text:
//! control characters (C0, DEL, C1: they could fake line breaks or terminal escapes in a name
//! shown elsewhere) and the bidirectional embedding, override and isolate marks (they can make a
//! name read differently from what it holds).

use std::fmt;

/// Why a name cannot be used.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum TextProblem {
    /// Longer than the limit (bytes of UTF-8).
    TooLong { bytes: usize, max: usize },
    /// Holds a character that is not text (its code point).
    NotText(u32),
}

impl fmt::Display for TextProblem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            TextProblem::TooLong { bytes, max } => {
                write!(f, "it is {bytes} bytes long, more than the {max} allowed")
            }
            TextProblem::NotText(c) => write!(f, "it holds the control character U+{c:04X}"),
        }
    }
}

/// Whether `c` is a control or bidirectional-formatting character.
pub fn is_not_text(c: char) -> bool {
    c.is_control() || matches!(c, '\u{202A}'..='\u{202E}' | '\u{2066}'..='\u{2069}')
}

/// Checks a name read from outside.
pub fn check(s: &str, max_bytes: usize) -> Result<(), TextProblem> {
    if s.len() > max_bytes {
        return Err(TextProblem::TooLong {
            bytes: s.len(),
            max: max_bytes,
        });
    }
    match s.chars().find(|&c| is_not_text(c)) {
        Some(c) => Err(TextProblem::NotText(c as u32)),
        None => Ok(()),
    }
}

/// `s` made acceptable to [`check`]: characters that are not text become U+FFFD and the text is
/// cut at a character boundary to fit `max_bytes`.
pub fn mend(s: &str, max_bytes: usize) -> String {
    let mut out = String::with_capacity(s.len().min(max_bytes));
    for c in s.chars() {
        let c = if is_not_text(c) { '\u{FFFD}' } else { c };
        if out.len() + c.len_utf8() > max_bytes {
            break;
        }
        out.push(c);
    }
    out
}
