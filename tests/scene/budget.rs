//! Error budgets over the checked-in variant table.

use super::*;
use shadeloom_core::link::{SelectError, VariantTable, select_variants};
use shadeloom_techniques::sweeps;

fn table() -> VariantTable {
    sweeps::table::checked_in().expect("crates/techniques/data/variants.json parses")
}

#[test]
fn checked_in_table_names_existing_variants_with_their_current_errors() {
    let table = table();
    let registry = shadeloom_techniques::registry();
    table
        .check(&registry)
        .expect("every row's kind takes its options");
    assert!(table.rows.len() >= 20, "{} rows", table.rows.len());
    // Every row is a variant a sweep measures today, with the same node and the same
    // errors: a sweep that changes makes this fail until `shadeloom report` rewrites the table.
    let all = sweeps::all(&root().join("assets/hdri")).expect("sweeps");
    for row in &table.rows {
        let sweep = all
            .iter()
            .find(|s| s.id == row.sweep)
            .unwrap_or_else(|| panic!("no sweep `{}`", row.sweep));
        let v = sweep
            .variants
            .iter()
            .find(|v| v.variant == row.variant)
            .unwrap_or_else(|| panic!("no variant `{}` in `{}`", row.variant, row.sweep));
        let node = v.node.as_ref().expect("a timed variant");
        assert_eq!(
            (&node.kind, &node.options),
            (&row.kind, &row.options),
            "{}",
            row.variant
        );
        for (m, e) in sweep.measures.iter().zip(&v.errors) {
            let stored = row.errors.get(&m.name).copied().flatten();
            match (stored, e) {
                (Some(a), Some(b)) => assert!(
                    (a - b).abs() <= 1e-9 * b.abs().max(1e-12),
                    "{} / {}: table {a}, sweep {b}",
                    row.variant,
                    m.name
                ),
                (a, b) => assert_eq!(a, *b, "{} / {}", row.variant, m.name),
            }
        }
        assert_eq!(
            row.selectable,
            sweeps::table::selectable_options(&row.sweep)
                .iter()
                .map(|s| s.to_string())
                .collect::<Vec<_>>()
        );
        assert!(row.cost.spirv_instructions > 100 && row.cost.gpu_ms > 0.0);
    }
}

#[test]
fn the_cheapest_variant_meeting_every_budget_is_chosen_and_explained() {
    let registry = shadeloom_techniques::registry();
    let table = table();
    let sc = scene_file("budgeted.ron");
    let g = material("brick_wall.ron");
    let s = select_variants(&g, &registry, &table, &sc).expect("a variant meets the budget");
    assert_eq!(s.choices.len(), 1);
    let c = &s.choices[0];
    assert_eq!(c.node.id, "pom");
    assert!(c.candidates.len() >= 10);
    let chosen = &c.candidates[c.chosen];
    assert!(chosen.meets);
    for (e, b) in chosen.errors.iter().zip(&c.budgets) {
        assert!(e.unwrap() <= b.max);
    }
    // Every candidate listed before it (cheaper) misses a budget.
    assert!(c.candidates[..c.chosen].iter().all(|x| !x.meets));
    assert!(
        c.candidates[..c.chosen]
            .iter()
            .all(|x| x.cost.gpu_ms <= chosen.cost.gpu_ms)
    );
    // The graph runs the chosen options; the channel (not selectable) stays the node's.
    let pom = s.graph.node(s.graph.find("pom").unwrap()).node.options();
    assert_eq!(pom.0.get("variant"), chosen.options.0.get("variant"));
    assert_eq!(
        pom.0.get("channel").map(|v| v.to_string()),
        Some("\"r\"".into())
    );
    let text = c.explain();
    assert!(text.contains("->") && text.contains("meets") && text.contains("over budget"));
    for cand in &c.candidates {
        assert!(text.contains(&cand.variants[0]), "{text}");
    }
    let compiled = compile(&s.graph, &sc);
    every_target(&compiled);

    // Mobile orders by loops and lookups first: with a budget every variant meets, the
    // cheapest is a single-lookup one without a loop.
    let lax = scene(
        r#"Scene(target: Mobile, budgets: [(sweep: "parallax-offset", measure: "mean err 60°", max: 1.0)])"#,
    );
    let s = select_variants(&g, &registry, &table, &lax).expect("lax budget");
    let c = &s.choices[0];
    assert_eq!(
        (
            c.candidates[c.chosen].cost.fragment_loops,
            c.candidates[c.chosen].cost.fragment_samples
        ),
        (0, 1)
    );
}

