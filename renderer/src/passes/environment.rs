//! Environment prefilter (image-based lighting): turns the look's environment — the
//! procedural sky or an equirectangular HDRI — into the maps the lighting passes read in
//! group 3 beside the shadow maps (shaders/environment_read.wgsl). It runs on the GPU when
//! what the maps hold changes (another image, the sky's sun moved), never per frame:
//! rotation and intensity are applied as the maps are read, so editing them re-runs the
//! lighting alone. Compute passes, all in shaders/environment.wgsl:
//!
//! 1. The source cube's top mip ([`SOURCE_SIZE`]² per face, RGBA16F) from the panorama
//!    (bilinear, uploaded as half floats) or the procedural sky at the frame's sun.
//! 2. Its mip chain, each texel the mean of the four above it.
//! 3. The diffuse irradiance as nine SH coefficients, projected from the 32² mip (every
//!    texel by its solid angle) and convolved with the clamped cosine, into a uniform
//!    buffer.
//! 4. The specular cube ([`SPECULAR_SIZE`]², [`SPECULAR_LEVELS`] levels, level `l` of
//!    perceptual roughness `l / (levels - 1)`): level 0 the source at its size, the others
//!    the source convolved with the GGX lobe by [`SPECULAR_SAMPLES`] importance samples,
//!    each read from the source mip matching its solid angle (filtered importance sampling:
//!    no fireflies from a few samples).
//! 5. Once per renderer, the split-sum BRDF table ([`BRDF_SIZE`]², n.v by roughness).
//!
//! Until an environment is first asked for, the maps are 1x1 placeholders and no pipeline
//! exists (a renderer that never lights with one pays nothing); the first request builds
//! them and group 3 is rebound ([`EnvironmentPass::prepare`] says so).

use std::cell::Cell;
use std::sync::Arc;

use glam::{Vec3, Vec4};

use crate::environment::Panorama;
use crate::gpu::GpuError;
use crate::settings::{EnvironmentSettings, EnvironmentSource};
use crate::shader;

/// Side of the source cube's faces, texels (a 2048-wide panorama's equator resolution).
pub const SOURCE_SIZE: u32 = 512;
/// The source cube's mips, down to 1x1.
pub const SOURCE_MIPS: u32 = 10;
/// Side of the specular cube's first level, texels.
pub const SPECULAR_SIZE: u32 = 128;
/// The specular cube's levels (128² down to 4²), roughness 0 to 1.
pub const SPECULAR_LEVELS: u32 = 6;
/// GGX samples per specular texel, by level: the wide lobes of the small rough levels take
/// more (they are few texels), so that each sample's source mip stays fine.
pub const SPECULAR_SAMPLES: [u32; SPECULAR_LEVELS as usize] = [1, 128, 256, 512, 512, 512];
/// Side of the split-sum BRDF table, texels.
pub const BRDF_SIZE: u32 = 64;
/// The source mip the SH projection reads (32² per face).
const SH_MIP: u32 = 4;
const FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba16Float;
/// One dispatch's uniform slot (the minimum uniform-offset alignment).
const SLOT_BYTES: u64 = 256;
/// Slots: the top mip's fill, the mips' downsamples, the specular levels.
const SLOTS: u64 = 1 + (SOURCE_MIPS as u64 - 1) + SPECULAR_LEVELS as u64;

/// WGSL `Prefilter`: one dispatch's parameters.
#[repr(C)]
#[derive(Clone, Copy, Debug, bytemuck::Pod, bytemuck::Zeroable)]
pub struct PrefilterUniform {
    pub face_size: u32,
    pub sample_count: u32,
    pub roughness: f32,
    pub source_size: f32,
    pub sun_direction: Vec4,
}

/// What the maps are prefiltered from.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum PrefilterSource {
    /// The procedural sky, towards this sun (None: no sun).
    Sky { to_sun: Option<Vec3> },
    /// The image set with this id ([`EnvironmentPass::set_image`]).
    Image { id: u64 },
}

