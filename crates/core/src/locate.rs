//! Source positions inside a RON file (materials and scenes). serde gives values without positions, so after
//! `ron` has accepted the file, this small scanner walks the same text and records where every
//! struct field, map entry and list item starts; errors ask it for a path such as
//! `nodes / "wall" / inputs / "uv"`.

use std::collections::HashMap;

/// A 1-based line and column.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Pos {
    pub line: usize,
    pub column: usize,
}

/// Positions of a value and of its children (struct fields, map keys, list indices).
#[derive(Debug, Clone, Default)]
pub struct SpanTree {
    pub pos: Pos,
    pub children: Vec<(String, SpanTree)>,
    /// First child of each key, kept only once a value has more than [`INDEX_ABOVE`] children:
    /// lookups stay O(1) in maps of 100,000 nodes, while the many small values (a node's
    /// fields, its options, a constant's components) allocate no table.
    index: HashMap<String, usize>,
}

/// Values with up to this many children are searched in order instead of through an index.
const INDEX_ABOVE: usize = 16;

impl SpanTree {
    pub fn child(&self, key: &str) -> Option<&SpanTree> {
        if self.children.len() <= INDEX_ABOVE {
            return self.children.iter().find(|(k, _)| k == key).map(|(_, t)| t);
        }
        self.index.get(key).map(|&i| &self.children[i].1)
    }
    fn push(&mut self, key: String, tree: SpanTree) {
        self.children.push((key, tree));
        let len = self.children.len();
        if len == INDEX_ABOVE + 1 {
            for (i, (k, _)) in self.children.iter().enumerate() {
                self.index.entry(k.clone()).or_insert(i);
            }
        } else if len > INDEX_ABOVE + 1 {
            let key = &self.children[len - 1].0;
            if !self.index.contains_key(key) {
                self.index.insert(key.clone(), len - 1);
            }
        }
    }
    /// The first map key or struct field (at any depth) longer than `max` characters.
    pub fn long_key(&self, max: usize) -> Option<(Pos, usize)> {
        for (key, child) in &self.children {
            let len = key.chars().count();
            if len > max {
                return Some((child.pos, len));
            }
            if let Some(found) = child.long_key(max) {
                return Some(found);
            }
        }
        None
    }
    /// All children under `key` (map keys may repeat: duplicates are what we report).
    pub fn children_named<'a>(&'a self, key: &'a str) -> impl Iterator<Item = &'a SpanTree> + 'a {
        self.children
            .iter()
            .filter(move |(k, _)| k == key)
            .map(|(_, t)| t)
    }
    /// The position at the end of the longest existing prefix of `path`.
    pub fn find(&self, path: &[&str]) -> Pos {
        let mut here = self;
        for key in path {
            match here.child(key) {
                Some(next) => here = next,
                None => break,
            }
        }
        here.pos
    }
}

/// Walks the text by byte offset (always on a character boundary); columns count characters.
struct Scanner<'a> {
    text: &'a str,
    at: usize,
    line: usize,
    column: usize,
}

/// Scans `text`; on malformed input (which `ron` has already rejected) it returns what it saw.
pub fn scan(text: &str) -> SpanTree {
    let mut s = Scanner::new(text);
    s.skip_trivia();
    s.value(0)
}

const MAX_DEPTH: usize = 256;

/// The position of the first bracket that opens more than `max` levels deep, if any (strings
/// and comments skipped). Run before `ron`, whose recursive descent would otherwise go as deep
/// as the file does.
pub fn too_deep(text: &str, max: usize) -> Option<Pos> {
    let mut s = Scanner::new(text);
    let mut depth = 0usize;
    loop {
        s.skip_trivia();
        match s.peek() {
            None => return None,
            _ if s.is_string_start() => {
                s.string();
            }
            Some('(' | '[' | '{') => {
                depth += 1;
                if depth > max {
                    return Some(s.pos());
                }
                s.bump();
            }
            Some(')' | ']' | '}') => {
                depth = depth.saturating_sub(1);
                s.bump();
            }
            Some(_) => {
                s.bump();
            }
        }
    }
}

/// The start of the first ordinary (not raw) string before `before` that runs over a line
/// break. No value of a material holds a line break, so such a string is one whose closing
/// quote is missing: `ron` reads on to the next quote and fails somewhere after it, and this is
/// where the mistake is.
pub fn string_spanning_lines(text: &str, before: Pos) -> Option<Pos> {
    let mut s = Scanner::new(text);
    loop {
        s.skip_trivia();
        let start = s.pos();
        if (start.line, start.column) >= (before.line, before.column) {
            return None;
        }
        match s.peek() {
            None => return None,
            Some('"') => {
                s.string();
                if s.line > start.line {
                    return Some(start);
                }
            }
            _ if s.is_string_start() => {
                s.string();
            }
            Some(_) => {
                s.bump();
            }
        }
    }
}

