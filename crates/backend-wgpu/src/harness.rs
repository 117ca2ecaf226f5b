//! GPU-vs-CPU comparison harness: render a material on a screen-filling quad whose every
//! per-pixel input is known in closed form, evaluate a CPU reference on the same inputs, and
//! compare pixel by pixel.
//!
//! Every vertex input is an [`Affine`] field of the pixel's normalized device coordinates
//! `(x, y)` in [-1, 1]^2 (`y` up): `value = origin + dx * x + dy * y`. The quad's four corners
//! carry the field's corner values, and because the field is affine, the rasterizer's
//! barycentric interpolation reproduces it exactly (up to float rounding) at every pixel centre,
//! in both triangles. The view-projection matrix is built so that the world-space position field
//! lands exactly on the viewport, while `camera_position` can be anywhere: the view direction
//! `normalize(camera - P)` and the light directions vary per pixel as in a real scene.
//!
//! ```no_run
//! use shadeloom_wgpu::{harness::*, test_renderer, TextureResources, GpuMaterial};
//! # fn demo(compiled: &shadeloom_core::CompiledMaterial) -> Result<(), Box<dyn std::error::Error>> {
//! let Some(renderer) = test_renderer() else { return Ok(()) };
//! let mut scene = HarnessScene::new(64, 64);
//! // Normals sweeping +-60 degrees around +Z in x and y.
//! scene.normal = Affine { origin: glam::Vec3::Z, dx: glam::Vec3::X * 1.7, dy: glam::Vec3::Y * 1.7 };
//! let material = GpuMaterial::from_compiled(&renderer, compiled, &mut TextureResources::new("."))?;
//! let harness = Harness::new(&renderer, scene)?;
//! let image = harness.render(&material)?;
//! let cmp = harness.compare(&image, |px| Some(px.normal.extend(1.0)));
//! cmp.check(2.0 / 255.0, 0.5 / 255.0)?;
//! # Ok(()) }
//! ```
//!
//! What the shader sees at a pixel ([`PixelInputs`]), matching core's emitted code:
//! `position` (world), `normal` and `tangent.xyz` (normalized per vertex, interpolated over the
//! pixel's triangle, normalized again; equal to the normalized field whenever the four corner
//! values have equal length), `tangent.w` (its sign), `uv0`, `uv1`, `color`, `occlusion`
//! (exact affine fields), `view_dir = normalize(camera - position)`, the light directions
//! (`normalize(light.xyz - position * light.w)`) and colors, and `view_rotation` (upper 3x3 of
//! the view matrix, a look-at from the camera to the position field's origin). Compare away from texture-filtering edges by
//! returning `None` from the reference for pixels to skip.

use crate::error::{ComparisonError, RenderError};
use crate::frame::{FrameUniform, Light, LightUniform, MAX_LIGHTS};
use crate::material::GpuMaterial;
use crate::renderer::{GpuMesh, Readback, RenderTarget, Renderer, TargetFormat};
use glam::{Mat3, Mat4, Vec2, Vec3, Vec4};
use shadeloom_assets::MeshData;
use std::ops::{Add, Mul};

/// `origin + dx * x + dy * y` over normalized device coordinates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Affine<T> {
    pub origin: T,
    pub dx: T,
    pub dy: T,
}

impl<T: Copy + Add<Output = T> + Mul<f32, Output = T>> Affine<T> {
    pub fn at(&self, x: f32, y: f32) -> T {
        self.origin + self.dx * x + self.dy * y
    }
}

impl<T: Copy + Mul<f32, Output = T>> Affine<T> {
    pub fn constant(v: T) -> Self {
        Affine {
            origin: v,
            dx: v * 0.0,
            dy: v * 0.0,
        }
    }
}

/// The quad and what it carries.
#[derive(Debug, Clone, PartialEq)]
pub struct HarnessScene {
    pub width: u32,
    pub height: u32,
    /// World position; `dx` and `dy` must not be parallel.
    pub position: Affine<Vec3>,
    pub normal: Affine<Vec3>,
    pub tangent: Affine<Vec4>,
    pub uv0: Affine<Vec2>,
    pub uv1: Affine<Vec2>,
    pub color: Affine<Vec4>,
    pub occlusion: Affine<f32>,
    pub camera_position: Vec3,
    pub lights: Vec<Light>,
    pub format: TargetFormat,
}

