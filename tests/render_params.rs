//! Bad render settings are rejected with the offending key and a clear message.

use preshape::object::{Category, ObjectParams, ObjectSpec};
use preshape::params::Validate;
use preshape::render::{render_object, RenderParams, Renderer};
use preshape::rng::{stream, Stage};

fn rejected(p: RenderParams, key: &str, words: &str) {
    let err = p.validate().expect_err(key);
    assert_eq!(err.key, key, "{err}");
    assert!(err.to_string().contains(words), "{err}");
    let via_renderer = Renderer::new(&p).expect_err(key);
    assert_eq!(via_renderer, err);
}

#[test]
fn bad_settings_are_rejected_with_key_and_reason() {
    let d = RenderParams::default;
    rejected(RenderParams { width: 0, ..d() }, "width", "got 0");
    rejected(RenderParams { height: 0, ..d() }, "height", "got 0");
    rejected(RenderParams { light_elevation_deg: 0.0, ..d() }, "light_elevation_deg", "above the horizon");
    rejected(RenderParams { light_elevation_deg: -20.0, ..d() }, "light_elevation_deg", "above the horizon");
    rejected(RenderParams { light_elevation_deg: f64::NAN, ..d() }, "light_elevation_deg", "above the horizon");
    rejected(RenderParams { light_elevation_deg: 95.0, ..d() }, "light_elevation_deg", "[5, 90]");
    rejected(RenderParams { noise_sigma: -0.01, ..d() }, "noise_sigma", "got -0.01");
    rejected(RenderParams { supersample: 0, ..d() }, "supersample", "[1, 8]");
    rejected(RenderParams { camera_height_m: 0.0, ..d() }, "camera_height_m", "got 0");
    rejected(RenderParams { table_extent_m: -0.2, ..d() }, "table_extent_m", "got -0.2");
    rejected(RenderParams { blur_sigma: -1.0, ..d() }, "blur_sigma", "got -1");
    rejected(RenderParams { ambient: 0.0, light_intensity: 0.0, ..d() }, "light_intensity", "black");
    rejected(RenderParams { table_albedo: 1.5, ..d() }, "table_albedo", "got 1.5");
    rejected(RenderParams { texture_scale_m: 0.0, ..d() }, "texture_scale_m", "positive");
    rejected(
        RenderParams { light_elevation_deg: 10.0, area_light_radius_deg: 12.0, ..d() },
        "area_light_radius_deg",
        "below the horizon",
    );
    rejected(RenderParams { area_light_samples: 0, ..d() }, "area_light_samples", "[1, 64]");
}

#[test]
fn errors_name_the_scene_key_once_prefixed_and_render_object_refuses() {
    let p = RenderParams { width: 0, ..RenderParams::default() };
    let err = p.validate().unwrap_err().within("render");
    assert_eq!(err.key, "render.width");
    let o = ObjectSpec::sample_category(&ObjectParams::default(), Category::Cube, &mut stream(0, 0, Stage::Object));
    assert!(render_object(&o, &p, &mut stream(0, 0, Stage::Render)).is_err());
}

#[test]
fn scene_toml_keeps_the_scripted_keys_and_rejects_unknown_ones() {
    let p: RenderParams = toml::from_str(
        "width = 96\nheight = 64\nnoise_sigma = 0.03\nlight_azimuth_deg = 10.0\nlight_elevation_deg = 60.0\n",
    )
    .unwrap();
    assert_eq!((p.width, p.height, p.noise_sigma), (96, 64, 0.03));
    assert_eq!(p.supersample, 2, "unspecified keys take their defaults");
    p.validate().unwrap();
    assert!(toml::from_str::<RenderParams>("widht = 96\n").is_err());
}
