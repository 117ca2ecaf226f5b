//! The lights a standalone material's own vertex stage reads. Bevy binds its lights for the
//! fragment stage only, so where core's `bevy` host moves light-reading vertex-stage nodes
//! (`to-tangent-space` in brick_wall.ron) into its vertex stage, it binds a uniform of the
//! material's own (`BevyBindingKind::VertexLights`: the frame record's four light slots) that
//! this system fills each frame.
//!
//! The rule: the lights are chosen **once per material, at the origin of the first entity
//! drawing it** (the lowest `Entity` with `MeshMaterial3d` of that material; a material asset
//! shared by several meshes shares one choice), among the `DirectionalLight`s, `PointLight`s
//! and `SpotLight`s whose `RenderLayers` intersect that entity's: the four brightest there
//! (luminance of colour x distance falloff x cone, the measure the fragment stage's per-fragment
//! choice uses, src/.. core's `host/bevy/lights.rs`), brightest first, ties in Bevy's order
//! (directional, then point, then spot; by entity within a kind). In Bevy's units, as the
//! fragment stage's: colour x illuminance (lux) for a directional light, colour x intensity /
//! 4 pi (candela from lumens) for point and spot lights, their range, a spot's cone
//! (`shadeloom_core::frame::spot_cone` of its forward axis and half angles), all times the
//! exposure of the camera with the lowest `Camera::order`. The fragment stage keeps its own
//! per-fragment choice for the nodes that run there.

use crate::ShadeloomMaterial;
use bevy::camera::Exposure;
use bevy::camera::visibility::RenderLayers;
use bevy::prelude::*;
use shadeloom_core::frame::{LightRecord, MAX_LIGHTS, spot_cone};
use shadeloom_core::host::bevy::BevyBindingKind;
use shadeloom_techniques::punctual::{reference_cone, reference_falloff};

/// A light's record and its brightness at `p` (the fragment stage's measure): the luminance of
/// its colour times the `punctual` technique's falloff and cone, whose CPU references these are.
/// (They take the workspace's glam, not Bevy's.)
fn brightness(light: &LightRecord, p: Vec3) -> f32 {
    let position = glam::Vec4::from_array(light.position);
    let p = glam::Vec3::from_array(p.to_array());
    let to = position.truncate() - p * position.w;
    let l = to / to.length_squared().max(1e-30).sqrt();
    let falloff = reference_falloff(position, p, light.color[3]);
    let cone = reference_cone(glam::Vec4::from_array(light.spot), l);
    let [r, g, b, _] = light.color;
    (0.2126 * r + 0.7152 * g + 0.0722 * b) * falloff * cone
}

/// The records' bytes in the uniform's layout (the frame record's `Light`s, 48 bytes each).
fn light_bytes(lights: &[LightRecord]) -> Vec<u8> {
    let mut out = Vec::with_capacity(MAX_LIGHTS as usize * 48);
    for slot in 0..MAX_LIGHTS as usize {
        let l = lights.get(slot).copied().unwrap_or_default();
        for v in l.position.iter().chain(&l.color).chain(&l.spot) {
            out.extend(v.to_le_bytes());
        }
    }
    out
}

/// `lights` (in Bevy's order) reduced to the brightest [`MAX_LIGHTS`] at `p`, brightest first,
/// ties kept in order.
fn choose(mut lights: Vec<LightRecord>, p: Vec3) -> Vec<LightRecord> {
    let keyed: Vec<f32> = lights.iter().map(|l| brightness(l, p)).collect();
    let mut order: Vec<usize> = (0..lights.len()).collect();
    order.sort_by(|&a, &b| keyed[b].total_cmp(&keyed[a]));
    order.truncate(MAX_LIGHTS as usize);
    let chosen = order.iter().map(|&i| lights[i]).collect();
    lights.clear();
    chosen
}

type LightQuery<'w, 's, L> = Query<
    'w,
    's,
    (
        Entity,
        &'static L,
        &'static GlobalTransform,
        Option<&'static RenderLayers>,
    ),
>;

