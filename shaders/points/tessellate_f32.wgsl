// The tessellate kernels (`tessellate`, and `tessellate_variable` for tolerance mode) storing
// their output as f32s, for an output whose buffer ends inside its last 16-byte vector: the
// stores, then the kernels that call them.
// #import points/stores_f32
// #import points/tessellate
// #import points/tessellate_variable
