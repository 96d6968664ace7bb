//! WGSL modules as the pipelines compile them: the generated constant prelude followed by
//! the module's files from `shaders/`, in order.

use crate::sim::constants::wgsl_prelude;

/// One shader module: its label and the `shaders/` files it is built from.
#[derive(Clone, Copy, Debug)]
pub struct ShaderModuleSource {
    pub label: &'static str,
    /// `(path under shaders/, contents)`.
    pub files: &'static [(&'static str, &'static str)],
}

macro_rules! wgsl {
    ($path:literal) => {
        (
            $path,
            include_str!(concat!(env!("CARGO_MANIFEST_DIR"), "/shaders/", $path)),
        )
    };
}

const COMMON: (&str, &str) = wgsl!("sim/common.wgsl");
const NEIGHBOURS: (&str, &str) = wgsl!("sim/neighbours.wgsl");

pub const PREDICT: ShaderModuleSource = ShaderModuleSource {
    label: "predict",
    files: &[COMMON, wgsl!("sim/predict.wgsl")],
};
pub const COUNTING_SORT: ShaderModuleSource = ShaderModuleSource {
    label: "counting sort",
    files: &[wgsl!("sim/counting_sort.wgsl")],
};
pub const SCAN: ShaderModuleSource = ShaderModuleSource {
    label: "scan",
    files: &[wgsl!("sim/scan.wgsl")],
};
pub const BITONIC_SORT: ShaderModuleSource = ShaderModuleSource {
    label: "bitonic sort",
    files: &[wgsl!("sim/bitonic_sort.wgsl")],
};
pub const REORDER: ShaderModuleSource = ShaderModuleSource {
    label: "reorder",
    files: &[COMMON, wgsl!("sim/reorder.wgsl")],
};
pub const DENSITY: ShaderModuleSource = ShaderModuleSource {
    label: "density",
    files: &[COMMON, NEIGHBOURS, wgsl!("sim/density.wgsl")],
};
pub const PRESSURE: ShaderModuleSource = ShaderModuleSource {
    label: "pressure",
    files: &[COMMON, NEIGHBOURS, wgsl!("sim/pressure.wgsl")],
};
const OBSTACLES: (&str, &str) = wgsl!("sim/obstacles.wgsl");

pub const INTEGRATE: ShaderModuleSource = ShaderModuleSource {
    label: "integrate",
    files: &[COMMON, NEIGHBOURS, OBSTACLES, wgsl!("sim/integrate.wgsl")],
};

pub const PICK: ShaderModuleSource = ShaderModuleSource {
    label: "pick",
    files: &[wgsl!("sim/pick.wgsl")],
};

const VIEW: (&str, &str) = wgsl!("render/view.wgsl");

pub const PARTICLES: ShaderModuleSource = ShaderModuleSource {
    label: "particles",
    files: &[VIEW, IMPOSTOR, wgsl!("render/particles.wgsl")],
};
pub const CONTAINER: ShaderModuleSource = ShaderModuleSource {
    label: "container",
    files: &[VIEW, wgsl!("render/container.wgsl")],
};
pub const SOLIDS: ShaderModuleSource = ShaderModuleSource {
    label: "obstacles",
    files: &[VIEW, OBSTACLES, wgsl!("render/obstacles.wgsl")],
};
pub const FLOOR: ShaderModuleSource = ShaderModuleSource {
    label: "floor",
    files: &[VIEW, wgsl!("render/floor.wgsl")],
};

const IMPOSTOR: (&str, &str) = wgsl!("render/impostor.wgsl");
const FLUID_COMMON: (&str, &str) = wgsl!("render/fluid/common.wgsl");
const FILTER: (&str, &str) = wgsl!("render/fluid/filter.wgsl");

pub const FLUID_SPLAT: ShaderModuleSource = ShaderModuleSource {
    label: "fluid splat",
    files: &[
        VIEW,
        IMPOSTOR,
        FLUID_COMMON,
        wgsl!("render/fluid/splat.wgsl"),
    ],
};
pub const SMOOTH_BILATERAL: ShaderModuleSource = ShaderModuleSource {
    label: "smooth bilateral",
    files: &[
        VIEW,
        FLUID_COMMON,
        FILTER,
        wgsl!("render/fluid/smooth_bilateral.wgsl"),
    ],
};
pub const SMOOTH_NARROW_RANGE: ShaderModuleSource = ShaderModuleSource {
    label: "smooth narrow range",
    files: &[
        VIEW,
        FLUID_COMMON,
        FILTER,
        wgsl!("render/fluid/smooth_narrow_range.wgsl"),
    ],
};
pub const BLUR_THICKNESS: ShaderModuleSource = ShaderModuleSource {
    label: "blur thickness",
    files: &[
        VIEW,
        FLUID_COMMON,
        FILTER,
        wgsl!("render/fluid/blur_thickness.wgsl"),
    ],
};
pub const FLUID_NORMALS: ShaderModuleSource = ShaderModuleSource {
    label: "fluid normals",
    files: &[VIEW, FLUID_COMMON, wgsl!("render/fluid/normals.wgsl")],
};
pub const FLUID_SHADE: ShaderModuleSource = ShaderModuleSource {
    label: "fluid shade",
    files: &[VIEW, FLUID_COMMON, wgsl!("render/fluid/shade.wgsl")],
};

/// Every module the crate compiles; the shader tests validate each of them.
pub const ALL: &[ShaderModuleSource] = &[
    PREDICT,
    COUNTING_SORT,
    SCAN,
    BITONIC_SORT,
    REORDER,
    DENSITY,
    PRESSURE,
    INTEGRATE,
    PICK,
    PARTICLES,
    CONTAINER,
    FLOOR,
    SOLIDS,
    FLUID_SPLAT,
    SMOOTH_BILATERAL,
    SMOOTH_NARROW_RANGE,
    BLUR_THICKNESS,
    FLUID_NORMALS,
    FLUID_SHADE,
];

impl ShaderModuleSource {
    /// The complete WGSL text of the module.
    pub fn source(&self) -> String {
        let mut s = wgsl_prelude();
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
