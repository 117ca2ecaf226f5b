//! What the render check reads and writes: the `scene.json` the root package's
//! `bevy_render_reference` test wrote (serde types), the mesh and textures made from it as
//! Bevy assets, and the images read back, decoded and saved.

use bevy::asset::RenderAssetUsages;
use bevy::image::{CompressedImageFormats, ImageSampler, ImageType, TextureFormatPixelInfo};
use bevy::mesh::{Indices, PrimitiveTopology};
use bevy::prelude::*;
use bevy::render::render_resource::{
    Extent3d, TextureDimension, TextureFormat, TextureViewDescriptor, TextureViewDimension,
};
use serde::Deserialize;
use std::path::{Path, PathBuf};

#[derive(Deserialize, Clone)]
pub struct Check {
    /// The wgpu back end and adapter that drew the references (none in a directory written
    /// before it was recorded).
    #[serde(default)]
    pub adapter: Option<AdapterSpec>,
    pub size: u32,
    pub clear: [f32; 4],
    pub camera: CameraSpec,
    pub model: [f32; 16],
    pub lights: Vec<LightSpec>,
    pub punctual: PunctualSpec,
    pub mesh: MeshSpec,
    pub flat_mesh: MeshSpec,
    pub cases: Vec<CaseSpec>,
}

/// wgpu's `AdapterInfo` as the reference writer saw it: `backend` is `Backend`'s `Debug`
/// name (`Vulkan`, `Gl`).
#[derive(Deserialize, Clone, Debug)]
pub struct AdapterSpec {
    pub backend: String,
    pub name: String,
    pub driver_info: String,
}

/// Bevy draws on the back end and adapter the references were drawn on. On the same texels,
/// wgpu's GL back end on llvmpipe draws the cube-map cases differently from its Vulkan back
/// end on lavapipe in a few pixels on short lines (measured, GL reference against Vulkan
/// reference: gltf_ibl 6 pixels over 3/255, worst 28; gltf_pbr 5, 15; ibl 31, 35;
/// ibl_subgraph 29, 48; mirror_cube 12, 130; every 2D case within 1/255), no difference of
/// the plugin's: a reference from the other back end fails here, saying so.
pub fn check_adapter(check: &Check, bevy: &bevy::render::renderer::RenderAdapterInfo) {
    let Some(reference) = &check.adapter else {
        panic!(
            "scene.json names no adapter: written by an older bevy_render_reference; run \
             render-check.sh (it writes the reference first)"
        );
    };
    let backend = format!("{:?}", bevy.backend);
    assert!(
        reference.backend == backend && reference.name == bevy.name,
        "the references were drawn on {} ({}, {}), Bevy draws on {backend} ({}, {}): write \
         them on Bevy's back end (WGPU_BACKEND picks it for both)",
        reference.backend,
        reference.name,
        reference.driver_info,
        bevy.name,
        bevy.driver_info
    );
}

#[derive(Deserialize, Clone)]
pub struct CameraSpec {
    pub eye: [f32; 3],
    pub target: [f32; 3],
    pub up: [f32; 3],
    pub fovy_degrees: f32,
    pub near: f32,
    pub far: f32,
}

#[derive(Deserialize, Clone)]
pub struct LightSpec {
    pub towards: [f32; 3],
    pub color: [f32; 3],
}

/// The `punctual` case's camera exposure and lights, in Bevy's units.
#[derive(Deserialize, Clone)]
pub struct PunctualSpec {
    pub ev100: f32,
    pub lights: Vec<PunctualLightSpec>,
}

#[derive(Deserialize, Clone)]
pub struct PunctualLightSpec {
    pub position: [f32; 3],
    /// A spot light's direction and inner and outer half angles; none for a point light.
    pub spot: Option<SpotSpec>,
    /// Linear RGB.
    pub color: [f32; 3],
    pub lumens: f32,
    pub range: f32,
}

#[derive(Deserialize, Clone)]
pub struct SpotSpec {
    pub direction: [f32; 3],
    pub inner: f32,
    pub outer: f32,
}

/// Spawns `light` moved by `offset` on `layer` as Bevy's `PointLight` or `SpotLight`, with
/// `lumens` as its intensity (the spec's, or a control's wrong one). No shadows: the
/// standalone material receives none.
pub fn spawn_punctual(
    commands: &mut Commands,
    light: &PunctualLightSpec,
    offset: Vec3,
    lumens: f32,
    layer: bevy::camera::visibility::RenderLayers,
) {
    let color = Color::linear_rgb(light.color[0], light.color[1], light.color[2]);
    let at = Transform::from_translation(Vec3::from_array(light.position) + offset);
    match &light.spot {
        None => commands.spawn((
            PointLight {
                color,
                intensity: lumens,
                range: light.range,
                radius: 0.0,
                shadow_maps_enabled: false,
                ..default()
            },
            at,
            layer,
        )),
        Some(spot) => commands.spawn((
            SpotLight {
                color,
                intensity: lumens,
                range: light.range,
                radius: 0.0,
                inner_angle: spot.inner,
                outer_angle: spot.outer,
                shadow_maps_enabled: false,
                ..default()
            },
            at.looking_to(Vec3::from_array(spot.direction), Vec3::Y),
            layer,
        )),
    };
}