impl HarnessScene {
    /// The z = 0 square [-1, 1]^2 facing +Z, tangent +X (w = +1), UV (0, 0) at the top-left
    /// and (1, 1) at the bottom-right, white color, occlusion 1, the camera at (0, 0, 2), one
    /// white directional light from +Z, an `Rgba32Float` target.
    pub fn new(width: u32, height: u32) -> Self {
        let uv = Affine {
            origin: Vec2::splat(0.5),
            dx: Vec2::new(0.5, 0.0),
            dy: Vec2::new(0.0, -0.5),
        };
        HarnessScene {
            width,
            height,
            position: Affine {
                origin: Vec3::ZERO,
                dx: Vec3::X,
                dy: Vec3::Y,
            },
            normal: Affine::constant(Vec3::Z),
            tangent: Affine::constant(Vec4::new(1.0, 0.0, 0.0, 1.0)),
            uv0: uv,
            uv1: uv,
            color: Affine::constant(Vec4::ONE),
            occlusion: Affine::constant(1.0),
            camera_position: Vec3::new(0.0, 0.0, 2.0),
            lights: vec![Light::directional(Vec3::Z, Vec3::ONE)],
            format: TargetFormat::Rgba32Float,
        }
    }

    /// NDC of the centre of pixel (`px`, `py`), row 0 at the top.
    pub fn ndc(&self, px: u32, py: u32) -> Vec2 {
        Vec2::new(
            (px as f32 + 0.5) / self.width as f32 * 2.0 - 1.0,
            1.0 - (py as f32 + 0.5) / self.height as f32 * 2.0,
        )
    }

    fn basis(&self) -> Result<Mat4, RenderError> {
        let (dx, dy) = (self.position.dx, self.position.dy);
        let n = dx.cross(dy);
        if n.length_squared() < 1e-12 {
            return Err(RenderError::Material {
                material: "harness".into(),
                message: "the position field's dx and dy are parallel".into(),
            });
        }
        Ok(Mat4::from_cols(
            dx.extend(0.0),
            dy.extend(0.0),
            n.normalize().extend(0.0),
            self.position.origin.extend(1.0),
        ))
    }

    fn view(&self) -> Mat4 {
        crate::frame::Camera::look_at(self.camera_position, self.position.origin).view()
    }

    /// The frame block: `view_proj` maps the position field onto the viewport (depth 0.5).
    pub fn frame(&self) -> Result<FrameUniform, RenderError> {
        if self.lights.len() > MAX_LIGHTS {
            return Err(RenderError::TooManyLights(self.lights.len()));
        }
        let to_ndc = Mat4::from_cols(
            Vec4::X,
            Vec4::Y,
            Vec4::new(0.0, 0.0, 0.25, 0.0),
            Vec4::new(0.0, 0.0, 0.5, 1.0),
        );
        let view_proj = to_ndc * self.basis()?.inverse();
        let mut lights = [LightUniform::default(); MAX_LIGHTS];
        for (slot, l) in lights.iter_mut().zip(&self.lights) {
            *slot = l.uniform();
        }
        Ok(FrameUniform {
            view_proj,
            view: self.view(),
            model: Mat4::IDENTITY,
            normal_matrix: Mat4::IDENTITY,
            camera_position: self.camera_position.extend(1.0),
            lights,
        })
    }

    /// The quad: corners at NDC (-1, 1), (1, 1), (1, -1), (-1, -1), counter-clockwise on screen.
    pub fn mesh(&self) -> MeshData {
        let corners = [(-1.0, 1.0), (1.0, 1.0), (1.0, -1.0), (-1.0, -1.0)];
        let map = |f: &dyn Fn(f32, f32) -> Vec<f32>| -> Vec<Vec<f32>> {
            corners.iter().map(|&(x, y)| f(x, y)).collect()
        };
        let v3 = |a: &Affine<Vec3>| map(&|x, y| a.at(x, y).to_array().to_vec());
        let v4 = |a: &Affine<Vec4>| map(&|x, y| a.at(x, y).to_array().to_vec());
        let v2 = |a: &Affine<Vec2>| map(&|x, y| a.at(x, y).to_array().to_vec());
        MeshData {
            name: "harness quad".into(),
            positions: v3(&self.position)
                .iter()
                .map(|v| [v[0], v[1], v[2]])
                .collect(),
            normals: Some(
                v3(&self.normal)
                    .iter()
                    .map(|v| [v[0], v[1], v[2]])
                    .collect(),
            ),
            tangents: Some(
                v4(&self.tangent)
                    .iter()
                    .map(|v| [v[0], v[1], v[2], v[3]])
                    .collect(),
            ),
            uv0: Some(v2(&self.uv0).iter().map(|v| [v[0], v[1]]).collect()),
            uv1: Some(v2(&self.uv1).iter().map(|v| [v[0], v[1]]).collect()),
            colors: Some(
                v4(&self.color)
                    .iter()
                    .map(|v| [v[0], v[1], v[2], v[3]])
                    .collect(),
            ),
            occlusion: Some(
                corners
                    .iter()
                    .map(|&(x, y)| self.occlusion.at(x, y))
                    .collect(),
            ),
            indices: vec![0, 3, 2, 0, 2, 1],
        }
    }

