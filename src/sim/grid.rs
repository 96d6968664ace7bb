//! The dense grid over the tank that orders particles for the neighbour passes: cells at
//! least `h` wide, keys row-major with x fastest, so the three x-adjacent cells of a row are
//! one contiguous range of sorted particles and a neighbour walk reads 9 ranges, not 27
//! cells. Every position maps to exactly one cell (those outside the tank to the nearest
//! border cell), so no two cells share a key and no walk needs a collision test.

use super::state::Aabb;
use glam::{IVec3, UVec3, Vec3};

/// The grid one frame uses, exactly as the WGSL computes with it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Grid {
    pub origin: Vec3,
    /// 1 / cell width.
    pub inv_cell: f32,
    pub dims: UVec3,
}

impl Grid {
    /// Cells `h` wide over `container`, widened (by whole factors of `h`'s width, so the
    /// cells stay at least `h`) until they fit in `table_size` keys: a huge tank with little
    /// water gets coarser cells rather than a bigger table.
    pub fn new(container: &Aabb, h: f32, table_size: u32) -> Self {
        let size = container.size().max(Vec3::ZERO);
        let mut cell = h;
        loop {
            let inv_cell = 1.0 / cell;
            let dims = (size * inv_cell).floor().as_uvec3() + UVec3::ONE;
            let cells = u64::from(dims.x)
                .saturating_mul(u64::from(dims.y))
                .saturating_mul(u64::from(dims.z));
            if cells <= u64::from(table_size.max(1)) {
                return Self {
                    origin: container.min,
                    inv_cell,
                    dims,
                };
            }
            cell *= 1.25;
        }
    }

    /// The cell of `p`, clamped onto the grid (the first cell for a non-finite `p`).
    /// Multiplying by `1/cell` (not dividing) keeps the result bit-identical to the GPU's.
    pub fn cell_of(&self, p: Vec3) -> IVec3 {
        if !p.is_finite() {
            return IVec3::ZERO;
        }
        let top = (self.dims - UVec3::ONE).as_vec3();
        let c = ((p - self.origin) * self.inv_cell)
            .floor()
            .clamp(Vec3::ZERO, top);
        IVec3::new(c.x as i32, c.y as i32, c.z as i32)
    }

    /// Row-major key of an on-grid cell.
    pub fn key(&self, c: IVec3) -> u32 {
        let c = c.as_uvec3();
        c.x + self.dims.x * (c.y + self.dims.y * c.z)
    }

    pub fn cell_count(&self) -> u32 {
        self.dims.x * self.dims.y * self.dims.z
    }

    /// The key ranges `[first, last]` a walk around `c` visits, in the GPU's order (z, then
    /// y, each row's cells x−1..=x+1 clamped to the grid).
    pub fn rows(&self, c: IVec3) -> impl Iterator<Item = (u32, u32)> + '_ {
        let d = self.dims.as_ivec3();
        let (x0, x1) = ((c.x - 1).max(0), (c.x + 1).min(d.x - 1));
        (-1..=1)
            .flat_map(move |dz| (-1..=1).map(move |dy| IVec3::new(0, c.y + dy, c.z + dz)))
            .filter(move |r| r.y >= 0 && r.y < d.y && r.z >= 0 && r.z < d.z)
            .map(move |r| {
                (
                    self.key(IVec3::new(x0, r.y, r.z)),
                    self.key(IVec3::new(x1, r.y, r.z)),
                )
            })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tank() -> Aabb {
        Aabb::new(Vec3::new(-0.5, 0.0, 2.0), Vec3::new(0.5, 0.4, 2.3))
    }

    #[test]
    fn cells_cover_the_tank_and_clamp_outside() {
        let g = Grid::new(&tank(), 0.04, 1 << 20);
        assert_eq!(g.inv_cell, 25.0);
        assert_eq!(g.dims, UVec3::new(26, 11, 8));
        assert_eq!(g.cell_of(Vec3::new(-0.5, 0.0, 2.0)), IVec3::ZERO);
        assert_eq!(g.cell_of(Vec3::new(0.5, 0.4, 2.3)), g.dims.as_ivec3() - 1);
        assert_eq!(g.cell_of(Vec3::new(-9.0, 1e9, 2.1)), IVec3::new(0, 10, 2));
        assert_eq!(g.key(g.dims.as_ivec3() - 1), g.cell_count() - 1);
        for p in [Vec3::NAN, Vec3::new(0.0, f32::INFINITY, 2.1)] {
            assert_eq!(g.cell_of(p), IVec3::ZERO);
        }
    }

    #[test]
    fn a_small_table_gets_wider_cells_never_narrower() {
        let g = Grid::new(&tank(), 0.04, 100);
        assert!(g.cell_count() <= 100);
        assert!(1.0 / g.inv_cell >= 0.04);
        let far = Aabb::new(Vec3::splat(-1e5), Vec3::splat(1e5));
        let g = Grid::new(&far, 0.001, 4096);
        assert!(g.cell_count() <= 4096 && 1.0 / g.inv_cell >= 0.001);
    }

    #[test]
    fn rows_are_clamped_and_contiguous() {
        let g = Grid::new(&tank(), 0.04, 1 << 20);
        let rows: Vec<_> = g.rows(IVec3::ZERO).collect();
        // A corner cell sees 2 × 2 rows of 2 cells each.
        assert_eq!(rows.len(), 4);
        assert!(rows.iter().all(|(a, b)| b - a == 1));
        let inner: Vec<_> = g.rows(IVec3::new(5, 5, 5)).collect();
        assert_eq!(inner.len(), 9);
        assert!(inner.iter().all(|(a, b)| b - a == 2));
    }
}
