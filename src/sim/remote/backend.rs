//! The page's side of a link: a [`Backend`] that forwards every call and draws and picks
//! from the last frame that came back.

use super::wire::{Command, Reply};
use super::Link;
use crate::sim::backend::{Backend, PendingState, Substeps};
use crate::sim::convergence::Solve;
use crate::sim::error::SimError;
use crate::sim::params::Params;
use crate::sim::pick::{nearest_hit, PendingPick, Ray};
use crate::sim::state::{InitialState, Obstacle, Particle, ParticleState};
use glam::Vec3;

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
