//! `bake-sh --extract-lights N`: the lights taken out of the environment before projection
//! (`shadeloom_techniques::precompute::lights`), written next to the residual coefficients.
//!
//! * RON (`-o`): the residual's `"coefficients"` followed by `"lights"`, the parameters of the
//!   `sh-lights` node with `options: { "lights": K }` (K = the lights found): per light
//!   `[sx, sy, sz, angular radius]`, `[Phi_r, Phi_g, Phi_b, 0.0]` (world frame, Y up, towards
//!   the light; Phi = irradiance at normal incidence). The same direction, with color
//!   `scale x Phi`, is a directional scene light for `phong` (then use `sh-eval` on the
//!   residual: the sun is not counted twice; see `shadeloom_techniques::sh_lights`).
//! * JSON (`--json`): a `"lights"` array of `{direction, power, solid_angle, angular_radius,
//!   texels}`, after the coefficients.

use std::fmt::Write as _;

use shadeloom_techniques::precompute::lights::ExtractedLight;

/// `ron` (the text of `sh_ron`, ending in the closing brace) with the lights added.
pub fn ron_with_lights(ron: &str, lights: &[ExtractedLight]) -> String {
    let body = ron.trim_end().trim_end_matches('}');
    let mut out = body.to_string();
    if lights.is_empty() {
        out.push_str("    // No light found above the threshold: use sh-eval.\n");
    } else {
        let _ = writeln!(
            out,
            "    // {} extracted light(s) for sh-lights (options: {{ \"lights\": {} }}): \
             [direction, angular radius], [power rgb, 0] per light.",
            lights.len(),
            lights.len()
        );
        out.push_str("    \"lights\": [\n");
        for l in lights {
            let [x, y, z] = l.direction.map(|v| v as f32);
            let [r, g, b] = l.power.map(|v| v as f32);
            let _ = writeln!(
                out,
                "        [{x:?}, {y:?}, {z:?}, {:?}],",
                l.angular_radius as f32
            );
            let _ = writeln!(out, "        [{r:?}, {g:?}, {b:?}, 0.0],");
        }
        out.push_str("    ],\n");
    }
    out.push_str("}\n");
    out
}

/// `json` (one object, the text of `sh_json_text`) with a `"lights"` key appended.
pub fn json_with_lights(
    json: &str,
    lights: &[ExtractedLight],
) -> Result<String, serde_json::Error> {
    let body = json.trim_end().trim_end_matches('}');
    Ok(format!(
        "{body}, \"lights\": {}}}",
        serde_json::to_string(lights)?
    ))
}

#[cfg(test)]
mod tests {
    use super::super::*;
    use super::*;
    use shadeloom_assets::env::load_equirect;
    use shadeloom_techniques::precompute::lights::LightOptions;
    use shadeloom_techniques::precompute::lights_fit::LitSh;
    use shadeloom_techniques::sh_lights::{ShLights, params_from_bake};

    fn args(output: Option<PathBuf>, json: bool) -> BakeShArgs {
        BakeShArgs {
            env: PathBuf::from(concat!(
                env!("CARGO_MANIFEST_DIR"),
                "/../../assets/hdri/sunrise_256x128.hdr"
            )),
            order: 2,
            window: WindowArg::None,
            window_width: None,
            json,
            output,
            extract_lights: Some(2),
            input: InputArgs::default(),
        }
    }

    #[test]
    fn extracted_lights_land_in_ron_and_json_as_the_library_bakes_them() {
        let (sh, window, lights) = bake_sh_lit(&args(None, true)).expect("bake");
        let env = load_equirect(&args(None, true).env).expect("hdri").image;
        let opts = LightOptions {
            max_lights: 2,
            ..LightOptions::default()
        };
        let lit = LitSh::bake(&env, &opts).expect("bake");
        assert_eq!((sh.clone(), window), (lit.sh.clone(), Window::None));
        assert_eq!(lights, lit.lights);
        assert!(!lights.is_empty());
        // JSON: the coefficients plus the lights, parseable.
        let text = json_with_lights(&sh_json_text(&sh).expect("json"), &lights).expect("json");
        let v: serde_json::Value = serde_json::from_str(&text).expect("valid json");
        assert_eq!(v["coefficients"].as_array().map(Vec::len), Some(9));
        assert_eq!(v["lights"].as_array().map(Vec::len), Some(lights.len()));
        assert_eq!(v["lights"][0]["texels"], lights[0].texels);
        // RON: loads as the sh-lights node's parameters and equals the library's layout.
        let dir = std::env::temp_dir().join(format!("shadeloom-lights-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("tmp");
        let path = dir.join("sun.ron");
        run_bake_sh(args(Some(path.clone()), false)).expect("run");
        let params = std::fs::read_to_string(&path).expect("ron");
        std::fs::remove_dir_all(&dir).ok();
        let text = format!(
            r#"Material(
    name: "baked sun",
    nodes: {{ "sun": (kind: "sh-lights", options: {{ "lights": {} }}, params: {params}) }},
    outputs: {{ "color": ("sun", "color") }},
)"#,
            lights.len()
        );
        let registry = shadeloom_techniques::registry();
        let graph = shadeloom_core::material::load_str(&text, "sun.ron", &registry)
            .unwrap_or_else(|e| panic!("{e}\n{text}"));
        let m = shadeloom_core::compile(&graph, &shadeloom_core::SceneInfo::default())
            .unwrap_or_else(|e| panic!("{e}"));
        let (c, l) = params_from_bake(&lit, lights.len());
        for (name, want) in [("coefficients", c), ("lights", l)] {
            let u = m
                .reflection
                .uniforms
                .iter()
                .find(|u| u.param == name)
                .expect("uniform");
            assert_eq!(u.default, want, "{name}");
        }
        assert!(ShLights::new(lights.len()).is_ok());
    }

    #[test]
    fn no_light_leaves_a_note_and_valid_ron() {
        let ron = ron_with_lights("{\n    \"coefficients\": [\n    ],\n}\n", &[]);
        assert!(ron.contains("use sh-eval") && ron.trim_end().ends_with('}'));
        assert!(!ron.contains("\"lights\""));
    }
}
