//! HTML escaping of every user-supplied text (asset serials, hot-spot and
//! sensor names, failure reasons) before it reaches a page or an SVG.

/// Escapes `&`, `<`, `>`, `"` and `'` so the text is safe in element content
/// and in quoted attribute values.
pub fn escape_html(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            _ => out.push(c),
        }
    }
    out
}

/// Percent-encodes a path segment (ids in links), leaving only unreserved
/// characters (RFC 3986 section 2.3) as they are.
pub fn encode_path_segment(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for byte in text.bytes() {
        if byte.is_ascii_alphanumeric() || matches!(byte, b'-' | b'_' | b'.' | b'~') {
            out.push(byte as char);
        } else {
            out.push_str(&format!("%{byte:02X}"));
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The five characters of the HTML syntax are replaced by entities; other text is kept.
    #[test]
    fn escape_html_replaces_markup_characters() {
        assert_eq!(
            escape_html(r#"<script>alert("x")</script> & 'y' ä"#),
            "&lt;script&gt;alert(&quot;x&quot;)&lt;/script&gt; &amp; &#39;y&#39; ä"
        );
    }

    /// Reserved and non-ASCII bytes are percent-encoded (RFC 3986), unreserved ones kept.
    #[test]
    fn encode_path_segment_keeps_unreserved_characters_only() {
        assert_eq!(encode_path_segment("a-1_b.c~"), "a-1_b.c~");
        assert_eq!(encode_path_segment("a/b c?ä"), "a%2Fb%20c%3F%C3%A4");
    }
}
