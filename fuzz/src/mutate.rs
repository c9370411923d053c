//! A small deterministic mutator for text inputs (TOML, JSON, URDF XML, CSV).
//!
//! Every mutation is a function of the input and a seeded [`Rng`]: the same
//! seed gives the same bytes on every machine. The operators aim at the bugs
//! input files cause: hostile numbers (`1e308`, `-1`, `0`, `NaN`, `1e-300`,
//! `9.2e18`, huge counts), numbers scaled by powers of ten, empty or
//! control-character strings, deleted, duplicated or swapped lines (keys and
//! table entries), truncation and, rarely, raw byte flips.

/// SplitMix64: small, fast, and good enough to drive a mutator.
#[derive(Debug, Clone)]
pub struct Rng(u64);

impl Rng {
    /// A generator from a seed.
    pub fn new(seed: u64) -> Self {
        Rng(seed)
    }

    /// A generator for case `index` of a run seeded with `seed` (independent of
    /// the other cases, so a case can be replayed alone).
    pub fn for_case(seed: u64, index: u64) -> Self {
        let mut r = Rng(seed ^ index.wrapping_mul(0xD1B5_4A32_D192_ED03));
        r.next_u64();
        r
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in `0..n` (`n > 0`; 0 for `n == 0`).
    pub fn below(&mut self, n: usize) -> usize {
        if n == 0 {
            0
        } else {
            (self.next_u64() % n as u64) as usize
        }
    }

    /// True with probability `p`.
    pub fn chance(&mut self, p: f64) -> bool {
        ((self.next_u64() >> 11) as f64 / (1u64 << 53) as f64) < p
    }

    /// One element of a non-empty slice.
    pub fn pick<'a, T>(&mut self, items: &'a [T]) -> &'a T {
        &items[self.below(items.len())]
    }
}

/// Numbers that break parsers and solvers: extremes, signs, zeros, non-finite
/// spellings, integer limits and counts that scale an allocation.
pub const HOSTILE_NUMBERS: &[&str] = &[
    "1e308",
    "-1e308",
    "1.7976931348623157e308",
    "1e400",
    "-1",
    "0",
    "-0.0",
    "0.0",
    "nan",
    "NaN",
    "inf",
    "-inf",
    "1e-300",
    "5e-324",
    "-1e-300",
    "9.2e18",
    "9223372036854775807",
    "-9223372036854775808",
    "18446744073709551615",
    "4294967296",
    "2147483648",
    "1e9",
    "1e20",
    "1e12",
    "1e6",
    "100000000",
    "1000000",
    "65536",
    "1",
    "2",
    "3",
    "0.5",
    "-0.5",
    "1e-9",
    "1e-15",
    "3.14159",
    "-3.14159",
    "6.283185307179586",
    "1e-3",
];

/// Strings for string values: empty, blank, control characters, bidi
/// overrides, path tricks, very long.
const HOSTILE_STRINGS: &[&str] = &[
    "",
    " ",
    "\\u0000",
    "\\u001b[31m",
    "\\t\\n",
    "\u{202e}rtl",
    "..",
    "/dev/zero",
    "/",
    "a/../../b",
    "joint1",
    "link1",
    "ee",
    "base",
];

/// Raw control characters inserted into the text.
const CONTROL: &[&str] = &["\0", "\x1b", "\x7f", "\r", "\x08", "\u{202e}", "\u{feff}"];

/// Byte ranges of the number tokens of `text` (an optional sign, digits, a
/// fraction and an exponent; not part of an identifier).
pub fn number_spans(text: &[u8]) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    let mut i = 0;
    let ident = |b: u8| b.is_ascii_alphanumeric() || b == b'_';
    while i < text.len() {
        let start = i;
        let prev_ident = start > 0 && ident(text[start - 1]);
        let mut j = i;
        if j < text.len() && (text[j] == b'-' || text[j] == b'+') {
            j += 1;
        }
        let digits_start = j;
        while j < text.len() && text[j].is_ascii_digit() {
            j += 1;
        }
        if j == digits_start || prev_ident {
            i = start + 1;
            // Skip the rest of an identifier (or of digits glued to one).
            if ident(text[start]) {
                while i < text.len() && ident(text[i]) {
                    i += 1;
                }
            }
            continue;
        }
        if j < text.len() && text[j] == b'.' {
            j += 1;
            while j < text.len() && text[j].is_ascii_digit() {
                j += 1;
            }
        }
        if j < text.len() && (text[j] == b'e' || text[j] == b'E') {
            let mut k = j + 1;
            if k < text.len() && (text[k] == b'-' || text[k] == b'+') {
                k += 1;
            }
            let ks = k;
            while k < text.len() && text[k].is_ascii_digit() {
                k += 1;
            }
            if k > ks {
                j = k;
            }
        }
        if j < text.len() && ident(text[j]) {
            // Part of an identifier such as `2kg`: not a number.
            i = j;
            while i < text.len() && ident(text[i]) {
                i += 1;
            }
            continue;
        }
        out.push((start, j));
        i = j;
    }
    out
}