/// What group 3 binds of the environment (bindings 9 to 13; environment_read.wgsl).
#[derive(Clone, Debug)]
pub struct EnvironmentBindings {
    specular: wgpu::TextureView,
    source: wgpu::TextureView,
    brdf: wgpu::TextureView,
    sampler: wgpu::Sampler,
    sh: wgpu::Buffer,
}

impl EnvironmentBindings {
    /// The layout entries, after the shadow maps' (shadow_read.wgsl) and a pass's own 8.
    pub fn layout_entries() -> Vec<wgpu::BindGroupLayoutEntry> {
        let entry = |binding, ty| wgpu::BindGroupLayoutEntry {
            binding,
            visibility: wgpu::ShaderStages::FRAGMENT,
            ty,
            count: None,
        };
        let texture = |view_dimension| wgpu::BindingType::Texture {
            sample_type: wgpu::TextureSampleType::Float { filterable: true },
            view_dimension,
            multisampled: false,
        };
        vec![
            entry(9, texture(wgpu::TextureViewDimension::Cube)),
            entry(10, texture(wgpu::TextureViewDimension::Cube)),
            entry(11, texture(wgpu::TextureViewDimension::D2)),
            entry(12, wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Filtering)),
            entry(13, crate::layouts::uniform_buffer()),
        ]
    }

    pub fn entries(&self) -> Vec<wgpu::BindGroupEntry<'_>> {
        let view = |binding, view| wgpu::BindGroupEntry { binding, resource: wgpu::BindingResource::TextureView(view) };
        vec![
            view(9, &self.specular),
            view(10, &self.source),
            view(11, &self.brdf),
            wgpu::BindGroupEntry { binding: 12, resource: wgpu::BindingResource::Sampler(&self.sampler) },
            wgpu::BindGroupEntry { binding: 13, resource: self.sh.as_entire_binding() },
        ]
    }
}

/// The maps, once an environment was asked for.
struct Maps {
    source: wgpu::Texture,
    specular: wgpu::Texture,
    brdf: wgpu::Texture,
}

/// The compute pipelines, one per entry point of shaders/environment.wgsl.
struct Pipelines {
    panorama_to_cube: wgpu::ComputePipeline,
    sky_to_cube: wgpu::ComputePipeline,
    downsample: wgpu::ComputePipeline,
    specular: wgpu::ComputePipeline,
    project_sh: wgpu::ComputePipeline,
    integrate_brdf: wgpu::ComputePipeline,
}

/// The bind groups over the maps, built with them.
struct Groups {
    sky: wgpu::BindGroup,
    /// Mips 1 and on, each from the one above.
    downsample: Vec<wgpu::BindGroup>,
    /// Each specular level.
    specular: Vec<wgpu::BindGroup>,
    sh: wgpu::BindGroup,
    brdf: wgpu::BindGroup,
}

/// The pipelines, the dispatches' uniform slots and the groups (built with the maps).
struct Prefilter {
    pipelines: Pipelines,
    uniforms: wgpu::Buffer,
    groups: Groups,
}

/// An uploaded panorama and the bind group that fills the source cube from it.
struct Uploaded {
    id: u64,
    _texture: wgpu::Texture,
    group: wgpu::BindGroup,
}

pub struct EnvironmentPass {
    sampler: wgpu::Sampler,
    sh: wgpu::Buffer,
    maps: Option<Maps>,
    prefilter: Option<Prefilter>,
    bindings: EnvironmentBindings,
    image: Option<(u64, Arc<Panorama>)>,
    next_image_id: u64,
    uploaded: Option<Uploaded>,
    /// What the maps hold; what this frame prefilters ([`EnvironmentPass::prepare`]).
    prefiltered: Option<PrefilterSource>,
    pending: Option<PrefilterSource>,
    brdf_ready: bool,
    /// Set by `record` (which takes `&self`): the pending prefilter was recorded.
    recorded: Cell<bool>,
    /// How many prefilters were recorded.
    prefilters: Cell<u64>,
    /// The maps light this frame ([`EnvironmentPass::prepare`] was asked for a source).
    active: bool,
}

