//! WGSL as the binary embeds it: without comments, indentation, blank lines and runs of
//! spaces, a third smaller and still one source line per line, so a compiler message's
//! quoted line still reads. `build.rs` runs it over `shaders/` and includes this file as its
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

fn end_line(out: &mut String, line: &mut String) {
    let text = line.trim_end();
    if !text.is_empty() {
        out.push_str(text);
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
        assert_eq!(minify(wgsl), "fn f(a: f32) -> f32 {\nreturn a * 2.0;\n}\n");
    }

    #[test]
    fn division_is_not_a_comment() {
        assert_eq!(
            minify("let x = a / b;\nlet y = a /b;"),
            "let x = a / b;\nlet y = a /b;\n"
        );
    }
}
