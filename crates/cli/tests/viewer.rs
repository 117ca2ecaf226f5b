//! `shadeloom view` as a person uses it, under Xvfb: start it on an example material, look at
//! the window, then edit the file on disk (a burst of saves changing a parameter, a syntax
//! error, a fix that reads a texture, a new texture) and look again after each; then type keys
//! into the window (a parameter step, a mesh switch).
//!
//! The viewer's `--screenshot-dir` writes the picture it gives the window after each reload;
//! `xwd` grabs the window itself from the X server once, to show the two agree. The overlay
//! text is read back from the pixels with the `font8x8` glyphs on the viewer's text grid.
//!
//! Needs `Xvfb`, `xwd`, `xdotool` (Debian `xvfb`, `x11-apps`, `xdotool`) and a wgpu adapter (lavapipe); without them
//! the test is skipped, but with `CI=true` it fails.

use image::RgbaImage;
use std::io::{BufRead, BufReader, Read};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::sync::mpsc::{Receiver, channel};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

/// The viewer's text grid (crates/cli/src/view/overlay.rs): column c at MARGIN + 8 c, row r
/// at MARGIN + LINE_HEIGHT r.
const MARGIN: u32 = 6;
const LINE_HEIGHT: u32 = 10;
const SIZE: (u32, u32) = (480, 360);
const STARTUP: Duration = Duration::from_secs(90);
const RELOAD: Duration = Duration::from_secs(30);

fn ci() -> bool {
    std::env::var("CI").is_ok_and(|v| v == "true")
}

/// Skips (or, under CI, fails) when a tool the test needs is missing.
fn require(found: bool, what: &str) -> bool {
    if !found {
        assert!(!ci(), "CI=true but {what} is not available");
        eprintln!("skipping the viewer test: {what} is not available");
    }
    found
}

fn tool_exists(name: &str) -> bool {
    std::env::var_os("PATH")
        .is_some_and(|paths| std::env::split_paths(&paths).any(|dir| dir.join(name).is_file()))
}

/// Child processes killed (by their own handle) when the test ends, passing or not.
struct Children(Vec<Child>);

impl Drop for Children {
    fn drop(&mut self) {
        for child in self.0.iter_mut().rev() {
            let _ = child.kill();
            let _ = child.wait();
        }
    }
}

/// Lines of a child's pipe, read on a thread.
fn lines(pipe: impl Read + Send + 'static) -> Receiver<String> {
    let (tx, rx) = channel();
    std::thread::spawn(move || {
        for line in BufReader::new(pipe).lines() {
            let Ok(line) = line else { break };
            if tx.send(line).is_err() {
                break;
            }
        }
    });
    rx
}

/// Starts Xvfb on a display number it picks itself (`-displayfd`), returns `:N`.
fn start_xvfb(children: &mut Children) -> String {
    let mut xvfb = Command::new("Xvfb")
        .args([
            "-displayfd",
            "1",
            "-screen",
            "0",
            "640x480x24",
            "-nolisten",
            "tcp",
        ])
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        .spawn()
        .expect("starting Xvfb");
    let out = lines(xvfb.stdout.take().expect("Xvfb stdout"));
    children.0.push(xvfb);
    let number = out
        .recv_timeout(Duration::from_secs(30))
        .expect("Xvfb did not report its display within 30 s");
    format!(":{}", number.trim())
}

/// The viewer's stdout, remembered, with waits for a line.
struct Viewer {
    stdout: Receiver<String>,
    seen: Vec<String>,
    stderr: Arc<Mutex<String>>,
}

impl Viewer {
    /// Waits for the next `screenshot N PATH` line and checks its number.
    fn screenshot(&mut self, number: u32, within: Duration, dir: &Path) -> RgbaImage {
        let deadline = Instant::now() + within;
        loop {
            let left = deadline.saturating_duration_since(Instant::now());
            let line = self.stdout.recv_timeout(left).unwrap_or_else(|_| {
                panic!(
                    "no screenshot {number} within {within:?}; stdout: {:#?}\nstderr: {}",
                    self.seen,
                    self.stderr()
                )
            });
            self.seen.push(line.clone());
            if let Some(rest) = line.strip_prefix("screenshot ") {
                let (n, path) = rest.split_once(' ').expect("screenshot N PATH");
                assert_eq!(
                    n.parse::<u32>().ok(),
                    Some(number),
                    "expected screenshot {number}, got `{line}` (one reload per burst of saves); stdout: {:#?}",
                    self.seen
                );
                return image::open(dir.join(path))
                    .expect("reading the screenshot")
                    .to_rgba8();
            }
        }
    }

