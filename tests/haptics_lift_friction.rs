//! The lift friction μ against closed forms derived from force and moment
//! balance by hand (docs/lift_friction.md), its agreement with μ0 for unit
//! squeezes and no load, and a property test of the returned forces.

use preshape::hand::SensedContact;
use preshape::haptics::lift_friction::{lift_friction, rigid_lift_friction, LiftContact, LiftFriction};
use preshape::haptics::mu0::{mu0, RESIDUAL_TOL};
use preshape::haptics::wrench::{GraspWrench, LENGTH_FLOOR};
use preshape::world::lift_profile::lift_peak_acceleration;
use proptest::prelude::*;
use rapier3d::na::Vector3;

fn lc(position: [f64; 3], normal: [f64; 3], normal_force: f64) -> LiftContact {
    LiftContact { position, normal, normal_force, spin_radius: 0.0 }
}

fn up(w: f64) -> [f64; 3] {
    [0.0, 0.0, w]
}

fn close(a: f64, b: f64, rel: f64) -> bool {
    (a - b).abs() <= rel * b.abs().max(1e-12)
}

fn assert_mu(r: &LiftFriction, expected: f64) {
    let mu = r.value.unwrap_or_else(|| panic!("infeasible: {r:?}"));
    assert!(close(mu, expected, 1e-6), "μ {mu} vs {expected}: {r:?}");
}

fn assert_vec(a: [f64; 3], b: [f64; 3], tol: f64) {
    let d = (Vector3::from(a) - Vector3::from(b)).norm();
    assert!(d <= tol, "{a:?} vs {b:?}");
}

/// An antipodal pair on ±x at the COM height: each finger carries half the load.
#[test]
fn antipodal_pair_is_half_the_load_over_the_squeeze() {
    for (f, w, a) in [(2.0, 3.0, 0.025), (5.0, 1.2, 0.04), (0.8, 0.3, 0.01)] {
        let cs = [lc([-a, 0.0, 0.0], [1.0, 0.0, 0.0], f), lc([a, 0.0, 0.0], [-1.0, 0.0, 0.0], f)];
        let r = lift_friction(&cs, [0.0; 3], up(w));
        assert_mu(&r, w / (2.0 * f));
        assert!(r.axis.is_some());
        for t in &r.tangential {
            assert_vec(*t, up(w / 2.0), 1e-9);
        }
    }
}

/// Three contacts 120° apart with horizontal inward normals: a third each.
#[test]
fn three_contacts_at_120_degrees_is_a_third() {
    let (f, w, rad) = (1.5, 2.0, 0.03);
    let cs: Vec<LiftContact> = [90f64, 210.0, 330.0]
        .map(f64::to_radians)
        .iter()
        .map(|a| lc([rad * a.cos(), rad * a.sin(), 0.0], [-a.cos(), -a.sin(), 0.0], f))
        .collect();
    let r = lift_friction(&cs, [0.0; 3], up(w));
    assert_mu(&r, w / (3.0 * f));
    assert!(r.axis.is_none());
    for t in &r.tangential {
        assert_vec(*t, up(w / 3.0), 1e-9);
    }
}

/// Normals tilted by ±δ toward +y leave a net push R = 2 f sin δ ŷ. Moment balance
/// ⊥ x gives t_1 − t_2 ∥ x, force balance t_1 + t_2 = W ẑ − R ŷ, and t_i ⊥ n_i
/// adds the x components ±(R/2) tan δ: ‖t_i‖² = (R/2)²/cos²δ + (W/2)², so
/// μ = √(tan²δ + (W / 2f)²), which is tan δ without load (the friction cone).
#[test]
fn tilted_pair_friction_cancels_the_net_push() {
    for (delta, f, w) in [(10f64, 2.0, 3.0), (25.0, 1.0, 0.5), (30.0, 1.0, 0.0)] {
        let d = delta.to_radians();
        let cs = [lc([-0.03, 0.0, 0.0], [d.cos(), d.sin(), 0.0], f), lc([0.03, 0.0, 0.0], [-d.cos(), d.sin(), 0.0], f)];
        let r = lift_friction(&cs, [0.0; 3], up(w));
        assert_mu(&r, (d.tan().powi(2) + (w / (2.0 * f)).powi(2)).sqrt());
        let half_r = f * d.sin();
        assert_vec(r.tangential[0], [half_r * d.tan(), -half_r, w / 2.0], 1e-9);
        assert_vec(r.tangential[1], [-half_r * d.tan(), -half_r, w / 2.0], 1e-9);
    }
}

