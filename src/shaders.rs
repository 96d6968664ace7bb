//! Every WGSL module the crate compiles, the solver's and the renderer's: the shader tests
//! validate each of them and check the shared structs against them.

use crate::gpu::shader::ShaderModuleSource;

pub fn all() -> Vec<ShaderModuleSource> {
    [crate::sim::shaders::ALL, crate::render::shaders::ALL].concat()
}
