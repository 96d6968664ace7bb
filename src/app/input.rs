//! Pointer gestures mapped to camera and tool actions, touch first. Pure logic, so it is
//! tested natively; the browser glue feeds it pointer events and acts on what it returns.
//!
//! A press first asks the app to pick (`Action::Probe`): the GPU answers a frame or two later
//! with [`Gestures::resolve_probe`], and the press becomes the push/pull tool if it landed on
//! fluid, else an orbit (or pan, for the right mouse button). Movement made while the pick is
//! on its way is kept and replayed, so nothing is lost.

use glam::Vec2;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PointerKind {
    Mouse,
    Touch,
    Pen,
}

impl PointerKind {
    /// From `PointerEvent.pointerType`; anything unknown acts like a pen.
    pub fn from_dom(name: &str) -> Self {
        match name {
            "mouse" => PointerKind::Mouse,
            "touch" => PointerKind::Touch,
            _ => PointerKind::Pen,
        }
    }
}

/// One pointer press, in CSS pixels relative to the canvas.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Press {
    pub id: i32,
    pub at: Vec2,
    pub kind: PointerKind,
    /// DOM button: 0 left, 1 middle, 2 right.
    pub button: i16,
    /// Shift, Ctrl, Alt or Meta held: the tool pulls instead of pushing.
    /// The press pulls rather than pushes: the pull tool is chosen, or a modifier is held.
    pub pull: bool,
    /// Event time, ms.
    pub time: f64,
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Action {
    /// Orbit by a drag of this many CSS pixels.
    Orbit(Vec2),
    /// Pan by a drag of this many CSS pixels.
    Pan(Vec2),
    /// Multiply the camera distance by this factor.
    Zoom(f32),
    ResetView,
    /// Pick at this point; answer with [`Gestures::resolve_probe`].
    Probe {
        at: Vec2,
        pull: bool,
    },
    /// Move the tool to the point under this position.
    Interact {
        at: Vec2,
        pull: bool,
    },
    EndInteract,
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum Mode {
    Idle,
    Probing {
        id: i32,
        pull: bool,
        /// Right mouse: a miss pans instead of orbiting.
        miss_pans: bool,
        /// Movement since the press, replayed once the pick answers.
        moved: Vec2,
    },
    Orbit(i32),
    Pan(i32),
    Interact {
        id: i32,
        pull: bool,
    },
    /// Two touches: pinch zooms, the midpoint pans.
    Pinch {
        spread: f32,
        mid: Vec2,
    },
    /// A gesture was broken off (a finger lifted from a pinch): wait until all are up.
    Done,
}

/// Largest time between press and release of a tap, ms, and between two taps of a
/// double tap.
const TAP_MS: f64 = 250.0;
const DOUBLE_TAP_MS: f64 = 350.0;
/// Farthest a finger may drift during a tap, and the two taps of a double tap may lie apart,
/// CSS pixels.
const TAP_SLOP: f32 = 10.0;
const DOUBLE_TAP_SLOP: f32 = 30.0;
/// Zoom per wheel pixel: 100 px (one notch in most browsers) zooms by about 14%.
const WHEEL_ZOOM: f32 = 0.0013;

#[derive(Debug)]
pub struct Gestures {
    down: Vec<(i32, Vec2)>,
    mode: Mode,
    press: Option<Press>,
    last_tap: Option<(f64, Vec2)>,
}

impl Default for Gestures {
    fn default() -> Self {
        Self {
            down: Vec::new(),
            mode: Mode::Idle,
            press: None,
            last_tap: None,
        }
    }
}

/// One pointer event, as the browser shell hands it over.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum PointerInput {
    Down(Press),
    Move {
        id: i32,
        at: Vec2,
    },
    Up {
        id: i32,
        time: f64,
    },
    /// A wheel turn, CSS pixels.
    Wheel(f32),
}

fn spread_and_mid(a: Vec2, b: Vec2) -> (f32, Vec2) {
    ((a - b).length().max(1.0), (a + b) * 0.5)
}

impl Gestures {
    /// Whether the tool is held on the fluid.
    pub fn interacting(&self) -> bool {
        matches!(self.mode, Mode::Interact { .. })
    }

    pub fn down(&mut self, p: Press) -> Vec<Action> {
        if self.down.iter().any(|(id, _)| *id == p.id) {
            return Vec::new();
        }
        self.down.push((p.id, p.at));
        let mut out = Vec::new();
        match self.down.len() {
            1 => {
                self.press = Some(p);
                if p.kind == PointerKind::Mouse && p.button == 1 {
                    self.mode = Mode::Pan(p.id);
                } else {
                    let right = p.kind == PointerKind::Mouse && p.button == 2;
                    let pull = p.pull || right;
                    self.mode = Mode::Probing {
                        id: p.id,
                        pull,
                        miss_pans: right,
                        moved: Vec2::ZERO,
                    };
                    out.push(Action::Probe { at: p.at, pull });
                }
            }
            2 if p.kind == PointerKind::Touch || p.kind == PointerKind::Pen => {
                if self.interacting() {
                    out.push(Action::EndInteract);
                }
                let (spread, mid) = spread_and_mid(self.down[0].1, self.down[1].1);
                self.mode = Mode::Pinch { spread, mid };
                self.press = None;
            }
            _ => {}
        }
        out
    }

