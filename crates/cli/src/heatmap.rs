//! `--heatmap samples|loop-trips|error` on `render` (and the viewer's `H` key): the material's
//! per-pixel cost or error instead of its colour.
//!
//! The heatmap materials come from core ([`shadeloom_core::heatmap`]): a cost counter read
//! after the colour's code, or the largest channel difference between the colour and a
//! reference colour computed in the same shader. The reference is the techniques' own
//! ([`shadeloom_techniques::reference`]: parallax against a 256+16-step relief march, SH
//! irradiance against the environment's brute-force `@irradiance` cube) or, with
//! `--error-against most-accurate`, the most accurate measured variant of every node the
//! scene's budgets chose for. Both are rendered raw into a float target (numbers exact),
//! then coloured here with the probe's colour map over the range found (or asked for), with
//! the legend drawn under the picture.

use shadeloom_core::Graph;
use shadeloom_core::builder::CostCounter;
use shadeloom_core::heatmap::{self, Picture};
use shadeloom_core::link::Choice;
use shadeloom_core::visualize::colormap;
use shadeloom_wgpu::{FrameUniform, GpuMaterial, GpuMesh, Readback, Renderer, TargetFormat};

/// What a heatmap shows.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum HeatmapKind {
    Cost(CostCounter),
    Error,
}

impl HeatmapKind {
    pub const ALL: [HeatmapKind; 3] = [
        HeatmapKind::Cost(CostCounter::Samples),
        HeatmapKind::Cost(CostCounter::LoopTrips),
        HeatmapKind::Error,
    ];

    pub fn name(self) -> &'static str {
        match self {
            HeatmapKind::Cost(c) => c.name(),
            HeatmapKind::Error => "error",
        }
    }

    /// What the numbers are, for legends.
    pub fn describe(self, against: Against) -> String {
        match self {
            HeatmapKind::Cost(c) => c.describe().to_string(),
            HeatmapKind::Error => format!("max rgb |colour - {}|", against.describe()),
        }
    }
}

pub fn parse_heatmap(s: &str) -> Result<HeatmapKind, String> {
    HeatmapKind::ALL
        .into_iter()
        .find(|k| k.name() == s)
        .ok_or_else(|| format!("unknown heatmap `{s}`; heatmaps: samples, loop-trips, error"))
}

/// What an error heatmap compares with.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, clap::ValueEnum)]
pub enum Against {
    /// Each technique's exact reference (parallax: the height-field intersection; SH
    /// irradiance: the environment's brute-force irradiance).
    #[default]
    Reference,
    /// The most accurate measured variant of each node the scene's error budgets chose.
    MostAccurate,
}

impl Against {
    fn describe(self) -> &'static str {
        match self {
            Against::Reference => "reference",
            Against::MostAccurate => "most accurate variant",
        }
    }
}

/// Why a heatmap cannot be made for this material.
#[derive(Debug, thiserror::Error)]
pub enum HeatmapFailure {
    #[error(transparent)]
    Heatmap(#[from] heatmap::HeatmapError),
    #[error(
        "--error-against most-accurate needs a --scene with error budgets (no node was chosen by one)"
    )]
    NoBudgets,
    #[error("{0}")]
    Select(Box<shadeloom_core::link::SelectError>),
}

impl From<shadeloom_core::link::SelectError> for HeatmapFailure {
    fn from(e: shadeloom_core::link::SelectError) -> Self {
        HeatmapFailure::Select(Box::new(e))
    }
}

/// `graph`'s heatmap material (`choices`: what the scene's budgets chose in it); the notes
/// say what the reference replaced.
pub fn heatmap_graph(
    graph: &Graph,
    choices: &[Choice],
    registry: &shadeloom_core::Registry,
    kind: HeatmapKind,
    against: Against,
    picture: Picture,
) -> Result<(Graph, Vec<String>), HeatmapFailure> {
    match kind {
        HeatmapKind::Cost(counter) => {
            Ok((heatmap::cost_graph(graph, counter, picture)?, Vec::new()))
        }
        HeatmapKind::Error => {
            let (reference, notes) = match against {
                Against::Reference => {
                    let r = shadeloom_techniques::reference::reference_graph(graph);
                    let mut notes = r.replaced;
                    notes.extend(r.without);
                    if notes.is_empty() {
                        notes.push(
                            "no node of this material has a reference: the error is 0".into(),
                        );
                    }
                    (r.graph, notes)
                }
                Against::MostAccurate => {
                    if choices.is_empty() {
                        return Err(HeatmapFailure::NoBudgets);
                    }
                    let mut replace = Vec::new();
                    let mut notes = Vec::new();
                    for c in choices {
                        let k = c.most_accurate();
                        replace.push((c.node.id.clone(), c.candidate_node(registry, k)?));
                        notes.push(format!(
                            "{}: `{}` (chosen) against `{}` (most accurate)",
                            c.node.id,
                            c.candidates[c.chosen].variants.join(", "),
                            c.candidates[k].variants.join(", ")
                        ));
                    }
                    (heatmap::with_nodes(graph, &replace), notes)
                }
            };
            Ok((heatmap::error_graph(graph, &reference, picture)?, notes))
        }
    }
}

