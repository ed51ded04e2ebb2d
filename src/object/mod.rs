//! Objects as pure data: the categories and their mix (`category`), parameters and
//! distributions (`params`), the cross-sections of the procedural prisms (`sections`,
//! `polygon`), the convex-hull collider shape with exact point queries (`exact_hull`), user meshes parsed and reduced to their convex hull (`mesh`), and a sampled
//! object (`spec`: cross-section, pose, its parry shape for physics and ray casts, its ground
//! truth). Used by `world`, `render`, `haptics`, `cue` and `experiment`; no physics here.
pub mod category;
pub mod exact_hull;
pub mod mesh;
pub mod params;
pub mod polygon;
pub mod sections;
pub mod spec;

pub use params::ObjectParams;
pub use spec::{Category, CrossSection, GroundTruth, ObjectSpec};
