//! The single-shot commands as data: one grasp, rendered views, the gallery of reference
//! pictures, the salient points of an image. Each writes the files asked for and returns what
//! the caller shows; none prints.

use std::path::Path;

use image::GrayImage;
use serde_json::{json, Value};

use super::episode::{finger_set, Phase, Pipeline};
use super::error::ExperimentError;
use super::figures::grasp_picture;
use super::inputs::load_image;
use super::output::{ensure_dir, ensure_parent, write_png_atomic, OutLock};
use crate::angles::wrap_0_2pi;
use crate::cue::{Decision, Preshape};
use crate::learn::FingerClass;
use crate::object::Category;
use crate::rng::Stage;
use crate::vision::{Measurements, SalientKind, VisionParams};

/// The most images `render --count` lays out (all are held in memory).
pub const MAX_RENDER_COUNT: u32 = 1024;

/// What a command reports: a JSON document and the one-line summary of it.
#[derive(Debug, Clone)]
pub struct Report {
    /// Everything, as JSON.
    pub json: Value,
    /// A short human-readable line.
    pub line: String,
}

/// One grasp of a sampled `object` with `class` from `azimuth_deg` (random when `None`),
/// optionally drawn over its overhead view into `render`.
pub fn grasp(
    p: &Pipeline<'_>,
    object: Category,
    class: FingerClass,
    azimuth_deg: Option<f64>,
    render: Option<&Path>,
) -> Result<Report, ExperimentError> {
    if azimuth_deg.is_some_and(|a| !a.is_finite()) {
        return Err(ExperimentError::Argument("--azimuth must be a finite number of degrees".into()));
    }
    check_category(p, Some(object))?;
    let trial = p.trial(Phase::Train.key(0), Some(object));
    let random_az = {
        use rand::RngExt;
        p.rng(trial.key, Stage::Cue).random::<f64>() * std::f64::consts::TAU
    };
    let azimuth = wrap_0_2pi(azimuth_deg.map_or(random_az, f64::to_radians));
    let decision = Decision::fixed(Preshape { class, azimuth, cued: false, feature_id: None });
    let g = p.grasp(&trial, &decision.preshape).map_err(ExperimentError::Grasp)?;
    let rec = p.record("grasp", 0, &trial, &decision, &g, 0.0);
    let o = &g.outcome;
    let contacts: Vec<Value> = o
        .contacts
        .iter()
        .map(|c| json!({"finger": c.finger, "position": c.position, "normal": c.normal, "force": c.force}))
        .collect();
    let lift = g.lift.as_ref().map(|l| {
        json!({
            "held": l.held, "predicted_held": rec.lift_predicted, "mu_lift": rec.mu_lift,
            "rise_mm": l.rise * 1e3, "slip_mm": l.slip * 1e3, "rotation_deg": l.rotation.to_degrees(),
            "penetration_mm": l.penetration * 1e3, "grip_force_held_n": l.grip_force_held,
            "grip": l.grip, "center_of_mass": l.center_of_mass, "load_n": l.load,
        })
    });
    let value = json!({
        "object": trial.object.category, "fingers": class.fingers(), "controller": finger_set(class).name(),
        "seed": p.seed, "initial_azimuth_deg": rec.initial_azimuth_deg, "final_azimuth_deg": rec.final_azimuth_deg,
        "probes": o.probes, "mu0": rec.mu0, "mu0_infinite": rec.mu0_infinite, "epsilon": o.epsilon,
        "epsilon_res": o.epsilon_res, "converged": o.converged, "status": rec.status, "held": rec.held,
        "lift": lift, "link_contacts": g.link_contacts, "object_shift_mm": rec.object_shift_mm,
        "contacts": contacts, "object_spec": trial.object, "trace": o.trace, "world_steps": rec.world_steps,
        "timing_ms": rec.timing_ms,
    });
    if let Some(path) = render {
        ensure_parent(path)?;
        let pic = grasp_picture(&trial.image, p.renderer.camera(), &trial.object, &o.contacts, o.final_azimuth);
        write_png_atomic(path, &pic)?;
    }
    let mu0 = rec.mu0.map_or("inf".to_string(), |m| format!("{m:.3}"));
    let line = format!(
        "{} with {} fingers: {} after {} probes, mu0 = {mu0}, theta_H = {}, held = {}",
        trial.object.category,
        class.fingers(),
        rec.status,
        o.probes,
        rec.final_azimuth_deg.map_or("-".into(), |a| format!("{a:.1} deg")),
        rec.held.map_or("-".into(), |h| h.to_string()),
    );
    Ok(Report { json: value, line })
}

