//! The solver's timed stages: one compute pass each per substep. The first three are shared
//! (predict; sort; neighbours: the reorder into key order and the neighbour lists); the last
//! three are each solver's own.

use super::params::Solver;

/// Timed passes per substep.
pub const STAGES: usize = 6;

/// Stage names in pipeline order, as the solver's timer labels its passes.
pub const fn stage_names(solver: Solver) -> [&'static str; STAGES] {
    match solver {
        Solver::Wcsph => [
            "predict",
            "sort",
            "neighbours",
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
            "neighbours",
            "constraint",
            "velocity",
            "viscosity",
        ],
    }
}
