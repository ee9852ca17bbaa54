//! Drawing stroke meshes ([`crate::stroke::StrokeMesh`]) through a real render pipeline: a
//! flat-colour [`StrokeRenderer`] for a caller's pass, and a headless [`StrokeCanvas`] with 4x
//! MSAA that takes meshes chunk after chunk and reads back an image (what `cardinal-tess render`
//! draws with).

use crate::error::{Error, Result};
use crate::gpu::device::errors::{Probe, scoped};
use crate::gpu::device::readback::map_and_wait;
use crate::gpu::points::pipeline::{pipeline_layout, view_uniform, wgsl_module};
use crate::gpu::points::preview::Image;
use crate::gpu::vertex_layout;
pub use crate::shaders::STROKE_DRAW_SOURCE;
use crate::stroke::StrokeMesh;

/// The sample count the canvas renders with.
pub const STROKE_SAMPLES: u32 = 4;

/// The view uniform. Keep in sync with `View` in shaders/stroke/draw.wgsl.
#[repr(C)]
#[derive(Clone, Copy, Debug, bytemuck::Pod, bytemuck::Zeroable)]
struct StrokeView {
    scale: [f32; 2],
    offset: [f32; 2],
    color: [f32; 4],
}

/// Draws stroke meshes in one flat colour into targets of one format and sample count.
#[derive(Debug)]
pub struct StrokeRenderer {
    pipeline: wgpu::RenderPipeline,
    view: wgpu::Buffer,
    bind_group: wgpu::BindGroup,
}

/// How the canvas paints: premultiplied source-over, each sample once (a stencil of
/// [`COVERAGE_FORMAT`]), so that translucent strokes blend once where they overlap.
const PAINT_ONCE: (wgpu::BlendState, wgpu::TextureFormat) =
    (wgpu::BlendState::PREMULTIPLIED_ALPHA_BLENDING, COVERAGE_FORMAT);

/// The canvas's stencil: which samples the strokes have painted.
const COVERAGE_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Stencil8;

impl StrokeRenderer {
    /// A renderer into `format` targets with `sample_count` samples a pixel. It writes its
    /// colour as it is (no blending, no depth or stencil attachment).
    pub fn new(device: &wgpu::Device, format: wgpu::TextureFormat, sample_count: u32) -> Result<Self> {
        Self::build(device, format, sample_count, None)
    }

    /// A renderer that blends `paint.0` where the stencil (`paint.1`, cleared to 0 by the
    /// caller) is 0 and marks the samples it paints, so each is painted once however many
    /// triangles or meshes cover it.
    fn build(
        device: &wgpu::Device,
        format: wgpu::TextureFormat,
        sample_count: u32,
        paint: Option<(wgpu::BlendState, wgpu::TextureFormat)>,
    ) -> Result<Self> {
        scoped(device, Probe::Always, || {
            let module = wgsl_module(device, "cardinal-tess stroke shader", STROKE_DRAW_SOURCE);
            let (layout, view, bind_group) = view_uniform(device, "stroke", size_of::<StrokeView>() as u64);
            let pipeline_layout = pipeline_layout(device, "cardinal-tess stroke layout", &[Some(&layout)]);
            let pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                label: Some("cardinal-tess stroke pipeline"),
                layout: Some(&pipeline_layout),
                vertex: wgpu::VertexState {
                    module: &module,
                    entry_point: Some("vs_main"),
                    compilation_options: Default::default(),
                    buffers: &[Some(vertex_layout::stroke())],
                },
                primitive: wgpu::PrimitiveState {
                    topology: wgpu::PrimitiveTopology::TriangleList,
                    ..Default::default()
                },
                depth_stencil: paint.map(|(_, stencil)| {
                    let once = wgpu::StencilFaceState {
                        compare: wgpu::CompareFunction::Equal,
                        fail_op: wgpu::StencilOperation::Keep,
                        depth_fail_op: wgpu::StencilOperation::Keep,
                        pass_op: wgpu::StencilOperation::IncrementClamp,
                    };
                    let faces = wgpu::StencilState { front: once, back: once, read_mask: 0xff, write_mask: 0xff };
                    wgpu::DepthStencilState::stencil(stencil, faces)
                }),
                multisample: wgpu::MultisampleState { count: sample_count, ..Default::default() },
                fragment: Some(wgpu::FragmentState {
                    module: &module,
                    entry_point: Some("fs_main"),
                    compilation_options: Default::default(),
                    targets: &[Some(wgpu::ColorTargetState {
                        format,
                        blend: paint.map(|(blend, _)| blend),
                        write_mask: wgpu::ColorWrites::ALL,
                    })],
                }),
                multiview_mask: None,
                cache: None,
            });
            Ok(StrokeRenderer { pipeline, view, bind_group })
        })
    }

    /// Maps positions to clip space as `ndc = position * scale + offset`, and sets the colour
    /// (RGBA in 0..=1, written to the target as it is).
    pub fn set_view(&self, queue: &wgpu::Queue, scale: [f32; 2], offset: [f32; 2], color: [f32; 4]) {
        queue.write_buffer(&self.view, 0, bytemuck::bytes_of(&StrokeView { scale, offset, color }));
    }

    /// Draws `index_count` indices of a mesh uploaded to `vertices` and `indices`.
    pub fn draw(
        &self,
        pass: &mut wgpu::RenderPass<'_>,
        vertices: &wgpu::Buffer,
        indices: &wgpu::Buffer,
        index_count: u32,
    ) {
        pass.set_pipeline(&self.pipeline);
        pass.set_bind_group(0, &self.bind_group, &[]);
        pass.set_vertex_buffer(0, vertices.slice(..));
        pass.set_index_buffer(indices.slice(..), wgpu::IndexFormat::Uint32);
        pass.draw_indexed(0..index_count, 0, 0..1);
    }
}

