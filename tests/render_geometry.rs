//! The tracer against closed-form geometry: silhouettes under the pinhole, shadows under
//! the light, and agreement of the closed-form ray casts with parry's own `RayCast`.

use preshape::object::{Category, ObjectParams, ObjectSpec};
use preshape::render::projection::{
    coverage_iou, polygon_coverage, shadow_polygon, signed_distance_convex, silhouette_polygon,
};
use preshape::render::target::TracedObject;
use preshape::render::{RenderParams, Renderer};
use preshape::rng::{stream, Stage};

fn object(cat: Category, seed: u64) -> ObjectSpec {
    ObjectSpec::sample_category(&ObjectParams::default(), cat, &mut stream(seed, 0, Stage::Object))
}

fn clean() -> RenderParams {
    RenderParams { noise_sigma: 0.0, blur_sigma: 0.0, ..RenderParams::default() }
}

#[test]
fn silhouette_matches_the_perspective_projection_of_the_prism() {
    let renderer = Renderer::new(&clean()).unwrap();
    let cam = renderer.camera();
    for cat in Category::ALL {
        for seed in 0..4 {
            let o = object(cat, seed);
            let rendered = renderer.silhouette(&o);
            let poly = silhouette_polygon(&o, cam);
            let analytic = polygon_coverage(&poly, cam.width(), cam.height(), 8);
            let iou = coverage_iou(&rendered, &analytic);
            assert!(iou >= 0.97, "{cat} seed {seed}: IoU {iou}");
            // The footprint alone (what an orthographic camera would see) is measurably smaller:
            // the top face of a 50 mm prism seen from 0.6 m is ~9 % larger in each direction.
            let rendered_area: f32 = rendered.as_raw().iter().sum();
            let analytic_area: f32 = analytic.as_raw().iter().sum();
            let footprint_area = o.section_area() * cam.pixels_per_metre(0.0).powi(2);
            assert!((rendered_area / analytic_area - 1.0).abs() < 0.01, "{cat}: {rendered_area} vs {analytic_area}");
            assert!(
                rendered_area as f64 > 1.1 * footprint_area,
                "{cat}: {rendered_area} vs footprint {footprint_area}"
            );
        }
    }
}

#[test]
fn the_traced_image_is_proper_not_mirrored() {
    // An object placed at +x, +y in the world appears right of and above the image centre.
    let renderer = Renderer::new(&clean()).unwrap();
    let mut o = object(Category::Cube, 3);
    o.center = [0.03, 0.02];
    let cov = renderer.silhouette(&o);
    let (mut m, mut sx, mut sy) = (0.0f64, 0.0f64, 0.0f64);
    for (x, y, p) in cov.enumerate_pixels() {
        m += p[0] as f64;
        sx += p[0] as f64 * x as f64;
        sy += p[0] as f64 * y as f64;
    }
    let expected = renderer.camera().world_to_pixel([0.03, 0.02, o.height / 2.0]).unwrap();
    let [cx, cy] = renderer.camera().principal_point();
    assert!(sx / m > cx + 10.0 && sy / m < cy - 5.0);
    assert!((sx / m - expected[0]).abs() < 1.0 && (sy / m - expected[1]).abs() < 1.0, "{sx} {sy}");
}

/// Table pixels (no camera ray hits the object) classified by the analytic shadow polygon:
/// (shadow core, lit) pixel indices, each at least `margin_m` from the shadow boundary.
fn shadow_and_lit(renderer: &Renderer, o: &ObjectSpec, margin_m: f64) -> (Vec<usize>, Vec<usize>) {
    let cam = renderer.camera();
    let shadow = shadow_polygon(o, renderer.params().light_direction());
    let cov = renderer.silhouette(o);
    let (mut core, mut lit) = (Vec::new(), Vec::new());
    for (i, c) in cov.as_raw().iter().enumerate() {
        let (x, y) = ((i as u32 % cam.width()) as f64, (i as u32 / cam.width()) as f64);
        // No object ray in this pixel or its neighbours.
        let near_object = [(-1i64, 0i64), (1, 0), (0, -1), (0, 1)].iter().any(|(dx, dy)| {
            let (nx, ny) = (x as i64 + dx, y as i64 + dy);
            nx >= 0
                && ny >= 0
                && nx < cam.width() as i64
                && ny < cam.height() as i64
                && cov.get_pixel(nx as u32, ny as u32)[0] > 0.0
        });
        if *c > 0.0 || near_object {
            continue;
        }
        let d = signed_distance_convex(&shadow, cam.pixel_to_table([x, y]));
        if d < -margin_m {
            core.push(i);
        } else if d > margin_m {
            lit.push(i);
        }
    }
    (core, lit)
}

