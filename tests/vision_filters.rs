//! Steerable filters: steering from the separable bases equals direct convolution with the
//! rotated kernels; the pyramid method agrees with direct convolution at large σ (within 1 %
//! of the largest response).
mod vision_support;

use preshape::vision::filters::{derivatives_direct, oriented_derivative_direct, steer1, steer2, Plane};
use preshape::vision::scale_space::derivatives;
use vision_support::{Scene, Shape};

fn test_plane(size: u32) -> Plane {
    let mut s = Scene::new(size, size);
    let c = size as f64 / 2.0;
    s.gradient = [0.004, -0.002];
    s.shapes.push(Shape::Polygon(vec![[c - 9.0, c - 6.0], [c + 8.0, c - 10.0], [c + 5.0, c + 9.0]], 0.9));
    s.shapes.push(Shape::Disc([c - 6.0, c + 7.0], 4.5, 0.1));
    s.noise = 0.02;
    Plane::from_gray(&s.render())
}

fn rel_err(a: &Plane, b: &Plane) -> f64 {
    let scale = b.data.iter().fold(0.0f64, |m, v| m.max(v.abs() as f64));
    let diff = a.data.iter().zip(&b.data).fold(0.0f64, |m, (x, y)| m.max((x - y).abs() as f64));
    diff / scale
}

#[test]
fn steered_bases_equal_rotated_kernels() {
    let plane = test_plane(40);
    for sigma in [1.0, 1.7, 2.8, 4.5] {
        let d = derivatives_direct(&plane, sigma);
        let p = &d.planes;
        for theta in [0.0, 0.4, 1.3, 2.2, 3.9, 5.5] {
            let n = plane.data.len();
            let mut s1 = Plane::zeros(plane.width, plane.height);
            let mut s2 = Plane::zeros(plane.width, plane.height);
            for i in 0..n {
                s1.data[i] = steer1(p[0].data[i] as f64, p[1].data[i] as f64, theta) as f32;
                s2.data[i] = steer2(p[2].data[i] as f64, p[3].data[i] as f64, p[4].data[i] as f64, theta) as f32;
            }
            let e1 = rel_err(&s1, &oriented_derivative_direct(&plane, sigma, 1, theta));
            let e2 = rel_err(&s2, &oriented_derivative_direct(&plane, sigma, 2, theta));
            assert!(e1 < 1e-3 && e2 < 1e-3, "σ={sigma} θ={theta}: first {e1:.2e}, second {e2:.2e}");
        }
    }
}

#[test]
fn first_derivative_of_a_ramp_is_its_slope() {
    // I = a x + b y (no clamping effects away from the border): I_x = a, I_y = b, second = 0.
    let (w, h) = (64usize, 64usize);
    let mut plane = Plane::zeros(w, h);
    for y in 0..h {
        for x in 0..w {
            plane.data[y * w + x] = 0.01 * x as f32 - 0.004 * y as f32;
        }
    }
    let d = derivatives_direct(&plane, 3.0);
    let i = 32 * w + 32;
    assert!((d.planes[0].data[i] - 0.01).abs() < 1e-5);
    assert!((d.planes[1].data[i] + 0.004).abs() < 1e-5);
    // The renormalised second-derivative kernels sum to zero: no DC leak.
    for k in 2..5 {
        assert!(d.planes[k].data[i].abs() < 1e-6);
    }
}

#[test]
fn pyramid_matches_direct_convolution_at_large_scales() {
    let plane = test_plane(128);
    for sigma in [4.0, 5.657, 8.0, 11.31, 16.0, 22.63] {
        let a = derivatives(&plane, sigma);
        let b = derivatives_direct(&plane, sigma);
        for k in 0..5 {
            let e = rel_err(&a.planes[k], &b.planes[k]);
            assert!(e < 0.01, "σ={sigma} basis {k}: relative error {e:.4}");
        }
    }
}
