//! glTF 2.0 import (.gltf with external or embedded `data:` buffers, and .glb) into a
//! [`Scene`].
//!
//! What is read: the default scene's node hierarchy (world matrices), every triangle-list
//! primitive of its meshes (POSITION, NORMAL, TANGENT, TEXCOORD_0 and _1, COLOR_0, indices;
//! other primitive modes are skipped with a warning), materials, their textures (PNG or
//! JPEG, decoded here on all cores with the `image` crate into RGBA8), KHR_lights_punctual
//! lights and every perspective camera. Missing normals are generated with
//! [`shapes::generate_normals`]; missing tangents, where a material has a normal map, with
//! MikkTSpace ([`shapes::generate_tangents`]); missing indices are generated as 0, 1, 2, ...
//!
//! [`shapes::generate_normals`]: crate::scene::shapes::generate_normals
//! [`shapes::generate_tangents`]: crate::scene::shapes::generate_tangents
//! [`LocalLight::default_range_m`]: crate::scene::LocalLight::default_range_m
//!
//! Materials are glTF's whole core model: base colour (sRGB, times vertex colour),
//! metallic-roughness (B = metal, G = rough; the G-buffer converts it per pixel to the
//! renderer's diffuse albedo `base * (1 - metal)`, specular colour `lerp(0.04, base, metal)`
//! and gloss `1 - rough`, so a metalness kept in a texture works), the tangent-space normal
//! map with its scale, occlusion (R) with its strength, emissive (sRGB) times its factor and
//! KHR_materials_emissive_strength; alpha OPAQUE, MASK (cut at `alphaCutoff` in the G-buffer
//! and the shadow maps) and BLEND (the transparent pass); `doubleSided`. Each texture
//! reference keeps its UV set, its KHR_texture_transform and its sampler (wrap modes,
//! filters); mipmaps are built on upload (gpu_textures.rs).
//!
//! Lights: point and spot lights take their position from the node's world transform and
//! their direction from its -Z axis; a light without `range` gets
//! [`LocalLight::default_range_m`]. The first directional light becomes [`Scene::sun`], with
//! `direction_to_sun` the node's +Z axis (the light travels along -Z). The camera looks along
//! its node's -Z with the node's +Y up; an infinite `zfar` becomes 1000 m.
//!
//! Bad input never panics: every accessor, buffer view and index is bounds-checked, and
//! every failure is a [`SceneError`] whose message is one sentence naming the file.
//!
//! This file reads and checks the file and its JSON and drives the import; `data.rs` reads
//! buffers and accessors, `images.rs` finds and decodes the images, `importer.rs` walks
//! the document into the [`Scene`], and `files.rs` lists the files a scene reads besides
//! itself (for `lookdev farm plan`).

use std::path::Path;

use data::load_buffers;
pub(crate) use data::read_floats;
pub use files::{ExternalFile, ExternalKind, external_files};
use importer::Importer;

use super::Scene;

/// Why a glTF file could not be loaded. Display is one sentence that starts with the file.
#[derive(Debug, thiserror::Error)]
pub enum SceneError {
    #[error("{file}: the file does not exist")]
    NotFound { file: String },
    #[error("{file}: cannot read the file: {message}")]
    Read { file: String, message: String },
    #[error("{file}: not a valid glTF file: {message}")]
    Parse { file: String, message: String },
    /// The file parses but its content is unusable (missing data, out-of-range values).
    #[error("{file}: {message}")]
    Invalid { file: String, message: String },
}

impl SceneError {
    /// The file (or label) the error is about.
    pub fn file(&self) -> &str {
        match self {
            SceneError::NotFound { file }
            | SceneError::Read { file, .. }
            | SceneError::Parse { file, .. }
            | SceneError::Invalid { file, .. } => file,
        }
    }
}

/// Accessors with more elements than this are refused (a guard against absurd counts).
const MAX_ELEMENTS: usize = 1 << 24;

/// Loads a .gltf or .glb file; external buffers and images are found relative to it. The
/// scene is named after the file's stem.
pub fn load(path: &Path) -> Result<Scene, SceneError> {
    let bytes = read_file(path)?;
    load_from_slice(&bytes, &path.display().to_string(), path.parent())
}

