// A misspelt input port: perturb-normal reads its map at `uv`, not `uvs`.
use shadeloom_core::ColorSpace;
use shadeloom_core::fluent::MaterialBuilder;
use shadeloom_techniques::fluent::*;

fn main() {
    let m = MaterialBuilder::new("typo");
    let normal_map = m.texture_2d("@bricks_normal", ColorSpace::Linear);
    let bump = perturb_normal(normal_map).uvs(m.uv1());
    m.color(bump.normal);
}
