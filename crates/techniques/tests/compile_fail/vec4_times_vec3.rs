// Nothing narrows implicitly: a vec4 (the vertex colour) times a vec3 needs `.rgb()` first.
use shadeloom_core::fluent::MaterialBuilder;

fn main() {
    let m = MaterialBuilder::new("narrowing");
    let tinted = m.vertex_color() * m.normal();
    m.color(tinted);
}