/// Loads glTF JSON or GLB bytes. `label` names the source in errors and gives the scene its
/// name (its file stem); external files are looked up in `base_dir`, and refused without it.
pub fn load_from_slice(bytes: &[u8], label: &str, base_dir: Option<&Path>) -> Result<Scene, SceneError> {
    let (document, buffers) = parse_document(bytes, label, base_dir)?;
    let name =
        Path::new(label).file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_else(|| label.to_string());
    let invalid = |message: String| SceneError::Invalid { file: label.to_string(), message };
    let mut importer = Importer::new(label, base_dir, &document, buffers, Scene { name, ..Default::default() });
    let version = &document.as_json().asset.version;
    if !version.starts_with("2.") {
        importer.warn(format!(
            "{label}: asset.version is \"{}\"; lookdev reads glTF 2.0 and reads it as such",
            version.chars().take(20).collect::<String>()
        ));
    }
    importer.run(&document).map_err(invalid)?;
    // Optional extensions lookdev does not read: one warning each, never an error (a
    // required one was refused above).
    for extension in document.extensions_used() {
        if !SUPPORTED_EXTENSIONS.contains(&extension) {
            importer.warn(format!("{label}: the glTF extension {extension} is not supported; what it adds is ignored"));
        }
    }
    Ok(importer.into_scene())
}

/// Reads a .gltf/.glb file's bytes, with [`SceneError`]s naming it.
pub(crate) fn read_file(path: &Path) -> Result<Vec<u8>, SceneError> {
    let file = path.display().to_string();
    match read_limited(path, MAX_FILE_BYTES) {
        Ok(bytes) => Ok(bytes),
        Err(ReadError::NotFound) => Err(SceneError::NotFound { file }),
        Err(ReadError::Other(message)) => Err(SceneError::Read { file, message }),
    }
}

/// The largest .gltf/.glb, buffer or image file lookdev reads (far above real assets, far
/// below what would exhaust memory).
pub const MAX_FILE_BYTES: u64 = 4 << 30;
/// The largest image file.
pub const MAX_IMAGE_FILE_BYTES: u64 = 512 << 20;
/// The brightest light accepted (candela, or lux for a sun); brighter is clamped with a
/// warning.
pub const MAX_LIGHT_INTENSITY: f32 = 1e7;
/// The largest side of a decoded texture; bigger images are scaled down with a warning.
pub const MAX_TEXTURE_SIDE: u32 = 8192;

enum ReadError {
    NotFound,
    Other(String),
}

/// Reads a regular file of at most `max` bytes (so `/dev/zero`, a folder or a FIFO is a
/// sentence, not an endless read).
fn read_limited(path: &Path, max: u64) -> Result<Vec<u8>, ReadError> {
    let meta = match std::fs::metadata(path) {
        Ok(meta) => meta,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Err(ReadError::NotFound),
        Err(e) => return Err(ReadError::Other(io_message(&e))),
    };
    if meta.is_dir() {
        return Err(ReadError::Other("it is a folder, not a file".into()));
    }
    if !meta.is_file() {
        return Err(ReadError::Other("it is not a regular file (a device, pipe or socket)".into()));
    }
    if meta.len() > max {
        return Err(ReadError::Other(format!(
            "it is {} MiB, more than the {} MiB lookdev reads",
            meta.len() >> 20,
            max >> 20
        )));
    }
    std::fs::read(path).map_err(|e| ReadError::Other(io_message(&e)))
}

/// Every accessor index a primitive names (attributes, indices, morph targets) is in range.
fn check_primitive_indices(json: &gltf::json::Root) -> Result<(), String> {
    let count = json.accessors.len();
    for (m, mesh) in json.meshes.iter().enumerate() {
        for (p, primitive) in mesh.primitives.iter().enumerate() {
            let targets = primitive.targets.iter().flatten().flat_map(|t| [&t.positions, &t.normals, &t.tangents]);
            let indices = primitive
                .attributes
                .values()
                .chain(primitive.indices.iter())
                .chain(targets.flatten())
                .map(|i| i.value());
            if let Some(bad) = indices.into_iter().find(|&i| i >= count) {
                return Err(format!("mesh {m} primitive {p} names accessor {bad}, but the file has {count} accessors"));
            }
        }
    }
    Ok(())
}