/// A headless RGBA8 image of stroke meshes drawn with 4x MSAA, mesh after mesh, so a batch of
/// any size renders in bounded memory (what `cardinal-tess render` draws with): meshes are in
/// pixel coordinates (x right, y down, pixel (i, j) covering [i, i+1) x [j, j+1)), each drawn
/// as it comes ([`StrokeCanvas::draw`], one upload in flight at a time), then
/// [`StrokeCanvas::finish`] resolves and reads the image back.
///
/// ```no_run
/// use cardinal_tess::gpu::{GpuContext, StrokeCanvas};
/// use cardinal_tess::stroke::{self, StrokeOptions};
/// use cardinal_tess::{CurveBatch, Ends, TessellateOptions};
///
/// # fn run() -> cardinal_tess::Result<()> {
/// let context = GpuContext::new()?;
/// let (device, queue) = (context.device(), context.queue());
/// // Already in pixels: 64 x 64, y down.
/// let batch = CurveBatch::from_curves([[[8.0f32, 56.0], [24.0, 8.0], [40.0, 56.0], [56.0, 8.0]]], Ends::Clamp)?;
/// let mesh = stroke::tessellate(&batch, &TessellateOptions::DEFAULT, &StrokeOptions::DEFAULT.with_width(3.0))?;
/// let mut canvas = StrokeCanvas::new(device, queue, [64, 64], [1.0; 4], [0.1, 0.3, 0.8, 1.0])?;
/// canvas.draw(device, queue, &mesh)?;
/// let image = canvas.finish(device, queue)?;
/// assert_eq!(image.rgba.len(), 64 * 64 * 4);
/// # Ok(()) }
/// ```
#[derive(Debug)]
pub struct StrokeCanvas {
    width: u32,
    height: u32,
    msaa: wgpu::Texture,
    /// Which samples are painted (each once: translucent strokes blend once).
    coverage: wgpu::Texture,
    resolved: wgpu::Texture,
    renderer: StrokeRenderer,
    vertices: Option<wgpu::Buffer>,
    indices: Option<wgpu::Buffer>,
    background: wgpu::Color,
    cleared: bool,
    /// The last draw's submission: the next waits for it, so one mesh's upload (its staging
    /// copy) is in flight at a time, however fast the caller makes meshes.
    in_flight: Option<wgpu::SubmissionIndex>,
}

impl StrokeCanvas {
    /// The largest image the canvas makes, in pixels (its MSAA target then takes 512 MiB).
    pub const MAX_PIXELS: u64 = 1 << 25;

