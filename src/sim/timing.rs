//! The solver's timed stages: one compute pass each per substep.

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stage {
    Predict,
    Sort,
    Reorder,
    Density,
    Pressure,
    Integrate,
}

impl Stage {
    pub const ALL: [Stage; 6] = [
        Stage::Predict,
        Stage::Sort,
        Stage::Reorder,
        Stage::Density,
        Stage::Pressure,
        Stage::Integrate,
    ];

    /// Stage names in pipeline order, as the solver's timer labels its passes.
    pub const NAMES: [&'static str; 6] = [
        "predict",
        "sort",
        "reorder",
        "density",
        "pressure",
        "integrate",
    ];

    pub fn name(self) -> &'static str {
        Self::NAMES[self as usize]
    }
}
