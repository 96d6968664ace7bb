//! Anisotropic splats (Yu & Turk 2013, *Reconstructing surfaces of particle-based fluids
//! using anisotropic kernels*): each particle drawn as an ellipsoid shaped by the weighted
//! covariance of its neighbours, so a flat surface of a few thousand particles is flat and
//! a thin sheet stays a sheet. The neighbours are the solver's own lists
//! ([`crate::sim::NeighbourLists`]); the compute pass is `shaders/render/fluid/anisotropy.wgsl`
//! and [`ellipsoids`] its CPU twin.

use crate::gpu::layout::gpu_struct;
use crate::gpu::{dispatch, groups, grown, uniform, GpuContext};
use crate::render::pipeline::Cached;
use crate::sim::constants::{MAX_NEIGHBOURS, WORKGROUP_SIZE};
use crate::sim::NeighbourLists;
use glam::{Mat3, Vec3, Vec4};
use std::sync::Arc;

/// Fewest listed neighbours (the particle itself among them) whose spread describes a
/// surface; a particle with fewer (spray, a thin jet) stays a sphere.
pub const MIN_NEIGHBOURS: u32 = 12;
/// Widest over thinnest radius of an ellipsoid at most (Yu & Turk's k_r).
pub const MAX_STRETCH: f32 = 4.0;
/// How far a centre moves toward its neighbours' weighted mean (Yu & Turk's λ).
pub const SMOOTHING: f32 = 0.9;
/// Cyclic Jacobi sweeps: a symmetric 3×3 matrix is diagonal to f32 precision after four.
pub const SWEEPS: u32 = 6;

gpu_struct! {
    /// One particle's splat.
    pub struct Ellipsoid {
        /// xyz: the smoothed centre, m.
        pub centre: [f32; 4],
        /// The principal axes (xyz), each as long as its radius in splat radii.
        pub axis0: [f32; 4],
        pub axis1: [f32; 4],
        pub axis2: [f32; 4],
    }
}

gpu_struct! {
    pub struct AnisotropyParams {
        /// Particles drawn; those past the solver's `particle_count` were never listed.
        pub count: u32,
        pub _pad0: u32,
        pub _pad1: u32,
        pub _pad2: u32,
    }
}

impl Ellipsoid {
    /// A sphere of one splat radius at `centre`.
    pub fn sphere(centre: Vec3) -> Self {
        Self {
            centre: centre.extend(1.0).to_array(),
            axis0: [1.0, 0.0, 0.0, 0.0],
            axis1: [0.0, 1.0, 0.0, 0.0],
            axis2: [0.0, 0.0, 1.0, 0.0],
        }
    }

    pub fn axes(&self) -> [Vec3; 3] {
        [self.axis0, self.axis1, self.axis2].map(|a| Vec3::from_slice(&a[..3]))
    }

    /// The ellipsoid's quadratic form Σ aₖaₖᵀ, the same whatever order or sign the axes
    /// come in: what the GPU and the twin are compared by.
    pub fn form(&self) -> Mat3 {
        self.axes().iter().fold(Mat3::ZERO, |m, a| {
            m + Mat3::from_cols(*a * a.x, *a * a.y, *a * a.z)
        })
    }
}

fn weight(d: Vec3, inv_h: f32) -> f32 {
    let q = d.length() * inv_h;
    (1.0 - q * q * q).max(0.0)
}

/// One Jacobi rotation in the (p, q) plane, as the shader's `rotate`.
fn rotate(a: &mut Mat3, v: &mut Mat3, p: usize, q: usize) {
    let apq = a.col(q)[p];
    if apq.abs() < 1e-30 {
        return;
    }
    let theta = (a.col(q)[q] - a.col(p)[p]) / (2.0 * apq);
    let sign = if theta >= 0.0 { 1.0 } else { -1.0 };
    let t = sign / (theta.abs() + (theta * theta + 1.0).sqrt());
    let c = 1.0 / (t * t + 1.0).sqrt();
    let s = t * c;
    let mut j = Mat3::IDENTITY.to_cols_array_2d();
    j[p][p] = c;
    j[q][q] = c;
    j[q][p] = s;
    j[p][q] = -s;
    let j = Mat3::from_cols_array_2d(&j);
    *a = j.transpose() * *a * j;
    *v *= j;
}

