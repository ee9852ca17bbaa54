// The tessellate kernels (`tessellate`, and `tessellate_variable` for tolerance mode) storing
// their output as 16-byte vectors (the fast path): the stores, then the kernels that call them.
// #import points/stores_vec4
// #import points/tessellate
// #import points/tessellate_variable
