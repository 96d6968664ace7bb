//! The marching-cubes CPU twin: the same cases, the same table and the same interpolation
//! as `marching_cubes/mesh.wgsl`, over a volume's resolved samples, in the GPU's order.

use super::table::{CaseTable, EDGES};
use crate::render::volume::grid::VolumeGrid;
use glam::{UVec3, Vec3};

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Vertex {
    pub position: Vec3,
    /// Unit normal, pointing out of the water.
    pub normal: Vec3,
}

fn corner(cell: UVec3, k: u8) -> UVec3 {
    cell + UVec3::new(
        u32::from(k & 1),
        u32::from(k >> 1 & 1),
        u32::from(k >> 2 & 1),
    )
}

/// The triangles of the `iso` surface of `samples` (density, gradient per sample of `grid`),
/// cube by cube with x fastest, each cube's in table order.
pub fn mesh(
    samples: &[[f32; 4]],
    grid: &VolumeGrid,
    iso: f32,
    table: &CaseTable,
) -> Vec<[Vertex; 3]> {
    let at = |c: UVec3| samples[grid.index(c)];
    let cells = grid.cells();
    let mut out = Vec::new();
    for z in 0..cells.z {
        for y in 0..cells.y {
            for x in 0..cells.x {
                let cell = UVec3::new(x, y, z);
                let case = (0..8u8)
                    .filter(|&k| at(corner(cell, k))[0] >= iso)
                    .fold(0usize, |c, k| c | 1 << k);
                let tris = table.offsets[case] as usize..table.offsets[case + 1] as usize;
                for tri in &table.triangles[tris] {
                    out.push(tri.map(|e| {
                        let (lo, hi) = EDGES[e as usize];
                        let (a, b) = (corner(cell, lo), corner(cell, hi));
                        let (sa, sb) = (at(a), at(b));
                        let t = (iso - sa[0]) / (sb[0] - sa[0]);
                        let ga = Vec3::new(sa[1], sa[2], sa[3]);
                        let gb = Vec3::new(sb[1], sb[2], sb[3]);
                        let g = ga.lerp(gb, t);
                        Vertex {
                            position: grid.origin
                                + (a.as_vec3() + t * (b.as_vec3() - a.as_vec3())) * grid.cell,
                            normal: if g.length_squared() > 1e-12 {
                                -g.normalize()
                            } else {
                                Vec3::Y
                            },
                        }
                    }));
                }
            }
        }
    }
    out
}

/// The volume a closed, outward-wound mesh encloses (the divergence theorem).
pub fn enclosed_volume(triangles: &[[Vec3; 3]]) -> f32 {
    triangles
        .iter()
        .map(|[a, b, c]| a.dot(b.cross(*c)) / 6.0)
        .sum()
}

/// Edges used by other than exactly one triangle in each direction, after welding
/// vertices that are bit-identical: none for a closed, consistently wound mesh. Triangles
/// that collapsed to a segment (a sample exactly at the iso level) add an edge and its
/// reverse, so they are left out.
pub fn open_edges(triangles: &[[Vec3; 3]]) -> usize {
    use std::collections::HashMap;
    let key = |v: Vec3| v.to_array().map(f32::to_bits);
    let mut directed: HashMap<([u32; 3], [u32; 3]), i32> = HashMap::new();
    for t in triangles {
        let [a, b, c] = t.map(key);
        if a == b || b == c || c == a {
            continue;
        }
        for k in 0..3 {
            let (a, b) = (key(t[k]), key(t[(k + 1) % 3]));
            *directed.entry((a, b)).or_default() += 1;
        }
    }
    directed
        .iter()
        .filter(|&(&(a, b), &n)| n != 1 || directed.get(&(b, a)) != Some(&1))
        .count()
}
