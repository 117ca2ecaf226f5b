//! What the viewer's mouse and keys change, without a window: the orbit camera and the live
//! editing of the material's uniform parameters.

use shadeloom_core::reflect::Reflection;

/// An orbit around the origin: drag turns it, the wheel moves it in and out.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Orbit {
    /// Radians about +Y from +Z towards +X.
    pub yaw: f32,
    /// Radians above the horizon, kept short of the poles.
    pub pitch: f32,
    pub distance: f32,
}

/// Radians per pixel of drag.
const DRAG_SPEED: f32 = 0.01;
const MAX_PITCH: f32 = 1.5;
const MIN_DISTANCE: f32 = 0.3;
const MAX_DISTANCE: f32 = 50.0;

impl Default for Orbit {
    /// The `render` command's default view.
    fn default() -> Self {
        Orbit {
            yaw: 0.0,
            pitch: 15f32.to_radians(),
            distance: 3.5,
        }
    }
}

impl Orbit {
    /// A drag by `dx`, `dy` pixels: right turns the model to the right, down tilts the view
    /// down onto its top.
    pub fn drag(&mut self, dx: f64, dy: f64) {
        self.yaw -= dx as f32 * DRAG_SPEED;
        self.pitch = (self.pitch + dy as f32 * DRAG_SPEED).clamp(-MAX_PITCH, MAX_PITCH);
    }

    /// Wheel `lines` (positive = away from the user = closer), 10 % of the distance per line.
    pub fn zoom(&mut self, lines: f32) {
        if lines.is_finite() {
            self.distance = (self.distance * 0.9f32.powf(lines)).clamp(MIN_DISTANCE, MAX_DISTANCE);
        }
    }
}

/// One editable parameter: a float or vector uniform of the material.
#[derive(Debug, Clone, PartialEq)]
pub struct Param {
    pub name: String,
    pub default: Vec<f32>,
    pub value: Vec<f32>,
}

/// The material's editable parameters, which one is selected and which component of it
/// (`None` = all at once, e.g. a color's brightness).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ParamEditor {
    pub params: Vec<Param>,
    pub selected: usize,
    pub component: Option<usize>,
}

impl ParamEditor {
    /// The uniforms of `reflection` with one to four floats, at their defaults (matrices and
    /// arrays are left to the file).
    pub fn new(reflection: &Reflection) -> Self {
        let params = reflection
            .uniforms
            .iter()
            .filter(|u| (1..=4).contains(&u.ty.float_count()))
            .map(|u| Param {
                name: u.name.clone(),
                default: u.default.0.clone(),
                value: u.default.0.clone(),
            })
            .collect();
        ParamEditor {
            params,
            selected: 0,
            component: None,
        }
    }

    /// Moves the selection by `delta` rows (wrapping); the component choice starts over.
    pub fn select(&mut self, delta: isize) {
        let n = self.params.len() as isize;
        if n > 0 {
            self.selected = (self.selected as isize + delta).rem_euclid(n) as usize;
            self.component = None;
        }
    }

    /// All components, then each one in turn.
    pub fn next_component(&mut self) {
        let Some(p) = self.params.get(self.selected) else {
            return;
        };
        self.component = match self.component {
            None if p.value.len() > 1 => Some(0),
            Some(c) if c + 1 < p.value.len() => Some(c + 1),
            _ => None,
        };
    }

    /// Steps the selected component(s) up (`steps` > 0) or down by 5 % of their size per step
    /// (at least 0.005, so zero moves too): a colour of 0.8 by 0.04, a parallax scale of 0.04
    /// by 0.005, an exponent of 24 by 1.2. Returns the parameter's name and new value to upload.
    pub fn step(&mut self, steps: f32) -> Option<(String, Vec<f32>)> {
        let component = self.component;
        let p = self.params.get_mut(self.selected)?;
        for (i, v) in p.value.iter_mut().enumerate() {
            if component.is_none_or(|c| c == i) {
                let size = v.abs().max(0.1);
                *v += steps * 0.05 * size;
            }
        }
        Some((p.name.clone(), p.value.clone()))
    }

