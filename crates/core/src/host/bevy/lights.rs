//! The `bevy` hosts' lights: how Bevy's directional, point and spot lights become the frame
//! record's light slots (`crate::frame::LightField`) that the body reads.
//!
//! Per fragment, every light Bevy gives it competes for the slots: its directional lights
//! (`lights.directional_lights`, colour times illuminance times the camera's exposure) and the
//! point and spot lights of the fragment's cluster (`clustered_lights`, the loops of bevy_pbr
//! 0.20.1 `pbr_functions.wesl`: colour times intensity in candela, which Bevy's `light.rs`
//! makes from lumens / 4 pi, times the exposure; Bevy's range; a spot light's cone from Bevy's
//! axis, scale and offset, the same KHR_lights_punctual cone). The slots keep the brightest at
//! the fragment (the luminance of colour x falloff x cone, the falloff the body's lighting
//! nodes apply), brightest first, ties in Bevy's order (directional, then point, then spot).

use super::{LIGHT_COUNT, LIGHTS_FIELD};
use crate::frame::{LIGHT_STRUCT, LightField};
use crate::reflect::Reflection;
use std::fmt::Write as _;

/// Bevy's module that finds a fragment's cluster and its point and spot lights.
pub const CLUSTERED_FORWARD: &str = "bevy_pbr::render::clustered_forward";
/// The helpers [`super::write_surface_fill`]'s fill calls when the surface reads lights: a light's
/// brightness at a point (the luminance of its colour times the falloff and cone of
/// `punctual`, KHR_lights_punctual's, as the body's lighting nodes read them) and the
/// insertion that keeps the brightest in the surface's slots, brightest first.
const LIGHT_CHOICE_WGSL: &str =
    "// The lights Bevy gives this fragment (its directional lights, then its cluster's point and
// spot lights, Bevy's order), in the frame record's form; the body's slots keep the brightest
// here (luminance of colour x falloff x cone), brightest first, ties in Bevy's order.
fn shadeloom_light_brightness(light: Light, p: vec3<f32>) -> f32 {
    let to = light.position.xyz - p * light.position.w;
    let d2 = dot(to, to);
    var falloff = 1.0;
    if light.position.w > 0.0 {
        var window = 1.0;
        if light.color.w > 0.0 {
            let q = d2 / max(light.color.w * light.color.w, 1e-30);
            let s = saturate(1.0 - q * q);
            window = s * s;
        }
        falloff = window / max(d2, 1e-4);
    }
    let l = to * inverseSqrt(max(d2, 1e-30));
    let cone = saturate(dot(-l, light.spot.xyz) + light.spot.w + 1.0);
    return dot(light.color.rgb, vec3<f32>(0.2126, 0.7152, 0.0722)) * falloff * cone * cone;
}

struct ShadeloomLightSlots {
    lights: array<Light, LIGHT_SLOTS>,
    brightness: array<f32, LIGHT_SLOTS>,
}

fn shadeloom_keep_brightest(
    slots: ShadeloomLightSlots,
    light: Light,
    p: vec3<f32>,
) -> ShadeloomLightSlots {
    var out = slots;
    var moving = light;
    var b = shadeloom_light_brightness(light, p);
    for (var k = 0u; k < LIGHT_SLOTS; k = k + 1u) {
        if b > out.brightness[k] {
            let held = out.lights[k];
            let held_b = out.brightness[k];
            out.lights[k] = moving;
            out.brightness[k] = b;
            moving = held;
            b = held_b;
        }
    }
    return out;
}
";

/// The light-choice helpers, when `r`'s surface reads lights (before the fragment function).
pub(crate) fn write_light_helpers(w: &mut String, r: &Reflection) {
    if r.surface.iter().any(|f| f.name == LIGHTS_FIELD) {
        w.push('\n');
        w.push_str(&LIGHT_CHOICE_WGSL.replace("LIGHT_SLOTS", &format!("{LIGHT_COUNT}u")));
    }
}

