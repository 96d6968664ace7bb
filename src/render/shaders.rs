//! The renderer's WGSL modules, each given the solver's constants and the renderer's own.

use super::shader_prelude as prelude;
use crate::gpu::shader::{wgsl, ComputeEntry, Files, ShaderModuleSource};
use crate::sim::shaders::{COMMON as SIM_COMMON, NEIGHBOURS, OBSTACLES};

const fn module(label: &'static str, files: Files) -> ShaderModuleSource {
    ShaderModuleSource {
        label,
        prelude,
        files,
    }
}

const VIEW: (&str, &str) = wgsl!("render/view.wgsl");
const FULLSCREEN: (&str, &str) = wgsl!("render/fullscreen.wgsl");
const IMPOSTOR: (&str, &str) = wgsl!("render/impostor.wgsl");
const FLUID_COMMON: (&str, &str) = wgsl!("render/fluid/common.wgsl");
const FILTER: (&str, &str) = wgsl!("render/fluid/filter.wgsl");
const SMOOTH: (&str, &str) = wgsl!("render/fluid/smooth.wgsl");
const MATERIAL: (&str, &str) = wgsl!("render/material.wgsl");
const VOLUME: (&str, &str) = wgsl!("render/volume/common.wgsl");

pub const FLOOR: ShaderModuleSource = module("floor", &[VIEW, wgsl!("render/floor.wgsl")]);
pub const SHADOW: ShaderModuleSource = module("shadow", &[VIEW, wgsl!("render/shadow.wgsl")]);
pub const SOLIDS: ShaderModuleSource = module(
    "obstacles",
    &[VIEW, OBSTACLES, wgsl!("render/obstacles.wgsl")],
);
pub const CONTAINER: ShaderModuleSource =
    module("container", &[VIEW, wgsl!("render/container.wgsl")]);
pub const COMPOSITE: ShaderModuleSource = module(
    "composite",
    &[VIEW, FULLSCREEN, wgsl!("render/composite.wgsl")],
);
pub const PARTICLES: ShaderModuleSource = module(
    "particles",
    &[VIEW, IMPOSTOR, wgsl!("render/particles.wgsl")],
);
pub const ANISOTROPY: ShaderModuleSource = module(
    "anisotropy",
    &[SIM_COMMON, wgsl!("render/fluid/anisotropy.wgsl")],
);
const WHITEWATER_COMMON: (&str, &str) = wgsl!("render/fluid/whitewater_common.wgsl");
pub const WHITEWATER: ShaderModuleSource = module(
    "whitewater",
    &[
        SIM_COMMON,
        NEIGHBOURS,
        WHITEWATER_COMMON,
        wgsl!("render/fluid/whitewater.wgsl"),
    ],
);
pub const WHITEWATER_SPRITES: ShaderModuleSource = module(
    "whitewater sprites",
    &[
        VIEW,
        IMPOSTOR,
        WHITEWATER_COMMON,
        wgsl!("render/fluid/whitewater_sprites.wgsl"),
    ],
);
pub const FLUID_SPLAT: ShaderModuleSource = module(
    "fluid splat",
    &[
        VIEW,
        IMPOSTOR,
        FLUID_COMMON,
        wgsl!("render/fluid/splat.wgsl"),
    ],
);
pub const SMOOTH_BILATERAL: ShaderModuleSource = module(
    "smooth bilateral",
    &[
        VIEW,
        FULLSCREEN,
        FLUID_COMMON,
        FILTER,
        SMOOTH,
        wgsl!("render/fluid/smooth_bilateral.wgsl"),
    ],
);
pub const SMOOTH_NARROW_RANGE: ShaderModuleSource = module(
    "smooth narrow range",
    &[
        VIEW,
        FULLSCREEN,
        FLUID_COMMON,
        FILTER,
        SMOOTH,
        wgsl!("render/fluid/smooth_narrow_range.wgsl"),
    ],
);
pub const BLUR_THICKNESS: ShaderModuleSource = module(
    "blur thickness",
    &[
        VIEW,
        FULLSCREEN,
        FLUID_COMMON,
        FILTER,
        wgsl!("render/fluid/blur_thickness.wgsl"),
    ],
);
pub const FLUID_NORMALS: ShaderModuleSource = module(
    "fluid normals",
    &[
        VIEW,
        FULLSCREEN,
        FLUID_COMMON,
        wgsl!("render/fluid/normals.wgsl"),
    ],
);
pub const FLUID_SHADE: ShaderModuleSource = module(
    "fluid shade",
    &[
        VIEW,
        FULLSCREEN,
        FLUID_COMMON,
        MATERIAL,
        wgsl!("render/fluid/shade.wgsl"),
    ],
);
pub const VOLUME_SPLAT: ShaderModuleSource =
    module("volume splat", &[VOLUME, wgsl!("render/volume/splat.wgsl")]);
