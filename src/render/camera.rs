//! The orbit camera: a target, a direction given by yaw and pitch, and a distance. Y is up,
//! right-handed; depth maps to 0..1 as WebGPU expects.

use crate::sim::{Aabb, Ray};
use glam::{Mat4, Vec2, Vec3, Vec4Swizzles};

/// Vertical field of view, radians.
pub const FOV_Y: f32 = 0.8;
/// Pitch stays short of straight up or down, where yaw would lose its meaning.
pub const MAX_PITCH: f32 = 1.5;
/// How far toward the viewport's edge (in NDC) a framed box may reach.
const FRAME_MARGIN: f32 = 0.9;
/// Radians of orbit for a drag across the whole viewport height.
const ORBIT_PER_VIEWPORT: f32 = std::f32::consts::PI;

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OrbitCamera {
    pub target: Vec3,
    /// Rotation about +Y, radians; 0 looks along −Z.
    pub yaw: f32,
    /// Elevation above the horizontal, radians; positive looks down on the target.
    pub pitch: f32,
    /// Eye to target, m.
    pub distance: f32,
    /// Distances the zoom stays within, m.
    pub min_distance: f32,
    pub max_distance: f32,
}

impl OrbitCamera {
    /// A three-quarter view that shows all of `bounds` at the given aspect ratio, as large
    /// as it fits. A portrait screen looks more along the box's long side.
    pub fn framing(bounds: Aabb, aspect: f32) -> Self {
        let radius = (bounds.size().length() * 0.5).max(1e-3);
        let aspect = if aspect.is_finite() && aspect > 0.0 {
            aspect
        } else {
            1.0
        };
        let half_x = ((FOV_Y * 0.5).tan() * aspect).atan();
        let half = half_x.min(FOV_Y * 0.5);
        // The bounding sphere always fits; the box itself usually fits much closer.
        let far = radius / half.sin();
        let mut camera = Self {
            target: bounds.center(),
            yaw: if aspect < 1.0 { -1.0 } else { -0.5 },
            pitch: 0.45,
            distance: far,
            min_distance: radius * 0.2,
            max_distance: far * 6.0,
        };
        let fits = |c: &Self| {
            (0..8).all(|i| {
                let corner = Vec3::select(
                    glam::BVec3::new(i & 1 != 0, i & 2 != 0, i & 4 != 0),
                    bounds.max,
                    bounds.min,
                );
                c.project(corner, aspect)
                    .is_some_and(|p| p.abs().max_element() <= FRAME_MARGIN)
            })
        };
        let (mut lo, mut hi) = (0.05 * far, far);
        for _ in 0..32 {
            camera.distance = 0.5 * (lo + hi);
            if fits(&camera) {
                hi = camera.distance;
            } else {
                lo = camera.distance;
            }
        }
        camera.distance = hi;
        camera
    }

    /// Unit vector from the target toward the eye.
    fn backward(&self) -> Vec3 {
        let (sy, cy) = self.yaw.sin_cos();
        let (sp, cp) = self.pitch.sin_cos();
        Vec3::new(-sy * cp, sp, cy * cp)
    }

    pub fn eye(&self) -> Vec3 {
        self.target + self.backward() * self.distance
    }

    pub fn view(&self) -> Mat4 {
        Mat4::look_at_rh(self.eye(), self.target, Vec3::Y)
    }

    /// Near and far planes around the target, so depth precision follows the zoom.
    fn clip(&self) -> (f32, f32) {
        (self.distance * 0.01, self.distance * 20.0 + 10.0)
    }

    pub fn projection(&self, aspect: f32) -> Mat4 {
        let (near, far) = self.clip();
        Mat4::perspective_rh(FOV_Y, aspect.max(1e-3), near, far)
    }