/// A 2D-array view of one mip of a cube texture's six faces (storage writes, textureLoad).
fn mip_view(texture: &wgpu::Texture, mip: u32) -> wgpu::TextureView {
    texture.create_view(&wgpu::TextureViewDescriptor {
        label: Some("environment mip"),
        dimension: Some(wgpu::TextureViewDimension::D2Array),
        base_mip_level: mip,
        mip_level_count: Some(1),
        base_array_layer: 0,
        array_layer_count: Some(6),
        ..Default::default()
    })
}

fn cube_view(texture: &wgpu::Texture) -> wgpu::TextureView {
    texture.create_view(&wgpu::TextureViewDescriptor {
        label: Some("environment cube"),
        dimension: Some(wgpu::TextureViewDimension::Cube),
        ..Default::default()
    })
}

fn texture(device: &wgpu::Device, label: &str, size: u32, layers: u32, mips: u32) -> wgpu::Texture {
    device.create_texture(&wgpu::TextureDescriptor {
        label: Some(label),
        size: wgpu::Extent3d { width: size, height: size, depth_or_array_layers: layers },
        mip_level_count: mips,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: FORMAT,
        usage: wgpu::TextureUsages::TEXTURE_BINDING
            | wgpu::TextureUsages::STORAGE_BINDING
            | wgpu::TextureUsages::COPY_SRC,
        view_formats: &[],
    })
}

