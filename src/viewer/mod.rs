//! `blinn view`: the scene in a window (winit, X11 or Wayland, with a surface from
//! ash-window), the offscreen renderer drawing into its HDR target each frame, blitted into
//! the swapchain (present.rs). The mouse and keys move the camera (orbit.rs) and change the
//! quality settings (controls.rs); a settings change rebuilds the renderer, so the plan is
//! derived again and a disabled effect's passes stop running.

pub mod controls;
pub mod libraries;
pub mod orbit;
pub mod present;
pub mod swapchain;

use crate::error::{Error, Result};
use crate::gpu::renderdoc::RenderDoc;
use crate::gpu::Context;
use crate::renderer::Renderer;
use crate::scene::environment::Environment;
use crate::scene::Scene;
use crate::settings::{Derived, Settings};
use controls::Action;
use orbit::Orbit;
use present::{Presenter, Screenshot};
use raw_window_handle::{HasDisplayHandle, HasWindowHandle};
use std::path::PathBuf;
use std::time::Instant;
use swapchain::{PresentMode, Swapchain};
use winit::application::ApplicationHandler;
use winit::dpi::PhysicalSize;
use winit::event::{ElementState, MouseButton, MouseScrollDelta, WindowEvent};
use winit::event_loop::{ActiveEventLoop, EventLoop};
use winit::keyboard::PhysicalKey;
use winit::window::{Window, WindowId};

/// What `blinn view` was asked for.
pub struct ViewOptions {
    pub present_mode: PresentMode,
    /// Stop after this many frames (tests, benchmarks); None runs until closed.
    pub frames: Option<u64>,
    /// With `frames`: write the last presented frame here (PNG).
    pub screenshot: Option<PathBuf>,
    /// Ask the window for this size after this many frames (tests: a resize mid-run).
    pub resize_at: Option<(u64, u32, u32)>,
    /// Keys to act on after a given number of frames, as if pressed (tests).
    pub presses: Vec<(u64, Action)>,
    pub title: String,
}

/// How the run went.
pub struct ViewSummary {
    pub frames: u64,
    /// Wall time between presents, and the GPU time of each frame (timestamps), in ms.
    pub frame_ms: Vec<f64>,
    pub gpu_ms: Vec<f64>,
    pub resizes: u64,
    pub renderer_builds: u64,
    pub screenshot: Option<Screenshot>,
}

/// The event loop and the Vulkan context, made together: the instance needs the display's
/// surface extensions.
pub fn context_and_loop(mut options: crate::gpu::ContextOptions) -> Result<(Context, EventLoop<()>)> {
    libraries::check_for_display()?;
    let event_loop = EventLoop::new().map_err(|e| {
        Error::NoDevice(format!(
            "cannot open a window: {e} (is DISPLAY or WAYLAND_DISPLAY set? under CI, use xvfb-run)"
        ))
    })?;
    let display = event_loop.display_handle().map_err(|e| Error::NoDevice(format!("no display: {e}")))?.as_raw();
    let extensions = ash_window::enumerate_required_extensions(display)
        .map_err(|e| Error::Unsupported(format!("no Vulkan surface for this display: {e}")))?;
    options.surface_extensions = extensions.to_vec();
    Ok((Context::new(&options)?, event_loop))
}

/// Runs the viewer until the window closes or `options.frames` have been presented.
pub fn run(
    ctx: &Context,
    event_loop: EventLoop<()>,
    scene: Scene,
    settings: Settings,
    options: ViewOptions,
) -> Result<ViewSummary> {
    let camera = crate::plan::view::resolve(&scene, &settings)?.camera;
    let mut app = App {
        ctx: ctx.clone(),
        environment: scene.environment.clone(),
        scene,
        settings: Settings { derived: Derived { free_camera: true, ..settings.derived }, ..settings },
        options,
        home: Orbit::from_camera(&camera),
        orbit: Orbit::from_camera(&camera),
        environment_on: true,
        view: None,
        error: None,
        summary: ViewSummary {
            frames: 0,
            frame_ms: Vec::new(),
            gpu_ms: Vec::new(),
            resizes: 0,
            renderer_builds: 0,
            screenshot: None,
        },
        drag: None,
        cursor: (0.0, 0.0),
        last_frame: Instant::now(),
        frame_ms: 0.0,
        renderdoc: RenderDoc::attached(),
        renderdoc_next: false,
        captures: 0,
    };
    event_loop.run_app(&mut app).map_err(|e| Error::Unsupported(format!("the window's event loop failed: {e}")))?;
    if let Some(e) = app.error.take() {
        return Err(e);
    }
    Ok(app.summary)
}