    /// A `width` x `height` canvas of `background`, strokes in `color` (RGBA in 0..=1, straight
    /// alpha); refuses sizes past the device's texture limit or [`StrokeCanvas::MAX_PIXELS`].
    /// The strokes are one shape painted once in `color`, blended source-over onto the
    /// background (antialiased edges too): `#ff000080` over white reads (255, 127, 127, 255),
    /// and overlaps do not darken. The image is straight (not premultiplied) RGBA.
    pub fn new(
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        size: [u32; 2],
        background: [f32; 4],
        color: [f32; 4],
    ) -> Result<Self> {
        let [width, height] = size;
        let max = device.limits().max_texture_dimension_2d;
        if !(1..=max).contains(&width)
            || !(1..=max).contains(&height)
            || u64::from(width) * u64::from(height) > Self::MAX_PIXELS
        {
            return Err(Error::ImageSize { width, height, max });
        }
        let format = wgpu::TextureFormat::Rgba8Unorm;
        let renderer = StrokeRenderer::build(device, format, STROKE_SAMPLES, Some(PAINT_ONCE))?;
        renderer.set_view(queue, [2.0 / width as f32, -2.0 / height as f32], [-1.0, 1.0], premultiplied(color));
        let (msaa, coverage, resolved) = scoped(device, Probe::Always, || {
            let texture = |label, samples, usage, format| {
                device.create_texture(&wgpu::TextureDescriptor {
                    label: Some(label),
                    size: wgpu::Extent3d { width, height, depth_or_array_layers: 1 },
                    mip_level_count: 1,
                    sample_count: samples,
                    dimension: wgpu::TextureDimension::D2,
                    format,
                    usage,
                    view_formats: &[],
                })
            };
            let target = wgpu::TextureUsages::RENDER_ATTACHMENT;
            let msaa = texture("cardinal-tess stroke msaa target", STROKE_SAMPLES, target, format);
            let coverage = texture("cardinal-tess stroke coverage", STROKE_SAMPLES, target, COVERAGE_FORMAT);
            let resolved =
                texture("cardinal-tess stroke resolved target", 1, target | wgpu::TextureUsages::COPY_SRC, format);
            Ok((msaa, coverage, resolved))
        })?;
        let [r, g, b, a] = premultiplied(background).map(f64::from);
        Ok(StrokeCanvas {
            width,
            height,
            msaa,
            coverage,
            resolved,
            renderer,
            vertices: None,
            indices: None,
            background: wgpu::Color { r, g, b, a },
            cleared: false,
            in_flight: None,
        })
    }

    /// The load operation of the next pass: clear the first time, keep afterwards.
    fn load(&mut self) -> wgpu::LoadOp<wgpu::Color> {
        if std::mem::replace(&mut self.cleared, true) {
            wgpu::LoadOp::Load
        } else {
            wgpu::LoadOp::Clear(self.background)
        }
    }

