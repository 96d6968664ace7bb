//! The solver's timed stages: one compute pass each per substep. The first three are shared
//! (predict; sort; neighbours: the reorder into key order and the neighbour lists); the last
//! three are each solver's own.

use super::params::Solver;
use super::solvers;

/// Timed passes per substep.
pub const STAGES: usize = 6;

/// Stage names in pipeline order, as the solver's timer labels its passes: the shared three
/// (neighbours: the reorder into key order and the neighbour lists), then the solver's own.
pub fn stage_names(solver: Solver) -> [&'static str; STAGES] {
    let [a, b, c] = solvers::kind(solver).stages();
    ["predict", "sort", "neighbours", a, b, c]
}