impl EnvironmentPass {
    /// Placeholders only: the maps and pipelines are built when first needed.
    pub fn new(device: &wgpu::Device) -> EnvironmentPass {
        let sampler = device.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("environment"),
            mag_filter: wgpu::FilterMode::Linear,
            min_filter: wgpu::FilterMode::Linear,
            mipmap_filter: wgpu::MipmapFilterMode::Linear,
            ..Default::default()
        });
        let sh = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("environment sh"),
            size: 9 * 16,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC,
            mapped_at_creation: false,
        });
        let cube = cube_view(&texture(device, "environment placeholder", 1, 6, 1));
        let brdf = texture(device, "environment brdf placeholder", 1, 1, 1).create_view(&Default::default());
        let bindings = EnvironmentBindings {
            specular: cube.clone(),
            source: cube,
            brdf,
            sampler: sampler.clone(),
            sh: sh.clone(),
        };
        EnvironmentPass {
            sampler,
            sh,
            maps: None,
            prefilter: None,
            bindings,
            image: None,
            next_image_id: 1,
            uploaded: None,
            prefiltered: None,
            pending: None,
            brdf_ready: false,
            recorded: Cell::new(false),
            prefilters: Cell::new(0),
            active: false,
        }
    }

    /// What group 3 binds.
    pub fn bindings(&self) -> &EnvironmentBindings {
        &self.bindings
    }

    /// The panorama an HDRI environment lights with (None: an HDRI look falls back to the
    /// flat ambient). A new image is prefiltered when a frame next asks for it.
    pub fn set_image(&mut self, image: Option<Arc<Panorama>>) {
        let same = match (&self.image, &image) {
            (Some((_, held)), Some(new)) => Arc::ptr_eq(held, new),
            (None, None) => true,
            _ => false,
        };
        if !same {
            self.image = image.map(|image| (self.next_image_id, image));
            self.next_image_id += 1;
        }
    }

    pub fn image(&self) -> Option<&Arc<Panorama>> {
        self.image.as_ref().map(|(_, image)| image)
    }

    /// Prefilter again at the next frame that asks for an environment (the bench measures it).
    pub fn invalidate(&mut self) {
        self.prefiltered = None;
    }

    /// What a frame of `settings` lit by `to_sun` needs the maps to hold: None for the flat
    /// ambient, or an HDRI look without an image.
    pub(crate) fn wanted(&self, settings: &EnvironmentSettings, to_sun: Option<Vec3>) -> Option<PrefilterSource> {
        match settings.source {
            EnvironmentSource::Flat => None,
            EnvironmentSource::Sky => Some(PrefilterSource::Sky { to_sun }),
            EnvironmentSource::Hdri => self.image.as_ref().map(|(id, _)| PrefilterSource::Image { id: *id }),
        }
    }

    /// Ready the frame: what the last frame recorded is done; `wanted` is prefiltered this
    /// frame unless the maps hold it. True when the maps were allocated now, so that group 3
    /// must be rebound over [`EnvironmentPass::bindings`].
    pub(crate) fn prepare(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        wanted: Option<PrefilterSource>,
    ) -> Result<bool, GpuError> {
        if self.recorded.take() {
            self.prefiltered = self.pending;
            self.brdf_ready = true;
        }
        self.pending = None;
        self.active = wanted.is_some();
        let Some(source) = wanted else { return Ok(false) };
        let allocated = self.maps.is_none();
        if allocated {
            self.allocate(device, queue)?;
        }
        if self.prefiltered != Some(source) {
            match source {
                PrefilterSource::Image { id } => self.upload(device, queue, id),
                PrefilterSource::Sky { to_sun } => self.write_sun(queue, to_sun),
            }
            self.pending = Some(source);
        }
        Ok(allocated)
    }

    /// The maps, the pipelines and their bind groups (the first time an environment is used).
    fn allocate(&mut self, device: &wgpu::Device, queue: &wgpu::Queue) -> Result<(), GpuError> {
        let maps = Maps {
            source: texture(device, "environment source", SOURCE_SIZE, 6, SOURCE_MIPS),
            specular: texture(device, "environment specular", SPECULAR_SIZE, 6, SPECULAR_LEVELS),
            brdf: texture(device, "environment brdf", BRDF_SIZE, 1, 1),
        };
        let prefilter = Prefilter::new(device, &maps, &self.sampler, &self.sh)?;
        queue.write_buffer(&prefilter.uniforms, 0, &slot_bytes());
        self.bindings = EnvironmentBindings {
            specular: cube_view(&maps.specular),
            source: cube_view(&maps.source),
            brdf: maps.brdf.create_view(&Default::default()),
            sampler: self.sampler.clone(),
            sh: self.sh.clone(),
        };
        self.maps = Some(maps);
        self.prefilter = Some(prefilter);
        Ok(())
    }

    /// The image with `id` as a half-float texture, and the group that fills the cube from it.
    fn upload(&mut self, device: &wgpu::Device, queue: &wgpu::Queue, id: u64) {
        if self.uploaded.as_ref().is_some_and(|u| u.id == id) {
            return;
        }
        let (Some((_, image)), Some(maps), Some(prefilter)) = (&self.image, &self.maps, &self.prefilter) else {
            return;
        };
        let size = wgpu::Extent3d { width: image.width, height: image.height, depth_or_array_layers: 1 };
        let texture = device.create_texture(&wgpu::TextureDescriptor {
            label: Some("environment panorama"),
            size,
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: FORMAT,
            usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
            view_formats: &[],
        });
        let texels: Vec<u16> = image.rgb.iter().flat_map(|c| [c[0], c[1], c[2], 1.0].map(f16_bits)).collect();
        queue.write_texture(
            texture.as_image_copy(),
            bytemuck::cast_slice(&texels),
            wgpu::TexelCopyBufferLayout { offset: 0, bytes_per_row: Some(image.width * 8), rows_per_image: None },
            size,
        );
        let view = texture.create_view(&Default::default());
        let group =
            fill_group(device, &prefilter.pipelines.panorama_to_cube, &prefilter.uniforms, &maps.source, Some(&view));
        self.uploaded = Some(Uploaded { id, _texture: texture, group });
    }

    fn write_sun(&self, queue: &wgpu::Queue, to_sun: Option<Vec3>) {
        if let Some(prefilter) = &self.prefilter {
            let sun = to_sun.map_or(Vec4::ZERO, |d| d.normalize_or(Vec3::Y).extend(1.0));
            let offset = std::mem::offset_of!(PrefilterUniform, sun_direction) as u64;
            queue.write_buffer(&prefilter.uniforms, offset, bytemuck::bytes_of(&sun));
        }
    }

    /// Timestamp label.
    pub const LABEL: &'static str = "environment prefilter";

    /// Record this frame's prefilter, when it has one (steps 1 to 5, one compute pass).
    pub fn record(&self, encoder: &mut wgpu::CommandEncoder, timer: Option<&crate::timing::GpuTimer>) {
        let (Some(source), Some(p)) = (self.pending, &self.prefilter) else { return };
        let (fill, fill_group) = match source {
            PrefilterSource::Sky { .. } => (&p.pipelines.sky_to_cube, &p.groups.sky),
            PrefilterSource::Image { .. } => match &self.uploaded {
                Some(uploaded) => (&p.pipelines.panorama_to_cube, &uploaded.group),
                None => return,
            },
        };
        let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
            label: Some(Self::LABEL),
            timestamp_writes: timer.and_then(|t| t.compute_scope(Self::LABEL)),
        });
        // 1. The top mip; 2. the mip chain.
        dispatch(&mut pass, fill, fill_group, SOURCE_SIZE, 6);
        for (i, group) in p.groups.downsample.iter().enumerate() {
            dispatch(&mut pass, &p.pipelines.downsample, group, SOURCE_SIZE >> (i + 1), 6);
        }
        // 3. The irradiance's SH9 (one workgroup of 64).
        pass.set_pipeline(&p.pipelines.project_sh);
        pass.set_bind_group(0, &p.groups.sh, &[]);
        pass.dispatch_workgroups(1, 1, 1);
        // 4. The specular levels; 5. the BRDF table, once.
        for (level, group) in p.groups.specular.iter().enumerate() {
            dispatch(&mut pass, &p.pipelines.specular, group, SPECULAR_SIZE >> level, 6);
        }
        if !self.brdf_ready {
            dispatch(&mut pass, &p.pipelines.integrate_brdf, &p.groups.brdf, BRDF_SIZE, 1);
        }
        drop(pass);
        self.recorded.set(true);
        self.prefilters.set(self.prefilters.get() + 1);
    }

    /// Whether the environment lights the frame being prepared and recorded.
    pub fn active(&self) -> bool {
        self.active
    }

    /// How many prefilters this pass has recorded (a test's and the bench's count).
    pub fn prefilters(&self) -> u64 {
        self.prefilters.get()
    }

    /// GPU memory of the maps, bytes (0 before an environment was used).
    pub fn bytes(&self) -> u64 {
        let cube = |size: u64, mips: u32| (0..mips).map(|m| (size >> m).max(1).pow(2) * 6 * 8).sum::<u64>();
        match &self.maps {
            Some(_) => {
                cube(SOURCE_SIZE as u64, SOURCE_MIPS)
                    + cube(SPECULAR_SIZE as u64, SPECULAR_LEVELS)
                    + (BRDF_SIZE as u64).pow(2) * 8
            }
            None => 0,
        }
    }

    /// Read back level `level` of the specular cube (RGBA per texel, six faces in order,
    /// rows top first); None before an environment was prefiltered.
    pub fn read_specular(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        level: u32,
    ) -> Result<Option<CubeLevel>, GpuError> {
        match (&self.maps, self.recorded.get() || self.prefiltered.is_some()) {
            (Some(maps), true) => read_cube_level(device, queue, &maps.specular, level).map(Some),
            _ => Ok(None),
        }
    }

    /// Read back the irradiance's SH9 as the lighting reads it (band factors folded in).
    pub fn read_sh(&self, device: &wgpu::Device, queue: &wgpu::Queue) -> Result<crate::environment::sh::Sh9, GpuError> {
        let buffer = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("environment sh readback"),
            size: 9 * 16,
            usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
            mapped_at_creation: false,
        });
        let mut encoder = device.create_command_encoder(&Default::default());
        encoder.copy_buffer_to_buffer(&self.sh, 0, &buffer, 0, 9 * 16);
        queue.submit([encoder.finish()]);
        let bytes = crate::gpu::map_buffer(device, &buffer)?;
        let values: Vec<f32> = bytemuck::pod_collect_to_vec(&bytes);
        Ok(std::array::from_fn(|k| [values[k * 4], values[k * 4 + 1], values[k * 4 + 2]]))
    }
}

