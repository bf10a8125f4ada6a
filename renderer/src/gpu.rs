//! Headless device bootstrap, error handling and read-back helpers.
//!
//! [`Gpu::new_headless`] prefers a real GPU and falls back to any adapter (Mesa's lavapipe on a
//! machine without one); when there is none at all it fails with an error that says what to install.
//! The default wgpu uncaptured-error handler panics; we install one that keeps the errors
//! for the caller ([`take_uncaptured_errors`]: the command line fails on them, the editor
//! shows them), and wrap pipeline creation and scene uploads in error scopes
//! ([`capture_errors`]) so that those errors come back as Rust errors. Either way wgpu's
//! multi-line text becomes one sentence ([`one_sentence`]); the whole text goes to the log
//! and, with `lookdev -v`, to stderr. [`wanted_limits`] asks for what the renderer needs.

use std::sync::Arc;

/// What went wrong while talking to the GPU.
#[derive(Debug, thiserror::Error)]
pub enum GpuError {
    #[error(
        "no graphics adapter found: install a Vulkan driver (on a machine without a GPU: apt-get install mesa-vulkan-drivers libvulkan1)"
    )]
    NoAdapter,
    #[error("the graphics adapter refused to create a device: {0}")]
    Device(String),
    #[error("the GPU device is lost (a driver reset, a GPU removed or destroyed)")]
    Lost,
    #[error("{what} failed: {message}")]
    Validation { what: String, message: String },
    #[error("reading back from the GPU failed: {0}")]
    Readback(String),
    /// A frame size the device or the memory budget cannot hold.
    #[error("{0}")]
    TooLarge(String),
}

/// A device and queue with the adapter they came from.
pub struct Gpu {
    pub instance: wgpu::Instance,
    pub adapter: wgpu::Adapter,
    pub device: wgpu::Device,
    pub queue: wgpu::Queue,
}

/// Features the renderer uses when the adapter has them: GPU timestamps for `lookdev bench`,
/// and depth clamping so light volumes past the far plane are not clipped.
pub fn wanted_features(adapter: &wgpu::Adapter) -> wgpu::Features {
    adapter.features() & (wgpu::Features::TIMESTAMP_QUERY | wgpu::Features::DEPTH_CLIP_CONTROL)
}

/// Limits the renderer asks for: the defaults at the adapter's resolution, plus more sampled
/// textures per stage than the default 16 (the debug views read the G-buffer, SSAO, DoF and
/// both lights' shadow maps at once) and more colour-attachment bytes per sample than the
/// default 32 (the G-buffer's five targets take 36; desktop GPUs allow 64 or more).
pub fn wanted_limits(adapter: &wgpu::Adapter, base: wgpu::Limits) -> wgpu::Limits {
    let available = adapter.limits();
    wgpu::Limits {
        max_sampled_textures_per_shader_stage: available
            .max_sampled_textures_per_shader_stage
            .clamp(base.max_sampled_textures_per_shader_stage, 32),
        max_color_attachment_bytes_per_sample: available
            .max_color_attachment_bytes_per_sample
            .clamp(base.max_color_attachment_bytes_per_sample, 64),
        ..base.using_resolution(available)
    }
}

