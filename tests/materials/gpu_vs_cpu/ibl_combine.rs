//! ibl-combine: alone on builtins and fed by env-lookups, against the CPU reference.

use super::env_lookup::reflect_scene;
use super::*;
use shadeloom_techniques::env_lookup::EnvLookup;
use shadeloom_techniques::ibl_combine::{IblCombine, ibl_combine};

#[test]
fn ibl_combine_matches_reference_alone_and_fed_by_env_lookups() {
    let Some(r) = test_renderer() else { return };
    let mut res = TextureResources::new(".");
    const CUBE: usize = 32;
    let cube = CubeImage::from_fn(CUBE, env_radiance);
    upload_cube(&r, &mut res, "@gvc_ibl_cube", &cube);
    let h = Harness::new(&r, reflect_scene(48)).unwrap();
    let (dp, sp) = (0.8, 0.6);

    // Alone, on exactly known inputs: base = @color.rgb, diffuse = @normal, specular = @view_dir.
    let mut g = Graph::new("ibl-alone");
    let base = color_rgb(&mut g);
    let c = g.add("combine", IblCombine);
    g.connect(base, c, "base")
        .connect(shadeloom_core::Builtin::NORMAL, c, "diffuse")
        .connect(shadeloom_core::Builtin::ViewDir, c, "specular")
        .set_param(c, "diffuse_percent", dp)
        .set_param(c, "specular_percent", sp);
    g.output("color", c.out("color"));
    let m = gpu_material(&r, &g, &mut res);
    let mut hs = reflect_scene(48);
    hs.color = tilted_scene(48).color;
    let h_alone = Harness::new(&r, hs).unwrap();
    case("ibl-combine on builtins", &h_alone, &m, LDR, |p| {
        Some(ibl_combine(p.color.xyz(), p.normal, p.view_dir, dp, sp).extend(1.0))
    });

    // The lecture's chain: diffuse = env(N) / pi, specular = env(R), base = a constant.
    let base = Vec3::new(0.8, 0.6, 0.4);
    let mut g = Graph::new("ibl-chain");
    let t = texture_node(&mut g, "map", "@gvc_ibl_cube", TextureDimension::Cube);
    let diffuse = g.add("diffuse", EnvLookup::irradiance_cube());
    let specular = g.add("specular", EnvLookup::mirror_cube());
    let c = g.add("combine", IblCombine);
    g.connect(t, diffuse, "map")
        .connect(t, specular, "map")
        .set_param(diffuse, "scale", [FRAC_1_PI; 3])
        .connect(base.to_array(), c, "base")
        .connect(diffuse.out("color"), c, "diffuse")
        .connect(specular.out("color"), c, "specular")
        .set_param(c, "diffuse_percent", dp)
        .set_param(c, "specular_percent", sp);
    g.output("color", c.out("color"));
    let m = gpu_material(&r, &g, &mut res);
    let (dn, sr) = (EnvLookup::irradiance_cube(), EnvLookup::mirror_cube());
    case("ibl-combine <- env-lookup cube (N, R)", &h, &m, HDR, |p| {
        let nd = dn.lookup_direction(p.normal, p.view_dir, p.view_rotation);
        let rd = sr.lookup_direction(p.normal, p.view_dir, p.view_rotation);
        if cube_edge_texels(nd, CUBE) < 1.5 || cube_edge_texels(rd, CUBE) < 1.5 {
            return None;
        }
        let d = rgb(cube.sample_bilinear(nd)) * FRAC_1_PI;
        let s = rgb(cube.sample_bilinear(rd));
        Some(ibl_combine(base, d, s, dp, sp).extend(1.0))
    });
}
