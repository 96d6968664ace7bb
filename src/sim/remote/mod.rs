//! The CPU twin running somewhere else: a [`RemoteBackend`] on the page's thread forwards
//! every backend call as a [`Command`] over a [`Link`] to a [`Server`] that owns the
//! [`CpuBackend`] (a Web Worker on the web, a thread natively), and draws and picks from the
//! particles the last finished frame sent back. A frame is in flight at most once: until it
//! returns the simulation does not step, so a slow CPU shows slow motion, never a queue.
//!
//! The wire is a JSON header plus one `f32` array for the particles, so a frame of
//! particles crosses as one transferable `Float32Array`.

mod backend;
mod server;
#[cfg(not(target_arch = "wasm32"))]
pub mod thread;
mod wire;

pub use backend::RemoteBackend;
pub use server::Server;
pub use wire::{Command, Reply, Wire};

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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::backend::Backend;
    use crate::sim::convergence::Solve;
    use crate::sim::params::Params;
    use crate::sim::state::{Aabb, InitialState, Obstacle, Pointer};
    use glam::Vec3;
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