/// Fills the surface's light slots (`surface_local.lights`), in the fragment function after
/// `surface_local` is declared: `mesh` is Bevy's `VertexOutput`.
pub(super) fn write_light_fill(w: &mut String, surface_local: &str) {
    // Unused slots stay zero (`var` is zero-initialized), as the body expects; their
    // brightness -1 lets any light in. Each field of the frame's light record from Bevy's.
    let light = |fields: [&str; 3]| {
        let mut out = String::new();
        for (field, value) in LightField::ALL.into_iter().zip(fields) {
            let _ = write!(out, "\n            {value}, // {}", field.name());
        }
        format!("{LIGHT_STRUCT}({out}\n        )")
    };
    let mut fields = [""; 3];
    for (slot, field) in fields.iter_mut().zip(LightField::ALL) {
        *slot = match field {
            LightField::Position => {
                "vec4<f32>(lights.directional_lights[i].direction_to_light, 0.0)"
            }
            // Colour times illuminance (lux) times the camera's exposure; no range.
            LightField::Color => {
                "vec4<f32>(lights.directional_lights[i].color.rgb * view.exposure, 0.0)"
            }
            LightField::Spot => "vec4<f32>(0.0)",
        };
    }
    let directional = light(fields);
    for (slot, field) in fields.iter_mut().zip(LightField::ALL) {
        *slot = match field {
            LightField::Position => "vec4<f32>((*b).position_radius.xyz, 1.0)",
            // Bevy's colour times intensity in candela (its lumens / 4 pi), times the
            // exposure; its range.
            LightField::Color => {
                "vec4<f32>((*b).color_inverse_square_range.rgb * view.exposure, (*b).range)"
            }
            LightField::Spot => "spot",
        };
    }
    let punctual = light(fields);
    let _ = writeln!(
        w,
        "    var light_slots: ShadeloomLightSlots;\n    \
         light_slots.brightness = array<f32, {LIGHT_COUNT}u>({});\n    \
         for (var i = 0u; i < lights.n_directional_lights; i = i + 1u) {{\n        \
         light_slots = shadeloom_keep_brightest(light_slots, {directional}, mesh.world_position.xyz);\n    }}\n    \
         // Bevy's point then spot lights of this fragment's cluster (pbr_functions.wesl's loops).\n    \
         let view_z = dot(vec4<f32>(view.view_from_world[0].z, view.view_from_world[1].z, \
         view.view_from_world[2].z, view.view_from_world[3].z), mesh.world_position);\n    \
         let cluster = clustered_forward::view_fragment_cluster_index(mesh.position.xy, view_z, \
         view.clip_from_view[3].w == 1.0);\n    \
         let ranges = clustered_forward::unpack_clusterable_object_index_ranges(cluster);\n    \
         for (var i = ranges.first_point_light_index_offset; i < ranges.first_rect_light_index_offset; i = i + 1u) {{\n        \
         let b = &clustered_lights.data[clustered_forward::get_clusterable_object_id(i)];\n        \
         var spot = vec4<f32>(0.0);\n        \
         if i >= ranges.first_spot_light_index_offset {{\n            \
         // Bevy's cone (light.rs): the axis from x, z and the sign flag, its scale and offset.\n            \
         var axis = vec3<f32>((*b).light_custom_data.x, 0.0, (*b).light_custom_data.y);\n            \
         axis.y = sqrt(max(0.0, 1.0 - axis.x * axis.x - axis.z * axis.z));\n            \
         if ((*b).flags & {SPOT_Y_NEGATIVE}) != 0u {{\n                axis.y = -axis.y;\n            }}\n            \
         spot = vec4<f32>(axis * (*b).light_custom_data.z, (*b).light_custom_data.w - 1.0);\n        }}\n        \
         light_slots = shadeloom_keep_brightest(light_slots, {punctual}, mesh.world_position.xyz);\n    }}\n    \
         {surface_local}.{LIGHTS_FIELD} = light_slots.lights;",
        vec!["-1.0"; LIGHT_COUNT as usize].join(", ")
    );
}

/// bevy_pbr 0.20.1 `mesh_view_types.wesl`'s `POINT_LIGHT_FLAGS_SPOT_LIGHT_Y_NEGATIVE`.
const SPOT_Y_NEGATIVE: &str = "(1u << 1u)";
