//! Text in pictures: `font8x8` glyphs, 8 x 8 pixels a character, for the viewer's overlay and
//! the heatmaps' legends.

use font8x8::UnicodeFonts;
use image::{Rgba, RgbaImage};

/// Glyph width and height.
pub const CELL: u32 = 8;

/// Writes `text` with its first glyph's top left at pixel (`x`, `y`); what falls outside the
/// image is cut, characters the font lacks are blank.
pub fn draw_text(image: &mut RgbaImage, text: &str, x: u32, y: u32, [r, g, b]: [u8; 3]) {
    for (i, c) in text.chars().enumerate() {
        let glyph = font8x8::BASIC_FONTS.get(c).unwrap_or([0; 8]);
        let cx = x + i as u32 * CELL;
        for (row, bits) in glyph.iter().enumerate() {
            for col in 0..CELL {
                let (px, py) = (cx + col, y + row as u32);
                if bits & (1 << col) != 0 && px < image.width() && py < image.height() {
                    image.put_pixel(px, py, Rgba([r, g, b, 255]));
                }
            }
        }
    }
}
