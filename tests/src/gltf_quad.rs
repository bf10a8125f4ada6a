//! Small glTF files written by the tests: a 2 m quad in the XY plane facing +Z (u along +X,
//! v down the image along -Y, as glTF's UVs run), with one material and its PNG images
//! beside it, plus whatever extra vertex attributes, samplers and extensions a test needs.

use std::path::{Path, PathBuf};

/// What goes into the file; [`GltfQuad::write`] writes it.
#[derive(Default)]
pub struct GltfQuad {
    /// Material 0 as glTF JSON.
    pub material: String,
    /// PNG images (file name, image), textures `i` -> image `i` with sampler `i` when there
    /// are as many samplers, else no sampler.
    pub images: Vec<(String, image::RgbaImage)>,
    /// glTF sampler objects as JSON.
    pub samplers: Vec<String>,
    /// Extra vertex attributes: (semantic, glTF type, values, 4 vertices' worth).
    pub attributes: Vec<(&'static str, &'static str, Vec<f32>)>,
    pub extensions_used: Vec<&'static str>,
    /// The quad's TEXCOORD_0 per corner (default: the whole image, upright).
    pub uvs: Option<[[f32; 2]; 4]>,
}

/// A uniform `w` x `h` image.
pub fn uniform(w: u32, h: u32, rgba: [u8; 4]) -> image::RgbaImage {
    image::RgbaImage::from_pixel(w, h, image::Rgba(rgba))
}

impl GltfQuad {
    pub fn new(material: &str) -> GltfQuad {
        GltfQuad { material: material.to_string(), ..Default::default() }
    }

    pub fn image(mut self, name: &str, image: image::RgbaImage) -> GltfQuad {
        self.images.push((name.to_string(), image));
        self
    }

