//! Everything measured once per image and shared by all features: the scale space, the
//! salient points and each salient point's own rotation-normalised primitive vector.

use thiserror::Error;

use super::features::{edgel_vector, texel_vector, PrimitiveKind};
use super::filters::Plane;
use super::params::VisionParams;
use super::pyramid::FilterScratch;
use super::saliency::SalientScratch;
use super::salient::{SalientKind, SalientPoint};
use super::scale_space::{scale_count, ScaleSpace};
use crate::params::{Guard, ParamError};

/// Why an image cannot be measured.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum VisionError {
    /// The parameters failed validation.
    #[error("invalid vision parameters: {0}")]
    Params(#[from] ParamError),
    /// The image is too small for the scale space (needs at least 8 × 8 pixels).
    #[error("image of {0}×{1} pixels is too small (at least 8×8)")]
    TooSmall(u32, u32),
}

/// The per-image measurements (scale space, salient points, cached primitive vectors).
#[derive(Debug, Clone)]
pub struct Measurements {
    space: ScaleSpace,
    points: Vec<SalientPoint>,
    edgels: Vec<usize>,
    texels: Vec<usize>,
    /// Per salient point: its own vector (edgel 2 or texel 15 values), steered to its orientation.
    own: Vec<Vec<f64>>,
}

/// Scratch memory for measuring images (rapier-style: the pipeline owns the scratch, the
/// image and parameters are passed in): the image plane, the pyramid and filter planes and
/// the salient-point planes, grown to the largest image seen and reused, so that measuring a
/// stream of images does not reallocate them. Results never depend on what a workspace held
/// before: every buffer is overwritten before it is read.
#[derive(Debug, Clone, Default)]
pub struct VisionWorkspace {
    plane: Plane,
    filters: FilterScratch,
    salient: SalientScratch,
}

impl VisionWorkspace {
    /// An empty workspace (buffers grow on first use).
    pub fn new() -> Self {
        Self::default()
    }

    /// Measures `image` (see [`Measurements::new`]) with this workspace's scratch memory.
    pub fn measure(
        &mut self,
        image: &image::GrayImage,
        params: &impl Guard<VisionParams>,
    ) -> Result<Measurements, VisionError> {
        let params = params.checked()?;
        if image.width() < 8 || image.height() < 8 {
            return Err(VisionError::TooSmall(image.width(), image.height()));
        }
        self.plane.width = image.width() as usize;
        self.plane.height = image.height() as usize;
        self.plane.data.clear();
        self.plane.data.extend(image.as_raw().iter().map(|&v| v as f32 / 255.0));
        let max_sigma = params.max_sigma_fraction * image.width().min(image.height()) as f64;
        let n = scale_count(params.sigma_0, max_sigma);
        let mut space = ScaleSpace::default();
        let sal = &mut self.salient;
        sal.begin(n, self.plane.width, self.plane.height);
        let sigmas: Vec<f64> = (0..n).map(|i| params.sigma_0 * 2f64.powf(i as f64 / 2.0)).collect();
        space.recompute_with(&self.plane, params.sigma_0, n, &mut self.filters, |l, y, row| {
            sal.absorb(l, sigmas[l], y, row)
        });
        let points = sal.finish(&space, params);
        Ok(Measurements::from_points(space, points))
    }
}

thread_local! {
    static WORKSPACE: std::cell::RefCell<VisionWorkspace> = std::cell::RefCell::new(VisionWorkspace::new());
}

impl Measurements {
    /// Computes the scale space (σ from σ_0 up to `max_sigma_fraction` of the smaller side, at
    /// half-octave steps) and extracts the salient edgels and texels. Uses a workspace private
    /// to the calling thread ([`VisionWorkspace::measure`] with one's own is the same).
    pub fn new(image: &image::GrayImage, params: &impl Guard<VisionParams>) -> Result<Self, VisionError> {
        WORKSPACE.with(|ws| match ws.try_borrow_mut() {
            Ok(mut ws) => ws.measure(image, params),
            Err(_) => VisionWorkspace::new().measure(image, params),
        })
    }

    fn from_points(space: ScaleSpace, points: Vec<SalientPoint>) -> Self {
        let mut m = Self { space, points, edgels: Vec::new(), texels: Vec::new(), own: Vec::new() };
        for (i, p) in m.points.iter().enumerate() {
            let v = match PrimitiveKind::of(p.kind) {
                PrimitiveKind::Edgel => {
                    m.edgels.push(i);
                    edgel_vector(&m.space, p.x, p.y, p.scale, p.orientation).to_vec()
                }
                PrimitiveKind::Texel => {
                    m.texels.push(i);
                    texel_vector(&m.space, p.x, p.y, p.scale, p.orientation).to_vec()
                }
            };
            m.own.push(v);
        }
        m
    }

    /// The scale space.
    pub fn scale_space(&self) -> &ScaleSpace {
        &self.space
    }

    /// Image columns.
    pub fn width(&self) -> usize {
        self.space.width()
    }

    /// Image rows.
    pub fn height(&self) -> usize {
        self.space.height()
    }

    /// All salient points (edgels first, then blobs and corners).
    pub fn salient_points(&self) -> &[SalientPoint] {
        &self.points
    }

    /// Indices (into [`Self::salient_points`]) of the points that are references for `kind`.
    pub fn indices_of(&self, kind: PrimitiveKind) -> &[usize] {
        match kind {
            PrimitiveKind::Edgel => &self.edgels,
            PrimitiveKind::Texel => &self.texels,
        }
    }

    /// The number of salient points of `kind`.
    pub fn count(&self, kind: SalientKind) -> usize {
        self.points.iter().filter(|p| p.kind == kind).count()
    }

    /// Salient point `i`'s own rotation-normalised primitive vector.
    pub fn own_vector(&self, i: usize) -> &[f64] {
        &self.own[i]
    }
}
