//! A glTF asset's own material, read for materials that name it: the texture roles `@mesh.*`
//! (the asset's images with their samplers), its factors and texture parameters as uniform
//! values, and `doubleSided`. The back end registers the textures and writes the values.
//!
//! Texture roles (a missing texture reads as the glTF default, so a material written for glTF
//! assets draws any mesh): `@mesh.base_color` (sRGB, default white), `@mesh.normal` (linear,
//! default flat), `@mesh.occlusion` (linear, white), `@mesh.metallic_roughness` (linear,
//! white), `@mesh.emissive` (sRGB, white; the factor defaults to black). The color space is the
//! asset's, whatever the binding says.
//!
//! Values ([`GltfMaterial::values`], written by the back end) into the uniform fields of these names when the
//! material has them (matched by name, as texture roles are):
//!
//! | field | glTF |
//! |---|---|
//! | `mesh_base_color_factor.value` (vec3 / vec4) | `baseColorFactor` |
//! | `mesh_emissive_factor.value` (vec3) | `emissiveFactor` |
//! | `mesh_metallic_factor.value`, `mesh_roughness_factor.value` | the factors |
//! | `mesh_normal.strength`, `mesh_normal_scale.value` | `normalTexture.scale` |
//! | `mesh_occlusion.strength`, `mesh_occlusion_strength.value` | `occlusionTexture.strength` |
//! | `mesh_<slot>_texcoord.value` (f32) | the slot's `texCoord` (0 or 1) |
//! | `mesh_<slot>_uv_row0.value`, `mesh_<slot>_uv_row1.value` (vec3) | the slot's `KHR_texture_transform` as the rows of `uv' = M (u, v, 1)` |
//!
//! so a `perturb-normal` node with id `mesh_normal` scales its tilt by the asset's normal scale.
//! `KHR_texture_transform` is read for every slot (for the normal and occlusion textures from
//! the raw extension JSON, which the `gltf` crate leaves unparsed there).
//!
//! `doubleSided` ([`double_sided`]): the mesh is drawn with a second copy of its triangles,
//! wound the other way, with negated normals and tangents (handedness too, so the bitangent
//! flips as well): the back-face-culled pipeline then draws each side once, the back side
//! with the normal facing the viewer, as glTF asks (no culling, normal flipped on back faces).

use super::MeshData;
use crate::error::{GltfImageError, MeshError};
use crate::texture::TextureData;
use shadeloom_core::Limits;
use shadeloom_core::input::AssetRoots;
use shadeloom_core::{FilterMode, WrapMode};
use std::path::Path;

/// The texture slots of a glTF material: role, sRGB, glTF default texel.
pub const MESH_TEXTURES: [(&str, bool, [f32; 4]); 5] = [
    ("@mesh.base_color", true, [1.0; 4]),
    ("@mesh.normal", false, [0.5, 0.5, 1.0, 1.0]),
    ("@mesh.occlusion", false, [1.0; 4]),
    ("@mesh.metallic_roughness", false, [1.0; 4]),
    ("@mesh.emissive", true, [1.0; 4]),
];

/// One texture of the asset's material.
#[derive(Debug, Clone)]
pub struct MeshTexture {
    /// RGBA8, with mips.
    pub data: TextureData,
    pub sampler: GltfSampler,
    /// The UV set (0 or 1).
    pub texcoord: u32,
    /// Rows of the 3x3 UV transform (`KHR_texture_transform`; identity without one).
    pub uv_rows: [[f32; 3]; 2],
}

/// What a material reads from a glTF asset's own material.
#[derive(Debug, Clone)]
pub struct GltfMaterial {
    pub name: String,
    pub double_sided: bool,
    /// By [`MESH_TEXTURES`] order; `None` where the asset has none.
    pub textures: [Option<MeshTexture>; 5],
    pub base_color_factor: [f32; 4],
    pub emissive_factor: [f32; 3],
    pub metallic_factor: f32,
    pub roughness_factor: f32,
    pub normal_scale: f32,
    pub occlusion_strength: f32,
}

