//! Cost per frame for embedders: `record` of a prepared batch (host time, heap allocations),
//! `update_points` (moving points in place) and `update` when only point positions change
//! (host time, heap allocations, GPU buffers created); and the stroke mesh's `record`
//! (gpu::PreparedStroke from the engine, `Tessellator::prepare_stroke`: Béziers from the control
//! points on the GPU, then the mesh) of the same batch, beside the points', and its
//! `update_points`.
//!
//! Targets: `record` under 10 microseconds with zero heap allocations; `update_points` with no
//! heap allocation made by this crate (what it costs is wgpu's: the same calls made bare are
//! counted beside it); no GPU buffer created by either update. Allocations are counted by a
//! counting global allocator.
//! `cargo bench --bench frame`

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicU64, Ordering};

use criterion::{BatchSize, Criterion, criterion_group, criterion_main};

use cardinal_tess::gpu::{GpuContext, GpuPoints, GpuStrokeMesh, Tessellator};
use cardinal_tess::stroke::{self, LineCap, LineJoin, StrokeOptions};
use cardinal_tess::{CurveBatch, Dims, Ends, TessellateOptions};

/// Counts every allocation (and reallocation) made through the global allocator.
struct Counting;
static ALLOCATIONS: AtomicU64 = AtomicU64::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn allocations_during(f: impl FnOnce()) -> u64 {
    let before = ALLOCATIONS.load(Ordering::Relaxed);
    f();
    ALLOCATIONS.load(Ordering::Relaxed) - before
}

/// 1000 curves of 10 points, every end mode: 140 750 output points at 16 samples.
fn batch(shift: f32) -> CurveBatch {
    let mut batch = CurveBatch::new(Dims::D2);
    for c in 0..1000 {
        let points: Vec<[f32; 2]> = (0..10).map(|i| [i as f32 + shift, ((c + i) % 9) as f32 - shift]).collect();
        batch.push_curve(&points, Ends::ALL[c % 4]).unwrap();
    }
    batch
}