/// What exists while the window does.
struct View {
    // Field order is drop order: the renderer and presenter before the swapchain, and the
    // swapchain (which owns the surface) before the window.
    renderer: Renderer,
    presenter: Presenter,
    swapchain: Swapchain,
    window: Window,
    needs_resize: bool,
}

struct App {
    ctx: Context,
    scene: Scene,
    /// The scene's own environment, for the environment toggle.
    environment: Option<Environment>,
    settings: Settings,
    options: ViewOptions,
    home: Orbit,
    orbit: Orbit,
    environment_on: bool,
    view: Option<View>,
    error: Option<Error>,
    summary: ViewSummary,
    drag: Option<MouseButton>,
    cursor: (f64, f64),
    last_frame: Instant,
    /// Smoothed wall time per frame.
    frame_ms: f64,
    renderdoc: Option<RenderDoc>,
    renderdoc_next: bool,
    captures: u32,
}

impl App {
    /// The scene and settings the renderer is built from now.
    fn current(&self, extent: (u32, u32)) -> (Scene, Settings) {
        let mut scene = self.scene.clone();
        scene.environment = if self.environment_on { self.environment.clone() } else { None };
        let mut settings = self.settings.clone();
        settings.width = extent.0.max(1);
        settings.height = extent.1.max(1);
        settings.camera = Some(self.orbit.camera());
        if settings.derived.force_all {
            (scene, settings) = crate::plan::force_all(&scene, &settings);
        }
        (scene, settings)
    }

    fn build_renderer(&mut self, extent: (u32, u32)) -> Result<Renderer> {
        self.ctx.wait_idle()?;
        let (scene, settings) = self.current(extent);
        let renderer = Renderer::new(&self.ctx, &scene, &settings)?;
        for warning in renderer.warnings() {
            eprintln!("blinn: warning: {warning}");
        }
        self.summary.renderer_builds += 1;
        Ok(renderer)
    }

    fn open(&mut self, event_loop: &ActiveEventLoop) -> Result<View> {
        let attributes = Window::default_attributes()
            .with_title(self.options.title.clone())
            .with_inner_size(PhysicalSize::new(self.settings.width, self.settings.height));
        let window = event_loop
            .create_window(attributes)
            .map_err(|e| Error::Unsupported(format!("creating the window: {e}")))?;
        let display = window.display_handle().map_err(|e| Error::Unsupported(e.to_string()))?.as_raw();
        let handle = window.window_handle().map_err(|e| Error::Unsupported(e.to_string()))?.as_raw();
        // SAFETY: the handles belong to `window`, which outlives the surface (View's drop
        // order), and the instance outlives both.
        let surface =
            unsafe { ash_window::create_surface(self.ctx.entry(), self.ctx.instance(), display, handle, None) }
                .map_err(|e| Error::Vulkan { call: "vkCreate*SurfaceKHR", result: e })?;
        let size = window.inner_size();
        let swapchain = Swapchain::new(&self.ctx, surface, (size.width, size.height), self.options.present_mode)?;
        let extent = (swapchain.extent.width, swapchain.extent.height);
        let renderer = self.build_renderer(extent)?;
        let presenter = Presenter::new(&self.ctx, &swapchain, renderer.plan().passes.len() as u32)?;
        Ok(View { renderer, presenter, swapchain, window, needs_resize: false })
    }

    fn rebuild(&mut self) -> Result<()> {
        let Some(extent) = self.view.as_ref().map(|v| (v.swapchain.extent.width, v.swapchain.extent.height)) else {
            return Ok(());
        };
        if let Some(view) = self.view.as_mut() {
            view.presenter.wait_all()?;
        }
        let renderer = self.build_renderer(extent)?;
        let view = self.view.as_mut().expect("checked above");
        view.presenter.renderer_changed(renderer.plan().passes.len() as u32)?;
        view.renderer = renderer;
        Ok(())
    }

