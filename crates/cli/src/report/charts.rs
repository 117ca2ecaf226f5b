//! The report as pictures: one PNG per sweep, cost against error, each variant a labelled
//! point and the Pareto front (the variants nothing else beats on both) drawn as a staircase.
//!
//! Two panels share the error axis: SPIR-V instructions of the timed material (left) and its
//! GPU time (right); texture lookups stay in the table. Error is the sweep's primary measure,
//! on a log axis where the values span more than a decade. Drawn with plotters' bitmap back
//! end into memory and written through `image`; text uses the bundled DejaVu Sans
//! (`assets/fonts/`, registered for ab_glyph), so the pictures look the same on every machine
//! and nothing reads system fonts.

use super::Section;
use super::markdown::format_value;
use image::ImageEncoder as _;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::FontStyle;
use shadeloom_techniques::sweeps::Unit;
use std::path::{Path, PathBuf};
use std::sync::Once;

/// Size of a chart image in pixels.
pub const WIDTH: u32 = 1200;
pub const HEIGHT: u32 = 540;

/// The font every chart draws its text with (Bitstream Vera licence, see
/// `assets/fonts/DejaVuSans-LICENSE.txt`).
static FONT: &[u8] = include_bytes!("../../../../assets/fonts/DejaVuSans.ttf");
const FAMILY: &str = "sans-serif";

pub const BACKGROUND: RGBColor = WHITE;
const POINT: RGBColor = RGBColor(40, 90, 170);
const FRONT: RGBColor = RGBColor(200, 40, 40);

#[derive(Debug, thiserror::Error)]
pub enum ChartError {
    #[error("the bundled font assets/fonts/DejaVuSans.ttf does not parse")]
    Font,
    #[error("drawing chart `{chart}`: {message}")]
    Draw { chart: String, message: String },
    #[error("encoding chart `{chart}` as PNG: {source}")]
    Png {
        chart: String,
        source: image::ImageError,
    },
    #[error("writing {path}: {source}")]
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
}

/// Indices of the Pareto front of `(cost, error)` pairs (lower is better in both), ordered by
/// cost: the points that no other point matches or beats in both measures while beating it in
/// one. Of points equal in both, the first is kept. Pairs with a non-finite value are left out.
pub fn pareto_front(points: &[(f64, f64)]) -> Vec<usize> {
    let mut order: Vec<usize> = (0..points.len())
        .filter(|&i| points[i].0.is_finite() && points[i].1.is_finite())
        .collect();
    order.sort_by(|&a, &b| {
        let (pa, pb) = (points[a], points[b]);
        pa.0.total_cmp(&pb.0)
            .then(pa.1.total_cmp(&pb.1))
            .then(a.cmp(&b))
    });
    let mut best = f64::INFINITY;
    let mut front = Vec::new();
    for i in order {
        // Everything before i costs at most as much; i is on the front only if it is more
        // accurate than all of them.
        if points[i].1 < best {
            best = points[i].1;
            front.push(i);
        }
    }
    front
}

/// One plotted variant.
#[derive(Debug, Clone, PartialEq)]
pub struct ChartPoint {
    pub label: String,
    pub error: Option<f64>,
    pub instructions: Option<f64>,
    pub gpu_ms: Option<f64>,
}

/// What one chart shows.
#[derive(Debug, Clone, PartialEq)]
pub struct ChartData {
    pub id: String,
    pub title: String,
    /// The error axis' title (the primary measure's name).
    pub error_name: String,
    pub unit: Unit,
    pub points: Vec<ChartPoint>,
}

impl ChartData {
    /// The chart of a measured section: its primary error against each variant's cost.
    pub fn of(section: &Section) -> Self {
        let sweep = &section.sweep;
        let measure = &sweep.measures[sweep.primary];
        let points = sweep
            .variants
            .iter()
            .zip(&section.costs)
            .map(|(row, cost)| ChartPoint {
                label: row.variant.clone(),
                error: row.primary(sweep),
                instructions: cost.as_ref().map(|c| c.spirv_instructions as f64),
                gpu_ms: cost.as_ref().map(|c| c.gpu_ms),
            })
            .collect();
        ChartData {
            id: sweep.id.to_string(),
            title: sweep.title.clone(),
            error_name: measure.name.clone(),
            unit: measure.unit,
            points,
        }
    }
}

