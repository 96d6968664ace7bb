//! Tilt to pour: gravity follows the way the device is held, as if the screen were a window
//! onto the tank. The tank stays upright on screen; gravity turns instead.
//!
//! The chain, each step a function here:
//! 1. [`device_down`]: `DeviceOrientationEvent`'s beta and gamma (degrees) give the way down
//!    in the device's frame (x to the right of the screen in its natural orientation, y to its
//!    top, z out of the screen toward the viewer). The event's rotation is
//!    R = Rz(alpha)·Rx(beta)·Ry(gamma); down in the earth's frame is (0, 0, −1), so in the
//!    device's frame it is Rᵀ(0, 0, −1) = (cos β sin γ, −sin β, −cos β cos γ). Alpha (the
//!    compass heading) drops out: turning on the spot does not change where down is.
//! 2. [`screen_down`]: the browser turns its content by `screen.orientation.angle` against
//!    the device (90 in landscape with the device's top to the left), so the screen's axes are
//!    the device's turned by that angle about z.
//! 3. [`world_gravity`]: the screen shows the world through the camera, screen x along the
//!    camera's right, y along its up and z toward the eye, so the way down on the screen is
//!    the same combination of those axes in the world, scaled to the scene's |g|.
//!
//! *Level* is therefore the device held with its screen facing the way the camera looks:
//! then down lies along the screen's bottom-to-top axis exactly as the world's −y does in the
//! picture, and gravity is the scene's own. With the three-quarter view the app opens with
//! (pitched 0.45 rad down) that is the phone held 64° up from the table, about as a phone is
//! held to read; seen from straight above it is the phone lying flat. A phone lying flat
//! under the three-quarter view pours the water toward the tank's far side, as a real tank
//! seen through the screen would; tilting the left edge down pours it to the screen's left,
//! the bottom edge down toward the screen's bottom.

use crate::render::camera::OrbitCamera;
use glam::Vec3;

/// Time constant of the low-pass over the sensor, s: quick enough to pour, slow enough to
/// hide the sensor's jitter.
pub const SMOOTHING_S: f64 = 0.15;

/// The way down in the device's frame for a `DeviceOrientationEvent`'s beta and gamma,
/// degrees; `None` for a value that is missing, not finite or outside the event's ranges
/// (beta within ±180, gamma within ±90).
pub fn device_down(beta: Option<f64>, gamma: Option<f64>) -> Option<Vec3> {
    let (beta, gamma) = (beta?, gamma?);
    if !(beta.is_finite() && gamma.is_finite() && beta.abs() <= 180.0 && gamma.abs() <= 90.0) {
        return None;
    }
    // f32 trigonometry: the page then carries no f64 sine (a sensor's degrees are far
    // coarser than f32).
    let (sb, cb) = (beta as f32).to_radians().sin_cos();
    let (sg, cg) = (gamma as f32).to_radians().sin_cos();
    Some(Vec3::new(cb * sg, -sb, -cb * cg))
}

/// `down` in the device's frame, seen in the screen's frame when the browser has turned its
/// content by `angle` degrees (`screen.orientation.angle`); `None` for an angle that is not
/// finite or beyond a full turn.
pub fn screen_down(down: Vec3, angle: f64) -> Option<Vec3> {
    if !(angle.is_finite() && angle.abs() <= 360.0) {
        return None;
    }
    let (s, c) = (angle as f32).to_radians().sin_cos();
    Some(Vec3::new(
        c * down.x - s * down.y,
        s * down.x + c * down.y,
        down.z,
    ))
}

/// Gravity in the world for `down` in the screen's frame under `camera`, `magnitude` m/s².
pub fn world_gravity(down: Vec3, camera: &OrbitCamera, magnitude: f32) -> Vec3 {
    let forward = (camera.target - camera.eye()).normalize_or(Vec3::NEG_Z);
    let right = forward.cross(Vec3::Y).normalize_or(Vec3::X);
    let up = right.cross(forward);
    let world = down.x * right + down.y * up - down.z * forward;
    world.normalize_or_zero() * magnitude
}

