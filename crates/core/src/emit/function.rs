//! The text of a module's functions: each stage body rendered (liveness, helpers once each),
//! then written whole, or, when [`split`](crate::builder::split) cut it, as parts called in
//! order by the function, with the values carried between parts at module scope.

use crate::builder::Helper;
use crate::builder::expr::Ty;
use crate::builder::names::Names;
use crate::builder::render::{self, Body};
use crate::builder::split::{self, Parts};
use crate::error::GraphError;
use crate::link::Linked;
use std::collections::BTreeMap;
use std::fmt::Write;
use std::ops::Range;

/// Text with the byte ranges each node wrote.
pub(super) type Located = (String, Vec<(Range<usize>, usize)>);

/// The helpers the bodies call, by name, with the first node calling each.
pub(super) type Helpers = BTreeMap<&'static str, (&'static Helper, Option<usize>)>;

/// A rendered body: one part, or the parts of a split body with the module-scope declarations
/// (name, WGSL type) of the values they carry.
#[derive(Debug, Default)]
pub(super) struct Rendered {
    pub parts: Vec<Located>,
    pub carried: Vec<(String, String)>,
}

/// Renders `bodies` in order: liveness per body, split when long, helpers collected once.
pub(super) fn render_bodies(
    linked: &Linked,
    names: &mut Names,
    bodies: &[&Body],
) -> Result<(Vec<Rendered>, Helpers), GraphError> {
    // Liveness and cuts first: carried values are renamed before any text is written.
    let mut planned = Vec::with_capacity(bodies.len());
    for body in bodies {
        let live = render::liveness(body, names.value_count());
        let parts = split::split(body, &live);
        if let Some(p) = &parts {
            for (id, _) in &p.carried {
                names.rename_module_wide(*id);
            }
        }
        planned.push((live, parts));
    }
    let mut out = Vec::with_capacity(bodies.len());
    let mut helpers = Helpers::new();
    let count_cost = counts_cost(bodies);
    for (body, (live, parts)) in bodies.iter().zip(&planned) {
        let mut r = render::Render::new(names, live);
        r.count_cost = count_cost;
        r.helpers = std::mem::take(&mut helpers);
        let mut rendered = Rendered::default();
        match parts {
            None => rendered.parts.push(render_one(&mut r, body)),
            Some(Parts { bodies, carried }) => {
                for part in bodies {
                    rendered.parts.push(render_one(&mut r, part));
                }
                rendered.carried = carried
                    .iter()
                    .map(|(id, ty): &(_, Ty)| (names.get(*id).to_string(), ty.wgsl()))
                    .collect();
            }
        }
        if let Some((name, first, second)) = r.conflict {
            let kind = |k: Option<usize>| {
                k.map(|k| linked.nodes[k].node.kind().to_string())
                    .unwrap_or_else(|| "core".into())
            };
            return Err(GraphError::HelperConflict {
                name: name.to_string(),
                first: kind(first),
                second: kind(second),
            });
        }
        helpers = r.helpers;
        out.push(rendered);
    }
    Ok((out, helpers))
}

/// Whether the module counts per-pixel cost: some body reads a counter
/// ([`crate::builder::cost`]); the module then declares them ([`cost_declarations`]).
pub(super) fn counts_cost(bodies: &[&Body]) -> bool {
    bodies.iter().any(|b| render::body_reads_counters(b))
}

/// The counters' module-scope declarations when `bodies` count, else nothing.
pub(super) fn cost_declarations(bodies: &[&Body]) -> String {
    if counts_cost(bodies) {
        crate::builder::cost::declarations()
    } else {
        String::new()
    }
}

fn render_one(r: &mut render::Render<'_>, body: &Body) -> Located {
    let mut text = String::new();
    let ranges = r.body(body, 1, &mut text);
    (text, ranges)
}

/// A parameter of a function: its attribute (`@location(0) `, or empty), name and type.
pub(super) struct Parameter {
    pub attribute: String,
    pub name: String,
    pub ty: String,
}

/// How one function of the module is declared.
pub(super) struct Function<'a> {
    /// `@vertex` / `@fragment`, or empty.
    pub attribute: &'a str,
    pub name: &'a str,
    pub parameters: &'a [Parameter],
    /// The return type as the function declares it (`Varyings`, `@location(0) vec4<f32>`),
    /// and as its last part does.
    pub returns: &'a str,
    pub part_returns: &'a str,
    /// A mutable local the body writes before it returns it (`out`): a local when the body
    /// is whole, module scope when it is split.
    pub output_var: Option<(&'a str, &'a str)>,
}

/// Writes `f` with `body`, recording node ranges.
pub(super) fn write_function(
    w: &mut String,
    ranges: &mut Vec<(Range<usize>, usize)>,
    f: &Function<'_>,
    body: Rendered,
    names: &mut Names,
) {
    let header = |w: &mut String, attribute: &str, name: &str, params: &str, returns: &str| {
        let _ = writeln!(w, "{attribute}fn {name}({params}) -> {returns} {{");
    };
    let params = f
        .parameters
        .iter()
        .map(|p| format!("{}{}: {}", p.attribute, p.name, p.ty))
        .collect::<Vec<_>>()
        .join(", ");
    let mut parts = body.parts;
    if parts.len() == 1 {
        let (text, part_ranges) = parts.pop().expect("one part");
        header(w, f.attribute, f.name, &params, f.returns);
        if let Some((name, ty)) = f.output_var {
            let _ = writeln!(w, "    var {name}: {ty};");
        }
        append(w, &text, part_ranges, ranges);
        w.push_str("}\n");
        return;
    }
    // Parts read the parameters they were cut from under the same names (no attributes).
    let part_params = f
        .parameters
        .iter()
        .map(|p| format!("{}: {}", p.name, p.ty))
        .collect::<Vec<_>>()
        .join(", ");
    if let Some((name, ty)) = f.output_var {
        let _ = writeln!(w, "var<private> {name}: {ty};");
    }
    for (name, ty) in &body.carried {
        let _ = writeln!(w, "var<private> {name}: {ty};");
    }
    let last = parts.len() - 1;
    let mut calls = Vec::with_capacity(parts.len());
    for (k, (text, part_ranges)) in parts.into_iter().enumerate() {
        let name = names.fresh("", &format!("{}_part{k}", f.name));
        w.push('\n');
        if k == last {
            header(w, "", &name, &part_params, f.part_returns);
        } else {
            let _ = writeln!(w, "fn {name}({part_params}) {{");
        }
        append(w, &text, part_ranges, ranges);
        w.push_str("}\n");
        calls.push(name);
    }
    w.push('\n');
    header(w, f.attribute, f.name, &params, f.returns);
    let args = f
        .parameters
        .iter()
        .map(|p| p.name.as_str())
        .collect::<Vec<_>>()
        .join(", ");
    for (k, call) in calls.iter().enumerate() {
        let ret = if k == last { "return " } else { "" };
        let _ = writeln!(w, "    {ret}{call}({args});");
    }
    w.push_str("}\n");
}

/// Appends `text` to `w`, shifting its node ranges to where it lands.
pub(super) fn append(
    w: &mut String,
    text: &str,
    body_ranges: Vec<(Range<usize>, usize)>,
    ranges: &mut Vec<(Range<usize>, usize)>,
) {
    let offset = w.len();
    w.push_str(text);
    ranges.extend(
        body_ranges
            .into_iter()
            .map(|(r, k)| (r.start + offset..r.end + offset, k)),
    );
}
