//! The sensor model: optical blur (Gaussian PSF), additive Gaussian pixel noise,
//! 8-bit quantisation — in that order, as light meets lens, then photosite, then ADC.
//!
//! Noise is drawn sequentially in row-major order from the given stream, so it is
//! a function of the stream alone, never of thread scheduling.

use image::GrayImage;
use rand::RngExt;

use super::tracer::FloatImage;

/// Convolves with a normalised Gaussian of `sigma` px (separable, kernel radius ⌈3σ⌉,
/// edge pixels repeated). `sigma == 0` returns a copy.
pub fn gaussian_blur(img: &FloatImage, sigma: f64) -> FloatImage {
    if sigma <= 0.0 {
        return img.clone();
    }
    let radius = (3.0 * sigma).ceil() as i64;
    let mut kernel: Vec<f32> =
        (-radius..=radius).map(|i| (-(i * i) as f64 / (2.0 * sigma * sigma)).exp() as f32).collect();
    let total: f32 = kernel.iter().sum();
    kernel.iter_mut().for_each(|k| *k /= total);
    let (w, h) = (img.width() as i64, img.height() as i64);
    let src = img.as_raw();
    let mut tmp = vec![0.0f32; src.len()];
    for y in 0..h {
        let line = &src[(y * w) as usize..((y + 1) * w) as usize];
        for x in 0..w {
            let mut acc = 0.0;
            for (k, &kv) in kernel.iter().enumerate() {
                let xx = (x + k as i64 - radius).clamp(0, w - 1);
                acc += kv * line[xx as usize];
            }
            tmp[(y * w + x) as usize] = acc;
        }
    }
    let mut out = vec![0.0f32; src.len()];
    for y in 0..h {
        for x in 0..w {
            let mut acc = 0.0;
            for (k, &kv) in kernel.iter().enumerate() {
                let yy = (y + k as i64 - radius).clamp(0, h - 1);
                acc += kv * tmp[(yy * w + x) as usize];
            }
            out[(y * w + x) as usize] = acc;
        }
    }
    FloatImage::from_raw(img.width(), img.height(), out).expect("buffer sized to the image")
}

/// Adds N(0, sigma²) to every pixel, drawn in row-major order from `rng`
/// (Box–Muller, both deviates of each pair used). Always consumes ⌈N/2⌉ pairs for N
/// pixels, also when `sigma == 0`, so later draws from the stream stay aligned.
pub fn add_noise(img: &mut FloatImage, sigma: f64, rng: &mut impl RngExt) {
    let data: &mut [f32] = img;
    for pair in data.chunks_mut(2) {
        let u1: f64 = 1.0 - rng.random::<f64>(); // (0, 1]
        let u2: f64 = rng.random::<f64>();
        let r = (-2.0 * u1.ln()).sqrt() * sigma;
        let (s, c) = (std::f64::consts::TAU * u2).sin_cos();
        pair[0] += (r * c) as f32;
        if let Some(second) = pair.get_mut(1) {
            *second += (r * s) as f32;
        }
    }
}

/// Clamps to [0, 1] and rounds to 8 bits (0 ↔ 0.0, 255 ↔ 1.0).
pub fn quantise(img: &FloatImage) -> GrayImage {
    let bytes = img.as_raw().iter().map(|&v| (v.clamp(0.0, 1.0) * 255.0).round() as u8).collect();
    GrayImage::from_raw(img.width(), img.height(), bytes).expect("buffer sized to the image")
}

/// The whole sensor: blur, noise, quantisation.
pub fn expose(radiance: &FloatImage, blur_sigma: f64, noise_sigma: f64, rng: &mut impl RngExt) -> GrayImage {
    let mut img = gaussian_blur(radiance, blur_sigma);
    add_noise(&mut img, noise_sigma, rng);
    quantise(&img)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn blur_preserves_mean_and_spreads_an_impulse_like_a_gaussian() {
        let mut img = FloatImage::new(31, 31);
        img.put_pixel(15, 15, image::Luma([1.0]));
        let b = gaussian_blur(&img, 1.5);
        let total: f32 = b.as_raw().iter().sum();
        assert!((total - 1.0).abs() < 1e-5);
        // Second moment along x equals σ² (up to truncation at 3σ).
        let var: f32 = (0..31)
            .flat_map(|y| (0..31).map(move |x| (x, y)))
            .map(|(x, y)| {
                let dx = x as f32 - 15.0;
                dx * dx * b.get_pixel(x, y)[0]
            })
            .sum();
        assert!((var - 2.25).abs() < 0.05, "variance {var}");
    }

    #[test]
    fn quantisation_rounds_and_clamps() {
        let img = FloatImage::from_raw(4, 1, vec![-0.2, 0.5, 1.0 / 255.0 * 0.49, 1.3]).unwrap();
        assert_eq!(quantise(&img).as_raw(), &vec![0, 128, 0, 255]);
    }
}