impl Gpu {
    /// A device with no window: a real GPU when there is one, any adapter otherwise.
    pub fn new_headless() -> Result<Gpu, GpuError> {
        let instance = wgpu::Instance::new(wgpu::InstanceDescriptor::new_without_display_handle_from_env());
        let adapter = pollster::block_on(instance.request_adapter(&wgpu::RequestAdapterOptions {
            power_preference: wgpu::PowerPreference::HighPerformance,
            force_fallback_adapter: false,
            compatible_surface: None,
            apply_limit_buckets: false,
        }))
        .or_else(|_| {
            pollster::block_on(instance.request_adapter(&wgpu::RequestAdapterOptions {
                power_preference: wgpu::PowerPreference::None,
                force_fallback_adapter: true,
                compatible_surface: None,
                apply_limit_buckets: false,
            }))
        })
        .map_err(|_| GpuError::NoAdapter)?;
        let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
            label: Some("lookdev"),
            required_features: wanted_features(&adapter),
            required_limits: wanted_limits(&adapter, wgpu::Limits::default()),
            ..Default::default()
        }))
        .map_err(|e| GpuError::Device(e.to_string()))?;
        install_error_handler(&device);
        Ok(Gpu { instance, adapter, device, queue })
    }

    /// "NVIDIA ... (Vulkan)" or "llvmpipe (LLVM ...) (Vulkan)".
    pub fn adapter_description(&self) -> String {
        let info = self.adapter.get_info();
        format!("{} ({:?})", info.name, info.backend)
    }
}

/// Keep freed memory in the process rather than handing it back to the OS after each large
/// free. Mesa's software rasterizer (lavapipe, what machines without a GPU render with)
/// allocates and frees big vertex and bin buffers on every draw; with glibc's default
/// 128 KiB trim threshold each round trip costs fresh page faults, measured at about a
/// third of a game frame on a two-core machine. A 1 GiB threshold keeps that memory for
/// the next draw. Memory a frame needs is kept, not more: the peak stays the peak. Call it
/// once at start, before other threads run (the command line and the editor do);
/// `LOOKDEV_KEEP_FREED_MEMORY=0` leaves glibc's default (to measure the difference).
pub fn keep_freed_memory() {
    if std::env::var_os("LOOKDEV_KEEP_FREED_MEMORY").is_some_and(|v| v == "0") {
        return;
    }
    #[cfg(all(target_os = "linux", target_env = "gnu"))]
    // SAFETY: mallopt only changes glibc's allocator parameters; called before threads start.
    unsafe {
        libc::mallopt(libc::M_TRIM_THRESHOLD, 1 << 30);
    }
}

/// Whether a device was lost, and why. [`watch_device_loss`] has wgpu's device-lost callback
/// fill it; the editor checks it every frame (and rebuilds its renderer, keeping the
/// document). Clones share one flag.
#[derive(Clone, Debug, Default)]
pub struct DeviceLoss(Arc<std::sync::Mutex<Option<String>>>);

impl DeviceLoss {
    /// Why the device was lost, as one sentence; None while it is not.
    pub fn lost(&self) -> Option<String> {
        self.0.lock().ok().and_then(|l| l.clone())
    }

    /// Record a loss: what the device-lost callback does. Tests call it to take the editor
    /// through a loss without destroying the device the test harness draws with.
    pub fn report(&self, reason: impl Into<String>) {
        if let Ok(mut lost) = self.0.lock()
            && lost.is_none()
        {
            *lost = Some(reason.into());
        }
    }
}

/// Watch `device` for loss (a driver reset, a GPU removed, `Device::destroy`).
pub fn watch_device_loss(device: &wgpu::Device) -> DeviceLoss {
    let loss = DeviceLoss::default();
    let reported = loss.clone();
    device.set_device_lost_callback(move |reason, message| {
        let reason = match reason {
            wgpu::DeviceLostReason::Destroyed => "the device was destroyed".to_string(),
            wgpu::DeviceLostReason::Unknown if message.trim().is_empty() => {
                "the driver lost the device (a GPU reset or hang)".to_string()
            }
            wgpu::DeviceLostReason::Unknown => format!("the driver lost the device: {}", one_sentence(&message)),
        };
        log::error!("GPU device lost: {reason}");
        reported.report(reason);
    });
    loss
}

/// GPU errors no error scope caught, in the order they came (the handler below fills it;
/// [`take_uncaptured_errors`] empties it).
static UNCAPTURED: std::sync::Mutex<Vec<String>> = std::sync::Mutex::new(Vec::new());

