//! The frame uniform block (group 0, binding 0): camera, model transform and up to four lights.
//! Its layout is core's description ([`shadeloom_core::frame`]); this module only computes the
//! values from a [`Scene`] and hands them to [`FrameRecord::to_bytes`].

use crate::error::RenderError;
use glam::{Mat4, Vec3, Vec4};
use shadeloom_core::frame::{FrameRecord, LightRecord, spot_cone};

/// How many lights the frame block holds (core's `MAX_LIGHTS`).
pub const MAX_LIGHTS: usize = shadeloom_core::signature::MAX_LIGHTS as usize;

/// One light slot as the shader sees it.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct LightUniform {
    pub position: Vec4,
    /// rgb colour times intensity, w the range (0: none).
    pub color: Vec4,
    /// The spot cone record (`shadeloom_core::frame::LightField::Spot`; zero: none).
    pub spot: Vec4,
}

/// The frame record's values (core's [`FrameRecord`], in glam types).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrameUniform {
    pub view_proj: Mat4,
    pub view: Mat4,
    pub model: Mat4,
    pub normal_matrix: Mat4,
    pub camera_position: Vec4,
    pub lights: [LightUniform; MAX_LIGHTS],
}

impl FrameUniform {
    /// The block for `scene` seen through a target of aspect `width / height`.
    pub fn new(scene: &Scene, aspect: f32) -> Result<Self, RenderError> {
        if scene.lights.len() > MAX_LIGHTS {
            return Err(RenderError::TooManyLights(scene.lights.len()));
        }
        scene.camera.validate()?;
        let view = scene.camera.view();
        let proj = scene.camera.projection_matrix(aspect);
        let mut lights = [LightUniform::default(); MAX_LIGHTS];
        for (slot, light) in lights.iter_mut().zip(&scene.lights) {
            *slot = light.uniform();
        }
        Ok(FrameUniform {
            view_proj: proj * view,
            view,
            model: scene.model,
            normal_matrix: normal_matrix(scene.model),
            camera_position: scene.camera.eye.extend(1.0),
            lights,
        })
    }

    /// The bytes of the block as the GPU reads them, laid out by core's description.
    pub fn to_bytes(&self) -> Vec<u8> {
        let mut lights = [LightRecord::default(); MAX_LIGHTS];
        for (record, light) in lights.iter_mut().zip(&self.lights) {
            *record = LightRecord {
                position: light.position.to_array(),
                color: light.color.to_array(),
                spot: light.spot.to_array(),
            };
        }
        FrameRecord {
            view_proj: self.view_proj.to_cols_array_2d(),
            view: self.view.to_cols_array_2d(),
            model: self.model.to_cols_array_2d(),
            normal_matrix: self.normal_matrix.to_cols_array_2d(),
            camera_position: self.camera_position.to_array(),
            lights,
        }
        .to_bytes()
    }
}

/// The matrix that takes normals to world space (the mesh data's rule, one home).
pub use shadeloom_assets::mesh::normal_matrix;

/// A light in world space (KHR_lights_punctual's kinds; a range of 0 is none).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Light {
    /// `towards` points from the scene towards the light (need not be unit length).
    Directional { towards: Vec3, color: Vec3 },
    Point {
        position: Vec3,
        color: Vec3,
        range: f32,
    },
    /// Shines along `direction`; full inside `inner`, none outside `outer` (half angles, radians).
    Spot {
        position: Vec3,
        direction: Vec3,
        color: Vec3,
        range: f32,
        inner: f32,
        outer: f32,
    },
}

impl Light {
    pub fn directional(towards: Vec3, color: Vec3) -> Self {
        Light::Directional { towards, color }
    }

    /// A point light with no range.
    pub fn point(position: Vec3, color: Vec3) -> Self {
        Light::Point {
            position,
            color,
            range: 0.0,
        }
    }

    /// The frame record's slot (`color.w` the range, `spot` the cone).
    pub fn uniform(&self) -> LightUniform {
        match *self {
            Light::Directional { towards, color } => LightUniform {
                position: towards.normalize_or(Vec3::Y).extend(0.0),
                color: color.extend(0.0),
                spot: Vec4::ZERO,
            },
            Light::Point {
                position,
                color,
                range,
            } => LightUniform {
                position: position.extend(1.0),
                color: color.extend(range),
                spot: Vec4::ZERO,
            },
            Light::Spot {
                position,
                direction,
                color,
                range,
                inner,
                outer,
            } => LightUniform {
                position: position.extend(1.0),
                color: color.extend(range),
                spot: Vec4::from_array(spot_cone(direction.to_array(), inner, outer)),
            },
        }
    }

    /// Unit vector from `p` towards the light, as the shader computes it.
    pub fn direction_from(&self, p: Vec3) -> Vec3 {
        match *self {
            Light::Directional { towards, .. } => towards.normalize_or(Vec3::Y),
            Light::Point { position, .. } | Light::Spot { position, .. } => {
                (position - p).normalize_or_zero()
            }
        }
    }

