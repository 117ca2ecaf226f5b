//! The checked-in variant table (`crates/techniques/data/variants.json`): what `shadeloom
//! report` measured for every variant, read by the error-budget selection
//! ([`shadeloom_core::link::select_variants`]). Regenerate with `shadeloom report -o DIR`,
//! which writes `DIR/variants.json`, and copy it here.

use shadeloom_core::link::{SelectError, VariantTable};

/// The table's text as checked in.
pub const VARIANTS_JSON: &str = include_str!("../../data/variants.json");

/// The checked-in table. (Core's errors carry node ids and positions for people and are built
/// once per failure, so they are not boxed; see core's crate attributes.)
#[allow(clippy::result_large_err)]
pub fn checked_in() -> Result<VariantTable, SelectError> {
    VariantTable::from_json(VARIANTS_JSON)
}

/// The options a budget may change in the variants of sweep `sweep`: the algorithm, never
/// what the data was made for (a normal map's encoding, an environment's mapping, an SH
/// order whose coefficient count the bake fixed). Nodes whose other options differ from every
/// measured row are not covered by the sweep.
pub fn selectable_options(sweep: &str) -> &'static [&'static str] {
    match sweep {
        "parallax-offset" => &[
            "variant",
            "steps",
            "layers",
            "min_layers",
            "max_layers",
            "linear_steps",
            "binary_steps",
        ],
        "perturb-normal" => &["frame"],
        "hemisphere-ambient" => &["form"],
        // The DFG term is the shader's choice; the diffuse term is what the bake made (a
        // cube or nine coefficients), so a budget keeps it.
        "pbr" => &["dfg"],
        _ => &[],
    }
}
