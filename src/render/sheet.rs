//! Contact sheets: many renders tiled into one picture.

use image::{GrayImage, Luma};

/// Gap between tiles (px), filled white.
pub const SHEET_GAP: u32 = 2;

/// Tiles `images` row by row, `cols` per row (at least 1), each in a cell as large as the
/// largest image, separated by [`SHEET_GAP`] white pixels. No images give a 0×0 sheet.
pub fn contact_sheet(images: &[GrayImage], cols: u32) -> GrayImage {
    crate::draw::tile(images, cols, SHEET_GAP, Luma([255]))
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
