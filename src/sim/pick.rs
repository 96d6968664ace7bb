//! Picking: the point where a ray from the camera first meets the fluid. The GPU backend runs
//! a pick pass over its positions; [`nearest_hit`] is its CPU twin and the CPU backend's pick.

use crate::gpu::Readback;
use glam::Vec3;

/// A ray in world space; `dir` has unit length.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ray {
    pub origin: Vec3,
    pub dir: Vec3,
}

impl Ray {
    pub fn at(&self, t: f32) -> Vec3 {
        self.origin + self.dir * t
    }
}

/// Distance along `ray` to the first particle sphere of `radius` it enters, if any; the
/// GPU pass computes the same.
pub fn nearest_hit(
    positions: impl IntoIterator<Item = Vec3>,
    ray: Ray,
    radius: f32,
) -> Option<f32> {
    let r2 = radius * radius;
    positions
        .into_iter()
        .filter_map(|p| {
            let to_p = p - ray.origin;
            let along = to_p.dot(ray.dir);
            let miss2 = to_p.dot(to_p) - along * along;
            (along > 0.0 && miss2 <= r2).then(|| (along - (r2 - miss2).max(0.0).sqrt()).max(0.0))
        })
        .min_by(f32::total_cmp)
}

/// A pick on its way back.
pub struct PendingPick {
    pub ray: Ray,
    answer: Answer,
}

enum Answer {
    /// The nearest distance's bits, `u32::MAX` for a miss.
    Gpu(wgpu::Device, Readback<u32>),
    Ready(Option<f32>),
}

impl PendingPick {
    pub(crate) fn gpu(ray: Ray, device: wgpu::Device, readback: Readback<u32>) -> Self {
        Self {
            ray,
            answer: Answer::Gpu(device, readback),
        }
    }

    pub(crate) fn ready(ray: Ray, hit: Option<f32>) -> Self {
        Self {
            ray,
            answer: Answer::Ready(hit),
        }
    }

    /// `Some(hit distance, or None for a miss)` once the answer is in.
    pub fn try_take(&mut self) -> Option<Option<f32>> {
        match &mut self.answer {
            Answer::Gpu(_, r) => r
                .try_take()
                .map(|r| r.ok().and_then(|v| decode(v.first().copied()?))),
            Answer::Ready(hit) => Some(*hit),
        }
    }

    pub async fn wait(self) -> Option<f32> {
        match self.answer {
            Answer::Gpu(device, r) => decode(*r.wait(&device).await.ok()?.first()?),
            Answer::Ready(hit) => hit,
        }
    }
}

fn decode(bits: u32) -> Option<f32> {
    (bits != u32::MAX).then(|| f32::from_bits(bits))
}