    fn saw(&self, line: &str) -> bool {
        self.seen.iter().any(|l| l.starts_with(line))
    }

    fn stderr(&self) -> String {
        self.stderr.lock().map(|s| s.clone()).unwrap_or_default()
    }
}

/// The text on each grid row of a screenshot, with the color of its first inked pixel; a cell
/// that is no glyph reads as `\u{fffd}`.
fn read_rows(image: &RgbaImage) -> Vec<(String, [u8; 3])> {
    use font8x8::UnicodeFonts;
    let glyphs: Vec<(char, [u8; 8])> = (' '..='~')
        .filter_map(|c| font8x8::BASIC_FONTS.get(c).map(|g| (c, g)))
        .collect();
    let rows = (image.height() - 2 * MARGIN) / LINE_HEIGHT;
    let columns = (image.width() - 2 * MARGIN) / 8;
    (0..rows)
        .map(|r| {
            let y0 = MARGIN + r * LINE_HEIGHT;
            let mut color = None;
            let text: String = (0..columns)
                .map(|c| {
                    let x0 = MARGIN + c * 8;
                    let mut cell = [0u8; 8];
                    for (dy, bits) in cell.iter_mut().enumerate() {
                        for dx in 0..8 {
                            let p = image.get_pixel(x0 + dx, y0 + dy as u32).0;
                            if p[..3].iter().any(|&v| v > 128) {
                                *bits |= 1 << dx;
                                color.get_or_insert([p[0], p[1], p[2]]);
                            }
                        }
                    }
                    glyphs
                        .iter()
                        .find(|(_, g)| *g == cell)
                        .map_or('\u{fffd}', |(c, _)| *c)
                })
                .collect();
            (text.trim_end().to_string(), color.unwrap_or([0, 0, 0]))
        })
        .collect()
}

/// All text in rows of reddish color (the viewer's errors), rows joined as they were wrapped.
fn red_text(image: &RgbaImage) -> String {
    read_rows(image)
        .into_iter()
        .filter(|(_, [r, g, b])| *r > 200 && *g < 150 && *b < 150)
        .map(|(t, _)| t)
        .collect()
}

fn all_text(image: &RgbaImage) -> String {
    read_rows(image)
        .into_iter()
        .map(|(t, _)| t)
        .collect::<Vec<_>>()
        .join("\n")
}

/// The band between the status panel and the error panel, where only the model is drawn.
fn model_band(image: &RgbaImage) -> RgbaImage {
    let (w, h) = image.dimensions();
    image::imageops::crop_imm(image, 0, h / 4, w, h * 9 / 10 - h / 4).to_image()
}

/// Mean linear-ish color of the window's central 40 x 40 pixels (the sphere's middle).
fn centre(image: &RgbaImage) -> [f32; 3] {
    let (cx, cy) = (image.width() / 2, image.height() / 2 + 20);
    let mut sum = [0.0f32; 3];
    for y in cy - 20..cy + 20 {
        for x in cx - 20..cx + 20 {
            let p = image.get_pixel(x, y).0;
            for c in 0..3 {
                sum[c] += f32::from(p[c]) / 255.0 / 1600.0;
            }
        }
    }
    sum
}