    fn resize(&mut self) -> Result<bool> {
        let Some(view) = self.view.as_mut() else { return Ok(false) };
        view.presenter.wait_all()?;
        self.ctx.wait_idle()?;
        let size = view.window.inner_size();
        if !view.swapchain.recreate((size.width, size.height))? {
            return Ok(false); // minimised
        }
        view.presenter.swapchain_changed(&view.swapchain)?;
        view.needs_resize = false;
        self.summary.resizes += 1;
        self.rebuild()?;
        Ok(true)
    }

    fn frame(&mut self, event_loop: &ActiveEventLoop) -> Result<()> {
        if self.view.as_ref().is_some_and(|v| v.needs_resize) && !self.resize()? {
            // Minimised: nothing to draw until the window has an area again.
            std::thread::sleep(std::time::Duration::from_millis(50));
            return Ok(());
        }
        let last = self.options.frames.is_some_and(|n| self.summary.frames + 1 >= n);
        let screenshot = last && self.options.screenshot.is_some();
        let camera = self.orbit.camera();
        let capture_renderdoc = std::mem::take(&mut self.renderdoc_next);
        let Some(view) = self.view.as_mut() else { return Ok(()) };
        let slot = view.presenter.begin()?;
        view.renderer.set_camera(slot, &camera)?;
        if capture_renderdoc {
            if let Some(rd) = &self.renderdoc {
                rd.start_frame(&format!("{} frame {}", self.options.title, self.summary.frames));
            }
        }
        let current = view.presenter.draw(slot, &mut view.renderer, &view.swapchain, screenshot)?;
        if capture_renderdoc {
            if let Some(path) = self.renderdoc.as_ref().and_then(|rd| rd.end_frame()) {
                println!("renderdoc: wrote {path}");
            }
        }
        if !current {
            view.needs_resize = true;
        }
        self.summary.frames += 1;
        let now = Instant::now();
        let ms = now.duration_since(self.last_frame).as_secs_f64() * 1e3;
        self.last_frame = now;
        self.frame_ms = if self.summary.frames <= 1 { ms } else { 0.9 * self.frame_ms + 0.1 * ms };
        self.summary.frame_ms.push(ms);
        if let Some(g) = view.presenter.last_gpu_ms {
            self.summary.gpu_ms.push(g);
        }
        let gpu = view.presenter.last_gpu_ms.map_or("-".into(), |g| format!("{g:.1}"));
        view.window.set_title(&format!(
            "{} - {:.1} ms/frame, GPU {gpu} ms - {}",
            self.options.title,
            self.frame_ms,
            controls::modes(&self.settings, self.environment_on)
        ));
        if let Some((at, w, h)) = self.options.resize_at {
            if self.summary.frames == at {
                let _ = view.window.request_inner_size(PhysicalSize::new(w, h));
                view.needs_resize = true;
            }
        }
        let due: Vec<Action> =
            self.options.presses.iter().filter(|(at, _)| *at == self.summary.frames).map(|(_, a)| *a).collect();
        for action in due {
            self.act(action, event_loop)?;
        }
        if last {
            let Some(view) = self.view.as_mut() else { return Ok(()) };
            if screenshot {
                self.summary.screenshot = view.presenter.take_screenshot()?;
            }
            view.presenter.wait_all()?;
            event_loop.exit();
        }
        Ok(())
    }

    fn act(&mut self, action: Action, event_loop: &ActiveEventLoop) -> Result<()> {
        let step = 0.1;
        match action {
            Action::Quit => event_loop.exit(),
            Action::ResetCamera => self.orbit = self.home,
            Action::OrbitLeft => self.orbit.orbit(-step, 0.0),
            Action::OrbitRight => self.orbit.orbit(step, 0.0),
            Action::OrbitUp => self.orbit.orbit(0.0, step),
            Action::OrbitDown => self.orbit.orbit(0.0, -step),
            Action::ZoomIn => self.orbit.zoom(1.0),
            Action::ZoomOut => self.orbit.zoom(-1.0),
            Action::PanLeft => self.orbit.pan(-0.05, 0.0),
            Action::PanRight => self.orbit.pan(0.05, 0.0),
            Action::PanUp => self.orbit.pan(0.0, 0.05),
            Action::PanDown => self.orbit.pan(0.0, -0.05),
            Action::PrintKeys => print!("{}", controls::key_map()),
            Action::Capture => self.capture()?,
            Action::RenderDocCapture => {
                if self.renderdoc.is_some() {
                    self.renderdoc_next = true;
                } else {
                    eprintln!("blinn: {}", crate::gpu::renderdoc::HOW_TO_ATTACH);
                }
            }
            quality => {
                if controls::apply(quality, &mut self.settings, &mut self.environment_on) {
                    println!("{}", controls::modes(&self.settings, self.environment_on));
                    self.rebuild()?;
                }
            }
        }
        Ok(())
    }

