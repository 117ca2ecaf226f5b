//! Per-node statistics (`shadeloom_core::stats`, `compile --stats`): for every example the rows
//! add up to the whole module, per stage to `inspect`'s counts and in SPIR-V to the material's
//! instruction count, and the nodes that do the work are the ones charged for it.

use super::*;
use shadeloom_core::inspect;
use shadeloom_core::stats::material_stats;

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
        // The nodes' own code is charged to them: some node row has SPIR-V and ALU.
        let nodes = stats.rows.iter().filter(|r| !r.node.starts_with('('));
        let (node_spirv, node_alu) = nodes.fold((0, 0), |(s, a), r| {
            (
                s + r.spirv_instructions,
                a + r.stages.values().map(|c| c.alu).sum::<usize>(),
            )
        });
        assert!(
            node_spirv > 0 && node_alu > 0,
            "{name}: nothing charged to a node\n{}",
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
