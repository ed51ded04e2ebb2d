//! Temporary diagnostic: where do link contacts happen?
use preshape::hand::{Fingertips, HandModel, HandParams};
use preshape::haptics::FingerSet;
use preshape::rng::{stream, Stage};
use preshape::world::{Category, CrossSection, GraspWorld, ObjectSpec};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let tri = args.get(1).map(|s| s == "tri").unwrap_or(false);
    let three = args.get(2).map(|s| s == "3").unwrap_or(false);
    let az: f64 = args.get(3).and_then(|s| s.parse().ok()).unwrap_or(0.0);
    let section = if tri {
        let r = 0.055 / 3f64.sqrt();
        CrossSection::Polygon([90f64, 210.0, 330.0].iter().map(|a| [r * a.to_radians().cos(), r * a.to_radians().sin()]).collect())
    } else {
        CrossSection::Polygon(vec![[-0.025, -0.025], [0.025, -0.025], [0.025, 0.025], [-0.025, 0.025]])
    };
    let o = ObjectSpec { category: if tri {Category::Triangle} else {Category::Cube}, section, height: 0.05, center: [0.0, 0.0], azimuth: 0.0, albedo: 0.5, density: 600.0 };
    let p = HandParams::default().noiseless();
    let mut w = GraspWorld::new(&o, &HandModel::default_model(), &p, stream(1, 0, Stage::Sensor)).unwrap();
    let fs = if three { FingerSet::Triple } else { FingerSet::Pair01 };
    let pl = fs.placements(az.to_radians());
    w.preshape(o.center, 0.025, 0.05, &pl).unwrap();
    println!("after preshape steps {} links {:?} shift {:.2}mm", w.steps(), w.link_contacts(), w.object_shift()*1e3);
    for f in fs.fingers() {
        let a = w.approach(*f);
        println!("approach {f}: {:?}\n  steps {} links {:?} shift {:.2}mm", a, w.steps(), w.link_contacts().len(), w.object_shift()*1e3);
        for i in 0..3 { println!("   finger {i} links {:?}", w.link_origins(i)); }
    }
    for l in w.link_contacts() { println!("  {:?}", l); }
}
