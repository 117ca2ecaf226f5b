//! The writer on small WGSL modules: the host's names are the declarations, reserved names are
//! never handed out, unsupported IR is a typed error naming it.

use super::*;

use crate::back::walk::validated as module;

const STAGES: &str = "
struct Frame { view_proj: mat4x4<f32>, tint: vec4<f32> }
@group(0) @binding(0) var<uniform> frame: Frame;
@group(1) @binding(0) var t0: texture_2d<f32>;
@group(1) @binding(1) var t0_sampler: sampler;
struct Varyings {
    @builtin(position) clip: vec4<f32>,
    @location(0) uv: vec2<f32>,
}
@vertex
fn vs_main(@location(0) position: vec3<f32>, @location(3) uv: vec2<f32>) -> Varyings {
    let normal = position * 2.0;
    return Varyings(frame.view_proj * vec4<f32>(normal, 1.0), uv);
}
@fragment
fn fs_main(v: Varyings) -> @location(0) vec4<f32> {
    return textureSample(t0, t0_sampler, v.uv) * frame.tint;
}
";

fn stage_options(stage: naga::ShaderStage, reserved: &[&str]) -> Options {
    let (entry_point, inputs, outputs) = match stage {
        naga::ShaderStage::Vertex => (
            "vs_main",
            [(0, Io::new("a_position")), (3, Io::new("a_uv0"))].into(),
            [(0, Io::new("v_uv"))].into(),
        ),
        _ => (
            "fs_main",
            [(0, Io::new("v_uv"))].into(),
            [(0, Io::new("frag_color"))].into(),
        ),
    };
    Options {
        version: Version::Es300,
        header: true,
        entry: Some(Entry {
            stage,
            entry_point: entry_point.into(),
            function: "main".into(),
            inputs,
            outputs,
        }),
        uniforms: [(
            (0, 0),
            Uniform::Block {
                block: "FrameBlock".into(),
                instance: "frame".into(),
            },
        )]
        .into(),
        textures: [((1, 0), "t0".to_string())].into(),
        reserved: reserved.iter().map(|r| r.to_string()).collect(),
    }
}

#[test]
fn the_hosts_names_are_the_declarations() {
    let (m, info) = module(STAGES);
    let vs = write(&m, &info, &stage_options(naga::ShaderStage::Vertex, &[]))
        .unwrap()
        .text();
    assert!(vs.starts_with("#version 300 es\n"), "{vs}");
    assert!(
        vs.contains("layout(std140) uniform FrameBlock { Frame frame; };"),
        "{vs}"
    );
    assert!(
        vs.contains("layout(location = 0) in vec3 a_position;"),
        "{vs}"
    );
    assert!(vs.contains("layout(location = 3) in vec2 a_uv0;"), "{vs}");
    assert!(vs.contains("smooth out vec2 v_uv;"), "{vs}");
    assert!(vs.contains("gl_Position = _tmp_return.clip;"), "{vs}");
    assert!(vs.contains("v_uv = _tmp_return.uv;"), "{vs}");
    assert!(!vs.contains("_group_") && !vs.contains("_vs2fs"), "{vs}");
    let fs = write(&m, &info, &stage_options(naga::ShaderStage::Fragment, &[]))
        .unwrap()
        .text();
    assert!(fs.contains("uniform highp sampler2D t0;"), "{fs}");
    assert!(fs.contains("texture(t0, vec2(v.uv))"), "{fs}");
    assert!(
        fs.contains("layout(location = 0) out vec4 frag_color;"),
        "{fs}"
    );
    assert!(
        fs.contains("Varyings v = Varyings(gl_FragCoord, v_uv);"),
        "{fs}"
    );
    // Deterministic.
    let again = write(&m, &info, &stage_options(naga::ShaderStage::Fragment, &[])).unwrap();
    assert_eq!(fs, again.text());
    // Its own header, entry name and declarations left to a prelude.
    let mut o = stage_options(naga::ShaderStage::Vertex, &[]);
    o.header = false;
    o.uniforms.insert((0, 0), Uniform::Host("frame".into()));
    if let Some(e) = &mut o.entry {
        e.function = "body_main".into();
        e.inputs.get_mut(&0).unwrap().by_host = true;
    }
    let vs = write(&m, &info, &o).unwrap().text();
    assert!(
        !vs.contains("#version") && !vs.contains("precision"),
        "{vs}"
    );
    assert!(
        !vs.contains("FrameBlock") && !vs.contains("in vec3 a_position;"),
        "{vs}"
    );
    assert!(vs.contains("void body_main() {"), "{vs}");
    assert!(vs.contains("vec3 position = a_position;"), "{vs}");
}

