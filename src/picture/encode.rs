//! Frames to a file: an animated GIF (the `gif` crate: a frame of at most 256 colours keeps
//! them exactly, which a drawn field always has unless the visit heat map is on) or an
//! animated PNG (APNG, the `png` crate: lossless always), or one frame as a still PNG.

use std::io::Write;
use std::path::Path;

use image::RgbaImage;

use crate::error::{Error, Result};

/// The file a run's frames go to, by its extension.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FrameFormat {
    Gif,
    /// `.png`: an APNG of every frame, or a still of one.
    Png,
}

impl FrameFormat {
    pub fn of_path(path: &Path) -> Result<Self> {
        match path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase).as_deref() {
            Some("gif") => Ok(Self::Gif),
            Some("png" | "apng") => Ok(Self::Png),
            _ => Err(Error::input(format!("{}: an animation is a .gif or a .png (APNG) file", path.display()))),
        }
    }
}

/// The frames of a run, all the same size, and how long each is shown.
#[derive(Debug, Default)]
pub struct Animation {
    pub frames: Vec<RgbaImage>,
    /// Milliseconds per frame.
    pub delay_ms: u16,
}

impl Animation {
    /// Writes the animation to `path` (GIF or APNG by its extension), whole or not at all.
    pub fn write(&self, path: &Path) -> Result<()> {
        let format = FrameFormat::of_path(path)?;
        let first = self.frames.first().ok_or_else(|| Error::input("no frames to write"))?;
        let (w, h) = first.dimensions();
        if w > u16::MAX as u32 || h > u16::MAX as u32 {
            return Err(Error::input(format!("frames of {w}×{h} pixels: at most 65535 a side (lower --scale)")));
        }
        let mut bytes = Vec::new();
        match format {
            FrameFormat::Gif => self.gif(&mut bytes, w as u16, h as u16)?,
            FrameFormat::Png => self.apng(&mut bytes, w, h)?,
        }
        crate::error::write_atomically(path, &bytes)
    }

    fn gif(&self, out: &mut dyn Write, w: u16, h: u16) -> Result<()> {
        let mut encoder = gif::Encoder::new(out, w, h, &[]).map_err(encoding)?;
        encoder.set_repeat(gif::Repeat::Infinite).map_err(encoding)?;
        for img in &self.frames {
            let mut pixels = img.as_raw().clone();
            let mut frame = gif::Frame::from_rgba_speed(w, h, &mut pixels, 10);
            frame.delay = self.delay_ms.div_ceil(10);
            encoder.write_frame(&frame).map_err(encoding)?;
        }
        Ok(())
    }

    fn apng(&self, out: &mut dyn Write, w: u32, h: u32) -> Result<()> {
        let mut encoder = png::Encoder::new(out, w, h);
        encoder.set_color(png::ColorType::Rgba);
        encoder.set_depth(png::BitDepth::Eight);
        if self.frames.len() > 1 {
            encoder.set_animated(self.frames.len() as u32, 0).map_err(encoding)?;
            encoder.set_frame_delay(self.delay_ms, 1000).map_err(encoding)?;
        }
        let mut writer = encoder.write_header().map_err(encoding)?;
        for img in &self.frames {
            writer.write_image_data(img.as_raw()).map_err(encoding)?;
        }
        writer.finish().map_err(encoding)
    }
}

fn encoding(e: impl std::fmt::Display) -> Error {
    Error::internal(format!("encoding the animation: {e}"))
}