/// A raw heatmap read back: one value per pixel the mesh covers.
#[derive(Debug, Clone)]
pub struct HeatValues {
    pub width: u32,
    pub height: u32,
    pub values: Vec<Option<f32>>,
}

/// The covered pixels' count, smallest, largest and mean value.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Summary {
    pub pixels: usize,
    pub min: f32,
    pub max: f32,
    pub mean: f64,
}

impl HeatValues {
    pub fn summary(&self) -> Summary {
        let covered: Vec<f32> = self.values.iter().flatten().copied().collect();
        Summary {
            pixels: covered.len(),
            min: covered.iter().copied().fold(f32::INFINITY, f32::min),
            max: covered.iter().copied().fold(f32::NEG_INFINITY, f32::max),
            mean: covered.iter().map(|v| f64::from(*v)).sum::<f64>() / covered.len().max(1) as f64,
        }
    }

    /// The range the picture spans when none is asked for: from 0 to the largest value for
    /// counts; for errors to the 99th percentile, so that a few pixels on an edge do not turn
    /// the rest dark (the summary still prints the largest).
    pub fn auto_range(&self, kind: HeatmapKind) -> [f32; 2] {
        let mut covered: Vec<f32> = self.values.iter().flatten().copied().collect();
        covered.sort_by(f32::total_cmp);
        let top = match kind {
            HeatmapKind::Cost(_) => covered.last().copied(),
            HeatmapKind::Error => covered
                .get(covered.len().saturating_sub(1) * 99 / 100)
                .copied(),
        };
        match top {
            Some(t) if t.is_finite() && t > 0.0 => [0.0, t],
            _ => [0.0, 1.0],
        }
    }

    /// Rows [`HeatValues::picture`] adds under the image.
    pub const LEGEND_HEIGHT: u32 = 34;

    /// The values in false colour over `range` (the background dark), with the legend under
    /// it: the colour bar, its ends and `what`.
    pub fn picture(&self, range: [f32; 2], what: &str) -> image::RgbaImage {
        const LEGEND: u32 = HeatValues::LEGEND_HEIGHT;
        let (w, h) = (self.width, self.height);
        let mut image = image::RgbaImage::from_pixel(w, h + LEGEND, image::Rgba([16, 16, 22, 255]));
        let srgb = |c: [f32; 3]| {
            let e = |x: f32| {
                let x = x.clamp(0.0, 1.0);
                let s = if x <= 0.003_130_8 {
                    12.92 * x
                } else {
                    1.055 * x.powf(1.0 / 2.4) - 0.055
                };
                (s * 255.0).round() as u8
            };
            image::Rgba([e(c[0]), e(c[1]), e(c[2]), 255])
        };
        let span = (range[1] - range[0]).max(f32::MIN_POSITIVE);
        for (i, v) in self.values.iter().enumerate() {
            let (x, y) = (i as u32 % w, i as u32 / w);
            let p = match v {
                Some(v) => srgb(colormap((v - range[0]) / span)),
                None => image::Rgba([5, 5, 6, 255]),
            };
            image.put_pixel(x, y, p);
        }
        let margin = 4.min(w / 8);
        for x in margin..w.saturating_sub(margin) {
            let t = (x - margin) as f32 / (w.saturating_sub(2 * margin + 1)).max(1) as f32;
            for y in h + 2..h + 12 {
                image.put_pixel(x, y, srgb(colormap(t)));
            }
        }
        let low = format_value(range[0]);
        let high = format_value(range[1]);
        crate::glyphs::draw_text(&mut image, &low, margin, h + 14, [230, 230, 230]);
        let high_x = w.saturating_sub(margin + 8 * high.len() as u32);
        crate::glyphs::draw_text(&mut image, &high, high_x, h + 14, [230, 230, 230]);
        crate::glyphs::draw_text(&mut image, what, margin, h + 24, [230, 230, 230]);
        image
    }
}

/// A legend number: integers as such, others with three significant digits.
pub fn format_value(v: f32) -> String {
    if v.fract() == 0.0 && v.abs() < 1e6 {
        format!("{v:.0}")
    } else {
        format!("{v:.3}")
    }
}

/// Renders a [`Picture::Raw`] heatmap material into a float target and reads it back; pixels
/// the mesh does not cover (alpha 0, the clear colour) have no value.
pub fn render_values(
    renderer: &Renderer,
    material: &GpuMaterial,
    mesh: &GpuMesh,
    frame: &FrameUniform,
    (width, height): (u32, u32),
) -> Result<HeatValues, Box<dyn std::error::Error>> {
    let target = renderer.create_target(width, height, TargetFormat::Rgba32Float)?;
    renderer.render(material, mesh, frame, &target, [0.0, 0.0, 0.0, 0.0])?;
    let Readback::Float(image) = renderer.read_target(&target)? else {
        return Err("reading the heatmap back: the target is not a float target".into());
    };
    let values = image
        .pixels()
        .map(|p| (p.0[3] > 0.5).then_some(p.0[0]))
        .collect();
    Ok(HeatValues {
        width,
        height,
        values,
    })
}
