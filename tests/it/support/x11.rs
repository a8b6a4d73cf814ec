//! An X display of our own (Xvfb), synthetic input on it (`xdotool`) and its screen as an
//! image (`xwd`), for the tests that drive the desktop app as a user would. `scripts/test`
//! installs the Debian packages xvfb, xdotool and x11-apps.
#![allow(dead_code)]

use std::io::{BufRead, BufReader};
use std::process::{Child, Command, Stdio};

/// A 1280×800 Xvfb server, killed on drop.
pub struct Display {
    pub name: String,
    server: Child,
}

impl Display {
    /// Starts a server on the first free display from a number of this process's own, so
    /// tests in parallel (and `xvfb-run -a`, which counts up from 99) do not meet.
    pub fn start() -> Display {
        let first = 300 + std::process::id() % 600;
        for n in first..first + 50 {
            if std::path::Path::new(&format!("/tmp/.X{n}-lock")).exists() {
                continue;
            }
            let mut server = Command::new("Xvfb")
                .args([format!(":{n}").as_str(), "-displayfd", "1", "-screen", "0", "1280x800x24", "-nolisten", "tcp"])
                .stdout(Stdio::piped())
                .stderr(Stdio::null())
                .spawn()
                .expect("Xvfb is installed (scripts/test installs the Debian package xvfb)");
            // Xvfb writes the display's number once it accepts clients; nothing if it failed.
            let mut ready = String::new();
            BufReader::new(server.stdout.take().unwrap()).read_line(&mut ready).ok();
            if ready.trim() == n.to_string() {
                return Display { name: format!(":{n}"), server };
            }
            server.kill().ok();
            server.wait().ok();
        }
        panic!("no free X display from :{first}");
    }

    /// A command run against this display.
    pub fn command(&self, program: &str) -> Command {
        let mut c = Command::new(program);
        c.env("DISPLAY", &self.name).env_remove("WAYLAND_DISPLAY");
        c
    }

    /// Runs `xdotool ARGS`.
    pub fn xdotool(&self, args: &[&str]) {
        let out = self.command("xdotool").args(args).output().expect("xdotool is installed (scripts/test installs it)");
        assert!(out.status.success(), "xdotool {args:?}: {}", String::from_utf8_lossy(&out.stderr));
    }

    /// A left click at window pixel (`x`, `y`) (the app's window fills the screen at 0, 0).
    pub fn click(&self, x: f32, y: f32) {
        self.xdotool(&["mousemove", &format!("{x:.0}"), &format!("{y:.0}"), "click", "1"]);
    }

    /// The whole screen now.
    pub fn grab(&self) -> image::RgbImage {
        let out = self.command("xwd").args(["-root", "-silent"]).output().expect("xwd is installed (Debian package x11-apps)");
        assert!(out.status.success(), "xwd: {}", String::from_utf8_lossy(&out.stderr));
        decode_xwd(&out.stdout)
    }
}

impl Drop for Display {
    fn drop(&mut self) {
        self.server.kill().ok();
        self.server.wait().ok();
    }
}

/// An X Window Dump (XWD version 7, a TrueColor ZPixmap of 24 or 32 bits per pixel, as xwd
/// writes Xvfb's screen) as an RGB image.
pub fn decode_xwd(bytes: &[u8]) -> image::RgbImage {
    let field = |i: usize| u32::from_be_bytes(bytes[4 * i..4 * i + 4].try_into().unwrap());
    let (header, version, format) = (field(0) as usize, field(1), field(2));
    assert_eq!((version, format), (7, 2), "an XWD v7 ZPixmap");
    let (width, height, lsb_first) = (field(4), field(5), field(7) == 0);
    let (bits, line) = (field(11) as usize, field(12) as usize);
    let masks = [field(14), field(15), field(16)];
    let colours = field(19) as usize;
    assert!(bits == 32 || bits == 24, "{bits} bits per pixel");
    let pixels = &bytes[header + 12 * colours..];
    let bytes_per_pixel = bits / 8;
    image::RgbImage::from_fn(width, height, |x, y| {
        let at = y as usize * line + x as usize * bytes_per_pixel;
        let mut raw = [0u8; 4];
        raw[..bytes_per_pixel].copy_from_slice(&pixels[at..at + bytes_per_pixel]);
        let v = if lsb_first { u32::from_le_bytes(raw) } else { u32::from_be_bytes(raw) >> (32 - bits) };
        image::Rgb(masks.map(|m| ((v & m) >> m.trailing_zeros()) as u8))
    })
}

/// Pixels of `img` within columns `x0..x1` and rows `y0..y1` equal to `rgb` (within a small
/// tolerance: anti-aliasing at the edges of shapes).
pub fn count(img: &image::RgbImage, (x0, x1): (u32, u32), (y0, y1): (u32, u32), rgb: [u8; 3]) -> usize {
    img.enumerate_pixels()
        .filter(|(x, y, p)| (x0..x1).contains(x) && (y0..y1).contains(y) && p.0.iter().zip(rgb).all(|(&a, b)| a.abs_diff(b) <= 6))
        .count()
}
