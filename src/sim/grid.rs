//! The unbounded hashed grid: cell coordinates and cell keys, exactly as the WGSL computes them.

use super::constants::{PRIME_X, PRIME_Y, PRIME_Z};
use glam::{IVec3, Vec3};

/// Integer cell of a position; cells are `h` wide, so neighbours within `h` lie in the 27 cells
/// around. Multiplying by `1/h` (not dividing) keeps the result bit-identical to the GPU's.
pub fn cell_of(p: Vec3, inv_h: f32) -> IVec3 {
    let c = (p * inv_h).floor();
    IVec3::new(c.x as i32, c.y as i32, c.z as i32)
}

/// Hash of a cell into `[0, table_size)`, with wrapping u32 arithmetic like WGSL's.
pub fn cell_key(c: IVec3, table_size: u32) -> u32 {
    let h = (c.x as u32)
        .wrapping_mul(PRIME_X)
        .wrapping_add((c.y as u32).wrapping_mul(PRIME_Y))
        .wrapping_add((c.z as u32).wrapping_mul(PRIME_Z));
    h % table_size
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn negative_and_far_cells_hash_in_range() {
        for p in [
            Vec3::new(-0.5, 0.2, 3.0),
            Vec3::new(1e4, -1e4, 5e3),
            Vec3::new(-1e5, -1e5, -1e5),
        ] {
            let c = cell_of(p, 25.0);
            assert!(cell_key(c, 1000) < 1000);
        }
        assert_eq!(
            cell_of(Vec3::new(-0.01, 0.0, 0.039), 25.0),
            IVec3::new(-1, 0, 0)
        );
    }

    #[test]
    fn neighbouring_cells_get_distinct_keys_mostly() {
        let keys: std::collections::HashSet<u32> = (-1..=1)
            .flat_map(|z| (-1..=1).flat_map(move |y| (-1..=1).map(move |x| IVec3::new(x, y, z))))
            .map(|c| cell_key(c + IVec3::new(250_000, -250_000, 125_000), 8192))
            .collect();
        assert!(keys.len() >= 25);
    }
}