#[test]
fn a_reserved_name_is_never_handed_out() {
    let (m, info) = module(STAGES);
    let vs = write(
        &m,
        &info,
        &stage_options(naga::ShaderStage::Vertex, &["normal", "position"]),
    )
    .unwrap()
    .text();
    // Not as the named value nor as the argument.
    assert!(vs.contains("vec3 normal_1 = "), "{vs}");
    assert!(vs.contains("vec3 position_1 = a_position;"), "{vs}");
    for word in vs.split(|c: char| !c.is_ascii_alphanumeric() && c != '_') {
        assert!(word != "normal" && word != "position", "{vs}");
    }
    // A GLSL keyword as a WGSL name gets naga's suffix; a host name that is one is refused.
    let (m, info) = module("fn f(input: f32) -> f32 { let sample = input * 2.0; return sample; }");
    let text = write(&m, &info, &Options::default()).unwrap().text();
    assert!(text.contains("float sample_ = (input_ * 2.0);"), "{text}");
    let mut o = stage_options(naga::ShaderStage::Vertex, &[]);
    o.textures.insert((1, 0), "texture".into());
    let (m, info) = module(STAGES);
    let e = write(&m, &info, &o).unwrap_err();
    assert!(
        matches!(&e, Error::Interface(w) if w.contains("`texture`")),
        "{e}"
    );
}

#[test]
fn a_missing_interface_name_is_an_error() {
    let (m, info) = module(STAGES);
    let mut o = stage_options(naga::ShaderStage::Fragment, &[]);
    o.entry.as_mut().unwrap().inputs.clear();
    let e = write(&m, &info, &o).unwrap_err();
    assert!(
        matches!(&e, Error::Interface(w) if w.contains("location 0")),
        "{e}"
    );
}

#[test]
fn unsupported_ir_is_a_typed_error_naming_it() {
    let wgsl = "fn f(x: i32) -> i32 {\n    switch x {\n        case 0: { return 1; }\n        default: { return 2; }\n    }\n}\n";
    let (m, info) = module(wgsl);
    let e = write(&m, &info, &Options::default()).unwrap_err();
    let Error::Unsupported {
        function,
        what,
        span,
    } = &e
    else {
        panic!("{e}");
    };
    assert_eq!(function, "f");
    assert!(what.contains("Switch"), "{e}");
    assert!(
        wgsl[span.clone().expect("a span")].contains("switch"),
        "{e}"
    );
    let (m, info) = module("fn f(x: vec2<f32>) -> u32 { return pack4x8unorm(vec4<f32>(x, x)); }");
    let e = write(&m, &info, &Options::default()).unwrap_err();
    assert!(e.to_string().contains("Pack4x8unorm"), "{e}");
}

#[test]
fn functions_without_an_entry_point_drop_samplers_and_spell_like_naga() {
    let wgsl = "
fn shade(t: texture_2d<f32>, s: sampler, uv: vec2<f32>, k: f32) -> vec4<f32> {
    var acc = vec4<f32>(0.0);
    for (var i = 0; i < 3; i++) {
        acc += textureSampleLevel(t, s, uv, f32(i)) * fma(k, 2.0, 1.0);
    }
    let m = k % 2.0;
    return select(acc, vec4<f32>(m), k > 1.0);
}
fn color(t: texture_2d<f32>, s: sampler) -> vec4<f32> { return shade(t, s, vec2<f32>(0.5), 1.0); }
";
    let (m, info) = module(wgsl);
    let text = write(&m, &info, &Options::default()).unwrap().text();
    assert!(
        text.contains("vec4 shade(highp sampler2D t, vec2 uv, float k) {"),
        "{text}"
    );
    // Names are unique module-wide, as naga's: the second `t` parameter is `t_1`.
    assert!(text.contains("= shade(t_1, vec2(0.5), 1.0);"), "{text}");
    assert!(text.contains("textureLod(t, vec2(uv), float("), "{text}");
    assert!(
        text.contains("(k * 2.0 + 1.0)"),
        "ES 3.00 has no fma: {text}"
    );
    assert!(text.contains("(k - 2.0 * trunc(k / 2.0))"), "{text}");
    assert!(text.contains("bool loop_init = true;"), "{text}");
    assert!(!text.contains("main"), "{text}");
    let core = Options {
        version: Version::Core450,
        ..Options::default()
    };
    let text = write(&m, &info, &core).unwrap().text();
    assert!(
        text.contains("vec4 shade(sampler2D t, vec2 uv, float k) {"),
        "{text}"
    );
    assert!(text.contains("fma(k, 2.0, 1.0)"), "{text}");
}