#[test]
fn the_shadow_is_where_the_light_puts_it() {
    for (cat, az, el) in
        [(Category::Cube, 30.0, 55.0), (Category::Triangle, 150.0, 40.0), (Category::Cylinder, 260.0, 65.0)]
    {
        let params = RenderParams { light_azimuth_deg: az, light_elevation_deg: el, texture_amplitude: 0.0, ..clean() };
        let renderer = Renderer::new(&params).unwrap();
        let o = object(cat, 11);
        let img = renderer.trace(&o, &mut stream(11, 0, Stage::Render)).radiance;
        let px = img.as_raw();
        let margin = 1.0 / renderer.camera().pixels_per_metre(0.0); // one pixel
        let (core, lit) = shadow_and_lit(&renderer, &o, margin);
        assert!(core.len() > 200 && lit.len() > 5000, "{cat}: {} {}", core.len(), lit.len());
        let contrast = params.table_shadow_contrast() as f32;
        let darkest_lit = lit.iter().map(|&i| px[i]).fold(f32::INFINITY, f32::min);
        let brightest_shadow = core.iter().map(|&i| px[i]).fold(f32::NEG_INFINITY, f32::max);
        assert!(brightest_shadow <= darkest_lit - contrast + 1e-4, "{cat}: {brightest_shadow} vs {darkest_lit}");

        // The dark table region, found by intensity alone, is the analytic shadow polygon's
        // table part, and lies on the side away from the light.
        let cam = renderer.camera();
        let shadow = shadow_polygon(&o, params.light_direction());
        let cov = renderer.silhouette(&o);
        let threshold = darkest_lit - contrast / 2.0;
        let (mut inter, mut union, mut sx, mut sy, mut n) = (0, 0, 0.0, 0.0, 0.0);
        for (i, (&v, &c)) in px.iter().zip(cov.as_raw()).enumerate() {
            if c > 0.0 {
                continue;
            }
            let p = [(i as u32 % cam.width()) as f64, (i as u32 / cam.width()) as f64];
            let dark = v < threshold;
            let analytic = signed_distance_convex(&shadow, cam.pixel_to_table(p)) <= 0.0;
            inter += (dark && analytic) as u32;
            union += (dark || analytic) as u32;
            if dark {
                let w = cam.pixel_to_table(p);
                sx += w[0];
                sy += w[1];
                n += 1.0;
            }
        }
        let iou = inter as f64 / union as f64;
        assert!(iou > 0.9, "{cat}: shadow IoU {iou}");
        let dir = (sy / n - o.center[1]).atan2(sx / n - o.center[0]).to_degrees();
        let away = (dir - (az + 180.0)).rem_euclid(360.0);
        let away = away.min(360.0 - away);
        assert!(away < 10.0, "{cat}: shadow centroid at {dir} deg, light at {az} deg");
    }
}

#[test]
fn textured_shadow_keeps_its_contrast_on_average() {
    let params = clean();
    let renderer = Renderer::new(&params).unwrap();
    let o = object(Category::Cube, 5);
    let img = renderer.trace(&o, &mut stream(5, 0, Stage::Render)).radiance;
    let (core, lit) = shadow_and_lit(&renderer, &o, 1.0 / renderer.camera().pixels_per_metre(0.0));
    let mean = |ix: &[usize]| ix.iter().map(|&i| img.as_raw()[i] as f64).sum::<f64>() / ix.len() as f64;
    let diff = mean(&lit) - mean(&core);
    let contrast = params.table_shadow_contrast();
    assert!((diff / contrast - 1.0).abs() < 0.03, "lit − shadow = {diff}, configured {contrast}");
}

