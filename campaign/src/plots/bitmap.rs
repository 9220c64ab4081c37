//! A plot's bitmap as PNG bytes: plotters draws into an RGB buffer and `png` (already
//! built for the height maps) encodes it, so no image crate comes in.

/// The PNG of the `width` x `height` RGB pixels `rgb`.
pub fn png_bytes(rgb: &[u8], width: u32, height: u32) -> Result<Vec<u8>, png::EncodingError> {
    let mut out = Vec::new();
    let mut encoder = png::Encoder::new(&mut out, width, height);
    encoder.set_color(png::ColorType::Rgb);
    encoder.set_depth(png::BitDepth::Eight);
    let mut writer = encoder.write_header()?;
    writer.write_image_data(rgb)?;
    writer.finish()?;
    Ok(out)
}
