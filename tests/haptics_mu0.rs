//! μ0 is a property of the contact configuration alone: invariant to a rigid
//! motion of all contacts and to their order (docs/algorithms.md §4).

use preshape::haptics::mu0::{mu0, RESIDUAL_TOL};
use preshape::haptics::wrench::{GraspWrench, LENGTH_FLOOR};
use proptest::prelude::*;
use rapier3d::na::{Rotation3, Unit, Vector3};

fn contact() -> impl Strategy<Value = ([f64; 3], [f64; 3])> {
    (
        prop::array::uniform3(-0.04f64..0.04),
        prop::array::uniform3(-1.0f64..1.0)
            .prop_filter("non-zero normal", |n| n.iter().map(|x| x * x).sum::<f64>() > 0.05),
    )
}

fn configuration() -> impl Strategy<Value = Vec<([f64; 3], [f64; 3])>> {
    prop::collection::vec(contact(), 2..=4)
}

fn rigid() -> impl Strategy<Value = (Vector3<f64>, f64, Vector3<f64>)> {
    (
        prop::array::uniform3(-1.0f64..1.0).prop_filter("axis", |a| a.iter().map(|x| x * x).sum::<f64>() > 0.01),
        -std::f64::consts::PI..std::f64::consts::PI,
        prop::array::uniform3(-0.5f64..0.5),
    )
        .prop_map(|(a, ang, t)| (Vector3::from(a), ang, Vector3::from(t)))
}

fn eval(cs: &[([f64; 3], [f64; 3])]) -> (Option<f64>, f64) {
    let ps: Vec<[f64; 3]> = cs.iter().map(|c| c.0).collect();
    let ns: Vec<[f64; 3]> = cs.iter().map(|c| c.1).collect();
    let m = mu0(&GraspWrench::new(&ps, &ns, LENGTH_FLOOR).unwrap(), RESIDUAL_TOL);
    (m.value, m.epsilon_res)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, rng_seed: proptest::test_runner::RngSeed::Fixed(7), ..ProptestConfig::default() })]

    #[test]
    fn mu0_is_invariant_to_rigid_motion_and_order(cs in configuration(), (axis, angle, t) in rigid(), rot in 0usize..4) {
        let (m, res) = eval(&cs);
        let r = Rotation3::from_axis_angle(&Unit::new_normalize(axis), angle);
        let mut moved: Vec<([f64; 3], [f64; 3])> = cs
            .iter()
            .map(|(p, n)| {
                let p2 = r * Vector3::from(*p) + t;
                let n2 = r * Vector3::from(*n);
                ([p2.x, p2.y, p2.z], [n2.x, n2.y, n2.z])
            })
            .collect();
        moved.rotate_left(rot % cs.len());
        moved.reverse();
        let (m2, res2) = eval(&moved);
        prop_assert!((res - res2).abs() < 1e-8 * (1.0 + res), "ε_res {res} vs {res2}");
        // Away from the finite/infinite threshold the classification must agree.
        if (res - RESIDUAL_TOL).abs() > 1e-6 {
            match (m, m2) {
                (Some(a), Some(b)) => prop_assert!((a - b).abs() < 1e-5 * (1.0 + a), "μ0 {a} vs {b}"),
                (None, None) => {}
                other => prop_assert!(false, "finite/infinite mismatch {other:?}"),
            }
        }
    }
}
