//! What the browser tests (`webgl2`, `three`) share: headless Chromium (ANGLE on SwiftShader)
//! loading a page and reporting its `<pre id="out">`, the harness quad and its mesh as JSON,
//! and the pixel comparison with the wgpu (lavapipe) render.

use super::{run_ok, tool};
use glam::{Vec2, Vec3, Vec4};
use shadeloom_assets::MeshData;
use shadeloom_wgpu::frame::Light;
use shadeloom_wgpu::harness::{Affine, HarnessScene};

/// Every image is `SIZE` x `SIZE`.
pub const SIZE: u32 = 48;
/// Every channel within 3/255: 8-bit quantization plus two software rasterizers' float
/// differences.
pub const TOLERANCE: f32 = 3.0 / 255.0;

/// How closely one material must match where every channel within [`TOLERANCE`] cannot hold
/// for a reason outside the host (measured on ANGLE/SwiftShader vs lavapipe, 48 x 48).
pub struct Exception {
    pub material: &'static str,
    /// Both renders get level 0 only: the implicit level of detail differs between the drivers.
    pub level_zero_only: bool,
    /// Pixels allowed over [`TOLERANCE`], and the bound on those.
    pub pixels_over: usize,
    pub bound: f32,
    pub reason: &'static str,
}

/// The GPU-vs-CPU harness's quad with inputs that vary across the screen: normals, occlusion,
/// colours and uvs (so a flipped picture differs), counter-clockwise on screen.
pub fn harness_scene() -> HarnessScene {
    let mut scene = HarnessScene::new(SIZE, SIZE);
    scene.normal = Affine {
        origin: Vec3::Z,
        dx: Vec3::X * 0.9,
        dy: Vec3::Y * 1.3,
    };
    scene.occlusion = Affine {
        origin: 0.6,
        dx: 0.3,
        dy: -0.35,
    };
    scene.color = Affine {
        origin: Vec4::new(0.5, 0.5, 0.5, 1.0),
        dx: Vec4::new(0.4, 0.0, 0.0, 0.0),
        dy: Vec4::new(0.0, 0.4, 0.0, 0.0),
    };
    scene.uv0 = Affine {
        origin: Vec2::splat(0.5),
        dx: Vec2::new(0.5, 0.0),
        dy: Vec2::new(0.0, -0.5),
    };
    scene.lights = vec![Light::directional(Vec3::new(0.4, 0.6, 1.0), Vec3::ONE)];
    scene
}

fn arrays<const N: usize>(v: &Option<Vec<[f32; N]>>) -> serde_json::Value {
    let rows: Vec<Vec<f32>> = v.iter().flatten().map(|a| a.to_vec()).collect();
    serde_json::json!(rows)
}

/// The mesh's attributes by shadeloom's attribute name, and its indices.
pub fn mesh_json(mesh: &MeshData) -> serde_json::Value {
    serde_json::json!({
        "Position": mesh.positions,
        "Normal": arrays(&mesh.normals),
        "Tangent": arrays(&mesh.tangents),
        "Uv0": arrays(&mesh.uv0),
        "Uv1": arrays(&mesh.uv1),
        "Color": arrays(&mesh.colors),
        "Occlusion": mesh.occlusion.clone().unwrap_or_default().iter().map(|x| [*x]).collect::<Vec<_>>(),
        "indices": mesh.indices,
    })
}

/// Chromium is installed (with CI=true its absence fails the test).
pub fn have_chromium() -> bool {
    tool("chromium", "chromium").is_some()
}

/// Loads `page` in headless Chromium and returns the text of its `<pre id="out">`.
pub fn chromium(page: &std::path::Path, extra_args: &[&str]) -> String {
    let mut cmd = tool("chromium", "chromium").expect("checked before");
    cmd.args([
        "--headless=new",
        "--no-sandbox",
        "--use-angle=swiftshader",
        "--enable-unsafe-swiftshader",
        "--disable-gpu-sandbox",
        "--no-first-run",
        "--dump-dom",
    ])
    .args(extra_args)
    .arg(format!("file://{}", page.display()));
    let dom = run_ok(cmd, "chromium --dump-dom");
    let start = dom.find("<pre id=\"out\">").expect("the page's output") + 14;
    let end = dom[start..].find("</pre>").expect("the output's end") + start;
    dom[start..end].to_string()
}

