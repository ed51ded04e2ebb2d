//! User meshes as objects (`objects.mesh`): OBJ and STL triangle meshes, checked to be closed
//! 2-manifolds, turned upright, scaled and reduced to their convex hull, which the physics and
//! the renderer both use (docs/algorithms.md §1, "User meshes"). Parsing works on text and bytes
//! handed in by the caller; reading the files is the experiment's job.

use rapier3d::math::Vector;
use rapier3d::parry::transformation::convex_hull;
use serde::{Deserialize, Serialize};

/// The most vertices and triangles a mesh may have (a typo or a scan cannot exhaust memory).
pub const MAX_MESH_ELEMENTS: usize = 1_000_000;

/// The largest coordinate magnitude accepted, in the file's units (a kilometre in metres, a
/// metre in microns): beyond it the f32 geometry of the physics would lose the shape.
pub const MAX_COORDINATE: f64 = 1e6;

/// Why a mesh cannot be an object; the caller adds the file name.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MeshError {
    /// The file does not parse.
    #[error("line {line}: {problem}")]
    Syntax {
        /// 1-based line (0 for binary STL).
        line: usize,
        /// What is wrong.
        problem: String,
    },
    /// The mesh is not a closed 2-manifold or is otherwise unusable.
    #[error("{0}")]
    Shape(String),
}

/// A triangle mesh as read.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct TriMesh {
    /// Vertex positions.
    pub vertices: Vec<[f64; 3]>,
    /// Triangles as vertex indices.
    pub triangles: Vec<[usize; 3]>,
}

/// Parses Wavefront OBJ: `v x y z` and `f` lines (polygons are fanned into triangles; the
/// `v/vt/vn` forms and negative indices are accepted); other statements are ignored.
pub fn parse_obj(text: &str) -> Result<TriMesh, MeshError> {
    let mut m = TriMesh::default();
    for (i, raw) in text.lines().enumerate() {
        let line = i + 1;
        let bad = |problem: String| MeshError::Syntax { line, problem };
        let mut words = raw.split_whitespace();
        match words.next() {
            Some("v") => {
                let xyz: Vec<f64> = words
                    .take(3)
                    .map(|w| w.parse::<f64>())
                    .collect::<Result<_, _>>()
                    .map_err(|e| bad(format!("vertex: {e}")))?;
                if xyz.len() != 3 || xyz.iter().any(|x| !x.is_finite()) {
                    return Err(bad("a vertex needs three finite coordinates".into()));
                }
                m.vertices.push([xyz[0], xyz[1], xyz[2]]);
            }
            Some("f") => {
                let mut idx = Vec::new();
                for w in words {
                    let first = w.split('/').next().unwrap_or("");
                    let k: i64 = first.parse().map_err(|e| bad(format!("face index {w:?}: {e}")))?;
                    let n = m.vertices.len() as i64;
                    let k = if k < 0 { n + k } else { k - 1 };
                    if !(0..n).contains(&k) {
                        return Err(bad(format!("face index {w} names no vertex (there are {n} so far)")));
                    }
                    idx.push(k as usize);
                }
                if idx.len() < 3 {
                    return Err(bad("a face needs at least three vertices".into()));
                }
                for j in 1..idx.len() - 1 {
                    m.triangles.push([idx[0], idx[j], idx[j + 1]]);
                }
            }
            _ => {}
        }
        if m.vertices.len() > MAX_MESH_ELEMENTS || m.triangles.len() > MAX_MESH_ELEMENTS {
            return Err(bad(format!("more than {MAX_MESH_ELEMENTS} vertices or triangles")));
        }
    }
    Ok(m)
}