/// Tilt gravity's state: whether it is on, the latest reading and the smoothed gravity.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Tilt {
    on: bool,
    /// The browser sends readings only after the user allows it with a tap (iOS).
    asks: bool,
    /// The latest accepted reading: the way down in the screen's frame.
    latest: Option<Vec3>,
    /// The low-passed gravity, m/s², unnormalised so the filter is exactly exponential.
    smoothed: Option<Vec3>,
}

/// What tilt gravity is doing, for the stats.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum TiltState {
    Off,
    /// Off, and the browser asks the user's permission first: a tap turns it on.
    Ask,
    /// On, but no usable reading has come (a desktop, or a sensor the browser keeps shut).
    Waiting,
    On,
}

impl Tilt {
    /// Whether a touch device starts with tilt gravity on: where the browser needs no
    /// permission for the sensor, or grants it without a tap (Android's Chrome, which has
    /// `requestPermission` too). Where it waits for a tap (iOS), one tap turns it on; a
    /// desktop starts with it off.
    pub fn starts_on(touch: bool, sensor: bool, needs_permission: bool) -> bool {
        touch && sensor && !needs_permission
    }

    pub fn on(&self) -> bool {
        self.on
    }

    /// Turns it on or off; off forgets the readings, so turning it on again starts from the
    /// scene's gravity.
    pub fn set_on(&mut self, on: bool) {
        if !on {
            *self = Self {
                asks: self.asks,
                ..Self::default()
            };
        }
        self.on = on;
    }

    /// Whether the browser waits for a tap before it sends readings.
    pub fn set_asks(&mut self, asks: bool) {
        self.asks = asks;
    }

    /// An orientation event's beta and gamma (degrees) with the screen's angle; a reading
    /// that is missing, not a number or out of range is ignored. Returns whether it was used.
    pub fn reading(&mut self, beta: Option<f64>, gamma: Option<f64>, angle: f64) -> bool {
        let Some(down) = device_down(beta, gamma).and_then(|d| screen_down(d, angle)) else {
            return false;
        };
        if self.on {
            self.latest = Some(down);
        }
        self.on
    }

    pub fn state(&self) -> TiltState {
        match (self.on, self.latest) {
            (false, _) if self.asks => TiltState::Ask,
            (false, _) => TiltState::Off,
            (true, None) => TiltState::Waiting,
            (true, Some(_)) => TiltState::On,
        }
    }

