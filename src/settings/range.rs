//! The bounds a number setting is checked and clamped against.

/// A closed range of numbers.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Range {
    pub min: f64,
    pub max: f64,
}

impl Range {
    pub const fn new(min: f64, max: f64) -> Self {
        Self { min, max }
    }

    /// Whether a stored `f32` lies within the range as `f32` bounds: what every check of a
    /// stored value uses.
    pub fn holds(&self, x: f32) -> bool {
        x.is_finite() && x >= self.min as f32 && x <= self.max as f32
    }

    /// `x` clamped into the range and rounded to `f32`; non-finite values become the minimum.
    pub fn clamp(&self, x: f64) -> f32 {
        if x.is_finite() {
            x.clamp(self.min, self.max) as f32
        } else {
            self.min as f32
        }
    }
}
