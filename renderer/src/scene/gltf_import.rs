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

use std::borrow::Cow;
use std::collections::HashMap;
use std::f32::consts::{FRAC_PI_2, PI};
use std::path::Path;

use glam::{Mat4, Vec3};
use gltf::accessor::{DataType, Dimensions};
use gltf::khr_lights_punctual::Kind as LightKind;
use gltf::mesh::{Mode, Semantic};

use super::{
    AlphaMode, Camera, LocalLight, LocalLightKind, Material, Mesh, MetallicRoughness, MipFilter, NamedCamera, Object,
    Sampler, Scene, Sun, Texture, TextureSlot, UvTransform, Vertex, Wrap, shapes,
};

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
    let image_files: Vec<Option<String>> = document.images().map(|image| image_file(&image, base_dir)).collect();
    let decoded = decode_images(&document, &buffers, base_dir, &image_files);
    let mut importer = Importer {
        label,
        base_dir,
        decoded,
        image_files,
        buffers,
        scene: Scene { name, ..Default::default() },
        meshes: HashMap::new(),
        materials: HashMap::new(),
        default_material: None,
        images: HashMap::new(),
    };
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
    Ok(importer.scene)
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

/// How a buffer or image is named in messages: its uri, or its index when embedded.
fn describe(kind: &str, index: usize, uri: Option<&str>, name: Option<&str>) -> String {
    match (uri, name) {
        (Some(uri), _) if !uri.starts_with("data:") => format!("{kind} \"{uri}\""),
        (_, Some(name)) => format!("{kind} \"{name}\""),
        _ => format!("{kind} {index}"),
    }
}

fn load_buffers(
    document: &gltf::Document,
    mut blob: Option<Vec<u8>>,
    base_dir: Option<&Path>,
) -> Result<Vec<Vec<u8>>, String> {
    let mut buffers = Vec::new();
    for buffer in document.buffers() {
        let (data, what) = match buffer.source() {
            gltf::buffer::Source::Bin => {
                let what = describe("buffer", buffer.index(), None, buffer.name());
                let data =
                    blob.take().ok_or_else(|| format!("{what} refers to the GLB binary chunk, which is missing"))?;
                (data, what)
            }
            gltf::buffer::Source::Uri(uri) => {
                let what = describe("buffer", buffer.index(), Some(uri), buffer.name());
                let data = read_uri(uri, base_dir, MAX_FILE_BYTES).map_err(|e| format!("cannot read {what}: {e}"))?;
                (data, what)
            }
        };
        if data.len() < buffer.length() {
            return Err(format!("{what} has {} bytes but the file says it has {}", data.len(), buffer.length()));
        }
        // Only the bytes the file declares are kept (a longer file's tail is never read by
        // an accessor that passed the bounds checks, and need not stay in memory).
        let mut data = data;
        data.truncate(buffer.length());
        buffers.push(data);
    }
    Ok(buffers)
}

/// Reads a `data:` URI or a file relative to `base_dir`.
fn read_uri(uri: &str, base_dir: Option<&Path>, max: u64) -> Result<Vec<u8>, String> {
    if let Some(rest) = uri.strip_prefix("data:") {
        let comma = rest.find(',').ok_or_else(|| "the data: URI has no ',' before its data".to_string())?;
        let (header, data) = (&rest[..comma], &rest[comma + 1..]);
        return if header.ends_with(";base64") { decode_base64(data) } else { Ok(percent_decode(data)) };
    }
    let path = if let Some(rest) = uri.strip_prefix("file://").or_else(|| uri.strip_prefix("file:")) {
        std::path::PathBuf::from(String::from_utf8_lossy(&percent_decode(rest)).into_owned())
    } else {
        let scheme_end = uri.find(':');
        let slash = uri.find('/').unwrap_or(uri.len());
        if let Some(colon) = scheme_end
            && colon < slash
            && colon > 1
        {
            return Err(format!(
                "the URI scheme \"{}\" is not supported (only relative paths and data: URIs)",
                &uri[..colon]
            ));
        }
        let Some(base) = base_dir else {
            return Err("external files cannot be read when loading from memory".into());
        };
        base.join(String::from_utf8_lossy(&percent_decode(uri)).into_owned())
    };
    read_limited(&path, max).map_err(|e| match e {
        ReadError::NotFound => format!("{} does not exist", path.display()),
        ReadError::Other(message) => message,
    })
}

fn percent_decode(s: &str) -> Vec<u8> {
    let bytes = s.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%' && i + 2 < bytes.len() {
            let hex = std::str::from_utf8(&bytes[i + 1..i + 3]).ok().and_then(|h| u8::from_str_radix(h, 16).ok());
            if let Some(b) = hex {
                out.push(b);
                i += 3;
                continue;
            }
        }
        out.push(bytes[i]);
        i += 1;
    }
    out
}

/// Standard or URL-safe base64, padding optional, whitespace ignored.
fn decode_base64(s: &str) -> Result<Vec<u8>, String> {
    let mut out = Vec::with_capacity(s.len() / 4 * 3 + 3);
    let (mut acc, mut bits) = (0u32, 0u32);
    for (i, c) in s.bytes().enumerate() {
        let v = match c {
            b'A'..=b'Z' => c - b'A',
            b'a'..=b'z' => c - b'a' + 26,
            b'0'..=b'9' => c - b'0' + 52,
            b'+' | b'-' => 62,
            b'/' | b'_' => 63,
            b'=' => break,
            b' ' | b'\n' | b'\r' | b'\t' => continue,
            _ => {
                return Err(format!("the base64 data has an invalid character at position {i}"));
            }
        };
        acc = (acc << 6) | v as u32;
        bits += 6;
        if bits >= 8 {
            bits -= 8;
            out.push((acc >> bits) as u8);
            acc &= (1 << bits) - 1;
        }
    }
    Ok(out)
}

/// The bytes of a buffer view, bounds-checked.
fn view_bytes<'b>(buffers: &'b [Vec<u8>], view: &gltf::buffer::View) -> Result<&'b [u8], String> {
    let data = buffers
        .get(view.buffer().index())
        .ok_or_else(|| format!("buffer view {} refers to a missing buffer", view.index()))?;
    view.offset().checked_add(view.length()).and_then(|end| data.get(view.offset()..end)).ok_or_else(|| {
        format!(
            "buffer view {} (bytes {}..{}) runs past the end of its {}-byte buffer",
            view.index(),
            view.offset(),
            view.offset().saturating_add(view.length()),
            data.len()
        )
    })
}

