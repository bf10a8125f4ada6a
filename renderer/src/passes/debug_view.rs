//! Debug view pass: replaces the output with a visualisation of one G-buffer channel, the
//! position-reconstruction error, the light-overlap heatmap (with its legend), the sun's
//! shadow term or the shadow map — or, with the data pipeline, writes the view's raw float
//! values to an RGBA32F target for EXR export and tests. See shaders/debug_view.wgsl.
//!
//! How it stays as cheap as the view it shows:
//! 1. The shader holds every view as a case of one switch. A software rasteriser runs every
//!    case of a switch on a uniform (it shades eight pixels at once and only masks), so a
//!    pipeline that switched on `frame.debug_view` would pay for every view's fetches and
//!    maths: the shadow lookups, the DoF levels, the surface decode. Each view therefore has
//!    pipelines of its own, built with the `DEBUG_VIEW` override set to its id, where the
//!    driver folds the switch down to that one case.
//! 2. A view's pipelines are built the first time it is shown ([`DebugViewPass::select`]),
//!    or all at once by [`DebugViewPass::build_all`], or on a thread of their own by
//!    [`DebugViewPass::build_all_in_background`] (the editor, as it starts, so switching
//!    views never waits for a compile). The general pipelines, where the uniform
//!    decides, are built with the pass and draw a view whose own pipeline failed to build:
//!    the same pixels, at the old price.
//! 3. The `volumes` view reads the look volumes' shapes from a uniform block the pass owns
//!    ([`crate::volume_shapes::VolumeShapesUniform`]), written only when the shapes change
//!    ([`DebugViewPass::set_volume_shapes`]): nothing per frame, and no earlier stage's
//!    targets are touched, so a change redraws only this pass.

use std::sync::mpsc;

use wgpu::util::DeviceExt;

use crate::DebugView;
use crate::frame::FrameCtx;
use crate::gpu::{GpuError, capture_errors};
use crate::layouts::Layouts;
use crate::passes::fullscreen_pipeline_with;
use crate::shader;
use crate::targets::{OUTPUT_FORMAT, VIEW_DATA_FORMAT};
use crate::volume_shapes::{MAX_VOLUME_SHAPES, VolumeShape, VolumeShapesUniform};

/// The picture (sRGB output) or the raw values (RGBA32F view data).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Output {
    Picture,
    RawData,
}

impl Output {
    fn entry(self) -> &'static str {
        match self {
            Output::Picture => "debug_display_fs",
            Output::RawData => "debug_data_fs",
        }
    }

    fn format(self) -> wgpu::TextureFormat {
        match self {
            Output::Picture => OUTPUT_FORMAT,
            Output::RawData => VIEW_DATA_FORMAT,
        }
    }

    fn label(self) -> &'static str {
        match self {
            Output::Picture => "debug display",
            Output::RawData => "debug data",
        }
    }
}

/// The pipelines of one output: the general one and one per view, built when first needed.
struct ViewPipelines {
    output: Output,
    general: wgpu::RenderPipeline,
    /// Indexed by [`DebugView::shader_id`]; None until built. A view whose build failed
    /// stays None and draws with `general`.
    per_view: Vec<Option<wgpu::RenderPipeline>>,
    failed: Vec<bool>,
}

impl ViewPipelines {
    fn pipeline(&self, view: DebugView) -> &wgpu::RenderPipeline {
        self.per_view[view.shader_id() as usize].as_ref().unwrap_or(&self.general)
    }
}

pub struct DebugViewPass {
    device: wgpu::Device,
    layout: wgpu::PipelineLayout,
    module: wgpu::ShaderModule,
    display: ViewPipelines,
    data: ViewPipelines,
    /// The view whose own pipeline [`DebugViewPass::record`] draws with; None: the general one.
    selected: Option<DebugView>,
    /// The picture pipelines a background thread is building
    /// ([`DebugViewPass::build_all_in_background`]), as they come.
    building: Option<mpsc::Receiver<(DebugView, Option<wgpu::RenderPipeline>)>>,
    /// The `volumes` view's shapes (binding 9 of the debug inputs) and what it holds.
    volumes: VolumeShapesBuffer,
}

