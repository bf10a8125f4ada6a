//! A small RON scanner that finds where each value of a file starts, by its dotted path
//! (`tonemap.exposure_ev`, `grading.lift[1]`), so that errors found after parsing (a value
//! out of range, a default filled in) can still name a line and column. It also tells
//! which paths a file spells out at all.

use super::TextPos;

/// Position of the value at `path` (e.g. `tonemap.exposure_ev`, `grading.lift[1]`) in
/// RON text, falling back to the nearest enclosing value that can be found.
pub fn locate_path(text: &str, path: &str) -> Option<TextPos> {
    find_position(&value_positions(text), path)
}

pub fn find_position(positions: &[(String, TextPos)], path: &str) -> Option<TextPos> {
    let mut p = path;
    loop {
        if let Some((_, pos)) = positions.iter().find(|(k, _)| k == p) {
            return Some(*pos);
        }
        // Strip the last `.key` or `[i]` and try the parent.
        let cut = p.rfind(['.', '['])?;
        p = &p[..cut];
        if p.is_empty() {
            return None;
        }
    }
}

/// A small RON scanner: returns the start position of every value, keyed by its path
/// (`section.key`, `section.key[i]` for tuple/array elements). Strings, char literals and
/// comments are skipped; struct names before `(` are ignored. It never fails: on odd
/// input it just finds fewer paths.
pub fn value_positions(text: &str) -> Vec<(String, TextPos)> {
    struct Frame {
        path: String,
        index: usize,
        expect_element: bool,
        pending_key: Option<String>,
    }

    let chars: Vec<char> = text.chars().collect();
    // Line/column of every char index (and one past the end).
    let mut pos_of = Vec::with_capacity(chars.len() + 1);
    let (mut line, mut col) = (1usize, 1usize);
    for &c in &chars {
        pos_of.push(TextPos { line, column: col });
        if c == '\n' {
            line += 1;
            col = 1;
        } else {
            col += 1;
        }
    }
    pos_of.push(TextPos { line, column: col });

    // Index of the next char that is not whitespace or inside a comment.
    let skip_trivia = |mut i: usize| -> usize {
        loop {
            while i < chars.len() && chars[i].is_whitespace() {
                i += 1;
            }
            if i + 1 < chars.len() && chars[i] == '/' && chars[i + 1] == '/' {
                while i < chars.len() && chars[i] != '\n' {
                    i += 1;
                }
            } else if i + 1 < chars.len() && chars[i] == '/' && chars[i + 1] == '*' {
                let mut depth = 0usize;
                while i < chars.len() {
                    if i + 1 < chars.len() && chars[i] == '/' && chars[i + 1] == '*' {
                        depth += 1;
                        i += 2;
                    } else if i + 1 < chars.len() && chars[i] == '*' && chars[i + 1] == '/' {
                        depth -= 1;
                        i += 2;
                        if depth == 0 {
                            break;
                        }
                    } else {
                        i += 1;
                    }
                }
            } else {
                return i;
            }
        }
    };

    let join = |parent: &str, key: &str| {
        if parent.is_empty() { key.to_string() } else { format!("{parent}.{key}") }
    };

    // Path of a value starting now in `frame`, if any.
    let value_path = |frame: &mut Frame| -> Option<String> {
        let p = if let Some(k) = frame.pending_key.take() {
            Some(join(&frame.path, &k))
        } else if frame.expect_element {
            Some(format!("{}[{}]", frame.path, frame.index))
        } else {
            None
        };
        frame.expect_element = false;
        p
    };

    let mut out: Vec<(String, TextPos)> = Vec::new();
    let mut stack: Vec<Frame> = Vec::new();
    let mut name_start: Option<usize> = None;
    let mut i = skip_trivia(0);
    while i < chars.len() {
        let c = chars[i];
        let start = i;
        match c {
            '(' | '[' | '{' => {
                // A struct name before the `(` is where the value starts.
                let value_start = name_start.take().unwrap_or(start);
                let path = match stack.last_mut() {
                    Some(top) => {
                        let p = value_path(top);
                        if let Some(p) = &p {
                            out.push((p.clone(), pos_of[value_start]));
                        }
                        p.unwrap_or_default()
                    }
                    None => String::new(),
                };
                stack.push(Frame { path, index: 0, expect_element: true, pending_key: None });
                i += 1;
            }
            ')' | ']' | '}' => {
                stack.pop();
                i += 1;
            }
            ',' => {
                if let Some(top) = stack.last_mut() {
                    top.index += 1;
                    top.expect_element = true;
                    top.pending_key = None;
                }
                i += 1;
            }
            ':' | '#' | '!' => i += 1,
            quote @ ('"' | '\'') => {
                // A string or char literal, with escapes.
                i += 1;
                while i < chars.len() && chars[i] != quote {
                    if chars[i] == '\\' {
                        i += 1;
                    }
                    i += 1;
                }
                i += 1;
                if let Some(top) = stack.last_mut()
                    && let Some(p) = value_path(top)
                {
                    out.push((p, pos_of[start]));
                }
            }
            _ => {
                // Raw string r"..." / r#"..."#.
                if c == 'r' && i + 1 < chars.len() && (chars[i + 1] == '"' || chars[i + 1] == '#') {
                    let mut j = i + 1;
                    let mut hashes = 0;
                    while j < chars.len() && chars[j] == '#' {
                        hashes += 1;
                        j += 1;
                    }
                    if j < chars.len() && chars[j] == '"' {
                        j += 1;
                        'scan: while j < chars.len() {
                            if chars[j] == '"' && (0..hashes).all(|h| chars.get(j + 1 + h) == Some(&'#')) {
                                j += 1 + hashes;
                                break 'scan;
                            }
                            j += 1;
                        }
                        i = j;
                        if let Some(top) = stack.last_mut()
                            && let Some(p) = value_path(top)
                        {
                            out.push((p, pos_of[start]));
                        }
                        i = skip_trivia(i);
                        continue;
                    }
                }
                // Identifier or number (or any other run of word characters).
                while i < chars.len() && !chars[i].is_whitespace() && !"()[]{},:\"'#!/".contains(chars[i]) {
                    i += 1;
                }
                if i == start {
                    // A lone '/' that does not start a comment.
                    i += 1;
                }
                let word: String = chars[start..i].iter().collect();
                let is_ident = word.chars().next().is_some_and(|f| f.is_alphabetic() || f == '_');
                let next = skip_trivia(i);
                let next_c = chars.get(next).copied();
                if let Some(top) = stack.last_mut() {
                    if is_ident && next_c == Some(':') && chars.get(next + 1) != Some(&':') {
                        top.pending_key = Some(word);
                        top.expect_element = true;
                    } else if is_ident && next_c == Some('(') {
                        // Struct or enum name before its `(`: the `(` is the value.
                        name_start = Some(start);
                    } else if let Some(p) = value_path(top) {
                        out.push((p, pos_of[start]));
                    }
                }
            }
        }
        i = skip_trivia(i);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scanner_handles_comments_and_struct_names() {
        let text = "// header\n#![enable(implicit_some)]\nLookSettings( /* c ( */\n  tonemap: ToneMapSettings(\n    exposure_ev: \"(\" , filmic_white_point: 3,\n  ),\n  grading: ( lift: (1, 2, 3) ),\n)";
        let pos = value_positions(text);
        let get = |p: &str| find_position(&pos, p).unwrap();
        assert_eq!(get("tonemap"), TextPos { line: 4, column: 12 });
        assert_eq!(get("tonemap.exposure_ev"), TextPos { line: 5, column: 18 });
        assert_eq!(get("tonemap.filmic_white_point"), TextPos { line: 5, column: 44 });
        assert_eq!(get("grading.lift[2]"), TextPos { line: 7, column: 27 });
        // Unknown leaf falls back to its section.
        assert_eq!(get("tonemap.nothing"), TextPos { line: 4, column: 12 });
    }
}