/// A drawn chart: RGB pixels, and where each plotted point landed in each panel (for tests
/// and for nothing else).
pub struct ChartImage {
    pub width: u32,
    pub height: u32,
    pub rgb: Vec<u8>,
    /// Pixel centres of the plotted points: (panel, index into `points`, x, y).
    #[allow(dead_code)] // only the tests look where the marks landed
    pub points: Vec<(usize, usize, i32, i32)>,
    /// Pixel corners of the front's staircase per panel, in drawing order.
    #[allow(dead_code)] // only the tests look where the marks landed
    pub front: Vec<Vec<(i32, i32)>>,
}

fn register_font() -> Result<(), ChartError> {
    static ONCE: Once = Once::new();
    let mut result = Ok(());
    ONCE.call_once(|| {
        result = plotters::style::register_font(FAMILY, FontStyle::Normal, FONT)
            .map_err(|_| ChartError::Font);
    });
    result
}

/// How error values map onto the vertical axis: log10 where they span over a decade.
#[derive(Clone, Copy)]
enum ErrorAxis {
    Linear {
        min: f64,
        max: f64,
    },
    /// Exponents from `lo` to `hi`; zero errors are drawn at `floor`.
    Log {
        lo: f64,
        hi: f64,
        floor: f64,
    },
}

impl ErrorAxis {
    fn for_values(values: &[f64]) -> Self {
        let positive: Vec<f64> = values.iter().copied().filter(|v| *v > 0.0).collect();
        let max = values.iter().copied().fold(0.0, f64::max);
        let min_positive = positive.iter().copied().fold(f64::INFINITY, f64::min);
        if positive.is_empty() || max / min_positive <= 10.0 {
            // Zoomed onto the values (errors within a decade of each other would otherwise
            // sit in a thin band at the top of an axis from 0).
            let min = values.iter().copied().fold(f64::INFINITY, f64::min);
            if max <= 0.0 {
                return ErrorAxis::Linear { min: 0.0, max: 1.0 };
            }
            let pad = if max - min > 1e-9 * max {
                0.15 * (max - min)
            } else {
                0.1 * max
            };
            return ErrorAxis::Linear {
                min: (min - pad).max(0.0),
                max: max + pad,
            };
        }
        let floor = if positive.len() < values.len() {
            min_positive / 10.0
        } else {
            min_positive
        };
        ErrorAxis::Log {
            lo: floor.log10().floor() - 0.1,
            hi: max.log10().ceil() + 0.1,
            floor,
        }
    }

    fn range(self) -> std::ops::Range<f64> {
        match self {
            ErrorAxis::Linear { min, max } => min..max,
            ErrorAxis::Log { lo, hi, .. } => lo..hi,
        }
    }

    fn to_axis(self, e: f64) -> f64 {
        match self {
            ErrorAxis::Linear { .. } => e,
            ErrorAxis::Log { floor, .. } => e.max(floor).log10(),
        }
    }

    fn label(self, y: f64, unit: Unit) -> String {
        match self {
            ErrorAxis::Linear { .. } => format_value(Some(y), unit),
            ErrorAxis::Log { .. } => format_value(Some(10f64.powf(y)), unit),
        }
    }
}

const LABEL_SIZE: u32 = 13;

/// A label's pixel rectangle (x0, y0, x1, y1).
type LabelBox = (i32, i32, i32, i32);

