//! The reflection's per-target names and stages, checked against the text each target's
//! writer produced: a name the reflection gives that the shader does not declare fails.

use super::{compile_with, example_materials, stem};
use shadeloom_core::Stage;
use shadeloom_core::back::{self, ShaderStage, Target};

fn declares(text: &str, name: &str) -> bool {
    text.split(|c: char| !(c.is_ascii_alphanumeric() || c == '_'))
        .any(|w| w == name)
}

#[test]
fn every_targets_names_are_declared_and_stages_are_the_users() {
    for path in example_materials() {
        let name = stem(&path);
        let m = compile_with(&path, "standalone");
        let r = &m.reflection;
        for target in Target::ALL {
            let names = r
                .targets
                .iter()
                .find(|t| t.target == target.name())
                .unwrap_or_else(|| panic!("{name}: no names for {target:?}"));
            assert_eq!(names.bindings.len(), r.bindings.len(), "{name} {target:?}");
            let files = back::write(&m, target).unwrap();
            let text_of = |stage: ShaderStage| {
                files
                    .iter()
                    .find(|f| f.stage == Some(stage) || f.stage.is_none())
                    .and_then(|f| f.contents.text())
                    .unwrap_or_default()
                    .to_string()
            };
            for (slot, b) in names.bindings.iter().zip(&r.bindings) {
                assert_eq!((slot.group, slot.binding), (b.group, b.binding));
                for (stage, n) in [
                    (ShaderStage::Vertex, &slot.vertex_name),
                    (ShaderStage::Fragment, &slot.fragment_name),
                ] {
                    if let Some(n) = n {
                        assert!(declares(&text_of(stage), n), "{name} {target:?}: {n}");
                        let s = match stage {
                            ShaderStage::Vertex => Stage::Vertex,
                            ShaderStage::Fragment => Stage::Fragment,
                        };
                        assert!(b.stages.contains(&s), "{name}: {} in {s:?}", b.name);
                    }
                }
                if matches!(target, Target::HlslSm51 | Target::HlslSm60)
                    && let (Some(register), Some(space)) = (&slot.register, slot.set)
                {
                    let decl = if space == 0 {
                        format!("register({register})")
                    } else {
                        format!("register({register}, space{space})")
                    };
                    assert!(
                        text_of(ShaderStage::Fragment).contains(&decl),
                        "{name}: {decl}"
                    );
                }
                // Metal: the argument the reflection names is the one the entry point declares
                // (naga's `[[user(fake0)]]` placeholder would be bound by nothing).
                if target == Target::Msl {
                    let argument = slot
                        .register
                        .as_ref()
                        .unwrap_or_else(|| panic!("{name}: {} has no MSL argument", b.name));
                    let text = text_of(ShaderStage::Fragment);
                    assert!(
                        text.contains(&format!("[[{argument}]]")),
                        "{name}: {argument}"
                    );
                    assert!(
                        !text.contains("[[user(fake"),
                        "{name}: unmapped MSL binding"
                    );
                }
                // GLSL names a block in every stage that uses it, and only there.
                if target == Target::GlslEs300
                    && !matches!(b.kind, shadeloom_core::reflect::BindingKind::Sampler { .. })
                {
                    assert_eq!(
                        slot.vertex_name.is_some(),
                        b.stages.contains(&Stage::Vertex),
                        "{name}: {} vertex",
                        b.name
                    );
                    assert_eq!(
                        slot.fragment_name.is_some(),
                        b.stages.contains(&Stage::Fragment),
                        "{name}: {} fragment",
                        b.name
                    );
                }
            }
        }
    }
}

/// The four materials, whose fragment stage does not read the frame block.
#[test]
fn the_frame_block_is_vertex_only_where_the_fragment_does_not_read_it() {
    for name in ["ao_texture", "hemisphere", "hemisphere_legacy", "sh_uffizi"] {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join(format!("examples/materials/{name}.ron"));
        let m = compile_with(&path, "standalone");
        let frame = &m.reflection.bindings[0];
        assert_eq!(frame.name, "frame");
        assert_eq!(frame.stages, [Stage::Vertex], "{name}");
        let fragment = back::write(&m, Target::GlslEs300).unwrap();
        assert!(
            !fragment[1].contents.text().unwrap().contains("Frame_block"),
            "{name}"
        );
    }
    let ibl = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/materials/ibl.ron");
    let m = compile_with(&ibl, "standalone");
    assert_eq!(
        m.reflection.bindings[0].stages,
        [Stage::Vertex, Stage::Fragment]
    );
    // ibl's specular cube is read at the `specular.lod` uniform (2.2): it needs mips.
    let specular = &m.reflection.sampling[1];
    assert!(specular.needs_mips);
    assert_eq!(specular.levels[0].uniform.as_deref(), Some("specular.lod"));
    assert_eq!(specular.levels[0].value, Some(2.2));
}
