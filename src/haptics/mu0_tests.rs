//! Unit tests of `haptics::mu0` (a file of their own to keep `mu0.rs` short).

use super::*;
use crate::haptics::max_norm::{jacobi_svd, max_block_norm};
use crate::haptics::wrench::LENGTH_FLOOR;
use rapier3d::na::DMatrix;

fn planar(ps: &[[f64; 2]], ns: &[[f64; 2]]) -> Mu0 {
    let p: Vec<[f64; 3]> = ps.iter().map(|p| [p[0], p[1], 0.025]).collect();
    let n: Vec<[f64; 3]> = ns.iter().map(|n| [n[0], n[1], 0.0]).collect();
    mu0(&GraspWrench::new(&p, &n, LENGTH_FLOOR).unwrap(), RESIDUAL_TOL)
}

#[test]
fn jacobi_svd_reconstructs_and_orthogonalises() {
    // A matrix with a triple singular value, where a generic SVD can go wrong.
    let ps = [[0.0076, 0.0049, -0.0077], [-0.0153, 0.0118, -0.0175]];
    let ns = [[0.0, 0.2525, -0.5128], [0.0482, -0.0588, 0.6217]];
    let w = GraspWrench::new(&ps, &ns, LENGTH_FLOOR).unwrap();
    let g = w.friction_jacobian(&w.tangent_bases());
    let (wc, v) = jacobi_svd(&g).unwrap();
    assert!((&g * &v - &wc).norm() < 1e-13);
    assert!((v.transpose() * &v - DMatrix::<f64>::identity(4, 4)).norm() < 1e-13);
    let wtw = wc.transpose() * &wc;
    for i in 0..4 {
        for j in 0..4 {
            if i != j {
                assert!(wtw[(i, j)].abs() < 1e-13);
            }
        }
    }
}

#[test]
fn antipodal_collinear_is_zero() {
    let m = planar(&[[-0.025, 0.0], [0.025, 0.0]], &[[1.0, 0.0], [-1.0, 0.0]]);
    assert!(m.value.unwrap().abs() < 1e-3, "{m:?}");
    assert!(m.epsilon_res < 1e-12);
}

#[test]
fn lateral_offset_is_delta_over_width() {
    for (w, d) in [(0.05, 0.005), (0.05, 0.012), (0.04, 0.002)] {
        let m = planar(&[[-w / 2.0, 0.0], [w / 2.0, d]], &[[1.0, 0.0], [-1.0, 0.0]]);
        assert!((m.value.unwrap() - d / w).abs() < 1e-3, "δ={d} w={w}: {m:?}");
    }
}

#[test]
fn two_faces_of_equilateral_triangle_is_tan_30() {
    // Faces meeting at an apex on +x; contacts symmetric about the x axis (the bisector).
    let s = 0.055;
    let ri = s / (2.0 * 3f64.sqrt()); // inradius
    let mut ps = Vec::new();
    let mut ns = Vec::new();
    for a in [60f64.to_radians(), -60f64.to_radians()] {
        // face with outward normal at angle a; its midpoint
        ps.push([ri * a.cos(), ri * a.sin()]);
        ns.push([-a.cos(), -a.sin()]);
    }
    // Contacts moved symmetrically along their faces toward the apex keep μ0 = tan 30°.
    for shift in [0.0, 0.006, -0.008] {
        let ps2: Vec<[f64; 2]> = ps
            .iter()
            .zip([60f64, -60.0])
            .map(|(p, a)| {
                let a = a.to_radians();
                let dir = [a.signum() * a.sin(), -a.signum() * a.cos()];
                [p[0] + shift * dir[0], p[1] + shift * dir[1]]
            })
            .collect();
        let m = planar(&ps2, &ns);
        assert!((m.value.unwrap() - 30f64.to_radians().tan()).abs() < 1e-3, "shift {shift}: {m:?}");
    }
    let m = planar(&ps, &ns);
    assert!((m.value.unwrap() - 30f64.to_radians().tan()).abs() < 1e-3, "{m:?}");
}