/// Two contacts leave 4 tangential unknowns for 5 equations. With n_1 = x̂ and n_2
/// tilted by δ, moment and force balance ⊥ x fix t_2, whose axial part makes
/// c_2 · x̂ = −f / cos δ against c_1 · x̂ = f: an axial drift force f (1/cos δ − 1)
/// that friction cannot cancel (least squares spreads it a little over the rows).
#[test]
fn asymmetric_pair_leaves_an_axial_drift() {
    let (f, w) = (2.0, 3.0);
    for (delta, feasible) in [(5f64, true), (10.0, false)] {
        let d = delta.to_radians();
        let cs = [lc([-0.03, 0.0, 0.0], [1.0, 0.0, 0.0], f), lc([0.03, 0.0, 0.0], [-d.cos(), d.sin(), 0.0], f)];
        let r = lift_friction(&cs, [0.0; 3], up(w));
        let drift = f * (1.0 / d.cos() - 1.0);
        assert!(r.residual <= drift && r.residual > 0.97 * drift, "{} vs {drift}", r.residual);
        assert_eq!(r.value.is_some(), feasible, "{r:?}");
    }
}

/// COM at x = c between contacts at ±a: t_1 + t_2 = W and t_1 (a + c) = t_2 (a − c),
/// so the nearer finger carries t_2 = W (a + c) / 2a and μ = t_2 / f.
#[test]
fn com_offset_along_the_axis_loads_the_nearer_finger() {
    let (a, f, w) = (0.03, 2.0, 3.0);
    for c in [0.008, -0.005, 0.02] {
        let cs = [lc([-a, 0.0, 0.0], [1.0, 0.0, 0.0], f), lc([a, 0.0, 0.0], [-1.0, 0.0, 0.0], f)];
        let r = lift_friction(&cs, [c, 0.0, 0.0], up(w));
        let (t1, t2) = (w * (a - c) / (2.0 * a), w * (a + c) / (2.0 * a));
        assert_mu(&r, t1.max(t2) / f);
        assert_vec(r.tangential[0], up(t1), 1e-9);
        assert_vec(r.tangential[1], up(t2), 1e-9);
    }
}

/// Two point contacts cannot resist moment about their axis: a COM below or beside
/// the axis swings under it, and each finger still carries W/2.
#[test]
fn com_off_the_axis_swings_under_it() {
    let (f, w) = (2.0, 3.0);
    let cs = [lc([-0.025, 0.0, 0.02], [1.0, 0.0, 0.0], f), lc([0.025, 0.0, 0.02], [-1.0, 0.0, 0.0], f)];
    for com in [[0.0, 0.0, 0.01], [0.0, 0.01, 0.02], [0.0, -0.006, 0.028]] {
        let r = lift_friction(&cs, com, up(w));
        assert_mu(&r, w / (2.0 * f));
        assert_vec(r.balance_point, [0.0, 0.0, 0.01], 1e-12);
    }
    // With a third finger the moment about that axis must be balanced: the
    // sideways COM then loads the fingers unequally.
    let mut three = cs.to_vec();
    three.push(lc([0.0, 0.025, 0.02], [0.0, -1.0, 0.0], 1e-3));
    let r = lift_friction(&three, [0.0, 0.01, 0.02], up(w));
    assert!(r.axis.is_none());
    assert!(r.value.unwrap() > 100.0, "{r:?}");
}