/// Calls `f(element, bytes)` for every element of `accessor` that has data (elements with
/// neither a buffer view nor a sparse value are zero), after checking every range.
fn for_each_element(
    buffers: &[Vec<u8>],
    accessor: &gltf::Accessor,
    f: &mut dyn FnMut(usize, &[u8]),
) -> Result<(), String> {
    let elem_size = accessor.data_type().size() * accessor.dimensions().multiplicity();
    let count = accessor.count();
    check_count(accessor)?;
    if let Some(view) = accessor.view() {
        let data = view_bytes(buffers, &view)?;
        let stride = view.stride().unwrap_or(elem_size);
        if stride < elem_size {
            return Err(format!("its byte stride ({stride}) is smaller than its elements ({elem_size} bytes)"));
        }
        if count > 0 {
            let needed = stride
                .checked_mul(count - 1)
                .and_then(|n| n.checked_add(elem_size))
                .and_then(|n| n.checked_add(accessor.offset()));
            if needed.is_none_or(|n| n > data.len()) {
                return Err(format!(
                    "its {count} elements run past the end of buffer view {} ({} bytes)",
                    view.index(),
                    data.len()
                ));
            }
        }
        for i in 0..count {
            let at = accessor.offset() + i * stride;
            f(i, &data[at..at + elem_size]);
        }
    }
    if let Some(sparse) = accessor.sparse() {
        let n = sparse.count();
        if n > count {
            return Err(format!("it has more sparse values ({n}) than elements ({count})"));
        }
        let indices = sparse.indices();
        let index_size = indices.index_type().size();
        let index_data = view_bytes(buffers, &indices.view())?;
        let index_end = n.checked_mul(index_size).and_then(|b| b.checked_add(indices.offset()));
        let values = sparse.values();
        let value_data = view_bytes(buffers, &values.view())?;
        let value_end = n.checked_mul(elem_size).and_then(|b| b.checked_add(values.offset()));
        if index_end.is_none_or(|e| e > index_data.len()) || value_end.is_none_or(|e| e > value_data.len()) {
            return Err(format!("its {n} sparse values run past the end of their buffer views"));
        }
        for k in 0..n {
            let at = indices.offset() + k * index_size;
            let b = &index_data[at..at + index_size];
            let index = match index_size {
                1 => b[0] as usize,
                2 => u16::from_le_bytes([b[0], b[1]]) as usize,
                _ => u32::from_le_bytes([b[0], b[1], b[2], b[3]]) as usize,
            };
            if index >= count {
                return Err(format!("sparse index {index} is out of range ({count} elements)"));
            }
            let at = values.offset() + k * elem_size;
            f(index, &value_data[at..at + elem_size]);
        }
    }
    Ok(())
}

/// Refuses absurd element counts before anything is allocated for them. An accessor on a
/// buffer view must fit in it (its elements are bytes the file really has, so a big mesh
/// loads); one without (zeros, perhaps with sparse values: a few bytes can claim any count)
/// may have at most [`MAX_ELEMENTS`].
fn check_count(accessor: &gltf::Accessor) -> Result<(), String> {
    let count = accessor.count();
    match accessor.view() {
        None if count > MAX_ELEMENTS => Err(format!("it has too many elements ({count})")),
        None => Ok(()),
        Some(view) => {
            let size = accessor.size();
            let stride = view.stride().unwrap_or(size).max(size);
            let needed = match count {
                0 => 0,
                n => accessor.offset() as u64 + (n as u64 - 1) * stride as u64 + size as u64,
            };
            if needed > view.length() as u64 {
                Err(format!(
                    "its {count} elements need {needed} bytes and run past the end of its buffer view ({} bytes)",
                    view.length()
                ))
            } else {
                Ok(())
            }
        }
    }
}

fn dims_name(d: usize) -> &'static str {
    match d {
        1 => "SCALAR",
        2 => "VEC2",
        3 => "VEC3",
        _ => "VEC4",
    }
}

/// Reads a float vector accessor (any component type, normalised per glTF when flagged).
pub(crate) fn read_floats(buffers: &[Vec<u8>], accessor: &gltf::Accessor, dims: usize) -> Result<Vec<f32>, String> {
    let expected = match dims {
        1 => Dimensions::Scalar,
        2 => Dimensions::Vec2,
        3 => Dimensions::Vec3,
        _ => Dimensions::Vec4,
    };
    if accessor.dimensions() != expected {
        return Err(format!("its type is {:?}, not {}", accessor.dimensions(), dims_name(dims)));
    }
    check_count(accessor)?;
    let ty = accessor.data_type();
    let normalized = accessor.normalized();
    let size = ty.size();
    let mut out = vec![0.0f32; accessor.count() * dims];
    for_each_element(buffers, accessor, &mut |i, bytes| {
        for c in 0..dims {
            let b = &bytes[c * size..(c + 1) * size];
            out[i * dims + c] = component(b, ty, normalized);
        }
    })?;
    Ok(out)
}

fn component(b: &[u8], ty: DataType, normalized: bool) -> f32 {
    match ty {
        DataType::F32 => f32::from_le_bytes([b[0], b[1], b[2], b[3]]),
        DataType::U8 if normalized => b[0] as f32 / 255.0,
        DataType::U8 => b[0] as f32,
        DataType::I8 if normalized => (b[0] as i8 as f32 / 127.0).max(-1.0),
        DataType::I8 => b[0] as i8 as f32,
        DataType::U16 if normalized => u16::from_le_bytes([b[0], b[1]]) as f32 / 65535.0,
        DataType::U16 => u16::from_le_bytes([b[0], b[1]]) as f32,
        DataType::I16 if normalized => (i16::from_le_bytes([b[0], b[1]]) as f32 / 32767.0).max(-1.0),
        DataType::I16 => i16::from_le_bytes([b[0], b[1]]) as f32,
        DataType::U32 => u32::from_le_bytes([b[0], b[1], b[2], b[3]]) as f32,
    }
}

fn read_indices(buffers: &[Vec<u8>], accessor: &gltf::Accessor) -> Result<Vec<u32>, String> {
    if accessor.dimensions() != Dimensions::Scalar {
        return Err(format!("its type is {:?}, not SCALAR", accessor.dimensions()));
    }
    check_count(accessor)?;
    let ty = accessor.data_type();
    if !matches!(ty, DataType::U8 | DataType::U16 | DataType::U32) {
        return Err(format!("its component type is {ty:?}, not an unsigned integer"));
    }
    let mut out = vec![0u32; accessor.count()];
    for_each_element(buffers, accessor, &mut |i, b| {
        out[i] = match ty {
            DataType::U8 => b[0] as u32,
            DataType::U16 => u16::from_le_bytes([b[0], b[1]]) as u32,
            _ => u32::from_le_bytes([b[0], b[1], b[2], b[3]]),
        };
    })?;
    Ok(out)
}

impl Importer<'_> {
    /// Record what was ignored or repaired (also logged).
    fn warn(&mut self, message: String) {
        log::warn!("{message}");
        self.scene.warnings.push(message);
    }
}

struct Importer<'a> {
    label: &'a str,
    base_dir: Option<&'a Path>,
    /// Every image the textures use, decoded up front on all cores ([`decode_images`]).
    decoded: Vec<Option<Result<Decoded, String>>>,
    /// Each glTF image's file ([`image_file`]), by image index.
    image_files: Vec<Option<String>>,
    buffers: Vec<Vec<u8>>,
    scene: Scene,
    /// glTF mesh index -> (scene mesh, scene material) per imported primitive.
    meshes: HashMap<usize, Vec<(usize, usize)>>,
    /// glTF material index -> scene material.
    materials: HashMap<usize, usize>,
    default_material: Option<usize>,
    /// glTF image index -> scene texture.
    images: HashMap<usize, usize>,
}

