//! The solver's WGSL modules, each given the solver's constants ([`super::constants`]).

use super::constants::wgsl_prelude;
use crate::gpu::shader::{wgsl, Files, ShaderModuleSource};

pub(crate) const COMMON: (&str, &str) = wgsl!("sim/common.wgsl");
pub(crate) const NEIGHBOURS: (&str, &str) = wgsl!("sim/neighbours.wgsl");
pub(crate) const OBSTACLES: (&str, &str) = wgsl!("sim/obstacles.wgsl");
const COLLIDE: (&str, &str) = wgsl!("sim/collide.wgsl");
const NEIGHBOUR_LIST: (&str, &str) = wgsl!("sim/neighbour_list.wgsl");
const CONSTRAINT: (&str, &str) = wgsl!("sim/pbf/constraint.wgsl");
const WCSPH_HOME: (&str, &str) = wgsl!("sim/wcsph/home.wgsl");

const fn module(label: &'static str, files: Files) -> ShaderModuleSource {
    let prelude = wgsl_prelude;
    ShaderModuleSource {
        label,
        prelude,
        files,
    }
}

pub const PREDICT: ShaderModuleSource = module(
    "predict",
    &[COMMON, OBSTACLES, COLLIDE, wgsl!("sim/predict.wgsl")],
);
// The sorts run without `common.wgsl`, so they run and are tested without the solver.
pub const COUNTING_SORT: ShaderModuleSource =
    module("counting sort", &[wgsl!("sim/counting_sort.wgsl")]);
pub const SCAN: ShaderModuleSource = module("scan", &[wgsl!("sim/scan.wgsl")]);
pub const BITONIC_SORT: ShaderModuleSource =
    module("bitonic sort", &[wgsl!("sim/bitonic_sort.wgsl")]);
pub const REORDER: ShaderModuleSource = module("reorder", &[COMMON, wgsl!("sim/reorder.wgsl")]);
pub const LIST: ShaderModuleSource = module(
    "neighbour list",
    &[COMMON, NEIGHBOURS, wgsl!("sim/list.wgsl")],
);
pub const DENSITY: ShaderModuleSource = module(
    "density",
    &[
        COMMON,
        NEIGHBOURS,
        NEIGHBOUR_LIST,
        WCSPH_HOME,
        wgsl!("sim/wcsph/density.wgsl"),
    ],
);
pub const PRESSURE: ShaderModuleSource = module(
    "pressure",
    &[
        COMMON,
        NEIGHBOURS,
        NEIGHBOUR_LIST,
        WCSPH_HOME,
        wgsl!("sim/wcsph/pressure.wgsl"),
    ],
);
pub const INTEGRATE: ShaderModuleSource = module(
    "integrate",
    &[
        COMMON,
        NEIGHBOURS,
        NEIGHBOUR_LIST,
        WCSPH_HOME,
        OBSTACLES,
        COLLIDE,
        wgsl!("sim/wcsph/integrate.wgsl"),
    ],
);
pub const LAMBDA: ShaderModuleSource = module(
    "pbf lambda",
    &[
        COMMON,
        NEIGHBOURS,
        NEIGHBOUR_LIST,
        CONSTRAINT,
        wgsl!("sim/pbf/lambda.wgsl"),
    ],
);
pub const CORRECT: ShaderModuleSource = module(
    "pbf correct",
    &[
        COMMON,
        NEIGHBOURS,
        NEIGHBOUR_LIST,
        OBSTACLES,
        COLLIDE,
        CONSTRAINT,
        wgsl!("sim/pbf/correct.wgsl"),
    ],
);
pub const VELOCITY: ShaderModuleSource =
    module("pbf velocity", &[COMMON, wgsl!("sim/pbf/velocity.wgsl")]);
pub const CURL: ShaderModuleSource = module(
    "pbf curl",
    &[
        COMMON,
        NEIGHBOURS,
        NEIGHBOUR_LIST,
        CONSTRAINT,
        wgsl!("sim/pbf/curl.wgsl"),
    ],
);
pub const VISCOSITY: ShaderModuleSource = module(
    "pbf viscosity",
    &[
        COMMON,
        NEIGHBOURS,
        NEIGHBOUR_LIST,
        CONSTRAINT,
        wgsl!("sim/pbf/viscosity.wgsl"),
    ],
);
pub const PICK: ShaderModuleSource = module("pick", &[wgsl!("sim/pick.wgsl")]);

/// Every module the solver compiles.
pub const ALL: &[ShaderModuleSource] = &[
    PREDICT,
    COUNTING_SORT,
    SCAN,
    BITONIC_SORT,
    REORDER,
    LIST,
    DENSITY,
    PRESSURE,
    INTEGRATE,
    LAMBDA,
    CORRECT,
    VELOCITY,
    CURL,
    VISCOSITY,
    PICK,
];