/// An antipodal pair along a tilted axis u = (cos β, 0, sin β) with ê = (−sin β, 0, cos β):
/// the axial load W sin β needs f_1 − f_2 = W sin β. Hung at distance ρ below the
/// axis (COM at −ρ ê), moment balance ⊥ u gives t_2 − t_1 = (ρ W sin β / a) ê and
/// t_1 + t_2 = W cos β ê. A COM given beside the axis at the same distance swings there.
#[test]
fn tilted_axis_com_hangs_below_it() {
    let (beta, a, rho, f, w) = (30f64.to_radians(), 0.025, 0.006, 3.0, 2.0);
    let u = [beta.cos(), 0.0, beta.sin()];
    let e = Vector3::new(-beta.sin(), 0.0, beta.cos());
    let (f1, f2) = (f + w * beta.sin() / 2.0, f - w * beta.sin() / 2.0);
    let cs = [lc(u.map(|x| -a * x), u, f1), lc(u.map(|x| a * x), u.map(|x| -x), f2)];
    let t1 = w * beta.cos() / 2.0 - rho * w * beta.sin() / (2.0 * a);
    let t2 = w * beta.cos() / 2.0 + rho * w * beta.sin() / (2.0 * a);
    for com in [-e * rho, Vector3::new(0.0, rho, 0.0), Vector3::new(0.0, -rho, 0.0), e * rho] {
        let r = lift_friction(&cs, [com.x, com.y, com.z], up(w));
        assert_mu(&r, (t1 / f1).max(t2 / f2));
        let (e1, e2) = (e * t1, e * t2);
        assert_vec(r.tangential[0], [e1.x, e1.y, e1.z], 1e-9);
        assert_vec(r.tangential[1], [e2.x, e2.y, e2.z], 1e-9);
    }
}

/// Contact 1 at (−a, 0) pushes f_1 along +x; contacts 2, 3 at a (cos φ, ±sin φ) push
/// f_1 / (2 cos φ) radially: the normal forces balance and pass through the origin.
/// With the COM at (c, 0, 0), vertical friction with t_2 = t_3, Σ t = W and
/// Σ t_i (p_i − com) = 0 gives t_1 = W (a cos φ − c) / (a (1 + cos φ)) and
/// t_2 = W (a + c) / (2 a (1 + cos φ)).
#[test]
fn unequal_normal_forces_balance_by_their_ratios() {
    let (a, phi, c, f1, w) = (0.03, 45f64.to_radians(), 0.005, 4.0, 3.0);
    let f2 = f1 / (2.0 * phi.cos());
    let cs = [
        lc([-a, 0.0, 0.0], [1.0, 0.0, 0.0], f1),
        lc([a * phi.cos(), a * phi.sin(), 0.0], [-phi.cos(), -phi.sin(), 0.0], f2),
        lc([a * phi.cos(), -a * phi.sin(), 0.0], [-phi.cos(), phi.sin(), 0.0], f2),
    ];
    let r = lift_friction(&cs, [c, 0.0, 0.0], up(w));
    let t1 = w * (a * phi.cos() - c) / (a * (1.0 + phi.cos()));
    let t2 = w * (a + c) / (2.0 * a * (1.0 + phi.cos()));
    assert!(t2 / f2 > t1 / f1);
    assert_mu(&r, t2 / f2);
    assert_vec(r.tangential[0], up(t1), 1e-9);
    assert_vec(r.tangential[1], up(t2), 1e-9);
    assert_vec(r.tangential[2], up(t2), 1e-9);
}

fn sensed(p: [f64; 3], n: [f64; 3]) -> SensedContact {
    SensedContact { finger: 0, position: p, normal: n, force: 1.0 }
}

