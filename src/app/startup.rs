//! What the app starts with: the scene and particle count from a host page's options, sized
//! to the device, with every change from what was asked for noted in words.

use crate::scene::limits::PARTICLES;
use crate::scene::{preset, share, Scene};
use crate::settings::shorten;

/// Fewest particles a scene may be rebuilt with.
pub const MIN_PARTICLES: u32 = PARTICLES.min as u32;
/// Particles a scene starts with on each class of device.
pub const PARTICLES_SOFTWARE: u32 = 3_000;
pub const PARTICLES_PHONE: u32 = 12_000;
pub const PARTICLES_DESKTOP: u32 = 40_000;
/// Without WebGPU the CPU twin runs in one worker: about real time at 1 000–1 500 particles
/// on one core (docs/PERFORMANCE.md).
pub const PARTICLES_HOST: u32 = 1_500;
/// How many times its default particle count a device accepts from a scene.
pub const BUDGET_CAP_FACTOR: u32 = 4;

/// Start-up choices a host page may pass; anything out of range is clamped with a notice.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Options {
    pub scene: Option<String>,
    pub particles: Option<f64>,
    /// A share link, read (`share::decode`, in the page `web::deflate::decode`); it wins
    /// over `scene`, and its changes are start-up notices.
    pub link: Option<share::Decoded>,
}

/// What the app knows of the device it runs on.
#[derive(Clone, Debug, PartialEq)]
pub struct Device {
    /// The adapter as the browser or wgpu describes it.
    pub adapter: String,
    /// A software adapter (SwiftShader, llvmpipe): far slower than any GPU.
    pub software: bool,
    /// A touch-first device with a small screen.
    pub phone: bool,
    /// No WebGPU: the solver's CPU twin runs on the page's processor.
    pub host: bool,
    /// Most particles its buffers hold.
    pub max_particles: u32,
}

impl Device {
    /// The particles a scene gets here when nobody asks for a number.
    pub fn default_particles(&self) -> u32 {
        if self.host {
            PARTICLES_HOST
        } else if self.software {
            PARTICLES_SOFTWARE
        } else if self.phone {
            PARTICLES_PHONE
        } else {
            PARTICLES_DESKTOP
        }
    }

    /// The particle cap of this device, the page's promise: the most any scene gets (a
    /// preset, `?particles=`, a link, a file, a builder edit, an emitter's budget, the panel
    /// and the benchmark), a few times the default, so a link asking for millions cannot
    /// stall a phone.
    pub fn budget_cap(&self) -> u32 {
        (self.default_particles() * BUDGET_CAP_FACTOR)
            .min(self.max_particles)
            .max(MIN_PARTICLES)
    }
}

/// The particles a scene that asks for `asked` (none: `otherwise`) gets on `device`: within
/// its cap, with a notice where that is fewer than asked.
pub fn scene_budget(asked: Option<u32>, otherwise: u32, device: &Device) -> (u32, Option<String>) {
    let cap = device.budget_cap();
    let n = asked.unwrap_or(otherwise).clamp(MIN_PARTICLES, cap);
    let notice = asked.filter(|a| *a > cap).map(|a| {
        format!("The scene asks for {a} particles; this device runs at most {cap}, so it uses that many.")
    });
    (n, notice)
}

/// Whether an adapter called `name` (or flagged as a fallback) is a software adapter.
pub fn is_software(name: &str, fallback: bool) -> bool {
    let name = name.to_ascii_lowercase();
    fallback
        || ["swiftshader", "llvmpipe", "lavapipe", "software"]
            .iter()
            .any(|k| name.contains(k))
}

/// The scene and particle count to start with.
#[derive(Clone, Debug, PartialEq)]
pub struct Start {
    pub scene: Scene,
    pub particles: u32,
    /// What was changed from the options, in words.
    pub notices: Vec<String>,
}

pub fn plan(options: &Options, device: &Device) -> Start {
    let mut notices = Vec::new();
    let default = device.default_particles();
    let cap = device.budget_cap();
    let asked = match options.particles {
        None => None,
        Some(n) if n.is_finite() => {
            let clamped = n.round().clamp(f64::from(MIN_PARTICLES), f64::from(cap));
            if clamped != n {
                notices.push(format!(
                    "Asked for {n} particles; using {clamped}, the nearest this device allows."
                ));
            }
            Some(clamped as u32)
        }
        Some(n) => {
            notices.push(format!(
                "Ignored the particle count {n}: it is not a number."
            ));
            None
        }
    };
    let scene = match (&options.link, options.scene.as_deref()) {
        (Some(decoded), _) => {
            notices.extend(decoded.changes.iter().cloned());
            decoded.scene.clone()
        }
        (None, Some(s)) => preset(s).unwrap_or_else(|| {
            notices.push(format!(
                "There is no scene called \"{}\"; showing the dam break.",
                shorten(s)
            ));
            share::fallback()
        }),
        (None, None) => share::fallback(),
    };
    let particles = match asked {
        Some(n) => n,
        None => {
            let (n, notice) = scene_budget(scene.particles, default, device);
            notices.extend(notice);
            n
        }
    };
    Start {
        scene,
        particles,
        notices,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn phone() -> Device {
        Device {
            adapter: "Mali-G78".into(),
            software: false,
            phone: true,
            host: false,
            max_particles: 4_000_000,
        }
    }

    #[test]
    fn the_device_class_sets_the_default_and_the_cap() {
        assert_eq!(
            plan(&Options::default(), &phone()).particles,
            PARTICLES_PHONE
        );
        let software = Device {
            software: is_software("Google SwiftShader", false),
            ..phone()
        };
        assert_eq!(
            plan(&Options::default(), &software).particles,
            PARTICLES_SOFTWARE
        );
        assert_eq!(software.budget_cap(), 12_000);
        assert!(is_software("llvmpipe (LLVM 15.0.6, 256 bits)", false));
        assert!(!is_software("NVIDIA H100", false));
    }

    #[test]
    fn absurd_options_are_clamped_with_a_notice() {
        let d = phone();
        let s = plan(
            &Options {
                particles: Some(1e9),
                ..Options::default()
            },
            &d,
        );
        assert_eq!(s.particles, d.budget_cap());
        assert!(d.budget_cap() < d.max_particles);
        assert!(s.notices[0].contains("1000000000"), "{:?}", s.notices);
        assert!(
            s.notices[0].contains(&d.budget_cap().to_string()),
            "{:?}",
            s.notices
        );
        let s = plan(
            &Options {
                particles: Some(f64::NAN),
                scene: Some("<script>".into()),
                ..Options::default()
            },
            &d,
        );
        assert_eq!(s.particles, PARTICLES_PHONE);
        assert_eq!(s.notices.len(), 2, "{:?}", s.notices);
        assert_eq!(s.scene, share::fallback());
    }

    #[test]
    fn a_scene_budget_beyond_the_device_is_capped() {
        let mut scene = preset("fountain").unwrap();
        scene.particles = Some(1_000_000);
        let s = plan(
            &Options {
                link: Some(share::decode(&share::encode(&scene))),
                ..Options::default()
            },
            &phone(),
        );
        assert_eq!(s.particles, phone().budget_cap());
        assert!(
            s.notices.iter().any(|n| n.contains("at most")),
            "{:?}",
            s.notices
        );
    }
}