impl Default for GltfMaterial {
    /// glTF's default material: what a mesh that is not a glTF asset reads.
    fn default() -> Self {
        GltfMaterial {
            name: String::new(),
            double_sided: false,
            textures: Default::default(),
            base_color_factor: [1.0; 4],
            emissive_factor: [0.0; 3],
            metallic_factor: 1.0,
            roughness_factor: 1.0,
            normal_scale: 1.0,
            occlusion_strength: 1.0,
        }
    }
}

const IDENTITY_UV: [[f32; 3]; 2] = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]];

/// `KHR_texture_transform`: the first two rows of `T(offset) R(rotation) S(scale)`, with the
/// extension's rotation `R = [cos -sin; sin cos]` (its GLSL columns `(cos, sin)`, `(-sin, cos)`).
pub fn uv_transform_rows(offset: [f32; 2], rotation: f32, scale: [f32; 2]) -> [[f32; 3]; 2] {
    let (s, c) = rotation.sin_cos();
    [
        [c * scale[0], -s * scale[1], offset[0]],
        [s * scale[0], c * scale[1], offset[1]],
    ]
}

/// The rows and UV set of a `KHR_texture_transform` object (absent fields at their defaults).
fn transform_from_json(
    extension: Option<&gltf::json::Value>,
    tex_coord: u32,
) -> ([[f32; 3]; 2], u32) {
    let Some(v) = extension else {
        return (IDENTITY_UV, tex_coord);
    };
    let pair = |key: &str, default: [f32; 2]| {
        v.get(key)
            .and_then(|a| a.as_array())
            .and_then(|a| Some([a.first()?.as_f64()? as f32, a.get(1)?.as_f64()? as f32]))
            .unwrap_or(default)
    };
    let rotation = v.get("rotation").and_then(|r| r.as_f64()).unwrap_or(0.0) as f32;
    let tex_coord = v
        .get("texCoord")
        .and_then(|t| t.as_u64())
        .map_or(tex_coord, |t| t as u32);
    (
        uv_transform_rows(pair("offset", [0.0; 2]), rotation, pair("scale", [1.0; 2])),
        tex_coord,
    )
}

/// How the asset samples a texture (glTF's sampler; unset filters get trilinear, as viewers
/// do). The back end makes the GPU sampler from it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct GltfSampler {
    pub wrap_u: WrapMode,
    pub wrap_v: WrapMode,
    pub mag_filter: FilterMode,
    pub min_filter: FilterMode,
    pub mipmap_filter: FilterMode,
}

impl GltfSampler {
    fn read(sampler: &gltf::texture::Sampler) -> Self {
        use gltf::texture::{MagFilter, MinFilter, WrappingMode};
        let wrap = |w: WrappingMode| match w {
            WrappingMode::ClampToEdge => WrapMode::ClampToEdge,
            WrappingMode::MirroredRepeat => WrapMode::MirrorRepeat,
            WrappingMode::Repeat => WrapMode::Repeat,
        };
        let (nearest, linear) = (FilterMode::Nearest, FilterMode::Linear);
        let mag_filter = match sampler.mag_filter() {
            Some(MagFilter::Nearest) => nearest,
            _ => linear,
        };
        let (min_filter, mipmap_filter) = match sampler.min_filter() {
            Some(MinFilter::Nearest) => (nearest, nearest),
            Some(MinFilter::Linear) => (linear, nearest),
            Some(MinFilter::NearestMipmapNearest) => (nearest, nearest),
            Some(MinFilter::LinearMipmapNearest) => (linear, nearest),
            Some(MinFilter::NearestMipmapLinear) => (nearest, linear),
            Some(MinFilter::LinearMipmapLinear) | None => (linear, linear),
        };
        GltfSampler {
            wrap_u: wrap(sampler.wrap_s()),
            wrap_v: wrap(sampler.wrap_t()),
            mag_filter,
            min_filter,
            mipmap_filter,
        }
    }
}