/// Checks what the gltf crate's accessors take for granted but its validation does not
/// check (they would panic): a camera's projection object for its type, an image's source
/// and a buffer-view image's MIME type, a spot light's cone object.
fn check_json(json: &gltf::json::Root) -> Result<(), String> {
    use gltf::json::camera::Type;
    use gltf::json::validation::Checked;
    for (i, camera) in json.cameras.iter().enumerate() {
        let name = camera.name.as_deref().map_or(format!("camera {i}"), |n| format!("camera \"{n}\""));
        match camera.type_ {
            Checked::Valid(Type::Orthographic) if camera.orthographic.is_none() => {
                return Err(format!("{name} is orthographic but has no \"orthographic\" object"));
            }
            Checked::Valid(Type::Perspective) if camera.perspective.is_none() => {
                return Err(format!("{name} is perspective but has no \"perspective\" object"));
            }
            _ => {}
        }
    }
    for (i, image) in json.images.iter().enumerate() {
        let name = image.name.as_deref().map_or(format!("image {i}"), |n| format!("image \"{n}\""));
        match (&image.uri, &image.buffer_view) {
            (None, None) => return Err(format!("{name} has neither a \"uri\" nor a \"bufferView\"")),
            (Some(uri), _) if uri.is_empty() => return Err(format!("{name} has an empty \"uri\"")),
            (None, Some(_)) if image.mime_type.is_none() => {
                return Err(format!("{name} is in a buffer view but has no \"mimeType\""));
            }
            _ => {}
        }
    }
    for (i, buffer) in json.buffers.iter().enumerate() {
        if buffer.uri.as_deref() == Some("") {
            return Err(format!("buffer {i} has an empty \"uri\""));
        }
    }
    if let Some(lights) = json.extensions.as_ref().and_then(|e| e.khr_lights_punctual.as_ref()) {
        use gltf::json::extensions::scene::khr_lights_punctual::Type as LightType;
        for (i, light) in lights.lights.iter().enumerate() {
            if matches!(light.type_, Checked::Valid(LightType::Spot)) && light.spot.is_none() {
                let name = light.name.as_deref().map_or(format!("light {i}"), |n| format!("light \"{n}\""));
                return Err(format!("{name} is a spot light but has no \"spot\" object"));
            }
        }
    }
    Ok(())
}

/// Parses glTF JSON or GLB bytes and loads their buffers (bounds-checked, external ones from
/// `base_dir`): what both the scene importer and the camera-animation reader start from.
pub(crate) fn parse_document(
    bytes: &[u8],
    label: &str,
    base_dir: Option<&Path>,
) -> Result<(gltf::Document, Vec<Vec<u8>>), SceneError> {
    let parse_error = |message: String| SceneError::Parse { file: label.to_string(), message };
    // A UTF-8 byte-order mark before the JSON is accepted.
    let bytes = bytes.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(bytes);
    if bytes.starts_with(b"glTF") {
        check_glb_header(bytes).map_err(parse_error)?;
    }
    let trimmed = bytes.iter().position(|b| !b.is_ascii_whitespace()).map(|i| bytes[i]);
    if !bytes.starts_with(b"glTF") && trimmed.is_some_and(|b| b != b'{') {
        return Err(parse_error("it is neither glTF JSON (an object, starting with `{`) nor a GLB file".into()));
    }
    // gltf-json's validation indexes `accessors` with a primitive's POSITION before checking
    // the index (a panic on a bad one): check primitives' indices on the unvalidated parse.
    if let Ok(unchecked) = gltf::Gltf::from_slice_without_validation(bytes) {
        check_primitive_indices(unchecked.as_json())
            .map_err(|message| SceneError::Invalid { file: label.to_string(), message })?;
    }
    let gltf = gltf::Gltf::from_slice(bytes).map_err(|e| gltf_error(&e, bytes, label))?;
    let gltf::Gltf { document, blob } = gltf;
    check_json(document.as_json()).map_err(|message| SceneError::Invalid { file: label.to_string(), message })?;
    let buffers = load_buffers(&document, blob, base_dir)
        .map_err(|message| SceneError::Invalid { file: label.to_string(), message })?;
    Ok((document, buffers))
}