/// The window named `title` as the X server has it (`xwd`, ZPixmap, 24/32 bits per pixel).
fn grab_window(display: &str, title: &str) -> Option<RgbaImage> {
    let out = Command::new("xwd")
        .args(["-display", display, "-name", title, "-silent"])
        .output()
        .ok()
        .filter(|o| o.status.success())?;
    let d = out.stdout;
    let word = |i: usize| -> Option<u32> {
        Some(u32::from_be_bytes(
            d.get(4 * i..4 * i + 4)?.try_into().ok()?,
        ))
    };
    let (header_size, width, height) = (word(0)? as usize, word(4)?, word(5)?);
    let (byte_order, bits_per_pixel, bytes_per_line) = (word(7)?, word(11)?, word(12)? as usize);
    let masks = [word(14)?, word(15)?, word(16)?];
    let ncolors = word(19)? as usize;
    if bits_per_pixel != 32 {
        return None;
    }
    let pixels = d.get(header_size + 12 * ncolors..)?;
    let mut image = RgbaImage::new(width, height);
    for (x, y, p) in image.enumerate_pixels_mut() {
        let at = y as usize * bytes_per_line + x as usize * 4;
        let bytes: [u8; 4] = pixels.get(at..at + 4)?.try_into().ok()?;
        let v = if byte_order == 0 {
            u32::from_le_bytes(bytes)
        } else {
            u32::from_be_bytes(bytes)
        };
        let channel = |mask: u32| ((v & mask) >> mask.trailing_zeros()) as u8;
        *p = image::Rgba([channel(masks[0]), channel(masks[1]), channel(masks[2]), 255]);
    }
    Some(image)
}

fn solid_png(path: &Path, rgb: [u8; 3]) {
    let tmp = path.with_extension("tmp.png");
    RgbaImage::from_pixel(4, 4, image::Rgba([rgb[0], rgb[1], rgb[2], 255]))
        .save(&tmp)
        .expect("writing the texture");
    // A save the way editors do it: a new file renamed over the old one.
    std::fs::rename(&tmp, path).expect("replacing the texture");
}

