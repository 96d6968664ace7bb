//! The solver's WGSL modules, each given the solver's constants ([`super::constants`]).

use super::constants::wgsl_prelude;
use crate::gpu::shader::{wgsl, Bindings, ComputeEntry, Files, ShaderModuleSource};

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

const fn entry(
    module: ShaderModuleSource,
    entry: &'static str,
    bindings: &'static [Bindings],
) -> ComputeEntry {
    ComputeEntry {
        module,
        entry,
        bindings,
    }
}

/// What every pass that visits the neighbour lists binds: the uniforms, the grid's offsets
/// (for a crowded particle's walk), the positions it measures at, the densities and the
/// lists (`solvers::Buffers::visiting`).
const VISITING: Bindings = &[
    (0, "params"),
    (1, "offsets"),
    (2, "pred"),
    (3, "density"),
    (10, "list"),
];

pub const PREDICT_MAIN: ComputeEntry = entry(
    PREDICT,
    "main",
    &[&[
        (0, "params"),
        (1, "pos"),
        (2, "vel"),
        (3, "pred_out"),
        (4, "keys"),
        (9, "obstacles"),
    ]],
);
pub const SORT_CLEAR: ComputeEntry =
    entry(COUNTING_SORT, "clear", &[&[(0, "sort"), (2, "counts")]]);
pub const SORT_HISTOGRAM: ComputeEntry = entry(
    COUNTING_SORT,
    "histogram",
    &[&[(0, "sort"), (1, "keys"), (2, "counts"), (3, "rank")]],
);
pub const SORT_SCATTER: ComputeEntry = entry(
    COUNTING_SORT,
    "scatter",
    &[&[
        (0, "sort"),
        (1, "keys"),
        (3, "rank"),
        (4, "offsets"),
        (5, "order"),
    ]],
);
pub const SCAN_BLOCKS: ComputeEntry = entry(
    SCAN,
    "scan_blocks",
    &[&[(0, "scan"), (1, "data"), (2, "block_sums")]],
);
pub const SCAN_ADD: ComputeEntry = entry(
    SCAN,
    "add_block_sums",
    &[&[(0, "scan"), (1, "data"), (3, "scanned_sums")]],
);
pub const BITONIC_INIT: ComputeEntry = entry(
    BITONIC_SORT,
    "init",
    &[&[(1, "pairs"), (2, "sort"), (3, "keys")]],
);
pub const BITONIC_COMPARE: ComputeEntry = entry(
    BITONIC_SORT,
    "compare_exchange",
    &[&[(0, "stage"), (1, "pairs")]],
);
pub const BITONIC_FINISH: ComputeEntry = entry(
    BITONIC_SORT,
    "finish",
    &[&[(1, "pairs"), (2, "sort"), (4, "order"), (5, "offsets")]],
);
pub const REORDER_MAIN: ComputeEntry = entry(
    REORDER,
    "main",
    &[&[
        (0, "params"),
        (1, "order"),
        (2, "pred_in"),
        (3, "vel_in"),
        (4, "pred_out"),
        (5, "vel_out"),
    ]],
);
pub const LIST_MAIN: ComputeEntry = entry(
    LIST,
    "main",
    &[&[(0, "params"), (1, "offsets"), (2, "pred"), (10, "list")]],
);
pub const DENSITY_MAIN: ComputeEntry = entry(
    DENSITY,
    "main",
    &[
        VISITING,
        &[(6, "normals"), (9, "obstacles"), (11, "boundary_table")],
    ],
);
pub const PRESSURE_MAIN: ComputeEntry = entry(
    PRESSURE,
    "main",
    &[
        VISITING,
        &[
            (4, "vel_in"),
            (5, "vel_out"),
            (6, "normals"),
            (9, "obstacles"),
            (11, "boundary_table"),
        ],
    ],
);
pub const INTEGRATE_MAIN: ComputeEntry = entry(
    INTEGRATE,
    "main",
    &[
        VISITING,
        &[
            (4, "vel_in"),
            (5, "vel_io"),
            (6, "pos_out"),
            (7, "recovered"),
            (9, "obstacles"),
        ],
    ],
);
pub const WARM_MAIN: ComputeEntry = entry(
    WARM,
    "main",
    &[
        VISITING,
        &[
            (4, "sorted"),
            (5, "pos_out"),
            (7, "vel_pred"),
            (9, "obstacles"),
            (11, "boundary_table"),
        ],
    ],
);
pub const LAMBDA_MAIN: ComputeEntry = entry(
    LAMBDA,
    "main",
    &[
        VISITING,
        &[
            (4, "sorted"),
            (9, "obstacles"),
            (11, "boundary_table"),
            (12, "solve"),
        ],
    ],
);
pub const DECIDE_BEGIN: ComputeEntry = entry(
    DECIDE,
    "begin",
    &[&[(0, "params"), (12, "solve"), (13, "args")]],
);
pub const DECIDE_MAIN: ComputeEntry = entry(
    DECIDE,
    "decide",
    &[&[(0, "params"), (12, "solve"), (13, "args")]],
);
pub const CORRECT_MAIN: ComputeEntry = entry(
    CORRECT,
    "main",
    &[
        VISITING,
        &[
            (4, "sorted"),
            (5, "pos_out"),
            (9, "obstacles"),
            (11, "boundary_table"),
        ],
    ],
);
pub const COPY_MAIN: ComputeEntry = entry(
    COPY,
    "main",
    &[&[(0, "params"), (2, "pos_in"), (3, "pos_out")]],
);
pub const VELOCITY_MAIN: ComputeEntry = entry(
    VELOCITY,
    "main",
    &[&[
        (0, "params"),
        (1, "sorted"),
        (2, "vel_pred"),
        (3, "pos_io"),
        (4, "vel_out"),
        (5, "recovered"),
        (6, "density"),
        (9, "obstacles"),
        (11, "boundary_table"),
        (12, "solve"),
    ]],
);
pub const CURL_MAIN: ComputeEntry = entry(
    CURL,
    "main",
    &[VISITING, &[(4, "sorted"), (5, "vel"), (6, "surface_out")]],
);
pub const VISCOSITY_MAIN: ComputeEntry = entry(
    VISCOSITY,
    "main",
    &[
        VISITING,
        &[(4, "sorted"), (5, "vel"), (6, "surface"), (7, "vel_out")],
    ],
);
pub const PICK_MAIN: ComputeEntry =
    entry(PICK, "main", &[&[(0, "pick"), (1, "pos"), (2, "nearest")]]);

/// Every compute entry point of the solver's modules, for the binding test.
pub const ENTRIES: &[ComputeEntry] = &[
    PREDICT_MAIN,
    SORT_CLEAR,
    SORT_HISTOGRAM,
    SORT_SCATTER,
    SCAN_BLOCKS,
    SCAN_ADD,
    BITONIC_INIT,
    BITONIC_COMPARE,
    BITONIC_FINISH,
    REORDER_MAIN,
    LIST_MAIN,
    DENSITY_MAIN,
    PRESSURE_MAIN,
    INTEGRATE_MAIN,
    WARM_MAIN,
    LAMBDA_MAIN,
    DECIDE_BEGIN,
    DECIDE_MAIN,
    CORRECT_MAIN,
    COPY_MAIN,
    VELOCITY_MAIN,
    CURL_MAIN,
    VISCOSITY_MAIN,
    PICK_MAIN,
];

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
