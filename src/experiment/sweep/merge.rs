//! Merging a sweep: per grid point and condition, each metric's mean over seeds with a
//! Student-t interval, its value over the pooled episodes with a seed-stratified bootstrap
//! interval, and for `compare` McNemar's paired test of `cued` against the better blind
//! controller on the same test objects (docs/sweeps.md). Missing and failed tasks are named
//! and left out; the rest is merged. Nothing here depends on timing, so a plan run on a
//! cluster and on this machine merge to the same bytes.

use std::collections::{BTreeMap, HashMap};
use std::path::Path;

use serde::{Deserialize, Serialize};

use super::error::SweepError;
use super::plan::{GridKey, Protocol, SweepPlan};
use super::run::{complete_records, task_dir, FAILED_FILE};
use super::stats::{mcnemar_exact, seed_interval, stratified_bootstrap, BOOTSTRAP_RESAMPLES};
use super::sweep_plot::sweep_png;
use crate::experiment::compare::TEST_CONDITIONS;
use crate::experiment::inputs::load_scene_settings;
use crate::experiment::metrics::{overall_figures, Figures};
use crate::experiment::output::{write_atomic, write_json_atomic, write_png_atomic, OutputError};
use crate::experiment::record::{EpisodeRecord, ONLINE};
use crate::experiment::report::Summary;
use crate::grading::MetricsParams;

/// The merged table.
pub const CSV_FILE: &str = "sweep.csv";
/// The merged figure.
pub const PNG_FILE: &str = "sweep.png";
/// The merged figures as JSON.
pub const SUMMARY_FILE: &str = "summary.json";

/// A merged metric: its name and how to read it off a condition's figures.
pub struct MetricDef {
    /// Column name.
    pub name: &'static str,
    /// The metric's value (`None` when it does not apply, e.g. no lift test ran).
    pub get: fn(&Figures) -> Option<f64>,
}

/// The merged metrics, in column order (an infinite μ0 median counts as ∞).
pub const METRICS: [MetricDef; 5] = [
    MetricDef { name: "good_rate", get: |f| Some(f.good_rate) },
    MetricDef { name: "mu0_median", get: |f| Some(f.mu0_median.unwrap_or(f64::INFINITY)) },
    MetricDef { name: "probes_mean", get: |f| Some(f.probes_mean) },
    MetricDef { name: "long_rate", get: |f| Some(f.long_rate) },
    MetricDef { name: "held_rate", get: |f| f.held_rate },
];

/// What the intervals are, as written into the CSV header and `summary.json`.
pub const INTERVALS: &str = "mean: the mean over seeds of each seed's value (its task's summary.json); \
seed_lo/seed_hi: 95 % Student-t interval of that mean over seeds (rates cut to [0, 1]); pooled: the value over all episodes of the \
grid point; boot_lo/boot_hi: 95 % percentile bootstrap interval of the pooled value, episodes resampled with \
replacement within each seed; mcnemar_p: exact two-sided McNemar test of cued against the better blind \
condition (by pooled good rate) over the same test objects; an empty field does not apply, inf is infinite";

/// One metric of one condition at one grid point (`None`/null: not applicable, or infinite).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MetricStats {
    /// Mean over seeds.
    pub mean: Option<f64>,
    /// 95 % Student-t interval over seeds (unbounded with one seed).
    pub seed_ci: Option<[f64; 2]>,
    /// Value over the pooled episodes.
    pub pooled: Option<f64>,
    /// 95 % seed-stratified bootstrap interval of the pooled value.
    pub bootstrap_ci: Option<[f64; 2]>,
}

/// One condition at one grid point.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ConditionStats {
    /// Seeds merged.
    pub seeds: usize,
    /// Episodes pooled.
    pub n: usize,
    /// Each metric of [`METRICS`] by name.
    pub metrics: BTreeMap<String, MetricStats>,
}

/// McNemar's exact test of `cued` against the better blind condition on the same objects.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PairedTest {
    /// The blind condition compared with (higher pooled good rate; `haptic2` on a tie).
    pub against: String,
    /// Test objects paired.
    pub pairs: u64,
    /// Objects where only `cued` was good.
    pub cued_only_good: u64,
    /// Objects where only the blind condition was good.
    pub blind_only_good: u64,
    /// Two-sided p-value.
    pub p_value: f64,
}

/// One grid point.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PointStats {
    /// The point's value of each grid key, in key order.
    pub values: Vec<String>,
    /// The seeds merged (complete tasks).
    pub seeds: Vec<u64>,
    /// Each condition by name.
    pub conditions: BTreeMap<String, ConditionStats>,
    /// `compare` only.
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub paired: Option<PairedTest>,
}