fn frame(c: &mut Criterion) {
    let context = match GpuContext::new() {
        Ok(context) => context,
        Err(e) => {
            eprintln!("frame bench needs a GPU adapter: {e}");
            return;
        }
    };
    let (device, queue) = (context.device(), context.queue());
    let options = TessellateOptions::DEFAULT;
    let tessellator = Tessellator::new(device).unwrap();
    let (first, moved) = (batch(0.0), batch(0.25));
    let output = GpuPoints::new(device, first.dims(), first.uniform_point_count(options.samples) as u32).unwrap();
    let mut prepared = tessellator.prepare_points(device, queue, &first, &options, &output).unwrap();

    // The same batch stroked (round joins and caps), its output sized from the CPU mesh.
    let stroke_options = StrokeOptions::DEFAULT
        .with_width(0.2)
        .with_join(LineJoin::Round)
        .with_caps(LineCap::Round)
        .with_tolerance(0.01);
    let cpu_mesh = stroke::tessellate(&first, &options, &stroke_options).unwrap();
    let stroke_mesh =
        GpuStrokeMesh::new(device, cpu_mesh.vertices.len() as u32, cpu_mesh.indices.len() as u32).unwrap();
    let mut stroke =
        tessellator.prepare_stroke(device, queue, &first, &options, &stroke_options, &stroke_mesh).unwrap();

    let mut group = c.benchmark_group("frame");
    group.bench_function("record", |b| {
        b.iter_batched_ref(
            || device.create_command_encoder(&Default::default()),
            |encoder| prepared.record(encoder).unwrap(),
            BatchSize::SmallInput,
        )
    });
    group.bench_function("record_stroke", |b| {
        b.iter_batched_ref(
            || device.create_command_encoder(&Default::default()),
            |encoder| stroke.record(encoder).unwrap(),
            BatchSize::SmallInput,
        )
    });
    group.bench_function("update_same_topology", |b| {
        b.iter(|| {
            prepared.update(device, queue, &moved, &options, &output).unwrap();
            // As a frame would: submit, so that wgpu recycles its staging memory.
            queue.submit([]);
            let _ = device.poll(wgpu::PollType::Poll);
        })
    });
    let moved_coords = moved.coords().to_vec();
    group.bench_function("update_points", |b| {
        b.iter(|| {
            prepared.update_points(queue, &moved_coords).unwrap();
            queue.submit([]);
            let _ = device.poll(wgpu::PollType::Poll);
        })
    });
    group.bench_function("update_points_stroke", |b| {
        b.iter(|| {
            stroke.update_points(queue, &moved_coords).unwrap();
            queue.submit([]);
            let _ = device.poll(wgpu::PollType::Poll);
        })
    });
    group.finish();
    // Let the queued writes go through before counting.
    queue.submit([]);
    let _ = device.poll(wgpu::PollType::wait_indefinitely());

    // Counted outside the timing loops, after warm-up, once each.
    let mut encoder = device.create_command_encoder(&Default::default());
    prepared.record(&mut encoder).unwrap();
    let record_allocations = allocations_during(|| prepared.record(&mut encoder).unwrap());
    // Into a pass that is already open: what the crate's own calls cost, beside wgpu's pass setup.
    let in_pass_allocations = {
        let mut pass = encoder.begin_compute_pass(&Default::default());
        prepared.record_in_pass(&mut pass).unwrap();
        allocations_during(|| prepared.record_in_pass(&mut pass).unwrap())
    };
    let empty_pass_allocations = allocations_during(|| drop(encoder.begin_compute_pass(&Default::default())));
    stroke.record(&mut encoder).unwrap();
    let stroke_allocations = allocations_during(|| stroke.record(&mut encoder).unwrap());
    let stroke_in_pass_allocations = {
        let mut pass = encoder.begin_compute_pass(&Default::default());
        stroke.record_in_pass(&mut pass).unwrap();
        allocations_during(|| stroke.record_in_pass(&mut pass).unwrap())
    };
    drop(encoder);
    let stroke_buffers_before = stroke.buffers_created();
    stroke.update_points(queue, &moved_coords).unwrap();
    let stroke_points_allocations = allocations_during(|| stroke.update_points(queue, &moved_coords).unwrap());
    let stroke_new_buffers = stroke.buffers_created() - stroke_buffers_before;
    let buffers_before = prepared.buffers_created();
    let update_allocations = allocations_during(|| prepared.update(device, queue, &first, &options, &output).unwrap());
    prepared.update_points(queue, &moved_coords).unwrap();
    let points_allocations = allocations_during(|| prepared.update_points(queue, &moved_coords).unwrap());
    // The wgpu calls update_points makes, made bare: three error scopes (out of memory,
    // internal, validation), and per chunk one write of the chunk's window points.
    let scratch = device.create_buffer(&wgpu::BufferDescriptor {
        label: None,
        size: 1 << 20,
        usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    });
    let chunks = prepared.chunk_count() as u64;
    let window_bytes = vec![0u8; 4096];
    let wgpu_allocations = allocations_during(|| {
        let oom = device.push_error_scope(wgpu::ErrorFilter::OutOfMemory);
        let internal = device.push_error_scope(wgpu::ErrorFilter::Internal);
        let validation = device.push_error_scope(wgpu::ErrorFilter::Validation);
        for _ in 0..chunks {
            queue.write_buffer(&scratch, 0, &window_bytes);
        }
        for scope in [validation, internal, oom] {
            let _ = pollster::block_on(scope.pop());
        }
    });
    println!(
        "frame: {} points in {} chunk(s); record: {record_allocations} heap allocations \
         (an empty wgpu compute pass alone: {empty_pass_allocations}; record_in_pass into an open pass: \
         {in_pass_allocations}); update with the same topology: {update_allocations} heap allocations; \
         update_points: {points_allocations} heap allocations (the same wgpu calls made bare: \
         {wgpu_allocations}, so {} made by this crate); {} new GPU buffers",
        prepared.point_count(),
        prepared.chunk_count(),
        points_allocations.saturating_sub(wgpu_allocations),
        prepared.buffers_created() - buffers_before
    );
    println!(
        "frame: the stroke of the same batch, {} vertices and {} triangles ({} segments); its record: \
         {stroke_allocations} heap allocations (record_in_pass into an open pass: {stroke_in_pass_allocations}); \
         its update_points: {stroke_points_allocations} heap allocations (one queue write: wgpu's), \
         {stroke_new_buffers} new GPU buffers",
        cpu_mesh.vertices.len(),
        cpu_mesh.triangle_count(),
        stroke.segment_count()
    );
}

criterion_group!(benches, frame);
criterion_main!(benches);
