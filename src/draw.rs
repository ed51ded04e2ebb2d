//! Raster drawing on RGB images: lines, circles, squares, markers.
//!
//! Shared by the renders of grasps, salient points and learned features.
//! Coordinates are pixel positions (x to the right, y down); anything outside
//! the image is clipped.

use image::{Rgb, RgbImage};

/// Sets one pixel if it lies inside the image.
pub fn put(img: &mut RgbImage, x: i64, y: i64, color: Rgb<u8>) {
    if x >= 0 && y >= 0 && (x as u32) < img.width() && (y as u32) < img.height() {
        img.put_pixel(x as u32, y as u32, color);
    }
}

/// A line segment from `a` to `b` (DDA, one pixel wide).
pub fn line(img: &mut RgbImage, a: [f64; 2], b: [f64; 2], color: Rgb<u8>) {
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    let steps = dx.abs().max(dy.abs()).ceil().max(1.0) as usize;
    for i in 0..=steps {
        let t = i as f64 / steps as f64;
        put(img, (a[0] + t * dx).round() as i64, (a[1] + t * dy).round() as i64, color);
    }
}

/// The outline of a circle of radius `r` around `c`.
pub fn circle(img: &mut RgbImage, c: [f64; 2], r: f64, color: Rgb<u8>) {
    let n = ((std::f64::consts::TAU * r).ceil() as usize).max(8) * 2;
    for i in 0..n {
        let t = std::f64::consts::TAU * i as f64 / n as f64;
        put(img, (c[0] + r * t.cos()).round() as i64, (c[1] + r * t.sin()).round() as i64, color);
    }
}

/// A filled disc of radius `r` around `c`.
pub fn disc(img: &mut RgbImage, c: [f64; 2], r: f64, color: Rgb<u8>) {
    let ri = r.ceil() as i64;
    let (cx, cy) = (c[0].round() as i64, c[1].round() as i64);
    for y in -ri..=ri {
        for x in -ri..=ri {
            if ((x * x + y * y) as f64) <= r * r {
                put(img, cx + x, cy + y, color);
            }
        }
    }
}

/// The outline of an axis-aligned square of half-side `h` around `c`.
pub fn square(img: &mut RgbImage, c: [f64; 2], h: f64, color: Rgb<u8>) {
    let corners = [[-h, -h], [h, -h], [h, h], [-h, h]].map(|d| [c[0] + d[0], c[1] + d[1]]);
    polygon(img, &corners, color);
}

/// The closed outline through `points`.
pub fn polygon(img: &mut RgbImage, points: &[[f64; 2]], color: Rgb<u8>) {
    for i in 0..points.len() {
        line(img, points[i], points[(i + 1) % points.len()], color);
    }
}

/// A gray image as RGB, for drawing colored overlays on it.
pub fn to_rgb(gray: &image::GrayImage) -> RgbImage {
    RgbImage::from_fn(gray.width(), gray.height(), |x, y| {
        let v = gray.get_pixel(x, y)[0];
        Rgb([v, v, v])
    })
}

/// Nearest-neighbour upscaling by an integer factor, so overlays on small images stay legible.
pub fn upscale(img: &RgbImage, factor: u32) -> RgbImage {
    let f = factor.max(1);
    RgbImage::from_fn(img.width() * f, img.height() * f, |x, y| *img.get_pixel(x / f, y / f))
}

/// Tiles `images` row by row, `cols` per row (at least 1), each in a cell as
/// large as the largest image, `gap` pixels of `background` between cells.
/// No images give a 0×0 picture.
pub fn tile<P: image::Pixel>(
    images: &[image::ImageBuffer<P, Vec<P::Subpixel>>],
    cols: u32,
    gap: u32,
    background: P,
) -> image::ImageBuffer<P, Vec<P::Subpixel>> {
    if images.is_empty() {
        return image::ImageBuffer::new(0, 0);
    }
    let cols = cols.clamp(1, images.len() as u32);
    let rows = (images.len() as u32).div_ceil(cols);
    let cw = images.iter().map(|i| i.width()).max().unwrap_or(0);
    let ch = images.iter().map(|i| i.height()).max().unwrap_or(0);
    let (w, h) = (cols * cw + (cols - 1) * gap, rows * ch + (rows - 1) * gap);
    let mut sheet = image::ImageBuffer::from_pixel(w, h, background);
    for (k, img) in images.iter().enumerate() {
        let (x0, y0) = ((k as u32 % cols) * (cw + gap), (k as u32 / cols) * (ch + gap));
        image::imageops::replace(&mut sheet, img, x0 as i64, y0 as i64);
    }
    sheet
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn line_covers_both_ends_and_clips() {
        let mut img = RgbImage::new(10, 10);
        let red = Rgb([255, 0, 0]);
        line(&mut img, [1.0, 1.0], [8.0, 5.0], red);
        assert_eq!(*img.get_pixel(1, 1), red);
        assert_eq!(*img.get_pixel(8, 5), red);
        line(&mut img, [-5.0, -5.0], [20.0, 20.0], red); // clipped, no panic
        assert_eq!(*img.get_pixel(9, 9), red);
    }

    #[test]
    fn disc_area_is_close_to_pi_r_squared() {
        let mut img = RgbImage::new(41, 41);
        disc(&mut img, [20.0, 20.0], 10.0, Rgb([1, 1, 1]));
        let n = img.pixels().filter(|p| p[0] == 1).count() as f64;
        assert!((n - std::f64::consts::PI * 100.0).abs() < 20.0, "{n}");
    }
}