/// Parses STL, binary or ASCII (`solid` … `facet` … `vertex x y z` …). Vertices are merged by
/// exact position, so shared edges can be checked.
pub fn parse_stl(bytes: &[u8]) -> Result<TriMesh, MeshError> {
    // The binary size rule decides first: a binary header may itself begin with "solid".
    let binary_size = bytes.len() >= 84
        && u32::from_le_bytes([bytes[80], bytes[81], bytes[82], bytes[83]]) as usize * 50 + 84 == bytes.len();
    let ascii =
        !binary_size && bytes.starts_with(b"solid") && std::str::from_utf8(bytes).is_ok_and(|t| t.contains("facet"));
    let corners: Vec<[f64; 3]> =
        if ascii { stl_ascii_corners(std::str::from_utf8(bytes).unwrap_or(""))? } else { stl_binary_corners(bytes)? };
    let mut m = TriMesh::default();
    let mut index: std::collections::HashMap<[u64; 3], usize> = std::collections::HashMap::new();
    for tri in corners.chunks(3) {
        let mut t = [0; 3];
        for (k, p) in tri.iter().enumerate() {
            // + 0.0 turns −0.0 into 0.0, so a corner written both ways is one vertex.
            let key = p.map(|x| (x + 0.0).to_bits());
            t[k] = *index.entry(key).or_insert_with(|| {
                m.vertices.push(*p);
                m.vertices.len() - 1
            });
        }
        m.triangles.push(t);
    }
    Ok(m)
}

fn stl_ascii_corners(text: &str) -> Result<Vec<[f64; 3]>, MeshError> {
    let mut out = Vec::new();
    for (i, raw) in text.lines().enumerate() {
        let mut words = raw.split_whitespace();
        if words.next() == Some("vertex") {
            let bad = |problem: String| MeshError::Syntax { line: i + 1, problem };
            let xyz: Vec<f64> =
                words.map(|w| w.parse::<f64>()).collect::<Result<_, _>>().map_err(|e| bad(format!("vertex: {e}")))?;
            if xyz.len() != 3 || xyz.iter().any(|x| !x.is_finite()) {
                return Err(bad("a vertex needs three finite coordinates".into()));
            }
            out.push([xyz[0], xyz[1], xyz[2]]);
            if out.len() > 3 * MAX_MESH_ELEMENTS {
                return Err(bad(format!("more than {MAX_MESH_ELEMENTS} triangles")));
            }
        }
    }
    if out.len() % 3 != 0 {
        return Err(MeshError::Syntax { line: 0, problem: "the vertices do not make whole triangles".into() });
    }
    Ok(out)
}

fn stl_binary_corners(bytes: &[u8]) -> Result<Vec<[f64; 3]>, MeshError> {
    let bad = |problem: String| MeshError::Syntax { line: 0, problem };
    if bytes.len() < 84 {
        return Err(bad("too short for a binary STL (and not ASCII STL)".into()));
    }
    let n = u32::from_le_bytes([bytes[80], bytes[81], bytes[82], bytes[83]]) as usize;
    if n > MAX_MESH_ELEMENTS {
        return Err(bad(format!("{n} triangles, more than {MAX_MESH_ELEMENTS}")));
    }
    if bytes.len() != 84 + 50 * n {
        return Err(bad(format!("binary STL of {n} triangles must be {} bytes, is {}", 84 + 50 * n, bytes.len())));
    }
    let mut out = Vec::with_capacity(3 * n);
    for t in 0..n {
        let rec = &bytes[84 + 50 * t..84 + 50 * (t + 1)];
        for k in 0..3 {
            let at = 12 + 12 * k;
            let f =
                |o: usize| f32::from_le_bytes([rec[at + o], rec[at + o + 1], rec[at + o + 2], rec[at + o + 3]]) as f64;
            let p = [f(0), f(4), f(8)];
            if p.iter().any(|x| !x.is_finite()) {
                return Err(bad(format!("triangle {t}: a coordinate is not finite")));
            }
            out.push(p);
        }
    }
    Ok(out)
}