    /// The same projection into OpenGL's clip space (depth −1…1), for WebGL.
    pub fn gl_projection(&self, aspect: f32) -> Mat4 {
        let (near, far) = self.clip();
        Mat4::perspective_rh_gl(FOV_Y, aspect.max(1e-3), near, far)
    }

    pub fn view_projection(&self, aspect: f32) -> Mat4 {
        self.projection(aspect) * self.view()
    }

    /// Drag by `delta` CSS pixels in a viewport `height` pixels tall.
    pub fn orbit(&mut self, delta: Vec2, height: f32) {
        let k = ORBIT_PER_VIEWPORT / height.max(1.0);
        self.yaw += delta.x * k;
        self.pitch = (self.pitch + delta.y * k).clamp(-MAX_PITCH, MAX_PITCH);
    }

    /// Multiplies the distance by `factor` (below 1 moves closer), within the zoom limits.
    pub fn zoom(&mut self, factor: f32) {
        if factor.is_finite() && factor > 0.0 {
            self.distance = (self.distance * factor).clamp(self.min_distance, self.max_distance);
        }
    }

    /// Slides the target so the scene follows a drag of `delta` CSS pixels.
    pub fn pan(&mut self, delta: Vec2, height: f32) {
        let per_pixel = 2.0 * self.distance * (FOV_Y * 0.5).tan() / height.max(1.0);
        let back = self.backward();
        let right = Vec3::Y.cross(back).normalize_or_zero();
        let up = back.cross(right);
        self.target += (-right * delta.x + up * delta.y) * per_pixel;
    }

    /// The ray from the eye through a point in normalised device coordinates (x right,
    /// y up, both −1..1).
    pub fn ray(&self, ndc: Vec2, aspect: f32) -> Ray {
        let inv = self.view_projection(aspect).inverse();
        let near = inv.project_point3(ndc.extend(0.0));
        let far = inv.project_point3(ndc.extend(1.0));
        Ray {
            origin: near,
            dir: (far - near).normalize_or(-self.backward()),
        }
    }

    /// Where a world point lands in normalised device coordinates, if it is in front.
    pub fn project(&self, p: Vec3, aspect: f32) -> Option<Vec2> {
        let clip = self.view_projection(aspect) * p.extend(1.0);
        (clip.w > 0.0).then(|| clip.xy() / clip.w)
    }

    /// Where `ray` meets the plane through `point` that faces the camera: how a held point
    /// follows the finger at a constant depth.
    pub fn on_depth_plane(&self, ray: Ray, point: Vec3) -> Vec3 {
        let normal = self.backward();
        let denom = ray.dir.dot(normal);
        if denom.abs() < 1e-6 {
            return point;
        }
        ray.at((point - ray.origin).dot(normal) / denom)
    }
}

/// CSS pixel (origin top left) to normalised device coordinates.
pub fn to_ndc(css: Vec2, size: Vec2) -> Vec2 {
    let s = size.max(Vec2::ONE);
    Vec2::new(css.x / s.x * 2.0 - 1.0, 1.0 - css.y / s.y * 2.0)
}

