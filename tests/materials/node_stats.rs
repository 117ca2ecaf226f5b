//! Per-node statistics (`shadeloom_core::stats`, `compile --stats`): for every example the rows
//! add up to the whole module, per stage to `inspect`'s counts and in SPIR-V to the material's
//! instruction count, and the nodes that do the work are the ones charged for it.

use super::*;
use shadeloom_core::inspect;
use shadeloom_core::stats::{CORE_ROW, material_stats};

#[test]
fn per_node_stats_add_up_to_the_whole_module_for_every_example() {
    for path in example_materials() {
        let m = compile_file(&path);
        let stats = material_stats(&m).unwrap();
        let name = path.display();
        let spirv: usize = stats.rows.iter().map(|r| r.spirv_instructions).sum();
        assert_eq!(
            spirv,
            stats.spirv_instructions,
            "{name}: SPIR-V rows\n{}",
            stats.table()
        );
        assert_eq!(
            stats.spirv_instructions,
            back::spirv_size(&m).unwrap().instructions
        );
        for (stage, whole) in [
            ("vertex", inspect::vertex(&m)),
            ("fragment", inspect::fragment(&m)),
        ] {
            let total = stats.stage_total(stage);
            assert_eq!(
                total.implicit_samples, whole.implicit_samples,
                "{name} {stage}"
            );
            assert_eq!(total.level_samples, whole.level_samples, "{name} {stage}");
            assert_eq!(total.grad_samples, whole.grad_samples, "{name} {stage}");
            assert_eq!(total.derivatives, whole.derivatives, "{name} {stage}");
            assert_eq!(total.loops.len(), whole.loops, "{name} {stage}");
        }
        // Nodes, not core, carry the work: at least half the fragment ALU is a node's.
        let core_alu = stats
            .row(CORE_ROW)
            .and_then(|r| r.stages.get("fragment"))
            .map_or(0, |c| c.alu);
        let all_alu = stats.stage_total("fragment").alu;
        assert!(
            core_alu * 2 <= all_alu.max(1),
            "{name}: core {core_alu} of {all_alu}\n{}",
            stats.table()
        );
    }
}

#[test]
fn the_brick_wall_charges_its_march_and_samples_to_the_parallax_node() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/materials/brick_wall.ron");
    let stats = material_stats(&compile_file(&path)).unwrap();
    println!("{}", stats.table());
    let pom = stats.row("pom").expect("the parallax node has a row");
    let fragment = &pom.stages["fragment"];
    assert!(!fragment.loops.is_empty(), "the march is pom's loop");
    assert!(fragment.samples() > 0, "the height lookups are pom's");
    assert!(pom.uniforms > 0, "pom's scale and bias are its uniforms");
    // Nobody else samples the height map: the albedo and normal lookups are one each.
    let others: usize = stats
        .rows
        .iter()
        .filter(|r| r.node != "pom")
        .filter_map(|r| r.stages.get("fragment"))
        .map(|c| c.samples())
        .sum();
    assert_eq!(
        others + fragment.samples(),
        inspect::fragment(&compile_file(&path)).samples()
    );
}
