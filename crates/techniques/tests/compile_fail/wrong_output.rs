// A misspelt output port: perturb-normal writes `normal` and `tangent_normal`.
use shadeloom_core::ColorSpace;
use shadeloom_core::fluent::MaterialBuilder;
use shadeloom_techniques::fluent::*;

fn main() {
    let m = MaterialBuilder::new("typo");
    let bump = perturb_normal(m.texture_2d("@bricks_normal", ColorSpace::Linear));
    m.color(bump.normals);
}
