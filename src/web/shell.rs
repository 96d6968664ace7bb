//! The app on one canvas: the WebGPU device and surface around [`App`], sized to the canvas
//! every animation frame.

use super::dom;
use crate::app::startup::{is_software, Device, Options};
use crate::app::{max_particles, App, AppError};
use crate::gpu::GpuContext;
use std::sync::{Arc, Mutex};
use web_sys::HtmlCanvasElement;

pub struct Shell {
    pub app: App,
    surface: wgpu::Surface<'static>,
    config: wgpu::SurfaceConfiguration,
    canvas: HtmlCanvasElement,
    /// Why the device was lost, once it was: set by the browser's `GPUDevice.lost`.
    lost: Arc<Mutex<Option<String>>>,
}

impl Shell {
    pub async fn new(canvas: HtmlCanvasElement, options: Options) -> Result<Self, AppError> {
        let instance = wgpu::Instance::new(wgpu::InstanceDescriptor {
            backends: wgpu::Backends::BROWSER_WEBGPU,
            ..wgpu::InstanceDescriptor::new_without_display_handle()
        });
        let surface = instance
            .create_surface(wgpu::SurfaceTarget::Canvas(canvas.clone()))
            .map_err(|e| AppError::Canvas(format!("the canvas cannot show WebGPU output ({e})")))?;
        let adapter = instance
            .request_adapter(&wgpu::RequestAdapterOptions {
                power_preference: wgpu::PowerPreference::HighPerformance,
                force_fallback_adapter: false,
                compatible_surface: Some(&surface),
                apply_limit_buckets: false,
            })
            .await
            .map_err(|e| AppError::NoWebGpu(format!("no WebGPU adapter: {e}")))?;
        let (adapter_name, fallback) = dom::adapter_info()
            .await
            .unwrap_or_else(|| (String::new(), false));
        let ctx = GpuContext::from_adapter(adapter.clone()).await?;
        ctx.device.on_uncaptured_error(Arc::new(|e| {
            dom::console_error(&format!("GPU error: {e}"));
        }));
        // Every loss is recorded, "destroyed" included (a test's `GPUDevice.destroy()`);
        // after the page's own `destroy()` nobody reads it.
        let lost = Arc::new(Mutex::new(None));
        let record = lost.clone();
        ctx.device
            .set_device_lost_callback(move |_reason, message| {
                if let Ok(mut l) = record.lock() {
                    *l = Some(if message.is_empty() {
                        "no reason given".into()
                    } else {
                        message
                    });
                }
            });
        let caps = surface.get_capabilities(&adapter);
        let format = caps
            .formats
            .iter()
            .copied()
            .find(|f| !f.is_srgb())
            .or_else(|| caps.formats.first().copied())
            .ok_or_else(|| AppError::Canvas("the canvas offers no texture format".into()))?;
        let mut config = surface.get_default_config(&adapter, 1, 1).ok_or_else(|| {
            AppError::Canvas("the canvas cannot be configured for this adapter".into())
        })?;
        config.format = format;
        config.present_mode = wgpu::PresentMode::Fifo;
        let device = Device {
            software: is_software(&adapter_name, fallback),
            phone: dom::is_phone(),
            max_particles: max_particles(&ctx),
            adapter: if adapter_name.is_empty() {
                "WebGPU adapter".into()
            } else {
                adapter_name
            },
        };
        let app = App::new(
            ctx,
            format,
            device,
            &options,
            dom::device_pixel_ratio(),
            dom::css_size(&canvas),
        )?;
        Ok(Self {
            app,
            surface,
            config,
            canvas,
            lost,
        })
    }

    /// Why the device was lost, if it was.
    pub fn lost(&self) -> Option<String> {
        self.lost.lock().ok()?.clone()
    }

    /// Frees the app's GPU memory and the device with it.
    pub fn destroy(self) {
        let device = self.app.context().device.clone();
        drop(self);
        device.destroy();
    }

    /// One animation frame at `now` ms: size the drawing buffer, step, draw, present.
    pub fn frame(&mut self, now: f64) {
        if let Some((w, h)) = self
            .app
            .resize(dom::css_size(&self.canvas), dom::device_pixel_ratio())
        {
            self.config.width = w;
            self.config.height = h;
            self.canvas.set_width(w);
            self.canvas.set_height(h);
            self.surface
                .configure(&self.app.context().device, &self.config);
        }
        self.app.frame(now);
        let frame = match self.surface.get_current_texture() {
            wgpu::CurrentSurfaceTexture::Success(f)
            | wgpu::CurrentSurfaceTexture::Suboptimal(f) => f,
            wgpu::CurrentSurfaceTexture::Outdated | wgpu::CurrentSurfaceTexture::Lost => {
                self.surface
                    .configure(&self.app.context().device, &self.config);
                return;
            }
            _ => return,
        };
        let view = frame.texture.create_view(&Default::default());
        self.app.draw(&view);
        self.app.context().queue.present(frame);
    }

    /// The pointer's position in CSS pixels from the canvas's top left.
    pub fn local(&self, e: &web_sys::MouseEvent) -> glam::Vec2 {
        let r = self.canvas.get_bounding_client_rect();
        glam::Vec2::new(
            (f64::from(e.client_x()) - r.left()) as f32,
            (f64::from(e.client_y()) - r.top()) as f32,
        )
    }
}