    /// Writes `dir/quad.gltf`, `dir/quad.bin` and the images; returns the .gltf path.
    pub fn write(&self, dir: &Path) -> PathBuf {
        // Corners: bottom-left, bottom-right, top-right, top-left (seen from +Z).
        let positions: [[f32; 3]; 4] = [[-1.0, -1.0, 0.0], [1.0, -1.0, 0.0], [1.0, 1.0, 0.0], [-1.0, 1.0, 0.0]];
        let normals = [[0.0f32, 0.0, 1.0]; 4];
        let uvs = self.uvs.unwrap_or([[0.0, 1.0], [1.0, 1.0], [1.0, 0.0], [0.0, 0.0]]);
        let mut bin: Vec<u8> = Vec::new();
        let mut views = Vec::new();
        let mut accessors = Vec::new();
        let mut push = |bin: &mut Vec<u8>, values: &[f32], ty: &str, extra: &str| {
            let offset = bin.len();
            values.iter().for_each(|v| bin.extend(v.to_le_bytes()));
            views.push(format!(r#"{{"buffer": 0, "byteOffset": {offset}, "byteLength": {}}}"#, values.len() * 4));
            accessors.push(format!(
                r#"{{"bufferView": {}, "componentType": 5126, "count": 4, "type": "{ty}"{extra}}}"#,
                views.len() - 1
            ));
            accessors.len() - 1
        };
        let mut attributes = vec![
            ("POSITION", push(&mut bin, positions.as_flattened(), "VEC3", r#", "min": [-1, -1, 0], "max": [1, 1, 0]"#)),
            ("NORMAL", push(&mut bin, normals.as_flattened(), "VEC3", "")),
            ("TEXCOORD_0", push(&mut bin, uvs.as_flattened(), "VEC2", "")),
        ];
        for (semantic, ty, values) in &self.attributes {
            attributes.push((semantic, push(&mut bin, values, ty, "")));
        }
        let index_offset = bin.len();
        for i in [0u16, 1, 2, 0, 2, 3] {
            bin.extend(i.to_le_bytes());
        }
        views.push(format!(r#"{{"buffer": 0, "byteOffset": {index_offset}, "byteLength": 12}}"#));
        accessors.push(format!(
            r#"{{"bufferView": {}, "componentType": 5123, "count": 6, "type": "SCALAR"}}"#,
            views.len() - 1
        ));
        let indices = accessors.len() - 1;
        std::fs::write(dir.join("quad.bin"), &bin).unwrap();
        for (name, img) in &self.images {
            img.save(dir.join(name)).unwrap();
        }
        let attribute_json: Vec<String> = attributes.iter().map(|(s, a)| format!(r#""{s}": {a}"#)).collect();
        let image_list: Vec<String> = self.images.iter().map(|(n, _)| format!(r#"{{"uri": "{n}"}}"#)).collect();
        let textures: Vec<String> = (0..self.images.len())
            .map(|i| {
                if self.samplers.len() == self.images.len() {
                    format!(r#"{{"source": {i}, "sampler": {i}}}"#)
                } else {
                    format!(r#"{{"source": {i}}}"#)
                }
            })
            .collect();
        let used: Vec<String> = self.extensions_used.iter().map(|e| format!("\"{e}\"")).collect();
        let json = format!(
            r#"{{
  "asset": {{"version": "2.0"}},
  "extensionsUsed": [{}],
  "scene": 0,
  "scenes": [{{"nodes": [0]}}],
  "nodes": [{{"mesh": 0}}],
  "meshes": [{{"primitives": [{{"attributes": {{{}}}, "indices": {indices}, "material": 0}}]}}],
  "materials": [{}],
  "textures": [{}],
  "samplers": [{}],
  "images": [{}],
  "buffers": [{{"byteLength": {}, "uri": "quad.bin"}}],
  "bufferViews": [{}],
  "accessors": [{}]
}}"#,
            used.join(", "),
            attribute_json.join(", "),
            self.material,
            textures.join(", "),
            self.samplers.join(", "),
            image_list.join(", "),
            bin.len(),
            views.join(", "),
            accessors.join(", "),
        );
        let path = dir.join("quad.gltf");
        std::fs::write(&path, json).unwrap();
        path
    }
}

/// A whole glTF scene written from renderer meshes: one node per part (with a translation),
/// materials as JSON, PNG images beside the file, textures `i` -> image `i` with sampler `i`
/// where given. Meshes keep POSITION, NORMAL and TEXCOORD_0 (tangents are left to the
/// importer's MikkTSpace).
#[derive(Default)]
pub struct GltfScene {
    pub parts: Vec<(lookdev_renderer::scene::Mesh, usize, [f32; 3])>,
    pub materials: Vec<String>,
    pub images: Vec<(String, image::RgbaImage)>,
    pub samplers: Vec<Option<String>>,
}

impl GltfScene {
    /// Writes `dir/NAME.gltf` with its `.bin` and images; returns the .gltf path.
    pub fn write(&self, dir: &Path, name: &str) -> PathBuf {
        let mut bin: Vec<u8> = Vec::new();
        let (mut views, mut accessors, mut meshes, mut nodes) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
        for (k, (mesh, material, translation)) in self.parts.iter().enumerate() {
            let mut view = |bin: &mut Vec<u8>, bytes: Vec<u8>| {
                while !bin.len().is_multiple_of(4) {
                    bin.push(0);
                }
                views.push(format!(r#"{{"buffer": 0, "byteOffset": {}, "byteLength": {}}}"#, bin.len(), bytes.len()));
                bin.extend(bytes);
                views.len() - 1
            };
            let floats = |f: &dyn Fn(&lookdev_renderer::scene::Vertex) -> Vec<f32>| -> Vec<u8> {
                mesh.vertices.iter().flat_map(f).flat_map(|x| x.to_le_bytes()).collect()
            };
            let n = mesh.vertices.len();
            let (lo, hi) = mesh.vertices.iter().fold(([f32::MAX; 3], [f32::MIN; 3]), |(lo, hi), v| {
                (std::array::from_fn(|i| lo[i].min(v.position[i])), std::array::from_fn(|i| hi[i].max(v.position[i])))
            });
            let p = view(&mut bin, floats(&|v| v.position.to_vec()));
            let nrm = view(&mut bin, floats(&|v| v.normal.to_vec()));
            let uv = view(&mut bin, floats(&|v| v.uv.to_vec()));
            let idx = view(&mut bin, mesh.indices.iter().flat_map(|i| i.to_le_bytes()).collect());
            let a = accessors.len();
            accessors.push(format!(
                r#"{{"bufferView": {p}, "componentType": 5126, "count": {n}, "type": "VEC3", "min": {lo:?}, "max": {hi:?}}}"#
            ));
            accessors.push(format!(r#"{{"bufferView": {nrm}, "componentType": 5126, "count": {n}, "type": "VEC3"}}"#));
            accessors.push(format!(r#"{{"bufferView": {uv}, "componentType": 5126, "count": {n}, "type": "VEC2"}}"#));
            accessors.push(format!(
                r#"{{"bufferView": {idx}, "componentType": 5125, "count": {}, "type": "SCALAR"}}"#,
                mesh.indices.len()
            ));
            meshes.push(format!(
                r#"{{"name": "{}", "primitives": [{{"attributes": {{"POSITION": {a}, "NORMAL": {}, "TEXCOORD_0": {}}}, "indices": {}, "material": {material}}}]}}"#,
                mesh.name,
                a + 1,
                a + 2,
                a + 3
            ));
            nodes.push(format!(r#"{{"mesh": {k}, "translation": {translation:?}}}"#));
        }
        std::fs::write(dir.join(format!("{name}.bin")), &bin).unwrap();
        for (file, img) in &self.images {
            img.save(dir.join(file)).unwrap();
        }
        let samplers: Vec<String> = self.samplers.iter().flatten().cloned().collect();
        let mut next_sampler = 0;
        let textures: Vec<String> = (0..self.images.len())
            .map(|i| match self.samplers.get(i) {
                Some(Some(_)) => {
                    next_sampler += 1;
                    format!(r#"{{"source": {i}, "sampler": {}}}"#, next_sampler - 1)
                }
                _ => format!(r#"{{"source": {i}}}"#),
            })
            .collect();
        let images: Vec<String> = self.images.iter().map(|(n, _)| format!(r#"{{"uri": "{n}"}}"#)).collect();
        let node_list: Vec<String> = (0..nodes.len()).map(|i| i.to_string()).collect();
        let json = format!(
            r#"{{
  "asset": {{"version": "2.0"}},
  "scene": 0,
  "scenes": [{{"nodes": [{}]}}],
  "nodes": [{}],
  "meshes": [{}],
  "materials": [{}],
  "textures": [{}],
  "samplers": [{}],
  "images": [{}],
  "buffers": [{{"byteLength": {}, "uri": "{name}.bin"}}],
  "bufferViews": [{}],
  "accessors": [{}]
}}"#,
            node_list.join(", "),
            nodes.join(", "),
            meshes.join(", "),
            self.materials.join(", "),
            textures.join(", "),
            samplers.join(", "),
            images.join(", "),
            bin.len(),
            views.join(", "),
            accessors.join(", "),
        );
        let path = dir.join(format!("{name}.gltf"));
        std::fs::write(&path, json).unwrap();
        path
    }
}
