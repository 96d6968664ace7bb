//! The app on one canvas: the WebGPU device and surface around [`App`], or, where the
//! browser has no WebGPU, the CPU twin in a worker drawn through WebGL2; sized to the canvas
//! every animation frame.

use super::dom;
use super::webgl::SpriteRenderer;
use super::worker::WorkerLink;
use crate::app::startup::{is_software, Device, Options};
use crate::app::{max_particles, App, AppError};
use crate::gpu::{request_adapter, GpuContext};
use crate::sim::remote::RemoteBackend;
use std::sync::{Arc, Mutex};
use web_sys::HtmlCanvasElement;

pub struct Shell {
    pub app: App,
    output: Output,
    canvas: HtmlCanvasElement,
    /// Why the device was lost, once it was: set by the browser's `GPUDevice.lost`.
    lost: Arc<Mutex<Option<String>>>,
}

/// Where frames go.
enum Output {
    WebGpu {
        surface: wgpu::Surface<'static>,
        config: wgpu::SurfaceConfiguration,
    },
    WebGl(SpriteRenderer),
}

impl Shell {
    /// The app on WebGPU where the browser gives an adapter, else on the CPU path; refused
    /// in words (`NoWebGpu`) where it has neither WebGPU nor WebGL2.
    pub async fn new(canvas: HtmlCanvasElement, options: Options) -> Result<Self, AppError> {
        let why = match Self::on_webgpu(canvas.clone(), &options).await {
            Err(AppError::NoWebGpu(why)) => why,
            other => return other,
        };
        Self::on_cpu(canvas, &options)
            .map_err(|e| AppError::NoWebGpu(format!("{why}, and the CPU path cannot start: {e}")))
    }

    /// The CPU twin in a worker, drawn with WebGL2; at a particle count for a CPU.
    fn on_cpu(canvas: HtmlCanvasElement, options: &Options) -> Result<Self, String> {
        let renderer = SpriteRenderer::new(&canvas)?;
        let link = WorkerLink::start()?;
        let backend = RemoteBackend::new(Box::new(link), "CPU twin in a Web Worker");
        let device = Device {
            adapter: "CPU (no WebGPU), drawn with WebGL2".into(),
            software: true,
            phone: dom::is_phone(),
            host: true,
            max_particles: crate::sim::MAX_PARTICLES as u32,
        };
        let app = App::on_host(
            Box::new(backend),
            device,
            options,
            dom::device_pixel_ratio(),
            dom::css_size(&canvas),
            renderer.max_texture(),
        )
        .map_err(|e| e.to_string())?;
        Ok(Self {
            app,
            output: Output::WebGl(renderer),
            canvas,
            lost: Arc::new(Mutex::new(None)),
        })
    }

    async fn on_webgpu(canvas: HtmlCanvasElement, options: &Options) -> Result<Self, AppError> {
        if !dom::has_webgpu() {
            return Err(AppError::NoWebGpu(
                "this browser does not expose WebGPU (navigator.gpu is missing)".into(),
            ));
        }
        let instance = wgpu::Instance::new(wgpu::InstanceDescriptor {
            backends: wgpu::Backends::BROWSER_WEBGPU,
            ..wgpu::InstanceDescriptor::new_without_display_handle()
        });
        // The adapter first: a canvas that once gave a WebGPU context gives no WebGL2 one,
        // and the CPU path needs that.
        let adapter = request_adapter(&instance)
            .await
            .map_err(|e| AppError::NoWebGpu(format!("no WebGPU adapter: {e}")))?;
        let surface = instance
            .create_surface(wgpu::SurfaceTarget::Canvas(canvas.clone()))
            .map_err(|e| AppError::Canvas(format!("the canvas cannot show WebGPU output ({e})")))?;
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
            host: false,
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
            options,
            dom::device_pixel_ratio(),
            dom::css_size(&canvas),
        )?;
        Ok(Self {
            app,
            output: Output::WebGpu { surface, config },
            canvas,
            lost,
        })
    }

    /// Why the device was lost, if it was.
    pub fn lost(&self) -> Option<String> {
        self.lost.lock().ok()?.clone()
    }

    /// Frees the app's GPU memory and the device with it (on the CPU path: the worker and
    /// the WebGL2 objects).
    pub fn destroy(self) {
        let device = self.app.context().map(|c| c.device.clone());
        drop(self);
        if let Some(device) = device {
            device.destroy();
        }
    }

    /// One animation frame at `now` ms: size the drawing buffer, step, draw, present.
    pub fn frame(&mut self, now: f64) {
        let resized = self
            .app
            .resize(dom::css_size(&self.canvas), dom::device_pixel_ratio());
        if let Some((w, h)) = resized {
            self.canvas.set_width(w);
            self.canvas.set_height(h);
        }
        self.app.frame(now);
        let drawable = self.app.drawable();
        match &mut self.output {
            Output::WebGpu { surface, config } => {
                let Some(ctx) = self.app.context() else {
                    return;
                };
                if let Some((w, h)) = resized {
                    config.width = w;
                    config.height = h;
                    surface.configure(&ctx.device, config);
                }
                if !drawable {
                    return;
                }
                let frame = match surface.get_current_texture() {
                    wgpu::CurrentSurfaceTexture::Success(f)
                    | wgpu::CurrentSurfaceTexture::Suboptimal(f) => f,
                    wgpu::CurrentSurfaceTexture::Outdated | wgpu::CurrentSurfaceTexture::Lost => {
                        surface.configure(&ctx.device, config);
                        return;
                    }
                    _ => return,
                };
                let view = frame.texture.create_view(&Default::default());
                let queue = ctx.queue.clone();
                self.app.draw(&view);
                queue.present(frame);
            }
            Output::WebGl(renderer) => {
                let size = (self.canvas.width(), self.canvas.height());
                if let Some(sprites) = self.app.sprites() {
                    renderer.draw(size, &sprites);
                }
            }
        }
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
