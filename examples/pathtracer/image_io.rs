//! Image files: PNG (8-bit sRGB), PFM and EXR (linear radiance).

use std::path::Path;

use glam::Vec3;
use image::ImageEncoder;

/// Encodes the image for `path`'s extension.
pub fn encode(path: &Path, image: &[Vec3], w: u32, h: u32) -> Result<Vec<u8>, String> {
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    let mut out = Vec::new();
    match ext.as_deref() {
        Some("png") => {
            let rgb: Vec<u8> = image
                .iter()
                .flat_map(|c| [srgb_byte(c.x), srgb_byte(c.y), srgb_byte(c.z)])
                .collect();
            image::codecs::png::PngEncoder::new(&mut out)
                .write_image(&rgb, w, h, image::ExtendedColorType::Rgb8)
                .map_err(|e| e.to_string())?;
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
            let data: Vec<u8> = image
                .iter()
                .flat_map(|c| c.to_array())
                .flat_map(f32::to_ne_bytes)
                .collect();
            let mut cursor = std::io::Cursor::new(&mut out);
            image::codecs::openexr::OpenExrEncoder::new(&mut cursor)
                .write_image(&data, w, h, image::ExtendedColorType::Rgb32F)
                .map_err(|e| e.to_string())?;
        }
        _ => {
            return Err(format!(
                "{}: the output must end in .png, .pfm or .exr",
                path.display()
            ));
        }
    }
    Ok(out)
}

/// Linear radiance to an 8-bit sRGB value (the sRGB transfer curve, clamped).
pub fn srgb_byte(x: f32) -> u8 {
    let x = x.clamp(0.0, 1.0);
    let v = if x <= 0.003_130_8 {
        12.92 * x
    } else {
        1.055 * x.powf(1.0 / 2.4) - 0.055
    };
    (255.0 * v + 0.5) as u8
}
