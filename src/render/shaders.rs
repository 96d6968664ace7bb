//! The renderer's WGSL modules, each given the solver's constants and the renderer's own.

use super::shader_prelude as prelude;
use crate::gpu::shader::{compute_entries, draw_entries, shader_modules, wgsl};
use crate::sim::shaders::{COMMON as SIM_COMMON, NEIGHBOURS, OBSTACLES};

const VIEW: (&str, &str) = wgsl!("render/view.wgsl");
const FULLSCREEN: (&str, &str) = wgsl!("render/fullscreen.wgsl");
const IMPOSTOR: (&str, &str) = wgsl!("render/impostor.wgsl");
const FLUID_COMMON: (&str, &str) = wgsl!("render/fluid/common.wgsl");
const FILTER: (&str, &str) = wgsl!("render/fluid/filter.wgsl");
const SMOOTH: (&str, &str) = wgsl!("render/fluid/smooth.wgsl");
const MATERIAL: (&str, &str) = wgsl!("render/material.wgsl");
const VOLUME: (&str, &str) = wgsl!("render/volume/common.wgsl");
const WHITEWATER_COMMON: (&str, &str) = wgsl!("render/fluid/whitewater_common.wgsl");

shader_modules! {
    prelude: prelude;
    /// Every module the renderer compiles.
    ALL;
    FLOOR = "floor" [VIEW, wgsl!("render/floor.wgsl")];
    SHADOW = "shadow" [VIEW, wgsl!("render/shadow.wgsl")];
    SOLIDS = "obstacles" [VIEW, OBSTACLES, wgsl!("render/obstacles.wgsl")];
    CONTAINER = "container" [VIEW, wgsl!("render/container.wgsl")];
    COMPOSITE = "composite" [VIEW, FULLSCREEN, wgsl!("render/composite.wgsl")];
    PARTICLES = "particles" [VIEW, IMPOSTOR, wgsl!("render/particles.wgsl")];
    ANISOTROPY = "anisotropy" [SIM_COMMON, wgsl!("render/fluid/anisotropy.wgsl")];
    WHITEWATER = "whitewater" [
        SIM_COMMON, NEIGHBOURS, WHITEWATER_COMMON, wgsl!("render/fluid/whitewater.wgsl"),
    ];
    WHITEWATER_SPRITES = "whitewater sprites" [
        VIEW, IMPOSTOR, WHITEWATER_COMMON, wgsl!("render/fluid/whitewater_sprites.wgsl"),
    ];
    FLUID_SPLAT = "fluid splat" [VIEW, IMPOSTOR, FLUID_COMMON, wgsl!("render/fluid/splat.wgsl")];
    SMOOTH_BILATERAL = "smooth bilateral" [
        VIEW, FULLSCREEN, FLUID_COMMON, FILTER, SMOOTH, wgsl!("render/fluid/smooth_bilateral.wgsl"),
    ];
    SMOOTH_NARROW_RANGE = "smooth narrow range" [
        VIEW, FULLSCREEN, FLUID_COMMON, FILTER, SMOOTH,
        wgsl!("render/fluid/smooth_narrow_range.wgsl"),
    ];
    BLUR_THICKNESS = "blur thickness" [
        VIEW, FULLSCREEN, FLUID_COMMON, FILTER, wgsl!("render/fluid/blur_thickness.wgsl"),
    ];
    FLUID_NORMALS = "fluid normals" [
        VIEW, FULLSCREEN, FLUID_COMMON, wgsl!("render/fluid/normals.wgsl"),
    ];
    FLUID_SHADE = "fluid shade" [
        VIEW, FULLSCREEN, FLUID_COMMON, MATERIAL, wgsl!("render/fluid/shade.wgsl"),
    ];
    VOLUME_SPLAT = "volume splat" [VOLUME, wgsl!("render/volume/splat.wgsl")];
    VOLUME_RESOLVE = "volume resolve" [VOLUME, wgsl!("render/volume/resolve.wgsl")];
    RAY_MARCH = "ray march" [
        VIEW, FULLSCREEN, FLUID_COMMON, MATERIAL, VOLUME, wgsl!("render/raymarch.wgsl"),
    ];
    MC_MESH = "marching cubes mesh" [VOLUME, wgsl!("render/marching_cubes/mesh.wgsl")];
    MC_DRAW = "marching cubes draw" [
        VIEW, FULLSCREEN, FLUID_COMMON, MATERIAL, wgsl!("render/marching_cubes/draw.wgsl"),
    ];
}

