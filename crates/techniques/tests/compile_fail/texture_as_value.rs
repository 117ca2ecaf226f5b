// A texture where a value belongs: the albedo map must be sampled (`.sample(uv).rgb`) first.
use shadeloom_core::ColorSpace;
use shadeloom_core::fluent::MaterialBuilder;
use shadeloom_techniques::fluent::*;

fn main() {
    let m = MaterialBuilder::new("unsampled");
    let albedo = m.texture_2d("@bricks_albedo", ColorSpace::Srgb);
    let lit = phong(m.normal()).base_color(albedo);
    m.color(lit.color);
}
