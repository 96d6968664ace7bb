//! Colormaps for colouring particles by speed: a few stops each, interpolated in the shader.

use crate::settings::named;

/// Stops per colormap, evenly spaced over 0..1; the shader's uniform array has this length.
pub const STOPS: usize = 8;

named! {
    pub enum Colormap("colormap", default Ocean) {
        /// Deep blue through cyan to white foam: reads as water.
        Ocean => "ocean",
        Viridis => "viridis",
        Turbo => "turbo",
        Magma => "magma",
    }
}

impl Colormap {
    /// sRGB stops, as the published maps list them.
    fn srgb(self) -> [u32; STOPS] {
        match self {
            Colormap::Ocean => [
                0x1a4f9e, 0x1f63b8, 0x2a7fcc, 0x3a9bdc, 0x56b8e8, 0x86d2f0, 0xbfeaf8, 0xffffff,
            ],
            Colormap::Viridis => [
                0x440154, 0x46327e, 0x365c8d, 0x277f8e, 0x1fa187, 0x4ac16d, 0xa0da39, 0xfde725,
            ],
            Colormap::Turbo => [
                0x30123b, 0x4686fb, 0x1be5b5, 0x95fb51, 0xedd03a, 0xfb8022, 0xd23105, 0x7a0403,
            ],
            Colormap::Magma => [
                0x000004, 0x1c1044, 0x4f127b, 0x812581, 0xb5367a, 0xe55064, 0xfb8761, 0xfcfdbf,
            ],
        }
    }

    /// The stops in linear RGB (alpha 1), for a uniform buffer.
    pub fn linear_stops(self) -> [[f32; 4]; STOPS] {
        self.srgb().map(|c| {
            let ch = |shift: u32| srgb_to_linear(((c >> shift) & 0xff) as f32 / 255.0);
            [ch(16), ch(8), ch(0), 1.0]
        })
    }
}

/// Linear to sRGB-encoded, one channel: the crate's one encoder (the shaders have theirs in
/// `view.wgsl`).
pub fn linear_to_srgb(c: f32) -> f32 {
    if c <= 0.003_130_8 {
        c * 12.92
    } else {
        1.055 * c.powf(1.0 / 2.4) - 0.055
    }
}

pub fn srgb_to_linear(c: f32) -> f32 {
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip_and_unknown_is_refused() {
        for c in Colormap::ALL {
            assert_eq!(c.name().parse::<Colormap>(), Ok(*c));
        }
        let e = "rainbow".parse::<Colormap>().unwrap_err().to_string();
        assert!(e.contains("ocean, viridis"), "{e}");
    }

    #[test]
    fn stops_are_linear_and_in_range() {
        let ocean = Colormap::Ocean.linear_stops();
        assert_eq!(ocean[STOPS - 1], [1.0, 1.0, 1.0, 1.0]);
        for c in Colormap::ALL {
            for s in c.linear_stops() {
                assert!(s.iter().all(|v| (0.0..=1.0).contains(v)));
            }
        }
        // 0x80 in sRGB is about 21.6% linear.
        assert!((srgb_to_linear(128.0 / 255.0) - 0.2158).abs() < 1e-3);
    }
}
