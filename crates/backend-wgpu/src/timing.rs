//! How long the GPU takes to draw: timestamp queries written at the beginning and end of the
//! render pass where the device has `TIMESTAMP_QUERY` (lavapipe has it), converted with the
//! queue's timestamp period; host wall-clock around submit-and-wait otherwise, labelled as such
//! because it also counts submission, the driver and the wait.

use crate::error::RenderError;
use crate::renderer::{Draw, Drawable, Renderer};
use std::time::Instant;

/// Which clock a [`DrawTiming`] was read from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Clock {
    /// GPU timestamps at the beginning and end of the render pass.
    GpuTimestamps,
    /// Host wall-clock around submit and wait (no timestamp queries on this device).
    HostWallClock,
}

impl Clock {
    /// A short label for tables.
    pub fn label(self) -> &'static str {
        match self {
            Clock::GpuTimestamps => "GPU timestamp queries",
            Clock::HostWallClock => "host wall-clock around submit and wait (fallback)",
        }
    }
}

/// The time of repeated draws of one material.
#[derive(Debug, Clone, PartialEq)]
pub struct DrawTiming {
    pub clock: Clock,
    /// Milliseconds per frame, in draw order.
    pub frames_ms: Vec<f64>,
}

impl DrawTiming {
    /// The median frame time in milliseconds.
    pub fn median_ms(&self) -> f64 {
        let mut v = self.frames_ms.clone();
        v.sort_by(f64::total_cmp);
        v.get(v.len() / 2).copied().unwrap_or(f64::NAN)
    }
}

/// Timestamps one timing run may write: two per frame within one query set.
const MAX_FRAMES: u32 = wgpu::QUERY_SET_MAX_QUERIES / 2;

impl Renderer {
    /// The clock [`Renderer::time_draws`] uses on this device.
    pub fn draw_clock(&self) -> Clock {
        if self.timestamp_query {
            Clock::GpuTimestamps
        } else {
            Clock::HostWallClock
        }
    }

    /// Renders `draw` once untimed (pipeline creation and first-use costs), then `frames`
    /// times (1..=2048) timed with `clock` ([`Renderer::draw_clock`] is the best this device
    /// has; `GpuTimestamps` fails on a device without timestamp queries).
    pub fn time_draws<M: Drawable>(
        &self,
        clock: Clock,
        draw: &Draw<'_, M>,
        frames: u32,
    ) -> Result<DrawTiming, RenderError> {
        let frames = frames.clamp(1, MAX_FRAMES);
        let clear = [0.0; 4];
        self.render_with_timestamps(draw, clear, None)?;
        self.wait()?;
        let frames_ms = match clock {
            Clock::HostWallClock => {
                let mut times = Vec::with_capacity(frames as usize);
                for _ in 0..frames {
                    let t = Instant::now();
                    self.render_with_timestamps(draw, clear, None)?;
                    self.wait()?;
                    times.push(t.elapsed().as_secs_f64() * 1e3);
                }
                times
            }
            Clock::GpuTimestamps => {
                if !self.timestamp_query {
                    return Err(RenderError::gpu(
                        "timing draws",
                        "the device has no timestamp queries",
                    ));
                }
                let ticks = self.timestamps(frames, |set, k| {
                    self.render_with_timestamps(
                        draw,
                        clear,
                        Some(wgpu::RenderPassTimestampWrites {
                            query_set: set,
                            beginning_of_pass_write_index: Some(2 * k),
                            end_of_pass_write_index: Some(2 * k + 1),
                        }),
                    )
                })?;
                let ns_per_tick = f64::from(self.queue.get_timestamp_period());
                let mut times = Vec::with_capacity(frames as usize);
                for pair in ticks.chunks_exact(2) {
                    let (begin, end) = (pair[0], pair[1]);
                    if end < begin {
                        return Err(RenderError::gpu(
                            "timing draws",
                            format!("the pass ended before it began ({begin} -> {end} ticks)"),
                        ));
                    }
                    times.push((end - begin) as f64 * ns_per_tick * 1e-6);
                }
                times
            }
        };
        Ok(DrawTiming { clock, frames_ms })
    }