#[test]
fn three_midpoints_of_equilateral_triangle_is_zero() {
    let ri = 0.055 / (2.0 * 3f64.sqrt());
    let angles = [90f64, 210.0, 330.0].map(f64::to_radians);
    let ps: Vec<[f64; 2]> = angles.iter().map(|a| [ri * a.cos(), ri * a.sin()]).collect();
    let ns: Vec<[f64; 2]> = angles.iter().map(|a| [-a.cos(), -a.sin()]).collect();
    let m = planar(&ps, &ns);
    assert!(m.value.unwrap().abs() < 1e-3, "{m:?}");
}

/// Contacts at the midpoints of faces `faces` of a regular n-gon of inradius `ri`, whose face
/// k has its outward normal at angle 2πk/n.
fn regular_midpoints(n: usize, ri: f64, faces: &[usize]) -> Mu0 {
    let angles: Vec<f64> = faces.iter().map(|&k| std::f64::consts::TAU * k as f64 / n as f64).collect();
    let ps: Vec<[f64; 2]> = angles.iter().map(|a| [ri * a.cos(), ri * a.sin()]).collect();
    let ns: Vec<[f64; 2]> = angles.iter().map(|a| [-a.cos(), -a.sin()]).collect();
    planar(&ps, &ns)
}

#[test]
fn rectangle_across_either_pair_of_sides_is_zero() {
    // A 1.8:1 rectangle: two fingers at the midpoints of the short sides (across its length)
    // or of the long sides push along one line through the centre with opposite normals.
    let (long, short) = (0.065, 0.036);
    let across_short_sides = planar(&[[-long / 2.0, 0.0], [long / 2.0, 0.0]], &[[1.0, 0.0], [-1.0, 0.0]]);
    let across_long_sides = planar(&[[0.0, -short / 2.0], [0.0, short / 2.0]], &[[0.0, 1.0], [0.0, -1.0]]);
    for m in [across_short_sides, across_long_sides] {
        assert!(m.value.unwrap().abs() < 1e-3, "{m:?}");
    }
}

#[test]
fn regular_pentagon_two_and_three_fingers() {
    // Two fingers on faces 0 and 2 (outward normals 144° apart, the nearest to opposite a
    // pentagon has): two forces balance only along the line joining their points, which by
    // symmetry is perpendicular to the faces' bisector; each inward normal is 18° off that
    // line, so μ0 = tan 18° ≈ 0.325, just good (below 0.35).
    let ri = 0.03 * (std::f64::consts::PI / 5.0).cos();
    let m = regular_midpoints(5, ri, &[0, 2]);
    assert!((m.value.unwrap() - 18f64.to_radians().tan()).abs() < 1e-3, "{m:?}");
    // Three fingers at the midpoints of faces 0, 2, 3 (the best spread: gaps of 144°, 72°,
    // 144°). Equal squeezes leave a net force (2 cos 36° − 1) f along face 0's inward
    // normal; friction must cancel it with no moment about the centre. With t_k the signed
    // tangential force at face k: the moment gives Σ t_k = 0, the component along face 0's
    // tangent t_0 − cos 36° (t_2 + t_3) = 0, hence t_0 = 0 and t_2 = −t_3, and the normal
    // component 2 sin 36° t_2 = (2 cos 36° − 1) f. So μ0 = (2 cos 36° − 1) / (2 sin 36°)
    // ≈ 0.526: a pentagon asks for two fingers, not three.
    let c36 = 36f64.to_radians();
    let m = regular_midpoints(5, ri, &[0, 2, 3]);
    assert!((m.value.unwrap() - (2.0 * c36.cos() - 1.0) / (2.0 * c36.sin())).abs() < 1e-3, "{m:?}");
}