impl Importer<'_> {
    fn run(&mut self, document: &gltf::Document) -> Result<(), String> {
        let node_count = document.nodes().count();
        let roots = root_nodes(document);
        let mut visited = vec![false; node_count];
        // Depth first, in document order, without recursion (deep hierarchies are fine).
        let mut stack: Vec<(gltf::Node, Mat4)> = roots.into_iter().rev().map(|n| (n, Mat4::IDENTITY)).collect();
        while let Some((node, parent)) = stack.pop() {
            if std::mem::replace(&mut visited[node.index()], true) {
                return Err(format!("{} appears more than once in the node hierarchy", node_name(&node)));
            }
            let local = Mat4::from_cols_array_2d(&node.transform().matrix());
            let world = parent * local;
            if !world.is_finite() {
                return Err(format!("{} has a non-finite transform", node_name(&node)));
            }
            self.node(&node, world)?;
            let children: Vec<gltf::Node> = node.children().collect();
            for child in children.into_iter().rev() {
                stack.push((child, world));
            }
        }
        Ok(())
    }

    fn node(&mut self, node: &gltf::Node, world: Mat4) -> Result<(), String> {
        if let Some(mesh) = node.mesh() {
            let parts = self.mesh(&mesh)?;
            let base =
                node.name().or(mesh.name()).map(str::to_string).unwrap_or_else(|| format!("node {}", node.index()));
            for (k, &(mesh, material)) in parts.iter().enumerate() {
                let name = if parts.len() > 1 { format!("{base} {k}") } else { base.clone() };
                self.scene.objects.push(Object { name, mesh, material, world_from_object: world });
            }
        }
        if let Some(light) = node.light() {
            self.light(node, &light, world)?;
        }
        if let Some(camera) = node.camera() {
            self.camera(node, &camera, world);
        }
        Ok(())
    }

    fn light(
        &mut self,
        node: &gltf::Node,
        light: &gltf::khr_lights_punctual::Light,
        world: Mat4,
    ) -> Result<(), String> {
        let name =
            light.name().or(node.name()).map(str::to_string).unwrap_or_else(|| format!("light {}", light.index()));
        let color = Vec3::from(light.color());
        let intensity = light.intensity();
        if !color.is_finite() || !intensity.is_finite() {
            return Err(format!("light \"{name}\" has a non-finite colour or intensity"));
        }
        let intensity = if intensity < 0.0 {
            self.warn(format!("{}: light \"{name}\" has a negative intensity ({intensity}); using 0", self.label));
            0.0
        } else if intensity > MAX_LIGHT_INTENSITY {
            self.warn(format!(
                "{}: light \"{name}\" has an intensity of {intensity:e}, beyond any real light; using {MAX_LIGHT_INTENSITY:e}",
                self.label
            ));
            MAX_LIGHT_INTENSITY
        } else {
            intensity
        };
        let direction = world.transform_vector3(Vec3::NEG_Z).normalize_or(Vec3::NEG_Z);
        let kind = match light.kind() {
            LightKind::Directional => {
                if self.scene.sun.is_some() {
                    self.warn(format!(
                        "{}: only the first directional light is used; \"{name}\" is ignored",
                        self.label
                    ));
                } else {
                    self.scene.sun = Some(Sun {
                        direction_to_sun: world.transform_vector3(Vec3::Z).normalize_or(Vec3::Y),
                        color,
                        illuminance_lux: intensity,
                    });
                }
                return Ok(());
            }
            LightKind::Point => LocalLightKind::Point,
            LightKind::Spot { inner_cone_angle, outer_cone_angle } => {
                let outer = if outer_cone_angle.is_finite() {
                    outer_cone_angle.clamp(1e-3, FRAC_PI_2 - 1e-3)
                } else {
                    PI / 4.0
                };
                if outer != outer_cone_angle {
                    self.warn(format!(
                        "{}: spot light \"{name}\" has an outer cone angle of {outer_cone_angle} rad, outside (0, pi/2); using {outer:.4}",
                        self.label
                    ));
                }
                let inner = if inner_cone_angle.is_finite() { inner_cone_angle.clamp(0.0, outer) } else { 0.0 };
                if inner != inner_cone_angle {
                    self.warn(format!(
                        "{}: spot light \"{name}\" has an inner cone angle of {inner_cone_angle} rad, outside 0 to its outer angle; using {inner:.4}",
                        self.label
                    ));
                }
                LocalLightKind::Spot { inner_cone_rad: inner, outer_cone_rad: outer }
            }
        };
        if let Some(r) = light.range().filter(|r| !(r.is_finite() && *r > 0.0)) {
            self.warn(format!(
                "{}: light \"{name}\" has a range of {r}, which must be positive; it ends where its light falls below {} lux instead",
                self.label,
                super::LIGHT_CUTOFF_LUX
            ));
        }
        let range = light
            .range()
            .filter(|r| r.is_finite() && *r > 0.0)
            .unwrap_or_else(|| LocalLight::default_range_m(intensity));
        self.scene.lights.push(LocalLight {
            name,
            kind,
            position: world.transform_point3(Vec3::ZERO),
            direction,
            color,
            intensity_cd: intensity,
            range_m: range,
            casts_shadows: false,
        });
        Ok(())
    }

    fn camera(&mut self, node: &gltf::Node, camera: &gltf::Camera, world: Mat4) {
        let gltf::camera::Projection::Perspective(p) = camera.projection() else {
            self.warn(format!("{}: orthographic camera on {} is ignored", self.label, node_name(node)));
            return;
        };
        let eye = world.transform_point3(Vec3::ZERO);
        let forward = world.transform_vector3(Vec3::NEG_Z).normalize_or(Vec3::NEG_Z);
        let mut up = world.transform_vector3(Vec3::Y).normalize_or(Vec3::Y);
        if up.cross(forward).length_squared() < 1e-8 {
            up = forward.any_orthonormal_vector();
        }
        let fov = p.yfov();
        let fov = if fov.is_finite() && fov > 1e-3 && fov < PI - 1e-3 {
            fov
        } else {
            self.warn(format!(
                "{}: camera yfov {fov} on {} is outside (0, pi); using 45 degrees",
                self.label,
                node_name(node)
            ));
            PI / 4.0
        };
        let near = p.znear();
        let near = if near.is_finite() && near > 0.0 {
            near
        } else {
            self.warn(format!(
                "{}: camera znear {near} on {} must be positive; using 0.01 m",
                self.label,
                node_name(node)
            ));
            0.01
        };
        let far = match p.zfar() {
            Some(f) if f.is_finite() && f > near => f,
            _ => 1000f32.max(near * 10.0),
        };
        let converted = Camera { eye, target: eye + forward, up, fov_y_rad: fov, near_m: near, far_m: far };
        let name = camera
            .name()
            .map(str::to_string)
            .or_else(|| node.name().map(str::to_string))
            .unwrap_or_else(|| format!("camera {}", self.scene.cameras.len()));
        let aspect_ratio = p.aspect_ratio().filter(|a| a.is_finite() && *a > 0.01 && *a < 100.0);
        self.scene.cameras.push(NamedCamera { name, camera: converted, aspect_ratio });
        // The first camera is the scene's own.
        self.scene.camera.get_or_insert(converted);
    }

    fn mesh(&mut self, mesh: &gltf::Mesh) -> Result<Vec<(usize, usize)>, String> {
        if let Some(parts) = self.meshes.get(&mesh.index()) {
            return Ok(parts.clone());
        }
        let mesh_name = match mesh.name() {
            Some(name) => format!("mesh \"{name}\""),
            None => format!("mesh {}", mesh.index()),
        };
        let mut parts = Vec::new();
        if mesh.primitives().len() == 0 {
            self.warn(format!("{}: {mesh_name} has no primitives; it draws nothing", self.label));
        }
        for primitive in mesh.primitives() {
            let what = format!("{mesh_name} primitive {}", primitive.index());
            if primitive.mode() != Mode::Triangles {
                self.warn(format!(
                    "{}: {what} is {:?}, not a triangle list; it is skipped",
                    self.label,
                    primitive.mode()
                ));
                continue;
            }
            let Some(mut imported) = self.primitive(&primitive, &what)? else {
                continue;
            };
            imported.name = match (mesh.name(), mesh.primitives().len()) {
                (Some(name), 1) => name.to_string(),
                (Some(name), _) => format!("{name} {}", primitive.index()),
                (None, _) => format!("mesh {} {}", mesh.index(), primitive.index()),
            };
            let material = self.material(&primitive.material())?;
            self.scene.meshes.push(imported);
            parts.push((self.scene.meshes.len() - 1, material));
        }
        self.meshes.insert(mesh.index(), parts.clone());
        Ok(parts)
    }

    /// One triangle-list primitive as a mesh; `None` (with a warning) when it is empty.
    fn primitive(&mut self, primitive: &gltf::Primitive, what: &str) -> Result<Option<Mesh>, String> {
        let attribute = |semantic: Semantic, name: &str, dims: usize| {
            primitive
                .get(&semantic)
                .map(|accessor| {
                    read_floats(&self.buffers, &accessor, dims)
                        .map_err(|e| format!("{what} {name} accessor {}: {e}", accessor.index()))
                })
                .transpose()
        };
        let positions = attribute(Semantic::Positions, "POSITION", 3)?
            .ok_or_else(|| format!("{what} has no POSITION attribute"))?;
        let n = positions.len() / 3;
        if positions.iter().any(|c| !c.is_finite()) {
            return Err(format!("{what} has non-finite POSITION values"));
        }
        let normals = attribute(Semantic::Normals, "NORMAL", 3)?;
        let uvs = attribute(Semantic::TexCoords(0), "TEXCOORD_0", 2)?;
        let uvs1 = attribute(Semantic::TexCoords(1), "TEXCOORD_1", 2)?;
        let tangents = attribute(Semantic::Tangents, "TANGENT", 4)?;
        // COLOR_0 is RGB or RGBA.
        let colors = match primitive.get(&Semantic::Colors(0)) {
            Some(accessor) => {
                let dims = if accessor.dimensions() == Dimensions::Vec3 { 3 } else { 4 };
                let values = read_floats(&self.buffers, &accessor, dims)
                    .map_err(|e| format!("{what} COLOR_0 accessor {}: {e}", accessor.index()))?;
                Some((values, dims))
            }
            None => None,
        };
        for (name, len, dims) in [
            ("NORMAL", normals.as_ref().map(Vec::len), 3),
            ("TEXCOORD_0", uvs.as_ref().map(Vec::len), 2),
            ("TEXCOORD_1", uvs1.as_ref().map(Vec::len), 2),
            ("TANGENT", tangents.as_ref().map(Vec::len), 4),
            ("COLOR_0", colors.as_ref().map(|(v, _)| v.len()), colors.as_ref().map_or(4, |(_, d)| *d)),
        ] {
            if let Some(len) = len
                && len / dims != n
            {
                return Err(format!("{what} has {} {name} values for {n} positions", len / dims));
            }
        }
        let indices = match primitive.indices() {
            Some(accessor) => {
                let indices = read_indices(&self.buffers, &accessor)
                    .map_err(|e| format!("{what} index accessor {}: {e}", accessor.index()))?;
                if let Some(&bad) = indices.iter().find(|&&i| i as usize >= n) {
                    return Err(format!("{what} has index {bad}, out of range for its {n} vertices"));
                }
                indices
            }
            None => (0..n as u32).collect(),
        };
        if indices.len() % 3 != 0 {
            return Err(format!("{what} has {} indices, which is not a whole number of triangles", indices.len()));
        }
        if indices.is_empty() {
            self.warn(format!("{}: {what} has no triangles; it is skipped", self.label));
            return Ok(None);
        }
        let finite2 = |v: &Option<Vec<f32>>, i: usize| {
            v.as_ref().map_or([0.0; 2], |v| {
                let uv = [v[2 * i], v[2 * i + 1]];
                if uv.iter().all(|c| c.is_finite()) { uv } else { [0.0; 2] }
            })
        };
        let vertices = (0..n)
            .map(|i| {
                let normal = normals.as_ref().map_or(Vec3::Y, |v| {
                    let n = Vec3::new(v[3 * i], v[3 * i + 1], v[3 * i + 2]);
                    if n.is_finite() { n.normalize_or(Vec3::Y) } else { Vec3::Y }
                });
                let tangent = tangents.as_ref().map_or([1.0, 0.0, 0.0, 1.0], |v| {
                    let t = Vec3::new(v[4 * i], v[4 * i + 1], v[4 * i + 2]);
                    let w = if v[4 * i + 3] < 0.0 { -1.0 } else { 1.0 };
                    if t.is_finite() { t.normalize_or(Vec3::X).extend(w).to_array() } else { [1.0, 0.0, 0.0, 1.0] }
                });
                let color = colors.as_ref().map_or([u16::MAX; 4], |(v, dims)| {
                    let channel = |c: usize| {
                        let x = if c < *dims { v[dims * i + c] } else { 1.0 };
                        (if x.is_finite() { x.clamp(0.0, 1.0) } else { 1.0 } * 65535.0 + 0.5) as u16
                    };
                    [channel(0), channel(1), channel(2), channel(3)]
                });
                Vertex {
                    position: [positions[3 * i], positions[3 * i + 1], positions[3 * i + 2]],
                    normal: normal.to_array(),
                    uv: finite2(&uvs, i),
                    tangent,
                    uv1: finite2(&uvs1, i),
                    color,
                }
            })
            .collect();
        let mut mesh = Mesh { name: String::new(), vertices, indices };
        if normals.is_none() {
            shapes::generate_normals(&mut mesh);
        }
        // Normal maps need tangents: MikkTSpace (what bakers use) when the file has none,
        // on the UV set the normal map reads.
        let normal_map_uv = self.normal_map_uv_set(&primitive.material());
        if tangents.is_none()
            && let Some(set) = normal_map_uv
        {
            if set == 1 && uvs1.is_none() || set == 0 && uvs.is_none() {
                self.warn(format!(
                    "{}: {what} has a normal map but no TEXCOORD_{set}; its normal map is flat",
                    self.label
                ));
            } else {
                shapes::generate_tangents(&mut mesh, set);
            }
        }
        Ok(Some(mesh))
    }

    /// The UV set of a material's normal map, if it has one.
    fn normal_map_uv_set(&self, material: &gltf::Material) -> Option<u32> {
        material.normal_texture().map(|t| t.tex_coord().min(1))
    }

    fn material(&mut self, material: &gltf::Material) -> Result<usize, String> {
        let Some(index) = material.index() else {
            return Ok(*self.default_material.get_or_insert_with(|| {
                self.scene.materials.push(Material { name: "default".into(), ..Default::default() });
                self.scene.materials.len() - 1
            }));
        };
        if let Some(&m) = self.materials.get(&index) {
            return Ok(m);
        }
        let name = material.name().map(str::to_string).unwrap_or_else(|| format!("material {index}"));
        let pbr = material.pbr_metallic_roughness();
        let finite01 = |x: f32, default: f32| {
            if x.is_finite() { x.clamp(0.0, 1.0) } else { default }
        };
        let base = pbr.base_color_factor().map(|c| finite01(c, 1.0));
        let metallic = finite01(pbr.metallic_factor(), 1.0);
        let roughness = finite01(pbr.roughness_factor(), 1.0);
        let rgb = Vec3::new(base[0], base[1], base[2]);
        let specular = Vec3::splat(0.04).lerp(rgb, metallic);
        let base_color_texture = self.slot(&name, "base colour", pbr.base_color_texture().map(|t| info(&t)))?;
        let metal_rough_texture =
            self.slot(&name, "metallic-roughness", pbr.metallic_roughness_texture().map(|t| info(&t)))?;
        let normal = material.normal_texture();
        let normal_texture = self.slot(
            &name,
            "normal",
            normal.as_ref().map(|t| Info { texture: t.texture(), tex_coord: t.tex_coord(), transform: None }),
        )?;
        let occlusion = material.occlusion_texture();
        let occlusion_texture = self.slot(
            &name,
            "occlusion",
            occlusion.as_ref().map(|t| Info { texture: t.texture(), tex_coord: t.tex_coord(), transform: None }),
        )?;
        let emissive_texture = self.slot(&name, "emissive", material.emissive_texture().map(|t| info(&t)))?;
        let strength = material.emissive_strength().unwrap_or(1.0);
        let strength = if strength.is_finite() { strength.max(0.0) } else { 1.0 };
        let emissive = material.emissive_factor().map(|c| if c.is_finite() { c.max(0.0) * strength } else { 0.0 });
        let cutoff = material.alpha_cutoff().unwrap_or(0.5);
        let finite_or = |x: f32, default: f32| if x.is_finite() { x } else { default };
        let converted = Material {
            name,
            // glTF's base colour as it is: the G-buffer splits it into diffuse and specular
            // per pixel, with the metalness of the texture (`metallic_roughness`).
            base_color: base,
            base_color_texture,
            specular_color: specular.to_array(),
            gloss: 1.0 - roughness,
            emissive,
            emissive_texture,
            normal_texture,
            normal_scale: normal.as_ref().map_or(1.0, |t| finite_or(t.scale(), 1.0)),
            occlusion_texture,
            occlusion_strength: occlusion.as_ref().map_or(1.0, |t| finite_or(t.strength(), 1.0).clamp(0.0, 1.0)),
            alpha_mode: match material.alpha_mode() {
                gltf::material::AlphaMode::Opaque => AlphaMode::Opaque,
                gltf::material::AlphaMode::Mask => AlphaMode::Mask,
                gltf::material::AlphaMode::Blend => AlphaMode::Blend,
            },
            alpha_cutoff: if cutoff.is_finite() { cutoff.max(0.0) } else { 0.5 },
            double_sided: material.double_sided(),
            casts_shadow: extra_flag(material.extras(), "lookdev_casts_shadow").unwrap_or(true),
            writes_depth_map: extra_flag(material.extras(), "lookdev_writes_depth_map").unwrap_or(false),
            metallic_roughness: Some(MetallicRoughness { metallic, roughness, texture: metal_rough_texture }),
        };
        self.scene.materials.push(converted);
        let m = self.scene.materials.len() - 1;
        self.materials.insert(index, m);
        Ok(m)
    }

    /// A material's texture reference as a [`TextureSlot`]: its image, UV set (TEXCOORD_0
    /// or _1; a higher set is read as _0 with a warning), KHR_texture_transform (whose own
    /// `texCoord` overrides the reference's) and sampler.
    fn slot(&mut self, material: &str, what: &str, info: Option<Info>) -> Result<Option<TextureSlot>, String> {
        let Some(info) = info else { return Ok(None) };
        let mut tex_coord = info.tex_coord;
        let mut transform = UvTransform::default();
        if let Some(t) = &info.transform {
            let finite2 = |v: [f32; 2], d: f32| v.map(|x| if x.is_finite() { x } else { d });
            transform = UvTransform {
                offset: finite2(t.offset(), 0.0),
                rotation_rad: if t.rotation().is_finite() { t.rotation() } else { 0.0 },
                scale: finite2(t.scale(), 1.0),
            };
            if let Some(set) = t.tex_coord() {
                tex_coord = set;
            }
        }
        if tex_coord > 1 {
            self.warn(format!(
                "{}: material \"{material}\" reads its {what} texture from TEXCOORD_{tex_coord}; lookdev reads TEXCOORD_0 and _1, so TEXCOORD_0 is used",
                self.label
            ));
            tex_coord = 0;
        }
        let texture = self.texture(&info.texture)?;
        Ok(Some(TextureSlot { texture, tex_coord, transform, sampler: sampler_of(&info.texture.sampler()) }))
    }

    fn texture(&mut self, texture: &gltf::Texture) -> Result<usize, String> {
        let image = texture.source();
        if let Some(&t) = self.images.get(&image.index()) {
            return Ok(t);
        }
        // Another glTF image naming the same file: one decode, one texture.
        let source = self.image_files.get(image.index()).cloned().flatten();
        if let Some(t) =
            source.as_ref().and_then(|f| self.scene.textures.iter().position(|t| t.source.as_ref() == Some(f)))
        {
            self.images.insert(image.index(), t);
            return Ok(t);
        }
        let decoded = match self.decoded.get_mut(image.index()).and_then(Option::take) {
            Some(result) => result?,
            // Not decoded up front (cannot happen for a texture's image; kept for safety).
            None => decode_image(&image, &self.buffers, self.base_dir)?,
        };
        let Decoded { image: decoded, warning } = decoded;
        if let Some(warning) = warning {
            self.warn(format!("{}: {warning}", self.label));
        }
        let name = image.name().map(str::to_string).unwrap_or_else(|| format!("image {}", image.index()));
        self.scene.textures.push(Texture {
            name,
            width: decoded.width(),
            height: decoded.height(),
            rgba8: decoded.into_raw(),
            source,
        });
        let t = self.scene.textures.len() - 1;
        self.images.insert(image.index(), t);
        Ok(t)
    }
}

