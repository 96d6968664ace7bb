//! The solver's WGSL modules, each given the solver's constants ([`super::constants`]).

use super::constants::wgsl_prelude;
use crate::gpu::shader::{wgsl, Files, ShaderModuleSource};

pub(crate) const COMMON: (&str, &str) = wgsl!("sim/common.wgsl");
pub(crate) const NEIGHBOURS: (&str, &str) = wgsl!("sim/neighbours.wgsl");
pub(crate) const OBSTACLES: (&str, &str) = wgsl!("sim/obstacles.wgsl");
const COLLIDE: (&str, &str) = wgsl!("sim/collide.wgsl");
const OBSTACLE_BLOCK: (&str, &str) = wgsl!("sim/obstacle_block.wgsl");
const NEIGHBOUR_LIST: (&str, &str) = wgsl!("sim/neighbour_list.wgsl");
const BOUNDARY: (&str, &str) = wgsl!("sim/boundary.wgsl");
const TENSION: (&str, &str) = wgsl!("sim/tension.wgsl");
const CONSTRAINT: (&str, &str) = wgsl!("sim/pbf/constraint.wgsl");
const SETTLE: (&str, &str) = wgsl!("sim/pbf/settle.wgsl");
const SOLVE: (&str, &str) = wgsl!("sim/pbf/solve.wgsl");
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
    &[
        COMMON,
        OBSTACLES,
        OBSTACLE_BLOCK,
        COLLIDE,
        wgsl!("sim/predict.wgsl"),
    ],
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
        OBSTACLES,
        OBSTACLE_BLOCK,
        BOUNDARY,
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
        OBSTACLES,
        OBSTACLE_BLOCK,
        BOUNDARY,
        TENSION,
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
        OBSTACLE_BLOCK,
        COLLIDE,
        wgsl!("sim/wcsph/integrate.wgsl"),
    ],
);
pub const WARM: ShaderModuleSource = module(
    "pbf warm start",
    &[
        COMMON,
        NEIGHBOURS,
        NEIGHBOUR_LIST,
        OBSTACLES,
        OBSTACLE_BLOCK,
        COLLIDE,
        BOUNDARY,
        CONSTRAINT,
        SETTLE,
        wgsl!("sim/pbf/warm.wgsl"),
    ],
);
pub const LAMBDA: ShaderModuleSource = module(
    "pbf lambda",
    &[
        COMMON,
        NEIGHBOURS,
        NEIGHBOUR_LIST,
        OBSTACLES,
        OBSTACLE_BLOCK,
        BOUNDARY,
        CONSTRAINT,
        SOLVE,
        wgsl!("sim/pbf/lambda.wgsl"),
    ],
);
pub const DECIDE: ShaderModuleSource =
    module("pbf decide", &[COMMON, SOLVE, wgsl!("sim/pbf/decide.wgsl")]);
pub const CORRECT: ShaderModuleSource = module(
    "pbf correct",
    &[
        COMMON,
        NEIGHBOURS,
        NEIGHBOUR_LIST,
        OBSTACLES,
        OBSTACLE_BLOCK,
        COLLIDE,
        BOUNDARY,
        CONSTRAINT,
        SETTLE,
        wgsl!("sim/pbf/correct.wgsl"),
    ],
);
pub const COPY: ShaderModuleSource = module("pbf copy", &[COMMON, wgsl!("sim/pbf/copy.wgsl")]);
pub const VELOCITY: ShaderModuleSource = module(
    "pbf velocity",
    &[
        COMMON,
        OBSTACLES,
        OBSTACLE_BLOCK,
        COLLIDE,
        BOUNDARY,
        SOLVE,
        wgsl!("sim/pbf/velocity.wgsl"),
    ],
);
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
        TENSION,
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
    WARM,
    LAMBDA,
    DECIDE,
    CORRECT,
    COPY,
    VELOCITY,
    CURL,
    VISCOSITY,
    PICK,
];
