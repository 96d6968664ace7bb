//! What an iterating solver's iterations did: how many, how often the cap stopped them, and
//! the compression they stopped at.

/// What PBF's convergent iterations did over one frame's substeps.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize)]
pub struct Solve {
    pub substeps: u32,
    /// Jacobi iterations applied, summed over the substeps.
    pub iterations: u32,
    /// Substeps that stopped at the iteration cap rather than the tolerance.
    pub capped: u32,
    /// The mean and largest compression (ρ/ρ0 − 1, never below 0) the last substep
    /// measured last.
    pub error: [f32; 2],
}

impl Solve {
    /// This frame's so far followed by one more substep's.
    pub fn then(self, next: Solve) -> Solve {
        Solve {
            substeps: self.substeps + next.substeps,
            iterations: self.iterations + next.iterations,
            capped: self.capped + next.capped,
            error: next.error,
        }
    }

    /// Iterations per substep.
    pub fn mean_iterations(&self) -> f32 {
        self.iterations as f32 / self.substeps.max(1) as f32
    }
}