/// Replace wgpu's panicking default with a handler that keeps uncaptured errors for the
/// caller to fail on ([`take_uncaptured_errors`]); their full text goes to the log (and to
/// stderr with `LOOKDEV_VERBOSE=1`, what `lookdev -v` sets), not over the terminal.
pub fn install_error_handler(device: &wgpu::Device) {
    device.on_uncaptured_error(Arc::new(|error: wgpu::Error| {
        let text = error.to_string();
        log::error!("wgpu error: {text}");
        if std::env::var_os("LOOKDEV_VERBOSE").is_some_and(|v| v == "1") {
            eprintln!("lookdev: wgpu error: {text}");
        }
        if let Ok(mut errors) = UNCAPTURED.lock() {
            errors.push(text);
        }
    }));
}

/// The GPU errors since the last call, each as one sentence: wgpu's innermost cause (the
/// last line of its "Caused by" chain), which says what was wrong.
pub fn take_uncaptured_errors() -> Vec<String> {
    let errors = UNCAPTURED.lock().map(|mut e| std::mem::take(&mut *e)).unwrap_or_default();
    errors.iter().map(|text| one_sentence(text)).collect()
}

/// wgpu's multi-line error text as one line: its last non-empty line, trimmed.
pub fn one_sentence(text: &str) -> String {
    text.lines()
        .rev()
        .map(str::trim)
        .find(|l| !l.is_empty() && *l != "Caused by:")
        .unwrap_or("unknown GPU error")
        .to_string()
}

/// Run `f` inside validation and out-of-memory error scopes; an error in either comes back
/// as [`GpuError::Validation`] naming `what`.
pub fn capture_errors<T>(device: &wgpu::Device, what: &str, f: impl FnOnce() -> T) -> Result<T, GpuError> {
    let oom = device.push_error_scope(wgpu::ErrorFilter::OutOfMemory);
    let validation = device.push_error_scope(wgpu::ErrorFilter::Validation);
    let value = f();
    let validation_error = pollster::block_on(validation.pop());
    let oom_error = pollster::block_on(oom.pop());
    match validation_error.or(oom_error) {
        Some(error) => {
            log::error!("{what}: {error}");
            Err(GpuError::Validation { what: what.to_string(), message: one_sentence(&error.to_string()) })
        }
        None => Ok(value),
    }
}

/// Bytes per texel for the formats we read back.
fn bytes_per_texel(format: wgpu::TextureFormat) -> u32 {
    format.block_copy_size(None).expect("colour format with a fixed texel size")
}

/// Copy a 2D texture (mip 0, layer 0) to the CPU, tightly packed rows, top row first.
pub fn read_texture(device: &wgpu::Device, queue: &wgpu::Queue, texture: &wgpu::Texture) -> Result<Vec<u8>, GpuError> {
    read_texture_as(device, queue, texture)
}

/// [`read_texture`] into values of `T` (`u8` for bytes, `f32` for a 32-bit float format,
/// `u16` for a half float one's bits): the rows are copied once, from the mapped buffer
/// straight into the result.
pub fn read_texture_as<T: bytemuck::Pod>(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    texture: &wgpu::Texture,
) -> Result<Vec<T>, GpuError> {
    let width = texture.width();
    let height = texture.height();
    let texel = bytes_per_texel(texture.format());
    let unpadded = (width * texel) as usize;
    let padded = (width * texel).div_ceil(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT) * wgpu::COPY_BYTES_PER_ROW_ALIGNMENT;
    let buffer = device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("readback"),
        size: (padded * height) as u64,
        usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
        mapped_at_creation: false,
    });
    let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("readback") });
    encoder.copy_texture_to_buffer(
        wgpu::TexelCopyTextureInfo {
            texture,
            mip_level: 0,
            origin: wgpu::Origin3d::ZERO,
            aspect: wgpu::TextureAspect::All,
        },
        wgpu::TexelCopyBufferInfo {
            buffer: &buffer,
            layout: wgpu::TexelCopyBufferLayout {
                offset: 0,
                bytes_per_row: Some(padded),
                rows_per_image: Some(height),
            },
        },
        wgpu::Extent3d { width, height, depth_or_array_layers: 1 },
    );
    queue.submit([encoder.finish()]);
    let mut out = vec![T::zeroed(); unpadded * height as usize / std::mem::size_of::<T>()];
    map_buffer_with(device, &buffer, |bytes| {
        let rows = bytemuck::cast_slice_mut::<T, u8>(&mut out).chunks_exact_mut(unpadded);
        for (row, mapped) in rows.zip(bytes.chunks(padded as usize)) {
            row.copy_from_slice(&mapped[..unpadded]);
        }
    })?;
    Ok(out)
}

