//! Image files: PNG (8-bit, tonemapped by the scene's film), PFM and EXR (linear
//! radiance), and a PFM reader for reference images.

use std::path::Path;

use glam::Vec3;
use crate::common::srgb_byte;
use crate::render::Film;

/// Encodes the image for `path`'s extension, its PNG tonemapped by `film`.
pub fn encode(path: &Path, image: &[Vec3], w: u32, h: u32, film: Film) -> Result<Vec<u8>, String> {
    let byte = if film == Film::Smallpt { smallpt_byte } else { srgb_byte };
    crate::common::encode_image(path, image, w, h, byte)
}

/// Reads a `w × h` portable float map (3 channels, either byte order) as rows top to
/// bottom, like the rendered image.
pub fn read_pfm(path: &Path, w: u32, h: u32) -> Result<Vec<Vec3>, String> {
    let bytes = std::fs::read(path).map_err(|e| format!("cannot read the reference {}: {e}", path.display()))?;
    let bad = |why: &str| format!("{}: not a colour PFM of {w}×{h} ({why})", path.display());
    // Three whitespace-separated header lines: "PF", "width height", "scale".
    let mut fields = Vec::new();
    let mut at = 0;
    while fields.len() < 4 {
        let start = at + bytes[at..].iter().position(|b| !b.is_ascii_whitespace()).ok_or_else(|| bad("short header"))?;
        let end = start + bytes[start..].iter().position(|b| b.is_ascii_whitespace()).ok_or_else(|| bad("short header"))?;
        fields.push(std::str::from_utf8(&bytes[start..end]).map_err(|_| bad("header"))?.to_string());
        at = end + 1; // one whitespace byte ends the header
    }
    let (size, scale) = ((fields[1].parse::<u32>(), fields[2].parse::<u32>()), fields[3].parse::<f32>());
    if fields[0] != "PF" || size != (Ok(w), Ok(h)) {
        return Err(bad(&format!("header {} {} {}", fields[0], fields[1], fields[2])));
    }
    let little = scale.map_err(|_| bad("scale"))? < 0.0;
    let data = &bytes[at..];
    if data.len() != 12 * (w * h) as usize {
        return Err(bad(&format!("{} bytes of pixels", data.len())));
    }
    let value = |k: usize| {
        let b = [data[4 * k], data[4 * k + 1], data[4 * k + 2], data[4 * k + 3]];
        if little { f32::from_le_bytes(b) } else { f32::from_be_bytes(b) }
    };
    let mut image = vec![Vec3::ZERO; (w * h) as usize];
    for (k, c) in image.iter_mut().enumerate() {
        // PFM rows run bottom to top.
        let (x, y) = (k % w as usize, k / w as usize);
        let src = (h as usize - 1 - y) * w as usize + x;
        *c = Vec3::new(value(3 * src), value(3 * src + 1), value(3 * src + 2));
    }
    if image.iter().any(|c| !c.is_finite()) {
        return Err(bad("a non-finite pixel"));
    }
    Ok(image)
}

/// smallpt's 8-bit conversion: ⌊255 · clamp(x)^(1/2.2) + ½⌋.
pub fn smallpt_byte(x: f32) -> u8 {
    (255.0 * x.clamp(0.0, 1.0).powf(1.0 / 2.2) + 0.5) as u8
}
