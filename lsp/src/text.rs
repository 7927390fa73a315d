//! Positions and names as the protocol has them: LSP positions count
//! UTF-16 code units within a line (the protocol's default encoding), the
//! compiler's spans bytes; documents are `file://` URIs, the compiler's
//! files paths.

use lsp_types::{Position, Range, Uri};
use std::str::FromStr;

/// The LSP position of byte `offset` in `text`.
pub fn position(text: &str, offset: usize) -> Position {
    let offset = floor_char_boundary(text, offset.min(text.len()));
    let line_start = text[..offset].rfind('\n').map_or(0, |i| i + 1);
    let line = text[..line_start].matches('\n').count() as u32;
    let character = text[line_start..offset].encode_utf16().count() as u32;
    Position { line, character }
}

/// The byte offset of an LSP position (clamped to its line and the text).
pub fn offset(text: &str, pos: Position) -> usize {
    let mut line_start = 0;
    for _ in 0..pos.line {
        match text[line_start..].find('\n') {
            Some(i) => line_start += i + 1,
            None => return text.len(),
        }
    }
    let line_end = text[line_start..]
        .find('\n')
        .map_or(text.len(), |i| line_start + i);
    let mut units = 0u32;
    for (i, c) in text[line_start..line_end].char_indices() {
        if units >= pos.character {
            return line_start + i;
        }
        units += c.len_utf16() as u32;
    }
    line_end
}

/// Where the lines of a text start, so many positions in it cost a
/// binary search each rather than a count from the start (a document's
/// diagnostics would otherwise cost their number times its length).
pub struct LineIndex {
    starts: Vec<usize>,
}

impl LineIndex {
    pub fn new(text: &str) -> LineIndex {
        let mut starts = vec![0];
        starts.extend(text.match_indices('\n').map(|(i, _)| i + 1));
        LineIndex { starts }
    }

    /// [`position`] of byte `offset` in `text` (the text indexed).
    pub fn position(&self, text: &str, offset: usize) -> Position {
        let offset = floor_char_boundary(text, offset.min(text.len()));
        let line = self.starts.partition_point(|s| *s <= offset) - 1;
        let start = self.starts[line];
        let character = text[start..offset].encode_utf16().count() as u32;
        Position {
            line: line as u32,
            character,
        }
    }

    /// [`range`] of `start..end` in `text` (the text indexed).
    pub fn range(&self, text: &str, start: usize, end: usize) -> Range {
        Range {
            start: self.position(text, start),
            end: self.position(text, end.max(start)),
        }
    }
}

pub fn range(text: &str, start: usize, end: usize) -> Range {
    Range {
        start: position(text, start),
        end: position(text, end.max(start)),
    }
}

fn floor_char_boundary(text: &str, mut i: usize) -> usize {
    while !text.is_char_boundary(i) {
        i -= 1;
    }
    i
}

/// The path of a `file://` URI (percent-decoded); `None` for other schemes.
pub fn uri_to_path(uri: &Uri) -> Option<String> {
    let rest = uri.as_str().strip_prefix("file://")?;
    // `file://host/path` names a host; only the local form is supported.
    let path = rest.strip_prefix("localhost").unwrap_or(rest);
    if !path.starts_with('/') {
        return None;
    }
    let bytes = path.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%' && i + 2 < bytes.len() {
            if let Ok(b) = u8::from_str_radix(&path[i + 1..i + 3], 16) {
                out.push(b);
                i += 3;
                continue;
            }
        }
        out.push(bytes[i]);
        i += 1;
    }
    String::from_utf8(out).ok()
}

/// The `file://` URI of an absolute path (`None` for a relative one,
/// which no file URI can name).
pub fn path_to_uri(path: &str) -> Option<Uri> {
    if !path.starts_with('/') {
        return None;
    }
    let mut s = String::from("file://");
    for b in path.bytes() {
        if b.is_ascii_alphanumeric() || b"/-._~".contains(&b) {
            s.push(b as char);
        } else {
            s.push_str(&format!("%{b:02X}"));
        }
    }
    Uri::from_str(&s).ok()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn positions_count_utf16_units_and_round_trip() {
        let text = "a\n\u{e9}x = 1;\n\u{1F600}y\n";
        assert_eq!(position(text, 0), Position::new(0, 0));
        let x = text.find('x').unwrap();
        assert_eq!(position(text, x), Position::new(1, 1));
        let y = text.find('y').unwrap();
        assert_eq!(position(text, y), Position::new(2, 2));
        for at in [0, x, y, text.len()] {
            assert_eq!(offset(text, position(text, at)), at);
        }
        let index = LineIndex::new(text);
        for at in 0..=text.len() {
            if text.is_char_boundary(at) {
                assert_eq!(index.position(text, at), position(text, at), "{at}");
            }
        }
        // Past the end of a line: the line's end.
        assert_eq!(offset(text, Position::new(0, 40)), 1);
        assert_eq!(offset(text, Position::new(9, 0)), text.len());
    }

    #[test]
    fn uris_round_trip_with_escapes() {
        let p = "/tmp/my shaders/w\u{f6}od.sl";
        let uri = path_to_uri(p).unwrap();
        assert_eq!(uri.as_str(), "file:///tmp/my%20shaders/w%C3%B6od.sl");
        assert_eq!(uri_to_path(&uri).unwrap(), p);
        assert!(uri_to_path(&Uri::from_str("untitled:Untitled-1").unwrap()).is_none());
        assert!(
            path_to_uri("inc/h.h").is_none(),
            "a relative path has no file URI"
        );
    }
}