/// Fills every [`ShadeloomMaterial`]'s vertex-stage lights (module docs); a material is
/// touched only when its lights change.
pub(crate) fn fill_vertex_lights(
    meshes: Query<(
        Entity,
        &MeshMaterial3d<ShadeloomMaterial>,
        &GlobalTransform,
        Option<&RenderLayers>,
    )>,
    directional: LightQuery<DirectionalLight>,
    point: LightQuery<PointLight>,
    spot: LightQuery<SpotLight>,
    cameras: Query<(&Camera, Option<&Exposure>)>,
    mut materials: ResMut<Assets<ShadeloomMaterial>>,
) {
    let wanted: Vec<AssetId<ShadeloomMaterial>> = materials
        .iter()
        .filter(|(_, m)| {
            m.layout
                .iter()
                .any(|b| matches!(b.kind, BevyBindingKind::VertexLights { .. }))
        })
        .map(|(id, _)| id)
        .collect();
    if wanted.is_empty() {
        return;
    }
    let exposure = cameras
        .iter()
        .min_by_key(|(c, _)| c.order)
        .and_then(|(_, e)| e.copied())
        .unwrap_or_default()
        .exposure();
    let linear = |c: Color, k: f32| {
        let c = c.to_linear();
        [c.red * k, c.green * k, c.blue * k]
    };
    // A point or spot light's record: candela from lumens, at its translation.
    let punctual = |color: Color, lumens: f32, range: f32, t: &GlobalTransform, spot: [f32; 4]| {
        let [r, g, b] = linear(color, lumens / (4.0 * std::f32::consts::PI) * exposure);
        LightRecord {
            position: t.translation().extend(1.0).to_array(),
            color: [r, g, b, range],
            spot,
        }
    };
    for id in wanted {
        let Some((_, _, at, layers)) = meshes
            .iter()
            .filter(|(_, m, _, _)| m.0.id() == id)
            .min_by_key(|(e, _, _, _)| *e)
        else {
            continue;
        };
        let layers = layers.cloned().unwrap_or_default();
        let seen = |l: Option<&RenderLayers>| l.cloned().unwrap_or_default().intersects(&layers);
        let mut lights = Vec::new();
        let mut sorted = |mut v: Vec<(Entity, LightRecord)>| {
            v.sort_by_key(|(e, _)| *e);
            lights.extend(v.into_iter().map(|(_, l)| l));
        };
        sorted(
            directional
                .iter()
                .filter(|(_, _, _, l)| seen(*l))
                .map(|(e, d, t, _)| {
                    let [r, g, b] = linear(d.color, d.illuminance * exposure);
                    (
                        e,
                        LightRecord {
                            position: t.back().extend(0.0).to_array(),
                            color: [r, g, b, 0.0],
                            spot: [0.0; 4],
                        },
                    )
                })
                .collect(),
        );
        sorted(
            point
                .iter()
                .filter(|(_, _, _, l)| seen(*l))
                .map(|(e, p, t, _)| (e, punctual(p.color, p.intensity, p.range, t, [0.0; 4])))
                .collect(),
        );
        sorted(
            spot.iter()
                .filter(|(_, _, _, l)| seen(*l))
                .map(|(e, s, t, _)| {
                    let cone = spot_cone(t.forward().to_array(), s.inner_angle, s.outer_angle);
                    (e, punctual(s.color, s.intensity, s.range, t, cone))
                })
                .collect(),
        );
        let bytes = light_bytes(&choose(lights, at.translation()));
        if materials.get(id).is_some_and(|m| m.vertex_lights != bytes)
            && let Some(mut material) = materials.get_mut(id)
        {
            material.vertex_lights = bytes;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn point(x: f32, lumens: f32) -> LightRecord {
        LightRecord {
            position: [x, 0.0, 0.0, 1.0],
            color: [lumens, lumens, lumens, 0.0],
            spot: [0.0; 4],
        }
    }

    #[test]
    fn the_brightest_at_the_origin_come_first() {
        let sun = LightRecord {
            position: [0.0, 1.0, 0.0, 0.0],
            color: [0.5, 0.5, 0.5, 0.0],
            spot: [0.0; 4],
        };
        // At the origin: 1 / 1, 8 / 4 = 2, 0.5 (the sun), 1 / 9, 100 / 100 = 1 (tie with the
        // first, which comes first).
        let lights = vec![
            point(1.0, 1.0),
            point(2.0, 8.0),
            sun,
            point(3.0, 1.0),
            point(10.0, 100.0),
        ];
        let chosen = choose(lights.clone(), Vec3::ZERO);
        assert_eq!(chosen, vec![lights[1], lights[0], lights[4], lights[2]]);
        let bytes = light_bytes(&chosen[..1]);
        assert_eq!(bytes.len(), 4 * 48);
        assert_eq!(f32::from_le_bytes(bytes[0..4].try_into().unwrap()), 2.0);
        assert!(bytes[48..].iter().all(|b| *b == 0));
    }
}