#[test]
fn soft_shadow_edges_from_the_area_light() {
    let hard = Renderer::new(&RenderParams { texture_amplitude: 0.0, ..clean() }).unwrap();
    let soft = Renderer::new(&RenderParams {
        texture_amplitude: 0.0,
        area_light_radius_deg: 5.0,
        area_light_samples: 8,
        ..clean()
    })
    .unwrap();
    let o = object(Category::Cube, 2);
    let count_penumbra = |r: &Renderer| {
        let img = r.trace(&o, &mut stream(2, 0, Stage::Render)).radiance;
        let cov = r.silhouette(&o);
        let p = r.params();
        let (lit, dark) =
            (p.table_albedo * (p.ambient + p.light_intensity * p.light_direction()[2]), p.table_albedo * p.ambient);
        img.as_raw()
            .iter()
            .zip(cov.as_raw())
            .filter(|(v, c)| {
                **c == 0.0 && (**v as f64) > dark + 0.1 * (lit - dark) && (**v as f64) < lit - 0.1 * (lit - dark)
            })
            .count()
    };
    let (h, s) = (count_penumbra(&hard), count_penumbra(&soft));
    // Hard shadows: only pixels cut by the shadow edge are intermediate; the 5° disc widens
    // the penumbra to ~h·2ρ/sin(el) ≈ 10 mm ≈ 6 px at the far end of the shadow.
    assert!(s > 2 * h, "penumbra pixels: hard {h}, soft {s}");
}

/// Largest violation of the prism's own inequalities (inside: ≤ 0) at world point `p`,
/// from the sampled geometry (not from the parry shape).
fn prism_residual(o: &ObjectSpec, p: [f64; 3]) -> f64 {
    let vertical = (-p[2]).max(p[2] - o.height);
    let lateral = match &o.section {
        preshape::object::CrossSection::Circle(r) => (p[0] - o.center[0]).hypot(p[1] - o.center[1]) - r,
        preshape::object::CrossSection::Polygon(_) => signed_distance_convex(&o.world_vertices(), [p[0], p[1]]),
        preshape::object::CrossSection::Hull(_) => unreachable!("the procedural categories are prisms"),
    };
    vertical.max(lateral)
}