pub const VOLUME_RESOLVE: ShaderModuleSource = module(
    "volume resolve",
    &[VOLUME, wgsl!("render/volume/resolve.wgsl")],
);
pub const RAY_MARCH: ShaderModuleSource = module(
    "ray march",
    &[
        VIEW,
        FULLSCREEN,
        FLUID_COMMON,
        MATERIAL,
        VOLUME,
        wgsl!("render/raymarch.wgsl"),
    ],
);
pub const MC_MESH: ShaderModuleSource = module(
    "marching cubes mesh",
    &[VOLUME, wgsl!("render/marching_cubes/mesh.wgsl")],
);
pub const MC_DRAW: ShaderModuleSource = module(
    "marching cubes draw",
    &[
        VIEW,
        FULLSCREEN,
        FLUID_COMMON,
        MATERIAL,
        wgsl!("render/marching_cubes/draw.wgsl"),
    ],
);

/// Every module the renderer compiles.
pub const ALL: &[ShaderModuleSource] = &[
    FLOOR,
    SHADOW,
    SOLIDS,
    CONTAINER,
    COMPOSITE,
    PARTICLES,
    ANISOTROPY,
    WHITEWATER,
    WHITEWATER_SPRITES,
    FLUID_SPLAT,
    SMOOTH_BILATERAL,
    SMOOTH_NARROW_RANGE,
    BLUR_THICKNESS,
    FLUID_NORMALS,
    FLUID_SHADE,
    VOLUME_SPLAT,
    VOLUME_RESOLVE,
    RAY_MARCH,
    MC_MESH,
    MC_DRAW,
];

/// The renderer's compute entry points and their bindings (see [`ComputeEntry`]).
pub const ANISOTROPY_MAIN: ComputeEntry = ComputeEntry {
    module: ANISOTROPY,
    entry: "main",
    bindings: &[&[
        (0, "params"),
        (1, "pos"),
        (2, "list"),
        (3, "shapes"),
        (4, "shape"),
    ]],
};
pub const WHITEWATER_SURFACE: ComputeEntry = ComputeEntry {
    module: WHITEWATER,
    entry: "surface_normals",
    bindings: &[&[
        (0, "params"),
        (2, "pred"),
        (4, "list"),
        (5, "surface"),
        (8, "ww"),
    ]],
};
pub const WHITEWATER_SPAWN: ComputeEntry = ComputeEntry {
    module: WHITEWATER,
    entry: "spawn",
    bindings: &[&[
        (0, "params"),
        (2, "pred"),
        (3, "vel"),
        (4, "list"),
        (5, "surface"),
        (6, "diffuse"),
        (7, "head"),
        (8, "ww"),
    ]],
};
pub const WHITEWATER_ADVECT: ComputeEntry = ComputeEntry {
    module: WHITEWATER,
    entry: "advect",
    bindings: &[&[
        (0, "params"),
        (1, "offsets"),
        (2, "pred"),
        (3, "vel"),
        (6, "diffuse"),
        (8, "ww"),
    ]],
};
pub const VOLUME_SPLAT_MAIN: ComputeEntry = ComputeEntry {
    module: VOLUME_SPLAT,
    entry: "splat",
    bindings: &[&[(10, "vol"), (13, "positions"), (14, "field")]],
};
pub const VOLUME_RESOLVE_MAIN: ComputeEntry = ComputeEntry {
    module: VOLUME_RESOLVE,
    entry: "resolve",
    bindings: &[&[(10, "vol"), (14, "field"), (15, "volume_out")]],
};
pub const VOLUME_OCCUPANCY: ComputeEntry = ComputeEntry {
    module: VOLUME_RESOLVE,
    entry: "occupancy",
    bindings: &[&[(10, "vol"), (14, "field"), (16, "occupancy_out")]],
};
pub const MC_CLASSIFY: ComputeEntry = ComputeEntry {
    module: MC_MESH,
    entry: "classify",
    bindings: &[&[(10, "vol"), (11, "volume"), (17, "table"), (18, "offsets")]],
};
pub const MC_EMIT: ComputeEntry = ComputeEntry {
    module: MC_MESH,
    entry: "emit",
    bindings: &[&[
        (10, "vol"),
        (11, "volume"),
        (17, "table"),
        (18, "offsets"),
        (19, "vertices"),
    ]],
};
pub const MC_FINISH: ComputeEntry = ComputeEntry {
    module: MC_MESH,
    entry: "finish",
    bindings: &[&[(10, "vol"), (18, "offsets"), (20, "draw_args")]],
};

/// Every compute entry point of the renderer's modules, for the binding test.
pub const ENTRIES: &[ComputeEntry] = &[
    ANISOTROPY_MAIN,
    WHITEWATER_SURFACE,
    WHITEWATER_SPAWN,
    WHITEWATER_ADVECT,
    VOLUME_SPLAT_MAIN,
    VOLUME_RESOLVE_MAIN,
    VOLUME_OCCUPANCY,
    MC_CLASSIFY,
    MC_EMIT,
    MC_FINISH,
];
