//! What a link or file had changed, said in a few short lines: a hostile payload can name
//! thousands of unknown keys or clamp hundreds of fields, and its notice must still fit a
//! toast.

use crate::settings::grouped;
use crate::settings::shorten;

/// Most lines a list of changes is summarised to.
pub const MAX_NOTICES: usize = 6;
/// Longest line, characters; a longer one is cut with an ellipsis.
pub const MAX_NOTICE_CHARS: usize = 240;
/// Unknown keys named before the rest are only counted.
const NAMED_UNKNOWN: usize = 3;

/// `changes` in at most [`MAX_NOTICES`] lines of at most [`MAX_NOTICE_CHARS`] characters:
/// the first ones as they are, then how many more there were.
pub fn summarise(changes: Vec<String>) -> Vec<String> {
    let total = changes.len();
    let kept = if total > MAX_NOTICES {
        MAX_NOTICES - 1
    } else {
        total
    };
    let mut out: Vec<String> = changes.into_iter().take(kept).map(cut).collect();
    if total > kept {
        out.push(format!(
            "…and {} more changes.",
            grouped((total - kept) as u64)
        ));
    }
    out
}

/// Keys a link or file named that this version does not know, said in two lines at most.
#[derive(Debug, Default)]
pub struct Unknown {
    named: Vec<String>,
    more: usize,
}

impl Unknown {
    /// Notes `key` (written as the file has it, `params.x` for a section's field).
    pub fn add(&mut self, key: &str) {
        if self.named.len() < NAMED_UNKNOWN {
            self.named.push(format!("\"{}\"", shorten(key)));
        } else {
            self.more += 1;
        }
    }

    /// The lines that say what was ignored.
    pub fn lines(self) -> Vec<String> {
        let mut out = Vec::new();
        match self.named.as_slice() {
            [] => {}
            [one] => out.push(format!("Ignored {one}: this version does not know it.")),
            [rest @ .., last] => out.push(format!(
                "Ignored {} and {last}: this version does not know them.",
                rest.join(", ")
            )),
        }
        match self.more {
            0 => {}
            1 => out.push("Ignored 1 more unknown key.".into()),
            n => out.push(format!("Ignored {} more unknown keys.", grouped(n as u64))),
        }
        out
    }
}

fn cut(line: String) -> String {
    if line.chars().count() <= MAX_NOTICE_CHARS {
        return line;
    }
    let mut short: String = line.chars().take(MAX_NOTICE_CHARS - 1).collect();
    short.push('…');
    short
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn thousands_of_changes_become_a_few_short_lines() {
        let mut unknown = Unknown::default();
        for k in 0..5_169 {
            unknown.add(&format!("key{k}"));
        }
        let lines = unknown.lines();
        assert_eq!(
            lines,
            [
                "Ignored \"key0\", \"key1\" and \"key2\": this version does not know them.",
                "Ignored 5 166 more unknown keys."
            ]
        );
        let many: Vec<String> = (0..500)
            .map(|i| format!("{i}: {}", "x".repeat(i)))
            .collect();
        let short = summarise(many);
        assert_eq!(short.len(), MAX_NOTICES);
        assert!(short.iter().all(|l| l.chars().count() <= MAX_NOTICE_CHARS));
        assert_eq!(short[MAX_NOTICES - 1], "…and 495 more changes.");
        let long = summarise(vec!["y".repeat(100_000)]);
        assert_eq!(long[0].chars().count(), MAX_NOTICE_CHARS);
        assert!(long[0].ends_with('…'));
        assert_eq!(summarise(vec!["a".into(), "b".into()]), ["a", "b"]);
    }
}
