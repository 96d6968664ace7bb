//! A server on a thread of its own, over channels: the worker's protocol, natively.

use super::server::Server;
use super::wire::{Command, Wire};
use super::Link;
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