/// The images of a glTF document, decoded on demand from bytes read through bounded input:
/// the header's dimensions are checked against the limits before any pixel is decoded.
struct DecodedImages<'a> {
    doc: &'a gltf::Document,
    buffers: &'a [gltf::buffer::Data],
    limits: &'a Limits,
    roots: &'a AssetRoots,
}

impl DecodedImages<'_> {
    fn decode(&self, index: usize) -> Result<gltf::image::Data, GltfImageError> {
        let image = self
            .doc
            .images()
            .nth(index)
            .ok_or(GltfImageError::Missing)?;
        let bytes: Vec<u8> = match image.source() {
            gltf::image::Source::View { view, .. } => {
                let buffer = self
                    .buffers
                    .get(view.buffer().index())
                    .ok_or(GltfImageError::MissingBuffer)?;
                buffer
                    .get(view.offset()..view.offset().saturating_add(view.length()))
                    .ok_or(GltfImageError::BufferOverrun)?
                    .to_vec()
            }
            gltf::image::Source::Uri { uri, .. } => {
                super::gltf::read_uri(uri, self.limits, self.roots)?
            }
        };
        let reader = image::ImageReader::new(std::io::Cursor::new(&bytes))
            .with_guessed_format()
            .map_err(GltfImageError::Format)?;
        let (width, height) = reader.into_dimensions().map_err(GltfImageError::Header)?;
        let max = self.limits.max_image_dimension;
        if width > max || height > max {
            return Err(GltfImageError::TooLarge { width, height, max });
        }
        let decoded = image::load_from_memory(&bytes).map_err(GltfImageError::Decode)?;
        let rgba = decoded.to_rgba8();
        Ok(gltf::image::Data {
            pixels: rgba.into_raw(),
            format: gltf::image::Format::R8G8B8A8,
            width,
            height,
        })
    }
}

/// A decoded glTF image as RGBA8 (8-bit formats; 16-bit ones are cut to their high byte).
fn rgba8(image: &gltf::image::Data) -> Result<Vec<u8>, GltfImageError> {
    use gltf::image::Format;
    let p = &image.pixels;
    let out: Vec<u8> = match image.format {
        Format::R8 => p.iter().flat_map(|&r| [r, 0, 0, 255]).collect(),
        Format::R8G8 => p
            .chunks_exact(2)
            .flat_map(|c| [c[0], c[1], 0, 255])
            .collect(),
        Format::R8G8B8 => p
            .chunks_exact(3)
            .flat_map(|c| [c[0], c[1], c[2], 255])
            .collect(),
        Format::R8G8B8A8 => p.clone(),
        Format::R16G16B16A16 => p.chunks_exact(2).map(|c| c[1]).collect(),
        Format::R16G16B16 => p
            .chunks_exact(6)
            .flat_map(|c| [c[1], c[3], c[5], 255])
            .collect(),
        other => return Err(GltfImageError::PixelFormat(format!("{other:?}"))),
    };
    Ok(out)
}

impl GltfMaterial {
    /// The material of the first triangle primitive of the default scene of a `.gltf` / `.glb`
    /// file (an asset with several materials is read as that one); the default material when
    /// that primitive has none.
    pub fn load(path: &Path) -> Result<Self, MeshError> {
        let roots = AssetRoots::new(path.parent().unwrap_or(Path::new(".")));
        Self::load_with(path, &Limits::default(), &roots)
    }

