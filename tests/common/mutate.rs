//! Mutations of mesh files for the fuzz and hostile-input tests: numbers
//! replaced, seeds spliced, lines edited, binary words overwritten,
//! bytes flipped, files truncated and header counts changed.

use super::Rng;

/// Number tokens that readers must refuse or take.
pub const NUMBERS: [&str; 14] = [
    "nan",
    "inf",
    "-inf",
    "1e309",
    "-0",
    "-1",
    "4294967295",
    "4294967296",
    "18446744073709551616",
    "0x10",
    "3.",
    ".5e-400",
    "1e-320",
    "99999999999",
];

/// A mutated copy of `bytes` (`other` is a second seed to splice with).
pub fn mutate(bytes: &[u8], other: &[u8], rng: &mut Rng) -> (String, Vec<u8>) {
    match rng.below(5) {
        0 => replace_number(bytes, rng),
        1 => {
            let (a, b) = (rng.below(bytes.len() + 1), rng.below(other.len() + 1));
            let mut out = bytes[..a].to_vec();
            out.extend_from_slice(&other[b..]);
            (format!("splice at {a} / {b}"), out)
        }
        2 | 3 => edit_line(bytes, rng),
        _ => {
            let mut out = bytes.to_vec();
            let at = rng.below(out.len().saturating_sub(3));
            let word: [u8; 4] = [u32::MAX, 0, 0x7fc0_0000, 0x8000_0000][rng.below(4)].to_le_bytes();
            let end = (at + 4).min(out.len());
            out[at..end].copy_from_slice(&word[..end - at]);
            (format!("word at {at}"), out)
        }
    }
}

/// The `k`-th run of ASCII digits replaced by one of [`NUMBERS`].
pub fn replace_number(bytes: &[u8], rng: &mut Rng) -> (String, Vec<u8>) {
    let starts: Vec<usize> = (0..bytes.len())
        .filter(|&i| bytes[i].is_ascii_digit() && (i == 0 || !bytes[i - 1].is_ascii_digit()))
        .collect();
    if starts.is_empty() {
        return ("unchanged".into(), bytes.to_vec());
    }
    let at = starts[rng.below(starts.len())];
    let end = (at..bytes.len())
        .find(|&i| !bytes[i].is_ascii_digit())
        .unwrap_or(bytes.len());
    let number = NUMBERS[rng.below(NUMBERS.len())];
    let mut out = bytes[..at].to_vec();
    out.extend_from_slice(number.as_bytes());
    out.extend_from_slice(&bytes[end..]);
    (format!("number at {at} -> {number}"), out)
}

/// A line deleted, doubled or swapped with another.
pub fn edit_line(bytes: &[u8], rng: &mut Rng) -> (String, Vec<u8>) {
    let mut lines: Vec<&[u8]> = bytes.split_inclusive(|&b| b == b'\n').collect();
    if lines.is_empty() {
        return ("unchanged".into(), bytes.to_vec());
    }
    let (i, j) = (rng.below(lines.len()), rng.below(lines.len()));
    let what = match rng.below(3) {
        0 => {
            lines.remove(i);
            format!("line {i} deleted")
        }
        1 => {
            lines.insert(i, lines[i]);
            format!("line {i} doubled")
        }
        _ => {
            lines.swap(i, j);
            format!("lines {i} and {j} swapped")
        }
    };
    (what, lines.concat())
}

/// One to eight random bytes replaced by random values.
pub fn flip_bytes(bytes: &[u8], rng: &mut Rng) -> (String, Vec<u8>) {
    let mut out = bytes.to_vec();
    let n = 1 + rng.below(8);
    for _ in 0..n {
        if !out.is_empty() {
            let at = rng.below(out.len());
            out[at] = rng.next() as u8;
        }
    }
    (format!("{n} bytes flipped"), out)
}

/// The file cut at a random length.
pub fn truncate(bytes: &[u8], rng: &mut Rng) -> (String, Vec<u8>) {
    let at = rng.below(bytes.len());
    (format!("truncated at {at}"), bytes[..at].to_vec())
}

/// The first number of the first line holding one (an OFF count line, a
/// PLY `element` line, the first OBJ vertex) replaced by a count that
/// is too large, zero or negative; in a binary STL, the triangle count.
pub fn header_count(bytes: &[u8], rng: &mut Rng) -> (String, Vec<u8>) {
    let counts = ["0", "1", "-3", "4294967295", "999999999999", "7"];
    let count = counts[rng.below(counts.len())];
    if bytes.len() >= 84 && !bytes.starts_with(b"solid") && !bytes.is_ascii() {
        let mut out = bytes.to_vec();
        let value: u32 = count.parse::<i64>().map_or(u32::MAX, |c| c as u32);
        out[80..84].copy_from_slice(&value.to_le_bytes());
        return (format!("STL count -> {count}"), out);
    }
    let Some(at) = bytes.iter().position(u8::is_ascii_digit) else {
        return ("unchanged".into(), bytes.to_vec());
    };
    let end = (at..bytes.len())
        .find(|&i| !bytes[i].is_ascii_digit())
        .unwrap_or(bytes.len());
    let mut out = bytes[..at].to_vec();
    out.extend_from_slice(count.as_bytes());
    out.extend_from_slice(&bytes[end..]);
    (format!("first count -> {count}"), out)
}

/// Coordinates far from the others: one of the file's numbers replaced by
/// an outlier (text formats), or a binary word by a huge float.
pub fn extreme_coordinate(bytes: &[u8], rng: &mut Rng) -> (String, Vec<u8>) {
    let extremes = [
        "1e30", "-1e30", "-6e37", "1e155", "1e99", "1e12", "1e-300", "5e-324",
    ];
    let value = extremes[rng.below(extremes.len())];
    if !bytes.is_ascii() {
        let mut out = bytes.to_vec();
        let at = rng.below(out.len().saturating_sub(4));
        let word = (value.parse::<f64>().unwrap() as f32).to_le_bytes();
        let end = (at + 4).min(out.len());
        out[at..end].copy_from_slice(&word[..end - at]);
        return (format!("float {value} at {at}"), out);
    }
    let starts: Vec<usize> = (0..bytes.len())
        .filter(|&i| bytes[i].is_ascii_digit() && (i == 0 || bytes[i - 1].is_ascii_whitespace()))
        .collect();
    if starts.is_empty() {
        return ("unchanged".into(), bytes.to_vec());
    }
    let at = starts[rng.below(starts.len())];
    let end = (at..bytes.len())
        .find(|&i| bytes[i].is_ascii_whitespace())
        .unwrap_or(bytes.len());
    let mut out = bytes[..at].to_vec();
    out.extend_from_slice(value.as_bytes());
    out.extend_from_slice(&bytes[end..]);
    (format!("coordinate at {at} -> {value}"), out)
}