/// One overhead view, or `count` views as a contact sheet, into the PNG `out`; returns the
/// picture's size.
pub fn render(
    p: &Pipeline<'_>,
    object: Option<Category>,
    count: u32,
    out: &Path,
) -> Result<(u32, u32), ExperimentError> {
    if !(1..=MAX_RENDER_COUNT).contains(&count) {
        return Err(ExperimentError::Argument(format!("--count must be in [1, {MAX_RENDER_COUNT}], got {count}")));
    }
    check_category(p, object)?;
    let images: Vec<GrayImage> = (0..count as u64).map(|i| p.trial(Phase::Train.key(i), object).image).collect();
    let img = if count == 1 {
        images.into_iter().next().expect("one image")
    } else {
        crate::render::contact_sheet(&images, (count as f64).sqrt().ceil() as u32)
    };
    ensure_parent(out)?;
    write_png_atomic(out, &img)?;
    Ok((img.width(), img.height()))
}

/// `--object mesh` needs a scene that names mesh files.
fn check_category(p: &Pipeline<'_>, object: Option<Category>) -> Result<(), ExperimentError> {
    if object == Some(Category::Mesh) && p.scene.objects.meshes.is_empty() {
        return Err(ExperimentError::Argument("--object mesh needs a scene with objects.mesh files".into()));
    }
    Ok(())
}

/// The reference pictures of `renders/` into `out`.
pub fn gallery(p: &Pipeline<'_>, out: &Path) -> Result<(), ExperimentError> {
    ensure_dir(out)?;
    let names: Vec<String> = Category::ALL
        .iter()
        .flat_map(|c| [format!("{c}.png"), format!("grasp_{c}.png")])
        .chain(["contact_sheet.png".into(), "salient.png".into()])
        .collect();
    let _lock = OutLock::acquire_for(out, &names.iter().map(String::as_str).collect::<Vec<_>>())?;
    let save_gray = |name: &str, img: &GrayImage| write_png_atomic(&out.join(name), img);
    for cat in Category::ALL {
        save_gray(&format!("{cat}.png"), &p.trial(Phase::Train.key(0), Some(cat)).image)?;
    }
    let sheet: Vec<GrayImage> = (0..16).map(|i| p.trial(Phase::Train.key(i), None).image).collect();
    save_gray("contact_sheet.png", &crate::render::contact_sheet(&sheet, 4))?;
    for (cat, class) in [(Category::Cube, FingerClass::Two), (Category::Triangle, FingerClass::Three)] {
        let trial = p.trial(Phase::Train.key(1), Some(cat));
        let preshape = Preshape { class, azimuth: 0.3, cued: false, feature_id: None };
        let g = p.grasp(&trial, &preshape).map_err(ExperimentError::Grasp)?;
        let o = &g.outcome;
        let pic = grasp_picture(&trial.image, p.renderer.camera(), &trial.object, &o.contacts, o.final_azimuth);
        write_png_atomic(&out.join(format!("grasp_{cat}.png")), &pic)?;
    }
    let trial = p.trial(Phase::Train.key(2), Some(Category::Cube));
    let m = Measurements::new(&trial.image, &p.scene.vision)
        .map_err(|source| ExperimentError::Vision { file: "the gallery's cube view".into(), source })?;
    write_png_atomic(&out.join("salient.png"), &crate::vision::draw::draw_salient(&trial.image, &m, 4))?;
    Ok(())
}

/// The salient points of the image at `image` (of at most `max_pixels` pixels, checked from
/// its header before decoding), counted, and drawn into `out` when given.
pub fn features(
    vision: &VisionParams,
    image: &Path,
    max_pixels: u64,
    out: Option<&Path>,
) -> Result<Report, ExperimentError> {
    let img = load_image(image, max_pixels)?;
    let file = image.display().to_string();
    let m = Measurements::new(&img, vision).map_err(|source| ExperimentError::Vision { file: file.clone(), source })?;
    let counts = [SalientKind::Edgel, SalientKind::Blob, SalientKind::Corner].map(|k| m.count(k));
    if let Some(path) = out {
        ensure_parent(path)?;
        write_png_atomic(path, &crate::vision::draw::draw_salient(&img, &m, 4))?;
    }
    let json = json!({
        "image": file,
        "width": img.width(), "height": img.height(),
        "edgels": counts[0], "blobs": counts[1], "corners": counts[2],
        "points": m.salient_points(),
    });
    let line = format!("{file}: {} edgels, {} blobs, {} corners", counts[0], counts[1], counts[2]);
    Ok(Report { json, line })
}
