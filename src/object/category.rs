//! The object categories and how `objects.mix` chooses among them.

use serde::{Deserialize, Serialize};

use super::params::CategoryMix;

/// The object categories: the papers' three, three novel procedural ones and user meshes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize, PartialOrd, Ord)]
#[serde(rename_all = "lowercase")]
pub enum Category {
    /// Roughly square prism.
    Cube,
    /// Roughly equilateral triangular prism.
    Triangle,
    /// Cylinder.
    Cylinder,
    /// Rectangular prism of a clear aspect ratio (1.2–2 by default).
    Rectangle,
    /// Regular n-gon prism, n ≥ 5 by default.
    Polygon,
    /// Random convex polygon prism.
    Irregular,
    /// A user mesh (`objects.mesh`), as its convex hull.
    Mesh,
}

impl Category {
    /// The procedural categories, in a fixed order (drawn from parameters alone).
    pub const ALL: [Category; 6] = [
        Category::Cube,
        Category::Triangle,
        Category::Cylinder,
        Category::Rectangle,
        Category::Polygon,
        Category::Irregular,
    ];

    /// Every category, user meshes last (the order of `objects.mix`'s weights).
    pub const EVERY: [Category; 7] = [
        Category::Cube,
        Category::Triangle,
        Category::Cylinder,
        Category::Rectangle,
        Category::Polygon,
        Category::Irregular,
        Category::Mesh,
    ];

    /// The papers' three categories: the ones the category-rule oracle knows.
    pub const PAPERS: [Category; 3] = [Category::Cube, Category::Triangle, Category::Cylinder];

    /// The lowercase name used in scene files, JSON and the CLI.
    pub fn name(self) -> &'static str {
        match self {
            Category::Cube => "cube",
            Category::Triangle => "triangle",
            Category::Cylinder => "cylinder",
            Category::Rectangle => "rectangle",
            Category::Polygon => "polygon",
            Category::Irregular => "irregular",
            Category::Mesh => "mesh",
        }
    }
}

impl CategoryMix {
    /// The category of a uniform draw `u` ∈ [0, 1): category i with probability
    /// wᵢ / Σw. The weights are first divided by the largest one, so the sum lies
    /// in [1, 7] whatever their magnitude (1e308 + 1e308 would overflow; a lone
    /// subnormal weight would be lost against rounding), and a category of weight
    /// 0 is never chosen, not even when rounding puts `u·Σw` at the very end.
    /// Weights must be finite and non-negative with one positive (validated).
    pub fn choose(&self, u: f64) -> Category {
        let raw = self.weights();
        let max = raw.iter().copied().fold(0.0, f64::max);
        if !(max > 0.0 && max.is_finite()) {
            return Category::Cube; // unreachable for a validated mix
        }
        let w = raw.map(|x| x / max);
        let x = u * w.iter().sum::<f64>();
        let mut acc = 0.0;
        let mut last = Category::Cube;
        for (cat, wi) in Category::EVERY.into_iter().zip(w) {
            if wi > 0.0 {
                acc += wi;
                if x < acc {
                    return cat;
                }
                last = cat;
            }
        }
        last
    }
}

impl std::fmt::Display for Category {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}
