// The `tessellate` kernel (uniform mode) storing its output as f32s, for an output whose buffer
// ends inside its last 16-byte vector: the stores, then the kernel that calls them.
// #import points/stores_f32
// #import points/tessellate
