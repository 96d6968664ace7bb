//! The pointer: gestures into camera moves and the push/pull tool, aimed by a GPU pick.

use super::input::{Action, PointerInput, Press};
use super::registry::Tool;
use super::App;
use crate::render::camera::{to_ndc, OrbitCamera};
use crate::sim::Pointer;
use glam::Vec2;

impl App {
    /// A pointer event on the canvas: a gesture for the camera, the picker or the tool. A
    /// press pulls when the pull tool is chosen.
    pub fn pointer(&mut self, input: PointerInput) {
        // A moved camera or a push would change what the benchmark measures.
        if self.benchmarking() {
            return;
        }
        let g = &mut self.gestures;
        let actions = match input {
            PointerInput::Down(p) => g.down(Press {
                pull: p.pull || self.settings.tool == Tool::Pull,
                ..p
            }),
            PointerInput::Move { id, at } => g.moved(id, at),
            PointerInput::Up { id, time } => g.up(id, time),
            PointerInput::Wheel(dy) => g.wheel(dy),
        };
        self.apply(actions);
    }

    /// Feeds gesture actions to the camera, the picker and the tool.
    pub(super) fn apply(&mut self, actions: Vec<Action>) {
        let height = self.viewport.y;
        for a in actions {
            match a {
                Action::Orbit(d) => {
                    self.camera.orbit(d, height);
                    self.auto_framed &= d == Vec2::ZERO;
                }
                Action::Pan(d) => {
                    self.camera.pan(d, height);
                    self.auto_framed &= d == Vec2::ZERO;
                }
                Action::Zoom(f) => {
                    self.camera.zoom(f);
                    self.auto_framed = false;
                }
                Action::ResetView => self.reset_view(),
                Action::Probe { at, .. } => {
                    let ray = self.camera.ray(to_ndc(at, self.viewport), self.aspect());
                    self.pick = Some(self.sim.pick(ray, self.sim.spacing()));
                }
                Action::Interact { at, pull } => {
                    if let Some((_, held)) = self.tool {
                        self.tool = Some((at, held));
                    }
                    self.press_pull = pull;
                }
                Action::EndInteract => {
                    self.tool = None;
                    self.sim.set_pointer(None);
                }
            }
        }
    }

    pub(super) fn poll_pick(&mut self) {
        let Some(pending) = self.pick.as_mut() else {
            return;
        };
        let Some(hit) = pending.try_take() else {
            return;
        };
        let ray = pending.ray;
        self.pick = None;
        if let Some(t) = hit {
            // The Interact action that follows puts the finger's position in.
            self.tool = Some((Vec2::ZERO, ray.at(t)));
        }
        let actions = self.gestures.resolve_probe(hit.is_some());
        self.apply(actions);
    }

    /// Moves the tool to the point under the finger, at the depth where it first touched.
    pub(super) fn aim_tool(&mut self) {
        let Some((at, held)) = self.tool else {
            return;
        };
        let ray = self.camera.ray(to_ndc(at, self.viewport), self.aspect());
        let point = self.camera.on_depth_plane(ray, held);
        self.sim.set_pointer(Some(Pointer {
            point,
            pull: self.press_pull,
        }));
    }

    pub fn reset_view(&mut self) {
        self.camera = OrbitCamera::framing(self.sim.container(), self.aspect());
        self.auto_framed = true;
    }
}