/// One level of a cube read back: `size`² texels per face, faces +X, -X, +Y, -Y, +Z, -Z.
#[derive(Clone, Debug)]
pub struct CubeLevel {
    pub size: u32,
    pub rgba: Vec<[f32; 4]>,
}

impl CubeLevel {
    pub fn at(&self, face: u32, x: u32, y: u32) -> [f32; 4] {
        self.rgba[((face * self.size + y) * self.size + x) as usize]
    }
}

fn read_cube_level(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    texture: &wgpu::Texture,
    level: u32,
) -> Result<CubeLevel, GpuError> {
    let size = (texture.width() >> level).max(1);
    let row = (size * 8).div_ceil(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT) * wgpu::COPY_BYTES_PER_ROW_ALIGNMENT;
    let buffer = device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("environment readback"),
        size: (row * size * 6) as u64,
        usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
        mapped_at_creation: false,
    });
    let mut encoder = device.create_command_encoder(&Default::default());
    encoder.copy_texture_to_buffer(
        wgpu::TexelCopyTextureInfo {
            texture,
            mip_level: level,
            origin: wgpu::Origin3d::ZERO,
            aspect: Default::default(),
        },
        wgpu::TexelCopyBufferInfo {
            buffer: &buffer,
            layout: wgpu::TexelCopyBufferLayout { offset: 0, bytes_per_row: Some(row), rows_per_image: Some(size) },
        },
        wgpu::Extent3d { width: size, height: size, depth_or_array_layers: 6 },
    );
    queue.submit([encoder.finish()]);
    let bytes = crate::gpu::map_buffer(device, &buffer)?;
    let rgba = bytes
        .chunks(row as usize)
        .flat_map(|line| line[..(size * 8) as usize].chunks_exact(8))
        .map(|t| std::array::from_fn(|c| f16_to_f32(u16::from_le_bytes([t[c * 2], t[c * 2 + 1]]))))
        .collect();
    Ok(CubeLevel { size, rgba })
}

