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

/// Declares draws, one row each, `NAME = MODULE.vertex/fragment(slot name, …);` with the
/// bindings the two entry points use between them as their WGSL names them; and `$all`,
/// every one of them in the order of the rows.
macro_rules! draw_entries {
    (
        $(#[$doc:meta])* $all:ident;
        $($name:ident = $module:ident.$vertex:ident / $fragment:ident(
            $($slot:literal $binding:ident),*
        );)*
    ) => {
        $(
            pub const $name: $crate::gpu::shader::DrawEntry = $crate::gpu::shader::DrawEntry {
                module: $module,
                vertex: stringify!($vertex),
                fragment: stringify!($fragment),
                bindings: &[&[$(($slot, stringify!($binding))),*]],
            };
        )*
        $(#[$doc])*
        pub const $all: &[$crate::gpu::shader::DrawEntry] = &[$($name),*];
    };
}
pub(crate) use draw_entries;

/// What a pipeline binds, declared once beside its module and bound by name
/// ([`Self::group`]); `tests/it/shaders.rs` holds it to the globals naga finds its entry
/// points using, so a binding the WGSL and the Rust disagree on fails a test rather than a
/// GPU run.
pub trait Declared {
    /// The module the entry points are in.
    fn module(&self) -> ShaderModuleSource;
    /// The entry points the pipeline runs.
    fn entry_points(&self) -> Vec<&'static str>;
    /// Its bindings, in parts (bindings several pipelines share, then its own).
    fn parts(&self) -> &'static [Bindings];

    /// Every binding it declares.
    fn all(&self) -> impl Iterator<Item = &'static (u32, &'static str)> {
        self.parts().iter().flat_map(|part| part.iter())
    }

    /// Whether it declares a binding `name`.
    fn declares(&self, name: &str) -> bool {
        self.all().any(|(_, n)| *n == name)
    }

    /// The slot of binding `name`.
    fn slot(&self, name: &str) -> u32 {
        self.all()
            .find(|(_, n)| *n == name)
            .map(|(slot, _)| *slot)
            .unwrap_or_else(|| panic!("{} has no binding `{name}`", self.label()))
    }

    /// A bind group on `layout` (its pipeline's group 0) over resources given by name:
    /// every binding it declares, each once, and nothing else.
    fn group(
        &self,
        device: &wgpu::Device,
        layout: &wgpu::BindGroupLayout,
        named: Vec<(&str, wgpu::BindingResource<'_>)>,
    ) -> wgpu::BindGroup {
        let mut names: Vec<&str> = named.iter().map(|(n, _)| *n).collect();
        names.sort_unstable();
        let mut declared: Vec<&str> = self.all().map(|(_, n)| *n).collect();
        declared.sort_unstable();
        assert_eq!(
            names,
            declared,
            "{}: every binding, each once",
            self.label()
        );
        let entries: Vec<(u32, wgpu::BindingResource<'_>)> = named
            .into_iter()
            .map(|(name, resource)| (self.slot(name), resource))
            .collect();
        super::bind_group(device, layout, &entries)
    }

    /// The same over whole buffers.
    fn group_of_buffers(
        &self,
        device: &wgpu::Device,
        layout: &wgpu::BindGroupLayout,
        named: &[(&str, &wgpu::Buffer)],
    ) -> wgpu::BindGroup {
        let named = named
            .iter()
            .map(|(name, buffer)| (*name, buffer.as_entire_binding()))
            .collect();
        self.group(device, layout, named)
    }

    fn label(&self) -> String {
        format!(
            "{} ({})",
            self.module().label,
            self.entry_points().join("/")
        )
    }
}

/// One compute entry point of a module and the bindings it uses.
#[derive(Clone, Copy, Debug)]
pub struct ComputeEntry {
    pub module: ShaderModuleSource,
    pub entry: &'static str,
    /// Its bindings, in parts (bindings several entry points share, then its own).
    pub bindings: &'static [Bindings],
}

/// `Declared` for entry structs with a `module`, `bindings` and the named entry-point
/// fields.
macro_rules! declared {
    ($($ty:ident: $($stage:ident),+;)*) => {
        $(
            impl Declared for $ty {
                fn module(&self) -> ShaderModuleSource {
                    self.module
                }

                fn entry_points(&self) -> Vec<&'static str> {
                    vec![$(self.$stage),+]
                }

                fn parts(&self) -> &'static [Bindings] {
                    self.bindings
                }
            }
        )*
    };
}

declared! {
    ComputeEntry: entry;
    DrawEntry: vertex, fragment;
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

    /// The bind group of `pipeline` (made from this entry) over whole buffers given by
    /// name: every binding it declares, each once, and nothing else.
    pub fn bind(
        &self,
        device: &wgpu::Device,
        pipeline: &wgpu::ComputePipeline,
        named: &[(&str, &wgpu::Buffer)],
    ) -> wgpu::BindGroup {
        self.group_of_buffers(device, &pipeline.get_bind_group_layout(0), named)
    }

    /// The same over any resources (textures, views), given by name.
    pub fn bind_resources(
        &self,
        device: &wgpu::Device,
        pipeline: &wgpu::ComputePipeline,
        named: Vec<(&str, wgpu::BindingResource<'_>)>,
    ) -> wgpu::BindGroup {
        self.group(device, &pipeline.get_bind_group_layout(0), named)
    }
}

/// One draw: a vertex and a fragment entry point of a module and the bindings they use
/// between them (a pipeline whose layout WGSL implies has one group of both stages').
#[derive(Clone, Copy, Debug)]
pub struct DrawEntry {
    pub module: ShaderModuleSource,
    pub vertex: &'static str,
    pub fragment: &'static str,
    pub bindings: &'static [Bindings],
}