#[test]
fn closed_form_casts_are_exact_and_agree_with_parry_ray_casts() {
    use rand::RngExt;
    let mut rng = stream(9, 0, Stage::Render);
    for cat in Category::ALL {
        let o = object(cat, 21);
        let (fast, parry) = (TracedObject::new(&o), TracedObject::with_parry_casts(&o));
        let (mut both, mut disagree, mut normal_mismatch, mut worst, mut parry_off) = (0, 0, 0, 0.0f32, 0);
        let n = 4000;
        for _ in 0..n {
            // Rays from all directions of the upper hemisphere through the object's neighbourhood.
            let target = [
                o.center[0] + 0.08 * (rng.random::<f64>() - 0.5),
                o.center[1] + 0.08 * (rng.random::<f64>() - 0.5),
                o.height * rng.random::<f64>(),
            ];
            let (az, el) = (std::f64::consts::TAU * rng.random::<f64>(), (0.2 + 1.3 * rng.random::<f64>()));
            let d = [el.cos() * az.cos(), el.cos() * az.sin(), el.sin()];
            let origin = [0, 1, 2].map(|i| (target[i] + 0.3 * d[i]) as f32);
            let dir = [0, 1, 2].map(|i| -d[i] as f32);
            let (a, b) = (fast.cast(origin, dir, 1.0), parry.cast(origin, dir, 1.0));
            if let Some(a) = a {
                // The closed-form hit lies on the prism's surface (to f32 rounding).
                let p = [0, 1, 2].map(|i| origin[i] as f64 + a.distance as f64 * dir[i] as f64);
                let res = prism_residual(&o, p);
                assert!(res.abs() < 2e-6, "{cat}: hit {p:?} is {res} m off the surface");
            }
            match (a, b) {
                (Some(a), Some(b)) => {
                    both += 1;
                    let gap = (a.distance - b.distance).abs();
                    if gap > 5e-4 && cat != Category::Cylinder {
                        // Where the two disagree, parry's hit is the wrong one: off the prism, or
                        // beyond the closed form's (a first hit on the surface is the entry).
                        let q = [0, 1, 2].map(|i| origin[i] as f64 + b.distance as f64 * dir[i] as f64);
                        parry_off += 1;
                        assert!(
                            prism_residual(&o, q).abs() > 2e-6 || b.distance > a.distance,
                            "{cat}: parry hits the surface {gap} m before the closed form"
                        );
                    } else {
                        worst = worst.max(gap);
                    }
                    let cos = a.normal[0] * b.normal[0] + a.normal[1] * b.normal[1] + a.normal[2] * b.normal[2];
                    // Rays that meet an edge may report either adjacent face.
                    normal_mismatch += (cos < 0.999) as usize;
                }
                (None, None) => {}
                (None, Some(b)) if cat != Category::Cylinder => {
                    // A closed-form miss: parry's hit must lie off the prism.
                    let q = [0, 1, 2].map(|i| origin[i] as f64 + b.distance as f64 * dir[i] as f64);
                    let res = prism_residual(&o, q);
                    assert!(
                        res > 2e-6,
                        "{cat}: parry hits the prism where the closed form misses ({res} m, parry distance {})",
                        b.distance
                    );
                    disagree += 1;
                }
                _ => disagree += 1,
            }
        }
        assert!(both > 500, "{cat}: only {both} hits");
        // parry's f32 GJK cast is accurate to ~0.1 mm on the papers' polytopes (4 and 3 sides);
        // on prisms of 5 or more sides it lands off the surface or past the entry on 2–4 % of
        // these rays, with oblique normals, while every closed-form hit is on it (asserted above).
        let (polytope, few_sides) = match &o.section {
            preshape::object::CrossSection::Polygon(v) => (true, v.len() <= 4),
            _ => (false, false),
        };
        eprintln!("{cat}: {both} hits, {normal_mismatch} normals differ, {parry_off} parry hits off the prism, others within {worst} m");
        if polytope {
            assert!(worst < 5e-4, "{cat}: distances differ by up to {worst} m");
        }
        if few_sides {
            assert!(disagree <= n / 100, "{cat}: {disagree} hit/miss disagreements");
            assert_eq!(parry_off, 0, "{cat}");
            assert!(normal_mismatch <= both / 100, "{cat}: {normal_mismatch} normals differ");
        }
    }
}

/// The deviation from parry's `RayCast` is justified by this test: on polytopes both give
/// the same image; on the cylinder parry's GJK cast (f32) misses or hits millimetres off the
/// surface near the rim, so its silhouette fails the projection test the closed form passes.
#[test]
fn closed_form_images_match_parry_on_polytopes_and_beat_it_on_cylinders() {
    let renderer = Renderer::new(&clean()).unwrap();
    for cat in Category::ALL {
        let o = object(cat, 4);
        let a = renderer.trace(&o, &mut stream(4, 0, Stage::Render));
        let b = renderer.trace_target(&TracedObject::with_parry_casts(&o), &mut stream(4, 0, Stage::Render));
        let exact = polygon_coverage(&silhouette_polygon(&o, renderer.camera()), 128, 128, 8);
        let (iou_fast, iou_parry) = (coverage_iou(&a.coverage, &exact), coverage_iou(&b.coverage, &exact));
        eprintln!("{cat}: IoU with the projection: closed form {iou_fast:.4}, parry {iou_parry:.4}");
        assert!(iou_fast >= 0.97);
        if cat == Category::Cylinder {
            assert!(iou_fast > iou_parry + 0.02, "{cat}: {iou_fast} vs parry {iou_parry}");
        } else {
            assert!(coverage_iou(&a.coverage, &b.coverage) > 0.995);
            let mean_abs =
                a.radiance.as_raw().iter().zip(b.radiance.as_raw()).map(|(x, y)| (x - y).abs() as f64).sum::<f64>()
                    / a.radiance.as_raw().len() as f64;
            assert!(mean_abs < 1e-3, "{cat}: mean |Δ radiance| {mean_abs}");
        }
    }
}
