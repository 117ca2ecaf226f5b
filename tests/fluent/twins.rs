//! Every example material of `examples/materials/`, composed in Rust with the fluent API: the
//! same nodes under the same ids (so the reflection names the same uniforms), the same
//! options, parameters and connections as the RON file.

use shadeloom_core::fluent::MaterialBuilder;
use shadeloom_core::{AddressMode, ColorSpace, Graph};
use shadeloom_techniques::ao_modulate::AoModulate;
use shadeloom_techniques::env_lookup::Mapping;
use shadeloom_techniques::fluent::*;
use shadeloom_techniques::hemisphere_ambient::HemisphereAmbient;
use shadeloom_techniques::parallax_offset::ParallaxOffset;
use shadeloom_techniques::perturb_normal::PerturbNormal;
use shadeloom_techniques::texture_sample::TextureSample;

pub type Twin = fn() -> Result<Graph, Box<dyn std::error::Error>>;

/// (file stem in examples/materials, its twin).
pub const TWINS: &[(&str, Twin)] = &[
    ("ao_ambient", ao_ambient),
    ("ao_off", ao_off),
    ("ao_texture", ao_texture),
    ("brick_wall", brick_wall),
    ("brick_wall_bump_only", brick_wall_bump_only),
    ("gltf_ibl", gltf_ibl),
    ("gltf_pbr", gltf_pbr),
    ("hemisphere", hemisphere_cosine),
    ("hemisphere_legacy", hemisphere_legacy),
    ("ibl", ibl),
    ("ibl_subgraph", ibl_subgraph),
    ("mirror_cube", mirror_cube),
    ("mirror_equirect", mirror_equirect),
    ("sh_uffizi", sh_uffizi),
];

type Made = Result<Graph, Box<dyn std::error::Error>>;

/// 1/pi as the RON files write it (`0.31830988`), digit for digit: the twins set the same f32.
#[allow(clippy::approx_constant)]
const ONE_OVER_PI: f32 = 0.31830988;

/// Hemisphere ambient times albedo, occluded by the vertex AO at `strength`, plus Lambert.
fn ao_vertex(name: &str, strength: f32) -> Made {
    let m = MaterialBuilder::new(name);
    let albedo = m.uniform([0.75, 0.72, 0.68]).named("albedo");
    let sky = hemisphere(m.normal())
        .sky_color([0.55, 0.65, 0.85])
        .ground_color([0.22, 0.19, 0.16])
        .named("sky");
    let ambient = (sky.color * albedo).named("ambient");
    let n_dot_l = m.normal().dot(m.light_dir(0)).named("n_dot_l");
    let lambert = n_dot_l.max(0.0).named("lambert");
    let irradiance = (m.light_color(0) * lambert).named("irradiance");
    let direct = (irradiance * albedo).named("direct");
    let ao = m
        .node(AoModulate::vertex())
        .ambient(ambient)
        .direct(direct)
        .strength(strength)
        .named("ao");
    m.color(ao.color);
    Ok(m.finish()?)
}

fn ao_ambient() -> Made {
    ao_vertex("ao ambient", 1.0)
}

fn ao_off() -> Made {
    ao_vertex("ao off", 0.0)
}

fn ao_texture() -> Made {
    let m = MaterialBuilder::new("ao texture");
    let ao_map = m
        .texture_2d("@white", ColorSpace::Linear)
        .address(AddressMode::Clamp)
        .named("ao_map");
    let albedo = m.uniform([0.75, 0.72, 0.68]).named("albedo");
    let sky = m.node(HemisphereAmbient::cosine()).named("sky");
    let ambient = (sky.color * albedo).named("ambient");
    let ao = m
        .node(AoModulate::texture(0))
        .ambient(ambient)
        .ao_map(ao_map)
        .uv(m.uv1())
        .named("ao");
    m.color(ao.color);
    Ok(m.finish()?)
}

fn brick_wall() -> Made {
    let m = MaterialBuilder::new("brick wall");
    let albedo = m
        .texture_2d("@bricks_albedo", ColorSpace::Srgb)
        .named("albedo");
    let normal_map = m
        .texture_2d("@bricks_normal", ColorSpace::Linear)
        .named("normal_map");
    let height_map = m
        .texture_2d("@bricks_height", ColorSpace::Linear)
        .named("height_map");
    let tbn = to_tangent_space(&m, 1)?.named("tbn");
    let pom = parallax(ParallaxOffset::occlusion(8, 32)?, height_map, tbn.view)
        .scale(0.04)
        .bias(0.04)
        .named("pom");
    let bump = perturb_normal(normal_map)
        .with(|n| n.space(shadeloom_techniques::perturb_normal::Space::Tangent))
        .uv(pom.uv)
        .named("bump");
    let base = m
        .node(TextureSample::grad())
        .texture(albedo)
        .uv(pom.uv)
        .named("base");
    let lit = phong(bump.normal)
        .view(tbn.view)
        .light(0, tbn.light[0])
        .base_color(base.rgb)
        .specular_color([0.25, 0.25, 0.25])
        .exponent(24.0)
        .ambient([0.08, 0.08, 0.08])
        .named("lit");
    m.color(lit.color);
    Ok(m.finish()?)
}