/// The merge's `summary.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SweepSummary {
    /// The protocol of every task.
    pub protocol: Protocol,
    /// The swept keys and values.
    pub grid: Vec<GridKey>,
    /// What the intervals are.
    pub intervals: String,
    /// Bootstrap resamples per interval.
    pub bootstrap_resamples: usize,
    /// Tasks in the plan.
    pub tasks: usize,
    /// Tasks that had not run (or not to the end): left out.
    pub missing: Vec<usize>,
    /// Tasks whose protocol failed: left out.
    pub failed: Vec<usize>,
    /// Every grid point with at least one complete task, in plan order.
    pub points: Vec<PointStats>,
}

/// One complete task's results.
struct TaskResult {
    seed: u64,
    summary: Summary,
    records: Vec<EpisodeRecord>,
}

/// The conditions a protocol's tasks are merged over.
fn conditions(protocol: &Protocol) -> Vec<&'static str> {
    match protocol {
        Protocol::Compare { .. } => TEST_CONDITIONS.to_vec(),
        Protocol::Learn { .. } => vec![ONLINE],
    }
}

/// Merges the complete tasks of the sweep in `dir` and writes `sweep.csv`, `sweep.png` and
/// `summary.json` there; returns what was merged (with the missing and failed tasks).
pub fn merge(dir: &Path) -> Result<SweepSummary, SweepError> {
    let plan = SweepPlan::load(dir)?;
    let mut by_point: Vec<Vec<TaskResult>> = (0..plan.points()).map(|_| Vec::new()).collect();
    let (mut missing, mut failed) = (Vec::new(), Vec::new());
    for task in &plan.tasks {
        let out = task_dir(dir, task.id);
        let Some(records) = complete_records(dir, &plan, task) else {
            if out.join(FAILED_FILE).is_file() {
                failed.push(task.id);
            } else {
                missing.push(task.id);
            }
            continue;
        };
        let path = out.join("summary.json");
        let text = std::fs::read_to_string(&path).map_err(|e| OutputError::io(&path, e))?;
        let summary: Summary = serde_json::from_str(&text)
            .map_err(|e| SweepError::Plan { file: path.display().to_string(), reason: e.to_string() })?;
        by_point[task.point].push(TaskResult { seed: task.seed, summary, records });
    }
    let mut points = Vec::new();
    for (point, results) in by_point.iter().enumerate() {
        let Some(first) = plan.tasks.iter().find(|t| t.point == point) else { continue };
        if results.is_empty() {
            continue;
        }
        let metrics = load_scene_settings(plan.scene.as_deref(), &first.sets)?.metrics.clone();
        points.push(point_stats(&plan, point, first.values.clone(), results, &metrics));
    }
    let summary = SweepSummary {
        protocol: plan.protocol.clone(),
        grid: plan.grid.clone(),
        intervals: INTERVALS.to_string(),
        bootstrap_resamples: BOOTSTRAP_RESAMPLES,
        tasks: plan.tasks.len(),
        missing,
        failed,
        points,
    };
    write_atomic(&dir.join(CSV_FILE), sweep_csv(&summary).as_bytes())?;
    let path = dir.join(PNG_FILE);
    let png = sweep_png(&summary).map_err(|e| OutputError::Encode { path: path.clone(), reason: e.to_string() })?;
    write_png_atomic(&path, &png)?;
    write_json_atomic(&dir.join(SUMMARY_FILE), &summary)?;
    Ok(summary)
}

/// The figures of one grid point from its complete tasks.
fn point_stats(
    plan: &SweepPlan,
    point: usize,
    values: Vec<String>,
    results: &[TaskResult],
    params: &MetricsParams,
) -> PointStats {
    let mut conditions_out = BTreeMap::new();
    for (ci, &cond) in conditions(&plan.protocol).iter().enumerate() {
        let groups: Vec<Vec<&EpisodeRecord>> =
            results.iter().map(|r| r.records.iter().filter(|e| e.condition == cond).collect()).collect();
        let pooled_recs: Vec<&EpisodeRecord> = groups.iter().flatten().copied().collect();
        let pooled = overall_figures(&pooled_recs, params);
        let sizes: Vec<usize> = groups.iter().map(Vec::len).collect();
        let boot_seed = 0x5eed_0000 ^ ((point as u64) << 8) ^ ci as u64;
        let boot = stratified_bootstrap(&sizes, boot_seed, |sample| {
            let recs: Vec<&EpisodeRecord> = sample.iter().map(|&(g, i)| groups[g][i]).collect();
            let f = overall_figures(&recs, params);
            METRICS.iter().map(|m| (m.get)(&f)).collect()
        });
        let mut metrics = BTreeMap::new();
        for (mi, m) in METRICS.iter().enumerate() {
            let per_seed: Vec<f64> =
                results.iter().filter_map(|r| r.summary.conditions.get(cond)).filter_map(|f| (m.get)(f)).collect();
            let mut seed = seed_interval(&per_seed);
            if let (Some(i), true) = (seed.as_mut(), m.name.ends_with("_rate") && per_seed.len() > 1) {
                // A rate lies in [0, 1]: the t interval is cut there (one seed's stays unbounded).
                (i.lo, i.hi) = (i.lo.max(0.0), i.hi.min(1.0));
            }
            metrics.insert(
                m.name.to_string(),
                MetricStats {
                    mean: seed.map(|s| s.value),
                    seed_ci: seed.map(|s| [s.lo, s.hi]),
                    pooled: (!pooled_recs.is_empty()).then(|| (m.get)(&pooled)).flatten(),
                    bootstrap_ci: boot.get(mi).copied().flatten().map(|(lo, hi)| [lo, hi]),
                },
            );
        }
        conditions_out.insert(cond.to_string(), ConditionStats { seeds: results.len(), n: pooled_recs.len(), metrics });
    }
    let paired =
        matches!(plan.protocol, Protocol::Compare { .. }).then(|| paired_test(results, params, &conditions_out));
    PointStats { values, seeds: results.iter().map(|r| r.seed).collect(), conditions: conditions_out, paired }
}

