//! The solver's timed stages: one compute pass each per substep. The first three (predict,
//! sort, reorder) are shared; the last three are each solver's own.

use super::params::Solver;

/// Timed passes per substep.
pub const STAGES: usize = 6;

/// Stage names in pipeline order, as the solver's timer labels its passes.
pub const fn stage_names(solver: Solver) -> [&'static str; STAGES] {
    match solver {
        Solver::Wcsph => [
            "predict",
            "sort",
            "reorder",
            "density",
            "pressure",
            "integrate",
        ],
        // constraint: every Jacobi iteration (λ, then the position correction); velocity:
        // v from the position change and, with confinement on, the curl; viscosity: XSPH and
        // the confinement force.
        Solver::Pbf => [
            "predict",
            "sort",
            "reorder",
            "constraint",
            "velocity",
            "viscosity",
        ],
    }
}