compute_entries! {
    /// Every compute entry point of the renderer's modules, for the binding test.
    ENTRIES;
    ANISOTROPY_MAIN = ANISOTROPY.main(0 params, 1 pos, 2 list, 3 shapes, 4 shape);
    WHITEWATER_SURFACE = WHITEWATER.surface_normals(0 params, 2 pred, 4 list, 5 surface, 8 ww);
    WHITEWATER_SPAWN = WHITEWATER.spawn(
        0 params, 2 pred, 3 vel, 4 list, 5 surface, 6 diffuse, 7 head, 8 ww
    );
    WHITEWATER_ADVECT = WHITEWATER.advect(0 params, 1 offsets, 2 pred, 3 vel, 6 diffuse, 8 ww);
    VOLUME_SPLAT_MAIN = VOLUME_SPLAT.splat(10 vol, 13 positions, 14 field);
    VOLUME_RESOLVE_MAIN = VOLUME_RESOLVE.resolve(10 vol, 14 field, 15 volume_out);
    VOLUME_OCCUPANCY = VOLUME_RESOLVE.occupancy(10 vol, 14 field, 16 occupancy_out);
    MC_CLASSIFY = MC_MESH.classify(10 vol, 11 volume, 17 table, 18 offsets);
    MC_EMIT = MC_MESH.emit(10 vol, 11 volume, 17 table, 18 offsets, 19 vertices);
    MC_FINISH = MC_MESH.finish(10 vol, 18 offsets, 20 draw_args);
}

draw_entries! {
    /// Every draw of the renderer's modules, for the binding test.
    DRAWS;
    FLOOR_MAIN = FLOOR.vs_main/fs_main(0 view);
    FLOOR_SHADOWED = FLOOR.vs_main/fs_shadowed(0 view, 1 shadow_map, 2 shadow_sampler);
    SOLIDS_MAIN = SOLIDS.vs_main/fs_main(0 view, 1 obstacles);
    CONTAINER_MAIN = CONTAINER.vs_main/fs_main(0 view);
    SHADOW_MAIN = SHADOW.vs_main/fs_main(0 view, 2 pos);
    BLUR_THICKNESS_MAIN = BLUR_THICKNESS.vs_fullscreen/fs_main(2 pass_step, 3 source);
    COMPOSITE_MAIN = COMPOSITE.vs_fullscreen/fs_main(0 view, 3 scene_colour);
    PARTICLES_MAIN = PARTICLES.vs_main/fs_main(0 view, 1 pos, 2 vel);
    WHITEWATER_SPRITE = WHITEWATER_SPRITES.vs_sprite/fs_sprite(
        0 view, 1 diffuse, 2 surface_distance, 3 scene_depth
    );
    SPLAT_DEPTH = FLUID_SPLAT.vs_main/fs_depth(0 view, 2 pos);
    SPLAT_THICKNESS = FLUID_SPLAT.vs_main/fs_thickness(0 view, 2 pos);
    SPLAT_DEPTH_ELLIPSOID = FLUID_SPLAT.vs_ellipsoid/fs_depth_ellipsoid(0 view, 3 shapes);
    SPLAT_THICKNESS_ELLIPSOID = FLUID_SPLAT.vs_ellipsoid/fs_thickness_ellipsoid(
        0 view, 3 shapes
    );
    SMOOTH_BILATERAL_MAIN = SMOOTH_BILATERAL.vs_fullscreen/fs_main(
        1 fluid, 2 pass_step, 3 source
    );
    SMOOTH_NARROW_RANGE_MAIN = SMOOTH_NARROW_RANGE.vs_fullscreen/fs_main(
        1 fluid, 2 pass_step, 3 source
    );
    FLUID_NORMALS_MAIN = FLUID_NORMALS.vs_fullscreen/fs_main(0 view, 1 fluid, 3 depth);
    FLUID_SHADE_MAIN = FLUID_SHADE.vs_fullscreen/fs_main(
        0 view, 1 fluid, 3 scene_colour, 4 smoothed, 5 normals, 6 thickness, 7 raw_depth,
        8 linear_clamp, 9 scene_depth
    );
    RAY_MARCH_MAIN = RAY_MARCH.vs_fullscreen/fs_main(
        0 view, 1 fluid, 3 scene_colour, 8 linear_clamp, 9 scene_depth, 10 vol, 11 volume,
        12 occupancy
    );
    MC_THICKNESS = MC_DRAW.vs_mesh/fs_thickness(0 view, 19 vertices);
    MC_SHADE = MC_DRAW.vs_mesh/fs_shade(
        0 view, 1 fluid, 3 scene_colour, 8 linear_clamp, 19 vertices, 21 thickness
    );
    MC_BEHIND = MC_DRAW.vs_fullscreen/fs_behind(0 view, 1 fluid, 3 scene_colour);
}
