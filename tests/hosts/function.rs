//! The `function` host's output, called from a hand-written main in each language. The mains
//! are what a user writes: declare the material values and textures however the engine does,
//! fill a `Surface`, call the output's function. They are built here from the reflection's
//! `surface`, `parameters` and `functions`, the only things a user needs to read.

use super::{compile_with, example_materials, run_ok, scratch, stem, tool};
use shadeloom_core::back::{self, Target};
use shadeloom_core::frame::LightField;
use shadeloom_core::reflect::{BindingKind, Reflection};
use shadeloom_core::{CompiledMaterial, TextureDimension, ValueType};

fn text(material: &CompiledMaterial, target: Target) -> String {
    let files = back::write(material, target).unwrap_or_else(|e| panic!("{target:?}: {e}"));
    assert_eq!(files.len(), 1, "{target:?}: one file");
    files[0].contents.text().unwrap().to_string()
}

/// Each texture parameter's dimension, in parameter order.
fn textures(r: &Reflection) -> Vec<TextureDimension> {
    r.bindings
        .iter()
        .filter_map(|b| match &b.kind {
            BindingKind::Texture { texture, .. } => Some(texture.dimension),
            _ => None,
        })
        .collect()
}

fn has_material(r: &Reflection) -> bool {
    r.parameters.iter().any(|p| p == "material")
}

fn has_surface(r: &Reflection) -> bool {
    r.parameters.iter().any(|p| p == "surface")
}

/// `vec4` from the color function's result, in a language where `vec4(x, 1.0)` / `vec4(vec3(x),
/// 1.0)` spell it (`float4` in HLSL).
fn to_vec4(ty: ValueType, call: &str, vec3: &str, vec4: &str) -> String {
    match ty {
        ValueType::Vec4 => call.to_string(),
        ValueType::Vec3 => format!("{vec4}({call}, 1.0)"),
        _ => format!("{vec4}({vec3}({call}), 1.0)"),
    }
}

fn wgsl_main(r: &Reflection) -> String {
    let mut decl = String::new();
    let mut args = Vec::new();
    if has_surface(r) {
        args.push("s".to_string());
    }
    if has_material(r) {
        decl.push_str("@group(0) @binding(0) var<uniform> values: Material;\n");
        args.push("values".into());
    }
    for (k, d) in textures(r).iter().enumerate() {
        let ty = match d {
            TextureDimension::D2 => "texture_2d<f32>",
            TextureDimension::Cube => "texture_cube<f32>",
        };
        decl.push_str(&format!(
            "@group(1) @binding({}) var tex{k}: {ty};\n@group(1) @binding({}) var samp{k}: sampler;\n",
            2 * k,
            2 * k + 1
        ));
        args.push(format!("tex{k}"));
        args.push(format!("samp{k}"));
    }
    let f = &r.functions[0];
    let call = format!("{}({})", f.name, args.join(", "));
    let fill = if has_surface(r) {
        "    var s: Surface;\n"
    } else {
        ""
    };
    format!(
        "\n{decl}\n@fragment\nfn main() -> @location(0) vec4<f32> {{\n{fill}    return {};\n}}\n",
        to_vec4(f.ty, &call, "vec3<f32>", "vec4<f32>")
    )
}

fn glsl_main(r: &Reflection, vulkan: bool) -> String {
    let mut decl = String::new();
    let mut args = Vec::new();
    if has_surface(r) {
        args.push("s".to_string());
    }
    let layout = |binding: usize, std140: bool| match (vulkan, std140) {
        (true, true) => format!("layout(std140, binding = {binding}) "),
        (true, false) => format!("layout(binding = {binding}) "),
        (false, true) => "layout(std140) ".into(),
        (false, false) => String::new(),
    };
    if has_material(r) {
        decl.push_str(&format!(
            "{}uniform MaterialValues {{ Material values; }};\n",
            layout(0, true)
        ));
        args.push("values".into());
    }
    for (k, d) in textures(r).iter().enumerate() {
        let ty = match d {
            TextureDimension::D2 => "sampler2D",
            TextureDimension::Cube => "samplerCube",
        };
        decl.push_str(&format!(
            "{}uniform {ty} my_texture{k};\n",
            layout(k + 1, false)
        ));
        args.push(format!("my_texture{k}"));
    }
    let f = &r.functions[0];
    let call = format!("{}({})", f.name, args.join(", "));
    let fill = if has_surface(r) {
        // Every field written from one input, so nothing is read uninitialized.
        let mut s = String::from("    Surface s;\n");
        for field in &r.surface {
            let value = match field.wgsl_type.as_str() {
                "f32" => "v_in.x".to_string(),
                "vec2<f32>" => "v_in.xy".into(),
                "vec3<f32>" => "v_in.xyz".into(),
                "vec4<f32>" => "v_in".into(),
                "mat4x4<f32>" => "mat4(1.0)".into(),
                "array<Light, 4>" => {
                    // One vec4 per member of the frame record's light.
                    let members = vec!["v_in"; LightField::ALL.len()].join(", ");
                    s.push_str(&format!(
                        "    for (int i = 0; i < 4; i++) {{ s.lights[i] = Light({members}); }}\n"
                    ));
                    continue;
                }
                other => panic!("surface field type {other}"),
            };
            s.push_str(&format!("    s.{} = {value};\n", field.name));
        }
        s
    } else {
        String::new()
    };
    let io = if vulkan {
        "layout(location = 0) in vec4 v_in;\nlayout(location = 0) out vec4 color_out;\n"
    } else {
        "in vec4 v_in;\nout vec4 color_out;\n"
    };
    format!(
        "\n{decl}{io}\nvoid main() {{\n{fill}    color_out = {};\n}}\n",
        to_vec4(f.ty, &call, "vec3", "vec4")
    )
}

