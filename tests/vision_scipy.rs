//! The scale space against scipy.ndimage's full Gaussian derivatives (clamp-to-edge border,
//! kernels truncated at 8σ), stored in `tests/fixtures/vision_scipy/` by
//! `tools/crosscheck/vision_reference.py` (see its docstring for the image and the layout).
//!
//! Error measure, per scale and basis: the largest absolute difference on the stored grid
//! (every border row and column out to 5 px, every fifth inside) divided by the range
//! (max − min) of the reference response over the whole image. It bounds the error of any
//! feature value relative to the spread the learner sees, and unlike a relative L2 it does
//! not hide a bad border strip behind a good interior. The relative L2 (grid RMS error over
//! the full-image RMS) is printed beside it.

use std::path::Path;

use preshape::vision::filters::Plane;
use preshape::vision::scale_space::ScaleSpace;

struct Reference {
    plane: Plane,
    sigmas: Vec<f64>,
    coords: Vec<usize>,
    range: Vec<Vec<f64>>,
    rms: Vec<Vec<f64>>,
    values: Vec<f32>,
}

fn load() -> Reference {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/vision_scipy");
    let meta: serde_json::Value = serde_json::from_slice(&std::fs::read(dir.join("meta.json")).unwrap()).unwrap();
    let (w, h) = (meta["width"].as_u64().unwrap() as usize, meta["height"].as_u64().unwrap() as usize);
    let bytes = std::fs::read(dir.join("image.u8")).unwrap();
    assert_eq!(bytes.len(), w * h);
    let plane = Plane { width: w, height: h, data: bytes.iter().map(|&v| v as f32 / 255.0).collect() };
    let floats = |v: &serde_json::Value| v.as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect::<Vec<_>>();
    let table = |k: &str| meta[k].as_array().unwrap().iter().map(floats).collect::<Vec<_>>();
    let raw = std::fs::read(dir.join("responses.f32")).unwrap();
    let values = raw.chunks_exact(4).map(|c| f32::from_le_bytes([c[0], c[1], c[2], c[3]])).collect();
    Reference {
        plane,
        sigmas: floats(&meta["sigmas"]),
        coords: floats(&meta["coords"]).into_iter().map(|c| c as usize).collect(),
        range: table("range"),
        rms: table("rms"),
        values,
    }
}

/// (max abs error / range, relative L2) per scale and basis.
fn errors(r: &Reference, ss: &ScaleSpace) -> Vec<[(f64, f64); 5]> {
    let n = r.coords.len();
    let w = r.plane.width;
    (0..r.sigmas.len())
        .map(|l| {
            let lev = ss.level(l);
            std::array::from_fn(|b| {
                let refv = &r.values[(l * 5 + b) * n * n..(l * 5 + b + 1) * n * n];
                let (mut max, mut sq) = (0.0f64, 0.0f64);
                for (i, &y) in r.coords.iter().enumerate() {
                    for (j, &x) in r.coords.iter().enumerate() {
                        let d = (lev[y * w + x][b] - refv[i * n + j]) as f64;
                        max = max.max(d.abs());
                        sq += d * d;
                    }
                }
                (max / r.range[l][b], (sq / (n * n) as f64).sqrt() / r.rms[l][b])
            })
        })
        .collect()
}

#[test]
fn scale_space_matches_scipy_full_gaussian_derivatives() {
    let r = load();
    let ss = ScaleSpace::new(&r.plane, 1.0, r.sigmas.len());
    for (a, b) in ss.sigmas().iter().zip(&r.sigmas) {
        assert!((a - b).abs() < 1e-12);
    }
    let e = errors(&r, &ss);
    let names = ["x", "y", "xx", "xy", "yy"];
    for (l, row) in e.iter().enumerate() {
        let cells: Vec<String> = row.iter().zip(names).map(|((m, q), n)| format!("{n} {m:.2e}/{q:.2e}")).collect();
        println!("σ = {:6.3}: {}", r.sigmas[l], cells.join("  "));
    }
    for (l, row) in e.iter().enumerate() {
        let bound = if r.sigmas[l] < 3.0 { 1e-3 } else { 0.025 };
        for (b, &(m, _)) in row.iter().enumerate() {
            assert!(m <= bound, "σ = {:.3} basis {}: max error {m:.2e} of the range > {bound}", r.sigmas[l], names[b]);
        }
    }
}
