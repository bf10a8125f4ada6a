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
    let mut scanner = Scanner::new(text);
    let mut i = scanner.skip_trivia(0);
    while i < scanner.chars.len() {
        i = match scanner.chars[i] {
            '(' | '[' | '{' => scanner.open(i),
            ')' | ']' | '}' => {
                scanner.stack.pop();
                i + 1
            }
            ',' => scanner.comma(i),
            ':' | '#' | '!' => i + 1,
            '"' | '\'' => scanner.quoted(i),
            'r' if matches!(scanner.chars.get(i + 1), Some('"' | '#')) => scanner.raw_string(i),
            _ => scanner.word(i),
        };
        i = scanner.skip_trivia(i);
    }
    scanner.out
}

/// One open `(`, `[` or `{` of the scan.
struct Frame {
    /// The path of the value it opens ("" at the top).
    path: String,
    /// Which element comes next (tuples and arrays).
    index: usize,
    /// Whether a value may start now (after the opening or a comma).
    expect_element: bool,
    /// The key just read (`key:`), naming the next value.
    pending_key: Option<String>,
}

impl Frame {
    /// The path of a value starting now in this frame, if one may.
    fn value_path(&mut self) -> Option<String> {
        let path = if let Some(key) = self.pending_key.take() {
            Some(if self.path.is_empty() { key } else { format!("{}.{key}", self.path) })
        } else if self.expect_element {
            Some(format!("{}[{}]", self.path, self.index))
        } else {
            None
        };
        self.expect_element = false;
        path
    }
}

/// The scan's state over the text's chars. Each step takes the index of a char that starts
/// a token and returns the index just past the token.
struct Scanner {
    chars: Vec<char>,
    /// Line and column of every char index (and one past the end).
    pos_of: Vec<TextPos>,
    stack: Vec<Frame>,
    /// Where a struct or enum name began, when its `(` comes next.
    name_start: Option<usize>,
    out: Vec<(String, TextPos)>,
}

impl Scanner {
    fn new(text: &str) -> Scanner {
        let chars: Vec<char> = text.chars().collect();
        let mut pos_of = Vec::with_capacity(chars.len() + 1);
        let (mut line, mut column) = (1usize, 1usize);
        for &c in &chars {
            pos_of.push(TextPos { line, column });
            if c == '\n' {
                line += 1;
                column = 1;
            } else {
                column += 1;
            }
        }
        pos_of.push(TextPos { line, column });
        Scanner { chars, pos_of, stack: Vec::new(), name_start: None, out: Vec::new() }
    }

    fn starts_with(&self, i: usize, pair: [char; 2]) -> bool {
        i + 1 < self.chars.len() && self.chars[i] == pair[0] && self.chars[i + 1] == pair[1]
    }

    /// Index of the next char that is not whitespace or inside a comment (`//` to the end
    /// of the line, or nested `/* */`).
    fn skip_trivia(&self, mut i: usize) -> usize {
        let chars = &self.chars;
        loop {
            while i < chars.len() && chars[i].is_whitespace() {
                i += 1;
            }
            if self.starts_with(i, ['/', '/']) {
                while i < chars.len() && chars[i] != '\n' {
                    i += 1;
                }
            } else if self.starts_with(i, ['/', '*']) {
                let mut depth = 0usize;
                while i < chars.len() {
                    if self.starts_with(i, ['/', '*']) {
                        depth += 1;
                        i += 2;
                    } else if self.starts_with(i, ['*', '/']) {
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
    }

    /// Records a value starting at char `start` in the innermost frame, if one may start.
    fn value_at(&mut self, start: usize) {
        if let Some(top) = self.stack.last_mut()
            && let Some(path) = top.value_path()
        {
            self.out.push((path, self.pos_of[start]));
        }
    }

    /// `(`, `[` or `{`: a value starts (at the struct name before it, if any) and a frame
    /// opens for its contents.
    fn open(&mut self, i: usize) -> usize {
        let value_start = self.name_start.take().unwrap_or(i);
        let path = match self.stack.last_mut() {
            Some(top) => {
                let path = top.value_path();
                if let Some(path) = &path {
                    self.out.push((path.clone(), self.pos_of[value_start]));
                }
                path.unwrap_or_default()
            }
            None => String::new(),
        };
        self.stack.push(Frame { path, index: 0, expect_element: true, pending_key: None });
        i + 1
    }

    /// `,`: the next element may start.
    fn comma(&mut self, i: usize) -> usize {
        if let Some(top) = self.stack.last_mut() {
            top.index += 1;
            top.expect_element = true;
            top.pending_key = None;
        }
        i + 1
    }

    /// A string or char literal, with escapes.
    fn quoted(&mut self, start: usize) -> usize {
        let quote = self.chars[start];
        let mut i = start + 1;
        while i < self.chars.len() && self.chars[i] != quote {
            if self.chars[i] == '\\' {
                i += 1;
            }
            i += 1;
        }
        self.value_at(start);
        i + 1
    }

    /// A raw string, `r"..."` or `r#"..."#`; an `r` not followed by one is a word.
    fn raw_string(&mut self, start: usize) -> usize {
        let chars = &self.chars;
        let mut j = start + 1;
        let mut hashes = 0;
        while j < chars.len() && chars[j] == '#' {
            hashes += 1;
            j += 1;
        }
        if j >= chars.len() || chars[j] != '"' {
            return self.word(start);
        }
        j += 1;
        while j < chars.len() {
            if chars[j] == '"' && (0..hashes).all(|h| chars.get(j + 1 + h) == Some(&'#')) {
                j += 1 + hashes;
                break;
            }
            j += 1;
        }
        self.value_at(start);
        j
    }

    /// An identifier or number (or any other run of word characters): a key before `:`, a
    /// struct or enum name before `(`, or else a value.
    fn word(&mut self, start: usize) -> usize {
        let chars = &self.chars;
        let mut i = start;
        while i < chars.len() && !chars[i].is_whitespace() && !"()[]{},:\"'#!/".contains(chars[i]) {
            i += 1;
        }
        if i == start {
            // A lone '/' that does not start a comment.
            i += 1;
        }
        let word: String = chars[start..i].iter().collect();
        let is_ident = word.chars().next().is_some_and(|f| f.is_alphabetic() || f == '_');
        let next = self.skip_trivia(i);
        let next_c = self.chars.get(next).copied();
        let key = is_ident && next_c == Some(':') && self.chars.get(next + 1) != Some(&':');
        let name = is_ident && next_c == Some('(');
        if let Some(top) = self.stack.last_mut() {
            if key {
                top.pending_key = Some(word);
                top.expect_element = true;
            } else if name {
                // Struct or enum name before its `(`: the `(` is the value.
                self.name_start = Some(start);
            } else {
                self.value_at(start);
            }
        }
        i
    }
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