/// Unit squeezes, no load and the COM at the contact centroid is exactly μ0's problem.
#[test]
fn unit_squeezes_without_load_equal_mu0() {
    let a = 0.025;
    let configurations: [Vec<([f64; 3], [f64; 3])>; 3] = [
        vec![
            ([-a, 0.0, 0.02], [1.0, 0.05, 0.0]),
            ([a, 0.004, 0.03], [-1.0, 0.0, 0.1]),
            ([0.003, -a, 0.025], [0.0, 1.0, -0.05]),
        ],
        vec![
            ([0.02, 0.0, 0.01], [-1.0, 0.1, 0.2]),
            ([-0.02, 0.005, 0.0], [1.0, -0.2, 0.1]),
            ([0.0, 0.02, -0.01], [0.1, -1.0, 0.3]),
            ([0.004, -0.02, 0.012], [0.2, 1.0, -0.1]),
        ],
        vec![([-a, 0.0, 0.0], [1.0, 0.0, 0.0]), ([a, 0.01, 0.0], [-1.0, 0.0, 0.0]), ([0.0, -a, 0.0], [0.0, 1.0, 0.0])],
    ];
    for cfg in &configurations {
        let contacts: Vec<SensedContact> = cfg.iter().map(|(p, n)| sensed(*p, *n)).collect();
        let m = mu0(&GraspWrench::from_contacts(&contacts, LENGTH_FLOOR).unwrap(), RESIDUAL_TOL);
        assert!(m.epsilon_res < 1e-20, "{m:?}");
        let lift: Vec<LiftContact> = contacts.iter().map(LiftContact::from).collect();
        let centroid = [0, 1, 2].map(|j| cfg.iter().map(|c| c.0[j]).sum::<f64>() / cfg.len() as f64);
        let r = lift_friction(&lift, centroid, [0.0; 3]);
        let (mu, m0) = (r.value.unwrap(), m.value.unwrap());
        assert!((mu - m0).abs() <= 1e-9 * m0.max(1e-3), "lift {mu} vs μ0 {m0}");
        assert_eq!(r.null_dim, m.null_dim);
    }
}

#[test]
fn default_lift_peak_acceleration() {
    let a = lift_peak_acceleration(0.05, 0.15);
    assert!((a - 12.830).abs() < 5e-4, "{a}");
}

fn random_contact() -> impl Strategy<Value = LiftContact> {
    (
        prop::array::uniform3(-0.04f64..0.04),
        prop::array::uniform3(-1.0f64..1.0).prop_filter("normal", |n| n.iter().map(|x| x * x).sum::<f64>() > 0.05),
        0.2f64..5.0,
    )
        .prop_map(|(p, n, f)| lc(p, n, f))
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 200, rng_seed: proptest::test_runner::RngSeed::Fixed(3), ..ProptestConfig::default() })]

    /// Feasible configurations: the tangential forces are ⊥ n_i, balance the
    /// force and the moment about the balance point (⊥ the axis when collinear)
    /// and stay inside the friction cone of the returned μ.
    #[test]
    fn returned_forces_balance_and_fit_the_cone(
        cs in prop::collection::vec(random_contact(), 3..=5),
        com in prop::array::uniform3(-0.02f64..0.02),
        load in prop::array::uniform3(-10.0f64..10.0),
    ) {
        let r = lift_friction(&cs, com, load);
        let scale = cs.iter().map(|c| c.normal_force).fold(Vector3::from(load).norm(), f64::max);
        prop_assume!(r.residual <= 1e-9 * scale);
        let mu = r.value.unwrap();
        let bp = Vector3::from(r.balance_point);
        let (mut force, mut moment) = (-Vector3::from(load), Vector3::zeros());
        for (c, t) in cs.iter().zip(&r.tangential) {
            let (n, t) = (Vector3::from(c.normal).normalize(), Vector3::from(*t));
            prop_assert!(t.dot(&n).abs() <= 1e-9 * scale);
            prop_assert!(t.norm() <= mu * c.normal_force * (1.0 + 1e-6) + 1e-12, "{} > {mu} · {}", t.norm(), c.normal_force);
            let ci = n * c.normal_force + t;
            force += ci;
            moment += (Vector3::from(c.position) - bp).cross(&ci);
        }
        if let Some(a) = r.axis {
            let a = Vector3::from(a);
            moment -= a * moment.dot(&a);
        }
        prop_assert!(force.norm() <= 1e-6 * scale, "unbalanced force {force:?}");
        prop_assert!(moment.norm() / r.length <= 1e-6 * scale, "unbalanced moment {moment:?}");
        // Some contact is on its cone's edge (μ is the least).
        let tight = cs.iter().zip(&r.tangential).map(|(c, t)| Vector3::from(*t).norm() / c.normal_force).fold(0.0, f64::max);
        prop_assert!((tight - mu).abs() <= 1e-9 * (1.0 + mu));
    }
}

