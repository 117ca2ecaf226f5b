//! The winit side of the viewer: one window, redrawn on demand (input, reloads, edits), and a
//! reload when the debounce says the watched files have settled.

use super::session::{Reload, Session};
use super::watch::{Debounce, FileWatch};
use super::{ViewArgs, ViewError};
use shadeloom_wgpu::{Renderer, WindowSurface};
use std::path::PathBuf;
use std::sync::Arc;
use std::time::{Duration, Instant};
use winit::application::ApplicationHandler;
use winit::dpi::{PhysicalPosition, PhysicalSize};
use winit::event::{ElementState, KeyEvent, MouseButton, MouseScrollDelta, WindowEvent};
use winit::event_loop::{ActiveEventLoop, ControlFlow, EventLoop};
use winit::keyboard::{Key, NamedKey};
use winit::window::{Window, WindowId};

/// Quiet time after the last file event before reloading: longer than the gaps inside one
/// save (truncate, write, close, rename), short enough to feel immediate.
const SETTLE: Duration = Duration::from_millis(150);

/// Sent by the watcher's thread.
#[derive(Debug, Clone, Copy)]
enum UserEvent {
    FilesChanged,
}

struct App {
    session: Session,
    watch: FileWatch,
    debounce: Debounce,
    size: (u32, u32),
    title: String,
    screenshot_dir: Option<PathBuf>,
    /// Set by a reload or an edit from the keyboard: the next presented frame is written as
    /// screenshot number `screenshots`.
    screenshot_due: bool,
    screenshots: u32,
    window: Option<(Arc<Window>, WindowSurface)>,
    drag: Option<PhysicalPosition<f64>>,
    cursor: PhysicalPosition<f64>,
    shift: bool,
    failure: Option<ViewError>,
}

pub fn run(args: ViewArgs) -> Result<(), ViewError> {
    // The window before the GPU: without a display, say so rather than fail at the surface.
    let event_loop = EventLoop::<UserEvent>::with_user_event().build()?;
    let opening = args.opening()?;
    let renderer = Renderer::new()?;
    let session = Session::new(renderer, &opening.material, &opening.meshes, &opening.envs)
        .map_err(|e| opening.explain(e))?;
    let proxy = event_loop.create_proxy();
    let watch = FileWatch::new(move || {
        // Fails only once the loop has ended, when nobody waits for reloads.
        let _ = proxy.send_event(UserEvent::FilesChanged);
    })?;
    if let Some(dir) = &args.screenshot_dir {
        std::fs::create_dir_all(dir).map_err(|e| ViewError::Screenshot {
            path: dir.clone(),
            message: e.to_string(),
        })?;
    }
    let mut app = App {
        session,
        watch,
        debounce: Debounce::new(SETTLE),
        size: args.size,
        title: format!("shadeloom view - {}", args.material.display()),
        screenshot_dir: args.screenshot_dir,
        screenshot_due: false,
        screenshots: 0,
        window: None,
        drag: None,
        cursor: PhysicalPosition::new(0.0, 0.0),
        shift: false,
        failure: None,
    };
    event_loop.run_app(&mut app)?;
    match app.failure {
        Some(e) => Err(e),
        None => Ok(()),
    }
}

impl App {
    fn fail(&mut self, event_loop: &ActiveEventLoop, error: ViewError) {
        self.failure = Some(error);
        event_loop.exit();
    }

    fn request_redraw(&self) {
        if let Some((window, _)) = &self.window {
            window.request_redraw();
        }
    }

    /// Reloads, reports on stdout, re-targets the watch and schedules the redraw (and the
    /// screenshot) that shows the outcome.
    fn reload(&mut self) -> Result<(), ViewError> {
        let Reload {
            number,
            error,
            took,
        } = self.session.reload();
        match &error {
            None => println!("reload {number} ok in {:.1} ms", took.as_secs_f64() * 1e3),
            Some(e) => println!("reload {number} failed: {e}"),
        }
        self.watch.set_files(self.session.watched_files())?;
        self.screenshot_due = true;
        self.request_redraw();
        Ok(())
    }

    fn redraw(&mut self) -> Result<(), ViewError> {
        let Some((_, surface)) = &mut self.window else {
            return Ok(());
        };
        self.session.draw(surface)?;
        if let Some(dir) = &self.screenshot_dir
            && std::mem::take(&mut self.screenshot_due)
        {
            let number = self.screenshots;
            self.screenshots += 1;
            let image = self.session.capture(surface)?;
            let path = dir.join(format!("shot-{number}.png"));
            image.save(&path).map_err(|e| ViewError::Screenshot {
                path: path.clone(),
                message: e.to_string(),
            })?;
            println!("screenshot {number} {}", path.display());
        }
        Ok(())
    }

