//! Overlays: salient points and a feature at its best match are drawn where they are.
mod vision_support;

use preshape::rng::PreshapeRng;
use preshape::vision::draw::{draw_feature, draw_salient};
use preshape::vision::generate::sample_edgel_pair;
use preshape::vision::{expand_feature, Measurements, SalientKind, VisionParams};
use rand::SeedableRng;
use vision_support::{prism_image, Prism};

fn colored(px: &image::Rgb<u8>) -> bool {
    !(px[0] == px[1] && px[1] == px[2])
}

#[test]
fn salient_overlay_marks_every_point() {
    let img = prism_image(Prism::Triangle, 0.4, 1.0, [0.0, 0.0], 3);
    let m = Measurements::new(&img, &VisionParams::default()).unwrap();
    let out = draw_salient(&img, &m, 3);
    assert_eq!((out.width(), out.height()), (384, 384));
    let edgels: Vec<_> = m.salient_points().iter().filter(|p| p.kind == SalientKind::Edgel).collect();
    // A triangle's three edges give many edgels; an empty list would make the loop below vacuous.
    assert!(edgels.len() >= 10, "only {} edgels on a triangle", edgels.len());
    for p in edgels {
        // The segment passes through the edgel's centre.
        let (x, y) = ((p.x + 0.5) * 3.0 - 0.5, (p.y + 0.5) * 3.0 - 0.5);
        let near = (-1i64..=1).any(|dy| {
            (-1i64..=1).any(|dx| colored(out.get_pixel((x.round() as i64 + dx) as u32, (y.round() as i64 + dy) as u32)))
        });
        assert!(near, "no marker at edgel ({:.1}, {:.1})", p.x, p.y);
    }
    // Far from the object the image is untouched.
    assert!(!colored(out.get_pixel(6, 6)));
}

#[test]
fn feature_overlay_joins_its_primitives() {
    let img = prism_image(Prism::Square, 0.2, 1.0, [0.0, 0.0], 4);
    let p = VisionParams::default();
    let m = Measurements::new(&img, &p).unwrap();
    let mut rng = PreshapeRng::seed_from_u64(1);
    let f = sample_edgel_pair(&m, &p, &mut rng).and_then(|f| expand_feature(&f, &m, &p, &mut rng)).unwrap();
    let best = f.evaluate(&m).unwrap();
    let places = f.placements(&m, best.reference);
    let out = draw_feature(&img, &f, &m, 2);
    // An edgel pair expanded at least once: the feature has links to check.
    assert!(places.len() >= 2, "the feature has {} placed primitives", places.len());
    for w in places.windows(2) {
        // The midpoint of every link is drawn.
        let mid = [(w[0].position[0] + w[1].position[0]) / 2.0, (w[0].position[1] + w[1].position[1]) / 2.0];
        let (x, y) = ((mid[0] + 0.5) * 2.0 - 0.5, (mid[1] + 0.5) * 2.0 - 0.5);
        let hit = (-1i64..=1).any(|d| colored(out.get_pixel((x.round() as i64 + d) as u32, y.round() as u32)));
        assert!(hit, "link midpoint {mid:?} not drawn");
    }
}
