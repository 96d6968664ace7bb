//! Uniform structs shared with WGSL are declared through [`gpu_struct!`]: `#[repr(C)]`,
//! bytemuck `Pod`, and [`GpuLayout::fields`], which the `gpu_layout_matches_wgsl` test compares
//! with naga's reflection of the WGSL struct of the same name.

/// A struct whose field layout must equal the WGSL struct of the same name.
pub trait GpuLayout {
    const WGSL_NAME: &'static str;
    /// `(field, byte offset, byte size)` in declaration order.
    fn fields() -> Vec<(&'static str, usize, usize)>;
}

macro_rules! gpu_struct {
    ($(#[$m:meta])* pub struct $name:ident { $($(#[$fm:meta])* pub $field:ident : $ty:ty,)* }) => {
        $(#[$m])*
        #[repr(C)]
        #[derive(Clone, Copy, Debug, Default, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
        pub struct $name { $($(#[$fm])* pub $field: $ty,)* }

        impl $crate::gpu::layout::GpuLayout for $name {
            const WGSL_NAME: &'static str = stringify!($name);
            fn fields() -> Vec<(&'static str, usize, usize)> {
                vec![$((
                    stringify!($field),
                    core::mem::offset_of!($name, $field),
                    core::mem::size_of::<$ty>(),
                ),)*]
            }
        }
    };
}
pub(crate) use gpu_struct;