/// Every dispatch's parameters, one [`SLOT_BYTES`] slot each (the sky's sun written later).
fn slot_bytes() -> Vec<u8> {
    let mut bytes = vec![0u8; (SLOTS * SLOT_BYTES) as usize];
    let mut put = |slot: u64, face_size: u32, roughness: f32, sample_count: u32| {
        let u = PrefilterUniform {
            face_size: face_size.max(1),
            sample_count,
            roughness,
            source_size: SOURCE_SIZE as f32,
            sun_direction: Vec4::ZERO,
        };
        let at = (slot * SLOT_BYTES) as usize;
        bytes[at..at + std::mem::size_of::<PrefilterUniform>()].copy_from_slice(bytemuck::bytes_of(&u));
    };
    put(0, SOURCE_SIZE, 0.0, 0);
    for mip in 1..SOURCE_MIPS {
        put(mip as u64, SOURCE_SIZE >> mip, 0.0, 0);
    }
    for level in 0..SPECULAR_LEVELS {
        let roughness = level as f32 / (SPECULAR_LEVELS - 1) as f32;
        put(SOURCE_MIPS as u64 + level as u64, SPECULAR_SIZE >> level, roughness, SPECULAR_SAMPLES[level as usize]);
    }
    bytes
}

/// One 8x8-workgroup dispatch over `size`² texels of `layers` faces.
fn dispatch(
    pass: &mut wgpu::ComputePass,
    pipeline: &wgpu::ComputePipeline,
    group: &wgpu::BindGroup,
    size: u32,
    layers: u32,
) {
    pass.set_pipeline(pipeline);
    pass.set_bind_group(0, group, &[]);
    let groups = size.max(1).div_ceil(8);
    pass.dispatch_workgroups(groups, groups, layers);
}