fn brick_wall_bump_only() -> Made {
    let m = MaterialBuilder::new("brick wall (bump only)");
    let albedo = m
        .texture_2d("@bricks_albedo", ColorSpace::Srgb)
        .named("albedo");
    let normal_map = m
        .texture_2d("@bricks_normal", ColorSpace::Linear)
        .named("normal_map");
    let bump = m.node(PerturbNormal::new()).map(normal_map).named("bump");
    let base = texture_sample(albedo).named("base");
    let lit = phong(bump.normal)
        .base_color(base.rgb)
        .specular_color([0.25, 0.25, 0.25])
        .exponent(24.0)
        .ambient([0.08, 0.08, 0.08])
        .named("lit");
    m.color(lit.color);
    Ok(m.finish()?)
}

fn gltf_ibl() -> Made {
    let m = MaterialBuilder::new("gltf ibl");
    let base_color_map = m
        .texture_2d("@mesh.base_color", ColorSpace::Srgb)
        .named("base_color_map");
    let normal_map = m
        .texture_2d("@mesh.normal", ColorSpace::Linear)
        .named("normal_map");
    let occlusion_map = m
        .texture_2d("@mesh.occlusion", ColorSpace::Linear)
        .named("occlusion_map");
    let irradiance_map = m
        .texture_cube("@irradiance", ColorSpace::Linear)
        .named("irradiance_map");
    let specular_map = m
        .texture_cube("@specular", ColorSpace::Linear)
        .named("specular_map");
    let factor = m.uniform([1.0, 1.0, 1.0]).named("mesh_base_color_factor");
    let row0 = m.uniform([1.0, 0.0, 0.0]).named("mesh_base_color_uv_row0");
    let row1 = m.uniform([0.0, 1.0, 0.0]).named("mesh_base_color_uv_row1");
    // uv' = (row0 . (u, v, 1), row1 . (u, v, 1)), the base colour's texture transform.
    let uv0 = m.uv0().split().named("uv_split");
    let uvw = m.vec3(uv0.x, uv0.y, 1.0).named("uvw");
    let uv = m
        .vec2(row0.dot(uvw).named("u"), row1.dot(uvw).named("v"))
        .named("uv");
    let base_texel = base_color_map.sample(uv).named("base_texel");
    let base = (base_texel.rgb * factor).named("base");
    let mesh_normal = perturb_normal(normal_map).uv(uv).named("mesh_normal");
    let diffuse = env_lookup(irradiance_map)
        .normal(mesh_normal.normal)
        .scale([ONE_OVER_PI; 3])
        .named("diffuse");
    let specular = env_lookup(specular_map)
        .reflect()
        .explicit_lod()
        .normal(mesh_normal.normal)
        .lod(2.2)
        .named("specular");
    let ibl = ibl_combine(base, diffuse.color)
        .specular(specular.color)
        .diffuse_percent(1.0)
        .specular_percent(0.25)
        .named("ibl");
    let occluded = m
        .node(AoModulate::texture(0))
        .ambient(ibl.color)
        .ao_map(occlusion_map)
        .uv(uv)
        .named("mesh_occlusion");
    m.color(occluded.color);
    Ok(m.finish()?)
}

fn gltf_pbr() -> Made {
    let m = MaterialBuilder::new("gltf pbr");
    let map = |source: &str, space: ColorSpace, id: &str| m.texture_2d(source, space).named(id);
    let base_color_map = map("@mesh.base_color", ColorSpace::Srgb, "base_color_map");
    let mr_map = map(
        "@mesh.metallic_roughness",
        ColorSpace::Linear,
        "metallic_roughness_map",
    );
    let normal_map = map("@mesh.normal", ColorSpace::Linear, "normal_map");
    let occlusion_map = map("@mesh.occlusion", ColorSpace::Linear, "occlusion_map");
    let emissive_map = map("@mesh.emissive", ColorSpace::Srgb, "emissive_map");
    let irradiance_map = m
        .texture_cube("@irradiance", ColorSpace::Linear)
        .named("irradiance_map");
    let specular_map = m
        .texture_cube("@specular_ggx", ColorSpace::Linear)
        .named("specular_map");
    let dfg_map = m.texture_2d("@dfg", ColorSpace::Linear).named("dfg_map");
    let factor = m.uniform([1.0, 1.0, 1.0]).named("mesh_base_color_factor");
    let metallic_factor = m.uniform(1.0).named("mesh_metallic_factor");
    let roughness_factor = m.uniform(1.0).named("mesh_roughness_factor");
    let strength = m.uniform(1.0).named("mesh_occlusion_strength");
    let emissive_factor = m.uniform([0.0, 0.0, 0.0]).named("mesh_emissive_factor");
    let row0 = m.uniform([1.0, 0.0, 0.0]).named("mesh_base_color_uv_row0");
    let row1 = m.uniform([0.0, 1.0, 0.0]).named("mesh_base_color_uv_row1");
    let uv0 = m.uv0().split().named("uv_split");
    let uvw = m.vec3(uv0.x, uv0.y, 1.0).named("uvw");
    let uv = m
        .vec2(row0.dot(uvw).named("u"), row1.dot(uvw).named("v"))
        .named("uv");
    let base = (base_color_map.sample(uv).named("base_texel").rgb * factor).named("base");
    let mr = mr_map.sample(uv).named("mr_texel").rgba.split().named("mr");
    let roughness = (mr.y * roughness_factor).named("roughness");
    let metallic = (mr.z * metallic_factor).named("metallic");
    let mesh_normal = perturb_normal(normal_map).uv(uv).named("mesh_normal");
    let ao = occlusion_map.sample(uv).named("ao_texel");
    let t = strength.one_minus().named("occlusion_t");
    let occlusion = ao.r.mix(1.0, t).named("occlusion");
    let emissive_texel = emissive_map.sample(uv).named("emissive_texel");
    let emissive = (emissive_texel.rgb * emissive_factor).named("emissive");
    let lit = pbr(mesh_normal.normal)
        .with(|n| n.with_dfg(shadeloom_techniques::pbr::Dfg::Lut))
        .base_color(base)
        .metallic(metallic)
        .roughness(roughness)
        .occlusion(occlusion)
        .emissive(emissive)
        .specular_map(specular_map)
        .irradiance_map(irradiance_map)
        .dfg_map(dfg_map)
        .max_lod(5.0)
        .named("lit");
    m.color(lit.color);
    Ok(m.finish()?)
}

