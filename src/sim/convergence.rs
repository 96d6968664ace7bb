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
    /// The mean and largest density residual the last substep measured last: a pushed
    /// particle's compression ρ/ρ0 − 1, or, expanded, the part of it that its push still
    /// accounts for (`residual` in `lambda.wgsl`).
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