    /// [`GltfMaterial::load`] with the file, its buffers and its images read through the
    /// bounded input of [`super::gltf`] (URIs inside `roots`), images decoded only after
    /// their header passed `limits`.
    pub fn load_with(path: &Path, limits: &Limits, roots: &AssetRoots) -> Result<Self, MeshError> {
        let err = |message: String| MeshError::Load {
            path: path.to_path_buf(),
            message,
        };
        let (doc, buffers) = super::gltf::import(path, limits, roots)?;
        let dir = path
            .parent()
            .filter(|p| !p.as_os_str().is_empty())
            .unwrap_or(Path::new("."));
        let image_roots = roots.rebased(dir);
        let images = DecodedImages {
            doc: &doc,
            buffers: &buffers,
            limits,
            roots: &image_roots,
        };
        let scene = doc
            .default_scene()
            .or_else(|| doc.scenes().next())
            .ok_or_else(|| err("no scene".into()))?;
        let mut stack: Vec<gltf::Node> = scene.nodes().collect();
        let mut found = None;
        while let Some(node) = stack.pop() {
            if let Some(mesh) = node.mesh()
                && let Some(p) = mesh
                    .primitives()
                    .find(|p| p.mode() == gltf::mesh::Mode::Triangles)
            {
                found = Some(p.material());
                break;
            }
            stack.extend(node.children());
        }
        let Some(m) = found else {
            return Ok(GltfMaterial::default());
        };
        let texture = |t: gltf::Texture, texcoord: u32, uv_rows, srgb: bool| {
            let index = t.source().index();
            let image_err = |e: GltfImageError| MeshError::GltfImage {
                path: path.to_path_buf(),
                index,
                error: Box::new(e),
            };
            let image = images.decode(index).map_err(image_err)?;
            let pixels = rgba8(&image).map_err(image_err)?;
            let data = TextureData::from_rgba8(image.width, image.height, pixels, srgb)
                .map_err(|e| image_err(e.into()))?
                .with_mips();
            Ok::<_, MeshError>(MeshTexture {
                data,
                sampler: GltfSampler::read(&t.sampler()),
                texcoord,
                uv_rows,
            })
        };
        let info = |i: gltf::texture::Info, srgb: bool| {
            let (rows, texcoord) = match i.texture_transform() {
                Some(t) => (
                    uv_transform_rows(t.offset(), t.rotation(), t.scale()),
                    t.tex_coord().unwrap_or(i.tex_coord()),
                ),
                None => (IDENTITY_UV, i.tex_coord()),
            };
            texture(i.texture(), texcoord, rows, srgb)
        };
        let pbr = m.pbr_metallic_roughness();
        let normal = m.normal_texture();
        let occlusion = m.occlusion_texture();
        Ok(GltfMaterial {
            name: m.name().unwrap_or("").to_string(),
            double_sided: m.double_sided(),
            normal_scale: normal.as_ref().map_or(1.0, |n| n.scale()),
            occlusion_strength: occlusion.as_ref().map_or(1.0, |o| o.strength()),
            textures: [
                pbr.base_color_texture()
                    .map(|i| info(i, true))
                    .transpose()?,
                normal
                    .map(|n| {
                        let (rows, set) = transform_from_json(
                            n.extension_value("KHR_texture_transform"),
                            n.tex_coord(),
                        );
                        texture(n.texture(), set, rows, false)
                    })
                    .transpose()?,
                occlusion
                    .map(|o| {
                        let (rows, set) = transform_from_json(
                            o.extension_value("KHR_texture_transform"),
                            o.tex_coord(),
                        );
                        texture(o.texture(), set, rows, false)
                    })
                    .transpose()?,
                pbr.metallic_roughness_texture()
                    .map(|i| info(i, false))
                    .transpose()?,
                m.emissive_texture().map(|i| info(i, true)).transpose()?,
            ],
            base_color_factor: pbr.base_color_factor(),
            emissive_factor: m.emissive_factor(),
            metallic_factor: pbr.metallic_factor(),
            roughness_factor: pbr.roughness_factor(),
        })
    }

