//! preshape: a closed-loop grasping simulator with an online visual learner
//! that pre-shapes each grasp (Piater 2001, ch. 3 and 6; Piater & Grupen).
//!
//! Data flows one way through an episode: scene → object → image → cue → pre-shape → grasp in
//! physics → outcome → learner → record (docs/design.md, "One episode"). The modules are
//! layered the same way, lowest first: `params`, `rng`, `angles`, `geometry`, `draw`; `grading`,
//! `hand`, `learn`, `vision`; `world`; `haptics`, `render`; `cue`; `scene`; `experiment`. A module
//! imports only from lower layers (checked by `tests/architecture.rs`). The library prints
//! nothing: the `preshape` binary (`src/main.rs`, `src/cli/`) owns the command line.
pub mod angles;
pub mod cue;
pub mod draw;
pub mod experiment;
pub mod geometry;
pub mod grading;
pub mod hand;
pub mod haptics;
pub mod learn;
pub mod object;
pub mod params;
pub mod reach;
pub mod render;
pub mod rng;
pub mod scene;
pub mod vision;
pub mod world;
