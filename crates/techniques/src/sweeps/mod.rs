//! Accuracy sweeps: every variant of a technique measured against its ground truth on the CPU,
//! through the same reference functions the WGSL mirrors. Each sweep returns rows that
//! serialize; the technique's own tests assert on the very same measurements (one height
//! field, one ray set, one set of normals), and `shadeloom report` adds the GPU cost of each
//! variant and writes the rows out (Markdown, JSON, charts). Nothing here touches a GPU.

use serde::Serialize;
use shadeloom_core::{Node, OptionError, Options};

pub mod ao;
pub mod diffuse;
pub mod env;
pub mod env_memory;
pub mod hemisphere;
pub mod normal;
pub mod parallax;
pub mod pbr;
pub mod table;

/// One technique's variants against one ground truth.
#[derive(Debug, Clone, Serialize)]
pub struct Sweep {
    /// Stable id (a node kind or a group of kinds), also the chart's file name.
    pub id: &'static str,
    pub title: String,
    /// How the error was measured.
    pub method: String,
    /// The error columns, in the order of [`VariantRow::errors`].
    pub measures: Vec<Measure>,
    /// The measure charts plot and error budgets read (index into `measures`).
    pub primary: usize,
    pub variants: Vec<VariantRow>,
    /// The primary measure per case (e.g. per HDRI), when the sweep runs over several.
    pub cases: Vec<CaseRow>,
}

impl Sweep {
    /// A sweep whose first measure is the primary one and that has no per-case rows (see
    /// [`Sweep::with_primary`], [`Sweep::with_cases`]). Measures may be written as
    /// `(name, unit)` pairs.
    pub fn new<M: Into<Measure>>(
        id: &'static str,
        title: impl Into<String>,
        method: impl Into<String>,
        measures: impl IntoIterator<Item = M>,
        variants: Vec<VariantRow>,
    ) -> Self {
        Sweep {
            id,
            title: title.into(),
            method: method.into(),
            measures: measures.into_iter().map(Into::into).collect(),
            primary: 0,
            variants,
            cases: Vec::new(),
        }
    }
    /// Charts and error budgets read measure `index` instead of the first.
    pub fn with_primary(mut self, index: usize) -> Self {
        self.primary = index;
        self
    }
    /// The primary measure per case (e.g. per HDRI) besides the per-variant rows.
    pub fn with_cases(mut self, cases: Vec<CaseRow>) -> Self {
        self.cases = cases;
        self
    }
}

/// An error column.
#[derive(Debug, Clone, Serialize)]
pub struct Measure {
    pub name: String,
    pub unit: Unit,
}

impl Measure {
    pub fn new(name: impl Into<String>, unit: Unit) -> Self {
        Measure {
            name: name.into(),
            unit,
        }
    }
}

impl<S: Into<String>> From<(S, Unit)> for Measure {
    fn from((name, unit): (S, Unit)) -> Self {
        Measure::new(name, unit)
    }
}

/// What an error value counts, so writers format it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Unit {
    /// Distance in texture coordinates (1 = the whole texture).
    Uv,
    Degrees,
    /// A relative error (0.01 = 1 %).
    Relative,
    /// A weight or factor in \[0, 1\] (absolute error).
    Absolute,
    /// max/min of a quantity (1 = uniform).
    Ratio,
    /// A count of cases.
    Count,
}

/// One measured variant.
#[derive(Debug, Clone, Serialize)]
pub struct VariantRow {
    pub variant: String,
    /// The node the GPU would run for this variant; `None` where the variant is no node of its
    /// own (then it is not timed).
    pub node: Option<NodeSpec>,
    /// One value per measure; `None` where the measure has no finite value (e.g. a texel spread
    /// that is unbounded).
    pub errors: Vec<Option<f64>>,
}

impl VariantRow {
    /// The primary error of `sweep` for this row.
    pub fn primary(&self, sweep: &Sweep) -> Option<f64> {
        self.errors.get(sweep.primary).copied().flatten()
    }
}