/// The file an image is read from (canonical where it exists), or None when it is
/// embedded (a buffer view or a `data:` URI).
fn image_file(image: &gltf::Image, base_dir: Option<&Path>) -> Option<String> {
    let gltf::image::Source::Uri { uri, .. } = image.source() else { return None };
    if uri.starts_with("data:") {
        return None;
    }
    let base = base_dir?;
    let path = base.join(String::from_utf8_lossy(&percent_decode(uri.trim_start_matches("file://"))).into_owned());
    Some(std::fs::canonicalize(&path).unwrap_or(path).display().to_string())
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

/// Reads and decodes one image (PNG or JPEG) to RGBA8; the error names it.
fn decode_image(image: &gltf::Image, buffers: &[Vec<u8>], base_dir: Option<&Path>) -> Result<Decoded, String> {
    let (bytes, what): (Cow<[u8]>, String) = match image.source() {
        gltf::image::Source::View { view, .. } => {
            (Cow::Borrowed(view_bytes(buffers, &view)?), describe("image", image.index(), None, image.name()))
        }
        gltf::image::Source::Uri { uri, .. } => {
            let what = describe("image", image.index(), Some(uri), image.name());
            let bytes =
                read_uri(uri, base_dir, MAX_IMAGE_FILE_BYTES).map_err(|e| format!("cannot read {what}: {e}"))?;
            (Cow::Owned(bytes), what)
        }
    };
    let mut limits = image::Limits::default();
    limits.max_image_width = Some(32768);
    limits.max_image_height = Some(32768);
    limits.max_alloc = Some(2 << 30);
    let mut reader = image::ImageReader::new(std::io::Cursor::new(&*bytes))
        .with_guessed_format()
        .map_err(|e| format!("cannot read {what}: {e}"))?;
    reader.limits(limits);
    let decoded = reader.decode().map_err(|e| format!("cannot decode {what}: {e}"))?.to_rgba8();
    let (w, h) = decoded.dimensions();
    if w.max(h) <= MAX_TEXTURE_SIDE {
        return Ok(Decoded { image: decoded, warning: None });
    }
    // Scaled so the longer side is the cap, keeping the aspect ratio.
    let scale = MAX_TEXTURE_SIDE as f64 / w.max(h) as f64;
    let (w2, h2) = (((w as f64 * scale).round() as u32).max(1), ((h as f64 * scale).round() as u32).max(1));
    let image = image::imageops::resize(&decoded, w2, h2, image::imageops::FilterType::Triangle);
    Ok(Decoded {
        image,
        warning: Some(format!("{what} is {w}x{h}, more than {MAX_TEXTURE_SIDE} per side; scaled down to {w2}x{h2}")),
    })
}

/// A decoded image and what was done to it.
struct Decoded {
    image: image::RgbaImage,
    warning: Option<String>,
}

/// Decodes every image some texture uses, spread over the machine's cores (an atrium's
/// seventy 1024² JPEGs are most of its load time). Index = glTF image index; None for
/// images no texture uses.
fn decode_images(
    document: &gltf::Document,
    buffers: &[Vec<u8>],
    base_dir: Option<&Path>,
    image_files: &[Option<String>],
) -> Vec<Option<Result<Decoded, String>>> {
    let images: Vec<gltf::Image> = document.images().collect();
    let mut used = vec![false; images.len()];
    for texture in document.textures() {
        if let Some(u) = used.get_mut(texture.source().index()) {
            *u = true;
        }
    }
    // One decode per distinct file: later images naming the same file share the texture.
    let mut seen = std::collections::HashSet::new();
    let jobs: Vec<usize> = (0..images.len())
        .filter(|&i| used[i] && image_files.get(i).cloned().flatten().is_none_or(|f| seen.insert(f)))
        .collect();
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get()).clamp(1, jobs.len().max(1));
    let next = std::sync::atomic::AtomicUsize::new(0);
    let mut out: Vec<Option<Result<Decoded, String>>> = (0..images.len()).map(|_| None).collect();
    let results: Vec<(usize, Result<Decoded, String>)> = std::thread::scope(|s| {
        let workers: Vec<_> = (0..threads)
            .map(|_| {
                s.spawn(|| {
                    let mut done = Vec::new();
                    loop {
                        let k = next.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                        let Some(&i) = jobs.get(k) else { break };
                        done.push((i, decode_image(&images[i], buffers, base_dir)));
                    }
                    done
                })
            })
            .collect();
        workers
            .into_iter()
            .flat_map(|w| w.join().unwrap_or_else(|_| vec![(usize::MAX, Err("an image decoder panicked".to_string()))]))
            .collect()
    });
    for (i, result) in results {
        if let Some(slot) = out.get_mut(i) {
            *slot = Some(result);
        }
    }
    out
}

