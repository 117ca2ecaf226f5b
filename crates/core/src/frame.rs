//! The frame record, described once: camera, model transform and lights, at group 0 binding 0
//! of every entry-point material. Everything else derives from [`FrameField`] and
//! [`LightField`]:
//!
//! - the WGSL structs ([`frame_wgsl`], [`light_wgsl`]) the emitter declares;
//! - the size and every offset ([`FRAME_SIZE`], [`FrameField::offset`]), which the
//!   reflection's `frame` layout reports and a test checks against naga's layouter;
//! - the bytes a back end uploads ([`FrameRecord::to_bytes`]);
//! - each host's mapping (three.js's built-ins, Bevy's view and lights): hosts `match` on the
//!   field enums, so a field added here is a compile error in every host that must fill it.
//!
//! Lights follow glTF's KHR_lights_punctual (the project's convention): `position.w == 0` is
//! directional (`xyz` points towards the light), `w == 1` a point or spot light at `xyz`;
//! `color.w` is the range (where the inverse-square falloff's window reaches zero; 0: none,
//! today's unbounded light); `spot` holds a spot light's cone (zero: no cone). Unused slots
//! hold zero colour. All world space.

use std::fmt::Write as _;
use std::sync::OnceLock;

/// How many lights the frame record holds.
pub const MAX_LIGHTS: u8 = 4;
/// The WGSL structs' and the variable's names.
pub const FRAME_STRUCT: &str = "Frame";
pub const FRAME_VAR: &str = "frame";
pub const LIGHT_STRUCT: &str = "Light";
pub const FRAME_GROUP: u32 = 0;
pub const FRAME_BINDING: u32 = 0;

/// The kinds of value the record holds. Every one is 16-byte aligned and a multiple of 16
/// bytes under WGSL's uniform rules (std140 too), so offsets are running sums.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FrameValue {
    /// Column-major 4x4 matrix.
    Mat4,
    Vec4,
    /// `array<Light, MAX_LIGHTS>`.
    Lights,
}

impl FrameValue {
    pub const fn size(self) -> u64 {
        match self {
            FrameValue::Mat4 => 64,
            FrameValue::Vec4 => 16,
            FrameValue::Lights => MAX_LIGHTS as u64 * LIGHT_SIZE,
        }
    }

    /// The WGSL type.
    pub fn wgsl(self) -> String {
        match self {
            FrameValue::Mat4 => "mat4x4<f32>".into(),
            FrameValue::Vec4 => "vec4<f32>".into(),
            FrameValue::Lights => lights_wgsl_type(),
        }
    }
}

/// `array<Light, 4>`: the lights field's type, also the function shape's surface field.
pub fn lights_wgsl_type() -> String {
    format!("array<{LIGHT_STRUCT}, {MAX_LIGHTS}>")
}

/// The frame record's fields, in memory order.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FrameField {
    ViewProj,
    View,
    Model,
    NormalMatrix,
    CameraPosition,
    Lights,
}

impl FrameField {
    pub const ALL: [FrameField; 6] = [
        FrameField::ViewProj,
        FrameField::View,
        FrameField::Model,
        FrameField::NormalMatrix,
        FrameField::CameraPosition,
        FrameField::Lights,
    ];

    /// The WGSL member name.
    pub const fn name(self) -> &'static str {
        match self {
            FrameField::ViewProj => "view_proj",
            FrameField::View => "view",
            FrameField::Model => "model",
            FrameField::NormalMatrix => "normal_matrix",
            FrameField::CameraPosition => "camera_position",
            FrameField::Lights => "lights",
        }
    }

    pub const fn value(self) -> FrameValue {
        match self {
            FrameField::CameraPosition => FrameValue::Vec4,
            FrameField::Lights => FrameValue::Lights,
            _ => FrameValue::Mat4,
        }
    }

    /// What the value means and how a host fills it (the reflection's `frame` docs).
    pub const fn doc(self) -> &'static str {
        match self {
            FrameField::ViewProj => {
                "projection * view; column-major (see conventions for its clip space)"
            }
            FrameField::View => "world to view; its upper 3x3 is the view rotation",
            FrameField::Model => "object to world",
            FrameField::NormalMatrix => "inverse transpose of model (upper 3x3 used)",
            FrameField::CameraPosition => "world-space camera position, w = 1",
            FrameField::Lights => "four lights; unused ones hold zero colour",
        }
    }

    /// Byte offset in the record.
    pub const fn offset(self) -> u64 {
        let mut offset = 0;
        let mut i = 0;
        while i < Self::ALL.len() {
            if Self::ALL[i] as u8 == self as u8 {
                return offset;
            }
            offset += Self::ALL[i].value().size();
            i += 1;
        }
        offset
    }
}