    /// Runs `draw(query_set, k)` for k in 0..frames, each writing timestamps 2k and 2k + 1, then
    /// resolves and reads the `2 * frames` ticks back.
    fn timestamps(
        &self,
        frames: u32,
        mut draw: impl FnMut(&wgpu::QuerySet, u32) -> Result<(), RenderError>,
    ) -> Result<Vec<u64>, RenderError> {
        let count = 2 * frames;
        let size = u64::from(count) * u64::from(wgpu::QUERY_SIZE);
        let (set, resolved, readback) = self.scoped("creating timestamp queries", || {
            let set = self.device.create_query_set(&wgpu::QuerySetDescriptor {
                label: Some("draw timestamps"),
                ty: wgpu::QueryType::Timestamp,
                count,
            });
            let buffer = |label, usage| {
                self.device.create_buffer(&wgpu::BufferDescriptor {
                    label: Some(label),
                    size,
                    usage,
                    mapped_at_creation: false,
                })
            };
            let resolved = buffer(
                "timestamps resolved",
                wgpu::BufferUsages::QUERY_RESOLVE | wgpu::BufferUsages::COPY_SRC,
            );
            let readback = buffer(
                "timestamps readback",
                wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
            );
            (set, resolved, readback)
        })?;
        for k in 0..frames {
            draw(&set, k)?;
        }
        self.scoped("resolving timestamp queries", || {
            let mut encoder = self
                .device
                .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                    label: Some("resolve timestamps"),
                });
            encoder.resolve_query_set(&set, 0..count, &resolved, 0);
            encoder.copy_buffer_to_buffer(&resolved, 0, &readback, 0, size);
            self.queue.submit([encoder.finish()]);
        })?;
        let bytes = self.map_read(&readback)?;
        Ok(bytes
            .chunks_exact(8)
            .map(|b| u64::from_le_bytes([b[0], b[1], b[2], b[3], b[4], b[5], b[6], b[7]]))
            .collect())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::harness::HarnessScene;
    use crate::material::{GpuMaterial, TextureResources};
    use crate::renderer::{Draw, TargetFormat, test_renderer};
    use shadeloom_core::{Graph, SceneInfo, compile};

    /// Draws of a full-screen material: the timestamp clock is the one used on lavapipe and
    /// gives finite positive times (a resolve that read nothing would give zeros), the
    /// fallback clock too.
    #[test]
    fn timestamp_queries_time_draws() {
        let Some(renderer) = test_renderer() else {
            return;
        };
        let on_ci = std::env::var("CI").is_ok_and(|v| v == "true");
        let info = renderer.adapter_info();
        if on_ci && info.name.contains("llvmpipe") && info.backend == wgpu::Backend::Vulkan {
            assert_eq!(
                renderer.draw_clock(),
                Clock::GpuTimestamps,
                "lavapipe has them"
            );
        }
        let mut g = Graph::new("timed");
        g.output("color", shadeloom_core::Builtin::NORMAL);
        let compiled = compile(&g, &SceneInfo::default()).expect("compiles");
        let material =
            GpuMaterial::from_compiled(&renderer, &compiled, &mut TextureResources::new("."))
                .expect("material");
        let median = |size: u32, clock: Clock| {
            let scene = HarnessScene::new(size, size);
            let mesh = renderer.upload_mesh(&scene.mesh()).expect("mesh");
            let target = renderer
                .create_target(size, size, TargetFormat::Rgba16Float)
                .expect("target");
            let frame = scene.frame().expect("frame");
            let draw = Draw {
                material: &material,
                mesh: &mesh,
                frame: &frame,
                target: &target,
            };
            let t = renderer.time_draws(clock, &draw, 9).expect("timed");
            assert_eq!(t.clock, clock);
            assert_eq!(t.frames_ms.len(), 9);
            assert!(
                t.frames_ms.iter().all(|ms| ms.is_finite() && *ms > 0.0),
                "{clock:?}: {:?}",
                t.frames_ms
            );
            t.median_ms()
        };
        median(64, Clock::HostWallClock);
        if renderer.draw_clock() == Clock::GpuTimestamps {
            median(64, Clock::GpuTimestamps);
        }
    }
}
