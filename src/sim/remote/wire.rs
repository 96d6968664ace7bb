//! The protocol: each backend call as a [`Command`] and each finished frame as a [`Reply`],
//! a JSON header plus one `f32` array, checked on arrival like any input.

use crate::sim::convergence::Solve;
use crate::sim::params::Params;
use crate::sim::state::{Aabb, InitialState, Obstacle, Pointer};
use glam::Vec3;
use serde::{Deserialize, Serialize};

/// One backend call, as it crosses the link.
#[derive(Clone, Debug, PartialEq)]
pub enum Command {
    Load {
        state: InitialState,
        capacity: usize,
        /// Counts loads, so a frame that was in flight across one is dropped.
        epoch: u32,
    },
    Append {
        positions: Vec<Vec3>,
        velocities: Vec<Vec3>,
    },
    Obstacles(Vec<Obstacle>),
    /// New parameters: sent when they change, not with every frame.
    Configure(Params),
    Run {
        dt: f32,
        container: Aabb,
        pointer: Option<Pointer>,
        substeps: u32,
        epoch: u32,
    },
}

/// A command's JSON part; the particles travel in the `f32` part.
#[derive(Serialize, Deserialize)]
#[serde(tag = "op", rename_all = "lowercase")]
enum Header {
    Load {
        count: usize,
        container: Aabb,
        spacing: f32,
        capacity: usize,
        epoch: u32,
    },
    Append {
        count: usize,
    },
    Obstacles {
        obstacles: Vec<Obstacle>,
    },
    Configure {
        params: Params,
    },
    Run {
        dt: f32,
        container: Aabb,
        pointer: Option<([f32; 3], bool)>,
        substeps: u32,
        epoch: u32,
    },
}

/// What crosses the link.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Wire {
    pub header: String,
    pub bulk: Vec<f32>,
}

/// Most substeps one command may ask for, and most particles one may carry: a message from
/// elsewhere is checked like any input.
const MAX_SUBSTEPS: u32 = 4096;
const MAX_COUNT: usize = crate::sim::MAX_PARTICLES;

fn flatten(positions: &[Vec3], velocities: &[Vec3]) -> Vec<f32> {
    let mut bulk = Vec::with_capacity(6 * positions.len());
    bulk.extend(positions.iter().flat_map(|p| p.to_array()));
    bulk.extend(velocities.iter().flat_map(|v| v.to_array()));
    bulk
}

/// The positions and velocities of `count` particles from `bulk`, if it holds exactly them.
fn unflatten(bulk: &[f32], count: usize) -> Result<(Vec<Vec3>, Vec<Vec3>), String> {
    if count > MAX_COUNT || bulk.len() != 6 * count {
        return Err(format!(
            "{} numbers do not hold {count} particles",
            bulk.len()
        ));
    }
    let vecs = |part: &[f32]| part.chunks_exact(3).map(Vec3::from_slice).collect();
    let (p, v) = bulk.split_at(3 * count);
    Ok((vecs(p), vecs(v)))
}

impl Command {
    pub fn encode(&self) -> Wire {
        let (header, bulk) = match self {
            Command::Load {
                state,
                capacity,
                epoch,
            } => (
                Header::Load {
                    count: state.len(),
                    container: state.container,
                    spacing: state.spacing,
                    capacity: *capacity,
                    epoch: *epoch,
                },
                flatten(&state.positions, &state.velocities),
            ),
            Command::Append {
                positions,
                velocities,
            } => (
                Header::Append {
                    count: positions.len(),
                },
                flatten(positions, velocities),
            ),
            Command::Obstacles(o) => (
                Header::Obstacles {
                    obstacles: o.clone(),
                },
                Vec::new(),
            ),
            Command::Configure(params) => (
                Header::Configure {
                    params: params.clone(),
                },
                Vec::new(),
            ),
            Command::Run {
                dt,
                container,
                pointer,
                substeps,
                epoch,
            } => (
                Header::Run {
                    dt: *dt,
                    container: *container,
                    pointer: pointer.map(|p| (p.point.to_array(), p.pull)),
                    substeps: *substeps,
                    epoch: *epoch,
                },
                Vec::new(),
            ),
        };
        Wire {
            header: serde_json::to_string(&header).unwrap_or_default(),
            bulk,
        }
    }