/// The page's report, hex RGBA8 with the top row first, as bytes; `name` for the message.
pub fn pixels(name: &str, out: &str) -> Vec<u8> {
    assert!(
        !out.starts_with("ERROR") && out.len() == (SIZE * SIZE * 8) as usize,
        "{name}: {out}"
    );
    (0..out.len() / 2)
        .map(|i| u8::from_str_radix(&out[2 * i..2 * i + 2], 16).unwrap())
        .collect()
}

/// How far the browser's picture is from the wgpu one.
pub struct Difference {
    /// The largest channel difference and its pixel.
    pub worst: f32,
    pub at: (u32, u32),
    /// Pixels with a channel over [`TOLERANCE`].
    pub over: usize,
}

impl Difference {
    /// `expected` (wgpu, values in [0, 1] after clamping) against the browser's RGBA8 bytes.
    pub fn between(expected: impl Fn(u32, u32, usize) -> f32, browser: &[u8]) -> Self {
        let mut d = Difference {
            worst: 0.0,
            at: (0, 0),
            over: 0,
        };
        for y in 0..SIZE {
            for x in 0..SIZE {
                let mut pixel_worst = 0.0f32;
                for c in 0..4 {
                    let want = expected(x, y, c).clamp(0.0, 1.0);
                    let got = f32::from(browser[((y * SIZE + x) * 4) as usize + c]) / 255.0;
                    let diff = (want - got).abs();
                    pixel_worst = pixel_worst.max(diff);
                    if diff > d.worst {
                        d.worst = diff;
                        d.at = (x, y);
                    }
                }
                d.over += usize::from(pixel_worst > TOLERANCE);
            }
        }
        d
    }

    /// One line for the test's output.
    pub fn report(&self, name: &str) -> String {
        format!(
            "{name}: largest channel difference {:.4} ({:.2}/255) at {:?}; {} of {} pixels over the tolerance",
            self.worst,
            self.worst * 255.0,
            self.at,
            self.over,
            SIZE * SIZE
        )
    }

    /// Within [`TOLERANCE`] everywhere, or within `exception`'s allowance (printed).
    pub fn check(&self, name: &str, exception: Option<&Exception>) -> Result<(), String> {
        let (pixels_over, bound) = exception.map_or((0, TOLERANCE), |e| (e.pixels_over, e.bound));
        if let Some(e) = exception {
            println!(
                "  {name}: checked with {pixels_over} pixels allowed over {:.0}/255 (bound {:.0}/255){}: {}",
                TOLERANCE * 255.0,
                bound * 255.0,
                if e.level_zero_only {
                    ", textures at level 0 only"
                } else {
                    ""
                },
                e.reason
            );
        }
        if self.worst > bound || self.over > pixels_over {
            return Err(format!(
                "{name}: differs from wgpu by {} at pixel {:?}, {} pixels over {TOLERANCE} \
                 (allowed: {pixels_over}, bound {bound})",
                self.worst, self.at, self.over
            ));
        }
        Ok(())
    }
}

/// The verdicts of one browser test: every case is checked before any failure is reported.
#[derive(Default)]
pub struct Tally {
    rendered: usize,
    textured: usize,
    controls: usize,
    failures: Vec<String>,
}

impl Tally {
    /// `d` checked as [`Difference::check`] does; a failure names `host` and the `page` to open.
    pub fn check(
        &mut self,
        host: &str,
        name: &str,
        d: &Difference,
        exception: Option<&Exception>,
        textured: bool,
        page: &std::path::Path,
    ) {
        match d.check(name, exception) {
            Ok(()) => {
                self.rendered += 1;
                self.textured += usize::from(textured);
            }
            Err(e) => self
                .failures
                .push(format!("{host}: {e}; page: {}", page.display())),
        }
    }

    /// A control (a case with one convention deliberately broken): it must not match, or the
    /// comparison cannot see that convention.
    pub fn control(&mut self, name: &str, d: &Difference) {
        self.controls += 1;
        if d.worst <= TOLERANCE {
            self.failures.push(format!(
                "{name}: the broken convention still matches ({}); the comparison cannot see it",
                d.worst
            ));
        }
    }

    /// How many controls were checked.
    pub fn controls(&self) -> usize {
        self.controls
    }

    pub fn fail(&mut self, message: String) {
        self.failures.push(message);
    }

    /// Panics with every failure, or when fewer than `rendered` cases (`textured` of them with
    /// textures) matched.
    pub fn finish(self, rendered: usize, textured: usize) {
        assert!(self.failures.is_empty(), "{}", self.failures.join("\n"));
        assert!(
            self.rendered >= rendered,
            "only {} cases rendered",
            self.rendered
        );
        assert!(
            self.textured >= textured,
            "only {} textured materials rendered",
            self.textured
        );
    }
}
