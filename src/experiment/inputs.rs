//! Reading the user's input files: scene, hand model (URDF) and images. The
//! library below `experiment` parses and validates text and pixels; only this
//! module opens the files, so the limits are checked before anything large is read.

use std::path::Path;

use image::GrayImage;

use crate::hand::urdf_check::{mesh_files, MAX_URDF_BYTES};
use crate::hand::{HandError, HandModel};
use crate::object::mesh::{mesh_template, parse_obj, parse_stl, MeshTemplate, UpAxis};
use crate::scene::{SceneError, ValidScene, DEFAULT_SCENE, DEFAULT_SCENE_NAME};

/// Largest scene file read (bytes); the shipped scenes have about 1 kB.
pub const MAX_SCENE_BYTES: u64 = 1 << 20;

/// The default `--max-pixels` of `features --image`: 4 megapixels (2048 × 2048).
pub const DEFAULT_MAX_PIXELS: u64 = 2048 * 2048;

/// Why an input image could not be used; always names the file.
#[derive(Debug, thiserror::Error)]
pub enum ImageInputError {
    /// The file could not be opened or read.
    #[error("{file}: cannot read the image: {reason}")]
    Read {
        /// The file.
        file: String,
        /// The reason.
        reason: String,
    },
    /// The header declares more pixels than allowed.
    #[error("{file}: the image is {width}x{height} = {pixels} pixels, more than the limit of {limit} (--max-pixels)")]
    TooLarge {
        /// The file.
        file: String,
        /// Declared width.
        width: u32,
        /// Declared height.
        height: u32,
        /// width × height.
        pixels: u64,
        /// The limit.
        limit: u64,
    },
    /// The header declares an empty image.
    #[error("{file}: the image is {width}x{height}: it has no pixels")]
    Empty {
        /// The file.
        file: String,
        /// Declared width.
        width: u32,
        /// Declared height.
        height: u32,
    },
    /// The pixels could not be decoded.
    #[error("{file}: {reason}")]
    Decode {
        /// The file.
        file: String,
        /// The decoder's reason.
        reason: String,
    },
}

fn read_limited(path: &Path, limit: u64) -> Result<String, std::io::Error> {
    use std::io::Read;
    let file = std::fs::File::open(path)?;
    if file.metadata()?.is_dir() {
        return Err(std::io::Error::new(std::io::ErrorKind::IsADirectory, "is a directory"));
    }
    let mut bytes = Vec::new();
    file.take(limit + 1).read_to_end(&mut bytes)?;
    if bytes.len() as u64 > limit {
        return Err(std::io::Error::other(format!("the file is larger than {limit} bytes")));
    }
    String::from_utf8(bytes).map_err(|_| std::io::Error::other("the file is not valid UTF-8"))
}

/// Loads the scene at `path` (the embedded default when `None`) with `--set` overrides, and
/// the mesh files it names (`objects.mesh`, relative to the scene file's folder; to the
/// working directory for the embedded scene).
pub fn load_scene(path: Option<&Path>, overrides: &[String]) -> Result<ValidScene, SceneError> {
    let scene = load_scene_settings(path, overrides)?;
    load_meshes(scene, path)
}

/// The scene at `path` with `--set` overrides, checked, without reading its mesh files (for
/// what needs only its settings, e.g. the metrics a sweep merges with).
pub fn load_scene_settings(path: Option<&Path>, overrides: &[String]) -> Result<ValidScene, SceneError> {
    Ok(match path {
        None => crate::scene::load_str(DEFAULT_SCENE, DEFAULT_SCENE_NAME, overrides)?,
        Some(p) => {
            let file = p.display().to_string();
            let text =
                read_limited(p, MAX_SCENE_BYTES).map_err(|source| SceneError::Read { file: file.clone(), source })?;
            crate::scene::load_str(&text, &file, overrides)?
        }
    })
}

/// Reads and prepares the mesh files `scene` names (relative to the scene file's folder).
fn load_meshes(scene: ValidScene, path: Option<&Path>) -> Result<ValidScene, SceneError> {
    if scene.objects.mesh.is_empty() {
        return Ok(scene);
    }
    let base = path.and_then(Path::parent).unwrap_or(Path::new(""));
    let scene_file = path.map_or(DEFAULT_SCENE_NAME.to_string(), |p| p.display().to_string());
    let mut meshes = Vec::with_capacity(scene.objects.mesh.len());
    for name in &scene.objects.mesh {
        let mesh_path = base.join(name);
        let bad = |problem: String| SceneError::Mesh {
            file: scene_file.clone(),
            mesh: mesh_path.display().to_string(),
            problem,
        };
        meshes.push(load_mesh(&mesh_path, scene.objects.mesh_up, scene.objects.mesh_size).map_err(bad)?);
    }
    Ok(scene.with_meshes(meshes))
}

