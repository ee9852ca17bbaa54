//! A minimal line renderer for tessellated output, and a headless render-to-pixels helper:
//! the example of drawing straight from the output, and what the pixel tests look at.

use crate::error::{Error, Result};
use crate::gpu::device::errors::{Probe, scoped};
use crate::gpu::device::readback::read_mapped;
use crate::gpu::points::pipeline::{pipeline_layout, view_uniform, wgsl_module};
use crate::gpu::points::product::PreparedPoints;
use crate::gpu::vertex_layout;
pub use crate::shaders::PREVIEW_SOURCE;
use crate::spline::Dims;

/// The view uniform. Keep in sync with `View` in shaders/points/preview.wgsl.
#[repr(C)]
#[derive(Clone, Copy, Debug, bytemuck::Pod, bytemuck::Zeroable)]
struct View {
    rect: [f32; 4],
    color: [f32; 4],
}

/// Draws outputs of one dimension as 1-pixel line strips into a colour target.
#[derive(Debug)]
pub struct LineRenderer {
    pipeline: wgpu::RenderPipeline,
    view: wgpu::Buffer,
    bind_group: wgpu::BindGroup,
}

impl LineRenderer {
    /// A renderer for `dims`-component outputs into targets of `format`.
    pub fn new(device: &wgpu::Device, dims: Dims, format: wgpu::TextureFormat) -> Result<Self> {
        scoped(device, Probe::Always, || {
            let module = wgsl_module(device, "cardinal-tess preview shader", PREVIEW_SOURCE);
            let (layout, view, bind_group) = view_uniform(device, "preview", size_of::<View>() as u64);
            let pipeline_layout = pipeline_layout(device, "cardinal-tess preview layout", &[Some(&layout)]);
            let pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                label: Some("cardinal-tess preview pipeline"),
                layout: Some(&pipeline_layout),
                vertex: wgpu::VertexState {
                    module: &module,
                    entry_point: Some("vs_main"),
                    compilation_options: Default::default(),
                    buffers: &[Some(vertex_layout::points_xy(dims))],
                },
                primitive: wgpu::PrimitiveState {
                    topology: wgpu::PrimitiveTopology::LineStrip,
                    strip_index_format: Some(wgpu::IndexFormat::Uint32),
                    ..Default::default()
                },
                depth_stencil: None,
                multisample: Default::default(),
                fragment: Some(wgpu::FragmentState {
                    module: &module,
                    entry_point: Some("fs_main"),
                    compilation_options: Default::default(),
                    targets: &[Some(format.into())],
                }),
                multiview_mask: None,
                cache: None,
            });
            Ok(LineRenderer { pipeline, view, bind_group })
        })
    }

    /// Maps the rectangle `min`..`max` of (x, y) onto the target and sets the line colour.
    pub fn set_view(&self, queue: &wgpu::Queue, min: [f32; 2], max: [f32; 2], color: [f32; 4]) {
        let view = View { rect: [min[0], min[1], max[0], max[1]], color };
        queue.write_buffer(&self.view, 0, bytemuck::bytes_of(&view));
    }

    /// Draws every curve of `prepared` in one indirect draw.
    pub fn draw(&self, pass: &mut wgpu::RenderPass<'_>, prepared: &PreparedPoints) -> Result<()> {
        pass.set_pipeline(&self.pipeline);
        pass.set_bind_group(0, &self.bind_group, &[]);
        prepared.draw(pass, 0)
    }
}

/// A render pass over `view` that starts by clearing it to white: the pass the preview draws in.
pub fn begin_clear_pass<'e>(encoder: &'e mut wgpu::CommandEncoder, view: &wgpu::TextureView) -> wgpu::RenderPass<'e> {
    encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
        label: Some("cardinal-tess preview pass"),
        color_attachments: &[Some(wgpu::RenderPassColorAttachment {
            view,
            depth_slice: None,
            resolve_target: None,
            ops: wgpu::Operations { load: wgpu::LoadOp::Clear(wgpu::Color::WHITE), store: wgpu::StoreOp::Store },
        })],
        depth_stencil_attachment: None,
        timestamp_writes: None,
        occlusion_query_set: None,
        multiview_mask: None,
    })
}

/// Pixels of a rendered image: RGBA8, rows top to bottom.
#[derive(Clone, Debug, PartialEq)]
pub struct Image {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// `width * height * 4` bytes.
    pub rgba: Vec<u8>,
}

impl Image {
    /// The RGBA of pixel (x, y), y counted from the top.
    pub fn pixel(&self, x: u32, y: u32) -> Option<[u8; 4]> {
        if x >= self.width || y >= self.height {
            return None;
        }
        let i = (y as usize * self.width as usize + x as usize) * 4;
        self.rgba[i..i + 4].try_into().ok()
    }
}

/// Renders one frame headlessly: records `prepared`, draws it with `renderer` over a white
/// background in one encoder, submits once and reads the pixels.
pub fn render_frame(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    renderer: &LineRenderer,
    prepared: &PreparedPoints,
    size: [u32; 2],
) -> Result<Image> {
    let [width, height] = size;
    let max = device.limits().max_texture_dimension_2d;
    if !(1..=max).contains(&width) || !(1..=max).contains(&height) {
        return Err(Error::ImageSize { width, height, max });
    }
    let bytes_per_row = (width * 4).next_multiple_of(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT);
    let (target, readback) = scoped(device, Probe::Always, || {
        let target = device.create_texture(&wgpu::TextureDescriptor {
            label: Some("cardinal-tess preview target"),
            size: wgpu::Extent3d { width, height, depth_or_array_layers: 1 },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: wgpu::TextureFormat::Rgba8Unorm,
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
            view_formats: &[],
        });
        let readback = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("cardinal-tess preview readback"),
            size: u64::from(bytes_per_row * height),
            usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        Ok((target, readback))
    })?;
    scoped(device, Probe::Always, || {
        let view = target.create_view(&Default::default());
        let mut encoder = device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("cardinal-tess preview encoder") });
        prepared.record(&mut encoder)?;
        {
            let mut pass = begin_clear_pass(&mut encoder, &view);
            renderer.draw(&mut pass, prepared)?;
        }
        encoder.copy_texture_to_buffer(
            target.as_image_copy(),
            wgpu::TexelCopyBufferInfo {
                buffer: &readback,
                layout: wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(bytes_per_row),
                    rows_per_image: Some(height),
                },
            },
            wgpu::Extent3d { width, height, depth_or_array_layers: 1 },
        );
        queue.submit([encoder.finish()]);
        Ok(())
    })?;
    let bytes = read_mapped(device, &readback)?;
    let mut rgba = Vec::with_capacity((width * height * 4) as usize);
    for row in bytes.chunks_exact(bytes_per_row as usize) {
        rgba.extend_from_slice(&row[..(width * 4) as usize]);
    }
    Ok(Image { width, height, rgba })
}
