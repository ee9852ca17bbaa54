//! Sets `cfg(skip_gpu)` when CARDINAL_TESS_SKIP_GPU=1, so the GPU tests show as ignored in
//! `cargo test` (they are marked `#[cfg_attr(skip_gpu, ignore = ...)]`) instead of passing silently.

fn main() {
    println!("cargo::rerun-if-changed=build.rs");
    println!("cargo::rerun-if-env-changed=CARDINAL_TESS_SKIP_GPU");
    println!("cargo::rustc-check-cfg=cfg(skip_gpu)");
    if std::env::var_os("CARDINAL_TESS_SKIP_GPU").is_some_and(|v| v == "1") {
        println!("cargo::rustc-cfg=skip_gpu");
    }
}
