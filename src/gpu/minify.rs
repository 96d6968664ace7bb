//! WGSL as the binary embeds it: without comments, indentation, blank lines and the spaces
//! no token needs, over a third smaller and still one source line per line, so a compiler
//! message's quoted line still reads. `build.rs` runs it over `shaders/` and includes this file as its
//! own module, so it uses nothing from the crate. WGSL has no string literals: every `//`
//! and `/*` outside a comment starts one.

/// `source` without its comments (line comments and nested block comments) and without the
/// whitespace no token needs.
pub fn minify(source: &str) -> String {
    let mut out = String::with_capacity(source.len());
    let mut line = String::new();
    let mut chars = source.chars().peekable();
    // Block comments nest in WGSL.
    let mut depth = 0usize;
    while let Some(c) = chars.next() {
        if depth > 0 {
            match (c, chars.peek()) {
                ('*', Some('/')) => {
                    chars.next();
                    depth -= 1;
                    // A comment between two tokens still separates them.
                    if depth == 0 {
                        space(&mut line);
                    }
                }
                ('/', Some('*')) => {
                    chars.next();
                    depth += 1;
                }
                _ => {}
            }
            continue;
        }
        match (c, chars.peek()) {
            ('/', Some('/')) => while chars.next_if(|&c| c != '\n').is_some() {},
            ('/', Some('*')) => {
                chars.next();
                depth = 1;
            }
            ('\n', _) => end_line(&mut out, &mut line),
            (c, _) if c.is_whitespace() => space(&mut line),
            (c, _) => line.push(c),
        }
    }
    end_line(&mut out, &mut line);
    out
}

fn space(line: &mut String) {
    if !line.is_empty() && !line.ends_with(' ') {
        line.push(' ');
    }
}

/// A space stays only between two word characters (`let x`) or two operator characters,
/// which could otherwise join into another token (`a - -b`, `x / *p`, `a & &b`).
fn needed(before: char, after: char) -> bool {
    let word = |c: char| c.is_alphanumeric() || c == '_';
    let operator = |c: char| "+-*/%&|^<>=!".contains(c);
    (word(before) && word(after)) || (operator(before) && operator(after))
}

fn end_line(out: &mut String, line: &mut String) {
    let chars: Vec<char> = line.trim().chars().collect();
    if !chars.is_empty() {
        for (k, &c) in chars.iter().enumerate() {
            if c != ' ' || needed(chars[k - 1], chars[k + 1]) {
                out.push(c);
            }
        }
        out.push('\n');
    }
    line.clear();
}

#[cfg(test)]
mod tests {
    use super::minify;

    #[test]
    fn comments_and_spare_whitespace_go_and_tokens_stay_apart() {
        let wgsl = "// header\n\n  fn   f(a: f32) -> f32 {   // why\n\t\treturn a/*x*/*/* a /* nested */ b // c */2.0;\r\n  }\n/* end";
        assert_eq!(minify(wgsl), "fn f(a:f32)->f32{\nreturn a*2.0;\n}\n");
    }

    #[test]
    fn division_is_not_a_comment() {
        assert_eq!(
            minify("let x = a / b;\nlet y = a /b;"),
            "let x=a/b;\nlet y=a/b;\n"
        );
    }

    #[test]
    fn operators_that_would_join_keep_their_space() {
        assert_eq!(minify("x = a - -b / *p & &q;"), "x=a- -b/ *p& &q;\n");
    }
}
