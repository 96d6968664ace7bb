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

/// Declares shader modules, one row each, `NAME = "label" [files…];`, every one given
/// `prelude`, and `$all`, every one of them in the order of the rows.
macro_rules! shader_modules {
    (
        prelude: $prelude:path;
        $(#[$doc:meta])* $all:ident;
        $($name:ident = $label:literal [$($file:expr),* $(,)?];)*
    ) => {
        $(
            pub const $name: $crate::gpu::shader::ShaderModuleSource =
                $crate::gpu::shader::ShaderModuleSource {
                    label: $label,
                    prelude: $prelude,
                    files: &[$($file),*],
                };
        )*
        $(#[$doc])*
        pub const $all: &[$crate::gpu::shader::ShaderModuleSource] = &[$($name),*];
    };
}
pub(crate) use shader_modules;

/// Declares compute entry points, one row each, `NAME = MODULE.entry(slot name, …);` with the
/// entry point's bindings as its WGSL names them, and `..SHARED` last for a part several
/// entry points bind ([`Bindings`]); and `$all`, every one of them in the order of the rows.
macro_rules! compute_entries {
    (
        $(#[$doc:meta])* $all:ident;
        $($name:ident = $module:ident.$entry:ident(
            $($slot:literal $binding:ident),* $(, ..$shared:ident)?
        );)*
    ) => {
        $(
            pub const $name: $crate::gpu::shader::ComputeEntry = $crate::gpu::shader::ComputeEntry {
                module: $module,
                entry: stringify!($entry),
                bindings: &[$($shared,)? &[$(($slot, stringify!($binding))),*]],
            };
        )*
        $(#[$doc])*
        pub const $all: &[$crate::gpu::shader::ComputeEntry] = &[$($name),*];
    };
}
pub(crate) use compute_entries;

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

/// An entry point's group-0 bindings, `(slot, name)`, the names its WGSL gives them.
pub type Bindings = &'static [(u32, &'static str)];

/// One compute entry point of a module and the bindings it uses: declared once, beside the
/// module, bound by name ([`Self::bind`]), and held by `tests/it/shaders.rs` to the globals
/// naga finds the entry point using, so a binding the WGSL and the Rust disagree on fails a
/// test rather than a GPU run.
#[derive(Clone, Copy, Debug)]
pub struct ComputeEntry {
    pub module: ShaderModuleSource,
    pub entry: &'static str,
    /// Its bindings, in parts (bindings several entry points share, then its own).
    pub bindings: &'static [Bindings],
}

impl ComputeEntry {
    /// Its pipeline, from a module of its own.
    pub fn pipeline(&self, device: &wgpu::Device) -> wgpu::ComputePipeline {
        self.pipeline_of(device, &self.module.create(device))
    }

    /// Its pipeline from `module`, already made from [`Self::module`] (entry points that
    /// share a module).
    pub fn pipeline_of(
        &self,
        device: &wgpu::Device,
        module: &wgpu::ShaderModule,
    ) -> wgpu::ComputePipeline {
        super::compute_pipeline(device, module, self.entry)
    }

    /// Every binding it declares.
    pub fn all(&self) -> impl Iterator<Item = &(u32, &'static str)> {
        self.bindings.iter().flat_map(|part| part.iter())
    }

    /// Whether it declares a binding `name`.
    pub fn declares(&self, name: &str) -> bool {
        self.all().any(|(_, n)| *n == name)
    }

    /// The slot of binding `name`.
    pub fn slot(&self, name: &str) -> u32 {
        self.all()
            .find(|(_, n)| *n == name)
            .map(|(slot, _)| *slot)
            .unwrap_or_else(|| panic!("{} has no binding `{name}`", self.label()))
    }

    /// The bind group of `pipeline` (made from this entry) over whole buffers given by
    /// name: every binding it declares, each once, and nothing else.
    pub fn bind(
        &self,
        device: &wgpu::Device,
        pipeline: &wgpu::ComputePipeline,
        named: &[(&str, &wgpu::Buffer)],
    ) -> wgpu::BindGroup {
        for (name, _) in named {
            self.slot(name);
        }
        let list: Vec<(u32, &wgpu::Buffer)> = self
            .all()
            .map(|(slot, name)| {
                let buffer = named
                    .iter()
                    .find(|(n, _)| n == name)
                    .unwrap_or_else(|| panic!("{}: no buffer for `{name}`", self.label()))
                    .1;
                (*slot, buffer)
            })
            .collect();
        super::bind_buffers(device, pipeline, &list)
    }

    /// The same over any resources (textures, views), given by name.
    pub fn bind_resources(
        &self,
        device: &wgpu::Device,
        pipeline: &wgpu::ComputePipeline,
        named: Vec<(&str, wgpu::BindingResource<'_>)>,
    ) -> wgpu::BindGroup {
        assert_eq!(
            named.len(),
            self.all().count(),
            "{}: every binding, each once",
            self.label()
        );
        let entries: Vec<(u32, wgpu::BindingResource<'_>)> = named
            .into_iter()
            .map(|(name, resource)| (self.slot(name), resource))
            .collect();
        super::bind_group(device, &pipeline.get_bind_group_layout(0), &entries)
    }

    fn label(&self) -> String {
        format!("{} ({})", self.module.label, self.entry)
    }
}