#[test]
fn viewer_reloads_edits_shows_errors_and_keeps_the_last_good_material() {
    if !require(tool_exists("Xvfb"), "Xvfb (Debian package xvfb)")
        || !require(tool_exists("xwd"), "xwd (Debian package x11-apps)")
        || !require(tool_exists("xdotool"), "xdotool (Debian package xdotool)")
        || shadeloom_wgpu::test_renderer().is_none()
    {
        return;
    }
    let dir =
        PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(format!("viewer-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let example =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/materials/hemisphere.ron");
    let original = std::fs::read_to_string(&example).unwrap();
    let grey = "default: [0.8, 0.8, 0.8]";
    assert!(
        original.contains(grey),
        "the example changed; update the test"
    );
    let material = dir.join("material.ron");
    std::fs::write(&material, &original).unwrap();

    let mut children = Children(Vec::new());
    let display = start_xvfb(&mut children);
    let mut child = Command::new(env!("CARGO_BIN_EXE_shadeloom"))
        .args([
            "view",
            "material.ron",
            "--size",
            "480x360",
            "--screenshot-dir",
            "shots",
        ])
        .current_dir(&dir)
        .env("DISPLAY", &display)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("starting shadeloom view");
    let stdout = lines(child.stdout.take().unwrap());
    let stderr = Arc::new(Mutex::new(String::new()));
    let sink = stderr.clone();
    let err_lines = lines(child.stderr.take().unwrap());
    std::thread::spawn(move || {
        for line in err_lines {
            if let Ok(mut s) = sink.lock() {
                s.push_str(&line);
                s.push('\n');
            }
        }
    });
    children.0.push(child);
    let mut viewer = Viewer {
        stdout,
        seen: Vec::new(),
        stderr,
    };

    // 1. The example as it is: a grey sphere, the status row, the parameters.
    let first = viewer.screenshot(0, STARTUP, &dir);
    assert_eq!(first.dimensions(), SIZE);
    assert!(viewer.saw("reload 0 ok"), "{:#?}", viewer.seen);
    let text = all_text(&first);
    assert!(
        text.contains("material.ron `hemisphere`  reload 0 ok"),
        "{text}"
    );
    assert!(text.contains("albedo.value = 0.800 0.800 0.800"), "{text}");
    assert!(red_text(&first).is_empty(), "{text}");
    let [r, g, b] = centre(&first);
    assert!(
        r > 0.2 && (r - g).abs() < 0.1 && b >= g,
        "grey-blue sphere, got {r} {g} {b}"
    );

    // The window on the X server shows that picture (polled: presentation is asynchronous).
    let title = "shadeloom view - material.ron";
    let deadline = Instant::now() + Duration::from_secs(20);
    loop {
        let grabbed = grab_window(&display, title);
        if grabbed.as_ref() == Some(&first) {
            break;
        }
        assert!(
            Instant::now() < deadline,
            "the X window never showed the viewer's screenshot (grabbed {:?})",
            grabbed.map(|g| g.dimensions())
        );
        std::thread::sleep(Duration::from_millis(100));
    }

    // 2. A parameter change, saved five times in a burst (the last save is the red one):
    //    one reload, of the final bytes.
    let red = original.replace(grey, "default: [0.9, 0.1, 0.1]");
    for value in ["0.1", "0.2", "0.3", "0.4"] {
        let partial = original.replace(grey, &format!("default: [{value}, {value}, {value}]"));
        std::fs::write(&material, partial).unwrap();
    }
    std::fs::write(&material, &red).unwrap();
    let second = viewer.screenshot(1, RELOAD, &dir);
    assert!(viewer.saw("reload 1 ok"), "{:#?}", viewer.seen);
    let text = all_text(&second);
    assert!(text.contains("albedo.value = 0.900 0.100 0.100"), "{text}");
    let [r, g, b] = centre(&second);
    assert!(r > 2.0 * g && r > 2.0 * b, "red sphere, got {r} {g} {b}");
    assert!(
        model_band(&first) != model_band(&second),
        "the parameter change must show"
    );

    // 3. A syntax error (a missing comma): the red sphere stays, the located error is shown
    //    in the window and printed on stderr.
    let broken = red.replace("(type: \"vec3\", default", "(type: \"vec3\" default");
    let (line, column) = broken
        .lines()
        .enumerate()
        .find_map(|(i, l)| {
            l.find("\"vec3\" default")
                .map(|c| (i + 1, l[..c].chars().count() + 8))
        })
        .unwrap();
    let location = format!("material.ron:{line}:{column}: syntax error");
    std::fs::write(&material, &broken).unwrap();
    let third = viewer.screenshot(2, RELOAD, &dir);
    assert!(
        viewer.saw(&format!("reload 2 failed: {location}")),
        "{:#?}",
        viewer.seen
    );
    assert!(
        red_text(&third).starts_with(&location),
        "error rows: {:?}\n{}",
        red_text(&third),
        all_text(&third)
    );
    assert!(all_text(&third).contains("reload 2 FAILED"));
    assert!(
        viewer.stderr().contains(&location),
        "stderr: {}",
        viewer.stderr()
    );
    // Compared without printing: a failure would dump every pixel.
    assert!(
        model_band(&second) == model_band(&third),
        "the last good material must stay on screen"
    );

    // 4. The fix, now reading its colour from a texture file: the error goes, the sphere is
    //    blue.
    let texture = dir.join("tint.png");
    solid_png(&texture, [20, 40, 230]);
    let textured = original
        .replace(
            "    nodes: {\n",
            "    textures: { \"tint_map\": (source: \"tint.png\", color_space: \"srgb\") },\n    nodes: {\n        \"tint\": (kind: \"texture-sample\", inputs: { \"texture\": \"tint_map\" }),\n",
        )
        .replace("\"a\": \"albedo\"", "\"a\": (\"tint\", \"rgb\")");
    assert_ne!(textured, original, "the example changed; update the test");
    std::fs::write(&material, &textured).unwrap();
    let fourth = viewer.screenshot(3, RELOAD, &dir);
    assert!(
        viewer.saw("reload 3 ok"),
        "{:#?}\n{}",
        viewer.seen,
        viewer.stderr()
    );
    assert!(red_text(&fourth).is_empty(), "{}", all_text(&fourth));
    let [r, g, b] = centre(&fourth);
    assert!(b > 2.0 * r && b > g, "blue sphere, got {r} {g} {b}");

    // 5. The texture file changes on disk (replaced by rename): reloaded, now green.
    solid_png(&texture, [30, 220, 40]);
    let fifth = viewer.screenshot(4, RELOAD, &dir);
    assert!(viewer.saw("reload 4 ok"), "{:#?}", viewer.seen);
    let [r, g, b] = centre(&fifth);
    assert!(g > 2.0 * r && g > 2.0 * b, "green sphere, got {r} {g} {b}");

    // 6. Keys, typed through the X server: Right steps the selected parameter (all its
    //    components by 5 % of their size, at least 0.005), M switches to the next mesh (the
    //    cube) and recompiles.
    let selected = |image: &RgbaImage| {
        read_rows(image)
            .into_iter()
            .find_map(|(t, _)| t.strip_prefix("> ").map(str::to_string))
            .unwrap_or_else(|| panic!("no selected parameter in\n{}", all_text(image)))
    };
    let before = selected(&fifth);
    let (name, values) = before.split_once(" = ").unwrap();
    let stepped: Vec<String> = values
        .split(' ')
        .map(|v| {
            let v = v.parse::<f32>().unwrap();
            format!("{:.3}", v + 0.05 * v.abs().max(0.1))
        })
        .collect();
    type_key(&display, title, "Right");
    let sixth = viewer.screenshot(5, RELOAD, &dir);
    assert_eq!(
        selected(&sixth),
        format!("{name} = {}", stepped.join(" ")),
        "{}",
        viewer.stderr()
    );
    assert!(
        model_band(&fifth) != model_band(&sixth),
        "the edit must show"
    );
    type_key(&display, title, "m");
    let seventh = viewer.screenshot(6, RELOAD, &dir);
    assert!(viewer.saw("reload 5 ok"), "{:#?}", viewer.seen);
    assert!(
        all_text(&seventh).contains("[M] mesh cube"),
        "{}",
        all_text(&seventh)
    );

    // 7. P probes the first live node: its output's picture replaces the material, the legend
    //    is in the status rows, and the value under the cursor is read back and printed.
    type_key(&display, title, "p");
    let eighth = viewer.screenshot(7, RELOAD, &dir);
    assert!(
        viewer.saw("reload 6 ok"),
        "{:#?}\n{}",
        viewer.seen,
        viewer.stderr()
    );
    assert!(viewer.saw("probe: "), "{:#?}", viewer.seen);
    let text = all_text(&eighth);
    assert!(text.contains("[P] probe: "), "{text}");
    assert!(
        model_band(&seventh) != model_band(&eighth),
        "the probe must show"
    );
    move_cursor(&display, title, SIZE.0 / 2, SIZE.1 / 2);
    let deadline = Instant::now() + RELOAD;
    while !viewer
        .seen
        .iter()
        .any(|l| l.starts_with("probe ") && l.contains(" at ("))
    {
        let left = deadline.saturating_duration_since(Instant::now());
        match viewer.stdout.recv_timeout(left) {
            Ok(line) => viewer.seen.push(line),
            Err(_) => panic!("no probe readout; stdout: {:#?}", viewer.seen),
        }
    }

    // 8. H replaces the probe with the first heatmap (texture lookups per pixel): its legend,
    //    with the range found, is in the status rows and the picture changes.
    type_key(&display, title, "h");
    let ninth = viewer.screenshot(8, RELOAD, &dir);
    assert!(
        viewer.saw("reload 7 ok"),
        "{:#?}\n{}",
        viewer.seen,
        viewer.stderr()
    );
    assert!(viewer.saw("heatmap samples: "), "{:#?}", viewer.seen);
    let text = all_text(&ninth);
    assert!(text.contains("[H] heatmap samples: "), "{text}");
    assert!(
        model_band(&eighth) != model_band(&ninth),
        "the heatmap must show"
    );

    drop(children);
    let _ = std::fs::remove_dir_all(&dir);
}

/// The X window id of the window titled `title`.
fn window_id(display: &str, title: &str) -> String {
    let found = Command::new("xdotool")
        .args(["search", "--name", title])
        .env("DISPLAY", display)
        .output()
        .expect("running xdotool");
    String::from_utf8_lossy(&found.stdout)
        .lines()
        .next()
        .map(str::to_string)
        .unwrap_or_else(|| panic!("xdotool finds no window `{title}`"))
}

/// Moves the pointer to window pixel (`x`, `y`) with XTEST.
fn move_cursor(display: &str, title: &str, x: u32, y: u32) {
    let window = window_id(display, title);
    let (x, y) = (x.to_string(), y.to_string());
    let status = Command::new("xdotool")
        .args(["mousemove", "--window", &window, &x, &y])
        .env("DISPLAY", display)
        .status()
        .expect("running xdotool");
    assert!(status.success(), "xdotool mousemove failed");
}

/// Focuses the window and types `key` with XTEST (as a keyboard would).
fn type_key(display: &str, title: &str, key: &str) {
    let window = window_id(display, title);
    let status = Command::new("xdotool")
        .args(["windowfocus", "--sync", &window, "key", key])
        .env("DISPLAY", display)
        .status()
        .expect("running xdotool");
    assert!(status.success(), "xdotool key {key} failed");
}
