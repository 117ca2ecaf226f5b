//! The two ways a node writes WGSL as text, both checked: a module-scope [`Helper`] function
//! (its header parsed to check every call) and an expression [`Snippet`] with placeholders
//! (its text may name nothing core did not hand out).

use super::names::BUILTIN_FUNCTIONS;
use super::ty::Ty;

/// A WGSL function a node calls, written once per module if a live statement calls it. Prefer
/// inline code for what a material runs once: a call costs every back end a function, its
/// parameters and the call. The header (`fn name(a: T, ..) -> R`) is parsed to check calls.
#[derive(Debug, PartialEq, Eq)]
pub struct Helper {
    pub name: &'static str,
    pub source: &'static str,
}

impl Helper {
    pub const fn new(name: &'static str, source: &'static str) -> Self {
        Helper { name, source }
    }

    /// Parameter types and return type from the header.
    pub(crate) fn header(&self) -> Result<(Vec<Ty>, Ty), String> {
        let head = self
            .source
            .split_once('{')
            .map(|(h, _)| h)
            .ok_or("no body")?;
        let rest = head
            .trim()
            .strip_prefix("fn ")
            .and_then(|r| r.strip_prefix(self.name))
            .ok_or_else(|| format!("source does not start with `fn {}(`", self.name))?;
        let (params, ret) = rest.split_once(')').ok_or("no `)`")?;
        let params = params.trim().strip_prefix('(').ok_or("no `(`")?;
        let parse = |t: &str| parse_type(t.trim()).ok_or_else(|| format!("unknown type `{t}`"));
        let mut tys = Vec::new();
        for p in params.split(',').filter(|p| !p.trim().is_empty()) {
            let (_, t) = p.split_once(':').ok_or("parameter without a type")?;
            tys.push(parse(t)?);
        }
        let ret = ret.trim().strip_prefix("->").ok_or("no return type")?;
        Ok((tys, parse(ret)?))
    }
}

fn parse_type(t: &str) -> Option<Ty> {
    Some(match t {
        "f32" => Ty::F32,
        "vec2<f32>" => Ty::Vec2,
        "vec3<f32>" => Ty::Vec3,
        "vec4<f32>" => Ty::Vec4,
        "mat3x3<f32>" => Ty::Mat3,
        "bool" => Ty::Bool,
        "i32" => Ty::I32,
        "u32" => Ty::U32,
        _ => return None,
    })
}

/// Raw WGSL for an expression that reads better as text (a polynomial, a published formula),
/// with `{name}` placeholders for its arguments. Checked when used: every placeholder has an
/// argument and every argument a placeholder, and the text names nothing but WGSL builtin
/// functions, types and swizzles, so it cannot reach a name core did not hand out.
#[derive(Debug)]
pub struct Snippet {
    pieces: Vec<Piece>,
}

#[derive(Debug)]
pub(crate) enum Piece {
    Text(String),
    Arg(usize),
}

impl Snippet {
    pub(crate) fn parse(template: &str, args: &[&str]) -> Result<Snippet, String> {
        let mut pieces = Vec::new();
        let mut used = vec![false; args.len()];
        let mut rest = template;
        while let Some(open) = rest.find('{') {
            check_text(&rest[..open])?;
            pieces.push(Piece::Text(rest[..open].to_string()));
            let close = rest[open..].find('}').ok_or("unclosed `{` in snippet")? + open;
            let name = &rest[open + 1..close];
            let i = args
                .iter()
                .position(|a| *a == name)
                .ok_or_else(|| format!("snippet placeholder `{{{name}}}` has no argument"))?;
            used[i] = true;
            pieces.push(Piece::Arg(i));
            rest = &rest[close + 1..];
        }
        check_text(rest)?;
        pieces.push(Piece::Text(rest.to_string()));
        if let Some(i) = used.iter().position(|u| !u) {
            return Err(format!("snippet argument `{}` is not used", args[i]));
        }
        Ok(Snippet { pieces })
    }

    pub(crate) fn pieces(&self) -> &[Piece] {
        &self.pieces
    }
}

/// Snippet text outside placeholders: numbers, operators, builtin functions, types, swizzles.
fn check_text(text: &str) -> Result<(), String> {
    let bytes = text.as_bytes();
    let mut i = 0;
    while i < bytes.len() {
        let c = bytes[i] as char;
        if c.is_ascii_digit() {
            // A number, exponent and suffix included (`1e-30`, `3.4028235e38`, `2u`).
            i += 1;
            while i < bytes.len() {
                let d = bytes[i] as char;
                let exp_sign = (d == '-' || d == '+') && matches!(bytes[i - 1], b'e' | b'E');
                if d.is_ascii_alphanumeric() || d == '.' || exp_sign {
                    i += 1;
                } else {
                    break;
                }
            }
        } else if c.is_ascii_alphabetic() || c == '_' {
            let start = i;
            while i < bytes.len() && (bytes[i].is_ascii_alphanumeric() || bytes[i] == b'_') {
                i += 1;
            }
            let word = &text[start..i];
            let member = text[..start].trim_end().ends_with('.');
            let allowed = member
                || BUILTIN_FUNCTIONS.contains(&word)
                || matches!(
                    word,
                    "f32"
                        | "i32"
                        | "u32"
                        | "bool"
                        | "vec2"
                        | "vec3"
                        | "vec4"
                        | "mat3x3"
                        | "true"
                        | "false"
                );
            if !allowed {
                return Err(format!(
                    "snippet names `{word}`, which core did not hand out"
                ));
            }
        } else if "+-*/%<>=!&|()[],.? \n\t".contains(c) {
            i += 1;
        } else {
            return Err(format!(
                "snippet contains `{c}`: only an expression may be written"
            ));
        }
    }
    Ok(())
}
