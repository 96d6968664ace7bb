//! The solver's WGSL modules, each given the solver's constants ([`super::constants`]).

use super::constants::wgsl_prelude;
use crate::gpu::shader::{compute_entries, shader_modules, wgsl, Bindings};

pub(crate) const COMMON: (&str, &str) = wgsl!("sim/common.wgsl");
pub(crate) const NEIGHBOURS: (&str, &str) = wgsl!("sim/neighbours.wgsl");
pub(crate) const OBSTACLES: (&str, &str) = wgsl!("sim/obstacles.wgsl");
const COLLIDE: (&str, &str) = wgsl!("sim/collide.wgsl");
const OBSTACLE_BLOCK: (&str, &str) = wgsl!("sim/obstacle_block.wgsl");
const NEIGHBOUR_LIST: (&str, &str) = wgsl!("sim/neighbour_list.wgsl");
const PAIRS: (&str, &str) = wgsl!("sim/pairs.wgsl");
const BOUNDARY: (&str, &str) = wgsl!("sim/boundary.wgsl");
const TENSION: (&str, &str) = wgsl!("sim/tension.wgsl");
const CONSTRAINT: (&str, &str) = wgsl!("sim/pbf/constraint.wgsl");
const SETTLE: (&str, &str) = wgsl!("sim/pbf/settle.wgsl");
const SOLVE: (&str, &str) = wgsl!("sim/pbf/solve.wgsl");
const WCSPH_HOME: (&str, &str) = wgsl!("sim/wcsph/home.wgsl");
const SORT_PARAMS: (&str, &str) = wgsl!("sim/sort_params.wgsl");

shader_modules! {
    prelude: wgsl_prelude;
    /// Every module the solver compiles.
    ALL;
    PREDICT = "predict" [COMMON, OBSTACLES, OBSTACLE_BLOCK, COLLIDE, wgsl!("sim/predict.wgsl")];
    // The sorts run without `common.wgsl`, so they run and are tested without the solver.
    COUNTING_SORT = "counting sort" [SORT_PARAMS, wgsl!("sim/counting_sort.wgsl")];
    SCAN = "scan" [wgsl!("sim/scan.wgsl")];
    BITONIC_SORT = "bitonic sort" [SORT_PARAMS, wgsl!("sim/bitonic_sort.wgsl")];
    REORDER = "reorder" [COMMON, wgsl!("sim/reorder.wgsl")];
    LIST = "neighbour list" [COMMON, NEIGHBOURS, wgsl!("sim/list.wgsl")];
    DENSITY = "density" [
        COMMON, NEIGHBOURS, NEIGHBOUR_LIST, PAIRS, WCSPH_HOME, OBSTACLES, OBSTACLE_BLOCK,
        BOUNDARY, wgsl!("sim/wcsph/density.wgsl"),
    ];
    PRESSURE = "pressure" [
        COMMON, NEIGHBOURS, NEIGHBOUR_LIST, PAIRS, WCSPH_HOME, OBSTACLES, OBSTACLE_BLOCK,
        BOUNDARY, TENSION, wgsl!("sim/wcsph/pressure.wgsl"),
    ];
    INTEGRATE = "integrate" [
        COMMON, NEIGHBOURS, NEIGHBOUR_LIST, WCSPH_HOME, OBSTACLES, OBSTACLE_BLOCK, COLLIDE,
        wgsl!("sim/wcsph/integrate.wgsl"),
    ];
    WARM = "pbf warm start" [
        COMMON, NEIGHBOURS, NEIGHBOUR_LIST, PAIRS, OBSTACLES, OBSTACLE_BLOCK, COLLIDE, BOUNDARY,
        CONSTRAINT, SETTLE, wgsl!("sim/pbf/warm.wgsl"),
    ];
    LAMBDA = "pbf lambda" [
        COMMON, NEIGHBOURS, NEIGHBOUR_LIST, PAIRS, OBSTACLES, OBSTACLE_BLOCK, BOUNDARY, CONSTRAINT,
        SOLVE, wgsl!("sim/pbf/lambda.wgsl"),
    ];
    DECIDE = "pbf decide" [COMMON, SOLVE, wgsl!("sim/pbf/decide.wgsl")];
    CORRECT = "pbf correct" [
        COMMON, NEIGHBOURS, NEIGHBOUR_LIST, PAIRS, OBSTACLES, OBSTACLE_BLOCK, COLLIDE, CONSTRAINT,
        SETTLE, wgsl!("sim/pbf/correct.wgsl"),
    ];
    COPY = "pbf copy" [COMMON, wgsl!("sim/pbf/copy.wgsl")];
    VELOCITY = "pbf velocity" [
        COMMON, OBSTACLES, OBSTACLE_BLOCK, COLLIDE, BOUNDARY, SOLVE,
        wgsl!("sim/pbf/velocity.wgsl"),
    ];
    CURL = "pbf curl" [
        COMMON, NEIGHBOURS, NEIGHBOUR_LIST, PAIRS, CONSTRAINT, wgsl!("sim/pbf/curl.wgsl"),
    ];
    VISCOSITY = "pbf viscosity" [
        COMMON, NEIGHBOURS, NEIGHBOUR_LIST, PAIRS, CONSTRAINT, TENSION,
        wgsl!("sim/pbf/viscosity.wgsl"),
    ];
    PICK = "pick" [wgsl!("sim/pick.wgsl")];
}