/// One light slot's fields, in memory order (both `vec4<f32>`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LightField {
    Position,
    Color,
    Spot,
}

impl LightField {
    pub const ALL: [LightField; 3] = [LightField::Position, LightField::Color, LightField::Spot];

    pub const fn name(self) -> &'static str {
        match self {
            LightField::Position => "position",
            LightField::Color => "color",
            LightField::Spot => "spot",
        }
    }

    pub const fn doc(self) -> &'static str {
        match self {
            LightField::Position => {
                "w = 0: direction towards the light (xyz); w = 1: point or spot light at xyz"
            }
            LightField::Color => {
                "colour times intensity (rgb, linear); w: the range (KHR_lights_punctual; 0: none)"
            }
            LightField::Spot => {
                "a spot light's cone: xyz = the unit direction it shines times \
                 s = 1 / max(cos(inner) - cos(outer), 1e-4), w = -cos(outer) s - 1; the angular \
                 attenuation is saturate(dot(-L, xyz) + w + 1)^2 (KHR_lights_punctual's). Zero: no cone"
            }
        }
    }

    pub const fn offset(self) -> u64 {
        self as u64 * 16
    }
}

/// Bytes of one light slot (its `vec4<f32>`s), also the array's stride.
pub const LIGHT_SIZE: u64 = LightField::ALL.len() as u64 * 16;

/// Bytes of the whole record.
pub const FRAME_SIZE: u64 = {
    let mut size = 0;
    let mut i = 0;
    while i < FrameField::ALL.len() {
        size += FrameField::ALL[i].value().size();
        i += 1;
    }
    size
};

/// `struct Light { ... }`.
pub fn light_wgsl() -> &'static str {
    static TEXT: OnceLock<String> = OnceLock::new();
    TEXT.get_or_init(|| {
        let mut out = format!("struct {LIGHT_STRUCT} {{\n");
        for f in LightField::ALL {
            let _ = writeln!(out, "    {}: vec4<f32>,", f.name());
        }
        out.push_str("}\n");
        out
    })
}

/// The `Light` and `Frame` structs and the frame's binding, as every entry-point material
/// declares them.
pub fn frame_wgsl() -> &'static str {
    static TEXT: OnceLock<String> = OnceLock::new();
    TEXT.get_or_init(|| {
        let mut out = light_wgsl().to_string();
        let _ = writeln!(out, "\nstruct {FRAME_STRUCT} {{");
        for f in FrameField::ALL {
            let _ = writeln!(out, "    {}: {},", f.name(), f.value().wgsl());
        }
        let _ = writeln!(
            out,
            "}}\n\n@group({FRAME_GROUP}) @binding({FRAME_BINDING}) var<uniform> {FRAME_VAR}: {FRAME_STRUCT};"
        );
        out
    })
}

/// One light slot's values.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct LightRecord {
    pub position: [f32; 4],
    pub color: [f32; 4],
    pub spot: [f32; 4],
}

impl LightRecord {
    fn get(&self, field: LightField) -> [f32; 4] {
        match field {
            LightField::Position => self.position,
            LightField::Color => self.color,
            LightField::Spot => self.spot,
        }
    }
}

/// A spot light's [`LightField::Spot`] record: `axis` the unit direction it shines, `inner` and
/// `outer` the cone's half angles in radians (KHR_lights_punctual's `innerConeAngle`,
/// `outerConeAngle`).
pub fn spot_cone(axis: [f32; 3], inner: f32, outer: f32) -> [f32; 4] {
    let (cos_inner, cos_outer) = (inner.cos(), outer.cos());
    let scale = 1.0 / (cos_inner - cos_outer).max(1e-4);
    let len = (axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]).sqrt();
    let k = if len > 0.0 { scale / len } else { 0.0 };
    [
        axis[0] * k,
        axis[1] * k,
        axis[2] * k,
        -cos_outer * scale - 1.0,
    ]
}