    /// The command `wire` carries; refused in words when it is not one this side sent.
    pub fn decode(wire: &Wire) -> Result<Self, String> {
        let header: Header =
            serde_json::from_str(&wire.header).map_err(|e| format!("not a command: {e}"))?;
        let finite = |xs: &[f32]| xs.iter().all(|x| x.is_finite());
        if !finite(&wire.bulk) {
            return Err("the particles hold a number that is not finite".into());
        }
        Ok(match header {
            Header::Load {
                count,
                container,
                spacing,
                capacity,
                epoch,
            } => {
                let (positions, velocities) = unflatten(&wire.bulk, count)?;
                if capacity > MAX_COUNT || !(spacing.is_finite() && spacing > 0.0) {
                    return Err(format!("a load of {capacity} at spacing {spacing}"));
                }
                Command::Load {
                    state: InitialState {
                        positions,
                        velocities,
                        container,
                        spacing,
                    },
                    capacity,
                    epoch,
                }
            }
            Header::Append { count } => {
                let (positions, velocities) = unflatten(&wire.bulk, count)?;
                Command::Append {
                    positions,
                    velocities,
                }
            }
            Header::Obstacles { obstacles } => Command::Obstacles(obstacles),
            Header::Configure { params } => Command::Configure(params),
            Header::Run {
                dt,
                container,
                pointer,
                substeps,
                epoch,
            } => {
                if !dt.is_finite() || substeps > MAX_SUBSTEPS {
                    return Err(format!("a run of {substeps} substeps of {dt} s"));
                }
                Command::Run {
                    dt,
                    container,
                    pointer: pointer.map(|(p, pull)| Pointer {
                        point: Vec3::from(p),
                        pull,
                    }),
                    substeps,
                    epoch,
                }
            }
        })
    }
}

/// A finished frame: the particles after it, how long its substeps took, on how many
/// threads they ran, and what PBF's iterations did.
#[derive(Clone, Debug, PartialEq)]
pub struct Reply {
    pub epoch: u32,
    pub positions: Vec<Vec3>,
    pub velocities: Vec<Vec3>,
    pub ms: f32,
    pub threads: u32,
    pub solve: Option<Solve>,
}

impl Reply {
    /// `[epoch, ms, threads, count, solve substeps, iterations, capped, mean error, largest
    /// error, positions…, velocities…]`: one array, so it can be transferred.
    pub fn encode(&self) -> Vec<f32> {
        let s = self.solve.unwrap_or_default();
        let mut out = vec![
            self.epoch as f32,
            self.ms,
            self.threads as f32,
            self.positions.len() as f32,
            s.substeps as f32,
            s.iterations as f32,
            s.capped as f32,
            s.error[0],
            s.error[1],
        ];
        out.extend(flatten(&self.positions, &self.velocities));
        out
    }

    pub fn decode(data: &[f32]) -> Result<Self, String> {
        let [epoch, ms, threads, count, substeps, iterations, capped, mean, largest, bulk @ ..] =
            data
        else {
            return Err("a reply without its header".into());
        };
        let whole = |x: f32| x.is_finite() && x >= 0.0 && x <= u32::MAX as f32;
        if !([epoch, threads, count, substeps, iterations, capped]
            .iter()
            .all(|x| whole(**x)))
        {
            return Err("a reply with a broken header".into());
        }
        let (positions, velocities) = unflatten(bulk, *count as usize)?;
        let error = |x: f32| if x.is_finite() { x } else { 0.0 };
        Ok(Self {
            epoch: *epoch as u32,
            positions,
            velocities,
            ms: if ms.is_finite() { *ms } else { 0.0 },
            threads: *threads as u32,
            solve: (*substeps > 0.0).then(|| Solve {
                substeps: *substeps as u32,
                iterations: *iterations as u32,
                capped: *capped as u32,
                error: [error(*mean), error(*largest)],
            }),
        })
    }
}
