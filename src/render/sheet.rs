//! Contact sheets: many renders tiled into one picture.

use image::{GrayImage, Luma};

/// Gap between tiles (px), filled white.
pub const SHEET_GAP: u32 = 2;

/// Tiles `images` row by row, `cols` per row (at least 1), each in a cell as large as the
/// largest image, separated by [`SHEET_GAP`] white pixels. No images give a 0×0 sheet.
pub fn contact_sheet(images: &[GrayImage], cols: u32) -> GrayImage {
    if images.is_empty() {
        return GrayImage::new(0, 0);
    }
    let cols = cols.clamp(1, images.len() as u32);
    let rows = (images.len() as u32).div_ceil(cols);
    let cw = images.iter().map(|i| i.width()).max().unwrap_or(0);
    let ch = images.iter().map(|i| i.height()).max().unwrap_or(0);
    let (w, h) = (cols * cw + (cols - 1) * SHEET_GAP, rows * ch + (rows - 1) * SHEET_GAP);
    let mut sheet = GrayImage::from_pixel(w, h, Luma([255]));
    for (k, img) in images.iter().enumerate() {
        let (c, r) = (k as u32 % cols, k as u32 / cols);
        let (x0, y0) = (c * (cw + SHEET_GAP), r * (ch + SHEET_GAP));
        for (x, y, p) in img.enumerate_pixels() {
            sheet.put_pixel(x0 + x, y0 + y, *p);
        }
    }
    sheet
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sheet_places_tiles_row_by_row() {
        let imgs: Vec<GrayImage> = (0..5).map(|k| GrayImage::from_pixel(3, 2, Luma([k as u8 * 10]))).collect();
        let s = contact_sheet(&imgs, 2);
        assert_eq!((s.width(), s.height()), (2 * 3 + 2, 3 * 2 + 2 * 2));
        assert_eq!(s.get_pixel(5, 0)[0], 10);
        assert_eq!(s.get_pixel(0, 8)[0], 40);
        assert_eq!(s.get_pixel(3, 0)[0], 255);
        assert_eq!(contact_sheet(&[], 4).width(), 0);
    }
}