/// Byte ranges of the contents of double-quoted strings (no escapes handled).
fn string_spans(text: &[u8]) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    let mut open: Option<usize> = None;
    for (i, &b) in text.iter().enumerate() {
        if b == b'\n' {
            open = None;
        } else if b == b'"' {
            match open {
                None => open = Some(i + 1),
                Some(s) => {
                    out.push((s, i));
                    open = None;
                }
            }
        }
    }
    out
}

/// Byte ranges of the lines of `text`, each with its newline.
fn line_spans(text: &[u8]) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    let mut s = 0;
    for (i, &b) in text.iter().enumerate() {
        if b == b'\n' {
            out.push((s, i + 1));
            s = i + 1;
        }
    }
    if s < text.len() {
        out.push((s, text.len()));
    }
    out
}

fn splice(text: &[u8], (a, b): (usize, usize), with: &[u8]) -> Vec<u8> {
    let mut out = Vec::with_capacity(text.len() + with.len());
    out.extend_from_slice(&text[..a]);
    out.extend_from_slice(with);
    out.extend_from_slice(&text[b..]);
    out
}

/// The mutation operators.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Op {
    /// A number token becomes one of [`HOSTILE_NUMBERS`].
    HostileNumber,
    /// A number token times 10^k, k in -12..=12 (or negated).
    ScaleNumber,
    /// A string's contents become a hostile string.
    HostileString,
    /// A raw control character inserted somewhere.
    Control,
    /// A line deleted.
    DeleteLine,
    /// A line duplicated (a duplicate key or table entry).
    DuplicateLine,
    /// Two lines swapped.
    SwapLines,
    /// The text cut at a random place.
    Truncate,
    /// A random byte set to a random value (may break UTF-8).
    ByteFlip,
}

const OPS: &[(Op, u32)] = &[
    (Op::HostileNumber, 40),
    (Op::ScaleNumber, 20),
    (Op::HostileString, 6),
    (Op::Control, 3),
    (Op::DeleteLine, 10),
    (Op::DuplicateLine, 8),
    (Op::SwapLines, 4),
    (Op::Truncate, 2),
    (Op::ByteFlip, 2),
];

fn pick_op(rng: &mut Rng) -> Op {
    let total: u32 = OPS.iter().map(|(_, w)| w).sum();
    let mut x = rng.below(total as usize) as u32;
    for (op, w) in OPS {
        if x < *w {
            return *op;
        }
        x -= w;
    }
    Op::HostileNumber
}