    /// The GPU's answer to the last [`Action::Probe`]: did the press land on fluid?
    pub fn resolve_probe(&mut self, hit: bool) -> Vec<Action> {
        let Mode::Probing {
            id,
            pull,
            miss_pans,
            moved,
        } = self.mode
        else {
            return Vec::new();
        };
        let at = self.position(id).unwrap_or_default();
        if hit {
            self.mode = Mode::Interact { id, pull };
            vec![Action::Interact { at, pull }]
        } else if miss_pans {
            self.mode = Mode::Pan(id);
            vec![Action::Pan(moved)]
        } else {
            self.mode = Mode::Orbit(id);
            vec![Action::Orbit(moved)]
        }
    }

    fn position(&self, id: i32) -> Option<Vec2> {
        self.down.iter().find(|(i, _)| *i == id).map(|(_, p)| *p)
    }

    pub fn moved(&mut self, id: i32, at: Vec2) -> Vec<Action> {
        let Some(slot) = self.down.iter_mut().find(|(i, _)| *i == id) else {
            return Vec::new();
        };
        let delta = at - slot.1;
        slot.1 = at;
        match &mut self.mode {
            Mode::Probing { id: p, moved, .. } if *p == id => {
                *moved += delta;
                Vec::new()
            }
            Mode::Orbit(p) if *p == id => vec![Action::Orbit(delta)],
            Mode::Pan(p) if *p == id => vec![Action::Pan(delta)],
            Mode::Interact { id: p, pull } if *p == id => {
                vec![Action::Interact { at, pull: *pull }]
            }
            Mode::Pinch { spread, mid } if self.down.len() >= 2 => {
                let (s, m) = spread_and_mid(self.down[0].1, self.down[1].1);
                let out = vec![Action::Zoom(*spread / s), Action::Pan(m - *mid)];
                (*spread, *mid) = (s, m);
                out
            }
            _ => Vec::new(),
        }
    }

    /// A pointer lifted (or was cancelled) at `time` ms.
    pub fn up(&mut self, id: i32, time: f64) -> Vec<Action> {
        let Some(index) = self.down.iter().position(|(i, _)| *i == id) else {
            return Vec::new();
        };
        let (_, at) = self.down.remove(index);
        let mut out = Vec::new();
        if self.interacting() {
            out.push(Action::EndInteract);
        }
        if let Some(p) = self.press.take().filter(|p| p.id == id) {
            if time - p.time <= TAP_MS && (at - p.at).length() <= TAP_SLOP {
                out.extend(self.tap(time, at));
            }
        }
        self.mode = if self.down.is_empty() {
            Mode::Idle
        } else {
            Mode::Done
        };
        out
    }

    fn tap(&mut self, time: f64, at: Vec2) -> Option<Action> {
        let double = self.last_tap.is_some_and(|(t, p)| {
            time - t <= DOUBLE_TAP_MS && (at - p).length() <= DOUBLE_TAP_SLOP
        });
        if double {
            self.last_tap = None;
            Some(Action::ResetView)
        } else {
            self.last_tap = Some((time, at));
            None
        }
    }