/// The look volumes' shapes on the GPU, and the shapes they were written from.
struct VolumeShapesBuffer {
    buffer: wgpu::Buffer,
    /// What the buffer holds.
    uploaded: VolumeShapesUniform,
    /// Every shape last set, the ones past [`MAX_VOLUME_SHAPES`] too (not drawn).
    shapes: Vec<VolumeShape>,
    /// More than [`MAX_VOLUME_SHAPES`] shapes were set once already (warned).
    warned_over_cap: bool,
}

impl VolumeShapesBuffer {
    fn new(device: &wgpu::Device) -> VolumeShapesBuffer {
        let uploaded = VolumeShapesUniform::new(&[]);
        let buffer = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("volume shapes"),
            contents: bytemuck::bytes_of(&uploaded),
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
        });
        VolumeShapesBuffer { buffer, uploaded, shapes: Vec::new(), warned_over_cap: false }
    }

    /// Keep `shapes`, and write the block when it differs from the one held (compared by
    /// bytes, so a NaN does not count as a change); whether it did.
    fn set(&mut self, queue: &wgpu::Queue, shapes: &[VolumeShape]) -> bool {
        if shapes == self.shapes.as_slice() {
            return false;
        }
        if shapes.len() > MAX_VOLUME_SHAPES && !self.warned_over_cap {
            self.warned_over_cap = true;
            log::warn!(
                "{} look volumes: the volumes view draws the first {MAX_VOLUME_SHAPES} and leaves out the rest",
                shapes.len()
            );
        }
        self.shapes.clear();
        self.shapes.extend_from_slice(shapes);
        let block = VolumeShapesUniform::new(shapes);
        if bytemuck::bytes_of(&block) == bytemuck::bytes_of(&self.uploaded) {
            return false;
        }
        queue.write_buffer(&self.buffer, 0, bytemuck::bytes_of(&block));
        self.uploaded = block;
        true
    }
}

impl DebugViewPass {
    pub fn new(
        device: &wgpu::Device,
        layouts: &Layouts,
        shadow_read: &wgpu::BindGroupLayout,
    ) -> Result<DebugViewPass, GpuError> {
        let module = shader::module(device, &shader::DEBUG_VIEW)?;
        let layout = Layouts::pipeline_layout(
            device,
            "debug view",
            &[&layouts.frame, &layouts.gbuffer_read, &layouts.debug, shadow_read],
        );
        let general = |output: Output| -> Result<ViewPipelines, GpuError> {
            let what = format!("creating the {} pipeline", output.label());
            let general = capture_errors(device, &what, || build(device, &layout, &module, output, None))?;
            let views = DebugView::ALL.len();
            Ok(ViewPipelines { output, general, per_view: vec![None; views], failed: vec![false; views] })
        };
        let (display, data) = (general(Output::Picture)?, general(Output::RawData)?);
        Ok(DebugViewPass {
            device: device.clone(),
            layout,
            module,
            display,
            data,
            selected: None,
            building: None,
            volumes: VolumeShapesBuffer::new(device),
        })
    }

    /// The shapes the `volumes` view draws from the next frame on (the first
    /// [`MAX_VOLUME_SHAPES`]; more are left out with a warning, once). Uploads only when what
    /// is drawn differs from what the buffer holds; says whether it did.
    pub fn set_volume_shapes(&mut self, queue: &wgpu::Queue, shapes: &[VolumeShape]) -> bool {
        self.volumes.set(queue, shapes)
    }

    /// The shapes last set ([`DebugViewPass::set_volume_shapes`]).
    pub fn volume_shapes(&self) -> &[VolumeShape] {
        &self.volumes.shapes
    }

    /// The uniform block the `volumes` view reads (binding 9 of the debug inputs).
    pub fn volume_shapes_buffer(&self) -> &wgpu::Buffer {
        &self.volumes.buffer
    }

    /// Timestamp label.
    pub const LABEL: &'static str = "debug view";

    /// Draw `view` with its own pipeline for the picture (or, with `raw_data`, the raw
    /// values), building it now if this is its first use; None: with the general pipeline.
    pub fn select(&mut self, view: Option<DebugView>, raw_data: bool) {
        self.receive_built();
        self.selected = view;
        if let Some(view) = view {
            self.build(view, raw_data);
        }
    }

