//! The GPU counting and bitonic sorts on 100k random keys.

use crate::common;

use rand::{Rng, SeedableRng};
use tidepool::gpu::read_buffer;
use tidepool::sim::gpu::sort::GpuSort;
use tidepool::sim::SortMethod;

fn check(method: SortMethod, count: u32, table_size: u32, seed: u64) {
    let ctx = common::gpu();
    let mut rng = rand::rngs::StdRng::seed_from_u64(seed);
    let keys: Vec<u32> = (0..count)
        .map(|_| rng.random_range(0..table_size))
        .collect();
    let mut sort = GpuSort::new(&ctx, count, table_size);
    sort.prepare(&ctx.device, method);
    ctx.queue
        .write_buffer(&sort.keys, 0, bytemuck::cast_slice(&keys));
    let mut encoder = ctx.device.create_command_encoder(&Default::default());
    {
        let mut pass = encoder.begin_compute_pass(&Default::default());
        sort.encode(&mut pass, method);
    }
    ctx.queue.submit([encoder.finish()]);
    let order: Vec<u32> = pollster::block_on(read_buffer(
        &ctx.device,
        &ctx.queue,
        &sort.order,
        count as usize,
    ))
    .unwrap();
    let offsets: Vec<u32> = pollster::block_on(read_buffer(
        &ctx.device,
        &ctx.queue,
        &sort.offsets,
        table_size as usize + 1,
    ))
    .unwrap();

    let mut seen = vec![false; count as usize];
    for &o in &order {
        assert!(o < count, "{method:?}: index {o} out of range");
        assert!(!seen[o as usize], "{method:?}: index {o} appears twice");
        seen[o as usize] = true;
    }
    let sorted: Vec<u32> = order.iter().map(|&o| keys[o as usize]).collect();
    assert!(
        sorted.windows(2).all(|w| w[0] <= w[1]),
        "{method:?}: keys are not non-decreasing"
    );
    // offsets[k] = number of keys below k, for every k (present keys' ranges follow).
    let mut histogram = vec![0u32; table_size as usize];
    for &k in &keys {
        histogram[k as usize] += 1;
    }
    let mut below = 0;
    for k in 0..=table_size as usize {
        assert_eq!(offsets[k], below, "{method:?}: start index of key {k}");
        if k < table_size as usize {
            let (start, end) = (offsets[k] as usize, below as usize + histogram[k] as usize);
            assert!(sorted[start..end].iter().all(|&s| s == k as u32));
            below += histogram[k];
        }
    }
}

#[test]
fn counting_sort_100k_random_keys() {
    check(SortMethod::Counting, 100_000, 100_000, 1);
}

#[test]
fn bitonic_sort_100k_random_keys() {
    check(SortMethod::Bitonic, 100_000, 100_000, 2);
}

#[test]
fn sorts_handle_odd_sizes_and_dense_collisions() {
    // A table much smaller than the count (many equal keys) and sizes off any power of two,
    // large enough for a three-level scan.
    for method in [SortMethod::Counting, SortMethod::Bitonic] {
        check(method, 300_001, 1_000, 3);
        check(method, 1, 1, 4);
        check(method, 777, 262_145, 5);
    }
}