/// Checks that the mesh is a closed, consistently oriented 2-manifold: every edge is shared by
/// exactly two triangles, which traverse it in opposite directions, and no triangle is
/// degenerate.
pub fn check_manifold(m: &TriMesh) -> Result<(), MeshError> {
    if m.triangles.len() < 4 {
        return Err(MeshError::Shape(format!("{} triangles cannot close a solid", m.triangles.len())));
    }
    // Per undirected edge: how often it is traversed low→high and high→low.
    let mut edges: std::collections::HashMap<(usize, usize), (u32, u32)> = std::collections::HashMap::new();
    for (t, tri) in m.triangles.iter().enumerate() {
        if tri[0] == tri[1] || tri[1] == tri[2] || tri[0] == tri[2] {
            return Err(MeshError::Shape(format!("triangle {t} repeats a vertex")));
        }
        for k in 0..3 {
            let (a, b) = (tri[k], tri[(k + 1) % 3]);
            let e = edges.entry((a.min(b), a.max(b))).or_insert((0, 0));
            if a < b {
                e.0 += 1;
            } else {
                e.1 += 1;
            }
        }
    }
    let mut sorted: Vec<_> = edges.into_iter().collect();
    sorted.sort_unstable();
    for ((a, b), (fwd, back)) in sorted {
        let uses = fwd + back;
        if (fwd, back) != (1, 1) {
            let problem = if uses == 1 {
                "is on one triangle only (a hole: the mesh is not closed)"
            } else if uses != 2 {
                "is shared by more than two triangles (not a 2-manifold)"
            } else {
                "is traversed the same way by both triangles (inconsistent orientation)"
            };
            return Err(MeshError::Shape(format!("edge between vertices {} and {} {problem}", a + 1, b + 1)));
        }
    }
    Ok(())
}

/// Which axis of the file points up.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum UpAxis {
    /// +z is up (STL and most CAD).
    #[default]
    Z,
    /// +y is up (most OBJ exporters).
    Y,
}

/// A mesh ready to be placed: its convex hull's vertices, upright, centred on the hull's
/// centre of mass horizontally and on mid-height vertically, scaled so that its widest
/// horizontal extent is the requested size.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MeshTemplate {
    /// The file's name (for records and figures).
    pub name: String,
    /// Hull vertices in the object frame (m).
    pub hull: Vec<[f64; 3]>,
}

/// The object frame's hull of `m`: up axis turned onto z, convex hull, scaled so that the
/// largest distance between two hull vertices in plan view is `size` (m), centred.
pub fn mesh_template(name: &str, m: &TriMesh, up: UpAxis, size: f64) -> Result<MeshTemplate, MeshError> {
    check_manifold(m)?;
    if m.vertices.iter().flatten().any(|x| x.abs() > MAX_COORDINATE) {
        return Err(MeshError::Shape(format!("a coordinate exceeds ±{MAX_COORDINATE:e} (scale the file down)")));
    }
    let upright: Vec<[f64; 3]> = m
        .vertices
        .iter()
        .map(|v| match up {
            UpAxis::Z => *v,
            UpAxis::Y => [v[0], -v[2], v[1]],
        })
        .collect();
    let pts: Vec<Vector> = upright.iter().map(|v| Vector::new(v[0] as f32, v[1] as f32, v[2] as f32)).collect();
    let (hull_pts, _) = convex_hull(&pts);
    if hull_pts.len() < 4 {
        return Err(MeshError::Shape("the mesh is flat: its convex hull has no volume".into()));
    }
    let hull: Vec<[f64; 3]> = hull_pts.iter().map(|p| [p.x as f64, p.y as f64, p.z as f64]).collect();
    let mut width: f64 = 0.0;
    for a in &hull {
        for b in &hull {
            width = width.max((a[0] - b[0]).hypot(a[1] - b[1]));
        }
    }
    let (zmin, zmax) = hull.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| (lo.min(p[2]), hi.max(p[2])));
    if !(width > 0.0 && zmax > zmin) {
        return Err(MeshError::Shape("the mesh has no extent in plan view or in height".into()));
    }
    let s = size / width;
    let scaled: Vec<[f64; 3]> = hull.iter().map(|p| [p[0] * s, p[1] * s, (p[2] - (zmin + zmax) / 2.0) * s]).collect();
    // Centre horizontally on the hull's centre of mass (where the hand is centred).
    let com = hull_centre_of_mass(&scaled);
    let hull = scaled.into_iter().map(|p| [p[0] - com[0], p[1] - com[1], p[2]]).collect();
    Ok(MeshTemplate { name: name.to_string(), hull })
}