/// The record's values, as a back end fills them: matrices column-major (`[column][row]`).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct FrameRecord {
    pub view_proj: [[f32; 4]; 4],
    pub view: [[f32; 4]; 4],
    pub model: [[f32; 4]; 4],
    pub normal_matrix: [[f32; 4]; 4],
    pub camera_position: [f32; 4],
    pub lights: [LightRecord; MAX_LIGHTS as usize],
}

impl FrameRecord {
    /// The bytes as the GPU reads them (little-endian `f32`s at the described offsets).
    pub fn to_bytes(&self) -> Vec<u8> {
        let mut bytes = vec![0u8; FRAME_SIZE as usize];
        let mut put = |at: u64, values: &[f32]| {
            for (i, v) in values.iter().enumerate() {
                let at = at as usize + 4 * i;
                bytes[at..at + 4].copy_from_slice(&v.to_le_bytes());
            }
        };
        for field in FrameField::ALL {
            let at = field.offset();
            match field {
                FrameField::ViewProj => put(at, self.view_proj.as_flattened()),
                FrameField::View => put(at, self.view.as_flattened()),
                FrameField::Model => put(at, self.model.as_flattened()),
                FrameField::NormalMatrix => put(at, self.normal_matrix.as_flattened()),
                FrameField::CameraPosition => put(at, &self.camera_position),
                FrameField::Lights => {
                    for (slot, light) in self.lights.iter().enumerate() {
                        for l in LightField::ALL {
                            put(at + slot as u64 * LIGHT_SIZE + l.offset(), &light.get(l));
                        }
                    }
                }
            }
        }
        bytes
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// naga's layouter, over the WGSL this module writes, places every field where the
    /// description says: the description is the layout, not a second copy of it.
    #[test]
    fn naga_lays_the_record_out_as_described() {
        let module = naga::front::wgsl::parse_str(frame_wgsl()).unwrap();
        let mut layouter = naga::proc::Layouter::default();
        layouter.update(module.to_ctx()).unwrap();
        let [frame, light] = ["Frame", "Light"].map(|name| {
            module
                .types
                .iter()
                .find(|(_, t)| t.name.as_deref() == Some(name))
                .unwrap()
        });
        let naga::TypeInner::Struct { members, span } = frame.1.inner.clone() else {
            panic!("Frame is a struct")
        };
        assert_eq!(u64::from(span), FRAME_SIZE);
        assert_eq!(members.len(), FrameField::ALL.len());
        for (m, f) in members.iter().zip(FrameField::ALL) {
            assert_eq!(m.name.as_deref(), Some(f.name()));
            assert_eq!(u64::from(m.offset), f.offset(), "{}", f.name());
            assert_eq!(u64::from(layouter[m.ty].size), f.value().size());
        }
        let naga::TypeInner::Struct { members, span } = light.1.inner.clone() else {
            panic!("Light is a struct")
        };
        assert_eq!(u64::from(span), LIGHT_SIZE);
        for (m, l) in members.iter().zip(LightField::ALL) {
            assert_eq!(u64::from(m.offset), l.offset());
        }
    }

    #[test]
    fn the_record_writes_each_value_at_its_offset() {
        let mut record = FrameRecord {
            camera_position: [1.0, 2.0, 3.0, 1.0],
            ..FrameRecord::default()
        };
        record.model[3] = [5.0, 6.0, 7.0, 1.0];
        record.lights[2].color = [0.5, 0.25, 0.125, 1.0];
        let bytes = record.to_bytes();
        let f =
            |at: u64| f32::from_le_bytes(bytes[at as usize..at as usize + 4].try_into().unwrap());
        assert_eq!(bytes.len() as u64, FRAME_SIZE);
        assert_eq!(f(FrameField::CameraPosition.offset() + 8), 3.0);
        // Column 3, row 1 of the model matrix.
        assert_eq!(f(FrameField::Model.offset() + 3 * 16 + 4), 6.0);
        assert_eq!(
            f(FrameField::Lights.offset() + 2 * LIGHT_SIZE + LightField::Color.offset() + 4),
            0.25
        );
        assert_eq!(FRAME_SIZE, 4 * 64 + 16 + 4 * 48);
    }
}