/// McNemar's test of `cued` against the blind condition with the higher pooled good rate,
/// pairing each test object's two grasps by (task, episode).
fn paired_test(results: &[TaskResult], params: &MetricsParams, conds: &BTreeMap<String, ConditionStats>) -> PairedTest {
    let good = |c: &str| conds.get(c).and_then(|s| s.metrics["good_rate"].pooled).unwrap_or(0.0);
    let against = if good("haptic3") > good("haptic2") { "haptic3" } else { "haptic2" };
    let (mut pairs, mut cued_only, mut blind_only) = (0, 0, 0);
    for (t, r) in results.iter().enumerate() {
        let mut blind: HashMap<(usize, u64), bool> = HashMap::new();
        for e in r.records.iter().filter(|e| e.condition == against) {
            blind.insert((t, e.episode), params.is_good(e.mu0));
        }
        for e in r.records.iter().filter(|e| e.condition == "cued") {
            if let Some(&b) = blind.get(&(t, e.episode)) {
                let c = params.is_good(e.mu0);
                pairs += 1;
                cued_only += u64::from(c && !b);
                blind_only += u64::from(b && !c);
            }
        }
    }
    PairedTest {
        against: against.to_string(),
        pairs,
        cued_only_good: cued_only,
        blind_only_good: blind_only,
        p_value: mcnemar_exact(cued_only, blind_only),
    }
}

/// A CSV number: empty when absent, `inf`/`-inf` when infinite, else full precision.
fn num(v: Option<f64>) -> String {
    match v {
        None => String::new(),
        Some(x) if x.is_infinite() => {
            if x > 0.0 {
                "inf".into()
            } else {
                "-inf".into()
            }
        }
        Some(x) => format!("{x}"),
    }
}

/// A CSV field, quoted when it holds a comma, quote or newline.
fn field(s: &str) -> String {
    if s.contains([',', '"', '\n']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

/// `sweep.csv`: a comment line saying what the intervals are, a header, then a row per grid
/// point × condition.
pub fn sweep_csv(s: &SweepSummary) -> String {
    let mut out = format!("# {INTERVALS}\n");
    let mut header: Vec<String> = s.grid.iter().map(|g| field(&g.key)).collect();
    header.extend(["condition", "seeds", "n"].map(String::from));
    for m in &METRICS {
        for part in ["mean", "seed_lo", "seed_hi", "pooled", "boot_lo", "boot_hi"] {
            header.push(format!("{}_{part}", m.name));
        }
    }
    header.extend(["paired_against", "cued_only_good", "blind_only_good", "mcnemar_p"].map(String::from));
    out.push_str(&header.join(","));
    out.push('\n');
    for p in &s.points {
        for (cond, c) in &p.conditions {
            let mut row: Vec<String> = p.values.iter().map(|v| field(v)).collect();
            row.extend([field(cond), c.seeds.to_string(), c.n.to_string()]);
            for m in &METRICS {
                let st = &c.metrics[m.name];
                row.extend([
                    num(st.mean),
                    num(st.seed_ci.map(|c| c[0])),
                    num(st.seed_ci.map(|c| c[1])),
                    num(st.pooled),
                    num(st.bootstrap_ci.map(|c| c[0])),
                    num(st.bootstrap_ci.map(|c| c[1])),
                ]);
            }
            match (&p.paired, cond.as_str()) {
                (Some(t), "cued") => row.extend([
                    field(&t.against),
                    t.cued_only_good.to_string(),
                    t.blind_only_good.to_string(),
                    format!("{}", t.p_value),
                ]),
                _ => row.extend([String::new(), String::new(), String::new(), String::new()]),
            }
            out.push_str(&row.join(","));
            out.push('\n');
        }
    }
    out
}