/// The glTF extensions lookdev reads.
pub const SUPPORTED_EXTENSIONS: &[&str] =
    &["KHR_lights_punctual", "KHR_texture_transform", "KHR_materials_emissive_strength"];

/// `std::io::Error`'s message without the "(os error N)" suffix.
fn io_message(e: &std::io::Error) -> String {
    let s = e.to_string();
    match s.find(" (os error ") {
        Some(i) if s.ends_with(')') => s[..i].to_string(),
        _ => s,
    }
}

/// The checks gltf's GLB reader relies on but does not make itself.
fn check_glb_header(bytes: &[u8]) -> Result<(), String> {
    if bytes.len() < 20 {
        return Err("the GLB file is truncated".into());
    }
    let length = u32::from_le_bytes([bytes[8], bytes[9], bytes[10], bytes[11]]) as usize;
    if length < 20 {
        return Err(format!("the GLB header's length ({length} bytes) is too small"));
    }
    Ok(())
}

/// A parse or validation failure as a [`SceneError`].
fn gltf_error(e: &gltf::Error, bytes: &[u8], label: &str) -> SceneError {
    let parse = |message: String| SceneError::Parse { file: label.to_string(), message };
    let gltf::Error::Validation(errors) = e else {
        return match e {
            gltf::Error::Binary(e) => parse(format!("bad GLB container: {e}")),
            other => parse(other.to_string()),
        };
    };
    use gltf::json::validation::Error as V;
    let unchecked = gltf::Gltf::from_slice_without_validation(bytes).ok();
    if let Some(g) = &unchecked {
        let json = g.as_json();
        let unsupported: Vec<String> = json
            .extensions_required
            .iter()
            .filter(|x| !gltf::json::extensions::ENABLED_EXTENSIONS.contains(&x.as_str()))
            .map(|x| format!("\"{x}\""))
            .collect();
        if !unsupported.is_empty() {
            return SceneError::Invalid {
                file: label.to_string(),
                message: format!("it requires the unsupported glTF extension {}", unsupported.join(", ")),
            };
        }
        // The common, understandable case: a primitive without positions.
        for (path, error) in errors {
            let Some(rest) = path.as_str().strip_prefix("meshes[") else {
                continue;
            };
            let Some((mesh, rest)) = rest.split_once("].primitives[") else {
                continue;
            };
            let Some(primitive) = rest.strip_suffix("].attributes[\"POSITION\"]") else {
                continue;
            };
            if *error != V::Missing {
                continue;
            }
            let (Ok(m), Ok(p)) = (mesh.parse::<usize>(), primitive.parse::<usize>()) else {
                continue;
            };
            let mesh_name = match json.meshes.get(m).and_then(|m| m.name.as_deref()) {
                Some(name) => format!("mesh \"{name}\""),
                None => format!("mesh {m}"),
            };
            return SceneError::Invalid {
                file: label.to_string(),
                message: format!("{mesh_name} primitive {p} has no POSITION attribute"),
            };
        }
    }
    let shown: Vec<String> = errors.iter().take(3).map(|(path, error)| format!("{path}: {error}")).collect();
    let more = if errors.len() > 3 { format!(" (and {} more problems)", errors.len() - 3) } else { String::new() };
    parse(format!("{}{more}", shown.join("; ")))
}

/// The nodes a file's hierarchy starts from: its default scene's (else the first scene's),
/// else, with no scene, every node that is nobody's child. The scene importer and the
/// camera-animation reader walk the same hierarchy from here.
pub(crate) fn root_nodes(document: &gltf::Document) -> Vec<gltf::Node<'_>> {
    match document.default_scene().or_else(|| document.scenes().next()) {
        Some(scene) => scene.nodes().collect(),
        None => {
            let mut is_child = vec![false; document.nodes().count()];
            for node in document.nodes() {
                for child in node.children() {
                    is_child[child.index()] = true;
                }
            }
            document.nodes().filter(|n| !is_child[n.index()]).collect()
        }
    }
}

mod data;
mod files;
mod images;
mod importer;
#[cfg(test)]
mod tests;