    /// Uploads `mesh` (into buffers kept and grown as needed) and draws it; submits. Waits first
    /// for the previous draw to finish, so at most one mesh's upload is queued at a time.
    pub fn draw(&mut self, device: &wgpu::Device, queue: &wgpu::Queue, mesh: &StrokeMesh) -> Result<()> {
        if mesh.indices.is_empty() {
            return Ok(());
        }
        let vertex_bytes: &[u8] = bytemuck::cast_slice(&mesh.vertices);
        let index_bytes: &[u8] = bytemuck::cast_slice(&mesh.indices);
        let max = device.limits().max_buffer_size;
        for needed in [vertex_bytes.len() as u64, index_bytes.len() as u64] {
            if needed > max {
                return Err(Error::BufferTooLarge { needed, max });
            }
        }
        if let Some(submission_index) = self.in_flight.take() {
            device
                .poll(wgpu::PollType::Wait { submission_index: Some(submission_index), timeout: None })
                .map_err(|e| Error::DeviceLost(e.to_string()))?;
        }
        let load = self.load();
        let in_flight = scoped(device, Probe::Always, || {
            let grow = |slot: &mut Option<wgpu::Buffer>, bytes: &[u8], usage, label| {
                if slot.as_ref().is_none_or(|b| b.size() < bytes.len() as u64) {
                    let size = (bytes.len() as u64).next_power_of_two().min(max).max(bytes.len() as u64);
                    *slot = Some(device.create_buffer(&wgpu::BufferDescriptor {
                        label: Some(label),
                        size,
                        usage: usage | wgpu::BufferUsages::COPY_DST,
                        mapped_at_creation: false,
                    }));
                }
                let buffer = slot.as_ref().expect("made above");
                queue.write_buffer(buffer, 0, bytes);
                buffer.clone()
            };
            let vertices =
                grow(&mut self.vertices, vertex_bytes, wgpu::BufferUsages::VERTEX, "cardinal-tess stroke vertices");
            let indices =
                grow(&mut self.indices, index_bytes, wgpu::BufferUsages::INDEX, "cardinal-tess stroke indices");
            let view = self.msaa.create_view(&Default::default());
            let coverage = self.coverage.create_view(&Default::default());
            let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("cardinal-tess stroke encoder"),
            });
            {
                let mut pass = begin_pass(&mut encoder, (&view, &coverage), None, load);
                self.renderer.draw(&mut pass, &vertices, &indices, mesh.indices.len() as u32);
            }
            Ok(queue.submit([encoder.finish()]))
        })?;
        self.in_flight = Some(in_flight);
        Ok(())
    }

    /// Resolves the samples and reads the image back.
    pub fn finish(mut self, device: &wgpu::Device, queue: &wgpu::Queue) -> Result<Image> {
        let (width, height) = (self.width, self.height);
        let bytes_per_row = (width * 4).next_multiple_of(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT);
        let load = self.load();
        let readback = scoped(device, Probe::Always, || {
            let readback = device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("cardinal-tess stroke readback"),
                size: u64::from(bytes_per_row) * u64::from(height),
                usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            });
            let (view, resolved) =
                (self.msaa.create_view(&Default::default()), self.resolved.create_view(&Default::default()));
            let coverage = self.coverage.create_view(&Default::default());
            let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("cardinal-tess stroke resolve"),
            });
            drop(begin_pass(&mut encoder, (&view, &coverage), Some(&resolved), load));
            encoder.copy_texture_to_buffer(
                self.resolved.as_image_copy(),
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
            Ok(readback)
        })?;
        // Rows copied straight out of the mapping: no whole-image copy between.
        let slice = readback.slice(..);
        map_and_wait(device, &slice)?;
        let mut rgba = Vec::with_capacity(width as usize * height as usize * 4);
        {
            let bytes = slice.get_mapped_range().map_err(|e| Error::Readback(e.to_string()))?;
            for row in bytes.chunks_exact(bytes_per_row as usize) {
                rgba.extend_from_slice(&row[..(width * 4) as usize]);
            }
        }
        for pixel in rgba.chunks_exact_mut(4) {
            straighten(pixel);
        }
        readback.unmap();
        Ok(Image { width, height, rgba })
    }
}

/// `color` (straight RGBA) with its colour multiplied by its alpha, as the canvas stores it.
fn premultiplied([r, g, b, a]: [f32; 4]) -> [f32; 4] {
    [r * a, g * a, b * a, a]
}

/// A premultiplied RGBA8 pixel made straight, as PNG stores it (opaque pixels are unchanged;
/// fully transparent ones are 0).
fn straighten(pixel: &mut [u8]) {
    let a = u32::from(pixel[3]);
    if a == 255 {
        return;
    }
    for c in &mut pixel[..3] {
        *c = match a {
            0 => 0,
            // Rounded: c / a of 255, never past 255 (a sample's rounding can put c above a).
            _ => ((u32::from(*c) * 255 + a / 2) / a).min(255) as u8,
        };
    }
}

/// A pass on the canvas's colour target and coverage stencil (`targets`), cleared by a
/// `load` of `Clear` (the stencil to 0), resolved into `resolve_target` if given.
fn begin_pass<'e>(
    encoder: &'e mut wgpu::CommandEncoder,
    (view, coverage): (&wgpu::TextureView, &wgpu::TextureView),
    resolve_target: Option<&wgpu::TextureView>,
    load: wgpu::LoadOp<wgpu::Color>,
) -> wgpu::RenderPass<'e> {
    let stencil_load = match load {
        wgpu::LoadOp::Clear(_) => wgpu::LoadOp::Clear(0),
        _ => wgpu::LoadOp::Load,
    };
    encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
        label: Some("cardinal-tess stroke pass"),
        color_attachments: &[Some(wgpu::RenderPassColorAttachment {
            view,
            depth_slice: None,
            resolve_target,
            ops: wgpu::Operations { load, store: wgpu::StoreOp::Store },
        })],
        depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
            view: coverage,
            depth_ops: None,
            stencil_ops: Some(wgpu::Operations { load: stencil_load, store: wgpu::StoreOp::Store }),
        }),
        timestamp_writes: None,
        occlusion_query_set: None,
        multiview_mask: None,
    })
}