#[test]
fn budgets_that_cannot_be_met_or_name_nothing_are_errors() {
    let registry = shadeloom_techniques::registry();
    let table = table();
    let g = material("brick_wall.ron");
    let strict = scene(
        r#"Scene(budgets: [(sweep: "parallax-offset", measure: "max err 85°", max: 1e-12)])"#,
    );
    match select_variants(&g, &registry, &table, &strict) {
        Err(SelectError::Unmet { node, explanation }) => {
            assert_eq!(node.id, "pom");
            assert!(explanation.contains("relief 32+8"), "{explanation}");
        }
        other => panic!("{other:?}"),
    }
    let typo = scene(r#"Scene(budgets: [(sweep: "parallax-ofset", measure: "x", max: 1.0)])"#);
    let e = select_variants(&g, &registry, &table, &typo).expect_err("unknown sweep");
    assert!(
        e.to_string().contains("did you mean `parallax-offset`"),
        "{e}"
    );
    let typo =
        scene(r#"Scene(budgets: [(sweep: "parallax-offset", measure: "mean err 61°", max: 1.0)])"#);
    let e = select_variants(&g, &registry, &table, &typo).expect_err("unknown measure");
    assert!(e.to_string().contains("mean err 60°"), "{e}");
}

#[test]
fn variants_that_differ_in_data_are_never_swapped_in() {
    let registry = shadeloom_techniques::registry();
    let table = table();
    // SH: the coefficient count is baked, so an L2 node is only checked against L2's rows,
    // and the raw and Hann-windowed bakes share a shader: its error is the worse of the two.
    let mut g = Graph::new("sh");
    let sh = g.add(
        "sh",
        shadeloom_techniques::sh_eval::ShEval::irradiance(2).expect("L2"),
    );
    g.output("color", sh.out("color"));
    let budget = |max: f64| {
        scene(&format!(
            r#"Scene(budgets: [(sweep: "diffuse-ibl", measure: "mean rel err", max: {max})])"#
        ))
    };
    let s = select_variants(&g, &registry, &table, &budget(0.5)).expect("L2 meets 50 %");
    let c = &s.choices[0];
    assert_eq!(c.candidates.len(), 1);
    assert_eq!(c.candidates[0].variants, vec!["sh-l2", "sh-l2-hann"]);
    let hann = table
        .rows
        .iter()
        .find(|r| r.variant == "sh-l2-hann")
        .unwrap();
    assert_eq!(c.candidates[0].errors[0], hann.errors["mean rel err"]);
    assert!(select_variants(&g, &registry, &table, &budget(0.1)).is_err());
    // sh_uffizi.ron's coefficients are in the `direct` axes convention, which no row measures:
    // the budget covers no node, and says so.
    let s = select_variants(&material("sh_uffizi.ron"), &registry, &table, &budget(0.1))
        .expect("nothing to choose");
    assert!(s.choices.is_empty());
    assert!(
        s.diagnostics
            .iter()
            .any(|d| d.kind == shadeloom_core::DiagnosticKind::Unused)
    );
    // A normal map's encoding is data: only the frame may change.
    let g = material("gltf_ibl.ron");
    let sc = scene(
        r#"Scene(budgets: [(sweep: "perturb-normal", measure: "max err exact texels", max: 1.0)])"#,
    );
    let s = select_variants(&g, &registry, &table, &sc).expect("normal budget");
    let own = g.node(g.find("mesh_normal").unwrap()).node.options();
    for cand in &s.choices[0].candidates {
        assert_eq!(cand.options.0.get("encoding"), own.0.get("encoding"));
    }
    assert_eq!(s.choices[0].candidates.len(), 2);
}

/// `pbr`'s sweep: a budget changes only the DFG term (the diffuse term is the bake's data).
/// `gltf_pbr.ron` ships the table; a budget its fit meets picks the fit (cheaper: no table
/// lookup) and lets the table's texture go; a budget only the table meets keeps it; one
/// neither meets is an error. A material with the fit and no table bound is never given the
/// table: that candidate needs an input the material does not wire.
#[test]
fn a_budget_picks_the_pbr_dfg_variant() {
    let registry = shadeloom_techniques::registry();
    let table = table();
    let row = |variant: &str| {
        table
            .rows
            .iter()
            .find(|r| r.sweep == "pbr" && r.variant == variant)
            .unwrap_or_else(|| panic!("no pbr row `{variant}` in the checked-in table"))
    };
    let (lut, fit) = (row("cube + DFG table"), row("cube + Karis fit"));
    let error = |r: &shadeloom_core::link::VariantRow| r.errors["mean rel err"].unwrap();
    assert!(error(lut) < error(fit), "{} vs {}", error(lut), error(fit));
    assert!(fit.cost.fragment_samples < lut.cost.fragment_samples);
    let budget = |max: f64| {
        scene(&format!(
            r#"Scene(target: Mobile, budgets: [(sweep: "pbr", measure: "mean rel err", max: {max})])"#
        ))
    };
    let g = material("gltf_pbr.ron");
    let dfg_of = |s: &shadeloom_core::link::Selection| {
        let lit = s.graph.node(s.graph.find("lit").unwrap());
        (
            lit.node.options().0["dfg"].to_string(),
            lit.inputs.contains_key("dfg_map"),
        )
    };
    // Lax: the fit meets it and is cheaper on Mobile (one lookup fewer).
    let lax = budget(error(fit) * 1.5);
    let s = select_variants(&g, &registry, &table, &lax).expect("lax pbr budget");
    assert_eq!(s.choices.len(), 1);
    assert_eq!(
        s.choices[0].candidates.len(),
        2,
        "{}",
        s.choices[0].explain()
    );
    assert_eq!(dfg_of(&s), ("\"analytic\"".to_string(), false));
    let compiled = compile(&s.graph, &lax);
    assert!(
        compiled
            .reflection
            .textures()
            .all(|(_, d, _)| d.source != "@dfg"),
        "the table's texture is no longer bound"
    );
    every_target(&compiled);
    // Between the two: only the table meets it.
    let tight = budget((error(lut) + error(fit)) / 2.0);
    let s = select_variants(&g, &registry, &table, &tight).expect("tight pbr budget");
    assert_eq!(dfg_of(&s), ("\"lut\"".to_string(), true));
    every_target(&compile(&s.graph, &tight));
    // Control: below both.
    match select_variants(&g, &registry, &table, &budget(error(lut) / 2.0)) {
        Err(SelectError::Unmet { node, .. }) => assert_eq!(node.id, "lit"),
        other => panic!("{other:?}"),
    }
    // The fit without a table wired: the table's candidate is not offered.
    let text = std::fs::read_to_string(root().join("examples/materials/gltf_pbr.ron")).unwrap();
    let analytic = text
        .replace("\"dfg\": \"lut\"", "\"dfg\": \"analytic\"")
        .replace("\"dfg_map\": \"dfg_map\",", "")
        .replace(
            "\"dfg_map\": (source: \"@dfg\", color_space: \"linear\"),",
            "",
        );
    let g = shadeloom_core::material::load_str(&analytic, "gltf_pbr analytic", &registry)
        .expect("the fit variant loads");
    let s = select_variants(&g, &registry, &table, &lax).expect("lax");
    assert_eq!(
        s.choices[0].candidates.len(),
        1,
        "{}",
        s.choices[0].explain()
    );
    assert!(select_variants(&g, &registry, &table, &tight).is_err());
}
