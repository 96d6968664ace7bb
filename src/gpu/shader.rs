//! WGSL modules as the pipelines compile them: a generated constant prelude followed by the
//! module's files from `shaders/`, in order. The solver and the renderer each list their own
//! modules (`sim::shaders`, `render::shaders`) with their own prelude.

/// One shader module: its label, the constants it is given, and the `shaders/` files it is
/// built from.
#[derive(Clone, Copy, Debug)]
pub struct ShaderModuleSource {
    pub label: &'static str,
    /// WGSL `const` declarations of the Rust constants the files use.
    pub prelude: fn() -> String,
    pub files: Files,
}

/// `(path under shaders/, contents)` of a module's files, in order.
pub type Files = &'static [(&'static str, &'static str)];

/// `(path, contents)` of a file under `shaders/`, embedded at compile time as `build.rs`
/// minified it ([`minify`](super::minify::minify)).
macro_rules! wgsl {
    ($path:literal) => {
        (
            $path,
            include_str!(concat!(env!("OUT_DIR"), "/shaders/", $path)),
        )
    };
}
pub(crate) use wgsl;

impl ShaderModuleSource {
    /// The complete WGSL text of the module.
    pub fn source(&self) -> String {
        let mut s = (self.prelude)();
        for (path, text) in self.files {
            s.push_str("\n// ---- ");
            s.push_str(path);
            s.push_str(" ----\n");
            s.push_str(text);
        }
        s
    }

    pub fn create(&self, device: &wgpu::Device) -> wgpu::ShaderModule {
        device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some(self.label),
            source: wgpu::ShaderSource::Wgsl(self.source().into()),
        })
    }
}
