//! The marching-cubes case table, derived from the cube's faces rather than typed in. On each
//! face, every run of inside corners is cut off by one segment between the edge crossings
//! that bound it: a face whose two diagonal corners alone are inside gets two segments, the
//! same choice whichever cube the face is seen from, so neighbouring cubes agree and the
//! surface has no cracks. The segments of all six faces chain into closed loops, and each
//! loop is fanned into triangles wound counter-clockwise seen from outside the water.

/// Corner `i` of a cube sits at `(i & 1, i >> 1 & 1, i >> 2 & 1)`.
pub const CORNERS: usize = 8;

/// The twelve edges as (lower corner, upper corner): x edges, then y, then z.
pub const EDGES: [(u8, u8); 12] = edges();

/// Edge `e` runs along axis `e / 4` from the `e % 4`-th corner whose bit on that axis is
/// clear: that index with a zero bit inserted at the axis. `marching_cubes/mesh.wgsl` finds
/// an edge's corners the same way.
const fn edges() -> [(u8, u8); 12] {
    let mut out = [(0, 0); 12];
    let mut e = 0;
    while e < 12 {
        let (axis, k) = (e / 4, e as u8 % 4);
        let lo = ((k >> axis) << (axis + 1)) | (k & ((1 << axis) - 1));
        out[e] = (lo, lo | (1 << axis));
        e += 1;
    }
    out
}

fn edge_between(a: u8, b: u8) -> u8 {
    let key = (a.min(b), a.max(b));
    EDGES
        .iter()
        .position(|&e| e == key)
        .expect("corners one step apart") as u8
}

/// The four corners of each face, counter-clockwise seen from outside the cube.
fn faces() -> [[u8; 4]; 6] {
    let mut out = [[0; 4]; 6];
    for axis in 0..3 {
        let (u, v) = ((axis + 1) % 3, (axis + 2) % 3);
        for side in 0..2u8 {
            let corner = |a: u8, b: u8| (side << axis) | (a << u) | (b << v);
            // x̂_u × x̂_v = x̂_axis: counter-clockwise about the face's +axis normal.
            let ring = [corner(0, 0), corner(1, 0), corner(1, 1), corner(0, 1)];
            out[axis * 2 + side as usize] = if side == 1 {
                ring
            } else {
                [ring[0], ring[3], ring[2], ring[1]]
            };
        }
    }
    out
}

/// Per case (bit `i` set: corner `i` inside), its triangles as edge triples.
pub struct CaseTable {
    /// Case `c` owns `triangles[offsets[c]..offsets[c + 1]]`.
    pub offsets: Vec<u32>,
    pub triangles: Vec<[u8; 3]>,
}

impl CaseTable {
    pub fn new() -> Self {
        let faces = faces();
        let mut offsets = vec![0];
        let mut triangles = Vec::new();
        for case in 0..256u32 {
            let inside = |c: u8| case & (1 << c) != 0;
            // next[e]: the crossing each segment leads to from crossing e.
            let mut next = [None; 12];
            for ring in &faces {
                let crossing = |j: usize| {
                    let (a, b) = (ring[j], ring[(j + 1) % 4]);
                    (inside(a) != inside(b)).then(|| (edge_between(a, b), inside(b)))
                };
                for j in 0..4 {
                    let Some((from, true)) = crossing(j) else {
                        continue;
                    };
                    let to = (1..4)
                        .find_map(|k| crossing((j + k) % 4))
                        .expect("a face's crossings come in pairs");
                    next[from as usize] = Some(to.0);
                }
            }
            let mut seen = [false; 12];
            for start in 0..12u8 {
                if seen[start as usize] || next[start as usize].is_none() {
                    continue;
                }
                let mut ring = vec![start];
                seen[start as usize] = true;
                let mut e = next[start as usize].expect("checked");
                while e != start {
                    seen[e as usize] = true;
                    ring.push(e);
                    e = next[e as usize].expect("every crossing starts a segment");
                }
                for k in 1..ring.len() - 1 {
                    triangles.push([ring[0], ring[k], ring[k + 1]]);
                }
            }
            offsets.push(triangles.len() as u32);
        }
        Self { offsets, triangles }
    }

    /// The most triangles any case makes.
    pub fn max_per_case(&self) -> u32 {
        self.offsets
            .windows(2)
            .map(|w| w[1] - w[0])
            .max()
            .unwrap_or(0)
    }

    /// The table as the GPU reads it: the 257 offsets, then each triangle's three edges
    /// packed four bits apiece.
    pub fn words(&self) -> Vec<u32> {
        let packed = self
            .triangles
            .iter()
            .map(|t| u32::from(t[0]) | u32::from(t[1]) << 4 | u32::from(t[2]) << 8);
        self.offsets.iter().copied().chain(packed).collect()
    }
}

impl Default for CaseTable {
    fn default() -> Self {
        Self::new()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn edges_join_corners_one_step_apart_and_cover_the_cube() {
        let mut seen = std::collections::HashSet::new();
        for (a, b) in EDGES {
            assert!(a < b && (a ^ b).count_ones() == 1 && (a as usize) < CORNERS);
            assert!(seen.insert((a, b)));
        }
        assert_eq!(seen.len(), 12);
    }

    #[test]
    fn empty_and_full_cubes_have_no_surface_and_diagonal_corners_stay_apart() {
        let t = CaseTable::new();
        let count = |c: usize| t.offsets[c + 1] - t.offsets[c];
        assert_eq!(count(0), 0);
        assert_eq!(count(255), 0);
        assert_eq!(count(1), 1);
        // Corners 0 and 3, diagonal on the z = 0 face, are cut off one by one; so are the
        // cube's opposite corners 0 and 7; 0 and 1 share an edge and one quad.
        assert_eq!(count(0b1001), 2);
        assert_eq!(count(0b1000_0001), 2);
        assert_eq!(count(0b11), 2);
        assert!(t.max_per_case() <= 12, "{}", t.max_per_case());
    }

    #[test]
    fn every_crossed_edge_and_only_those_gets_a_vertex() {
        // Every crossed edge gets a vertex, and only crossed edges do. (Whether the pieces
        // join into a closed surface is the mesh test's: a ball's mesh has no open edge.)
        let t = CaseTable::new();
        for case in 0..256usize {
            let tris = &t.triangles[t.offsets[case] as usize..t.offsets[case + 1] as usize];
            let crossed = EDGES
                .iter()
                .filter(|(a, b)| (case >> a & 1) != (case >> b & 1))
                .count();
            let vertices: std::collections::HashSet<u8> = tris.iter().flatten().copied().collect();
            assert_eq!(vertices.len(), crossed, "case {case}");
        }
    }
}