    /// What the shader sees at pixel (`px`, `py`).
    pub fn inputs(&self, px: u32, py: u32) -> PixelInputs {
        let ndc = self.ndc(px, py);
        let (x, y) = (ndc.x, ndc.y);
        let position = self.position.at(x, y);
        let mut light_dirs = [Vec3::ZERO; MAX_LIGHTS];
        let mut light_colors = [Vec3::ZERO; MAX_LIGHTS];
        for (i, l) in self.lights.iter().enumerate().take(MAX_LIGHTS) {
            light_dirs[i] = l.direction_from(position);
            light_colors[i] = l.color();
        }
        PixelInputs {
            pixel: (px, py),
            ndc,
            position,
            normal: self.vertex_normalized(x, y, |x, y| self.normal.at(x, y)),
            tangent: {
                let t = self.tangent.at(x, y);
                let xyz = self.vertex_normalized(x, y, |x, y| self.tangent.at(x, y).truncate());
                xyz.extend(if t.w >= 0.0 { 1.0 } else { -1.0 })
            },
            uv0: self.uv0.at(x, y),
            uv1: self.uv1.at(x, y),
            color: self.color.at(x, y),
            occlusion: self.occlusion.at(x, y),
            view_dir: (self.camera_position - position).normalize_or_zero(),
            camera_position: self.camera_position,
            light_dirs,
            light_colors,
            view_rotation: Mat3::from_mat4(self.view()),
        }
    }
}

impl HarnessScene {
    /// A field normalized at the corners (as core's vertex stage normalizes normals and
    /// tangents), interpolated over the pixel's triangle, then normalized again (as its fragment
    /// stage does).
    fn vertex_normalized(&self, x: f32, y: f32, field: impl Fn(f32, f32) -> Vec3) -> Vec3 {
        let c = |cx: f32, cy: f32| field(cx, cy).normalize_or_zero();
        let (tl, tr, br, bl) = (c(-1.0, 1.0), c(1.0, 1.0), c(1.0, -1.0), c(-1.0, -1.0));
        let (s, t) = ((x + 1.0) * 0.5, (y + 1.0) * 0.5);
        // Triangles (tl, bl, br) below the tl-br diagonal and (tl, br, tr) above it.
        let v = if x + y <= 0.0 {
            bl * (1.0 - s - t) + br * s + tl * t
        } else {
            tl * (1.0 - s) + br * (1.0 - t) + tr * (s + t - 1.0)
        };
        v.normalize_or_zero()
    }
}

/// The analytic inputs at one pixel centre (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PixelInputs {
    pub pixel: (u32, u32),
    pub ndc: Vec2,
    pub position: Vec3,
    pub normal: Vec3,
    pub tangent: Vec4,
    pub uv0: Vec2,
    pub uv1: Vec2,
    pub color: Vec4,
    pub occlusion: f32,
    pub view_dir: Vec3,
    pub camera_position: Vec3,
    /// Unit vectors towards each light (zero for empty slots).
    pub light_dirs: [Vec3; MAX_LIGHTS],
    pub light_colors: [Vec3; MAX_LIGHTS],
    pub view_rotation: Mat3,
}

/// The outcome of a pixel-by-pixel comparison (all four channels).
#[derive(Debug, Clone, PartialEq)]
pub struct Comparison {
    pub max_abs: f32,
    pub mean_abs: f32,
    /// Pixel and values (GPU, CPU) of the largest difference.
    pub worst: Option<((u32, u32), Vec4, Vec4)>,
    pub compared: usize,
    pub skipped: usize,
    /// Pixels where the GPU or the reference gave NaN / Inf (these count as failures).
    pub non_finite: usize,
}

