//! The CPU twin running somewhere else: a [`RemoteBackend`] on the page's thread forwards
//! every backend call as a [`Command`] over a [`Link`] to a [`Server`] that owns the
//! [`CpuBackend`] (a Web Worker on the web, a thread natively), and draws and picks from the
//! particles the last finished frame sent back. A frame is in flight at most once: until it
//! returns the simulation does not step, so a slow CPU shows slow motion, never a queue.
//!
//! The wire is a JSON header plus one `f32` array for the particles, so a frame of
//! particles crosses as one transferable `Float32Array`.

use super::backend::{Backend, PendingState, Solve, Substeps};
use super::cpu::CpuBackend;
use super::error::SimError;
use super::fluid::Fluid;
use super::params::Params;
use super::pick::{nearest_hit, PendingPick, Ray};
use super::state::{Aabb, InitialState, Obstacle, Particle, ParticleState, Pointer};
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
const MAX_COUNT: usize = super::setup::MAX_PARTICLES;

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

/// Most threads a browser's pool gets: past this the CPU twin's passes at a few thousand
/// particles gain less than the extra workers' start-up and memory cost.
pub const MAX_POOL_THREADS: usize = 8;

/// The rayon pool for the CPU twin in a cross-origin isolated page, from
/// `navigator.hardwareConcurrency`: one core is left to the page's thread, which draws; at
/// least two, since a pool of one gains nothing over the single-thread build.
pub fn pool_threads(hardware_concurrency: f64) -> usize {
    if !hardware_concurrency.is_finite() {
        return 2;
    }
    (hardware_concurrency - 1.0).clamp(2.0, MAX_POOL_THREADS as f64) as usize
}

/// The side that runs the substeps: the CPU twin and the commands it is sent, with the
/// parameters last configured and the fluid constants they give at the loaded spacing (as
/// the page's `Simulation` derives them).
pub struct Server {
    backend: CpuBackend,
    params: Params,
    spacing: f32,
    fluid: Fluid,
}

impl Default for Server {
    fn default() -> Self {
        let params = Params::default();
        Self {
            backend: CpuBackend::new(
                &InitialState::at_rest(Vec::new(), Aabb::new(Vec3::ZERO, Vec3::ONE), 1.0),
                0,
            ),
            fluid: Fluid::new(&params, 1.0),
            params,
            spacing: 1.0,
        }
    }
}

impl Server {
    /// Runs one command; a frame answers with its particles. `clock` gives milliseconds.
    pub fn handle(&mut self, command: Command, clock: impl Fn() -> f64) -> Option<Reply> {
        match command {
            Command::Load {
                state, capacity, ..
            } => {
                let _ = self.backend.load(&state, capacity);
                self.spacing = state.spacing;
                self.fluid = Fluid::new(&self.params, self.spacing);
                None
            }
            Command::Append {
                positions,
                velocities,
            } => {
                self.backend.append(&positions, &velocities);
                None
            }
            Command::Obstacles(o) => {
                self.backend.set_obstacles(&o);
                None
            }
            Command::Configure(params) => {
                self.fluid = Fluid::new(&params, self.spacing);
                self.params = params;
                None
            }
            Command::Run {
                dt,
                container,
                pointer,
                substeps,
                epoch,
            } => {
                let start = clock();
                let frame = Substeps {
                    dt,
                    params: &self.params,
                    fluid: self.fluid,
                    container,
                    pointer,
                };
                self.backend.run(&frame, substeps);
                let ms = (clock() - start) as f32;
                let (positions, velocities) = self.backend.positions_velocities();
                Some(Reply {
                    epoch,
                    positions,
                    velocities,
                    ms,
                    threads: rayon::current_num_threads() as u32,
                    solve: self.backend.solve(),
                })
            }
        }
    }
}

/// How commands reach the server and frames come back.
pub trait Link {
    fn send(&mut self, wire: Wire);
    /// A reply that has arrived, if any; never blocks.
    fn receive(&mut self) -> Option<Vec<f32>>;
    /// Waits for the next reply (native only; the web's worker answers between frames).
    fn wait(&mut self) -> Option<Vec<f32>> {
        self.receive()
    }
    /// Why the other side stopped, once it has.
    fn failure(&self) -> Option<String> {
        None
    }
    /// What the other side said for the user (a worker whose threads did not start), once.
    fn take_notice(&mut self) -> Option<String> {
        None
    }
}