/// The centre of mass of the convex hull of `points` (uniform density), by parry.
pub fn hull_centre_of_mass(points: &[[f64; 3]]) -> [f64; 3] {
    use rapier3d::parry::shape::SharedShape;
    let pts: Vec<Vector> = points.iter().map(|v| Vector::new(v[0] as f32, v[1] as f32, v[2] as f32)).collect();
    match SharedShape::convex_hull(&pts) {
        Some(s) => {
            let c = s.mass_properties(1.0).local_com;
            [c.x as f64, c.y as f64, c.z as f64]
        }
        None => [0.0; 3],
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const CUBE_OBJ: &str = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n\
f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n";

    #[test]
    fn a_cube_obj_is_a_closed_manifold_scaled_and_centred() {
        let m = parse_obj(CUBE_OBJ).unwrap();
        assert_eq!((m.vertices.len(), m.triangles.len()), (8, 12));
        let t = mesh_template("cube.obj", &m, UpAxis::Z, 0.05).unwrap();
        // Plan-view width is the diagonal: side 0.05/√2.
        let side = 0.05 / 2f64.sqrt();
        for p in &t.hull {
            assert!((p[0].abs() - side / 2.0).abs() < 1e-6 && (p[2].abs() - side / 2.0).abs() < 1e-6, "{p:?}");
        }
    }

    #[test]
    fn holes_double_edges_and_flipped_faces_are_refused() {
        let open = CUBE_OBJ.replace("f 4 1 5 8\n", "");
        let e = check_manifold(&parse_obj(&open).unwrap()).unwrap_err().to_string();
        assert!(e.contains("not closed"), "{e}");
        let flipped = CUBE_OBJ.replace("f 4 1 5 8", "f 8 5 1 4");
        let e = check_manifold(&parse_obj(&flipped).unwrap()).unwrap_err().to_string();
        assert!(e.contains("orientation"), "{e}");
        let doubled = format!("{CUBE_OBJ}f 1 4 3 2\n");
        assert!(check_manifold(&parse_obj(&doubled).unwrap()).is_err());
        assert!(parse_obj("v 1 2\n").unwrap_err().to_string().starts_with("line 1"));
        assert!(parse_obj("v 0 0 0\nf 1 2 3\n").unwrap_err().to_string().contains("names no vertex"));
    }

    #[test]
    fn binary_and_ascii_stl_agree() {
        let m = parse_obj(CUBE_OBJ).unwrap();
        let mut bin = vec![0u8; 80];
        bin.extend((m.triangles.len() as u32).to_le_bytes());
        let mut ascii = String::from("solid cube\n");
        for t in &m.triangles {
            bin.extend([0u8; 12]);
            ascii.push_str("facet normal 0 0 0\nouter loop\n");
            for &k in t {
                for c in m.vertices[k] {
                    bin.extend((c as f32).to_le_bytes());
                }
                let v = m.vertices[k];
                ascii.push_str(&format!("vertex {} {} {}\n", v[0], v[1], v[2]));
            }
            bin.extend([0u8; 2]);
            ascii.push_str("endloop\nendfacet\n");
        }
        ascii.push_str("endsolid cube\n");
        let (b, a) = (parse_stl(&bin).unwrap(), parse_stl(ascii.as_bytes()).unwrap());
        assert_eq!((b.vertices.len(), b.triangles.len()), (8, 12));
        assert_eq!(a, b);
        check_manifold(&a).unwrap();
        assert!(parse_stl(&bin[..100]).unwrap_err().to_string().contains("bytes"));
        // A binary header that begins "solid facet" is still binary; −0 and 0 are one vertex.
        let mut tricky = bin.clone();
        tricky[..11].copy_from_slice(b"solid facet");
        let zero = (0.0f32).to_le_bytes();
        for at in (96..tricky.len()).step_by(4).take(3) {
            if tricky[at..at + 4] == zero {
                tricky[at..at + 4].copy_from_slice(&(-0.0f32).to_le_bytes());
            }
        }
        let t = parse_stl(&tricky).unwrap();
        assert_eq!((t.vertices.len(), t.triangles.len()), (8, 12));
        check_manifold(&t).unwrap();
        let huge = CUBE_OBJ.replace("v 1 0 0\n", "v 1e39 0 0\n");
        assert!(mesh_template("huge.obj", &parse_obj(&huge).unwrap(), UpAxis::Z, 0.05)
            .unwrap_err()
            .to_string()
            .contains("exceeds"));
    }
}