impl<'a> Scanner<'a> {
    fn new(text: &'a str) -> Self {
        Scanner {
            text,
            at: 0,
            line: 1,
            column: 1,
        }
    }
    fn peek(&self) -> Option<char> {
        match self.text.as_bytes().get(self.at) {
            Some(&b) if b.is_ascii() => Some(b as char),
            Some(_) => self.text[self.at..].chars().next(),
            None => None,
        }
    }
    fn peek_at(&self, k: usize) -> Option<char> {
        let ahead = &self.text.as_bytes()[self.at..];
        match ahead.get(..=k) {
            Some(run) if run.is_ascii() => Some(run[k] as char),
            _ => self.text[self.at..].chars().nth(k),
        }
    }
    fn bump(&mut self) -> Option<char> {
        let c = self.peek()?;
        self.at += c.len_utf8();
        if c == '\n' {
            self.line += 1;
            self.column = 1;
        } else {
            self.column += 1;
        }
        Some(c)
    }
    fn pos(&self) -> Pos {
        Pos {
            line: self.line,
            column: self.column,
        }
    }
    fn skip_trivia(&mut self) {
        loop {
            match (self.peek(), self.peek_at(1)) {
                (Some(c), _) if c.is_whitespace() => {
                    self.bump();
                }
                (Some('/'), Some('/')) => {
                    while let Some(c) = self.bump() {
                        if c == '\n' {
                            break;
                        }
                    }
                }
                (Some('/'), Some('*')) => {
                    self.bump();
                    self.bump();
                    let mut depth = 1;
                    while depth > 0 {
                        match (self.bump(), self.peek()) {
                            (None, _) => return,
                            (Some('*'), Some('/')) => {
                                self.bump();
                                depth -= 1;
                            }
                            (Some('/'), Some('*')) => {
                                self.bump();
                                depth += 1;
                            }
                            _ => {}
                        }
                    }
                }
                _ => return,
            }
        }
    }
    fn string(&mut self) -> String {
        let mut out = String::new();
        if self.peek() == Some('r') {
            self.bump();
            let mut hashes = 0;
            while self.peek() == Some('#') {
                self.bump();
                hashes += 1;
            }
            self.bump(); // opening quote
            while let Some(c) = self.bump() {
                if c == '"' && (0..hashes).all(|k| self.peek_at(k) == Some('#')) {
                    for _ in 0..hashes {
                        self.bump();
                    }
                    break;
                }
                out.push(c);
            }
            return out;
        }
        self.bump(); // opening quote
        while let Some(c) = self.bump() {
            match c {
                '"' => break,
                '\\' => match self.bump() {
                    Some('n') => out.push('\n'),
                    Some('t') => out.push('\t'),
                    Some('r') => out.push('\r'),
                    Some('0') => out.push('\0'),
                    Some('u') => {
                        let mut hex = String::new();
                        if self.peek() == Some('{') {
                            self.bump();
                            while let Some(h) = self.bump() {
                                if h == '}' {
                                    break;
                                }
                                hex.push(h);
                            }
                        }
                        if let Some(ch) =
                            u32::from_str_radix(&hex, 16).ok().and_then(char::from_u32)
                        {
                            out.push(ch);
                        }
                    }
                    Some(other) => out.push(other),
                    None => break,
                },
                other => out.push(other),
            }
        }
        out
    }
    fn is_string_start(&self) -> bool {
        self.peek() == Some('"')
            || (self.peek() == Some('r') && matches!(self.peek_at(1), Some('"') | Some('#')))
    }
    fn ident(&mut self) -> String {
        let mut out = String::new();
        while let Some(c) = self.peek() {
            if c.is_alphanumeric() || c == '_' || c == '#' {
                out.push(c);
                self.bump();
            } else {
                break;
            }
        }
        out
    }
    fn atom(&mut self) {
        while let Some(c) = self.peek() {
            if c.is_alphanumeric() || matches!(c, '_' | '.' | '-' | '+' | '#') {
                self.bump();
            } else {
                break;
            }
        }
    }
    fn value(&mut self, depth: usize) -> SpanTree {
        let mut tree = SpanTree {
            pos: self.pos(),
            ..Default::default()
        };
        if depth > MAX_DEPTH {
            return tree;
        }
        match self.peek() {
            _ if self.is_string_start() => {
                self.string();
            }
            Some('[') => {
                self.bump();
                let mut i = 0;
                loop {
                    self.skip_trivia();
                    if matches!(self.peek(), Some(']') | None) {
                        self.bump();
                        break;
                    }
                    let item = self.value(depth + 1);
                    tree.push(i.to_string(), item);
                    i += 1;
                    self.skip_trivia();
                    if self.peek() == Some(',') {
                        self.bump();
                    }
                }
            }
            Some('{') => {
                self.bump();
                loop {
                    self.skip_trivia();
                    if matches!(self.peek(), Some('}') | None) {
                        self.bump();
                        break;
                    }
                    let key_pos = self.pos();
                    let key = if self.is_string_start() {
                        self.string()
                    } else {
                        let before = self.at;
                        self.atom();
                        if self.at == before {
                            self.bump();
                        }
                        self.text[before..self.at].to_string()
                    };
                    self.skip_trivia();
                    if self.peek() == Some(':') {
                        self.bump();
                    }
                    self.skip_trivia();
                    let mut value = self.value(depth + 1);
                    value.pos = key_pos;
                    tree.push(key, value);
                    self.skip_trivia();
                    if self.peek() == Some(',') {
                        self.bump();
                    }
                }
            }
            Some('(') => self.parenthesized(&mut tree, depth),
            Some(c) if c.is_alphabetic() || c == '_' => {
                self.ident();
                self.skip_trivia();
                if self.peek() == Some('(') {
                    self.parenthesized(&mut tree, depth);
                }
            }
            Some(_) => {
                let before = self.at;
                self.atom();
                if self.at == before {
                    self.bump();
                }
            }
            None => {}
        }
        tree
    }
    /// `( field: value, ... )` or `( value, ... )`.
    fn parenthesized(&mut self, tree: &mut SpanTree, depth: usize) {
        self.bump();
        let mut i = 0;
        loop {
            self.skip_trivia();
            if matches!(self.peek(), Some(')') | None) {
                self.bump();
                break;
            }
            let start = self.pos();
            let save = (self.at, self.line, self.column);
            let name = if self.peek().is_some_and(|c| c.is_alphabetic() || c == '_') {
                let name = self.ident();
                self.skip_trivia();
                if self.peek() == Some(':') {
                    self.bump();
                    Some(name)
                } else {
                    (self.at, self.line, self.column) = save;
                    None
                }
            } else {
                None
            };
            self.skip_trivia();
            let mut value = self.value(depth + 1);
            let key = match name {
                Some(n) => {
                    value.pos = start;
                    n
                }
                None => i.to_string(),
            };
            i += 1;
            tree.push(key, value);
            self.skip_trivia();
            if self.peek() == Some(',') {
                self.bump();
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_map_entries_and_fields() {
        let text = "Material(\n  name: \"m\", // c\n  nodes: {\n    \"a\": (kind: \"x\"),\n    /* b */ \"b\": (\n      kind: \"y\",\n      inputs: { \"uv\": (\"a\", \"out\") },\n    ),\n  },\n)";
        let t = scan(text);
        assert_eq!(t.find(&["nodes", "a"]), Pos { line: 4, column: 5 });
        assert_eq!(t.find(&["nodes", "b", "kind"]), Pos { line: 6, column: 7 });
        assert_eq!(
            t.find(&["nodes", "b", "inputs", "uv"]),
            Pos {
                line: 7,
                column: 17
            }
        );
        assert_eq!(t.find(&["name"]), Pos { line: 2, column: 3 });
    }

    #[test]
    fn columns_count_characters_not_bytes() {
        let text = "Material(\n  name: \"été\", nodes: { \"ж\": (kind: \"x\") },\n)";
        let t = scan(text);
        let at = |line, column| Pos { line, column };
        assert_eq!(t.find(&["nodes"]), at(2, 16));
        assert_eq!(t.find(&["nodes", "ж"]), at(2, 25));
        assert_eq!(t.find(&["nodes", "ж", "kind"]), at(2, 31));
        assert_eq!(too_deep("[\"é\", [[1]]]", 2), Some(at(1, 8)));
    }

    #[test]
    fn small_and_indexed_values_find_the_first_of_a_repeated_key() {
        for n in [3, INDEX_ABOVE, INDEX_ABOVE + 1, 40] {
            let mut text = String::from("{\n");
            for i in 0..n {
                text.push_str(&format!("\"k{i}\": 1,\n"));
            }
            text.push_str("\"k0\": 2,\n}");
            let t = scan(&text);
            assert_eq!(t.children.len(), n + 1);
            assert_eq!(t.child("k0").map(|c| c.pos.line), Some(2), "{n} keys");
            assert_eq!(
                t.child(&format!("k{}", n - 1)).map(|c| c.pos.line),
                Some(n + 1)
            );
            assert_eq!(t.children_named("k0").count(), 2);
            assert!(t.child("absent").is_none());
        }
    }

    #[test]
    fn malformed_text_does_not_panic() {
        for text in [
            "",
            "(",
            "{\"a\":",
            "Material(nodes: [1, 2",
            "\"unterminated",
            "r#\"x",
            "/* open",
        ] {
            let _ = scan(text);
        }
    }
}
