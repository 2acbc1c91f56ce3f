//! Reading and writing images, for every example that does: an image file is written
//! **completely or not at all** (a temporary file beside it, then a rename), `.png`
//! tonemapped to sRGB or `.pfm`/`.exr` as linear radiance, an output refused before a
//! render when it could not be written, and lat-long skies read from `.hdr`/`.exr`.
#![allow(dead_code)] // each example uses a different subset

use std::fs;
use std::path::Path;

use image::ImageEncoder;

/// Writes `bytes` to `path` atomically: a temporary file beside it, then a rename, so a
/// reader never sees a half-written file and a failure leaves no file behind.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), String> {
    let tmp = path.with_extension(format!("tmp-{}", std::process::id()));
    let written = fs::write(&tmp, bytes).and_then(|()| fs::rename(&tmp, path));
    if let Err(e) = written {
        let _ = fs::remove_file(&tmp);
        return Err(format!("cannot write {}: {e}", path.display()));
    }
    Ok(())
}

/// A lat-long sky from an image file (Radiance `.hdr`, OpenEXR, or anything `image`
/// reads), as linear RGB rows top to bottom, and its size.
pub fn load_sky(path: &Path) -> std::result::Result<(Vec<glam::Vec3>, usize, usize), String> {
    let img = image::open(path)
        .map_err(|e| format!("cannot read the sky {}: {e}", path.display()))?
        .into_rgb32f();
    let (w, h) = (img.width() as usize, img.height() as usize);
    Ok((
        img.pixels().map(|p| glam::Vec3::from_array(p.0)).collect(),
        w,
        h,
    ))
}

/// Encodes a linear RGB image (rows top to bottom) for `path`'s extension: `.png` through
/// `to_byte` (a tone map to 8 bits, [`srgb_byte`] or a renderer's own), `.pfm` and `.exr`
/// as linear f32 radiance; an unknown extension is an error, so that a program can refuse
/// it before it renders.
pub fn encode_image(
    path: &Path,
    image: &[glam::Vec3],
    w: u32,
    h: u32,
    to_byte: fn(f32) -> u8,
) -> std::result::Result<Vec<u8>, String> {
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    let mut out = Vec::new();
    match ext.as_deref() {
        Some("png") => {
            let rgb: Vec<u8> = image
                .iter()
                .flat_map(|c| [to_byte(c.x), to_byte(c.y), to_byte(c.z)])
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

/// Refuses an output a render could not write, before the render: an unknown extension,
/// or a directory that cannot be written to (probed with a temporary file, removed at
/// once).
pub fn check_output(out: &Path) -> Result<(), String> {
    encode_image(out, &[glam::Vec3::ZERO], 1, 1, srgb_byte)?;
    let dir = out
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let probe = dir.join(format!(".render-probe-{}", std::process::id()));
    let written = fs::write(&probe, b"").and_then(|()| fs::remove_file(&probe));
    written.map_err(|e| format!("cannot write to {}: {e}", dir.display()))
}

/// Writes a linear RGB image (rows top to bottom) to `out` as its extension says
/// ([`encode_image`], `.png` through [`srgb_byte`]), atomically.
pub fn write_image(out: &Path, image: &[glam::Vec3], w: u32, h: u32) -> Result<(), String> {
    write_atomic(out, &encode_image(out, image, w, h, srgb_byte)?)
}
