//! The subcommands as library functions: each takes the validated scene and
//! its arguments, runs, writes its files and prints its result.

use std::path::Path;

use image::GrayImage;

use super::episode::{finger_set, Phase, Pipeline};
use super::figures::{features_sheet, grasp_picture};
use super::inputs::{load_hand, load_image, ImageInputError};
use super::online::{learner_summary, run_online, ONLINE};
use super::output::{ensure_dir, ensure_parent, write_png_atomic, OutLock, OutputError, RUN_FILES};
use super::report::{timing_summary, write_reports, ConditionGroup, Summary};
use crate::cue::{Decision, Preshape, VisualCue};
use crate::hand::HandError;
use crate::learn::FingerClass;
use crate::rng::Stage;
use crate::scene::{Scene, SceneError};
use crate::vision::Measurements;
use crate::world::Category;

/// Prints a line of results to stdout; a closed pipe (`preshape … | head`)
/// ends the program quietly instead of panicking.
macro_rules! emit {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        if let Err(e) = writeln!(std::io::stdout().lock(), $($arg)*) {
            if e.kind() == std::io::ErrorKind::BrokenPipe {
                std::process::exit(0);
            }
        }
    }};
}

/// Why a command failed: bad input (exit code 2) or a failed run (exit code 1).
#[derive(Debug, thiserror::Error)]
pub enum CommandError {
    /// The scene could not be loaded (bad input).
    #[error(transparent)]
    Scene(#[from] SceneError),
    /// The hand model could not be loaded (bad input).
    #[error(transparent)]
    Hand(#[from] HandError),
    /// An input image could not be used (bad input).
    #[error(transparent)]
    Image(#[from] ImageInputError),
    /// `learn --resume` does not match the state in `--out` (bad input).
    #[error(transparent)]
    Resume(#[from] super::online::ResumeError),
    /// An output could not be written: bad input when the location is unusable
    /// (not a regular file or directory, locked, not writable), a failed run otherwise.
    #[error(transparent)]
    Output(#[from] OutputError),
    /// The input was unusable: the message names the file, key and problem.
    #[error("{0}")]
    BadInput(String),
    /// The run itself failed (I/O, an internal error).
    #[error("{0}")]
    Run(String),
}

impl CommandError {
    /// The process exit code: 2 for bad input, 1 for a failed run.
    pub fn exit_code(&self) -> u8 {
        match self {
            Self::Scene(_) | Self::Hand(_) | Self::Image(_) | Self::Resume(_) | Self::BadInput(_) => 2,
            Self::Output(e) if e.is_bad_input() => 2,
            Self::Output(_) | Self::Run(_) => 1,
        }
    }
}

/// A bad-input error from anything printable.
pub fn bad_input(e: impl std::fmt::Display) -> CommandError {
    CommandError::BadInput(e.to_string())
}

/// A run error from anything printable.
pub fn run_err(e: impl std::fmt::Display) -> CommandError {
    CommandError::Run(e.to_string())
}

/// Options shared by every command.
#[derive(Debug, Clone, Default)]
pub struct RunOptions {
    /// Hide progress bars.
    pub quiet: bool,
    /// The hand's URDF (`None`: the embedded model).
    pub urdf: Option<std::path::PathBuf>,
}

fn pipeline<'a>(scene: &'a Scene, opts: &RunOptions, seed: u64) -> Result<Pipeline<'a>, CommandError> {
    let mut p = Pipeline::new(scene, seed)?;
    if let Some(path) = &opts.urdf {
        p.hand = load_hand(path)?;
    }
    Ok(p)
}

/// `preshape grasp`: one grasp of one object; prints the outcome.
#[allow(clippy::too_many_arguments)]
pub fn grasp(
    scene: &Scene,
    opts: &RunOptions,
    object: Category,
    fingers: u8,
    azimuth_deg: Option<f64>,
    seed: u64,
    json: bool,
    render: Option<&Path>,
) -> Result<(), CommandError> {
    if azimuth_deg.is_some_and(|a| !a.is_finite()) {
        return Err(bad_input("--azimuth must be a finite number of degrees"));
    }
    let p = pipeline(scene, opts, seed)?;
    let trial = p.trial(Phase::Train.key(0), Some(object));
    let class = if fingers == 3 { FingerClass::Three } else { FingerClass::Two };
    let random_az = {
        use rand::RngExt;
        p.rng(trial.key, Stage::Cue).random::<f64>() * std::f64::consts::TAU
    };
    let azimuth = azimuth_deg.map_or(random_az, f64::to_radians).rem_euclid(std::f64::consts::TAU);
    let decision = Decision::fixed(Preshape { class, azimuth, cued: false, feature_id: None });
    let g = p.grasp(&trial, &decision.preshape).map_err(run_err)?;
    let rec = p.record("grasp", 0, &trial, &decision, &g, 0.0);
    let o = &g.outcome;
    let contacts: Vec<serde_json::Value> = o
        .contacts
        .iter()
        .map(|c| serde_json::json!({"finger": c.finger, "position": c.position, "normal": c.normal, "force": c.force}))
        .collect();
    let value = serde_json::json!({
        "object": trial.object.category,
        "fingers": fingers,
        "controller": finger_set(class).name(),
        "seed": seed,
        "initial_azimuth_deg": rec.initial_azimuth_deg,
        "final_azimuth_deg": rec.final_azimuth_deg,
        "probes": o.probes,
        "mu0": rec.mu0,
        "mu0_infinite": rec.mu0_infinite,
        "epsilon": o.epsilon,
        "epsilon_res": o.epsilon_res,
        "converged": o.converged,
        "status": rec.status,
        "held": rec.held,
        "lift": g.lift.as_ref().map(|l| serde_json::json!({
            "held": l.held,
            "predicted_held": rec.lift_predicted,
            "mu_lift": rec.mu_lift,
            "rise_mm": l.rise * 1e3,
            "slip_mm": l.slip * 1e3,
            "rotation_deg": l.rotation.to_degrees(),
            "penetration_mm": l.penetration * 1e3,
            "grip_force_held_n": l.grip_force_held,
            "grip": l.grip,
            "center_of_mass": l.center_of_mass,
            "load_n": l.load,
        })),
        "link_contacts": g.link_contacts,
        "object_shift_mm": rec.object_shift_mm,
        "contacts": contacts,
        "object_spec": trial.object,
        "trace": o.trace,
        "timing_ms": rec.timing_ms,
    });
    if let Some(path) = render {
        ensure_parent(path)?;
        let pic = grasp_picture(&trial.image, p.renderer.camera(), &trial.object, &o.contacts, o.final_azimuth);
        write_png_atomic(path, &pic)?;
    }
    if json {
        emit!("{}", serde_json::to_string_pretty(&value).map_err(run_err)?);
    } else {
        let mu0 = rec.mu0.map_or("inf".to_string(), |m| format!("{m:.3}"));
        emit!(
            "{} with {} fingers: {} after {} probes, mu0 = {mu0}, theta_H = {}, held = {}",
            trial.object.category,
            fingers,
            rec.status,
            o.probes,
            rec.final_azimuth_deg.map_or("-".into(), |a| format!("{a:.1} deg")),
            rec.held.map_or("-".into(), |h| h.to_string()),
        );
    }
    Ok(())
}

fn print_summary(summary: &Summary, out: &Path) {
    emit!(
        "{:<16} {:>5} {:>9} {:>10} {:>11} {:>10} {:>9} {:>10}",
        "condition",
        "n",
        "good",
        "mu0 med",
        "probes avg",
        "long",
        "held",
        "lift agr"
    );
    for (name, f) in &summary.conditions {
        emit!(
            "{:<16} {:>5} {:>9.3} {:>10} {:>11.2} {:>10.3} {:>9} {:>10}",
            name,
            f.n,
            f.good_rate,
            f.mu0_median.map_or("inf".into(), |m| format!("{m:.3}")),
            f.probes_mean,
            f.long_rate,
            f.held_rate.map_or("-".into(), |h| format!("{h:.3}")),
            f.lift_agreement.map_or("-".into(), |h| format!("{h:.3}")),
        );
    }
    let t = &summary.timing;
    emit!(
        "{:.1} s wall, {:.1} grasps/s; per episode: render {:.1} ms, vision {:.1} ms, learn {:.1} ms, physics {:.1} ms",
        t.wall_s,
        t.episodes_per_s,
        t.render_ms,
        t.vision_ms,
        t.learn_ms,
        t.physics_ms
    );
    emit!("results in {}", out.display());
}

/// `preshape haptic`.
/// `preshape scene`: prints the resolved scene (the embedded defaults, `--scene` and every
/// `--set`) as TOML with every key and its value; the output is itself a valid scene file
/// that reproduces the same runs.
pub fn scene(scene: &Scene) -> Result<(), CommandError> {
    let text = toml::to_string(scene).map_err(run_err)?;
    emit!(
        "# The resolved scene: every key with its value (SI units: m, kg, s, N; angles in the\n\
         # keys that end in _deg are degrees). Each key's meaning and range is documented on its\n\
         # field in src/<module>/params.rs. Use this file as --scene to reproduce the same runs.\n\n{text}"
    );
    Ok(())
}

pub fn haptic(scene: &Scene, opts: &RunOptions, episodes: u64, seed: u64, out: &Path) -> Result<(), CommandError> {
    let p = pipeline(scene, opts, seed)?;
    let _lock = OutLock::acquire_for(out, &RUN_FILES)?;
    let summary = super::haptic::run_haptic(&p, opts, episodes, out)?;
    print_summary(&summary, out);
    Ok(())
}

/// Draws the strongest learned features of both classes on example images into `out/features.png`.
pub fn write_features_png(
    p: &Pipeline<'_>,
    cue: &VisualCue,
    images: &[GrayImage],
    out: &Path,
) -> Result<(), CommandError> {
    let examples: Vec<(GrayImage, Measurements)> =
        images.iter().filter_map(|im| Measurements::new(im, &p.scene.vision).ok().map(|m| (im.clone(), m))).collect();
    let summaries = cue.learner.summaries();
    let mut chosen = Vec::new();
    for class in FingerClass::ALL {
        let mut top: Vec<_> = summaries.iter().filter(|s| s.class == class && s.ksd > 0.0).collect();
        top.sort_by(|a, b| b.times_chosen.cmp(&a.times_chosen).then(b.ksd.total_cmp(&a.ksd)));
        chosen.extend(top.into_iter().take(4).map(|s| &s.structure));
    }
    let sheet = features_sheet(&chosen, &examples, 4);
    Ok(write_png_atomic(&out.join("features.png"), &sheet)?)
}

/// `preshape learn`: `episodes` on-line episodes into `out`, checkpointed every
/// `checkpoint_every` episodes (every few seconds when `None`); with `resume`,
/// continued from the state in `out`. Timing covers the episodes this process ran.
#[allow(clippy::too_many_arguments)]
pub fn learn(
    scene: &Scene,
    opts: &RunOptions,
    episodes: u64,
    seed: u64,
    out: &Path,
    resume: bool,
    checkpoint_every: Option<u64>,
) -> Result<(), CommandError> {
    if checkpoint_every == Some(0) {
        return Err(bad_input("--checkpoint-every must be at least 1"));
    }
    let p = pipeline(scene, opts, seed)?;
    let _lock = OutLock::acquire_for(out, &RUN_FILES)?;
    let t0 = std::time::Instant::now();
    let run = run_online(&p, opts, episodes, out, resume, checkpoint_every)?;
    let recs = &run.records;
    let all = ConditionGroup { name: ONLINE.into(), records: recs.iter().collect() };
    let n = recs.len();
    let first = ConditionGroup { name: format!("{ONLINE}_first100"), records: recs.iter().take(100).collect() };
    let last = ConditionGroup {
        name: format!("{ONLINE}_last100"),
        records: recs.iter().skip(n.saturating_sub(100)).collect(),
    };
    let hist = [ConditionGroup { name: ONLINE.into(), records: recs.iter().collect() }];
    let curve = [ConditionGroup { name: ONLINE.into(), records: recs.iter().collect() }];
    let timing = timing_summary(&recs[run.resumed..], t0.elapsed().as_secs_f64());
    let summary = write_reports(
        out,
        &[all, first, last],
        &hist,
        &curve,
        &scene.metrics,
        timing,
        Some(learner_summary(&run.cue)),
    )?;
    write_features_png(&p, &run.cue, &run.examples, out)?;
    print_summary(&summary, out);
    Ok(())
}

/// `preshape compare`.
pub fn compare(
    scene: &Scene,
    opts: &RunOptions,
    train: u64,
    test: u64,
    seed: u64,
    out: &Path,
) -> Result<(), CommandError> {
    let p = pipeline(scene, opts, seed)?;
    let _lock = OutLock::acquire_for(out, &RUN_FILES)?;
    let summary = super::compare::run_compare(&p, opts, train, test, out)?;
    print_summary(&summary, out);
    Ok(())
}

/// The most images `render --count` lays out (all are held in memory).
pub const MAX_RENDER_COUNT: u32 = 1024;

/// `preshape render`: one image, or `count` images as a contact sheet.
pub fn render(
    scene: &Scene,
    opts: &RunOptions,
    object: Option<Category>,
    seed: u64,
    count: u32,
    out: &Path,
) -> Result<(), CommandError> {
    if !(1..=MAX_RENDER_COUNT).contains(&count) {
        return Err(bad_input(format!("--count must be in [1, {MAX_RENDER_COUNT}], got {count}")));
    }
    let p = pipeline(scene, opts, seed)?;
    let images: Vec<GrayImage> = (0..count as u64).map(|i| p.trial(Phase::Train.key(i), object).image).collect();
    let img = if count == 1 {
        images.into_iter().next().expect("one image")
    } else {
        crate::render::contact_sheet(&images, (count as f64).sqrt().ceil() as u32)
    };
    ensure_parent(out)?;
    write_png_atomic(out, &img)?;
    emit!("wrote {} ({}x{})", out.display(), img.width(), img.height());
    Ok(())
}

/// `preshape gallery`: the reference pictures of `renders/`.
pub fn gallery(scene: &Scene, opts: &RunOptions, seed: u64, out: &Path) -> Result<(), CommandError> {
    let p = pipeline(scene, opts, seed)?;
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
        let g = p.grasp(&trial, &preshape).map_err(run_err)?;
        let o = &g.outcome;
        let pic = grasp_picture(&trial.image, p.renderer.camera(), &trial.object, &o.contacts, o.final_azimuth);
        let name = format!("grasp_{cat}.png");
        write_png_atomic(&out.join(&name), &pic)?;
    }
    let trial = p.trial(Phase::Train.key(2), Some(Category::Cube));
    let m = Measurements::new(&trial.image, &scene.vision).map_err(run_err)?;
    write_png_atomic(&out.join("salient.png"), &crate::vision::draw::draw_salient(&trial.image, &m, 4))?;
    emit!("wrote the gallery into {}", out.display());
    Ok(())
}

/// `preshape features`: salient points of an image (of at most `max_pixels`
/// pixels, checked from its header before decoding), counted and optionally drawn.
pub fn features(
    scene: &Scene,
    _opts: &RunOptions,
    image: &Path,
    max_pixels: u64,
    out: Option<&Path>,
    json: bool,
) -> Result<(), CommandError> {
    let img = load_image(image, max_pixels)?;
    let m = Measurements::new(&img, &scene.vision).map_err(|e| bad_input(format!("{}: {e}", image.display())))?;
    use crate::vision::SalientKind;
    let counts = [SalientKind::Edgel, SalientKind::Blob, SalientKind::Corner].map(|k| m.count(k));
    if let Some(path) = out {
        ensure_parent(path)?;
        let pic = crate::vision::draw::draw_salient(&img, &m, 4);
        write_png_atomic(path, &pic)?;
    }
    if json {
        let v = serde_json::json!({
            "image": image.display().to_string(),
            "width": img.width(), "height": img.height(),
            "edgels": counts[0], "blobs": counts[1], "corners": counts[2],
            "points": m.salient_points(),
        });
        emit!("{}", serde_json::to_string_pretty(&v).map_err(run_err)?);
    } else {
        emit!("{}: {} edgels, {} blobs, {} corners", image.display(), counts[0], counts[1], counts[2]);
    }
    Ok(())
}
