// A vec2 (the mesh UV) where Phong's vec3 base colour belongs.
use shadeloom_core::fluent::MaterialBuilder;
use shadeloom_techniques::fluent::*;

fn main() {
    let m = MaterialBuilder::new("uv as color");
    let lit = phong(m.normal()).base_color(m.uv0());
    m.color(lit.color);
}