    pub fn color(&self) -> Vec3 {
        match *self {
            Light::Directional { color, .. }
            | Light::Point { color, .. }
            | Light::Spot { color, .. } => color,
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Projection {
    /// Vertical field of view in radians.
    Perspective { fovy: f32, near: f32, far: f32 },
    /// Half the visible height in world units.
    Orthographic {
        half_height: f32,
        near: f32,
        far: f32,
    },
}

/// A look-at camera. Right-handed, depth 0..1 (WebGPU).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Camera {
    pub eye: Vec3,
    pub target: Vec3,
    pub up: Vec3,
    pub projection: Projection,
}

impl Camera {
    /// Checks what generated shaders rely on: a near plane in front of the eye (so every
    /// rasterized point is at least `near` from it and the view direction is never zero), a
    /// far plane beyond it, and an eye that is not the target.
    pub fn validate(&self) -> Result<(), RenderError> {
        let (near, far) = match self.projection {
            Projection::Perspective { near, far, .. } => (near, far),
            Projection::Orthographic { near, far, .. } => (near, far),
        };
        if !(near.is_finite() && far.is_finite() && near > 0.0 && far > near) {
            return Err(RenderError::Camera(format!(
                "near {near} and far {far} must be finite with 0 < near < far"
            )));
        }
        if !(self.eye.is_finite() && self.target.is_finite() && self.up.is_finite())
            || self.eye == self.target
        {
            return Err(RenderError::Camera(format!(
                "eye {} must differ from target {} (all finite)",
                self.eye, self.target
            )));
        }
        Ok(())
    }

    /// A 40 degree perspective camera at `eye` looking at `target`.
    pub fn look_at(eye: Vec3, target: Vec3) -> Self {
        Camera {
            eye,
            target,
            up: Vec3::Y,
            projection: Projection::Perspective {
                fovy: 40f32.to_radians(),
                near: 0.05,
                far: 100.0,
            },
        }
    }

    /// A camera on a sphere of radius `distance` around `target`; `yaw` turns about +Y from +Z
    /// towards +X, `pitch` lifts towards +Y (radians).
    pub fn orbit(target: Vec3, distance: f32, yaw: f32, pitch: f32) -> Self {
        let pitch = pitch.clamp(-1.55, 1.55);
        let dir = Vec3::new(
            yaw.sin() * pitch.cos(),
            pitch.sin(),
            yaw.cos() * pitch.cos(),
        );
        Self::look_at(target + dir * distance, target)
    }

    pub fn with_projection(mut self, projection: Projection) -> Self {
        self.projection = projection;
        self
    }

    pub fn view(&self) -> Mat4 {
        let forward = self.target - self.eye;
        // A view straight along `up` has no defined roll; pick another up rather than NaNs.
        let up = if forward.cross(self.up).length_squared() < 1e-12 {
            if self.up.z.abs() < 0.9 {
                Vec3::Z
            } else {
                Vec3::X
            }
        } else {
            self.up
        };
        glam::camera::rh::view::look_at_mat4(self.eye, self.target, up)
    }

    pub fn projection_matrix(&self, aspect: f32) -> Mat4 {
        let aspect = if aspect.is_finite() && aspect > 0.0 {
            aspect
        } else {
            1.0
        };
        match self.projection {
            Projection::Perspective { fovy, near, far } => {
                glam::camera::rh::proj::directx::perspective(fovy, aspect, near, far)
            }
            Projection::Orthographic {
                half_height,
                near,
                far,
            } => {
                let hw = half_height * aspect;
                glam::camera::rh::proj::directx::orthographic(
                    -hw,
                    hw,
                    -half_height,
                    half_height,
                    near,
                    far,
                )
            }
        }
    }
}

/// What one frame shows: camera, model transform and lights.
#[derive(Debug, Clone, PartialEq)]
pub struct Scene {
    pub camera: Camera,
    pub model: Mat4,
    pub lights: Vec<Light>,
}

impl Default for Scene {
    /// Camera at (0, 0, 3.5) looking at the origin, one white key light from the upper right front.
    fn default() -> Self {
        Scene {
            camera: Camera::look_at(Vec3::new(0.0, 0.0, 3.5), Vec3::ZERO),
            model: Mat4::IDENTITY,
            lights: vec![Light::directional(Vec3::new(0.5, 0.7, 0.6), Vec3::ONE)],
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Mat3;

    #[test]
    fn frame_block_matches_core_layout() {
        let frame = FrameUniform::new(&Scene::default(), 1.5).unwrap();
        let bytes = frame.to_bytes();
        assert_eq!(bytes.len() as u64, shadeloom_core::reflect::FRAME_SIZE);
        // camera_position sits after four mat4s; the first light after it.
        let f = |at: usize| f32::from_le_bytes(bytes[at..at + 4].try_into().unwrap());
        assert_eq!([f(256), f(260), f(264), f(268)], [0.0, 0.0, 3.5, 1.0]);
        let l = Vec3::new(0.5, 0.7, 0.6).normalize();
        assert_eq!([f(272), f(276), f(280), f(284)], [l.x, l.y, l.z, 0.0]);
        // color.w is the range: the default light has none (0); its spot record is zero (no
        // cone), as are the unused light slots after it.
        assert_eq!([f(288), f(292), f(296), f(300)], [1.0, 1.0, 1.0, 0.0]);
        assert!(bytes[304..].iter().all(|b| *b == 0));
        // A ranged spot light fills color.w and the cone record core describes.
        let spot = Light::Spot {
            position: Vec3::ZERO,
            direction: Vec3::NEG_Y,
            color: Vec3::ONE,
            range: 7.0,
            inner: 0.2,
            outer: 0.4,
        };
        let scene = Scene {
            lights: vec![spot],
            ..Scene::default()
        };
        let bytes = FrameUniform::new(&scene, 1.5).unwrap().to_bytes();
        let f = |at: usize| f32::from_le_bytes(bytes[at..at + 4].try_into().unwrap());
        assert_eq!(f(300), 7.0);
        let cone = spot_cone(Vec3::NEG_Y.to_array(), 0.2, 0.4);
        assert_eq!([f(304), f(308), f(312), f(316)], cone);
    }

    /// The vertex stage normalizes `normal_matrix * n` unguarded: the matrix must point like
    /// the inverse transpose, stay full rank and of order 1 for every model.
    #[test]
    fn normal_matrix_points_like_the_inverse_transpose_and_never_collapses() {
        let dirs = [
            Vec3::X,
            Vec3::Y,
            Vec3::Z,
            Vec3::new(0.3, -0.8, 0.5).normalize(),
        ];
        let rotation = Mat4::from_rotation_y(0.7) * Mat4::from_rotation_x(-0.4);
        for model in [
            rotation,
            rotation * Mat4::from_scale(Vec3::new(2.0, 0.5, 3.0)),
            Mat4::from_scale(Vec3::new(-1.0, 1.0, 1.0)) * rotation, // mirrored
            Mat4::from_scale(Vec3::splat(1e-20)) * rotation,
            Mat4::from_scale(Vec3::splat(1e20)) * rotation,
        ] {
            let got = normal_matrix(model);
            let want = model.inverse().transpose();
            for d in dirs {
                let g = got.transform_vector3(d);
                assert!(
                    g.is_finite() && g.length() > 1e-3 && g.length() < 2.0,
                    "{model} {g}"
                );
                let w = Mat3::from_mat4(want) * d;
                if w.is_finite() && w.length() > 0.0 {
                    assert!(
                        g.normalize().dot(w.normalize()) > 0.99999,
                        "{model}: {g} vs {w}"
                    );
                }
            }
        }
        // Flattened onto a plane, or not finite: the identity, never a zero normal.
        for model in [
            Mat4::from_scale(Vec3::new(1.0, 0.0, 1.0)),
            Mat4::ZERO,
            Mat4::from_scale(Vec3::new(f32::NAN, 1.0, 1.0)),
        ] {
            assert_eq!(normal_matrix(model), Mat4::IDENTITY);
        }
    }

    /// Fragment shaders normalize the view direction unguarded: the frame must refuse cameras
    /// whose near plane lets a rasterized point sit at the eye.
    #[test]
    fn frames_refuse_cameras_without_a_near_plane_in_front() {
        let mut scene = Scene::default();
        assert!(FrameUniform::new(&scene, 1.0).is_ok());
        for (near, far) in [(0.0, 10.0), (-1.0, 10.0), (1.0, 0.5), (f32::NAN, 10.0)] {
            for projection in [
                Projection::Perspective {
                    fovy: 0.7,
                    near,
                    far,
                },
                Projection::Orthographic {
                    half_height: 1.0,
                    near,
                    far,
                },
            ] {
                scene.camera.projection = projection;
                let err = FrameUniform::new(&scene, 1.0).expect_err("degenerate camera");
                assert!(err.to_string().contains("0 < near < far"), "{err}");
            }
        }
        scene.camera = Camera::look_at(Vec3::ONE, Vec3::ONE);
        assert!(FrameUniform::new(&scene, 1.0).is_err());
    }

    #[test]
    fn camera_handles_degenerate_up_and_aspect() {
        let cam = Camera::look_at(Vec3::new(0.0, 5.0, 0.0), Vec3::ZERO);
        assert!(cam.view().is_finite());
        assert!(cam.projection_matrix(0.0).is_finite());
        let orbit = Camera::orbit(Vec3::ZERO, 2.0, 0.0, 0.0);
        assert!((orbit.eye - Vec3::new(0.0, 0.0, 2.0)).length() < 1e-6);
        let clip = orbit.projection_matrix(1.0) * orbit.view() * Vec4::new(0.0, 0.0, 0.0, 1.0);
        assert!(clip.x.abs() < 1e-6 && clip.y.abs() < 1e-6);
        let z = clip.z / clip.w;
        assert!(z > 0.0 && z < 1.0, "WebGPU depth range, got {z}");
    }
}
