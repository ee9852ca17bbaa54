// The `tessellate` kernel (uniform mode) storing its output as 16-byte vectors (the fast path):
// the stores, then the kernel that calls them.
// #import points/stores_vec4
// #import points/tessellate