/// Apply one operator; `None` if it does not apply (no number, no line, ...).
pub fn apply(op: Op, text: &[u8], rng: &mut Rng) -> Option<Vec<u8>> {
    match op {
        Op::HostileNumber => {
            let spans = number_spans(text);
            let sp = *rng.pick(non_empty(&spans)?);
            Some(splice(text, sp, rng.pick(HOSTILE_NUMBERS).as_bytes()))
        }
        Op::ScaleNumber => {
            let spans = number_spans(text);
            let sp = *rng.pick(non_empty(&spans)?);
            let v: f64 = std::str::from_utf8(&text[sp.0..sp.1]).ok()?.parse().ok()?;
            let k = rng.below(25) as i32 - 12;
            let mut w = if v == 0.0 {
                10f64.powi(k)
            } else {
                v * 10f64.powi(k)
            };
            if rng.chance(0.2) {
                w = -w;
            }
            let is_int = !text[sp.0..sp.1]
                .iter()
                .any(|b| matches!(b, b'.' | b'e' | b'E'));
            let s = if is_int && w.abs() < 9e18 {
                format!("{}", w.round() as i64)
            } else {
                format!("{w:e}")
            };
            Some(splice(text, sp, s.as_bytes()))
        }
        Op::HostileString => {
            let spans = string_spans(text);
            let sp = *rng.pick(non_empty(&spans)?);
            let s = if rng.chance(0.1) {
                "x".repeat(5000)
            } else {
                rng.pick(HOSTILE_STRINGS).to_string()
            };
            Some(splice(text, sp, s.as_bytes()))
        }
        Op::Control => {
            let at = char_boundary(text, rng.below(text.len() + 1));
            Some(splice(text, (at, at), rng.pick(CONTROL).as_bytes()))
        }
        Op::DeleteLine => {
            let lines = line_spans(text);
            let sp = *rng.pick(non_empty(&lines)?);
            Some(splice(text, sp, b""))
        }
        Op::DuplicateLine => {
            let lines = line_spans(text);
            let sp = *rng.pick(non_empty(&lines)?);
            let mut line = text[sp.0..sp.1].to_vec();
            if !line.ends_with(b"\n") {
                line.insert(0, b'\n');
            }
            let times = if rng.chance(0.1) { 50 } else { 1 };
            let rep = line.repeat(times);
            Some(splice(text, (sp.1, sp.1), &rep))
        }
        Op::SwapLines => {
            let lines = line_spans(text);
            if lines.len() < 2 {
                return None;
            }
            let i = rng.below(lines.len() - 1);
            let (a, b) = (lines[i], lines[i + 1]);
            let mut out = text[..a.0].to_vec();
            out.extend_from_slice(&text[b.0..b.1]);
            if !text[b.0..b.1].ends_with(b"\n") {
                out.push(b'\n');
            }
            out.extend_from_slice(&text[a.0..a.1]);
            out.extend_from_slice(&text[b.1..]);
            Some(out)
        }
        Op::Truncate => {
            if text.is_empty() {
                return None;
            }
            let at = char_boundary(text, rng.below(text.len()));
            Some(text[..at].to_vec())
        }
        Op::ByteFlip => {
            if text.is_empty() {
                return None;
            }
            let mut out = text.to_vec();
            let i = rng.below(out.len());
            out[i] = rng.next_u64() as u8;
            Some(out)
        }
    }
}

fn non_empty<T>(v: &[T]) -> Option<&[T]> {
    (!v.is_empty()).then_some(v)
}

fn char_boundary(text: &[u8], mut at: usize) -> usize {
    while at < text.len() && (text[at] & 0xC0) == 0x80 {
        at += 1;
    }
    at.min(text.len())
}

/// 1 to 3 operators applied in turn (mostly one, so that most cases keep all
/// but one value valid and reach deep into the program).
pub fn mutate(text: &[u8], rng: &mut Rng) -> Vec<u8> {
    let n = match rng.below(10) {
        0..=5 => 1,
        6..=8 => 2,
        _ => 3,
    };
    let mut cur = text.to_vec();
    let mut applied = 0;
    for _ in 0..n * 4 {
        if applied == n {
            break;
        }
        if let Some(next) = apply(pick_op(rng), &cur, rng) {
            cur = next;
            applied += 1;
        }
    }
    cur
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_numbers_not_identifiers() {
        let t = b"joint2 = -1.5e3, x = [0.0, 7]\nlink_1 = 2kg";
        let s: Vec<&str> = number_spans(t)
            .into_iter()
            .map(|(a, b)| std::str::from_utf8(&t[a..b]).unwrap())
            .collect();
        assert_eq!(s, ["-1.5e3", "0.0", "7"]);
    }

    #[test]
    fn deterministic() {
        let t = b"a = 1.0\nb = \"x\"\nc = [1, 2, 3]\n";
        let a: Vec<Vec<u8>> = (0..50)
            .map(|i| mutate(t, &mut Rng::for_case(7, i)))
            .collect();
        let b: Vec<Vec<u8>> = (0..50)
            .map(|i| mutate(t, &mut Rng::for_case(7, i)))
            .collect();
        assert_eq!(a, b);
        assert!(a.iter().filter(|m| m.as_slice() != t).count() > 40);
    }
}
