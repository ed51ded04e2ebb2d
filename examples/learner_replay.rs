//! Replays the learner of an on-line run without the physics: each episode's image is rendered
//! and measured again (deterministically, as in the run), the learner recommends, and the grasp
//! the run executed (class, azimuth and outcome read back from `episodes.jsonl`) is learned
//! from. A long run's learner cost can so be profiled in a fraction of the run's time, and two
//! builds of the learner can be checked for identical decisions on realistic data.
//!
//! ```text
//! cargo run --release --example learner_replay -- --log out/learn/episodes.jsonl \
//!     --scene scenes/piater2001.toml --seed 11 [--episodes N] [--window 500] [--timing FILE]
//! ```
//!
//! The replay is not the run itself: the log stores azimuths in degrees (converted back to
//! radians here, not always to the same bits) and the replayed learner's own recommendation is
//! overridden by the logged class and azimuth, so after the first episodes its state drifts
//! from the run's. It is deterministic, though: the same log and build give the same
//! `digest`, a hash of every recommendation (the decision and the recommended class's
//! measurements), learning report and of the final feature summaries, which
//! is what a comparison of two builds checks.

use std::io::{BufRead, Write};
use std::path::PathBuf;
use std::time::Instant;

use anyhow::{Context, Result};
use clap::Parser;
use preshape::cue::{Cue, GraspObservation};
use preshape::experiment::episode::{Phase, Pipeline};
use preshape::experiment::inputs::load_scene;
use preshape::experiment::online::new_cue;
use preshape::experiment::output::LogHash;
use preshape::experiment::EpisodeRecord;
use preshape::learn::FingerClass;
use preshape::rng::Stage;

#[derive(Parser)]
struct Args {
    /// The run's `episodes.jsonl`.
    #[arg(long)]
    log: PathBuf,
    /// The run's scene file (default: the embedded scene).
    #[arg(long)]
    scene: Option<PathBuf>,
    /// Scene overrides, as for the run.
    #[arg(long = "set")]
    set: Vec<String>,
    /// The run's seed.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Episodes to replay (default: the whole log).
    #[arg(long)]
    episodes: Option<usize>,
    /// Episodes per line of the timing table.
    #[arg(long, default_value_t = 500)]
    window: usize,
    /// Writes one line per episode: episode, learner ms (recommend + learn), learn ms, state features.
    #[arg(long)]
    timing: Option<PathBuf>,
}

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    if v.is_empty() {
        0.0
    } else {
        v[v.len() / 2]
    }
}

fn main() -> Result<()> {
    let args = Args::parse();
    let scene = load_scene(args.scene.as_deref(), &args.set)?;
    let p = Pipeline::new(&scene, args.seed)?;
    let mut cue = new_cue(&p).map_err(|e| anyhow::anyhow!("{e}"))?;
    let file = std::fs::File::open(&args.log).with_context(|| args.log.display().to_string())?;
    let mut records = Vec::new();
    for line in std::io::BufReader::new(file).lines() {
        let r: EpisodeRecord = serde_json::from_str(&line?)?;
        if r.condition == "online" {
            records.push(r);
        }
    }
    let n = args.episodes.unwrap_or(records.len()).min(records.len());
    let mut timing = args.timing.as_ref().map(std::fs::File::create).transpose()?;
    let mut digest = LogHash::new();
    let (mut total, mut learn) = (Vec::new(), Vec::new());
    let wall = Instant::now();
    println!("episodes       learner median  mean   (learn median  mean)   features 2/3  occurrences 2/3");
    for (i, r) in records.iter().take(n).enumerate() {
        let trial = p.trial(Phase::Train.key(i as u64), None);
        let view = trial.view();
        let mut decision = cue.recommend(&view, &mut p.rng(trial.key, Stage::Cue));
        let rec_ms = decision.learn_ms;
        if let Some(rec) = &decision.context.recommendation {
            // The decision and the recommended class's measurements (all of its features).
            let c = rec.class.index();
            let seen = (rec.class, rec.azimuth, rec.feature, rec.scores, rec.explored, &rec.measurements[c]);
            digest.update(serde_json::to_string(&seen)?.as_bytes());
        }
        // The grasp the run executed.
        decision.preshape.class = if r.fingers == 3 { FingerClass::Three } else { FingerClass::Two };
        decision.preshape.azimuth = r.initial_azimuth_deg.to_radians();
        let outcome =
            GraspObservation { final_azimuth: r.final_azimuth_deg.map(f64::to_radians), mu0: r.mu0, probes: r.probes };
        let learn_ms = cue.observe(&view, &decision, &outcome, &mut p.rng(trial.key, Stage::Learn));
        if let Some(report) = &cue.last_report {
            digest.update(serde_json::to_string(report)?.as_bytes());
        }
        total.push(rec_ms + learn_ms);
        learn.push(learn_ms);
        let sizes = |c: FingerClass| {
            let f = cue.learner.features(c);
            (f.len(), f.iter().map(|f| f.occurrences.len()).sum::<usize>())
        };
        let ((f2, o2), (f3, o3)) = (sizes(FingerClass::Two), sizes(FingerClass::Three));
        if let Some(t) = timing.as_mut() {
            writeln!(t, "{i} {:.4} {:.4} {f2} {f3} {o2} {o3}", rec_ms + learn_ms, learn_ms)?;
        }
        if (i + 1) % args.window == 0 || i + 1 == n {
            let a = total.len().saturating_sub(args.window.min(total.len()));
            let (w, l) = (&mut total[a..].to_vec(), &mut learn[a..].to_vec());
            let (mw, ml) = (w.iter().sum::<f64>() / w.len() as f64, l.iter().sum::<f64>() / l.len() as f64);
            println!(
                "{:5}-{:5}  {:8.3} {:8.3}   ({:8.3} {:8.3})   {f2:4} {f3:4}    {o2:7} {o3:7}",
                a,
                i,
                median(w),
                mw,
                median(l),
                ml
            );
        }
    }
    // The final state enters the digest through its summaries, which do not depend on how the
    // state is serialised.
    digest.update(serde_json::to_string(&cue.learner.summaries())?.as_bytes());
    let state = serde_json::to_string(&cue.learner)?;
    println!(
        "{n} episodes in {:.1} s; state {} bytes; digest {}",
        wall.elapsed().as_secs_f64(),
        state.len(),
        digest.hex()
    );
    Ok(())
}