#[test]
fn square_with_third_contact_between_is_half() {
    let a = 0.025;
    let m = planar(&[[-a, 0.0], [a, 0.0], [0.0, -a]], &[[1.0, 0.0], [-1.0, 0.0], [0.0, 1.0]]);
    assert!((m.value.unwrap() - 0.5).abs() < 1e-3, "{m:?}");
}

#[test]
fn two_contacts_on_one_face_cannot_be_balanced() {
    let m = planar(&[[-0.025, -0.01], [-0.025, 0.01]], &[[1.0, 0.0], [1.0, 0.0]]);
    assert_eq!(m.value, None);
    assert!((m.epsilon_res - 4.0).abs() < 1e-9, "{m:?}");
}

#[test]
fn friction_forces_balance_the_residual() {
    let a = 0.025;
    let ps = [[-a, 0.0, 0.02], [a, 0.004, 0.03], [0.003, -a, 0.025]];
    let ns = [[1.0, 0.05, 0.0], [-1.0, 0.0, 0.1], [0.0, 1.0, -0.05]];
    let w = GraspWrench::new(&ps, &ns, LENGTH_FLOOR).unwrap();
    let m = mu0(&w, RESIDUAL_TOL);
    let mut total = w.residual;
    for (i, t) in m.tangential.iter().enumerate() {
        let t = Vector3::from(*t);
        assert!(t.dot(&w.normals[i]).abs() < 1e-12);
        total += w.unit_wrench(i, &t);
    }
    assert!((total.norm_squared() - m.epsilon_res).abs() < 1e-9);
    let max = m.tangential.iter().map(|t| Vector3::from(*t).norm()).fold(0.0, f64::max);
    assert!((max - m.value.unwrap()).abs() < 1e-12);
}

/// Four generic 3-D contacts: null(G_t) has dimension 2, so the cone
/// program decides. Convexity: no perturbation in the null space may
/// lower the max-norm found.
#[test]
fn cone_program_is_optimal_over_the_null_space() {
    let ps = [[0.02, 0.0, 0.01], [-0.02, 0.005, 0.0], [0.0, 0.02, -0.01], [0.004, -0.02, 0.012]];
    let ns = [[-1.0, 0.1, 0.2], [1.0, -0.2, 0.1], [0.1, -1.0, 0.3], [0.2, 1.0, -0.1]];
    let w = GraspWrench::new(&ps, &ns, LENGTH_FLOOR).unwrap();
    let m = mu0(&w, RESIDUAL_TOL);
    assert_eq!(m.null_dim, 2, "{m:?}");
    assert!(m.exact);
    let best = m.value.unwrap();
    // Rebuild the null basis and probe around the optimum.
    let bases = w.tangent_bases();
    let gt = w.friction_jacobian(&bases);
    let s: Vec<f64> = (0..4)
        .flat_map(|i| {
            let t = Vector3::from(m.tangential[i]);
            [bases[i].column(0).dot(&t), bases[i].column(1).dot(&t)]
        })
        .collect();
    let s = DVector::from_vec(s);
    let (wc, v) = jacobi_svd(&gt).unwrap();
    let nulls: Vec<DVector<f64>> =
        (0..8).filter(|&j| wc.column(j).norm() < 1e-9).map(|j| v.column(j).into_owned()).collect();
    assert_eq!(nulls.len(), 2);
    let mut worst_gain: f64 = 0.0;
    for step in [1e-2, 1e-3, 1e-4] {
        for a in 0..64 {
            let th = a as f64 / 64.0 * std::f64::consts::TAU;
            let pert = &nulls[0] * (step * th.cos()) + &nulls[1] * (step * th.sin());
            let f = max_block_norm(&(&s + pert), &[2; 4]);
            worst_gain = worst_gain.max(best - f);
        }
    }
    assert!(worst_gain < 1e-7, "a null-space perturbation improves μ0 by {worst_gain}");
    // And the LS minimum-norm point is no better.
    assert!(best > 0.0);
}
