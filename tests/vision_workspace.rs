//! Reused scratch memory never changes a result: measuring with a fresh workspace, with one
//! that measured other (larger and smaller) images before, through the thread's own
//! workspace (`Measurements::new`), and extracting salient points from a finished scale
//! space instead of while filtering, all give the same bits.
mod vision_support;

use preshape::vision::filters::Plane;
use preshape::vision::saliency::{salient_points, SalientScratch};
use preshape::vision::scale_space::{scale_count, ScaleSpace};
use preshape::vision::{Measurements, SalientPoint, VisionParams, VisionWorkspace};
use vision_support::{prism_image, Prism};

/// FNV-1a over the bits of every response, salient point and own vector.
fn digest(m: &Measurements) -> u64 {
    let mut h = 0xcbf29ce484222325u64;
    let mut eat = |bits: u64| {
        h ^= bits;
        h = h.wrapping_mul(0x100000001b3);
    };
    let ss = m.scale_space();
    for l in 0..ss.sigmas().len() {
        ss.level(l).iter().flatten().for_each(|v| eat(v.to_bits() as u64));
    }
    for (i, p) in m.salient_points().iter().enumerate() {
        point_bits(p).into_iter().for_each(&mut eat);
        m.own_vector(i).iter().for_each(|v| eat(v.to_bits()));
    }
    h
}

fn point_bits(p: &SalientPoint) -> [u64; 6] {
    [p.kind as u64, p.x.to_bits(), p.y.to_bits(), p.scale.to_bits(), p.orientation.to_bits(), p.strength.to_bits()]
}

#[test]
fn reused_workspaces_give_the_same_bits() {
    let p = VisionParams::default();
    let a = prism_image(Prism::Square, 0.3, 1.0, [0.0, 0.0], 1);
    let b = prism_image(Prism::Square, 1.1, 1.3, [4.0, -3.0], 7);
    let small = image::GrayImage::from_fn(40, 33, |x, y| image::Luma([((x * 7 + y * 3) % 200) as u8]));
    let fresh = |img| digest(&VisionWorkspace::new().measure(img, &p).unwrap());
    let (da, db, ds) = (fresh(&a), fresh(&b), fresh(&small));
    let mut ws = VisionWorkspace::new();
    for img in [&b, &small, &a, &a, &small, &b] {
        let want = if std::ptr::eq(img, &a) {
            da
        } else if std::ptr::eq(img, &b) {
            db
        } else {
            ds
        };
        assert_eq!(digest(&ws.measure(img, &p).unwrap()), want);
        assert_eq!(digest(&Measurements::new(img, &p).unwrap()), want);
    }
    println!("digest of the benchmark image: {da:016x}");
}

#[test]
fn salient_points_from_a_finished_scale_space_are_the_same() {
    let p = VisionParams::default();
    for img in
        [prism_image(Prism::Square, 0.3, 1.0, [0.0, 0.0], 1), prism_image(Prism::Square, 0.8, 0.8, [2.0, 5.0], 3)]
    {
        let m = Measurements::new(&img, &p).unwrap();
        let plane = Plane::from_gray(&img);
        let ss = ScaleSpace::new(&plane, p.sigma_0, scale_count(p.sigma_0, p.max_sigma_fraction * 128.0));
        let pts = salient_points(&ss, &p, &mut SalientScratch::default());
        assert_eq!(pts.len(), m.salient_points().len());
        for (q, r) in pts.iter().zip(m.salient_points()) {
            assert_eq!(point_bits(q), point_bits(r));
        }
    }
}
