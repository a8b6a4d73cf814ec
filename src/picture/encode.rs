//! Frames to a file as they are drawn: an animated GIF (the `gif` crate: a frame of at most
//! 256 colours keeps them exactly, which a drawn field always has unless the visit heat map
//! is on) or an animated PNG (APNG, the `png` crate: lossless always), or one frame as a still
//! PNG. Each frame is encoded into a temporary file beside the output the moment it is drawn,
//! so memory holds one frame whatever the run's length; the file appears whole at the end, by
//! a rename, or not at all.

use std::fs::File;
use std::io::BufWriter;
use std::path::{Path, PathBuf};

use image::RgbaImage;

use crate::error::{Error, Result, create_temporary};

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

enum Encoder {
    Gif(gif::Encoder<BufWriter<File>>),
    Png(png::Writer<BufWriter<File>>),
}

/// An animation being written: `frames` frames of `width` × `height` pixels, each shown
/// `delay_ms` milliseconds. The APNG format names its frame count before the first frame,
/// so the count is given up front (`usar animate` counts them in a first, undrawn pass of the
/// same seeded run).
pub struct FrameWriter {
    encoder: Option<Encoder>,
    size: (u32, u32),
    frames: u32,
    written: u32,
    delay_ms: u16,
    tmp: PathBuf,
    path: PathBuf,
}

impl FrameWriter {
    pub fn create(path: &Path, frames: u32, (width, height): (u32, u32), delay_ms: u16) -> Result<Self> {
        let format = FrameFormat::of_path(path)?;
        if frames == 0 {
            return Err(Error::input("no frames to write"));
        }
        if width > u16::MAX as u32 || height > u16::MAX as u32 {
            return Err(Error::input(format!("frames of {width}×{height} pixels: at most 65535 a side (lower --scale)")));
        }
        let name = path.file_name().ok_or_else(|| Error::input(format!("{}: not a file path", path.display())))?;
        let (tmp, file) = create_temporary(path, &name.to_string_lossy())?;
        let mut writer = Self { encoder: None, size: (width, height), frames, written: 0, delay_ms, tmp, path: path.to_path_buf() };
        let out = BufWriter::new(file);
        writer.encoder = Some(match format {
            FrameFormat::Gif => {
                let mut encoder = gif::Encoder::new(out, width as u16, height as u16, &[]).map_err(encoding)?;
                encoder.set_repeat(gif::Repeat::Infinite).map_err(encoding)?;
                Encoder::Gif(encoder)
            }
            FrameFormat::Png => {
                let mut encoder = png::Encoder::new(out, width, height);
                encoder.set_color(png::ColorType::Rgba);
                encoder.set_depth(png::BitDepth::Eight);
                if frames > 1 {
                    encoder.set_animated(frames, 0).map_err(encoding)?;
                    encoder.set_frame_delay(delay_ms, 1000).map_err(encoding)?;
                }
                Encoder::Png(encoder.write_header().map_err(encoding)?)
            }
        });
        Ok(writer)
    }

    /// Encodes the next frame.
    pub fn push(&mut self, img: &RgbaImage) -> Result<()> {
        if img.dimensions() != self.size || self.written == self.frames {
            return Err(Error::internal(format!("frame {} of {}x{} does not fit the animation", self.written, img.width(), img.height())));
        }
        let (w, h) = self.size;
        match self.encoder.as_mut().expect("open until finished") {
            Encoder::Gif(encoder) => {
                let mut pixels = img.as_raw().clone();
                let mut frame = gif::Frame::from_rgba_speed(w as u16, h as u16, &mut pixels, 10);
                frame.delay = self.delay_ms.div_ceil(10);
                encoder.write_frame(&frame).map_err(|e| failed(&self.path, e))?;
            }
            Encoder::Png(writer) => writer.write_image_data(img.as_raw()).map_err(|e| failed(&self.path, e))?,
        }
        self.written += 1;
        Ok(())
    }

    /// Frames written so far.
    pub fn written(&self) -> u32 {
        self.written
    }

    /// Ends the file and puts it in place; every frame announced must have been written.
    pub fn finish(mut self) -> Result<()> {
        if self.written != self.frames {
            return Err(Error::internal(format!("{} of {} frames written", self.written, self.frames)));
        }
        match self.encoder.take().expect("open until finished") {
            Encoder::Gif(encoder) => {
                let out = encoder.into_inner().map_err(|e| failed(&self.path, e))?;
                out.into_inner().map_err(|e| failed(&self.path, e.into_error()))?;
            }
            // finish writes the last chunk and flushes the buffer into the file.
            Encoder::Png(writer) => writer.finish().map_err(|e| failed(&self.path, e))?,
        }
        std::fs::rename(&self.tmp, &self.path).map_err(|e| failed(&self.path, e))
    }
}

fn failed(path: &Path, e: impl std::fmt::Display) -> Error {
    Error::internal(format!("{}: cannot write: {e}", path.display()))
}

impl Drop for FrameWriter {
    /// An animation not finished (an error, a refusal) leaves no temporary file behind.
    fn drop(&mut self) {
        // After a rename the temporary name is gone and this removes nothing.
        self.encoder = None;
        let _ = std::fs::remove_file(&self.tmp);
    }
}

fn encoding(e: impl std::fmt::Display) -> Error {
    Error::internal(format!("encoding the animation: {e}"))
}
