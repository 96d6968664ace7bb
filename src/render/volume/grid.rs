//! Where the density volume's samples lie: a regular lattice over the tank, padded by one
//! smoothing radius so the field falls to zero inside the volume and every surface closes.

use crate::sim::Aabb;
use glam::{UVec3, Vec3};

/// Samples per side of one occupancy block: a block whose samples all lie below the iso
/// level holds no surface (trilinear values never exceed their corners), so a ray skips it.
pub const BLOCK: u32 = 4;
/// Finest sample spacing, in smoothing radii: finer adds samples a particle must visit
/// (`(2·h/cell)³` of them) without showing more than the kernel already smooths away.
pub const MIN_CELL_PER_H: f32 = 1.0 / 3.0;
/// Bytes the volume may take per sample: the field's fixed-point counter (4), the texture's
/// density and gradient (8).
pub const BYTES_PER_SAMPLE: u64 = 12;
/// The most memory a volume may take, whatever the device offers: a phone's share.
pub const MAX_VOLUME_BYTES: u64 = 96 << 20;

/// The fewest samples along the tank's longest side the `volume_resolution` setting allows.
pub const MIN_RESOLUTION: u32 = 16;

/// What the device allows a volume.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct VolumeLimits {
    /// `maxTextureDimension3D`.
    pub max_dimension: u32,
    /// The most samples the memory budget and one storage binding hold.
    pub max_samples: u64,
}

impl VolumeLimits {
    pub fn of(limits: &wgpu::Limits) -> Self {
        let budget = MAX_VOLUME_BYTES / BYTES_PER_SAMPLE;
        let binding = limits.max_storage_buffer_binding_size / 4;
        Self {
            max_dimension: limits.max_texture_dimension_3d,
            max_samples: budget.min(binding),
        }
    }
}

/// A lattice of `dims` samples, `cell` apart, the first at `origin`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VolumeGrid {
    pub origin: Vec3,
    pub cell: f32,
    pub dims: UVec3,
}

impl VolumeGrid {
    /// `resolution` samples along the padded tank's longest side, or fewer where the sample
    /// spacing would drop below [`MIN_CELL_PER_H`]·h or the device could not hold them.
    pub fn fit(container: Aabb, h: f32, resolution: u32, limits: VolumeLimits) -> Self {
        let h = if h.is_finite() && h > 0.0 { h } else { 1e-3 };
        let min = container.min - Vec3::splat(h);
        let extent = (container.size() + Vec3::splat(2.0 * h)).max(Vec3::splat(h));
        let longest = extent.max_element();
        let mut cell = (longest / resolution.clamp(2, 4096).saturating_sub(1).max(1) as f32)
            .max(h * MIN_CELL_PER_H);
        loop {
            let dims = (extent / cell).ceil().as_uvec3() + UVec3::ONE;
            let samples = u64::from(dims.x) * u64::from(dims.y) * u64::from(dims.z);
            if (dims.max_element() <= limits.max_dimension && samples <= limits.max_samples)
                || cell >= longest
            {
                return Self {
                    origin: min,
                    cell,
                    dims: dims.min(UVec3::splat(limits.max_dimension.max(2))),
                };
            }
            cell *= 1.1;
        }
    }

    pub fn samples(&self) -> u32 {
        self.dims.x * self.dims.y * self.dims.z
    }

    /// Cubes between samples per axis.
    pub fn cells(&self) -> UVec3 {
        self.dims.max(UVec3::ONE + UVec3::ONE) - UVec3::ONE
    }

    pub fn cell_count(&self) -> u32 {
        let c = self.cells();
        c.x * c.y * c.z
    }

    /// Occupancy blocks per axis.
    pub fn blocks(&self) -> UVec3 {
        (self.cells() + UVec3::splat(BLOCK - 1)) / BLOCK
    }

    /// Index of sample `c` in the field and the texture's row-major order (x fastest).
    pub fn index(&self, c: UVec3) -> usize {
        ((c.z * self.dims.y + c.y) * self.dims.x + c.x) as usize
    }

    pub fn position(&self, c: UVec3) -> Vec3 {
        self.origin + c.as_vec3() * self.cell
    }

    /// The far corner of the lattice.
    pub fn max(&self) -> Vec3 {
        self.position(self.dims - UVec3::ONE)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const ROOMY: VolumeLimits = VolumeLimits {
        max_dimension: 2048,
        max_samples: 1 << 30,
    };

    fn tank() -> Aabb {
        Aabb::new(Vec3::ZERO, Vec3::new(1.6, 0.6, 0.3))
    }

    #[test]
    fn the_lattice_covers_the_padded_tank() {
        let g = VolumeGrid::fit(tank(), 0.03, 128, ROOMY);
        assert_eq!(g.dims.x, 128);
        assert!(g.origin.cmple(Vec3::splat(-0.03 + 1e-6)).all());
        assert!(g.max().cmpge(Vec3::new(1.63, 0.63, 0.33) - 1e-5).all());
        assert_eq!(g.index(g.dims - UVec3::ONE), g.samples() as usize - 1);
    }

    #[test]
    fn resolution_falls_back_to_what_the_device_and_the_kernel_allow() {
        let small = VolumeLimits {
            max_dimension: 64,
            max_samples: 20_000,
        };
        let g = VolumeGrid::fit(tank(), 0.03, 256, small);
        assert!(
            g.dims.max_element() <= 64 && u64::from(g.samples()) <= 20_000,
            "{g:?}"
        );
        let fine = VolumeGrid::fit(tank(), 0.03, 4096, ROOMY);
        assert!(fine.cell >= 0.03 * MIN_CELL_PER_H);
        for h in [0.0, -1.0, f32::NAN, f32::INFINITY] {
            let g = VolumeGrid::fit(tank(), h, 64, small);
            assert!(g.cell.is_finite() && g.samples() > 0, "{h}: {g:?}");
        }
    }
}
