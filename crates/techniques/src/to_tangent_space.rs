//! `to-tangent-space`: the vertex stage of the lecture's normal mapping, which moves the view
//! and light vectors into the tangent frame of [`perturb-normal`](crate::perturb_normal) (its
//! conventions: rows T, B = w (N x T), N).

use shadeloom_core::builder::OutPort;
use shadeloom_core::fluent::{self, TypedNode};
use shadeloom_core::{Builtin, Expr, Node, NodeBuilder, Registry, Stage, Ty, select};

pub fn register(r: &mut Registry) {
    r.register_declared::<ToTangentSpace>();
}

/// Registry name.
pub const KIND: &str = "to-tangent-space";

/// `to-tangent-space` (vertex stage): `v_ts = (T·v, B·v, N·v)` for the view vector
/// `v = camera_position - position` (unnormalized: interpolating it is exact for the world
/// vector) and each light direction (`@light_dirN`, unit per vertex), `B = sign(w) (N x T)`.
/// The outputs become varyings; the fragment consumer normalizes them (phong does).
///
/// Inputs: `normal` (@normal), `tangent` (vec4, @tangent), `position` (@position), `camera`
/// (@camera_position), `light0`.. (@light_dirN). Outputs: `view`, `light0`.. (vec3).
/// Needs the tangent attribute (the vertex stage has no derivatives for a cotangent frame).
/// Cost per vertex: ~9 ALU per vector plus one cross product.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct ToTangentSpace {
    lights: u8,
}

impl ToTangentSpace {
    /// Moves V and `lights` light directions; `lights` must be 1..=4.
    pub fn new(lights: u8) -> Result<Self, NormalError> {
        if (1..=4).contains(&lights) {
            Ok(ToTangentSpace { lights })
        } else {
            Err(NormalError::LightCount(lights))
        }
    }
    pub fn lights(&self) -> u8 {
        self.lights
    }
}

/// Invalid arguments to the Rust constructors of this module.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum NormalError {
    #[error("light count must be 1..=4, got {0}")]
    LightCount(u8),
}

shadeloom_core::node_ports! {
    /// [`ToTangentSpace`]'s typed handle: `.light(i, direction)` and `.light[i]` for light `i`.
    pub struct ToTangentSpaceNode for ToTangentSpace as |tts| {
        kind: KIND;
        description: "Vertex stage: moves the view vector (camera - position, unnormalized) and the light directions into tangent space with rows T, B, N; normalize per fragment.";
        options {
            lights: u8 = 1, range 1..=4;
        }
        inputs {
            normal: fluent::Vec3 = Builtin::NORMAL;
            tangent: fluent::Vec4 = Builtin::TANGENT;
            position: fluent::Vec3 = Builtin::POSITION;
            /// Default @camera_position.
            camera: fluent::Vec3 = Builtin::CameraPosition;
        }
        per_light_inputs(i < tts.lights) {
            /// Default @light_dirN.
            light: fluent::Vec3 = Builtin::LightDir(i);
        }
        outputs {
            view: fluent::Vec3;
        }
        per_light_outputs(i < tts.lights) {
            light: fluent::Vec3;
        }
    }
}

impl Node for ToTangentSpace {
    shadeloom_core::declared_node!(signature);

    fn stage(&self) -> Stage {
        Stage::Vertex
    }
    fn emit(&self, b: &mut NodeBuilder<'_>) {
        // One bitangent for the view and every light: rows T, B = sign(w) N x T, N.
        let (n, t) = (b.input(Self::INPUTS.normal), b.input(Self::INPUTS.tangent));
        let n = b.bind("n", n);
        let t = b.bind("t", t);
        let sign = select(
            &Expr::f32(-1.0),
            &Expr::f32(1.0),
            &t.w().ge(&Expr::f32(0.0)),
        );
        let bt = b.let_("b", sign * n.cross(&t.xyz()));
        let apply = |b: &mut NodeBuilder<'_>, out: OutPort<fluent::Vec3>, v: Expr| {
            let v = b.let_(&format!("{}_in", out.name()), v);
            let ts = Expr::construct(Ty::Vec3, &[t.xyz().dot(&v), bt.dot(&v), n.dot(&v)]);
            b.output(out, ts);
        };
        let (camera, position) = (b.input(Self::INPUTS.camera), b.input(Self::INPUTS.position));
        apply(b, Self::OUTPUTS.view, camera - position);
        for i in 0..usize::from(self.lights) {
            let light = b.input(Self::INPUTS.light[i]);
            apply(b, Self::OUTPUTS.light[i], light);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::perturb_normal::reference::{to_tangent_space, vertex_frame};
    use crate::sweeps::angle_deg;
    use crate::sweeps::normal::orientation;
    use glam::Vec3;
    use shadeloom_core::Options;
    use shadeloom_core::probe::validate_node;
    use std::sync::Arc;

    #[test]
    fn tangent_space_rows_invert_the_vertex_frame() {
        let r = orientation();
        let (t, n) = (r * Vec3::X, r * Vec3::Z);
        for w in [1.0, -1.0] {
            let tangent = t.extend(w);
            for v in [Vec3::new(0.3, 0.4, 0.5), Vec3::new(-1.0, 2.0, 0.1)] {
                let ts = to_tangent_space(v, n, tangent);
                let back = vertex_frame(ts.normalize(), n, tangent);
                assert!(angle_deg(back, v) < 1e-3);
                assert!(
                    (ts.length() - v.length()).abs() < 1e-5,
                    "not normalized: kept length"
                );
            }
        }
    }

    #[test]
    fn every_light_count_validates_standalone() {
        for lights in 1..=4 {
            validate_node(Arc::new(ToTangentSpace::new(lights).unwrap()))
                .unwrap_or_else(|err| panic!("{lights}: {err}"));
        }
        assert_eq!(ToTangentSpace::new(0), Err(NormalError::LightCount(0)));
        assert!(ToTangentSpace::new(5).is_err());
    }

    #[test]
    fn options_round_trip_and_out_of_range_fails() {
        let r = crate::registry();
        let o = Options::new().with("lights", 3u32);
        let t = r.create(KIND, &o).unwrap();
        assert_eq!(t.signature().outputs.len(), 4);
        assert_eq!(t.options(), o);
        assert!(
            r.create(KIND, &Options::new().with("lights", 5u32))
                .is_err()
        );
    }
}
