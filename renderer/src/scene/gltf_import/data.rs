//! Reading a glTF file's data: buffers (external files, `data:` URIs, the GLB chunk),
//! buffer views and accessors, every offset and count bounds-checked.

use std::path::Path;

use gltf::accessor::{DataType, Dimensions};

use super::{MAX_ELEMENTS, MAX_FILE_BYTES, ReadError, read_limited};

/// How a buffer or image is named in messages: its uri, or its index when embedded.
pub(super) fn describe(kind: &str, index: usize, uri: Option<&str>, name: Option<&str>) -> String {
    match (uri, name) {
        (Some(uri), _) if !uri.starts_with("data:") => format!("{kind} \"{uri}\""),
        (_, Some(name)) => format!("{kind} \"{name}\""),
        _ => format!("{kind} {index}"),
    }
}

pub(super) fn load_buffers(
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
pub(super) fn read_uri(uri: &str, base_dir: Option<&Path>, max: u64) -> Result<Vec<u8>, String> {
    if let Some(rest) = uri.strip_prefix("data:") {
        let comma = rest.find(',').ok_or_else(|| "the data: URI has no ',' before its data".to_string())?;
        let (header, data) = (&rest[..comma], &rest[comma + 1..]);
        return if header.ends_with(";base64") { decode_base64(data) } else { Ok(percent_decode(data)) };
    }
    let path = uri_path(uri, base_dir)?;
    read_limited(&path, max).map_err(|e| match e {
        ReadError::NotFound => format!("{} does not exist", path.display()),
        ReadError::Other(message) => message,
    })
}

/// The file an external (not `data:`) URI names: a `file:` URI's path, or a relative path
/// (percent-decoded) resolved against `base_dir`; other schemes are refused.
pub(super) fn uri_path(uri: &str, base_dir: Option<&Path>) -> Result<std::path::PathBuf, String> {
    if let Some(rest) = uri.strip_prefix("file://").or_else(|| uri.strip_prefix("file:")) {
        return Ok(std::path::PathBuf::from(String::from_utf8_lossy(&percent_decode(rest)).into_owned()));
    }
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
    Ok(base.join(String::from_utf8_lossy(&percent_decode(uri)).into_owned()))
}

pub(super) fn percent_decode(s: &str) -> Vec<u8> {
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
pub(super) fn decode_base64(s: &str) -> Result<Vec<u8>, String> {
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
pub(super) fn view_bytes<'b>(buffers: &'b [Vec<u8>], view: &gltf::buffer::View) -> Result<&'b [u8], String> {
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

pub(super) fn read_indices(buffers: &[Vec<u8>], accessor: &gltf::Accessor) -> Result<Vec<u32>, String> {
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
