//! What a node sees when it specializes: the scene, its own parameters declared constant and
//! what feeds each of its inputs (a constant or missing texture, a value, a builtin, a node).

use super::{Scene, TextureState};
use crate::signature::{Builtin, SceneInfo};
use crate::types::{ParamValue, Value};

/// What feeds one input of the node being specialized.
#[derive(Debug, Clone, PartialEq)]
pub enum InputState {
    /// Nothing: the input's declared default.
    Unconnected,
    Value(Value),
    Builtin(Builtin),
    /// A node's output (not a texture the scene says something about).
    Node,
    /// A material texture the scene declares constant: every lookup reads this (linear RGBA).
    ConstantTexture([f32; 4]),
    /// A material texture the scene declares missing.
    MissingTexture,
}

/// The argument of [`Node::specialize_in`](crate::Node::specialize_in).
#[derive(Debug, Clone)]
pub struct SpecializeContext<'a> {
    pub scene: &'a Scene,
    pub(crate) constants: Vec<(&'static str, ParamValue)>,
    pub(crate) inputs: Vec<(&'static str, InputState)>,
}

impl<'a> SpecializeContext<'a> {
    /// A context for a node with no declared constants and every input as given (tests and
    /// tools that specialize one node by hand).
    pub fn new(
        scene: &'a Scene,
        constants: Vec<(&'static str, ParamValue)>,
        inputs: Vec<(&'static str, InputState)>,
    ) -> Self {
        SpecializeContext {
            scene,
            constants,
            inputs,
        }
    }

    /// The mesh attributes.
    pub fn mesh(&self) -> &SceneInfo {
        &self.scene.mesh
    }

    /// Parameter `name`'s value when the scene declares it a compile-time constant.
    pub fn constant(&self, name: &str) -> Option<&ParamValue> {
        self.constants
            .iter()
            .find(|(n, _)| *n == name)
            .map(|(_, v)| v)
    }

    /// [`Self::constant`] of an `f32` parameter.
    pub fn constant_f32(&self, name: &str) -> Option<f32> {
        match self.constant(name).map(|v| v.0.as_slice()) {
            Some([x]) => Some(*x),
            _ => None,
        }
    }

    /// What feeds input `name` (unconnected for unknown names).
    pub fn input(&self, name: &str) -> &InputState {
        self.inputs
            .iter()
            .find(|(n, _)| *n == name)
            .map_or(&InputState::Unconnected, |(_, s)| s)
    }
}

impl InputState {
    pub(crate) fn of_texture(state: &TextureState) -> InputState {
        match state {
            TextureState::Bound => InputState::Node,
            TextureState::Constant(c) => InputState::ConstantTexture(*c),
            TextureState::Missing => InputState::MissingTexture,
        }
    }
}