    /// The uniform values of the module table, by field name.
    pub fn values(&self) -> Vec<(String, Vec<f32>)> {
        let mut v: Vec<(String, Vec<f32>)> = vec![
            (
                "mesh_base_color_factor.value".into(),
                self.base_color_factor.to_vec(),
            ),
            (
                "mesh_emissive_factor.value".into(),
                self.emissive_factor.to_vec(),
            ),
            (
                "mesh_metallic_factor.value".into(),
                vec![self.metallic_factor],
            ),
            (
                "mesh_roughness_factor.value".into(),
                vec![self.roughness_factor],
            ),
            ("mesh_normal.strength".into(), vec![self.normal_scale]),
            ("mesh_normal_scale.value".into(), vec![self.normal_scale]),
            (
                "mesh_occlusion.strength".into(),
                vec![self.occlusion_strength],
            ),
            (
                "mesh_occlusion_strength.value".into(),
                vec![self.occlusion_strength],
            ),
        ];
        for ((role, _, _), texture) in MESH_TEXTURES.iter().zip(&self.textures) {
            let slot = role.trim_start_matches("@mesh.");
            let (texcoord, rows) = texture
                .as_ref()
                .map_or((0, IDENTITY_UV), |t| (t.texcoord, t.uv_rows));
            v.push((format!("mesh_{slot}_texcoord.value"), vec![texcoord as f32]));
            v.push((format!("mesh_{slot}_uv_row0.value"), rows[0].to_vec()));
            v.push((format!("mesh_{slot}_uv_row1.value"), rows[1].to_vec()));
        }
        v
    }
}

/// `mesh` with a back side: a second copy of every triangle, wound the other way, with
/// negated normals and tangents (`w` too); see the module docs.
pub fn double_sided(mesh: &MeshData) -> MeshData {
    let mut back = mesh.clone();
    if let Some(n) = &mut back.normals {
        for v in n.iter_mut() {
            *v = v.map(|c| -c);
        }
    }
    if let Some(t) = &mut back.tangents {
        for v in t.iter_mut() {
            *v = v.map(|c| -c);
        }
    }
    for tri in back.indices.chunks_exact_mut(3) {
        tri.swap(1, 2);
    }
    let mut out = mesh.clone();
    let base = out.positions.len() as u32;
    out.positions.extend(back.positions);
    macro_rules! extend {
        ($($field:ident),*) => {$(
            if let (Some(d), Some(s)) = (&mut out.$field, back.$field) {
                d.extend(s);
            }
        )*};
    }
    extend!(normals, tangents, uv0, uv1, colors, occlusion);
    out.indices.extend(back.indices.iter().map(|i| i + base));
    out
}

/// A mesh argument (built-in name or file) with its glTF material: the asset's for `.gltf` /
/// `.glb` files (and, when it is double-sided, the mesh with its back side), glTF's default
/// material otherwise.
pub fn load_mesh_with_material(arg: &str) -> Result<(MeshData, GltfMaterial), MeshError> {
    let roots = AssetRoots::new(Path::new(arg).parent().unwrap_or(Path::new(".")));
    load_mesh_with_material_with(arg, &Limits::default(), &roots)
}

/// [`load_mesh_with_material`] under `limits`, glTF buffers and images inside `roots`.
pub fn load_mesh_with_material_with(
    arg: &str,
    limits: &Limits,
    roots: &AssetRoots,
) -> Result<(MeshData, GltfMaterial), MeshError> {
    let mesh = MeshData::from_arg_with(arg, limits, roots)?;
    let is_gltf = Path::new(arg)
        .extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| e.eq_ignore_ascii_case("gltf") || e.eq_ignore_ascii_case("glb"));
    if !is_gltf {
        return Ok((mesh, GltfMaterial::default()));
    }
    let material = GltfMaterial::load_with(Path::new(arg), limits, roots)?;
    let mesh = if material.double_sided {
        double_sided(&mesh)
    } else {
        mesh
    };
    Ok((mesh, material))
}