/// What every pass that visits the neighbour lists binds: the uniforms, the grid's offsets
/// (for a crowded particle's walk), the positions it measures at, the densities and the
/// lists.
const VISITING: Bindings = &[
    (0, "params"),
    (1, "offsets"),
    (2, "pred"),
    (3, "density"),
    (10, "list"),
];

compute_entries! {
    /// Every compute entry point of the solver's modules, for the binding test.
    ENTRIES;
    PREDICT_MAIN = PREDICT.main(0 params, 1 pos, 2 vel, 3 pred_out, 4 keys, 9 obstacles);
    SORT_CLEAR = COUNTING_SORT.clear(0 sort, 2 counts);
    SORT_HISTOGRAM = COUNTING_SORT.histogram(0 sort, 1 keys, 2 counts, 3 rank);
    SORT_SCATTER = COUNTING_SORT.scatter(0 sort, 1 keys, 3 rank, 4 offsets, 5 order);
    SCAN_BLOCKS = SCAN.scan_blocks(0 scan, 1 data, 2 block_sums);
    SCAN_ADD = SCAN.add_block_sums(0 scan, 1 data, 3 scanned_sums);
    BITONIC_INIT = BITONIC_SORT.init(1 pairs, 2 sort, 3 keys);
    BITONIC_COMPARE = BITONIC_SORT.compare_exchange(0 stage, 1 pairs);
    BITONIC_FINISH = BITONIC_SORT.finish(1 pairs, 2 sort, 4 order, 5 offsets);
    REORDER_MAIN = REORDER.main(0 params, 1 order, 2 pred_in, 3 vel_in, 4 pred_out, 5 vel_out);
    LIST_MAIN = LIST.main(0 params, 1 offsets, 2 pred, 10 list);
    DENSITY_MAIN = DENSITY.main(6 normals, 9 obstacles, 11 boundary_table, ..VISITING);
    PRESSURE_MAIN = PRESSURE.main(
        4 vel_in, 5 vel_out, 6 normals, 9 obstacles, 11 boundary_table, ..VISITING
    );
    INTEGRATE_MAIN = INTEGRATE.main(
        4 vel_in, 5 vel_io, 6 pos_out, 7 recovered, 9 obstacles, ..VISITING
    );
    WARM_MAIN = WARM.main(
        4 sorted, 5 pos_out, 7 vel_pred, 9 obstacles, 11 boundary_table, ..VISITING
    );
    LAMBDA_MAIN = LAMBDA.main(
        4 sorted, 7 wall_out, 9 obstacles, 11 boundary_table, 12 solve, ..VISITING
    );
    DECIDE_BEGIN = DECIDE.begin(0 params, 12 solve, 13 args);
    DECIDE_MAIN = DECIDE.decide(0 params, 12 solve, 13 args);
    CORRECT_MAIN = CORRECT.main(4 sorted, 5 pos_out, 7 wall, 9 obstacles, ..VISITING);
    COPY_MAIN = COPY.main(0 params, 2 pos_in, 3 pos_out);
    VELOCITY_MAIN = VELOCITY.main(
        0 params, 1 sorted, 2 vel_pred, 3 pos_io, 4 vel_out, 5 recovered, 6 density,
        9 obstacles, 11 boundary_table, 12 solve
    );
    CURL_MAIN = CURL.main(4 sorted, 5 vel, 6 surface_out, ..VISITING);
    VISCOSITY_MAIN = VISCOSITY.main(4 sorted, 5 vel, 6 surface, 7 vel_out, ..VISITING);
    PICK_MAIN = PICK.main(0 pick, 1 pos, 2 nearest);
}
