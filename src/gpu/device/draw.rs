//! Drawing a product's output: what every prepared product's `draw` binds and draws, one
//! indexed-indirect draw whose arguments the record wrote on the GPU.

/// What a prepared product's `draw` binds and draws, for callers who issue the draw
/// themselves (with other vertex buffers beside it, say). Every product gives the same parts:
/// `draw_parts()` on [`PreparedPoints`](crate::gpu::PreparedPoints),
/// [`PreparedStroke`](crate::gpu::PreparedStroke) and [`PreparedTube`](crate::gpu::PreparedTube).
#[derive(Clone, Debug)]
pub struct DrawParts<'a> {
    /// The output's vertices (layouts in [`crate::gpu::vertex_layout`]).
    pub vertices: wgpu::BufferSlice<'a>,
    /// The indices: line strips with primitive restart between curves (points), or a triangle
    /// list (strokes and tubes).
    pub indices: wgpu::BufferSlice<'a>,
    /// Always `wgpu::IndexFormat::Uint32`.
    pub index_format: wgpu::IndexFormat,
    /// The buffer holding the `wgpu::util::DrawIndexedIndirectArgs`, written by each record.
    pub indirect: &'a wgpu::Buffer,
    /// Where in it the arguments are.
    pub indirect_offset: u64,
}

impl DrawParts<'_> {
    /// Binds the vertices at `slot` and the indices, then draws indexed-indirect.
    pub(crate) fn draw(&self, pass: &mut wgpu::RenderPass<'_>, slot: u32) {
        pass.set_vertex_buffer(slot, self.vertices);
        pass.set_index_buffer(self.indices, self.index_format);
        pass.draw_indexed_indirect(self.indirect, self.indirect_offset);
    }
}