/// A node as the registry builds it (`registry.create(kind, options)`), with the textures a
/// timing material binds to its texture inputs.
#[derive(Debug, Clone, Serialize)]
pub struct NodeSpec {
    pub kind: String,
    pub options: Options,
    pub textures: Vec<BenchTexture>,
}

impl NodeSpec {
    /// The spec of `node` with `textures` on its texture inputs.
    pub fn of(node: &dyn Node, textures: &[BenchTexture]) -> Self {
        NodeSpec {
            kind: node.kind().to_string(),
            options: node.options(),
            textures: textures.to_vec(),
        }
    }
}

/// A texture bound to input `port` of a timed node (a generated pattern or a bundled file).
#[derive(Debug, Clone, Serialize)]
pub struct BenchTexture {
    pub port: String,
    pub source: String,
    /// `2d` or `cube`.
    pub dimension: String,
}

impl BenchTexture {
    pub fn new(port: &str, source: &str, dimension: &str) -> Self {
        BenchTexture {
            port: port.into(),
            source: source.into(),
            dimension: dimension.into(),
        }
    }
}

/// The primary error of one variant on one case.
#[derive(Debug, Clone, Serialize)]
pub struct CaseRow {
    pub case: String,
    pub variant: String,
    pub errors: Vec<Option<f64>>,
}

/// Why a sweep could not run.
#[derive(Debug, thiserror::Error)]
pub enum SweepError {
    #[error(transparent)]
    Option(#[from] OptionError),
    #[error(transparent)]
    Parallax(#[from] crate::parallax_offset::ParallaxError),
    #[error(transparent)]
    Env(#[from] crate::precompute::EnvError),
    #[error(transparent)]
    Sh(#[from] crate::precompute::ShError),
    #[error(transparent)]
    Ao(#[from] crate::precompute::ao::AoError),
    #[error("no `*_256x128.hdr` in {0}")]
    NoHdri(std::path::PathBuf),
    #[error("reading {path}: {source}")]
    Io {
        path: std::path::PathBuf,
        source: std::io::Error,
    },
}

/// Every sweep, in report order; `hdri_dir` holds the bundled `*_256x128.hdr` environments.
pub fn all(hdri_dir: &std::path::Path) -> Result<Vec<Sweep>, SweepError> {
    Ok(vec![
        parallax::sweep()?,
        hemisphere::sweep(),
        normal::sweep()?,
        env::sweep()?,
        env_memory::sweep()?,
        diffuse::sweep(hdri_dir)?,
        pbr::sweep(hdri_dir)?,
        ao::sweep()?,
    ])
}

/// Bilinear lookup at (u, v) in [0, 1] of a `size` x `size` grid of texel-centred values (row
/// major, v down the rows), clamped to the edge: what a GPU's linear filter with
/// clamp-to-edge reads from mip level 0.
pub fn bilinear_clamped(values: &[f32], size: usize, u: f32, v: f32) -> f32 {
    let n = size as i64;
    let (fx, fy) = (u * size as f32 - 0.5, v * size as f32 - 0.5);
    let (x0, y0) = (fx.floor(), fy.floor());
    let (s, t) = (fx - x0, fy - y0);
    let at = |i: i64, j: i64| values[(j.clamp(0, n - 1) * n + i.clamp(0, n - 1)) as usize];
    let (i, j) = (x0 as i64, y0 as i64);
    let top = at(i, j) * (1.0 - s) + at(i + 1, j) * s;
    let bottom = at(i, j + 1) * (1.0 - s) + at(i + 1, j + 1) * s;
    top * (1.0 - t) + bottom * t
}

/// The angle between two directions in degrees, accurate for tiny angles too (acos of an f32
/// dot product cannot resolve below ~0.03 degrees).
pub fn angle_deg(a: glam::Vec3, b: glam::Vec3) -> f64 {
    let (a, b) = (a.as_dvec3().normalize(), b.as_dvec3().normalize());
    a.cross(b).length().atan2(a.dot(b)).to_degrees()
}