/// What the compute pass writes for the particles at `positions` (the solver's order):
/// `list` as the solver wrote it (`stride` entries per row), its first `listed` particles
/// listed, `h` the solver's support radius.
pub fn ellipsoids(
    positions: &[Vec4],
    list: &[u32],
    stride: usize,
    listed: usize,
    h: f32,
) -> Vec<Ellipsoid> {
    let inv_h = 1.0 / h;
    (0..positions.len())
        .map(|i| {
            let xi = positions[i].truncate();
            let n = if i < listed { list[i] } else { 0 };
            if !(MIN_NEIGHBOURS..=MAX_NEIGHBOURS).contains(&n) || !xi.is_finite() {
                return Ellipsoid::sphere(xi);
            }
            let offsets: Vec<Vec3> = (1..=n as usize)
                .map(|k| positions[list[k * stride + i] as usize].truncate() - xi)
                .collect();
            let total: f32 = offsets.iter().map(|&d| weight(d, inv_h)).sum();
            let mean = offsets
                .iter()
                .fold(Vec3::ZERO, |m, &d| m + weight(d, inv_h) * d)
                / total;
            let mut c = offsets.iter().fold(Mat3::ZERO, |c, &d| {
                let w = weight(d, inv_h) / total;
                let o = d - mean;
                c + Mat3::from_cols(o * (w * o.x), o * (w * o.y), o * (w * o.z))
            });
            let mut v = Mat3::IDENTITY;
            for _ in 0..SWEEPS {
                rotate(&mut c, &mut v, 0, 1);
                rotate(&mut c, &mut v, 0, 2);
                rotate(&mut c, &mut v, 1, 2);
            }
            let spread = Vec3::new(c.x_axis.x, c.y_axis.y, c.z_axis.z).max(Vec3::ZERO);
            let widest = spread.max_element();
            if widest.is_nan() || widest <= 0.0 {
                return Ellipsoid::sphere(xi);
            }
            let spread = spread.max(Vec3::splat(widest / MAX_STRETCH));
            let radii = spread / spread.element_product().powf(1.0 / 3.0);
            Ellipsoid {
                centre: (xi + SMOOTHING * mean).extend(1.0).to_array(),
                axis0: (v.x_axis * radii.x).extend(0.0).to_array(),
                axis1: (v.y_axis * radii.y).extend(0.0).to_array(),
                axis2: (v.z_axis * radii.z).extend(0.0).to_array(),
            }
        })
        .collect()
}

/// Bytes of one particle's ellipsoid.
pub const ELLIPSOID_BYTES: u64 = std::mem::size_of::<Ellipsoid>() as u64;

/// The compute pass and the buffer it writes.
pub struct Anisotropy {
    pipeline: Arc<wgpu::ComputePipeline>,
    params: crate::gpu::Buffer,
    /// The count `params` holds, so a frame uploads it only when it changed.
    count: u32,
    shapes: Option<crate::gpu::Buffer>,
    /// Over each of the solver's two position buffers.
    groups: [Cached<[wgpu::Buffer; 3], wgpu::BindGroup>; 2],
}

impl Anisotropy {
    pub fn new(ctx: &GpuContext) -> Self {
        Self {
            pipeline: ctx.shared("anisotropy", |device| {
                crate::render::shaders::ANISOTROPY_MAIN.pipeline(device)
            }),
            params: uniform(&ctx.device, "anisotropy", &AnisotropyParams::default()),
            count: AnisotropyParams::default().count,
            shapes: None,
            groups: Default::default(),
        }
    }

    /// Records the pass for `count` particles, the current ones of `positions`; the buffer
    /// of their ellipsoids, or `None` where that many do not fit one binding.
    pub fn encode(
        &mut self,
        ctx: &GpuContext,
        (encoder, timestamp_writes): (
            &mut wgpu::CommandEncoder,
            Option<wgpu::ComputePassTimestampWrites<'_>>,
        ),
        neighbours: NeighbourLists<'_>,
        (positions, current): ([&wgpu::Buffer; 2], usize),
        count: u32,
    ) -> Option<&wgpu::Buffer> {
        let device = &ctx.device;
        let bytes = u64::from(count.max(1)) * ELLIPSOID_BYTES;
        let shapes = grown(&mut self.shapes, device, "ellipsoids", bytes)?;
        if count != self.count {
            ctx.queue.write_buffer(
                &self.params,
                0,
                bytemuck::bytes_of(&AnisotropyParams {
                    count,
                    ..AnisotropyParams::default()
                }),
            );
            self.count = count;
        }
        let key = [
            positions[current].clone(),
            neighbours.list.clone(),
            (**shapes).clone(),
        ];
        let (pipeline, params) = (&self.pipeline, &self.params);
        let group = self.groups[current].get(&key, || {
            crate::render::shaders::ANISOTROPY_MAIN.bind(
                device,
                pipeline,
                &[
                    ("params", neighbours.params),
                    ("pos", positions[current]),
                    ("list", neighbours.list),
                    ("shapes", shapes),
                    ("shape", params),
                ],
            )
        });
        let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
            label: Some("anisotropy"),
            timestamp_writes,
        });
        dispatch(&mut pass, pipeline, group, groups(count, WORKGROUP_SIZE));
        drop(pass);
        Some(shapes)
    }
}