    /// A `blinn capture` of the current view, into the first free blinn-capture-N folder.
    fn capture(&mut self) -> Result<()> {
        let Some(view) = self.view.as_mut() else { return Ok(()) };
        view.presenter.wait_all()?;
        let extent = (view.swapchain.extent.width, view.swapchain.extent.height);
        let (scene, settings) = self.current(extent);
        let dir = loop {
            self.captures += 1;
            let dir = PathBuf::from(format!("blinn-capture-{}", self.captures));
            if !dir.exists() {
                break dir;
            }
        };
        self.ctx.wait_idle()?;
        let mut progress = |step: &str| eprintln!("capture: {step}");
        crate::capture::capture(&self.ctx, &scene, &settings, &dir, false, &mut progress)?;
        println!("wrote {}: open {} in a browser", dir.display(), dir.join("index.html").display());
        Ok(())
    }

    fn fail(&mut self, event_loop: &ActiveEventLoop, e: Error) {
        self.error.get_or_insert(e);
        event_loop.exit();
    }
}

impl ApplicationHandler for App {
    fn resumed(&mut self, event_loop: &ActiveEventLoop) {
        if self.view.is_some() {
            return;
        }
        match self.open(event_loop) {
            Ok(view) => {
                view.window.request_redraw();
                self.view = Some(view);
            }
            Err(e) => self.fail(event_loop, e),
        }
    }

    fn window_event(&mut self, event_loop: &ActiveEventLoop, _id: WindowId, event: WindowEvent) {
        let result = match event {
            WindowEvent::CloseRequested => {
                event_loop.exit();
                Ok(())
            }
            WindowEvent::Resized(_) => {
                if let Some(view) = self.view.as_mut() {
                    view.needs_resize = true;
                }
                Ok(())
            }
            WindowEvent::RedrawRequested => self.frame(event_loop),
            WindowEvent::KeyboardInput { event, .. } if event.state == ElementState::Pressed && !event.repeat => {
                match event.physical_key {
                    PhysicalKey::Code(code) => match controls::action_for(&format!("{code:?}")) {
                        Some(action) => self.act(action, event_loop),
                        None => Ok(()),
                    },
                    PhysicalKey::Unidentified(_) => Ok(()),
                }
            }
            WindowEvent::MouseInput { state, button, .. } => {
                self.drag = (state == ElementState::Pressed).then_some(button);
                Ok(())
            }
            WindowEvent::CursorMoved { position, .. } => {
                let (dx, dy) = (position.x - self.cursor.0, position.y - self.cursor.1);
                self.cursor = (position.x, position.y);
                let height = self.view.as_ref().map_or(1.0, |v| f64::from(v.swapchain.extent.height.max(1)));
                let (dx, dy) = ((dx / height) as f32, (dy / height) as f32);
                match self.drag {
                    Some(MouseButton::Left) => self.orbit.orbit(dx * std::f32::consts::PI, dy * std::f32::consts::PI),
                    Some(MouseButton::Right | MouseButton::Middle) => self.orbit.pan(dx, dy),
                    _ => {}
                }
                Ok(())
            }
            WindowEvent::MouseWheel { delta, .. } => {
                let steps = match delta {
                    MouseScrollDelta::LineDelta(_, y) => y,
                    MouseScrollDelta::PixelDelta(p) => (p.y / 40.0) as f32,
                };
                self.orbit.zoom(steps);
                Ok(())
            }
            _ => Ok(()),
        };
        if let Err(e) = result {
            self.fail(event_loop, e);
        }
    }

    fn about_to_wait(&mut self, _event_loop: &ActiveEventLoop) {
        if let Some(view) = &self.view {
            view.window.request_redraw();
        }
    }

    fn exiting(&mut self, _event_loop: &ActiveEventLoop) {
        if let Some(view) = self.view.as_mut() {
            let _ = view.presenter.wait_all();
        }
        let _ = self.ctx.wait_idle();
        self.view = None;
    }
}
