//! Text from a file shown on a terminal: which characters a terminal would act on, and a
//! message with them written out, so a name never recolours, clears or reorders the screen.

/// A character a terminal acts on instead of showing: a control character other than the
/// newline (an ANSI escape, a NUL, a carriage return) or a bidirectional override or isolate.
pub fn acts_on_terminal(c: char) -> bool {
    (c.is_control() && c != '\n')
        || ('\u{202a}'..='\u{202e}').contains(&c)
        || ('\u{2066}'..='\u{2069}').contains(&c)
}

/// `message` with every character a terminal acts on written as `\u{…}`.
pub fn for_terminal(message: &str) -> String {
    if !message.chars().any(acts_on_terminal) {
        return message.to_owned();
    }
    message
        .chars()
        .map(|c| {
            if acts_on_terminal(c) {
                format!("\\u{{{:x}}}", u32::from(c))
            } else {
                c.to_string()
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn escapes_what_a_terminal_acts_on_and_keeps_the_rest() {
        assert_eq!(for_terminal("t\u{1b}[31mred\n"), "t\\u{1b}[31mred\n");
        assert_eq!(for_terminal("a\u{202e}b\0c"), "a\\u{202e}b\\u{0}c");
        assert_eq!(for_terminal("plain: ümlaut, 22.5°"), "plain: ümlaut, 22.5°");
        assert!(!acts_on_terminal('\n') && acts_on_terminal('\r') && acts_on_terminal('\u{2067}'));
    }
}
