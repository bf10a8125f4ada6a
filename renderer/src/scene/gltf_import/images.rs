//! A glTF file's images: where each is read from, and decoding the ones the textures use
//! (PNG or JPEG, to RGBA8) on all cores before the import needs them.

use std::borrow::Cow;
use std::path::Path;

use super::data::{describe, percent_decode, read_uri, view_bytes};
use super::{MAX_IMAGE_FILE_BYTES, MAX_TEXTURE_SIDE};

/// The file an image is read from (canonical where it exists), or None when it is
/// embedded (a buffer view or a `data:` URI).
pub(super) fn image_file(image: &gltf::Image, base_dir: Option<&Path>) -> Option<String> {
    let gltf::image::Source::Uri { uri, .. } = image.source() else { return None };
    if uri.starts_with("data:") {
        return None;
    }
    let base = base_dir?;
    let path = base.join(String::from_utf8_lossy(&percent_decode(uri.trim_start_matches("file://"))).into_owned());
    Some(std::fs::canonicalize(&path).unwrap_or(path).display().to_string())
}

/// Reads and decodes one image (PNG or JPEG) to RGBA8; the error names it.
pub(super) fn decode_image(
    image: &gltf::Image,
    buffers: &[Vec<u8>],
    base_dir: Option<&Path>,
) -> Result<Decoded, String> {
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
pub(super) struct Decoded {
    pub(super) image: image::RgbaImage,
    pub(super) warning: Option<String>,
}

/// Decodes every image some texture uses, spread over the machine's cores (an atrium's
/// seventy 1024² JPEGs are most of its load time). Index = glTF image index; None for
/// images no texture uses.
pub(super) fn decode_images(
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