/// Soft contacts on ±`a` along x, facing each other, with normal force `f` and spin radius `rho`.
fn soft_pair(f: f64, a: f64, rho: f64) -> [LiftContact; 2] {
    let soft = |p, n| LiftContact { spin_radius: rho, ..lc(p, n, f) };
    [soft([-a, 0.0, 0.0], [1.0, 0.0, 0.0]), soft([a, 0.0, 0.0], [-1.0, 0.0, 0.0])]
}

/// Soft contacts: an antipodal pair on ±x with the COM beside the axis (y = d). Held where
/// it is, the axial moment d·W needs spins of d·W/2 each, σ = d W / (2 ρ f); swung under the
/// axis it needs only the point-contact W / (2 f). The answer is the smaller: the swing.
#[test]
fn soft_antipodal_pair_swings_unless_spin_holds_it() {
    let (f, w, rho) = (2.0, 1.4, 0.0018);
    let cs = soft_pair(f, 0.025, rho);
    for d in [0.0, 0.001, 0.005, 0.02] {
        let r = lift_friction(&cs, [0.0, d, 0.0], up(w));
        let rigid = (w / (2.0 * f)).max(d * w / (2.0 * rho * f));
        assert_mu(&r, w / (2.0 * f));
        if rigid > w / (2.0 * f) + 1e-9 {
            assert!(r.axis.is_some(), "d {d}: {r:?}");
        }
    }
}

/// The same pair held rigidly (the lift test's default, `LiftHold::Rigid`): the spins must carry
/// the axial moment, μ = max(W / (2 f), d W / (2 ρ f)); with point contacts only a COM on the
/// axis can be held so, and any offset makes it infeasible.
#[test]
fn held_rigidly_the_spins_must_carry_the_axial_moment() {
    let (f, w, a, rho) = (2.0, 1.4, 0.025, 0.0018);
    let soft = |p, n| LiftContact { spin_radius: rho, ..lc(p, n, f) };
    let cs = soft_pair(f, a, rho);
    for d in [0.0, 0.001, 0.005, 0.02] {
        let r = rigid_lift_friction(&cs, [0.0, d, 0.0], up(w));
        assert_mu(&r, (w / (2.0 * f)).max(d * w / (2.0 * rho * f)));
        assert!(r.axis.is_none(), "d {d}: {r:?}");
        let swung = lift_friction(&cs, [0.0, d, 0.0], up(w)).value.unwrap_or(f64::INFINITY);
        assert!(r.value.unwrap_or(f64::INFINITY) >= swung - 1e-9, "d {d}");
    }
    let point = [lc([-a, 0.0, 0.0], [1.0, 0.0, 0.0], f), lc([a, 0.0, 0.0], [-1.0, 0.0, 0.0], f)];
    assert_mu(&rigid_lift_friction(&point, [0.0, 0.0, 0.0], up(w)), w / (2.0 * f));
    assert_eq!(rigid_lift_friction(&point, [0.0, 0.005, 0.0], up(w)).value, None);
    // Three contacts are never collinear: the same balance either way.
    let tri: Vec<LiftContact> = (0..3)
        .map(|k| {
            let t = k as f64 * std::f64::consts::TAU / 3.0;
            soft([a * t.cos(), a * t.sin(), 0.0], [-t.cos(), -t.sin(), 0.0])
        })
        .collect();
    assert_eq!(rigid_lift_friction(&tri, [0.001, 0.0, 0.0], up(w)), lift_friction(&tri, [0.001, 0.0, 0.0], up(w)));
}
