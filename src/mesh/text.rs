//! Line and token scanning shared by the text readers, with line numbers.

use std::str::FromStr;

use super::error::{ParseError, ReadErrorKind};

/// Lines of a byte buffer, numbered from 1, without their `\n` / `\r\n`.
pub struct Lines<'a> {
    rest: &'a [u8],
    number: usize,
}

impl<'a> Lines<'a> {
    pub fn new(bytes: &'a [u8]) -> Self {
        Self {
            rest: bytes,
            number: 0,
        }
    }

    /// The bytes not yet returned.
    pub fn remaining(&self) -> &'a [u8] {
        self.rest
    }

    /// The number of the last line returned (0 before the first).
    pub fn number(&self) -> usize {
        self.number
    }

    /// The next line that is not blank once `#` comments are stripped.
    pub fn next_statement(&mut self) -> Option<(usize, &'a [u8])> {
        self.find(|(_, line)| !strip_comment(line).trim_ascii().is_empty())
            .map(|(n, line)| (n, strip_comment(line)))
    }
}

impl<'a> Iterator for Lines<'a> {
    type Item = (usize, &'a [u8]);

    fn next(&mut self) -> Option<Self::Item> {
        if self.rest.is_empty() {
            return None;
        }
        let end = self
            .rest
            .iter()
            .position(|&b| b == b'\n')
            .unwrap_or(self.rest.len());
        let mut line = &self.rest[..end];
        self.rest = self.rest.get(end + 1..).unwrap_or_default();
        if let [head @ .., b'\r'] = line {
            line = head;
        }
        self.number += 1;
        Some((self.number, line))
    }
}

/// Whitespace-separated tokens across lines, with the line of each.
pub struct TokenStream<'a> {
    lines: Lines<'a>,
    rest: &'a [u8],
    line: usize,
}

impl<'a> TokenStream<'a> {
    /// Tokens of `bytes`, whose first line is line `first_line + 1` of the file.
    pub fn new(bytes: &'a [u8], first_line: usize) -> Self {
        Self {
            lines: Lines::new(bytes),
            rest: &[],
            line: first_line,
        }
    }

    /// The next token, or None at the end.
    pub fn next_token(&mut self) -> Option<&'a [u8]> {
        loop {
            let start = self.rest.iter().position(|b| !b.is_ascii_whitespace());
            if let Some(start) = start {
                let rest = &self.rest[start..];
                let end = rest
                    .iter()
                    .position(|b| b.is_ascii_whitespace())
                    .unwrap_or(rest.len());
                self.rest = &rest[end..];
                return Some(&rest[..end]);
            }
            let (_, content) = self.lines.next()?;
            self.line += 1;
            self.rest = content;
        }
    }

    /// Drops the rest of the current line.
    pub fn skip_line(&mut self) {
        self.rest = &[];
    }

    /// The line of the last token returned.
    pub fn line(&self) -> usize {
        self.line
    }
}

/// The line up to a `#` comment.
pub fn strip_comment(line: &[u8]) -> &[u8] {
    line.iter()
        .position(|&b| b == b'#')
        .map_or(line, |i| &line[..i])
}

/// Whitespace-separated tokens of a line.
pub fn tokens(line: &[u8]) -> impl Iterator<Item = &[u8]> {
    line.split(|b| b.is_ascii_whitespace())
        .filter(|t| !t.is_empty())
}

/// Parses a token as a number of type `T` (f64 or an integer type).
pub fn parse<T: FromStr>(token: &[u8], line: usize) -> Result<T, ParseError> {
    std::str::from_utf8(token)
        .ok()
        .and_then(|s| s.parse().ok())
        .ok_or_else(|| ParseError::at_line(line, malformed(token)))
}

/// The error for a token that is not a number.
pub fn malformed(token: &[u8]) -> ReadErrorKind {
    ReadErrorKind::MalformedNumber {
        token: shown(token),
    }
}

/// A token of the file as it may be shown in a message: its first 40
/// characters (invalid UTF-8 replaced), with control characters escaped,
/// so that a file's bytes never reach the terminal raw (an escape
/// sequence in a mesh file must not recolour or retitle it).
pub fn shown(token: &[u8]) -> String {
    let mut out = String::new();
    for c in String::from_utf8_lossy(token).chars().take(40) {
        if c.is_control() {
            out.extend(c.escape_default());
        } else {
            out.push(c);
        }
    }
    out
}

/// Fails when `count` elements of `tokens_each` tokens cannot fit in
/// `available` bytes of text (a token and its separator take two bytes at
/// least). Called on header counts before anything is allocated.
pub fn check_text_capacity(
    element: &str,
    count: u64,
    tokens_each: u64,
    available: usize,
) -> Result<(), ReadErrorKind> {
    let capacity = (available as u64).div_ceil(2) / tokens_each.max(1);
    if count > capacity {
        return Err(ReadErrorKind::CountTooLarge {
            element: element.to_string(),
            count,
            available_bytes: available as u64,
            capacity,
        });
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lines_are_numbered_and_stripped() {
        let mut lines = Lines::new(b"a\r\n\n# c\nb # d\n");
        assert_eq!(lines.next_statement(), Some((1, &b"a"[..])));
        assert_eq!(lines.next_statement(), Some((4, &b"b "[..])));
        assert_eq!(lines.next_statement(), None);
    }

    #[test]
    fn token_streams_cross_lines_and_count_them() {
        let mut s = TokenStream::new(b"a b\r\n\n c\nd e\n", 10);
        assert_eq!((s.next_token(), s.line()), (Some(&b"a"[..]), 11));
        assert_eq!((s.next_token(), s.line()), (Some(&b"b"[..]), 11));
        assert_eq!((s.next_token(), s.line()), (Some(&b"c"[..]), 13));
        s.next_token();
        s.skip_line();
        assert_eq!(s.next_token(), None);
    }

    #[test]
    fn tokens_split_on_any_whitespace() {
        let t: Vec<_> = tokens(b" 1\t2  3 ").collect();
        assert_eq!(t, [&b"1"[..], b"2", b"3"]);
    }

    #[test]
    fn malformed_numbers_name_the_token() {
        let err = parse::<f64>(b"1.2.3", 7).unwrap_err();
        assert!(
            matches!(err.kind, ReadErrorKind::MalformedNumber { ref token } if token == "1.2.3")
        );
        assert_eq!(err.location, Some(super::super::Location::Line(7)));
    }

    #[test]
    fn capacity_counts_two_bytes_per_token() {
        assert!(check_text_capacity("vertices", 1, 3, 5).is_ok()); // "0 0 0"
        assert!(check_text_capacity("vertices", 2, 3, 10).is_err());
    }
}