/// What [`Importer::slot`] needs of a glTF texture reference (`textureInfo` and its normal
/// and occlusion variants).
struct Info<'a> {
    texture: gltf::Texture<'a>,
    tex_coord: u32,
    transform: Option<gltf::texture::TextureTransform<'a>>,
}

fn info<'a>(t: &gltf::texture::Info<'a>) -> Info<'a> {
    Info { texture: t.texture(), tex_coord: t.tex_coord(), transform: t.texture_transform() }
}

/// A glTF sampler's wrap modes and filters. A sampler without a minification filter gets
/// trilinear filtering over the generated mips (as viewers do); NEAREST and LINEAR, which
/// name no mip mode, read level 0 only, as the file asks.
fn sampler_of(sampler: &gltf::texture::Sampler) -> Sampler {
    use gltf::texture::{MagFilter, MinFilter, WrappingMode};
    let wrap = |w: WrappingMode| match w {
        WrappingMode::Repeat => Wrap::Repeat,
        WrappingMode::MirroredRepeat => Wrap::MirroredRepeat,
        WrappingMode::ClampToEdge => Wrap::ClampToEdge,
    };
    let (min_linear, mip) = match sampler.min_filter() {
        None | Some(MinFilter::LinearMipmapLinear) => (true, MipFilter::Linear),
        Some(MinFilter::Linear) => (true, MipFilter::None),
        Some(MinFilter::Nearest) => (false, MipFilter::None),
        Some(MinFilter::NearestMipmapNearest) => (false, MipFilter::Nearest),
        Some(MinFilter::LinearMipmapNearest) => (true, MipFilter::Nearest),
        Some(MinFilter::NearestMipmapLinear) => (false, MipFilter::Linear),
    };
    Sampler {
        wrap_u: wrap(sampler.wrap_s()),
        wrap_v: wrap(sampler.wrap_t()),
        mag_linear: sampler.mag_filter() != Some(MagFilter::Nearest),
        min_linear,
        mip,
    }
}