/// Where a point's label goes, relative to the point: above and right of it (clear of the
/// front's horizontal step) unless that overlaps a label already placed, then below, left,
/// or further up or down, whichever is free first.
fn place_label(at: (i32, i32), label: &str, placed: &mut Vec<LabelBox>) -> (i32, i32) {
    // DejaVu Sans averages about 0.6 em a character.
    let width = (label.chars().count() as f64 * f64::from(LABEL_SIZE) * 0.6).ceil() as i32;
    let height = LABEL_SIZE as i32 + 2;
    let candidates = [
        (8, -17),
        (8, 3),
        (-8 - width, -17),
        (-8 - width, 3),
        (8, -33),
        (8, 19),
        (-8 - width, -33),
        (-8 - width, 19),
    ];
    let rect = |(dx, dy): (i32, i32)| (at.0 + dx, at.1 + dy, at.0 + dx + width, at.1 + dy + height);
    let overlaps = |a: LabelBox, b: &LabelBox| a.0 < b.2 && b.0 < a.2 && a.1 < b.3 && b.1 < a.3;
    let offset = candidates
        .iter()
        .copied()
        .find(|&o| !placed.iter().any(|b| overlaps(rect(o), b)))
        .unwrap_or(candidates[0]);
    placed.push(rect(offset));
    offset
}

type Area<'a> = DrawingArea<BitMapBackend<'a>, Shift>;

/// Draws one panel: `cost` picks the horizontal measure of a point.
#[allow(clippy::too_many_arguments)]
fn panel(
    area: &Area,
    data: &ChartData,
    axis: ErrorAxis,
    cost_name: &str,
    cost: fn(&ChartPoint) -> Option<f64>,
    panel_index: usize,
    image_points: &mut Vec<(usize, usize, i32, i32)>,
    image_front: &mut Vec<Vec<(i32, i32)>>,
) -> Result<(), String> {
    let err = |e: &dyn std::fmt::Display| e.to_string();
    let plotted: Vec<(usize, f64, f64)> = data
        .points
        .iter()
        .enumerate()
        .filter_map(|(i, p)| {
            let (c, e) = (cost(p)?, p.error?);
            (c.is_finite() && e.is_finite()).then_some((i, c, e))
        })
        .collect();
    let cost_max = plotted.iter().map(|p| p.1).fold(0.0, f64::max);
    // Room on the right for the labels of the costliest points.
    let x_max = if cost_max > 0.0 { cost_max * 1.3 } else { 1.0 };
    let mut chart = ChartBuilder::on(area)
        .margin(12)
        .x_label_area_size(44)
        .y_label_area_size(78)
        .build_cartesian_2d(0.0..x_max, axis.range())
        .map_err(|e| err(&e))?;
    let y_label = |y: &f64| match axis {
        // Decades only: 10^0.5 steps would read 31.62%.
        ErrorAxis::Log { .. } if (y - y.round()).abs() > 1e-6 => String::new(),
        _ => axis.label(*y, data.unit),
    };
    let scale = match axis {
        ErrorAxis::Linear { .. } => "",
        ErrorAxis::Log { .. } => " (log scale)",
    };
    chart
        .configure_mesh()
        .x_desc(cost_name)
        .y_desc(format!("{}{scale}", data.error_name))
        .y_label_formatter(&y_label)
        .label_style((FAMILY, 14))
        .axis_desc_style((FAMILY, 15))
        .light_line_style(RGBColor(235, 235, 235))
        .draw()
        .map_err(|e| err(&e))?;
    let pairs: Vec<(f64, f64)> = plotted.iter().map(|p| (p.1, p.2)).collect();
    let front: Vec<(f64, f64)> = pareto_front(&pairs)
        .into_iter()
        .map(|k| (pairs[k].0, axis.to_axis(pairs[k].1)))
        .collect();
    // The staircase: right at the current error to the next front point's cost, then down.
    let mut steps = Vec::new();
    for (k, p) in front.iter().enumerate() {
        if k > 0 {
            steps.push((p.0, front[k - 1].1));
        }
        steps.push(*p);
    }
    if let Some(last) = front.last() {
        steps.push((x_max, last.1));
    }
    chart
        .draw_series(LineSeries::new(
            steps.iter().copied(),
            FRONT.stroke_width(2),
        ))
        .map_err(|e| err(&e))?;
    image_front.push(steps.iter().map(|p| chart.backend_coord(p)).collect());
    let on_front: Vec<(f64, f64)> = front;
    // Labels keep clear of every marker as well as of each other.
    let mut placed: Vec<LabelBox> = plotted
        .iter()
        .map(|&(_, c, e)| {
            let (x, y) = chart.backend_coord(&(c, axis.to_axis(e)));
            (x - 7, y - 7, x + 7, y + 7)
        })
        .collect();
    for &(i, c, e) in &plotted {
        let y = axis.to_axis(e);
        let front_point = on_front.iter().any(|p| p.0 == c && p.1 == y);
        let color = if front_point { FRONT } else { POINT };
        let label = &data.points[i].label;
        let offset = place_label(chart.backend_coord(&(c, y)), label, &mut placed);
        let mark = EmptyElement::at((c, y))
            + Circle::new((0, 0), if front_point { 6 } else { 5 }, color.filled())
            + Text::new(
                label.clone(),
                offset,
                (FAMILY, LABEL_SIZE).into_font().color(&BLACK),
            );
        chart
            .draw_series(std::iter::once(mark))
            .map_err(|e| err(&e))?;
        let (px, py) = chart.backend_coord(&(c, y));
        image_points.push((panel_index, i, px, py));
    }
    Ok(())
}

