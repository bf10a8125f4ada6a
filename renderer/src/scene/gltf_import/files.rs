//! The files a glTF scene reads besides itself: its external buffers and images, for
//! whatever must record or ship a scene's inputs (`lookdev farm plan` hashes every file a
//! render reads). Only the JSON is parsed: no buffer is read, no image decoded. Embedded
//! data (`data:` URIs, the GLB chunk, buffer views) is part of the file itself.

use std::path::{Path, PathBuf};

use super::data::uri_path;
use super::{SceneError, gltf_error, read_file};

/// What an external file of a glTF scene holds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ExternalKind {
    Buffer,
    Image,
}

/// One file a glTF scene reads besides the .gltf/.glb itself.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ExternalFile {
    pub kind: ExternalKind,
    /// Resolved the way the import resolves it (against the glTF file's folder).
    pub path: PathBuf,
}

/// The external buffers and images of the glTF file at `path`, buffers first, each file
/// once, in the file's order. A URI the import would refuse is refused here too.
pub fn external_files(path: &Path) -> Result<Vec<ExternalFile>, SceneError> {
    let label = path.display().to_string();
    let bytes = read_file(path)?;
    let bytes = bytes.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(&bytes);
    let gltf = gltf::Gltf::from_slice_without_validation(bytes).map_err(|e| gltf_error(&e, bytes, &label))?;
    let json = gltf.as_json();
    let buffers = json.buffers.iter().map(|b| (ExternalKind::Buffer, b.uri.as_deref()));
    let images = json.images.iter().map(|i| (ExternalKind::Image, i.uri.as_deref()));
    let mut files: Vec<ExternalFile> = Vec::new();
    for (kind, uri) in buffers.chain(images) {
        let Some(uri) = uri.filter(|u| !u.starts_with("data:")) else { continue };
        let path = uri_path(uri, path.parent())
            .map_err(|message| SceneError::Invalid { file: label.clone(), message: format!("\"{uri}\": {message}") })?;
        if !files.iter().any(|f| f.path == path) {
            files.push(ExternalFile { kind, path });
        }
    }
    Ok(files)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn external_buffers_and_images_are_listed_once_and_embedded_ones_not() {
        let dir = std::env::temp_dir().join(format!("lookdev-gltf-files-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let file = dir.join("scene.gltf");
        let json = r#"{"asset": {"version": "2.0"},
            "buffers": [{"byteLength": 4, "uri": "mesh%20data.bin"}, {"byteLength": 1, "uri": "data:,x"}],
            "images": [{"uri": "textures/albedo.png"}, {"uri": "mesh%20data.bin"}, {"bufferView": 0, "mimeType": "image/png"}]}"#;
        std::fs::write(&file, json).unwrap();
        let files = external_files(&file).unwrap();
        assert_eq!(
            files,
            [
                ExternalFile { kind: ExternalKind::Buffer, path: dir.join("mesh data.bin") },
                ExternalFile { kind: ExternalKind::Image, path: dir.join("textures/albedo.png") },
            ]
        );
        std::fs::write(&file, r#"{"asset": {"version": "2.0"}, "images": [{"uri": "https://example.com/a.png"}]}"#)
            .unwrap();
        let err = external_files(&file).unwrap_err().to_string();
        assert!(err.contains("scheme \"https\" is not supported"), "{err}");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
