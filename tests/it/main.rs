//! The integration tests, one crate so that wgpu and the library link once: each module is one
//! concern (a solver pass against its CPU twin, the physics against experiments, the app, the
//! renderer, links, the CLI). `common` holds what several share: the GPU, simulations of a
//! state on either backend, offscreen targets, a still frame, charts.

mod common;

mod anisotropy;
mod app;
mod cli;
mod emitters;
mod fluid_render;
mod fuzz;
mod golden;
mod gpu_memory;
mod gpu_solver;
mod gpu_sort;
mod host;
mod interaction;
mod obstacles;
mod params;
mod physics;
mod render;
mod settings_table;
mod shaders;
mod shadow;
mod share;
mod volume_render;
mod whitewater;