/// The backend on the page's side of a link.
pub struct RemoteBackend {
    link: Box<dyn Link>,
    /// Where it runs; the thread count follows once the first frame says it.
    name: String,
    threads: Option<u32>,
    /// The particles as the last finished frame (or the last load) left them.
    positions: Vec<Vec3>,
    velocities: Vec<Vec3>,
    count: usize,
    capacity: usize,
    allocations: u32,
    epoch: u32,
    in_flight: bool,
    /// Wall milliseconds the last frame's substeps took over there.
    last_ms: f32,
    /// What PBF's iterations did in it.
    last_solve: Option<Solve>,
}

impl RemoteBackend {
    pub fn new(link: Box<dyn Link>, name: impl Into<String>) -> Self {
        Self {
            link,
            name: name.into(),
            threads: None,
            positions: Vec::new(),
            velocities: Vec::new(),
            count: 0,
            capacity: 0,
            allocations: 0,
            epoch: 0,
            in_flight: false,
            last_ms: 0.0,
            last_solve: None,
        }
    }

    fn send(&mut self, command: &Command) {
        self.link.send(command.encode());
    }

    fn take(&mut self, data: Vec<f32>) {
        match Reply::decode(&data) {
            Ok(reply) if reply.epoch == self.epoch => {
                self.in_flight = false;
                self.last_ms = reply.ms;
                self.last_solve = reply.solve;
                self.threads = Some(reply.threads);
                // Particles appended while the frame ran stay until the next one holds them.
                let fresh = reply.positions.len();
                self.positions
                    .splice(..fresh.min(self.positions.len()), reply.positions);
                self.velocities
                    .splice(..fresh.min(self.velocities.len()), reply.velocities);
            }
            // A frame from before the last load, or garbage: nothing to show.
            Ok(_) | Err(_) => {}
        }
    }

    fn poll(&mut self) {
        while let Some(data) = self.link.receive() {
            self.take(data);
        }
    }
}

impl Backend for RemoteBackend {
    fn describe(&self) -> String {
        match self.threads {
            Some(1) => format!("{} (1 thread)", self.name),
            Some(n) => format!("{} ({n} threads)", self.name),
            None => self.name.clone(),
        }
    }

    fn particle_count(&self) -> u32 {
        self.count as u32
    }

    fn capacity(&self) -> u32 {
        self.capacity as u32
    }

    fn load(&mut self, state: &InitialState, capacity: usize) -> Result<(), SimError> {
        let capacity = capacity.max(state.len());
        if capacity > self.capacity {
            self.allocations += 1;
            self.capacity = capacity;
        }
        self.epoch = self.epoch.wrapping_add(1);
        self.in_flight = false;
        self.count = state.len();
        self.positions = state.positions.clone();
        self.velocities = state.velocities.clone();
        self.send(&Command::Load {
            state: state.clone(),
            capacity,
            epoch: self.epoch,
        });
        Ok(())
    }

    fn append(&mut self, positions: &[Vec3], velocities: &[Vec3]) {
        self.count += positions.len();
        self.positions.extend_from_slice(positions);
        self.velocities.extend_from_slice(velocities);
        self.send(&Command::Append {
            positions: positions.to_vec(),
            velocities: velocities.to_vec(),
        });
    }

    fn set_obstacles(&mut self, obstacles: &[Obstacle]) {
        self.send(&Command::Obstacles(obstacles.to_vec()));
    }

    fn configure(&mut self, params: &Params) {
        self.send(&Command::Configure(params.clone()));
    }

    fn run(&mut self, frame: &Substeps<'_>, substeps: u32) {
        self.in_flight = true;
        let command = Command::Run {
            dt: frame.dt,
            container: frame.container,
            pointer: frame.pointer,
            substeps,
            epoch: self.epoch,
        };
        self.send(&command);
    }

    fn ready(&mut self) -> bool {
        self.poll();
        !self.in_flight
    }

