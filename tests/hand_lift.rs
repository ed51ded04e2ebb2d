//! The lift test checks a physical prediction: a grasp holds without sliding exactly when
//! `mu_lift` (the least friction with which the grip resists gravity plus the lift's peak
//! acceleration) is below the fingertip friction μ_sim.
//!
//! Controlled configurations, μ_sim = 0.3, sensor noise on (each grasp its own sensor stream):
//! two fingers antipodal at the face midpoints of a cube (μ0 ≈ 0, < 0.8·μ_sim) and two fingers
//! at the face midpoints of an equilateral triangle (μ0 = tan 30° ≈ 0.58, > 1.25·μ_sim), at
//! several object azimuths and sizes.

use std::f64::consts::PI;

use preshape::hand::{Approach, Fingertips, HandModel, HandParams, Placement, SensedContact};
use preshape::haptics::{mu0, ControllerParams, GraspWrench};
use preshape::object::{Category, CrossSection, ObjectSpec};
use preshape::rng::{stream, Stage};
use preshape::world::GraspWorld;

const MU_SIM: f64 = 0.3;
/// μ0 ignores gravity: lifting a ~75 g cube needs an extra friction of about weight / Σ grip
/// = 0.74 N / 8 N ≈ 0.09 with this grip (0.19 at the pipeline's 2 N, too close to μ_sim = 0.3).
const GRIP: f64 = 4.0;

fn prism(category: Category, section: CrossSection, azimuth: f64) -> ObjectSpec {
    ObjectSpec { category, section, height: 0.05, center: [0.0, 0.0], azimuth, albedo: 0.5, density: 600.0 }
}

fn cube(side: f64, azimuth: f64) -> ObjectSpec {
    let h = side / 2.0;
    prism(Category::Cube, CrossSection::Polygon(vec![[-h, -h], [h, -h], [h, h], [-h, h]]), azimuth)
}

/// Equilateral triangle of side `side`, vertices at body angles 90°, 210°, 330°: outward face
/// normals at 30°, 150° and 270°.
fn triangle(side: f64, azimuth: f64) -> ObjectSpec {
    let r = side / 3f64.sqrt();
    let v = [90f64, 210.0, 330.0].map(|a| [r * a.to_radians().cos(), r * a.to_radians().sin()]);
    prism(Category::Triangle, CrossSection::Polygon(v.to_vec()), azimuth)
}

/// Pre-shapes thumb and finger 1 at world azimuths `az`, approaches, and returns (μ0, held,
/// whether `mu_lift < μ_sim`).
fn grasp(object: &ObjectSpec, az: [f64; 2], seed: u64) -> (f64, bool, bool) {
    let params = HandParams { fingertip_friction: MU_SIM, ..HandParams::default() };
    let mut w = GraspWorld::new(object, &HandModel::default_model(), &params, stream(seed, 0, Stage::Sensor)).unwrap();
    let placements = [Placement { finger: 0, azimuth: az[0] }, Placement { finger: 1, azimuth: az[1] }];
    w.preshape(object.center, object.height / 2.0, 0.05, &placements).unwrap();
    let contacts: Vec<SensedContact> = (0..2)
        .map(|i| match w.approach(i).unwrap() {
            Approach::Touch(c) => c,
            Approach::Miss { travel } => panic!("finger {i} missed after {travel} m"),
        })
        .collect();
    let cp = ControllerParams::default();
    let wrench = GraspWrench::from_contacts(&contacts, cp.length_floor).unwrap();
    let m = mu0(&wrench, cp.mu0_residual_tol).value.unwrap_or(f64::INFINITY);
    let lift = w.lift_test(GRIP);
    let mu_lift = preshape::experiment::episode::predicted_lift_friction(&lift);
    (m, lift.held, mu_lift.is_some_and(|x| x < MU_SIM))
}

#[test]
fn lift_agrees_with_mu0_on_controlled_grasps() {
    let mut low = Vec::new();
    let mut high = Vec::new();
    for k in 0..10u64 {
        let azimuth = k as f64 * 0.61;
        let side = 0.046 + 0.001 * k as f64;
        // Cube: thumb and finger 1 on opposite face midpoints.
        low.push(grasp(&cube(side, azimuth), [azimuth, azimuth + PI], k));
        // Triangle: thumb and finger 1 on the midpoints of the faces with normals at 30° and 150°.
        let t = triangle(side + 0.008, azimuth);
        high.push(grasp(&t, [azimuth + PI / 6.0, azimuth + 5.0 * PI / 6.0], 100 + k));
    }
    for (m, ..) in &low {
        assert!(*m < 0.8 * MU_SIM, "cube grasp with μ0 = {m}");
    }
    for (m, ..) in &high {
        assert!(*m > 1.25 * MU_SIM, "triangle grasp with μ0 = {m}");
    }
    let held = |v: &[(f64, bool, bool)]| v.iter().filter(|g| g.1).count();
    assert!(held(&low) >= 7, "low-μ0 grasps held: {} of 10 {low:?}", held(&low));
    assert!(held(&high) <= 1, "high-μ0 grasps held: {} of 10 {high:?}", held(&high));
    let agree = low.iter().chain(&high).filter(|g| g.1 == g.2).count();
    assert!(agree >= 17, "held agrees with mu_lift < μ_sim in {agree} of 20: {low:?} {high:?}");
}
