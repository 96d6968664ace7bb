//! Allocations the GPU may refuse: each watched in an error scope, nothing stepped or drawn
//! until it is accepted, a refusal falling back to a smaller budget with a notice.

use super::fallback::{Allocation, Pending};
use super::quality::{Knob, Knobs};
use super::{fallback, registry};
use super::{App, Engine};
use crate::gpu::scope;
use crate::render::method::RenderMode;

impl App {
    /// Runs `f`, watching what it allocates on the GPU, if there is one.
    pub(super) fn watched<T>(&mut self, what: Allocation, f: impl FnOnce(&mut Self) -> T) -> T {
        let Some(device) = self.context().map(|c| c.device.clone()) else {
            return f(self);
        };
        let (out, check) = scope::checked(&device, || f(self));
        self.pending.push(Pending { what, check });
        out
    }

    /// Whether the simulation may step and be drawn: its allocations were all accepted (each
    /// the GPU refused is replaced by a smaller one, with a notice). Render targets still on
    /// their way are drawn into: holding frames for them blanked the canvas at every resize
    /// until the GPU answered (a second on a software adapter), and a refused one only costs
    /// the frames before its fallback.
    pub(super) fn settle(&mut self) -> bool {
        loop {
            let mut refused = Vec::new();
            self.pending.retain_mut(|p| match p.check.poll() {
                None => true,
                Some(Ok(())) => false,
                Some(Err(e)) => {
                    refused.push((p.what, e));
                    false
                }
            });
            if refused.is_empty() {
                let simulation = |p: &Pending| matches!(p.what, Allocation::Simulation(_));
                return !self.halted && !self.pending.iter().any(simulation);
            }
            // A fallback is watched too; natively its answer is already there.
            for (what, e) in refused {
                self.fall_back(what, &e);
            }
        }
    }

    pub(super) fn fall_back(&mut self, what: Allocation, error: &str) {
        match what {
            Allocation::Simulation(particles) => {
                let Some(fewer) = fallback::fewer_particles(particles) else {
                    self.notify(format!(
                        "The GPU could not hold even {particles} particles ({error}); \
                         the simulation stopped."
                    ));
                    self.halted = true;
                    return;
                };
                self.notify(format!(
                    "The GPU could not hold {particles} particles ({error}); running {fewer}."
                ));
                self.settings.particles = fewer;
                self.quality
                    .cap(Knob::Particles, &Knobs::of(&self.settings));
                let spacing = self.sim.spacing();
                // Only a GPU refuses an allocation.
                let Engine::Gpu(g) = &self.engine else {
                    return;
                };
                let ctx = &g.ctx;
                let (built, check) =
                    scope::checked(&ctx.device, || Self::build(ctx, &self.settings, spacing));
                match built {
                    Ok(mut sim) => {
                        sim.set_profiling(true);
                        self.sim = sim;
                        self.settings.params = self.sim.params().clone();
                        self.limits.spacing = self.sim.spacing();
                        self.pending.push(Pending {
                            what: Allocation::Simulation(fewer),
                            check,
                        });
                    }
                    Err(e) => {
                        self.notify(format!("The simulation stopped: {e}."));
                        self.halted = true;
                    }
                }
            }
            Allocation::Render(size) => {
                let min = registry::render_scale_range().min as f32;
                let scale = self.settings.render_scale;
                if let Some(smaller) = fallback::smaller_scale(scale, min) {
                    self.notify(format!(
                        "The GPU could not draw at {}×{} ({error}); the render scale is now {smaller}.",
                        size.0, size.1
                    ));
                    self.settings.render_scale = smaller;
                    self.quality
                        .cap(Knob::RenderScale, &Knobs::of(&self.settings));
                } else if self.settings.style.mode
                    != RenderMode::first_supported(&self.limits.render)
                {
                    let fallback = RenderMode::first_supported(&self.limits.render);
                    self.notify(format!(
                        "The GPU could not draw the water as {} ({error}); showing {}.",
                        self.settings.style.mode.name(),
                        fallback.name()
                    ));
                    self.settings.style.mode = fallback;
                } else {
                    self.notify(format!("The GPU could not draw at all ({error})."));
                    self.halted = true;
                }
                self.drawn = None;
            }
        }
    }
}