    /// Build `view`'s own pipeline if it is not built yet (or failed to build before).
    fn build(&mut self, view: DebugView, raw_data: bool) {
        let pipelines = if raw_data { &mut self.data } else { &mut self.display };
        let index = view.shader_id() as usize;
        if pipelines.per_view[index].is_some() || pipelines.failed[index] {
            return;
        }
        let output = pipelines.output;
        let what = format!("specialising the {} pipeline for the {view} view", output.label());
        match capture_errors(&self.device, &what, || {
            build(&self.device, &self.layout, &self.module, output, Some(view))
        }) {
            Ok(pipeline) => pipelines.per_view[index] = Some(pipeline),
            // capture_errors has logged it; the general pipeline draws the same pixels.
            Err(_) => pipelines.failed[index] = true,
        }
    }

    /// Build every view's picture pipeline now.
    pub fn build_all(&mut self) {
        for view in DebugView::ALL.into_iter().filter(|v| !v.is_tonemapped()) {
            self.build(view, false);
        }
    }

    /// Build every view's picture pipeline not built yet on a thread of its own (the editor,
    /// as it starts); each is used from the first frame after it is done. A view shown
    /// before its turn is built on the spot, as without this.
    pub fn build_all_in_background(&mut self) {
        let missing: Vec<DebugView> = DebugView::ALL
            .into_iter()
            .filter(|v| !v.is_tonemapped() && self.display.per_view[v.shader_id() as usize].is_none())
            .collect();
        let (device, layout, module) = (self.device.clone(), self.layout.clone(), self.module.clone());
        let (sender, receiver) = mpsc::channel();
        let spawned = std::thread::Builder::new().name("debug view pipelines".into()).spawn(move || {
            for view in missing {
                let what = format!("specialising the debug display pipeline for the {view} view");
                let built =
                    capture_errors(&device, &what, || build(&device, &layout, &module, Output::Picture, Some(view)));
                if sender.send((view, built.ok())).is_err() {
                    return; // The pass is gone.
                }
            }
        });
        match spawned {
            Ok(_) => self.building = Some(receiver),
            Err(e) => log::warn!("cannot start building the debug view pipelines in the background: {e}"),
        }
    }

    /// Take the pipelines the background thread has finished.
    fn receive_built(&mut self) {
        let Some(receiver) = &self.building else {
            return;
        };
        loop {
            match receiver.try_recv() {
                Ok((view, pipeline)) => {
                    let index = view.shader_id() as usize;
                    match pipeline {
                        Some(pipeline) => {
                            self.display.per_view[index].get_or_insert(pipeline);
                        }
                        None => self.display.failed[index] = true,
                    }
                }
                Err(mpsc::TryRecvError::Empty) => return,
                Err(mpsc::TryRecvError::Disconnected) => {
                    self.building = None;
                    return;
                }
            }
        }
    }

    /// The frame's debug view into `target`; with `raw_data`, its raw values (into the
    /// RGBA32F view-data target) instead of a picture.
    pub fn record(&self, ctx: &mut FrameCtx, target: &wgpu::TextureView, raw_data: bool) {
        let timestamps = if raw_data { None } else { ctx.scope(Self::LABEL) };
        let groups = [(1, &ctx.screen.gbuffer), (2, &ctx.screen.debug), (3, ctx.shadow_read)];
        let pipelines = if raw_data { &self.data } else { &self.display };
        let pipeline = self.selected.map_or(&pipelines.general, |view| pipelines.pipeline(view));
        ctx.fullscreen("debug view", pipeline, &groups, &[target], timestamps);
    }
}

/// The debug view pipeline for `output`, with `view` baked in (`DEBUG_VIEW`) or, for None,
/// the general one that reads the view from the frame uniforms.
fn build(
    device: &wgpu::Device,
    layout: &wgpu::PipelineLayout,
    module: &wgpu::ShaderModule,
    output: Output,
    view: Option<DebugView>,
) -> wgpu::RenderPipeline {
    let constants: Vec<(&str, f64)> = view.map(|v| ("DEBUG_VIEW", f64::from(v.shader_id()))).into_iter().collect();
    let label = match view {
        Some(view) => format!("{} ({view})", output.label()),
        None => output.label().to_owned(),
    };
    fullscreen_pipeline_with(
        device,
        &label,
        layout,
        module,
        output.entry(),
        &[Some(output.format().into())],
        &constants,
    )
}
