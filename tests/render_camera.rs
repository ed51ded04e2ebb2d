//! The overhead camera's mappings: world ↔ pixel, scale with height, image ↔ world angles.

use std::f64::consts::{PI, TAU};

use preshape::render::{Camera, RenderParams};

fn camera() -> Camera {
    Camera::from_params(&RenderParams::default())
}

#[test]
fn world_and_pixel_round_trip_at_any_height() {
    let cam = camera();
    for &z in &[0.0, 0.025, 0.05] {
        for &(x, y) in &[(0.0, 0.0), (0.031, -0.047), (-0.09, 0.02), (0.07, 0.07)] {
            let px = cam.world_to_pixel([x, y, z]).unwrap();
            let back = cam.pixel_to_world(px, z);
            assert!((back[0] - x).abs() < 1e-12 && (back[1] - y).abs() < 1e-12, "{z}: {back:?}");
            // The pixel lies on the viewing ray from the pinhole through the point.
            let d = cam.ray_direction(px);
            let t = cam.elevation() - z;
            assert!((d[0] * t - x).abs() < 1e-12 && (d[1] * t - y).abs() < 1e-12);
        }
    }
    assert!(cam.world_to_pixel([0.0, 0.0, cam.elevation()]).is_none());
}

#[test]
fn the_view_is_proper_columns_follow_x_rows_follow_minus_y() {
    let cam = camera();
    let o = cam.world_to_pixel([0.0, 0.0, 0.0]).unwrap();
    assert_eq!(o, cam.principal_point());
    assert_eq!(o, [63.5, 63.5]);
    let px = cam.world_to_pixel([0.01, 0.0, 0.0]).unwrap();
    let py = cam.world_to_pixel([0.0, 0.01, 0.0]).unwrap();
    assert!((px[0] - o[0] - 6.4).abs() < 1e-9 && (px[1] - o[1]).abs() < 1e-12);
    assert!((py[1] - o[1] + 6.4).abs() < 1e-9 && (py[0] - o[0]).abs() < 1e-12);
    // Counter-clockwise in the world (x → y) is clockwise in the image: the cross product of
    // the images of +x and +y is negative in (col, row) coordinates.
    let cross = (px[0] - o[0]) * (py[1] - o[1]) - (px[1] - o[1]) * (py[0] - o[0]);
    assert!(cross < 0.0);
}

#[test]
fn scale_grows_with_height_as_the_pinhole_predicts() {
    let cam = camera();
    assert!((cam.pixels_per_metre(0.0) - 640.0).abs() < 1e-9);
    for &z in &[0.0, 0.02, 0.05] {
        let a = cam.world_to_pixel([0.01, -0.02, z]).unwrap();
        let b = cam.world_to_pixel([0.03, -0.02, z]).unwrap();
        let measured = (b[0] - a[0]) / 0.02;
        assert!((measured - cam.pixels_per_metre(z)).abs() < 1e-9);
        assert!((cam.pixels_per_metre(z) / cam.pixels_per_metre(0.0) - 0.6 / (0.6 - z)).abs() < 1e-12);
    }
    // Extent and height are honoured by other settings too.
    let wide = Camera::new(200, 100, 0.5, 1.0);
    let l = wide.pixel_to_table([-0.5, 49.5]);
    let r = wide.pixel_to_table([199.5, 49.5]);
    assert!((r[0] - l[0] - 0.5).abs() < 1e-12);
    let t = wide.pixel_to_table([99.5, -0.5]);
    let b = wide.pixel_to_table([99.5, 99.5]);
    assert!((t[1] - b[1] - 0.25).abs() < 1e-12, "square pixels: height extent is half the width extent");
}

#[test]
fn image_angles_map_to_world_azimuths_and_back() {
    let cam = camera();
    for k in 0..72 {
        let azimuth = TAU * k as f64 / 72.0 + 0.013;
        // Measure the image angle of a world direction the way vision does: atan2(d_row, d_col).
        let p0 = [0.012, -0.021, 0.05];
        let p1 = [p0[0] + 0.01 * azimuth.cos(), p0[1] + 0.01 * azimuth.sin(), 0.05];
        let (a, b) = (cam.world_to_pixel(p0).unwrap(), cam.world_to_pixel(p1).unwrap());
        let theta_img = (b[1] - a[1]).atan2(b[0] - a[0]);
        let back = cam.image_angle_to_azimuth(theta_img);
        assert!((0.0..TAU).contains(&back));
        let err = (back - azimuth.rem_euclid(TAU)).abs();
        assert!(err.min(TAU - err) < 1e-9, "azimuth {azimuth}: got {back}");
        let img = cam.azimuth_to_image_angle(azimuth);
        assert!(img > -PI && img <= PI);
        let err = (img - theta_img).abs();
        assert!(err.min(TAU - err) < 1e-9, "image angle {theta_img}: got {img}");
    }
    // Known directions: image right is azimuth 0, image up (row decreasing) is +y (π/2).
    assert!(cam.image_angle_to_azimuth(0.0).abs() < 1e-15);
    assert!((cam.image_angle_to_azimuth(-PI / 2.0) - PI / 2.0).abs() < 1e-15);
}
