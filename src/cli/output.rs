//! What the commands print on stdout.

use std::io::Write as _;
use std::path::Path;

use preshape::experiment::report::Summary;

use super::CliError;

/// Prints `text` and a newline on stdout; a closed pipe is [`CliError::ClosedPipe`].
pub fn line(text: &str) -> Result<(), CliError> {
    writeln!(std::io::stdout().lock(), "{text}").map_err(|e| match e.kind() {
        std::io::ErrorKind::BrokenPipe => CliError::ClosedPipe,
        _ => CliError::Stdout(e),
    })
}

/// Prints `value` as pretty JSON.
pub fn json(value: &serde_json::Value) -> Result<(), CliError> {
    line(&serde_json::to_string_pretty(value).map_err(|e| CliError::Encode(e.to_string()))?)
}

/// The table of figures per condition, the timing line and where the files are.
pub fn summary(summary: &Summary, out: &Path) -> Result<(), CliError> {
    line(&format!(
        "{:<16} {:>5} {:>9} {:>10} {:>11} {:>10} {:>9} {:>10}",
        "condition", "n", "good", "mu0 med", "probes avg", "long", "held", "lift agr"
    ))?;
    for (name, f) in &summary.conditions {
        line(&format!(
            "{:<16} {:>5} {:>9.3} {:>10} {:>11.2} {:>10.3} {:>9} {:>10}",
            name,
            f.n,
            f.good_rate,
            f.mu0_median.map_or("inf".into(), |m| format!("{m:.3}")),
            f.probes_mean,
            f.long_rate,
            f.held_rate.map_or("-".into(), |h| format!("{h:.3}")),
            f.lift_agreement.map_or("-".into(), |h| format!("{h:.3}")),
        ))?;
    }
    let t = &summary.timing;
    line(&format!(
        "{:.1} s wall, {:.1} grasps/s; per episode: render {:.1} ms, vision {:.1} ms, learn {:.1} ms, physics {:.1} ms",
        t.wall_s, t.episodes_per_s, t.render_ms, t.vision_ms, t.learn_ms, t.physics_ms
    ))?;
    let s = &t.world_steps;
    if s.total > 0.0 {
        line(&format!(
            "world steps per grasp: {:.0} (pre-shape {:.0}, approaches {:.0}, probes {:.0}, lift {:.0}); {:.1} µs of physics per step",
            s.total, s.preshape, s.approach, s.probe, s.lift, s.physics_us_per_step
        ))?;
    }
    line(&format!("results in {}", out.display()))
}