impl Comparison {
    /// Ok when `max_abs <= max`, `mean_abs <= mean`, at least one pixel was compared and none
    /// was non-finite; the error text says which bound failed and where.
    pub fn check(&self, max: f32, mean: f32) -> Result<(), ComparisonError> {
        if self.compared == 0 {
            return Err(ComparisonError::NothingCompared);
        }
        if self.non_finite > 0 {
            return Err(ComparisonError::NonFinite {
                non_finite: self.non_finite,
                compared: self.compared,
            });
        }
        if self.max_abs > max || self.mean_abs > mean {
            return Err(ComparisonError::Bounds {
                max_abs: self.max_abs,
                max,
                mean_abs: self.mean_abs,
                mean,
                worst: match self.worst {
                    Some(((x, y), gpu, cpu)) => format!("at ({x}, {y}): GPU {gpu}, CPU {cpu}"),
                    None => "none".into(),
                },
            });
        }
        Ok(())
    }
}

/// A harness scene on the GPU: its quad, frame block and target, reusable across materials.
#[derive(Debug)]
pub struct Harness<'r> {
    renderer: &'r Renderer,
    scene: HarnessScene,
    mesh: GpuMesh,
    frame: FrameUniform,
    target: RenderTarget,
}

impl<'r> Harness<'r> {
    pub fn new(renderer: &'r Renderer, scene: HarnessScene) -> Result<Self, RenderError> {
        let mesh = renderer.upload_mesh(&scene.mesh())?;
        let frame = scene.frame()?;
        let target = renderer.create_target(scene.width, scene.height, scene.format)?;
        Ok(Harness {
            renderer,
            scene,
            mesh,
            frame,
            target,
        })
    }

    pub fn scene(&self) -> &HarnessScene {
        &self.scene
    }

    /// Renders `material` (cleared to NaN-free black first) and reads the target back as linear
    /// floats.
    pub fn render(&self, material: &GpuMaterial) -> Result<image::Rgba32FImage, RenderError> {
        Ok(self.render_readback(material)?.to_linear_f32())
    }

    pub fn render_readback(&self, material: &GpuMaterial) -> Result<Readback, RenderError> {
        self.renderer
            .render(material, &self.mesh, &self.frame, &self.target, [0.0; 4])?;
        self.renderer.read_target(&self.target)
    }

    /// Compares `image` with `reference` evaluated at every pixel's inputs (`None` skips).
    pub fn compare(
        &self,
        image: &image::Rgba32FImage,
        reference: impl Fn(&PixelInputs) -> Option<Vec4>,
    ) -> Comparison {
        compare_image(&self.scene, image, reference)
    }
}

/// [`Harness::compare`] without a GPU harness (e.g. on a saved image).
pub fn compare_image(
    scene: &HarnessScene,
    image: &image::Rgba32FImage,
    reference: impl Fn(&PixelInputs) -> Option<Vec4>,
) -> Comparison {
    let mut cmp = Comparison {
        max_abs: 0.0,
        mean_abs: 0.0,
        worst: None,
        compared: 0,
        skipped: 0,
        non_finite: 0,
    };
    let mut sum = 0.0f64;
    for py in 0..image.height().min(scene.height) {
        for px in 0..image.width().min(scene.width) {
            let inputs = scene.inputs(px, py);
            let Some(cpu) = reference(&inputs) else {
                cmp.skipped += 1;
                continue;
            };
            let gpu = Vec4::from_array(image.get_pixel(px, py).0);
            if !gpu.is_finite() || !cpu.is_finite() {
                cmp.non_finite += 1;
                continue;
            }
            let d = (gpu - cpu).abs();
            let m = d.max_element();
            sum += f64::from(d.x + d.y + d.z + d.w) / 4.0;
            cmp.compared += 1;
            if cmp.worst.is_none() || m > cmp.max_abs {
                cmp.max_abs = m;
                cmp.worst = Some(((px, py), gpu, cpu));
            }
        }
    }
    if cmp.compared > 0 {
        cmp.mean_abs = (sum / cmp.compared as f64) as f32;
    }
    cmp
}