    /// Every parameter back to the file's value; returns them to upload.
    pub fn reset(&mut self) -> Vec<(String, Vec<f32>)> {
        for p in &mut self.params {
            p.value.clone_from(&p.default);
        }
        self.params
            .iter()
            .map(|p| (p.name.clone(), p.value.clone()))
            .collect()
    }

    /// One text row per parameter: `> name = 0.900 [0.600] 0.300` (selection, component).
    pub fn rows(&self) -> Vec<(String, bool)> {
        self.params
            .iter()
            .enumerate()
            .map(|(i, p)| {
                let selected = i == self.selected;
                let values: Vec<String> = p
                    .value
                    .iter()
                    .enumerate()
                    .map(|(c, v)| {
                        if selected && self.component == Some(c) {
                            format!("[{v:.3}]")
                        } else {
                            format!("{v:.3}")
                        }
                    })
                    .collect();
                let marker = if selected { '>' } else { ' ' };
                (
                    format!("{marker} {} = {}", p.name, values.join(" ")),
                    selected,
                )
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use shadeloom_core::SceneInfo;

    fn editor() -> ParamEditor {
        let text = r#"Material(
            name: "t",
            uniforms: { "tint": (type: "vec3", default: [0.5, 0.25, 1.0]) },
            nodes: {
                "lit": (kind: "phong", params: { "exponent": 24.0 },
                        inputs: { "base_color": "tint" }),
            },
            outputs: { "color": ("lit", "color") },
        )"#;
        let registry = shadeloom_techniques::registry();
        let graph = shadeloom_core::material::load_str(text, "t.ron", &registry).unwrap();
        let compiled = shadeloom_core::compile(&graph, &SceneInfo::default()).unwrap();
        ParamEditor::new(&compiled.reflection)
    }

    #[test]
    fn parameters_come_from_the_reflection_and_step_by_their_size() {
        let mut e = editor();
        let names: Vec<&str> = e.params.iter().map(|p| p.name.as_str()).collect();
        assert!(names.contains(&"tint.value"), "{names:?}");
        assert!(names.contains(&"lit.exponent"), "{names:?}");
        let tint = names.iter().position(|n| *n == "tint.value").unwrap();
        let exponent = names.iter().position(|n| *n == "lit.exponent").unwrap();

        e.selected = tint;
        let (name, v) = e.step(2.0).unwrap();
        assert_eq!(name, "tint.value");
        let near = |a: f32, b: f32| (a - b).abs() < 1e-6;
        assert!(
            near(v[0], 0.55) && near(v[1], 0.275) && near(v[2], 1.1),
            "{v:?}"
        );
        e.next_component();
        e.next_component();
        assert_eq!(e.component, Some(1));
        let (_, v) = e.step(-1.0).unwrap();
        assert!(near(v[0], 0.55) && near(v[1], 0.26125), "{v:?}");
        assert!(e.rows()[tint].0.contains("[0.261]"), "{:?}", e.rows());

        e.select(exponent as isize - tint as isize);
        assert_eq!((e.selected, e.component), (exponent, None));
        let (_, v) = e.step(1.0).unwrap();
        assert!((v[0] - 25.2).abs() < 1e-4, "{v:?}");
        // Zero and small values move by the floor of the step.
        e.params[exponent].value = vec![0.0];
        let (_, v) = e.step(-1.0).unwrap();
        assert!(near(v[0], -0.005), "{v:?}");

        let reset = e.reset();
        assert!(
            reset
                .iter()
                .any(|(n, v)| n == "tint.value" && v == &[0.5, 0.25, 1.0])
        );
        e.select(-1);
        e.select(e.params.len() as isize);
        assert!(e.selected < e.params.len());
    }

    #[test]
    fn orbit_clamps_pitch_and_distance() {
        let mut o = Orbit::default();
        o.drag(0.0, 1e6);
        assert_eq!(o.pitch, MAX_PITCH);
        o.drag(100.0, 0.0);
        assert!((o.yaw + 1.0).abs() < 1e-6);
        o.zoom(1000.0);
        assert_eq!(o.distance, MIN_DISTANCE);
        o.zoom(-1000.0);
        assert_eq!(o.distance, MAX_DISTANCE);
        o.zoom(f32::NAN);
        assert_eq!(o.distance, MAX_DISTANCE);
    }
}
