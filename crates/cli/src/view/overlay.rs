//! The viewer's text overlay: lines of 8x8 `font8x8` glyphs on opaque panels, laid on a fixed
//! character grid (column `c` at `MARGIN + 8 c`, row `r` at `MARGIN + LINE_HEIGHT r`) so that a
//! screenshot can be read back glyph by glyph (the Xvfb test does).

use font8x8::UnicodeFonts;
use image::{Rgba, RgbaImage};

/// Pixels between the window edge and the grid.
pub const MARGIN: u32 = 6;
/// Pixels from one text row to the next (8 of glyph, 2 of spacing).
pub const LINE_HEIGHT: u32 = 10;
/// Glyph width and height.
pub const CELL: u32 = crate::glyphs::CELL;

pub const PANEL: [u8; 3] = [16, 16, 22];
pub const TEXT: [u8; 3] = [230, 230, 230];
pub const HIGHLIGHT: [u8; 3] = [255, 220, 90];
pub const ERROR: [u8; 3] = [255, 96, 96];

/// One row of text in one color.
#[derive(Debug, Clone, PartialEq)]
pub struct Line {
    pub text: String,
    pub color: [u8; 3],
}

impl Line {
    pub fn new(text: impl Into<String>, color: [u8; 3]) -> Self {
        Line {
            text: text.into(),
            color,
        }
    }
}

/// Characters that fit on one row of a `width`-pixel window.
pub fn columns(width: u32) -> usize {
    (width.saturating_sub(2 * MARGIN) / CELL) as usize
}

/// Rows of the grid in a `height`-pixel window.
pub fn rows(height: u32) -> usize {
    (height.saturating_sub(2 * MARGIN) / LINE_HEIGHT) as usize
}

/// `text` cut into rows of at most `columns` characters, at character boundaries (so the rows
/// joined give the text back; file paths and messages have no good break points anyway).
/// Line breaks in `text` start new rows; characters the font lacks become `?`.
pub fn wrap(text: &str, columns: usize) -> Vec<String> {
    let columns = columns.max(1);
    let mut rows = Vec::new();
    for line in text.lines() {
        let chars: Vec<char> = line
            .chars()
            .map(|c| {
                if font8x8::BASIC_FONTS.get(c).is_some() {
                    c
                } else {
                    '?'
                }
            })
            .collect();
        if chars.is_empty() {
            rows.push(String::new());
        }
        rows.extend(chars.chunks(columns).map(|c| c.iter().collect::<String>()));
    }
    rows
}

/// The overlay for a `width` x `height` window: `top` rows from the first grid row down,
/// `bottom` rows ending at the last grid row; each on a panel as wide as the window. Rows that
/// do not fit are dropped (the top ones win), text past the last column is cut.
pub fn compose(width: u32, height: u32, top: &[Line], bottom: &[Line]) -> RgbaImage {
    let mut image = RgbaImage::new(width, height);
    let total = rows(height);
    let top_rows = top.len().min(total);
    let bottom_rows = bottom.len().min(total - top_rows);
    let first_bottom = total - bottom_rows;
    let placed = top[..top_rows].iter().enumerate().chain(
        bottom[bottom.len() - bottom_rows..]
            .iter()
            .enumerate()
            .map(|(i, l)| (first_bottom + i, l)),
    );
    for (row, line) in placed {
        let y = MARGIN + row as u32 * LINE_HEIGHT;
        // The panel reaches one pixel above and the spacing below each row, so stacked rows
        // form one panel.
        for py in y.saturating_sub(1)..(y + LINE_HEIGHT - 1).min(height) {
            for px in 0..width {
                image.put_pixel(px, py, rgba(PANEL));
            }
        }
        draw_text(&mut image, &line.text, MARGIN, y, line.color);
    }
    image
}

fn rgba([r, g, b]: [u8; 3]) -> Rgba<u8> {
    Rgba([r, g, b, 255])
}

/// Writes `text` at pixel (`x`, `y`), cut at the image's last grid column.
fn draw_text(image: &mut RgbaImage, text: &str, x: u32, y: u32, color: [u8; 3]) {
    let shown: String = text.chars().take(columns(image.width())).collect();
    crate::glyphs::draw_text(image, &shown, x, y, color);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wrap_keeps_every_character_and_splits_at_the_width() {
        let text = "material.ron:4:19: unknown node kind `phnog`";
        let rows = wrap(text, 10);
        assert!(rows.iter().all(|r| r.chars().count() <= 10));
        assert_eq!(rows.concat(), text);
        assert_eq!(rows[0], "material.r");
        assert_eq!(wrap("a\n\nb", 5), vec!["a", "", "b"]);
        assert_eq!(wrap("é→x", 5), vec!["??x"]);
    }

    #[test]
    fn rows_sit_on_the_grid_top_and_bottom_and_never_overlap() {
        let (w, h) = (200, 6 * LINE_HEIGHT + 2 * MARGIN);
        assert_eq!(rows(h), 6);
        let top = [Line::new("T", TEXT)];
        let bottom = [Line::new("B1", ERROR), Line::new("B2", ERROR)];
        let image = compose(w, h, &top, &bottom);
        // `T` has ink in its first column at glyph row 0..; find ink per grid row.
        let ink = |row: u32, color: [u8; 3]| {
            let y0 = MARGIN + row * LINE_HEIGHT;
            (y0..y0 + CELL)
                .any(|y| (MARGIN..MARGIN + 2 * CELL).any(|x| image.get_pixel(x, y).0[..3] == color))
        };
        assert!(ink(0, TEXT));
        assert!(!ink(1, TEXT) && !ink(1, ERROR));
        assert!(ink(4, ERROR) && ink(5, ERROR));
        // Outside the panels the overlay is transparent.
        assert_eq!(image.get_pixel(w / 2, MARGIN + 2 * LINE_HEIGHT + 4).0[3], 0);
        assert_eq!(image.get_pixel(w - 1, MARGIN + 4).0, [16, 16, 22, 255]);
        // More rows than fit: the top ones are kept and nothing is drawn out of bounds.
        let many: Vec<Line> = (0..20).map(|i| Line::new(format!("{i}"), TEXT)).collect();
        let image = compose(w, h, &many, &bottom);
        assert_eq!(image.dimensions(), (w, h));
    }
}
