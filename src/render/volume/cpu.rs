//! The density volume's CPU twin: the same splat, in the same fixed point, the same
//! differences and the same block maxima as the GPU passes, for the tests to hold them to.

use super::grid::{VolumeGrid, BLOCK};
use super::FIELD_SCALE;
use glam::{IVec3, UVec3, Vec3};

/// The field a set of particles splats into `grid`: per sample, `Σ kernel·(1 − r/h)²` over
/// particles within `h`, in [`FIELD_SCALE`] fixed point.
pub fn splat(positions: &[Vec3], grid: &VolumeGrid, h: f32, kernel: f32) -> Vec<u32> {
    let mut field = vec![0u32; grid.samples() as usize];
    let top = (grid.dims - UVec3::ONE).as_vec3();
    for &p in positions.iter().filter(|p| p.is_finite()) {
        let local = (p - grid.origin) / grid.cell;
        let reach = h / grid.cell;
        let lo = (local - reach).ceil().clamp(Vec3::ZERO, top).as_uvec3();
        let hi = (local + reach).floor().clamp(Vec3::ZERO, top).as_uvec3();
        for z in lo.z..=hi.z {
            for y in lo.y..=hi.y {
                for x in lo.x..=hi.x {
                    let c = UVec3::new(x, y, z);
                    let r = (grid.position(c) - p).length();
                    if r < h {
                        let q = 1.0 - r / h;
                        let i = grid.index(c);
                        field[i] =
                            field[i].wrapping_add((kernel * q * q * FIELD_SCALE + 0.5) as u32);
                    }
                }
            }
        }
    }
    field
}

/// Density and its gradient (central differences, one-sided at the lattice's faces) per
/// sample: what the resolve pass stores in the texture.
pub fn resolve(field: &[u32], grid: &VolumeGrid) -> Vec<[f32; 4]> {
    let max = grid.dims.as_ivec3() - IVec3::ONE;
    let at =
        |c: IVec3| field[grid.index(c.clamp(IVec3::ZERO, max).as_uvec3())] as f32 / FIELD_SCALE;
    let mut out = Vec::with_capacity(field.len());
    for z in 0..grid.dims.z as i32 {
        for y in 0..grid.dims.y as i32 {
            for x in 0..grid.dims.x as i32 {
                let c = IVec3::new(x, y, z);
                let d = |axis: IVec3| (at(c + axis) - at(c - axis)) / (2.0 * grid.cell);
                out.push([at(c), d(IVec3::X), d(IVec3::Y), d(IVec3::Z)]);
            }
        }
    }
    out
}

/// The largest density over each occupancy block's samples, its far faces included.
pub fn occupancy(field: &[u32], grid: &VolumeGrid) -> Vec<f32> {
    let blocks = grid.blocks();
    let top = grid.dims - UVec3::ONE;
    let mut out = Vec::with_capacity((blocks.x * blocks.y * blocks.z) as usize);
    for bz in 0..blocks.z {
        for by in 0..blocks.y {
            for bx in 0..blocks.x {
                let lo = UVec3::new(bx, by, bz) * BLOCK;
                let hi = (lo + UVec3::splat(BLOCK)).min(top);
                let mut m = 0u32;
                for z in lo.z..=hi.z {
                    for y in lo.y..=hi.y {
                        for x in lo.x..=hi.x {
                            m = m.max(field[grid.index(UVec3::new(x, y, z))]);
                        }
                    }
                }
                out.push(m as f32 / FIELD_SCALE);
            }
        }
    }
    out
}
