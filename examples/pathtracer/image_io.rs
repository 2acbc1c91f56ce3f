//! Image files: PNG (8-bit sRGB), PFM and EXR (linear radiance), and a PFM reader for
//! reference images.

use std::path::Path;

use glam::Vec3;
use image::ImageEncoder;

/// Encodes the image for `path`'s extension.
pub fn encode(path: &Path, image: &[Vec3], w: u32, h: u32) -> Result<Vec<u8>, String> {
    let ext = path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase);
    let mut out = Vec::new();
    match ext.as_deref() {
        Some("png") => {
            let rgb: Vec<u8> = image.iter().flat_map(|c| [srgb_byte(c.x), srgb_byte(c.y), srgb_byte(c.z)]).collect();
            image::codecs::png::PngEncoder::new(&mut out).write_image(&rgb, w, h, image::ExtendedColorType::Rgb8).map_err(|e| e.to_string())?;
        }
        Some("pfm") => {
            // Portable float map: header, then little-endian f32 RGB rows, bottom row first.
            out.extend_from_slice(format!("PF\n{w} {h}\n-1.0\n").as_bytes());
            for y in (0..h).rev() {
                for c in &image[(y * w) as usize..((y + 1) * w) as usize] {
                    for v in c.to_array() {
                        out.extend_from_slice(&v.to_le_bytes());
                    }
                }
            }
        }
        Some("exr") => {
            // Rgb32F data as bytes in native order, as `image` expects.
            let data: Vec<u8> = image.iter().flat_map(|c| c.to_array()).flat_map(f32::to_ne_bytes).collect();
            let mut cursor = std::io::Cursor::new(&mut out);
            image::codecs::openexr::OpenExrEncoder::new(&mut cursor)
                .write_image(&data, w, h, image::ExtendedColorType::Rgb32F)
                .map_err(|e| e.to_string())?;
        }
        _ => return Err(format!("{}: the output must end in .png, .pfm or .exr", path.display())),
    }
    Ok(out)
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

/// Linear radiance to an 8-bit sRGB value (the sRGB transfer curve, clamped).
pub fn srgb_byte(x: f32) -> u8 {
    let x = x.clamp(0.0, 1.0);
    let v = if x <= 0.003_130_8 { 12.92 * x } else { 1.055 * x.powf(1.0 / 2.4) - 0.055 };
    (255.0 * v + 0.5) as u8
}