/// The largest mesh file read (bytes).
pub const MAX_MESH_BYTES: u64 = 64 << 20;

/// Reads an OBJ or STL file (by its extension) and prepares it as an object.
fn load_mesh(path: &Path, up: UpAxis, size: f64) -> Result<MeshTemplate, String> {
    let ext = path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase);
    let name = path.file_name().map_or_else(|| path.display().to_string(), |n| n.to_string_lossy().into_owned());
    let bytes = {
        use std::io::Read;
        let file = std::fs::File::open(path).map_err(|e| format!("cannot read: {e}"))?;
        let mut bytes = Vec::new();
        file.take(MAX_MESH_BYTES + 1).read_to_end(&mut bytes).map_err(|e| format!("cannot read: {e}"))?;
        if bytes.len() as u64 > MAX_MESH_BYTES {
            return Err(format!("larger than {MAX_MESH_BYTES} bytes"));
        }
        bytes
    };
    let mesh = match ext.as_deref() {
        Some("obj") => {
            parse_obj(std::str::from_utf8(&bytes).map_err(|_| "an OBJ file must be text (UTF-8)".to_string())?)
        }
        Some("stl") => parse_stl(&bytes),
        _ => return Err("unknown mesh format: the file name must end in .obj or .stl".into()),
    }
    .map_err(|e| e.to_string())?;
    mesh_template(&name, &mesh, up, size).map_err(|e| e.to_string())
}

/// Reads, validates and checks the URDF at `path` (at most
/// [`crate::hand::urdf_check::MAX_URDF_BYTES`]); visual mesh
/// files must exist (relative paths are taken from the URDF's folder).
pub fn load_hand(path: &Path) -> Result<HandModel, HandError> {
    let file = path.display().to_string();
    let text = read_limited(path, MAX_URDF_BYTES as u64)
        .map_err(|e| HandError::Io { file: file.clone(), reason: e.to_string() })?;
    let model = HandModel::from_urdf_str(&text, &file)?;
    let base = path.parent().unwrap_or(Path::new("."));
    for (element, name) in mesh_files(&model.robot) {
        let missing = |reason: String| HandError::Model { file: file.clone(), element: element.clone(), reason };
        if name.starts_with("package://") {
            return Err(missing(format!(
                "<mesh filename=\"{name}\">: package:// paths cannot be resolved; give a path relative to the URDF"
            )));
        }
        let rel = name.strip_prefix("file://").unwrap_or(&name);
        let mesh = base.join(rel);
        if !mesh.is_file() {
            return Err(missing(format!("<mesh filename=\"{name}\">: the file {} does not exist", mesh.display())));
        }
    }
    Ok(model)
}

/// Reads the image at `path` as grayscale, refusing (from its header, before
/// decoding) images of more than `max_pixels` pixels.
pub fn load_image(path: &Path, max_pixels: u64) -> Result<GrayImage, ImageInputError> {
    let file = path.display().to_string();
    let read = |e: std::io::Error| ImageInputError::Read { file: file.clone(), reason: e.to_string() };
    let decode = |e: image::ImageError| ImageInputError::Decode { file: file.clone(), reason: e.to_string() };
    let open = || -> Result<image::ImageReader<std::io::BufReader<std::fs::File>>, ImageInputError> {
        if std::fs::metadata(path).map_err(read)?.is_dir() {
            return Err(ImageInputError::Read { file: file.clone(), reason: "is a directory".into() });
        }
        image::ImageReader::open(path).map_err(read)?.with_guessed_format().map_err(read)
    };
    let (width, height) = open()?.into_dimensions().map_err(decode)?;
    let pixels = width as u64 * height as u64;
    if pixels == 0 {
        return Err(ImageInputError::Empty { file, width, height });
    }
    if pixels > max_pixels {
        return Err(ImageInputError::TooLarge { file, width, height, pixels, limit: max_pixels });
    }
    // The decoder is bounded too, in case the file changed since its header was read.
    let mut reader = open()?;
    let mut limits = image::Limits::default();
    limits.max_image_width = Some(width);
    limits.max_image_height = Some(height);
    limits.max_alloc = Some(pixels.saturating_mul(16).saturating_add(1 << 20));
    reader.limits(limits);
    Ok(reader.decode().map_err(decode)?.to_luma8())
}