impl Pipelines {
    fn new(device: &wgpu::Device) -> Result<Pipelines, GpuError> {
        let module = shader::module(device, &shader::ENVIRONMENT)?;
        let pipeline = |entry: &str| {
            device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
                label: Some(entry),
                layout: None,
                module: &module,
                entry_point: Some(entry),
                compilation_options: Default::default(),
                cache: None,
            })
        };
        let [panorama_to_cube, sky_to_cube, downsample, specular, project_sh, integrate_brdf] =
            crate::gpu::capture_errors(device, "creating the environment pipelines", || {
                ["panorama_to_cube", "sky_to_cube", "downsample", "prefilter_specular", "project_sh", "integrate_brdf"]
                    .map(pipeline)
            })?;
        Ok(Pipelines { panorama_to_cube, sky_to_cube, downsample, specular, project_sh, integrate_brdf })
    }
}

impl Prefilter {
    fn new(
        device: &wgpu::Device,
        maps: &Maps,
        sampler: &wgpu::Sampler,
        sh: &wgpu::Buffer,
    ) -> Result<Prefilter, GpuError> {
        let pipelines = Pipelines::new(device)?;
        let uniforms = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("environment prefilter"),
            size: SLOTS * SLOT_BYTES,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let groups = Groups::new(device, &pipelines, &uniforms, maps, sampler, sh);
        Ok(Prefilter { pipelines, uniforms, groups })
    }
}

impl Groups {
    /// The bind groups over the maps (every dispatch's, the panorama's aside).
    fn new(
        device: &wgpu::Device,
        pipelines: &Pipelines,
        uniforms: &wgpu::Buffer,
        maps: &Maps,
        sampler: &wgpu::Sampler,
        sh: &wgpu::Buffer,
    ) -> Groups {
        use wgpu::BindingResource as R;
        let downsample = (1..SOURCE_MIPS)
            .map(|mip| {
                let (above, this) = (mip_view(&maps.source, mip - 1), mip_view(&maps.source, mip));
                let entries =
                    [(1, slot(uniforms, mip as u64)), (2, R::TextureView(&this)), (4, R::TextureView(&above))];
                group(device, &pipelines.downsample, &entries)
            })
            .collect();
        let source = cube_view(&maps.source);
        let specular = (0..SPECULAR_LEVELS)
            .map(|level| {
                let out = mip_view(&maps.specular, level);
                let entries = [
                    (1, slot(uniforms, SOURCE_MIPS as u64 + level as u64)),
                    (2, R::TextureView(&out)),
                    (5, R::TextureView(&source)),
                    (6, R::Sampler(sampler)),
                ];
                group(device, &pipelines.specular, &entries)
            })
            .collect();
        let sh_mip = mip_view(&maps.source, SH_MIP);
        let brdf = maps.brdf.create_view(&Default::default());
        Groups {
            sky: fill_group(device, &pipelines.sky_to_cube, uniforms, &maps.source, None),
            downsample,
            specular,
            sh: group(device, &pipelines.project_sh, &[(4, R::TextureView(&sh_mip)), (7, sh.as_entire_binding())]),
            brdf: group(device, &pipelines.integrate_brdf, &[(8, R::TextureView(&brdf))]),
        }
    }
}

/// The uniform slot `slot` as a binding.
fn slot(uniforms: &wgpu::Buffer, slot: u64) -> wgpu::BindingResource<'_> {
    wgpu::BindingResource::Buffer(wgpu::BufferBinding {
        buffer: uniforms,
        offset: slot * SLOT_BYTES,
        size: wgpu::BufferSize::new(std::mem::size_of::<PrefilterUniform>() as u64),
    })
}

