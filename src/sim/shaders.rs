//! The solver's WGSL modules, each given the solver's constants ([`super::constants`]).

use super::constants::wgsl_prelude;
use crate::gpu::shader::{wgsl, Files, ShaderModuleSource};

const COMMON: (&str, &str) = wgsl!("sim/common.wgsl");
const NEIGHBOURS: (&str, &str) = wgsl!("sim/neighbours.wgsl");
pub(crate) const OBSTACLES: (&str, &str) = wgsl!("sim/obstacles.wgsl");

const fn module(label: &'static str, files: Files) -> ShaderModuleSource {
    let prelude = wgsl_prelude;
    ShaderModuleSource {
        label,
        prelude,
        files,
    }
}

pub const PREDICT: ShaderModuleSource = module("predict", &[COMMON, wgsl!("sim/predict.wgsl")]);
// The sorts run without `common.wgsl`, so they run and are tested without the solver.
pub const COUNTING_SORT: ShaderModuleSource =
    module("counting sort", &[wgsl!("sim/counting_sort.wgsl")]);
pub const SCAN: ShaderModuleSource = module("scan", &[wgsl!("sim/scan.wgsl")]);
pub const BITONIC_SORT: ShaderModuleSource =
    module("bitonic sort", &[wgsl!("sim/bitonic_sort.wgsl")]);
pub const REORDER: ShaderModuleSource = module("reorder", &[COMMON, wgsl!("sim/reorder.wgsl")]);
pub const DENSITY: ShaderModuleSource =
    module("density", &[COMMON, NEIGHBOURS, wgsl!("sim/density.wgsl")]);
pub const PRESSURE: ShaderModuleSource = module(
    "pressure",
    &[COMMON, NEIGHBOURS, wgsl!("sim/pressure.wgsl")],
);
pub const INTEGRATE: ShaderModuleSource = module(
    "integrate",
    &[COMMON, NEIGHBOURS, OBSTACLES, wgsl!("sim/integrate.wgsl")],
);
pub const PICK: ShaderModuleSource = module("pick", &[wgsl!("sim/pick.wgsl")]);

/// Every module the solver compiles.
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
];
