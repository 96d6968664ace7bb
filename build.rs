//! Minifies the WGSL under `shaders/` into `OUT_DIR/shaders/` (src/gpu/minify.rs), which is
//! what `gpu::shader::wgsl!` embeds: the page downloads a third less shader text.

use std::path::Path;

#[path = "src/gpu/minify.rs"]
mod minify;

fn copy(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap_or_else(|e| panic!("cannot create {}: {e}", to.display()));
    let entries =
        std::fs::read_dir(from).unwrap_or_else(|e| panic!("cannot read {}: {e}", from.display()));
    for entry in entries {
        let path = entry.expect("a readable directory entry").path();
        let target = to.join(path.file_name().expect("a file name"));
        if path.is_dir() {
            copy(&path, &target);
        } else {
            let text = std::fs::read_to_string(&path)
                .unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display()));
            std::fs::write(&target, minify::minify(&text))
                .unwrap_or_else(|e| panic!("cannot write {}: {e}", target.display()));
        }
    }
}

fn main() {
    println!("cargo::rerun-if-changed=shaders");
    println!("cargo::rerun-if-changed=src/gpu/minify.rs");
    let out = std::env::var_os("OUT_DIR").expect("cargo sets OUT_DIR");
    copy(Path::new("shaders"), &Path::new(&out).join("shaders"));
}