    fn read(&self) -> PendingState {
        PendingState::Ready(ParticleState {
            particles: self
                .positions
                .iter()
                .zip(&self.velocities)
                .enumerate()
                .map(|(i, (p, v))| Particle {
                    id: i as u32,
                    position: *p,
                    velocity: *v,
                    density: 0.0,
                    near_density: 0.0,
                    pressure: 0.0,
                })
                .collect(),
            recovered: 0,
        })
    }

    fn pick(&self, ray: Ray, radius: f32) -> PendingPick {
        PendingPick::ready(
            ray,
            nearest_hit(self.positions.iter().copied(), ray, radius),
        )
    }

    /// Positions and velocities kept here; the server holds its own.
    fn bytes_per_particle(&self) -> f64 {
        24.0
    }

    fn allocations(&self) -> u32 {
        self.allocations
    }

    fn host_positions(&self) -> Option<&[Vec3]> {
        Some(&self.positions)
    }

    fn step_ms(&self) -> Option<f32> {
        Some(self.last_ms)
    }

    fn solve(&mut self) -> Option<Solve> {
        self.poll();
        self.last_solve
    }

    fn failure(&self) -> Option<String> {
        self.link.failure()
    }

    fn take_notice(&mut self) -> Option<String> {
        self.link.take_notice()
    }

    fn wait_idle(&self) {}
}

impl RemoteBackend {
    /// Blocks until the frame in flight is back (native tests and tools).
    pub fn finish(&mut self) {
        while self.in_flight {
            match self.link.wait() {
                Some(data) => self.take(data),
                None => return,
            }
        }
    }
}

/// A server on a thread of its own, over channels: the worker's protocol, natively.
#[cfg(not(target_arch = "wasm32"))]
pub mod thread {
    use super::{Command, Link, Server, Wire};
    use std::sync::mpsc::{channel, Receiver, Sender};
    use std::time::Instant;

    pub struct ThreadLink {
        to: Sender<Wire>,
        from: Receiver<Vec<f32>>,
    }

    impl ThreadLink {
        pub fn spawn() -> Self {
            let (to, inbox) = channel::<Wire>();
            let (outbox, from) = channel();
            std::thread::spawn(move || {
                let start = Instant::now();
                let mut server = Server::default();
                for wire in inbox {
                    let Ok(command) = Command::decode(&wire) else {
                        continue;
                    };
                    let clock = || start.elapsed().as_secs_f64() * 1000.0;
                    if let Some(reply) = server.handle(command, clock) {
                        if outbox.send(reply.encode()).is_err() {
                            return;
                        }
                    }
                }
            });
            Self { to, from }
        }
    }

    impl Link for ThreadLink {
        fn send(&mut self, wire: Wire) {
            let _ = self.to.send(wire);
        }

        fn receive(&mut self) -> Option<Vec<f32>> {
            self.from.try_recv().ok()
        }