/// The group that fills the source cube's top mip (from `panorama`, or the sky's).
fn fill_group(
    device: &wgpu::Device,
    pipeline: &wgpu::ComputePipeline,
    uniforms: &wgpu::Buffer,
    source: &wgpu::Texture,
    panorama: Option<&wgpu::TextureView>,
) -> wgpu::BindGroup {
    let top = mip_view(source, 0);
    let mut entries = vec![(1, slot(uniforms, 0)), (2, wgpu::BindingResource::TextureView(&top))];
    if let Some(view) = panorama {
        entries.push((3, wgpu::BindingResource::TextureView(view)));
    }
    group(device, pipeline, &entries)
}

/// A bind group for `pipeline`'s group 0 (its layout as the shader declares it).
fn group(
    device: &wgpu::Device,
    pipeline: &wgpu::ComputePipeline,
    entries: &[(u32, wgpu::BindingResource<'_>)],
) -> wgpu::BindGroup {
    let entries: Vec<wgpu::BindGroupEntry> = entries
        .iter()
        .map(|(binding, resource)| wgpu::BindGroupEntry { binding: *binding, resource: resource.clone() })
        .collect();
    device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some("environment prefilter"),
        layout: &pipeline.get_bind_group_layout(0),
        entries: &entries,
    })
}

/// `x` (0 to 65504) as a half float's bits, rounded to nearest even.
pub fn f16_bits(x: f32) -> u16 {
    let x = if x.is_nan() { 0.0 } else { x.clamp(0.0, 65504.0) };
    let bits = x.to_bits();
    let exponent = ((bits >> 23) & 0xff) as i32 - 127 + 15;
    let mantissa = bits & 0x7f_ffff;
    let round = |value: u32, rest: u32, half: u32| value + u32::from(rest > half || (rest == half && value & 1 == 1));
    if exponent <= 0 {
        if exponent < -10 {
            return 0;
        }
        let m = mantissa | 0x80_0000;
        let shift = (14 - exponent) as u32;
        return round(m >> shift, m & ((1 << shift) - 1), 1 << (shift - 1)) as u16;
    }
    round(((exponent as u32) << 10) | (mantissa >> 13), mantissa & 0x1fff, 0x1000) as u16
}

/// A half float's bits as an f32.
pub fn f16_to_f32(bits: u16) -> f32 {
    let sign = if bits & 0x8000 != 0 { -1.0 } else { 1.0 };
    let exponent = ((bits >> 10) & 0x1f) as i32;
    let mantissa = (bits & 0x3ff) as f32;
    sign * match exponent {
        0 => mantissa * 2f32.powi(-24),
        31 if mantissa == 0.0 => f32::INFINITY,
        31 => f32::NAN,
        _ => (1.0 + mantissa / 1024.0) * 2f32.powi(exponent - 15),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn half_floats_round_trip() {
        for x in [0.0, 1.0, 0.5, 0.1, 3.25, 65504.0, 1e-5, 6.1e-5, 1234.5] {
            let back = f16_to_f32(f16_bits(x));
            assert!((back - x).abs() <= x * 1e-3 + 1e-7, "{x} -> {back}");
        }
        assert_eq!(f16_bits(1.0), 0x3c00);
        assert_eq!(f16_bits(1e9), 0x7bff, "clamped to the largest half");
        assert_eq!(f16_bits(-2.0), 0);
    }

    #[test]
    fn the_slots_hold_each_dispatchs_size_and_roughness() {
        let bytes = slot_bytes();
        let at = |slot: u64| -> PrefilterUniform {
            let at = (slot * SLOT_BYTES) as usize;
            bytemuck::pod_read_unaligned(&bytes[at..at + std::mem::size_of::<PrefilterUniform>()])
        };
        assert_eq!(at(0).face_size, SOURCE_SIZE);
        assert_eq!(at(9).face_size, 1);
        let last = at(SLOTS - 1);
        assert_eq!((last.face_size, last.roughness), (SPECULAR_SIZE >> (SPECULAR_LEVELS - 1), 1.0));
        assert_eq!(at(SOURCE_MIPS as u64).roughness, 0.0);
    }
}