fn hemisphere_lit(name: &str, form: HemisphereAmbient) -> Made {
    let m = MaterialBuilder::new(name);
    let albedo = m.uniform([0.8, 0.8, 0.8]).named("albedo");
    let sky = m
        .node(form)
        .sky_color([0.60, 0.72, 0.95])
        .ground_color([0.25, 0.20, 0.15])
        .sky_direction([0.0, 1.0, 0.0])
        .named("sky");
    m.color((albedo * sky.color).named("lit"));
    Ok(m.finish()?)
}

fn hemisphere_cosine() -> Made {
    hemisphere_lit("hemisphere", HemisphereAmbient::cosine())
}

fn hemisphere_legacy() -> Made {
    hemisphere_lit("hemisphere legacy-sin", HemisphereAmbient::legacy_sin())
}

fn ibl() -> Made {
    let m = MaterialBuilder::new("ibl");
    let irradiance_map = m
        .texture_cube("@irradiance", ColorSpace::Linear)
        .named("irradiance_map");
    let specular_map = m
        .texture_cube("@specular", ColorSpace::Linear)
        .named("specular_map");
    let base = m.uniform([0.90, 0.60, 0.30]).named("base");
    let diffuse = env_lookup(irradiance_map)
        .scale([ONE_OVER_PI; 3])
        .named("diffuse");
    let specular = env_lookup(specular_map)
        .reflect()
        .explicit_lod()
        .lod(2.2)
        .named("specular");
    let combine = ibl_combine(base, diffuse.color)
        .specular(specular.color)
        .diffuse_percent(1.0)
        .specular_percent(0.35)
        .named("combine");
    m.color(combine.color);
    Ok(m.finish()?)
}

fn ibl_subgraph() -> Made {
    let m = MaterialBuilder::new("ibl subgraph");
    let base = m.uniform([0.90, 0.60, 0.30]).named("base");
    m.color(ibl_cube("ibl", base).color);
    Ok(m.finish()?)
}

fn mirror_cube() -> Made {
    let m = MaterialBuilder::new("mirror cube");
    let environment = m
        .texture_cube("@environment", ColorSpace::Linear)
        .named("environment");
    m.color(env_lookup(environment).reflect().named("mirror").color);
    Ok(m.finish()?)
}

fn mirror_equirect() -> Made {
    let m = MaterialBuilder::new("mirror equirect");
    let environment = m
        .texture_2d("@environment", ColorSpace::Linear)
        .address(AddressMode::Repeat)
        .named("environment");
    let mirror = env_lookup_2d(environment, Mapping::Equirect).named("mirror");
    m.color(mirror.color);
    Ok(m.finish()?)
}

/// The lecture's Uffizi Gallery table (L00, L1-1, L10, L11, L2-2, L2-1, L20, L21, L22).
const UFFIZI: [[f32; 4]; 9] = [
    [0.32, 0.31, 0.35, 0.0],
    [0.37, 0.37, 0.43, 0.0],
    [0.00, 0.00, 0.00, 0.0],
    [-0.01, -0.01, -0.01, 0.0],
    [-0.02, -0.02, -0.03, 0.0],
    [-0.01, -0.01, -0.01, 0.0],
    [-0.28, -0.28, -0.32, 0.0],
    [0.00, 0.00, 0.00, 0.0],
    [-0.24, -0.24, -0.28, 0.0],
];

fn sh_uffizi() -> Made {
    let m = MaterialBuilder::new("sh uffizi");
    let albedo = m.uniform([1.0, 1.0, 1.0]).named("albedo");
    let sh = sh_eval(&m, UFFIZI).scale(1.0).named("sh");
    m.color((albedo * sh.color).named("lit"));
    Ok(m.finish()?)
}
