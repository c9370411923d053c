//! Control characters of the input, escaped before they reach a terminal.

/// `text` with its control characters escaped (`\u{1b}`, `\r`, `\t`, …;
/// newlines too), so that a message echoing a file name, a key or a joint
/// name from the input cannot move the cursor or recolour the terminal.
pub fn escaped(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        if c.is_control() {
            out.extend(c.escape_default());
        } else {
            out.push(c);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    #[test]
    fn escaped_turns_control_characters_into_escapes() {
        assert_eq!(super::escaped("a\u{1b}[31mb\r\tc"), "a\\u{1b}[31mb\\r\\tc");
        assert_eq!(super::escaped("joint1 ✓"), "joint1 ✓");
    }
}
