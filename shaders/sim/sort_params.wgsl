// The sizes both sorts (counting and bitonic) are given, each binding them where its own
// layout puts them.

struct SortParams {
    count: u32,
    table_size: u32,
    padded: u32,
    _pad0: u32,
}