    /// A wheel turn of `delta_y` pixels (positive away from the user: zoom out).
    pub fn wheel(&mut self, delta_y: f32) -> Vec<Action> {
        if !delta_y.is_finite() {
            return Vec::new();
        }
        vec![Action::Zoom(
            (delta_y.clamp(-500.0, 500.0) * WHEEL_ZOOM).exp(),
        )]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn press(id: i32, x: f32, y: f32, kind: PointerKind, button: i16, time: f64) -> Press {
        Press {
            id,
            at: Vec2::new(x, y),
            kind,
            button,
            pull: false,
            time,
        }
    }

    fn touch(id: i32, x: f32, y: f32, time: f64) -> Press {
        press(id, x, y, PointerKind::Touch, 0, time)
    }

    #[test]
    fn press_on_empty_space_orbits_with_the_movement_made_while_picking() {
        let mut g = Gestures::default();
        let probe = g.down(touch(1, 100.0, 100.0, 0.0));
        assert_eq!(
            probe,
            vec![Action::Probe {
                at: Vec2::new(100.0, 100.0),
                pull: false
            }]
        );
        assert!(g.moved(1, Vec2::new(110.0, 95.0)).is_empty());
        assert_eq!(
            g.resolve_probe(false),
            vec![Action::Orbit(Vec2::new(10.0, -5.0))]
        );
        assert_eq!(
            g.moved(1, Vec2::new(112.0, 95.0)),
            vec![Action::Orbit(Vec2::new(2.0, 0.0))]
        );
        assert!(g.up(1, 1000.0).is_empty());
        assert!(g.moved(1, Vec2::ZERO).is_empty());
    }

    #[test]
    fn press_on_fluid_drives_the_tool_until_release() {
        let mut g = Gestures::default();
        g.down(touch(1, 50.0, 60.0, 0.0));
        g.moved(1, Vec2::new(55.0, 60.0));
        let at = Vec2::new(55.0, 60.0);
        assert_eq!(
            g.resolve_probe(true),
            vec![Action::Interact { at, pull: false }]
        );
        assert!(g.interacting());
        let at = Vec2::new(70.0, 60.0);
        assert_eq!(g.moved(1, at), vec![Action::Interact { at, pull: false }]);
        assert_eq!(g.up(1, 900.0), vec![Action::EndInteract]);
        assert!(!g.interacting());
    }

    #[test]
    fn pull_comes_from_the_press_or_the_right_button() {
        let mut g = Gestures::default();
        let mut p = press(1, 0.0, 0.0, PointerKind::Mouse, 0, 0.0);
        p.pull = true;
        assert!(matches!(g.down(p)[0], Action::Probe { pull: true, .. }));
        g.up(1, 1000.0);
        let right = press(2, 0.0, 0.0, PointerKind::Mouse, 2, 2000.0);
        assert!(matches!(g.down(right)[0], Action::Probe { pull: true, .. }));
        // The right button on empty space pans.
        g.moved(2, Vec2::new(4.0, 0.0));
        assert_eq!(
            g.resolve_probe(false),
            vec![Action::Pan(Vec2::new(4.0, 0.0))]
        );
        g.up(2, 3000.0);
        let pulling = Press {
            pull: true,
            ..touch(3, 0.0, 0.0, 4000.0)
        };
        assert!(matches!(
            g.down(pulling)[0],
            Action::Probe { pull: true, .. }
        ));
    }

    #[test]
    fn middle_mouse_pans_at_once() {
        let mut g = Gestures::default();
        assert!(g
            .down(press(1, 0.0, 0.0, PointerKind::Mouse, 1, 0.0))
            .is_empty());
        assert_eq!(
            g.moved(1, Vec2::new(3.0, 4.0)),
            vec![Action::Pan(Vec2::new(3.0, 4.0))]
        );
    }

    #[test]
    fn pinch_zooms_and_pans_and_ends_the_tool() {
        let mut g = Gestures::default();
        g.down(touch(1, 100.0, 100.0, 0.0));
        g.resolve_probe(true);
        assert_eq!(
            g.down(touch(2, 200.0, 100.0, 10.0)),
            vec![Action::EndInteract]
        );
        let out = g.moved(2, Vec2::new(300.0, 100.0));
        // Fingers twice as far apart: distance halves; the midpoint moved 50 px right.
        assert_eq!(
            out,
            vec![Action::Zoom(0.5), Action::Pan(Vec2::new(50.0, 0.0))]
        );
        // A late pick answer no longer matters.
        assert!(g.resolve_probe(true).is_empty());
        // Lifting one finger ends the gesture; the other does nothing until it lifts too.
        g.up(2, 500.0);
        assert!(g.moved(1, Vec2::new(0.0, 0.0)).is_empty());
        g.up(1, 600.0);
        assert!(!g.down(touch(3, 0.0, 0.0, 700.0)).is_empty());
    }

    #[test]
    fn double_tap_resets_the_view_but_slow_or_far_taps_do_not() {
        let mut g = Gestures::default();
        g.down(touch(1, 100.0, 100.0, 0.0));
        assert!(g.up(1, 100.0).is_empty());
        g.down(touch(2, 105.0, 102.0, 200.0));
        assert_eq!(g.up(2, 280.0), vec![Action::ResetView]);
        // Too slow between the taps.
        g.down(touch(3, 100.0, 100.0, 1000.0));
        g.up(3, 1050.0);
        g.down(touch(4, 100.0, 100.0, 1600.0));
        assert!(g.up(4, 1650.0).is_empty());
        // Too far apart.
        g.down(touch(5, 300.0, 100.0, 1800.0));
        assert!(g.up(5, 1850.0).is_empty());
        // A long press is no tap.
        g.down(touch(6, 300.0, 100.0, 2000.0));
        assert!(g.up(6, 2600.0).is_empty());
    }

    #[test]
    fn wheel_zooms_out_away_from_the_user_and_ignores_nonsense() {
        let mut g = Gestures::default();
        let [Action::Zoom(out)] = g.wheel(100.0)[..] else {
            panic!()
        };
        let [Action::Zoom(inn)] = g.wheel(-100.0)[..] else {
            panic!()
        };
        assert!(out > 1.0 && inn < 1.0 && (out * inn - 1.0).abs() < 1e-5);
        assert!(g.wheel(f32::NAN).is_empty());
        let [Action::Zoom(huge)] = g.wheel(1e30)[..] else {
            panic!()
        };
        assert!(huge.is_finite());
    }

    #[test]
    fn unknown_pointers_are_ignored() {
        let mut g = Gestures::default();
        assert!(g.moved(7, Vec2::ONE).is_empty());
        assert!(g.up(7, 0.0).is_empty());
        g.down(touch(1, 0.0, 0.0, 0.0));
        assert!(g.down(touch(1, 5.0, 5.0, 1.0)).is_empty());
    }
}