fn hlsl_main(r: &Reflection) -> String {
    let mut decl = String::new();
    let mut args = Vec::new();
    if has_surface(r) {
        args.push("s".to_string());
    }
    if has_material(r) {
        decl.push_str("cbuffer MaterialValues : register(b0) { Material values; };\n");
        args.push("values".into());
    }
    for (k, d) in textures(r).iter().enumerate() {
        let ty = match d {
            TextureDimension::D2 => "Texture2D<float4>",
            TextureDimension::Cube => "TextureCube<float4>",
        };
        decl.push_str(&format!(
            "{ty} tex{k} : register(t{k});\nSamplerState samp{k} : register(s{k});\n"
        ));
        args.push(format!("tex{k}"));
        args.push(format!("samp{k}"));
    }
    let f = &r.functions[0];
    let call = format!("{}({})", f.name, args.join(", "));
    let fill = if has_surface(r) {
        "    Surface s = (Surface)0;\n"
    } else {
        ""
    };
    format!(
        "\n{decl}\nfloat4 main() : SV_Target0 {{\n{fill}    return {};\n}}\n",
        to_vec4(f.ty, &call, "float3", "float4")
    )
}

/// The function host writes one function per output and no entry point; each language's
/// compiler accepts it called from a hand-written main. MSL has no compiler here: its text is
/// checked to declare the function and no entry point (see the report).
#[test]
fn function_host_output_compiles_from_hand_written_mains() {
    let dir = scratch("function");
    let glslang = tool("glslangValidator", "glslang-tools");
    let spirv_val = tool("spirv-val", "spirv-tools");
    for path in example_materials() {
        let name = stem(&path);
        let m = compile_with(&path, "function");
        let r = &m.reflection;
        assert!(m.module.entry_points.is_empty(), "{name}: an entry point");
        assert_eq!(r.functions.len(), 1, "{name}: one output, one function");
        assert_eq!(r.functions[0].output, "color");

        // WGSL: the caller's main appended, parsed and validated by naga.
        let wgsl = text(&m, Target::Wgsl) + &wgsl_main(r);
        let module = naga::front::wgsl::parse_str(&wgsl)
            .unwrap_or_else(|e| panic!("{name}: {}", e.emit_to_string(&wgsl)));
        naga::valid::Validator::new(
            naga::valid::ValidationFlags::all(),
            naga::valid::Capabilities::default(),
        )
        .validate(&module)
        .unwrap_or_else(|e| panic!("{name}: {}\n{wgsl}", e.emit_to_string(&wgsl)));

        // No main in the other languages' text: the caller owns it.
        for target in [
            Target::GlslEs300,
            Target::Glsl450,
            Target::HlslSm51,
            Target::Msl,
        ] {
            let t = text(&m, target);
            assert!(!t.contains("main"), "{name} {target:?}: a main\n{t}");
            assert!(
                t.contains(&r.functions[0].name),
                "{name} {target:?}: no function\n{t}"
            );
        }
        let Some(_) = &glslang else { continue };
        let es = dir.join(format!("{name}.es.frag"));
        std::fs::write(&es, text(&m, Target::GlslEs300) + &glsl_main(r, false)).unwrap();
        let mut cmd = tool("glslangValidator", "").unwrap();
        cmd.arg(&es);
        run_ok(cmd, &format!("glslangValidator {}", es.display()));

        let desktop = dir.join(format!("{name}.450.frag"));
        std::fs::write(&desktop, text(&m, Target::Glsl450) + &glsl_main(r, true)).unwrap();
        let spv = dir.join(format!("{name}.spv"));
        let mut cmd = tool("glslangValidator", "").unwrap();
        cmd.arg("-V").arg(&desktop).arg("-o").arg(&spv);
        run_ok(cmd, &format!("glslangValidator -V {}", desktop.display()));
        if spirv_val.is_some() {
            let mut cmd = tool("spirv-val", "").unwrap();
            cmd.arg(&spv);
            run_ok(cmd, &format!("spirv-val {}", spv.display()));
        }

        // HLSL through glslang's HLSL front end (no naga HLSL parser exists).
        let hlsl = dir.join(format!("{name}.hlsl"));
        std::fs::write(&hlsl, text(&m, Target::HlslSm51) + &hlsl_main(r)).unwrap();
        let mut cmd = tool("glslangValidator", "").unwrap();
        cmd.args(["-D", "-V", "-e", "main", "-S", "frag"])
            .arg(&hlsl)
            .arg("-o")
            .arg(dir.join(format!("{name}.hlsl.spv")));
        run_ok(cmd, &format!("glslangValidator -D {}", hlsl.display()));
    }
    std::fs::remove_dir_all(&dir).ok();
}