/// Normalised device coordinates to CSS pixels.
pub fn from_ndc(ndc: Vec2, size: Vec2) -> Vec2 {
    Vec2::new((ndc.x + 1.0) * 0.5 * size.x, (1.0 - ndc.y) * 0.5 * size.y)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tank() -> Aabb {
        Aabb::new(Vec3::ZERO, Vec3::new(1.6, 0.6, 0.3))
    }

    #[test]
    fn framing_shows_every_corner() {
        for aspect in [0.46, 1.0, 2.0] {
            let c = OrbitCamera::framing(tank(), aspect);
            for i in 0..8 {
                let b = tank();
                let corner = Vec3::new(
                    if i & 1 == 0 { b.min.x } else { b.max.x },
                    if i & 2 == 0 { b.min.y } else { b.max.y },
                    if i & 4 == 0 { b.min.z } else { b.max.z },
                );
                let ndc = c.project(corner, aspect).unwrap();
                assert!(ndc.abs().max_element() <= 1.0, "aspect {aspect}: {ndc}");
            }
            // As large as fits: a little closer and some corner leaves the margin.
            let mut closer = c;
            closer.distance *= 0.97;
            let out = (0..8).any(|i| {
                let b = tank();
                let corner = Vec3::select(
                    glam::BVec3::new(i & 1 != 0, i & 2 != 0, i & 4 != 0),
                    b.max,
                    b.min,
                );
                closer.project(corner, aspect).unwrap().abs().max_element() > FRAME_MARGIN
            });
            assert!(out, "aspect {aspect}: the framing could be tighter");
        }
    }

    #[test]
    fn centre_ray_hits_the_target_and_rays_invert_projection() {
        let c = OrbitCamera::framing(tank(), 1.5);
        let r = c.ray(Vec2::ZERO, 1.5);
        let to_target = c.target - r.origin;
        assert!(to_target.normalize().dot(r.dir) > 0.99999);
        for ndc in [Vec2::new(0.3, -0.7), Vec2::new(-0.9, 0.9)] {
            let p = c.ray(ndc, 1.5).at(c.distance);
            let back = c.project(p, 1.5).unwrap();
            assert!((back - ndc).length() < 1e-4, "{ndc} -> {back}");
        }
        assert!(c.project(c.eye() + (c.eye() - c.target), 1.5).is_none());
    }

    #[test]
    fn orbit_keeps_distance_and_clamps_pitch() {
        let mut c = OrbitCamera::framing(tank(), 1.0);
        let d = (c.eye() - c.target).length();
        c.orbit(Vec2::new(300.0, 0.0), 800.0);
        assert!(((c.eye() - c.target).length() - d).abs() < 1e-4);
        c.orbit(Vec2::new(0.0, 1e6), 800.0);
        assert_eq!(c.pitch, MAX_PITCH);
        c.orbit(Vec2::new(0.0, -1e6), 800.0);
        assert_eq!(c.pitch, -MAX_PITCH);
    }

    #[test]
    fn zoom_stays_in_limits_and_ignores_nonsense() {
        let mut c = OrbitCamera::framing(tank(), 1.0);
        c.zoom(1e-9);
        assert_eq!(c.distance, c.min_distance);
        c.zoom(1e9);
        assert_eq!(c.distance, c.max_distance);
        c.zoom(f32::NAN);
        c.zoom(-2.0);
        assert_eq!(c.distance, c.max_distance);
    }

    #[test]
    fn pan_moves_the_scene_with_the_finger() {
        let mut c = OrbitCamera::framing(tank(), 1.0);
        let p = c.target;
        let before = c.project(p, 1.0).unwrap();
        c.pan(Vec2::new(100.0, 0.0), 800.0);
        let after = c.project(p, 1.0).unwrap();
        // 100 px of an 800 px viewport is a quarter of the NDC height.
        assert!(
            (after.x - before.x - 0.25).abs() < 1e-3,
            "{before} -> {after}"
        );
        assert!((after.y - before.y).abs() < 1e-4);
    }

    #[test]
    fn held_point_stays_at_its_depth() {
        let c = OrbitCamera::framing(tank(), 1.0);
        let held = c.target + Vec3::new(0.1, 0.05, 0.0);
        let r = c.ray(Vec2::new(0.2, 0.1), 1.0);
        let p = c.on_depth_plane(r, held);
        let n = (c.eye() - c.target).normalize();
        assert!((p - held).dot(n).abs() < 1e-4);
    }

    #[test]
    fn ndc_round_trip() {
        let size = Vec2::new(390.0, 844.0);
        let css = Vec2::new(12.0, 700.0);
        assert!((from_ndc(to_ndc(css, size), size) - css).length() < 1e-3);
        assert_eq!(to_ndc(Vec2::ZERO, size), Vec2::new(-1.0, 1.0));
    }
}