/// Whether `device` still works: a tiny buffer maps. A lost device refuses, and creating a
/// renderer (or uploading a scene) on one would hit wgpu's panic on mapped-at-creation
/// buffers, so [`crate::Renderer::new`] and [`crate::Renderer::try_set_scene`] ask first.
pub fn device_works(device: &wgpu::Device) -> bool {
    let probe = device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("device probe"),
        size: 4,
        usage: wgpu::BufferUsages::MAP_READ,
        mapped_at_creation: false,
    });
    map_buffer(device, &probe).is_ok()
}

/// Map a MAP_READ buffer and copy its contents out.
pub fn map_buffer(device: &wgpu::Device, buffer: &wgpu::Buffer) -> Result<Vec<u8>, GpuError> {
    map_buffer_with(device, buffer, <[u8]>::to_vec)
}

/// Map a MAP_READ buffer, wait for it, and hand its contents to `read`.
fn map_buffer_with<R>(
    device: &wgpu::Device,
    buffer: &wgpu::Buffer,
    read: impl FnOnce(&[u8]) -> R,
) -> Result<R, GpuError> {
    let slice = buffer.slice(..);
    let (sender, receiver) = std::sync::mpsc::channel();
    slice.map_async(wgpu::MapMode::Read, move |result| {
        let _ = sender.send(result);
    });
    device.poll(wgpu::PollType::wait_indefinitely()).map_err(|e| GpuError::Readback(e.to_string()))?;
    receiver.recv().map_err(|e| GpuError::Readback(e.to_string()))?.map_err(|e| GpuError::Readback(e.to_string()))?;
    let value = read(&slice.get_mapped_range().map_err(|e| GpuError::Readback(e.to_string()))?);
    buffer.unmap();
    Ok(value)
}

/// Read back one texel (`x`, `y`) of a single-channel 32-bit float texture (R32Float).
pub fn read_texel_f32(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    texture: &wgpu::Texture,
    x: u32,
    y: u32,
) -> Result<f32, GpuError> {
    let buffer = device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("texel readback"),
        size: wgpu::COPY_BYTES_PER_ROW_ALIGNMENT as u64,
        usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
        mapped_at_creation: false,
    });
    let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("texel readback") });
    encoder.copy_texture_to_buffer(
        wgpu::TexelCopyTextureInfo {
            texture,
            mip_level: 0,
            origin: wgpu::Origin3d { x, y, z: 0 },
            aspect: wgpu::TextureAspect::All,
        },
        wgpu::TexelCopyBufferInfo {
            buffer: &buffer,
            layout: wgpu::TexelCopyBufferLayout {
                offset: 0,
                bytes_per_row: Some(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT),
                rows_per_image: Some(1),
            },
        },
        wgpu::Extent3d { width: 1, height: 1, depth_or_array_layers: 1 },
    );
    queue.submit([encoder.finish()]);
    let bytes = map_buffer(device, &buffer)?;
    Ok(f32::from_le_bytes([bytes[0], bytes[1], bytes[2], bytes[3]]))
}

/// Read back an RGBA32Float texture as floats.
pub fn read_texture_f32(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    texture: &wgpu::Texture,
) -> Result<Vec<f32>, GpuError> {
    read_texture_as(device, queue, texture)
}
