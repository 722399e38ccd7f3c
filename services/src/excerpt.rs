//! Input quoted in an error message, cut short: an error names what was wrong
//! (line, column, field) and quotes at most [`MAX_QUOTED_CHARS`] characters of
//! the offending text, so a huge bad cell never comes back in the answer.

use std::borrow::Cow;

/// Most characters of client input an error message quotes.
pub const MAX_QUOTED_CHARS: usize = 40;

/// `text` as an error may quote it: unchanged up to [`MAX_QUOTED_CHARS`]
/// characters, longer text cut there and ended with `…`.
pub fn excerpt(text: &str) -> Cow<'_, str> {
    match text.char_indices().nth(MAX_QUOTED_CHARS) {
        None => Cow::Borrowed(text),
        Some((end, _)) => Cow::Owned(format!("{}…", &text[..end])),
    }
}

/// Most names [`excerpt_list`] lists.
pub const MAX_LISTED: usize = 12;

/// Names (of columns, channels) as an error may list them: each one an
/// [`excerpt`], at most [`MAX_LISTED`] of them, then how many there are.
pub fn excerpt_list<S: AsRef<str>>(names: &[S]) -> String {
    let mut listed: Vec<Cow<'_, str>> = names.iter().take(MAX_LISTED).map(|n| excerpt(n.as_ref())).collect();
    if names.len() > MAX_LISTED {
        listed.push(Cow::Owned(format!("… ({} in all)", names.len())));
    }
    listed.join(", ")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn short_text_is_quoted_whole() {
        assert_eq!(excerpt("abc"), "abc");
        let exact = "x".repeat(MAX_QUOTED_CHARS);
        assert_eq!(excerpt(&exact), exact);
    }

    /// Long text is cut on a character boundary, multi-byte characters included.
    #[test]
    fn long_text_is_cut_with_an_ellipsis() {
        let long = "ä".repeat(10 * MAX_QUOTED_CHARS);
        let cut = excerpt(&long);
        assert_eq!(cut.chars().count(), MAX_QUOTED_CHARS + 1);
        assert!(cut.ends_with('…'));
        assert!(cut.starts_with("ää"));
    }

    #[test]
    fn lists_are_cut_in_length_and_number() {
        assert_eq!(excerpt_list(&["a", "b"]), "a, b");
        let many: Vec<String> = (0..100).map(|i| format!("c{i}")).collect();
        let listed = excerpt_list(&many);
        assert!(
            listed.starts_with("c0, c1,") && listed.ends_with("c11, … (100 in all)"),
            "{listed}"
        );
        let long = ["y".repeat(1000)];
        assert_eq!(excerpt_list(&long).chars().count(), MAX_QUOTED_CHARS + 1);
    }
}