fn node_name(node: &gltf::Node) -> String {
    match node.name() {
        Some(name) => format!("node \"{name}\""),
        None => format!("node {}", node.index()),
    }
}

/// A boolean from a glTF object's `extras`, e.g. a material's
/// `"extras": { "lookdev_writes_depth_map": true }` (lookdev's per-material options that
/// glTF has no field for: `lookdev_writes_depth_map`, `lookdev_casts_shadow`).
fn extra_flag(extras: &gltf::json::Extras, key: &str) -> Option<bool> {
    let raw = extras.as_ref()?;
    let value: serde_json::Value = serde_json::from_str(raw.get()).ok()?;
    value.get(key)?.as_bool()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn encode_base64(data: &[u8]) -> String {
        const ALPHABET: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
        let mut out = String::new();
        for chunk in data.chunks(3) {
            let b = [chunk[0], *chunk.get(1).unwrap_or(&0), *chunk.get(2).unwrap_or(&0)];
            let n = (b[0] as u32) << 16 | (b[1] as u32) << 8 | b[2] as u32;
            for k in 0..4 {
                if k <= chunk.len() {
                    out.push(ALPHABET[(n >> (18 - 6 * k) & 63) as usize] as char);
                } else {
                    out.push('=');
                }
            }
        }
        out
    }

    /// A triangle in the XY plane (CCW seen from +Z) with u16 indices `indices`, a point
    /// light at (0, 5, 0) and a camera at (0, 1, 10); `buffer` is the buffer JSON object.
    fn triangle_gltf(indices: [u16; 3], buffer: &str) -> String {
        format!(
            r#"{{
  "asset": {{"version": "2.0"}},
  "extensionsUsed": ["KHR_lights_punctual"],
  "extensions": {{"KHR_lights_punctual": {{"lights": [
    {{"type": "point", "color": [1, 0.5, 0.25], "intensity": 20, "name": "bulb"}}
  ]}}}},
  "scene": 0,
  "scenes": [{{"nodes": [0, 1, 2]}}],
  "nodes": [
    {{"name": "tri", "mesh": 0, "translation": [1, 2, 3]}},
    {{"name": "lamp", "translation": [0, 5, 0],
      "extensions": {{"KHR_lights_punctual": {{"light": 0}}}}}},
    {{"name": "cam", "camera": 0, "translation": [0, 1, 10]}}
  ],
  "cameras": [{{"type": "perspective",
    "perspective": {{"yfov": 0.8, "znear": 0.1, "aspectRatio": 1.5}}}}],
  "meshes": [{{"name": "Tri", "primitives": [
    {{"attributes": {{"POSITION": 0}}, "indices": 1, "material": 0}}]}}],
  "materials": [{{"name": "gold", "pbrMetallicRoughness": {{
    "baseColorFactor": [1, 0.5, 0, 1], "metallicFactor": 1, "roughnessFactor": 0.25}}}}],
  "accessors": [
    {{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3",
      "min": [0, 0, 0], "max": [1, 1, 0]}},
    {{"bufferView": 1, "componentType": 5123, "count": 3, "type": "SCALAR"}}
  ],
  "bufferViews": [
    {{"buffer": 0, "byteOffset": 0, "byteLength": 36}},
    {{"buffer": 0, "byteOffset": 36, "byteLength": 6}}
  ],
  "buffers": [{buffer}]
}}"#,
            buffer = buffer.replace("INDICES", &format!("{indices:?}"))
        )
    }

    fn triangle_bytes(indices: [u16; 3]) -> Vec<u8> {
        let mut data = Vec::new();
        for p in [[0.0f32, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]] {
            for c in p {
                data.extend(c.to_le_bytes());
            }
        }
        for i in indices {
            data.extend(i.to_le_bytes());
        }
        data.extend([0, 0]);
        data
    }

    fn embedded_triangle(indices: [u16; 3]) -> String {
        let data = triangle_bytes(indices);
        let buffer = format!(
            r#"{{"byteLength": {}, "uri": "data:application/octet-stream;base64,{}"}}"#,
            data.len(),
            encode_base64(&data)
        );
        triangle_gltf(indices, &buffer)
    }

    fn glb(json: &str, bin: &[u8]) -> Vec<u8> {
        let mut json = json.as_bytes().to_vec();
        while !json.len().is_multiple_of(4) {
            json.push(b' ');
        }
        let mut bin = bin.to_vec();
        while !bin.len().is_multiple_of(4) {
            bin.push(0);
        }
        let total = 12 + 8 + json.len() + 8 + bin.len();
        let mut out = Vec::new();
        out.extend(b"glTF");
        out.extend(2u32.to_le_bytes());
        out.extend((total as u32).to_le_bytes());
        out.extend((json.len() as u32).to_le_bytes());
        out.extend(b"JSON");
        out.extend(json);
        out.extend((bin.len() as u32).to_le_bytes());
        out.extend(b"BIN\0");
        out.extend(bin);
        out
    }

    fn check_triangle_scene(scene: &Scene) {
        assert_eq!(scene.objects.len(), 1);
        assert_eq!(scene.meshes.len(), 1);
        let object = &scene.objects[0];
        assert_eq!(object.name, "tri");
        assert_eq!(object.world_from_object.transform_point3(Vec3::ZERO), Vec3::new(1.0, 2.0, 3.0));
        let mesh = &scene.meshes[object.mesh];
        assert_eq!(mesh.indices, vec![0, 1, 2]);
        // Normals were missing: generated from the counter-clockwise winding, +Z.
        for v in &mesh.vertices {
            assert_eq!(v.normal, [0.0, 0.0, 1.0]);
        }
        assert_eq!(scene.lights.len(), 1);
        let light = &scene.lights[0];
        assert_eq!(light.name, "bulb");
        assert_eq!(light.kind, LocalLightKind::Point);
        assert_eq!(light.position, Vec3::new(0.0, 5.0, 0.0));
        assert_eq!(light.intensity_cd, 20.0);
        assert_eq!(light.color, Vec3::new(1.0, 0.5, 0.25));
        assert_eq!(light.range_m, LocalLight::default_range_m(20.0));
        let camera = scene.camera.expect("camera");
        assert_eq!(camera.eye, Vec3::new(0.0, 1.0, 10.0));
        assert_eq!(camera.target, Vec3::new(0.0, 1.0, 9.0));
        assert_eq!(camera.up, Vec3::Y);
        assert_eq!(camera.fov_y_rad, 0.8);
        assert_eq!(camera.near_m, 0.1);
        assert_eq!(camera.far_m, 1000.0);
        // Metallic/roughness -> specular/gloss.
        let m = &scene.materials[object.material];
        assert_eq!(m.name, "gold");
        assert_eq!(m.specular_color, [1.0, 0.5, 0.0]);
        assert_eq!(&m.base_color[..3], &[1.0, 0.5, 0.0], "glTF's base colour, split per pixel on the GPU");
        assert_eq!(m.gloss, 0.75);
        assert_eq!(m.metallic_roughness, Some(MetallicRoughness { metallic: 1.0, roughness: 0.25, texture: None }));
    }

    #[test]
    fn lookdev_material_options_come_from_extras() {
        let json = embedded_triangle([0, 1, 2]).replacen(
            r#""name": "gold","#,
            r#""name": "gold", "alphaMode": "BLEND", "extras": {"lookdev_writes_depth_map": true, "lookdev_casts_shadow": false},"#,
            1,
        );
        let scene = load_from_slice(json.as_bytes(), "mem/tri.gltf", None).unwrap();
        let m = &scene.materials[0];
        assert_eq!(m.alpha_mode, AlphaMode::Blend);
        assert!(m.writes_depth_map && !m.casts_shadow);
        let plain = load_from_slice(embedded_triangle([0, 1, 2]).as_bytes(), "mem/tri.gltf", None).unwrap();
        assert!(!plain.materials[0].writes_depth_map && plain.materials[0].casts_shadow);
    }

    #[test]
    fn unsupported_optional_extensions_are_one_warning_each() {
        let json = embedded_triangle([0, 1, 2]).replacen(
            r#""extensionsUsed": ["KHR_lights_punctual"]"#,
            r#""extensionsUsed": ["KHR_lights_punctual", "KHR_materials_clearcoat", "KHR_materials_sheen"]"#,
            1,
        );
        let scene = load_from_slice(json.as_bytes(), "mem/tri.gltf", None).unwrap();
        let about: Vec<&String> = scene.warnings.iter().filter(|w| w.contains("is not supported")).collect();
        assert_eq!(about.len(), 2, "{:?}", scene.warnings);
        assert!(about[0].starts_with("mem/tri.gltf: the glTF extension KHR_materials_clearcoat is not supported"));
    }

    #[test]
    fn every_camera_is_listed_by_name() {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets/shapes.gltf");
        let scene = load(&path).unwrap();
        assert_eq!(scene.cameras.len(), 1);
        assert_eq!(scene.cameras[0].name, "main");
        assert_eq!(Some(scene.cameras[0].camera), scene.camera, "the first camera is the scene's own");
        assert_eq!(scene.find_camera("0").unwrap().name, "main");
        let err = scene.find_camera("side").unwrap_err();
        assert_eq!(err, "no camera \"side\": the cameras are 0 \"main\"");
    }

    #[test]
    fn embedded_triangle_loads() {
        let json = embedded_triangle([0, 1, 2]);
        let scene = load_from_slice(json.as_bytes(), "mem/tri.gltf", None).unwrap();
        assert_eq!(scene.name, "tri");
        check_triangle_scene(&scene);
        assert!(scene.sun.is_none());
    }

    #[test]
    fn glb_loads() {
        let data = triangle_bytes([0, 1, 2]);
        let json = triangle_gltf([0, 1, 2], &format!(r#"{{"byteLength": {}}}"#, data.len()));
        let bytes = glb(&json, &data);
        let scene = load_from_slice(&bytes, "tri.glb", None).unwrap();
        check_triangle_scene(&scene);
        // Every truncation is an error, never a panic.
        for len in (0..bytes.len()).step_by(7) {
            assert!(load_from_slice(&bytes[..len], "cut.glb", None).is_err(), "{len}");
        }
        let mut tiny = bytes.clone();
        tiny[8..12].copy_from_slice(&3u32.to_le_bytes());
        assert!(load_from_slice(&tiny, "tiny.glb", None).is_err());
    }

    #[test]
    fn malformed_json_is_an_error_naming_the_file() {
        let e = load_from_slice(b"{ not json", "assets/broken.gltf", None).unwrap_err();
        let message = e.to_string();
        assert!(message.starts_with("assets/broken.gltf: not a valid glTF file: "), "{message}");
        assert!(!message.contains('\n'));
        let e = load_from_slice(b"", "empty.gltf", None).unwrap_err();
        assert!(e.to_string().starts_with("empty.gltf: "), "{e}");
        let e =
            load_from_slice(br#"{"asset": {"version": "2.0"}, "nodes": [{"mesh": 4}]}"#, "idx.gltf", None).unwrap_err();
        assert!(e.to_string().starts_with("idx.gltf: not a valid glTF file: "), "{e}");
        let e = load_from_slice(
            br#"{"asset": {"version": "2.0"}, "extensionsRequired": ["KHR_draco_mesh_compression"]}"#,
            "draco.gltf",
            None,
        )
        .unwrap_err();
        assert!(e.to_string().contains("KHR_draco_mesh_compression"), "{e}");
    }

    #[test]
    fn index_out_of_range_is_an_error() {
        let json = embedded_triangle([0, 1, 7]);
        let e = load_from_slice(json.as_bytes(), "x.gltf", None).unwrap_err();
        assert_eq!(e.to_string(), "x.gltf: mesh \"Tri\" primitive 0 has index 7, out of range for its 3 vertices");
    }

    #[test]
    fn missing_position_and_short_buffers_are_errors() {
        let json = embedded_triangle([0, 1, 2]).replace(r#""POSITION": 0"#, r#""TEXCOORD_0": 0"#);
        let e = load_from_slice(json.as_bytes(), "x.glb", None).unwrap_err();
        assert!(e.to_string().contains("x.glb: mesh \"Tri\" primitive 0"), "{e}");
        let json = embedded_triangle([0, 1, 2]).replace(r#""POSITION": 0"#, r#""POSITION": 0, "NORMAL": 1"#);
        assert!(load_from_slice(json.as_bytes(), "x.gltf", None).is_err());
        let json = embedded_triangle([0, 1, 2]).replace(r#""attributes": {"POSITION": 0}"#, r#""attributes": {}"#);
        let e = load_from_slice(json.as_bytes(), "x.glb", None).unwrap_err();
        assert_eq!(e.to_string(), "x.glb: mesh \"Tri\" primitive 0 has no POSITION attribute");
        let json =
            embedded_triangle([0, 1, 2]).replace(r#""count": 3, "type": "VEC3""#, r#""count": 30, "type": "VEC3""#);
        let e = load_from_slice(json.as_bytes(), "x.gltf", None).unwrap_err();
        assert!(e.to_string().contains("run past the end"), "{e}");
        let json =
            embedded_triangle([0, 1, 2]).replace(r#""count": 3, "type": "VEC3""#, r#""count": 0, "type": "VEC3""#);
        assert!(load_from_slice(json.as_bytes(), "x.gltf", None).is_err());
    }

    #[test]
    fn external_buffers() {
        let dir = std::env::temp_dir().join(format!("lookdev-gltf-test-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let data = triangle_bytes([0, 1, 2]);
        let json = triangle_gltf([0, 1, 2], &format!(r#"{{"byteLength": {}, "uri": "tri%20data.bin"}}"#, data.len()));
        let path = dir.join("tri.gltf");
        std::fs::write(&path, &json).unwrap();
        let e = load(&path).unwrap_err();
        assert_eq!(
            e.to_string(),
            format!(
                "{}: cannot read buffer \"tri%20data.bin\": {} does not exist",
                path.display(),
                dir.join("tri data.bin").display()
            )
        );
        std::fs::write(dir.join("tri data.bin"), &data).unwrap();
        check_triangle_scene(&load(&path).unwrap());
        // From memory there is no folder to look in.
        let e = load_from_slice(json.as_bytes(), "tri.gltf", None).unwrap_err();
        assert!(e.to_string().starts_with("tri.gltf: cannot read buffer"), "{e}");
        std::fs::write(dir.join("tri data.bin"), &data[..20]).unwrap();
        assert!(load(&path).is_err());
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn nonexistent_path_is_an_error_naming_it() {
        let path = Path::new("no/such/dir/missing.gltf");
        let e = load(path).unwrap_err();
        assert_eq!(e.to_string(), "no/such/dir/missing.gltf: the file does not exist");
        assert_eq!(e.file(), "no/such/dir/missing.gltf");
    }

    #[test]
    fn base64_round_trip() {
        for len in 0..20 {
            let data: Vec<u8> = (0..len).map(|i| (i * 37 + 11) as u8).collect();
            assert_eq!(decode_base64(&encode_base64(&data)).unwrap(), data);
        }
        assert!(decode_base64("ab*c").is_err());
        assert_eq!(percent_decode("a%20b%2"), b"a b%2");
    }

    #[test]
    fn embedded_png_texture() {
        let mut png = Vec::new();
        let pixels: Vec<u8> = (0..16).map(|i| i as u8 * 16).collect();
        image::RgbaImage::from_raw(2, 2, pixels.clone())
            .unwrap()
            .write_to(&mut std::io::Cursor::new(&mut png), image::ImageFormat::Png)
            .unwrap();
        let json = embedded_triangle([0, 1, 2])
            .replace(r#""metallicFactor": 1,"#, r#""metallicFactor": 0, "baseColorTexture": {"index": 0},"#)
            .replace(
                r#""accessors""#,
                &format!(
                    r#""textures": [{{"source": 0}}],
  "images": [{{"name": "checker", "uri": "data:image/png;base64,{}"}}],
  "accessors""#,
                    encode_base64(&png)
                ),
            );
        let scene = load_from_slice(json.as_bytes(), "tex.gltf", None).unwrap();
        assert_eq!(scene.textures.len(), 1);
        let t = &scene.textures[0];
        assert_eq!((t.width, t.height), (2, 2));
        assert_eq!(t.rgba8, pixels);
        let m = &scene.materials[0];
        assert_eq!(m.base_color_texture.map(|t| t.texture), Some(0));
        assert_eq!(m.base_color, [1.0, 0.5, 0.0, 1.0]);
        assert!((m.specular_color[0] - 0.04).abs() < 1e-6);
        // A broken image is an error naming it.
        let broken = json.replace("data:image/png;base64,", "data:image/png;base64,AAAA");
        let e = load_from_slice(broken.as_bytes(), "tex.gltf", None).unwrap_err();
        assert!(e.to_string().starts_with("tex.gltf: cannot decode image \"checker\""), "{e}");
    }

    #[test]
    fn hierarchy_cycles_are_errors() {
        let json = embedded_triangle([0, 1, 2]).replace(
            r#"{"name": "tri", "mesh": 0, "translation": [1, 2, 3]}"#,
            r#"{"name": "tri", "mesh": 0, "translation": [1, 2, 3], "children": [0]}"#,
        );
        let e = load_from_slice(json.as_bytes(), "cycle.gltf", None).unwrap_err();
        assert!(e.to_string().contains("more than once"), "{e}");
    }

    const SHAPES: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../assets/shapes.gltf");

    #[test]
    fn shapes_asset_loads() {
        let scene = load(Path::new(SHAPES)).unwrap();
        assert_eq!(scene.name, "shapes");
        assert!(scene.objects.len() >= 3, "{} objects", scene.objects.len());
        assert!(scene.meshes.len() >= 3);
        for o in &scene.objects {
            assert!(o.mesh < scene.meshes.len() && o.material < scene.materials.len());
        }
        for mesh in &scene.meshes {
            assert!(mesh.indices.iter().all(|&i| (i as usize) < mesh.vertices.len()));
            for v in &mesh.vertices {
                assert!((Vec3::from(v.normal).length() - 1.0).abs() < 1e-3);
            }
        }
        assert!(scene.materials.iter().any(|m| m.base_color != Material::default().base_color));
        let points = scene.lights.iter().filter(|l| l.kind == LocalLightKind::Point).count();
        let spots: Vec<_> = scene.lights.iter().filter(|l| matches!(l.kind, LocalLightKind::Spot { .. })).collect();
        assert_eq!((points, spots.len()), (1, 1));
        // The spot light is aimed at the box at the origin.
        let spot = spots[0];
        let to_box = (Vec3::new(0.0, 0.5, 0.0) - spot.position).normalize();
        assert!(spot.direction.dot(to_box) > 0.99, "{}", spot.direction);
        let sun = scene.sun.as_ref().expect("sun");
        assert!(sun.direction_to_sun.y > 0.5, "the sun is above: {}", sun.direction_to_sun);
        let camera = scene.camera.expect("camera");
        let forward = (camera.target - camera.eye).normalize();
        assert!(forward.dot(-camera.eye.normalize()) > 0.98, "the camera looks at the origin");
        let (lo, hi) = scene.bounds();
        assert!(lo.is_finite() && hi.is_finite());
    }

    /// Deterministic mutations of the asset (digits changed, bytes dropped): errors or
    /// scenes, never panics.
    #[test]
    fn mutated_files_do_not_panic() {
        let original = std::fs::read(SHAPES).unwrap();
        let mut state = 0x1234_5678_9abc_def0u64;
        let mut next = move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            state
        };
        let digits: Vec<usize> =
            original.iter().enumerate().filter(|(_, b)| b.is_ascii_digit()).map(|(i, _)| i).collect();
        for _ in 0..300 {
            let mut bytes = original.clone();
            for _ in 0..1 + next() % 3 {
                let at = digits[(next() % digits.len() as u64) as usize];
                bytes[at] = b'0' + (next() % 10) as u8;
            }
            let _ = load_from_slice(&bytes, "mutated.gltf", None);
        }
        for _ in 0..50 {
            let cut = (next() % original.len() as u64) as usize;
            assert!(load_from_slice(&original[..cut], "cut.gltf", None).is_err());
        }
    }
}