/// Draws the chart of `data`.
pub fn render(data: &ChartData) -> Result<ChartImage, ChartError> {
    register_font()?;
    let draw_error = |message: String| ChartError::Draw {
        chart: data.id.clone(),
        message,
    };
    let mut rgb = vec![0u8; (WIDTH * HEIGHT * 3) as usize];
    let mut points = Vec::new();
    let mut front = Vec::new();
    {
        let root = BitMapBackend::with_buffer(&mut rgb, (WIDTH, HEIGHT)).into_drawing_area();
        root.fill(&BACKGROUND)
            .map_err(|e| draw_error(e.to_string()))?;
        let root = root
            .titled(
                &format!("{}: error against cost (red: Pareto front)", data.title),
                (FAMILY, 20),
            )
            .map_err(|e| draw_error(e.to_string()))?;
        let (left, right) = root.split_horizontally(WIDTH / 2);
        let errors: Vec<f64> = data
            .points
            .iter()
            .filter_map(|p| p.error)
            .filter(|e| e.is_finite())
            .collect();
        let axis = ErrorAxis::for_values(&errors);
        panel(
            &left,
            data,
            axis,
            "SPIR-V instructions (fragment + vertex module)",
            |p| p.instructions,
            0,
            &mut points,
            &mut front,
        )
        .map_err(draw_error)?;
        panel(
            &right,
            data,
            axis,
            "GPU time, ms (timestamp queries)",
            |p| p.gpu_ms,
            1,
            &mut points,
            &mut front,
        )
        .map_err(draw_error)?;
        root.present().map_err(|e| draw_error(e.to_string()))?;
    }
    Ok(ChartImage {
        width: WIDTH,
        height: HEIGHT,
        rgb,
        points,
        front,
    })
}

/// PNG bytes of a drawn chart.
pub fn encode_png(chart: &ChartImage, id: &str) -> Result<Vec<u8>, ChartError> {
    let mut png = Vec::new();
    image::codecs::png::PngEncoder::new(&mut png)
        .write_image(
            &chart.rgb,
            chart.width,
            chart.height,
            image::ExtendedColorType::Rgb8,
        )
        .map_err(|source| ChartError::Png {
            chart: id.to_string(),
            source,
        })?;
    Ok(png)
}

/// Writes `DIR/charts/<id>.png` for every section; returns the paths written.
pub fn write_all(sections: &[Section], dir: &Path) -> Result<Vec<PathBuf>, ChartError> {
    let charts = dir.join("charts");
    std::fs::create_dir_all(&charts).map_err(|source| ChartError::Io {
        path: charts.clone(),
        source,
    })?;
    let mut written = Vec::new();
    for section in sections {
        let data = ChartData::of(section);
        let png = encode_png(&render(&data)?, &data.id)?;
        let path = dir.join(super::chart_path(&data.id));
        std::fs::write(&path, png).map_err(|source| ChartError::Io {
            path: path.clone(),
            source,
        })?;
        written.push(path);
    }
    Ok(written)
}

#[cfg(test)]
mod tests;
