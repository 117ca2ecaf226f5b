//! Reading GPU textures back to the CPU: render targets as images, texture mips as linear
//! floats. One copy routine ([`Renderer::copy_to_cpu`]) owns the 256-byte row padding wgpu
//! requires, the staging buffer and the wait.

use crate::error::RenderError;
use crate::renderer::{GpuTexture, Readback, RenderTarget, Renderer, TargetFormat};
use shadeloom_assets::texture::mip_extent;

/// Which part of a texture to copy.
struct CopyRegion<'t> {
    texture: &'t wgpu::Texture,
    level: u32,
    layer: u32,
    width: u32,
    height: u32,
    bytes_per_pixel: u32,
}

impl Renderer {
    /// Copies the target's color to the CPU (row padding to 256 bytes removed) and waits.
    pub fn read_target(&self, target: &RenderTarget) -> Result<Readback, RenderError> {
        let rows = self.copy_to_cpu(
            "reading the target back",
            CopyRegion {
                texture: &target.color,
                level: 0,
                layer: 0,
                width: target.width,
                height: target.height,
                bytes_per_pixel: target.format.bytes_per_pixel(),
            },
        )?;
        let (w, h) = (target.width, target.height);
        let size_err = || RenderError::gpu("reading the target back", "unexpected buffer size");
        Ok(match target.format {
            TargetFormat::Rgba8UnormSrgb => {
                Readback::Srgb8(image::RgbaImage::from_raw(w, h, rows).ok_or_else(size_err)?)
            }
            TargetFormat::Rgba16Float => {
                let floats = rows
                    .chunks_exact(2)
                    .map(|b| half::f16::from_le_bytes([b[0], b[1]]).to_f32())
                    .collect();
                Readback::Float(image::Rgba32FImage::from_raw(w, h, floats).ok_or_else(size_err)?)
            }
            TargetFormat::Rgba32Float => {
                let floats = rows
                    .chunks_exact(4)
                    .map(|b| f32::from_le_bytes([b[0], b[1], b[2], b[3]]))
                    .collect();
                Readback::Float(image::Rgba32FImage::from_raw(w, h, floats).ok_or_else(size_err)?)
            }
        })
    }

    /// Reads mip `level` of layer `layer` of a texture back as linear RGBA floats (8-bit data
    /// divided by 255, sRGB not decoded). Used by texture round-trip tests.
    pub fn read_texture(
        &self,
        texture: &GpuTexture,
        layer: u32,
        level: u32,
    ) -> Result<Vec<[f32; 4]>, RenderError> {
        let bytes_per_pixel: u32 = match texture.format {
            wgpu::TextureFormat::Rgba8Unorm | wgpu::TextureFormat::Rgba8UnormSrgb => 4,
            wgpu::TextureFormat::Rgba16Float => 8,
            wgpu::TextureFormat::Rgba32Float => 16,
            other => {
                return Err(RenderError::gpu(
                    "reading a texture back",
                    format!("unsupported format {other:?}"),
                ));
            }
        };
        let rows = self.copy_to_cpu(
            "reading a texture back",
            CopyRegion {
                texture: &texture.texture,
                level,
                layer,
                width: mip_extent(texture.texture.width(), level),
                height: mip_extent(texture.texture.height(), level),
                bytes_per_pixel,
            },
        )?;
        Ok(rows
            .chunks_exact(bytes_per_pixel as usize)
            .map(|px| match bytes_per_pixel {
                4 => [0, 1, 2, 3].map(|i| f32::from(px[i]) / 255.0),
                8 => [0, 1, 2, 3]
                    .map(|i| half::f16::from_le_bytes([px[2 * i], px[2 * i + 1]]).to_f32()),
                _ => [0, 1, 2, 3].map(|i| {
                    f32::from_le_bytes([px[4 * i], px[4 * i + 1], px[4 * i + 2], px[4 * i + 3]])
                }),
            })
            .collect())
    }

    /// Copies one mip of one layer into a staging buffer, waits, and returns its rows tightly
    /// packed (top row first).
    fn copy_to_cpu(&self, context: &str, region: CopyRegion<'_>) -> Result<Vec<u8>, RenderError> {
        let unpadded = region.width * region.bytes_per_pixel;
        let padded = unpadded.next_multiple_of(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT);
        let buffer = self.scoped(context, || {
            let buffer = self.device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("readback"),
                size: u64::from(padded) * u64::from(region.height),
                usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
                mapped_at_creation: false,
            });
            let mut encoder = self
                .device
                .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                    label: Some("readback"),
                });
            encoder.copy_texture_to_buffer(
                wgpu::TexelCopyTextureInfo {
                    texture: region.texture,
                    mip_level: region.level,
                    origin: wgpu::Origin3d {
                        x: 0,
                        y: 0,
                        z: region.layer,
                    },
                    aspect: wgpu::TextureAspect::All,
                },
                wgpu::TexelCopyBufferInfo {
                    buffer: &buffer,
                    layout: wgpu::TexelCopyBufferLayout {
                        offset: 0,
                        bytes_per_row: Some(padded),
                        rows_per_image: Some(region.height),
                    },
                },
                wgpu::Extent3d {
                    width: region.width,
                    height: region.height,
                    depth_or_array_layers: 1,
                },
            );
            self.queue.submit([encoder.finish()]);
            buffer
        })?;
        let bytes = self.map_read(&buffer)?;
        let mut rows = Vec::with_capacity((unpadded * region.height) as usize);
        for row in bytes.chunks_exact(padded as usize) {
            rows.extend_from_slice(&row[..unpadded as usize]);
        }
        Ok(rows)
    }

    pub(crate) fn map_read(&self, buffer: &wgpu::Buffer) -> Result<Vec<u8>, RenderError> {
        let (tx, rx) = std::sync::mpsc::channel();
        buffer.map_async(wgpu::MapMode::Read, .., move |r| {
            let _ = tx.send(r);
        });
        self.wait()?;
        rx.recv()
            .map_err(|e| RenderError::gpu("mapping the readback buffer", e))?
            .map_err(|e| RenderError::gpu("mapping the readback buffer", e))?;
        let bytes = buffer
            .get_mapped_range(..)
            .map_err(|e| RenderError::gpu("mapping the readback buffer", e))?
            .to_vec();
        buffer.unmap();
        Ok(bytes)
    }
}
