//! The look of a page without WebGPU, in plain Rust: the tank, floor and obstacles as
//! triangles and lines, the light and colours, for the WebGL2 sprites in `crate::web::webgl`
//! (which only uploads and draws them).

use super::uniforms::LIGHT;
use crate::sim::{Aabb, Obstacle};
use glam::{Mat4, Vec3};

/// sRGB colours: WebGL writes them to the canvas as they are.
pub const WATER: [f32; 3] = [0.16, 0.52, 0.86];
pub const SOLID: [f32; 3] = [0.55, 0.52, 0.47];
pub const FLOOR: [f32; 3] = [0.16, 0.18, 0.22];
pub const EDGES: [f32; 3] = [0.45, 0.55, 0.65];

/// The clear colour: the GPU renderer's background, which is linear, encoded as sRGB.
pub fn background() -> [f32; 3] {
    super::BACKGROUND.map(linear_to_srgb)
}

fn linear_to_srgb(c: f32) -> f32 {
    if c <= 0.003_130_8 {
        12.92 * c
    } else {
        1.055 * c.powf(1.0 / 2.4) - 0.055
    }
}

/// The light's direction in view space, toward the light.
pub fn view_light(view: Mat4) -> [f32; 3] {
    view.transform_vector3(LIGHT)
        .normalize_or(Vec3::Y)
        .to_array()
}

/// Interleaved position + normal triangles, 6 floats a vertex.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Mesh {
    pub vertices: Vec<f32>,
}

impl Mesh {
    pub fn vertex_count(&self) -> usize {
        self.vertices.len() / 6
    }

    fn quad(&mut self, corners: [Vec3; 4], normal: Vec3) {
        for i in [0, 1, 2, 0, 2, 3] {
            self.vertices.extend(corners[i].to_array());
            self.vertices.extend(normal.to_array());
        }
    }

    /// The six faces of a box, each wound counter-clockwise seen from outside.
    fn cuboid(&mut self, min: Vec3, max: Vec3) {
        let c = |x: bool, y: bool, z: bool| {
            Vec3::new(
                if x { max.x } else { min.x },
                if y { max.y } else { min.y },
                if z { max.z } else { min.z },
            )
        };
        let (f, t) = (false, true);
        self.quad([c(t, f, f), c(t, t, f), c(t, t, t), c(t, f, t)], Vec3::X);
        self.quad([c(f, f, f), c(f, f, t), c(f, t, t), c(f, t, f)], -Vec3::X);
        self.quad([c(f, t, f), c(f, t, t), c(t, t, t), c(t, t, f)], Vec3::Y);
        self.quad([c(f, f, f), c(t, f, f), c(t, f, t), c(f, f, t)], -Vec3::Y);
        self.quad([c(f, f, t), c(t, f, t), c(t, t, t), c(f, t, t)], Vec3::Z);
        self.quad([c(f, f, f), c(f, t, f), c(t, t, f), c(t, f, f)], -Vec3::Z);
    }
}

/// The floor under the tank (a margin wider, just below it) and the box obstacles.
pub fn solids(container: Aabb, obstacles: &[Obstacle]) -> (Mesh, Mesh) {
    let mut floor = Mesh::default();
    let size = container.max - container.min;
    let margin = 0.25 * size.x.max(size.z);
    let (lo, hi) = (container.min - margin, container.max + margin);
    let y = container.min.y - 1e-3 * size.y.max(1e-3);
    floor.quad(
        [
            Vec3::new(lo.x, y, lo.z),
            Vec3::new(lo.x, y, hi.z),
            Vec3::new(hi.x, y, hi.z),
            Vec3::new(hi.x, y, lo.z),
        ],
        Vec3::Y,
    );
    let mut boxes = Mesh::default();
    for o in obstacles {
        if let Obstacle::Box { min, max } = *o {
            boxes.cuboid(min, max);
        }
    }
    (floor, boxes)
}

/// The tank's twelve edges as line-segment end points, 3 floats each.
pub fn tank_edges(container: Aabb) -> Vec<f32> {
    let (a, b) = (container.min, container.max);
    let corner = |i: u32| {
        Vec3::new(
            if i & 1 == 0 { a.x } else { b.x },
            if i & 2 == 0 { a.y } else { b.y },
            if i & 4 == 0 { a.z } else { b.z },
        )
    };
    let mut out = Vec::with_capacity(72);
    for i in 0..8u32 {
        for bit in [1, 2, 4] {
            if i & bit == 0 {
                out.extend(corner(i).to_array());
                out.extend(corner(i | bit).to_array());
            }
        }
    }
    out
}

/// The sphere obstacles: centre and radius.
pub fn spheres(obstacles: &[Obstacle]) -> Vec<(Vec3, f32)> {
    obstacles
        .iter()
        .filter_map(|o| match *o {
            Obstacle::Sphere { centre, radius } => Some((centre, radius)),
            Obstacle::Box { .. } => None,
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn box_faces_are_wound_outward() {
        let (_, boxes) = solids(
            Aabb::new(Vec3::ZERO, Vec3::ONE),
            &[Obstacle::Box {
                min: Vec3::splat(0.2),
                max: Vec3::splat(0.6),
            }],
        );
        assert_eq!(boxes.vertex_count(), 36);
        let centre = Vec3::splat(0.4);
        for tri in boxes.vertices.chunks_exact(18) {
            let p = |i: usize| Vec3::from_slice(&tri[6 * i..6 * i + 3]);
            let n = Vec3::from_slice(&tri[3..6]);
            let face = (p(1) - p(0)).cross(p(2) - p(0));
            assert!(face.dot(n) > 0.0, "winding disagrees with the normal {n}");
            assert!((p(0) - centre).dot(n) > 0.0, "normal {n} points inward");
        }
    }

    #[test]
    fn the_tank_has_twelve_edges_of_its_sides() {
        let edges = tank_edges(Aabb::new(Vec3::ZERO, Vec3::new(1.0, 2.0, 3.0)));
        assert_eq!(edges.len(), 12 * 6);
        let mut lengths: Vec<f32> = edges
            .chunks_exact(6)
            .map(|e| (Vec3::from_slice(&e[..3]) - Vec3::from_slice(&e[3..])).length())
            .collect();
        lengths.sort_by(f32::total_cmp);
        assert_eq!(
            lengths,
            [1.0, 1.0, 1.0, 1.0, 2.0, 2.0, 2.0, 2.0, 3.0, 3.0, 3.0, 3.0]
        );
    }

    #[test]
    fn the_floor_lies_under_the_tank_and_faces_up() {
        let (floor, _) = solids(Aabb::new(Vec3::ZERO, Vec3::ONE), &[]);
        assert_eq!(floor.vertex_count(), 6);
        for v in floor.vertices.chunks_exact(6) {
            assert!(v[1] < 0.0 && v[1] > -0.01);
            assert_eq!(&v[3..], &[0.0, 1.0, 0.0]);
        }
    }

    #[test]
    fn the_background_matches_the_gpu_renderers() {
        let b = background();
        for (s, l) in b.iter().zip(super::super::BACKGROUND) {
            assert!(*s > l && *s < 0.2, "{s} from {l}");
        }
    }
}