    /// The gravity to use for a frame `dt` seconds after the last: the scene's while off or
    /// before a reading, else the latest reading's under `camera`, with the scene's |g|,
    /// low-passed with [`SMOOTHING_S`] so the result does not depend on the frame rate.
    pub fn gravity(&mut self, dt: f64, camera: &OrbitCamera, scene: Vec3) -> Vec3 {
        let Some(down) = self.latest.filter(|_| self.on) else {
            return scene;
        };
        let magnitude = scene.length();
        let target = world_gravity(down, camera, magnitude);
        let dt = if dt.is_finite() {
            dt.clamp(0.0, 1.0)
        } else {
            0.0
        };
        let keep = (-(dt / SMOOTHING_S) as f32).exp();
        let now = self.smoothed.unwrap_or(scene) * keep + target * (1.0 - keep);
        self.smoothed = Some(now);
        // Halfway through a turn right over, the blend can pass near zero: then the reading
        // itself is the better guess of which way is down.
        let dir = now
            .try_normalize()
            .unwrap_or_else(|| target.normalize_or_zero());
        dir * magnitude
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const G: f32 = 9.81;

    /// The app's opening view of a 1.6 m tank, seen from `yaw`, pitched `pitch` down.
    fn camera(yaw: f32, pitch: f32) -> OrbitCamera {
        OrbitCamera {
            target: Vec3::new(0.8, 0.3, 0.15),
            yaw,
            pitch,
            distance: 2.0,
            min_distance: 0.1,
            max_distance: 20.0,
        }
    }

    fn gravity(beta: f64, gamma: f64, angle: f64, cam: &OrbitCamera) -> Vec3 {
        let down = screen_down(device_down(Some(beta), Some(gamma)).unwrap(), angle).unwrap();
        world_gravity(down, cam, G)
    }

    fn near(a: Vec3, b: Vec3) -> bool {
        (a - b).length() < 1e-4 * G
    }

    #[test]
    fn held_level_with_the_view_the_scene_keeps_its_gravity() {
        for (yaw, pitch) in [(-0.5, 0.45), (1.0, 0.0), (-2.0, 1.2)] {
            let cam = camera(yaw, pitch);
            let beta = 90.0 - f64::from(pitch).to_degrees();
            let g = gravity(beta, 0.0, 0.0, &cam);
            assert!(near(g, Vec3::new(0.0, -G, 0.0)), "{yaw} {pitch}: {g}");
        }
        // From straight above (nearly), level is the phone lying flat on the table.
        let g = gravity(0.0, 0.0, 0.0, &camera(0.3, 1.5));
        assert!(g.y < -0.99 * G, "{g}");
        // A flat phone under the three-quarter view pours toward the tank's far side.
        let cam = camera(0.0, 0.45);
        let g = gravity(0.0, 0.0, 0.0, &cam);
        let away = (cam.target - cam.eye()).with_y(0.0).normalize();
        assert!(g.dot(away) > 0.8 * G && g.y < 0.0, "{g}");
        assert!((g.length() - G).abs() < 1e-4);
    }

    #[test]
    fn tilting_pours_toward_the_lowered_edge_of_the_screen() {
        let cam = camera(-0.5, 0.45);
        let level = 90.0 - 0.45f64.to_degrees();
        // Where a world direction shows on the screen: right and up.
        let screen = |v: Vec3| {
            let f = (cam.target - cam.eye()).normalize();
            let r = f.cross(Vec3::Y).normalize();
            (v.dot(r), v.dot(r.cross(f)))
        };
        // Left edge down (gamma < 0): toward the screen's left; more so the flatter the
        // phone, since gamma turns about the device's long axis.
        for (beta, least) in [(level, 0.2), (20.0, 0.45)] {
            let (x, _) = screen(gravity(beta, -30.0, 0.0, &cam));
            assert!(x < -least * G, "{beta}: {x}");
            let (x, _) = screen(gravity(beta, 30.0, 0.0, &cam));
            assert!(x > least * G, "{beta}: {x}");
        }
        // Turned in landscape (angle 90: the device's top to the left) and held upright,
        // down is the device's −x, which the turned screen shows as its bottom.
        let g = gravity(0.0, -90.0, 90.0, &camera(0.0, 0.0));
        assert!(near(g, Vec3::new(0.0, -G, 0.0)), "{g}");
        // The same device pose in the other landscape shows down as the screen's top.
        let g = gravity(0.0, -90.0, 270.0, &camera(0.0, 0.0));
        assert!(near(g, Vec3::new(0.0, G, 0.0)), "{g}");
        // Alpha (the heading) plays no part; beta tips the top edge away: down moves up the
        // screen, toward the far side.
        let (_, y_upright) = screen(gravity(level, 0.0, 0.0, &cam));
        let (_, y_tipped) = screen(gravity(level - 30.0, 0.0, 0.0, &cam));
        assert!(y_tipped > y_upright + 0.3 * G, "{y_upright} {y_tipped}");
    }

    #[test]
    fn nonsense_readings_are_ignored() {
        for (b, g) in [
            (None, Some(0.0)),
            (Some(0.0), None),
            (Some(f64::NAN), Some(0.0)),
            (Some(0.0), Some(f64::INFINITY)),
            (Some(1e9), Some(0.0)),
            (Some(0.0), Some(91.0)),
            (Some(-180.5), Some(0.0)),
        ] {
            assert_eq!(device_down(b, g), None, "{b:?} {g:?}");
        }
        assert_eq!(screen_down(Vec3::NEG_Z, f64::NAN), None);
        assert_eq!(screen_down(Vec3::NEG_Z, 1e9), None);
        let mut t = Tilt::default();
        t.set_on(true);
        assert!(!t.reading(Some(f64::NAN), Some(3.0), 0.0));
        assert!(!t.reading(Some(10.0), Some(3.0), f64::NAN));
        assert_eq!(t.state(), TiltState::Waiting);
        let scene = Vec3::new(0.0, -G, 0.0);
        assert_eq!(t.gravity(0.016, &camera(0.0, 0.45), scene), scene);
        assert!(t.reading(Some(64.0), Some(-40.0), 0.0));
        assert!(!t.reading(Some(64.0), Some(f64::NAN), 0.0));
        let g = t.gravity(10.0, &camera(0.0, 0.45), scene);
        assert!(g.is_finite() && (g.length() - G).abs() < 1e-3, "{g}");
        // A nonsense frame time moves nothing and never makes NaN.
        let before = t.clone();
        for dt in [f64::NAN, -1.0] {
            assert_eq!(t.gravity(dt, &camera(0.0, 0.45), scene), g);
        }
        assert_eq!(t, before);
    }

    #[test]
    fn smoothing_follows_the_sensor_at_the_same_pace_at_any_frame_rate() {
        let cam = camera(-0.5, 0.45);
        let scene = Vec3::new(0.0, -G, 0.0);
        let run = |frames: u32, seconds: f64| {
            let mut t = Tilt::default();
            t.set_on(true);
            t.reading(Some(64.0), Some(-45.0), 0.0);
            let mut g = scene;
            for _ in 0..frames {
                g = t.gravity(seconds / f64::from(frames), &cam, scene);
            }
            g
        };
        let target = gravity(64.0, -45.0, 0.0, &cam);
        // 0.1 s in: a few frames or many, the same way along.
        let (slow, fast) = (run(3, 0.1), run(30, 0.1));
        assert!((slow - fast).length() < 1e-3 * G, "{slow} {fast}");
        assert!((slow - target).length() > 0.1 * G, "already there at 0.1 s");
        assert!((run(60, 1.0) - target).length() < 1e-2 * G);
        // Every frame keeps the scene's |g|.
        for n in [1, 2, 5] {
            assert!((run(n, 0.05).length() - G).abs() < 1e-3);
        }
    }

    #[test]
    fn off_is_the_scene_gravity_and_forgets_the_readings() {
        let cam = camera(0.0, 0.45);
        let scene = Vec3::new(0.0, -3.0, 0.0);
        let mut t = Tilt::default();
        assert!(
            !t.reading(Some(10.0), Some(10.0), 0.0),
            "off takes no readings"
        );
        assert_eq!(t.state(), TiltState::Off);
        t.set_on(true);
        t.reading(Some(10.0), Some(10.0), 0.0);
        assert_eq!(t.state(), TiltState::On);
        assert!((t.gravity(1.0, &cam, scene).length() - 3.0).abs() < 1e-4);
        t.set_on(false);
        assert_eq!(t.gravity(1.0, &cam, scene), scene);
        t.set_on(true);
        assert_eq!(t.state(), TiltState::Waiting);
        t.set_on(false);
        t.set_asks(true);
        assert_eq!(t.state(), TiltState::Ask);
        t.set_on(true);
        assert_eq!(t.state(), TiltState::Waiting);
        assert!(Tilt::starts_on(true, true, false), "Android");
        assert!(!Tilt::starts_on(true, true, true), "iOS waits for a tap");
        assert!(!Tilt::starts_on(false, true, false), "a desktop");
    }
}