#[derive(Deserialize, Clone)]
#[serde(rename_all = "PascalCase")]
pub struct MeshSpec {
    pub position: Vec<[f32; 3]>,
    pub normal: Vec<[f32; 3]>,
    pub tangent: Vec<[f32; 4]>,
    pub uv0: Vec<[f32; 2]>,
    pub uv1: Vec<[f32; 2]>,
    pub color: Vec<[f32; 4]>,
    #[serde(rename = "indices")]
    pub indices: Vec<u32>,
}

#[derive(Deserialize, Clone)]
pub struct CaseSpec {
    pub name: String,
    pub material: String,
    pub textures: Vec<TextureSpec>,
    /// How many of the scene's lights (the first ones) this case gives Bevy: those its
    /// picture depends on (Bevy's directional-light order is its own).
    pub lights: usize,
    /// Drawn on `flat_mesh`.
    pub flat_normals: bool,
    /// Lit by the scene's `punctual` lights (and no directional light), its camera at their
    /// EV100.
    #[serde(default)]
    pub punctual: bool,
    pub reference: String,
}

#[derive(Deserialize, Clone)]
pub struct TextureSpec {
    pub binding: String,
    pub dimension: String,
    pub width: u32,
    pub height: u32,
    pub layers: u32,
    pub format: String,
    pub file: String,
}

/// A convention broken on purpose: the picture must then differ from the reference.
pub fn reference_dir() -> PathBuf {
    std::env::var_os("SHADELOOM_BEVY_REFERENCE")
        .map(PathBuf::from)
        .unwrap_or_else(|| {
            Path::new(env!("CARGO_MANIFEST_DIR")).join("../../target/tmp/bevy-render-check")
        })
}

pub fn bevy_mesh(spec: &MeshSpec) -> Mesh {
    let mut mesh = Mesh::new(
        PrimitiveTopology::TriangleList,
        RenderAssetUsages::default(),
    );
    mesh.insert_attribute(Mesh::ATTRIBUTE_POSITION, spec.position.clone());
    mesh.insert_attribute(Mesh::ATTRIBUTE_NORMAL, spec.normal.clone());
    mesh.insert_attribute(Mesh::ATTRIBUTE_TANGENT, spec.tangent.clone());
    mesh.insert_attribute(Mesh::ATTRIBUTE_UV_0, spec.uv0.clone());
    mesh.insert_attribute(Mesh::ATTRIBUTE_UV_1, spec.uv1.clone());
    mesh.insert_attribute(Mesh::ATTRIBUTE_COLOR, spec.color.clone());
    mesh.insert_indices(Indices::U32(spec.indices.clone()));
    mesh
}

/// The reference's texels as a Bevy image (level 0; cube faces as six layers).
pub fn texture_image(dir: &Path, t: &TextureSpec, flip_rows: bool) -> Image {
    let format = match t.format.as_str() {
        "srgb8_alpha8" => TextureFormat::Rgba8UnormSrgb,
        "rgba8" => TextureFormat::Rgba8Unorm,
        "rgba32f" => TextureFormat::Rgba32Float,
        // f16 bytes: the wgpu renderer's rounding of the f32 texels, where its adapter cannot
        // filter f32 (the root package's tests/hosts/bevy_render.rs writes them).
        "rgba16f" => TextureFormat::Rgba16Float,
        other => panic!(
            "{}: texture format {other} is not used by this check",
            t.file
        ),
    };
    let mut data = std::fs::read(dir.join(&t.file)).unwrap_or_else(|e| panic!("{}: {e}", t.file));
    let row = t.width as usize * format.pixel_size().unwrap();
    assert_eq!(
        data.len(),
        row * t.height as usize * t.layers as usize,
        "{}",
        t.file
    );
    if flip_rows {
        data = data
            .chunks(row * t.height as usize)
            .flat_map(|layer| {
                layer
                    .chunks(row)
                    .rev()
                    .flatten()
                    .copied()
                    .collect::<Vec<_>>()
            })
            .collect();
    }
    let mut image = Image::new(
        Extent3d {
            width: t.width,
            height: t.height,
            depth_or_array_layers: t.layers,
        },
        TextureDimension::D2,
        data,
        format,
        RenderAssetUsages::RENDER_WORLD,
    );
    if t.dimension == "cube" {
        image.texture_view_descriptor = Some(TextureViewDescriptor {
            dimension: Some(TextureViewDimension::Cube),
            ..default()
        });
    }
    image
}

pub fn reference_pixels(dir: &Path, file: &str) -> Vec<u8> {
    let bytes = std::fs::read(dir.join(file)).unwrap_or_else(|e| {
        panic!(
            "{}: {e}; run render-check.sh (it writes the reference first)",
            dir.join(file).display()
        )
    });
    let image = Image::from_buffer(
        &bytes,
        ImageType::Extension("png"),
        CompressedImageFormats::NONE,
        true,
        ImageSampler::Default,
        RenderAssetUsages::MAIN_WORLD,
    )
    .unwrap();
    image.data.unwrap()
}