    /// True when the key changed what is shown.
    fn key(&mut self, event_loop: &ActiveEventLoop, key: &Key) -> Result<bool, ViewError> {
        let step = if self.shift { 0.2 } else { 1.0 };
        match key {
            Key::Named(NamedKey::Escape) => event_loop.exit(),
            Key::Named(NamedKey::ArrowUp) => self.session.edit_params(|e| {
                e.select(-1);
                Vec::new()
            }),
            Key::Named(NamedKey::ArrowDown) => self.session.edit_params(|e| {
                e.select(1);
                Vec::new()
            }),
            Key::Named(NamedKey::ArrowLeft) => {
                self.session
                    .edit_params(|e| e.step(-step).into_iter().collect());
            }
            Key::Named(NamedKey::ArrowRight) => {
                self.session
                    .edit_params(|e| e.step(step).into_iter().collect());
            }
            Key::Character(c) => match c.to_ascii_lowercase().as_str() {
                "c" => self.session.edit_params(|e| {
                    e.next_component();
                    Vec::new()
                }),
                "r" => self.session.edit_params(|e| e.reset()),
                "m" => {
                    if self.session.next_mesh() {
                        self.reload()?;
                    }
                }
                "e" => {
                    if self.session.next_env() {
                        self.reload()?;
                    }
                }
                "p" => {
                    if self.session.next_probe() {
                        self.reload()?;
                    }
                }
                "h" => {
                    if self.session.next_heatmap() {
                        self.reload()?;
                    }
                }
                _ => return Ok(false),
            },
            _ => return Ok(false),
        }
        Ok(true)
    }

    fn window_event(
        &mut self,
        event_loop: &ActiveEventLoop,
        event: WindowEvent,
    ) -> Result<(), ViewError> {
        let changed = match event {
            WindowEvent::CloseRequested => {
                event_loop.exit();
                false
            }
            WindowEvent::RedrawRequested => {
                self.redraw()?;
                false
            }
            WindowEvent::Resized(size) => {
                if let Some((_, surface)) = &mut self.window {
                    surface.resize(self.session.renderer(), size.width, size.height)?;
                }
                true
            }
            WindowEvent::ModifiersChanged(m) => {
                self.shift = m.state().shift_key();
                false
            }
            WindowEvent::MouseInput {
                state,
                button: MouseButton::Left,
                ..
            } => {
                self.drag = (state == ElementState::Pressed).then_some(self.cursor);
                false
            }
            WindowEvent::CursorMoved { position, .. } => {
                self.cursor = position;
                match &mut self.drag {
                    Some(from) => {
                        self.session
                            .orbit
                            .drag(position.x - from.x, position.y - from.y);
                        *from = position;
                        true
                    }
                    // With a probe on, the value under the cursor is read back and shown.
                    None => match &mut self.window {
                        Some((_, surface)) => {
                            let (x, y) = (position.x.max(0.0) as u32, position.y.max(0.0) as u32);
                            self.session.read_probe(surface, x, y)?
                        }
                        None => false,
                    },
                }
            }
            WindowEvent::MouseWheel { delta, .. } => {
                let lines = match delta {
                    MouseScrollDelta::LineDelta(_, y) => y,
                    MouseScrollDelta::PixelDelta(p) => p.y as f32 / 40.0,
                };
                self.session.orbit.zoom(lines);
                true
            }
            WindowEvent::KeyboardInput {
                event:
                    KeyEvent {
                        logical_key,
                        state: ElementState::Pressed,
                        ..
                    },
                // winit replays keys held while the window gains focus; they were handled.
                is_synthetic: false,
                ..
            } => {
                let changed = self.key(event_loop, &logical_key)?;
                self.screenshot_due |= changed;
                changed
            }
            _ => false,
        };
        if changed {
            self.request_redraw();
        }
        Ok(())
    }
}

impl ApplicationHandler<UserEvent> for App {
    fn resumed(&mut self, event_loop: &ActiveEventLoop) {
        if self.window.is_some() {
            return;
        }
        let (width, height) = self.size;
        let attributes = Window::default_attributes()
            .with_title(self.title.as_str())
            .with_inner_size(PhysicalSize::new(width, height));
        let opened = event_loop
            .create_window(attributes)
            .map_err(ViewError::from)
            .and_then(|window| {
                let window = Arc::new(window);
                let size = window.inner_size();
                let surface = WindowSurface::new(
                    self.session.renderer(),
                    window.clone(),
                    size.width,
                    size.height,
                )?;
                Ok((window, surface))
            });
        match opened {
            Ok(w) => {
                self.window = Some(w);
                if let Err(e) = self.reload() {
                    self.fail(event_loop, e);
                }
            }
            Err(e) => self.fail(event_loop, e),
        }
    }

    fn user_event(&mut self, _: &ActiveEventLoop, event: UserEvent) {
        match event {
            UserEvent::FilesChanged => self.debounce.change(Instant::now()),
        }
    }

    fn window_event(&mut self, event_loop: &ActiveEventLoop, _: WindowId, event: WindowEvent) {
        if let Err(e) = App::window_event(self, event_loop, event) {
            self.fail(event_loop, e);
        }
    }

    fn about_to_wait(&mut self, event_loop: &ActiveEventLoop) {
        if self.debounce.take_due(Instant::now())
            && let Err(e) = self.reload()
        {
            self.fail(event_loop, e);
        }
        event_loop.set_control_flow(match self.debounce.deadline() {
            Some(deadline) => ControlFlow::WaitUntil(deadline),
            None => ControlFlow::Wait,
        });
    }
}