        fn wait(&mut self) -> Option<Vec<f32>> {
            self.from.recv().ok()
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::VecDeque;

    fn load() -> Command {
        Command::Load {
            state: InitialState {
                positions: vec![Vec3::new(0.1, 0.2, 0.3), Vec3::ONE],
                velocities: vec![Vec3::ZERO, Vec3::new(-1.0, 2.0, 0.5)],
                container: Aabb::new(Vec3::ZERO, Vec3::splat(2.0)),
                spacing: 0.02,
            },
            capacity: 10,
            epoch: 3,
        }
    }

    #[test]
    fn every_command_crosses_the_wire_unchanged() {
        let run = Command::Run {
            dt: 1.0 / 240.0,
            container: Aabb::new(Vec3::ZERO, Vec3::ONE),
            pointer: Some(Pointer {
                point: Vec3::new(0.5, 0.25, 0.125),
                pull: true,
            }),
            substeps: 3,
            epoch: 7,
        };
        let obstacles = Command::Obstacles(vec![Obstacle::Sphere {
            centre: Vec3::ONE,
            radius: 0.1,
        }]);
        let append = Command::Append {
            positions: vec![Vec3::X],
            velocities: vec![Vec3::Y],
        };
        for c in [
            load(),
            run,
            obstacles,
            append,
            Command::Configure(Params::default()),
        ] {
            assert_eq!(Command::decode(&c.encode()).unwrap(), c);
        }
        let reply = Reply {
            epoch: 9,
            positions: vec![Vec3::X, Vec3::Z],
            velocities: vec![Vec3::Y, Vec3::NEG_ONE],
            ms: 4.5,
            threads: 3,
            solve: Some(Solve {
                substeps: 2,
                iterations: 17,
                capped: 1,
                error: [0.004, 0.019],
            }),
        };
        assert_eq!(Reply::decode(&reply.encode()).unwrap(), reply);
    }

    #[test]
    fn a_message_this_side_did_not_send_is_refused() {
        let mut wire = load().encode();
        wire.bulk.pop();
        assert!(Command::decode(&wire).is_err(), "a short load");
        let mut wire = load().encode();
        wire.bulk[0] = f32::NAN;
        assert!(Command::decode(&wire).is_err(), "a NaN position");
        for header in ["", "{}", r#"{"op":"run"}"#, r#"{"op":"load","count":1e12}"#] {
            let wire = Wire {
                header: header.into(),
                bulk: Vec::new(),
            };
            assert!(Command::decode(&wire).is_err(), "{header}");
        }
        for data in [
            &[][..],
            &[1.0, 2.0, 1.0],
            &[0.0, 1.0, 1.0, 5.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0],
            &[f32::NAN, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
            &[0.0, 0.0, -1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
            &[0.0, 0.0, f32::INFINITY, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
            &[0.0, 0.0, 1.0, 0.0, -2.0, 0.0, 0.0, 0.0, 0.0],
        ] {
            assert!(Reply::decode(data).is_err(), "{data:?}");
        }
    }

    /// A link whose replies (and notices) the test hands in.
    struct Scripted(VecDeque<Vec<f32>>, Option<String>);

    impl Link for Scripted {
        fn send(&mut self, _: Wire) {}
        fn receive(&mut self) -> Option<Vec<f32>> {
            self.0.pop_front()
        }
        fn take_notice(&mut self) -> Option<String> {
            self.1.take()
        }
    }

    #[test]
    fn the_pool_leaves_the_page_a_core_within_two_to_eight_threads() {
        for (cores, threads) in [(1.0, 2), (2.0, 2), (3.0, 2), (4.0, 3), (8.0, 7), (9.0, 8)] {
            assert_eq!(pool_threads(cores), threads, "{cores} cores");
        }
        for odd in [0.0, -4.0, 1e12, f64::NAN, f64::INFINITY] {
            assert!((2..=MAX_POOL_THREADS).contains(&pool_threads(odd)), "{odd}");
        }
    }

    #[test]
    fn the_description_says_how_many_threads_the_other_side_runs() {
        let Command::Load { state, .. } = load() else {
            unreachable!()
        };
        let frame = |threads| Reply {
            epoch: 1,
            positions: state.positions.clone(),
            velocities: state.velocities.clone(),
            ms: 2.0,
            threads,
            solve: None,
        };
        for (threads, said) in [
            (4, "CPU twin here (4 threads)"),
            (1, "CPU twin here (1 thread)"),
        ] {
            let replies = VecDeque::from([frame(threads).encode()]);
            let notice = Some("one thread after all".to_string());
            let mut b = RemoteBackend::new(Box::new(Scripted(replies, notice)), "CPU twin here");
            assert_eq!(b.describe(), "CPU twin here", "no frame yet, no count");
            b.load(&state, 2).unwrap();
            assert!(b.ready());
            assert_eq!(b.describe(), said);
            assert_eq!(b.take_notice().as_deref(), Some("one thread after all"));
            assert_eq!(b.take_notice(), None, "a notice is said once");
        }
    }

    #[test]
    fn a_frame_from_before_a_load_is_dropped() {
        let Command::Load { state, .. } = load() else {
            unreachable!()
        };
        let stale = Reply {
            epoch: 1,
            positions: vec![Vec3::splat(9.0); 2],
            velocities: vec![Vec3::ZERO; 2],
            ms: 1.0,
            threads: 1,
            solve: None,
        };
        let replies = VecDeque::from([stale.encode()]);
        let mut b = RemoteBackend::new(Box::new(Scripted(replies, None)), "");
        b.load(&state, 2).unwrap();
        b.load(&state, 2).unwrap();
        assert!(b.ready());
        assert_eq!(b.host_positions().unwrap(), &state.positions[..]);
    }
}
