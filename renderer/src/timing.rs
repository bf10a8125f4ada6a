//! GPU pass timings from timestamp queries: each timed pass (or span of passes) reserves a
//! pair of queries under its label when it is recorded ([`GpuTimer::scope`],
//! [`GpuTimer::span_begin`] / [`GpuTimer::span_end`], reached through
//! [`crate::frame::FrameCtx`]); after the frame the queries are resolved and read back as
//! milliseconds, in recording order. The labels are constants owned by the passes
//! (`SsaoPass::BLUR`, ...), and `lookdev bench`, the editor's panels and the tests read
//! them from there. A no-op when the adapter lacks TIMESTAMP_QUERY.

use std::cell::RefCell;

use crate::gpu::{GpuError, map_buffer};

const MAX_PASSES: u32 = 32;

pub struct GpuTimer {
    query_set: wgpu::QuerySet,
    resolve_buffer: wgpu::Buffer,
    read_buffer: wgpu::Buffer,
    period_ns: f32,
    /// The labels of this frame's timed passes, slot order (interior mutability: passes
    /// reserve slots while recording through a shared frame context).
    labels: RefCell<Vec<&'static str>>,
}

/// One pass's GPU time.
#[derive(Clone, Debug, PartialEq)]
pub struct PassTime {
    pub label: &'static str,
    pub ms: f64,
}

impl GpuTimer {
    /// None when the device was created without TIMESTAMP_QUERY.
    pub fn new(device: &wgpu::Device, queue: &wgpu::Queue) -> Option<GpuTimer> {
        if !device.features().contains(wgpu::Features::TIMESTAMP_QUERY) {
            return None;
        }
        let size = (MAX_PASSES * 2) as u64 * 8;
        Some(GpuTimer {
            query_set: device.create_query_set(&wgpu::QuerySetDescriptor {
                label: Some("pass timestamps"),
                ty: wgpu::QueryType::Timestamp,
                count: MAX_PASSES * 2,
            }),
            resolve_buffer: device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("timestamp resolve"),
                size,
                usage: wgpu::BufferUsages::QUERY_RESOLVE | wgpu::BufferUsages::COPY_SRC,
                mapped_at_creation: false,
            }),
            read_buffer: device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("timestamp read"),
                size,
                usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
                mapped_at_creation: false,
            }),
            period_ns: queue.get_timestamp_period(),
            labels: RefCell::new(Vec::new()),
        })
    }

    pub fn begin_frame(&self) {
        self.labels.borrow_mut().clear();
    }

    /// Reserve the next pair of queries for `label`; None when all are taken.
    fn reserve(&self, label: &'static str) -> Option<u32> {
        let mut labels = self.labels.borrow_mut();
        if labels.len() as u32 >= MAX_PASSES {
            return None;
        }
        labels.push(label);
        Some(labels.len() as u32 - 1)
    }

    fn writes(&self, begin: Option<u32>, end: Option<u32>) -> Option<wgpu::RenderPassTimestampWrites<'_>> {
        Some(wgpu::RenderPassTimestampWrites {
            query_set: &self.query_set,
            beginning_of_pass_write_index: begin,
            end_of_pass_write_index: end,
        })
    }

    /// Time one whole render pass as `label`.
    pub fn scope(&self, label: &'static str) -> Option<wgpu::RenderPassTimestampWrites<'_>> {
        let slot = self.reserve(label)?;
        self.writes(Some(slot * 2), Some(slot * 2 + 1))
    }

    /// Time one whole compute pass as `label`.
    pub fn compute_scope(&self, label: &'static str) -> Option<wgpu::ComputePassTimestampWrites<'_>> {
        let slot = self.reserve(label)?;
        Some(wgpu::ComputePassTimestampWrites {
            query_set: &self.query_set,
            beginning_of_pass_write_index: Some(slot * 2),
            end_of_pass_write_index: Some(slot * 2 + 1),
        })
    }

    /// The start of a span of passes timed together as `label`, ended by
    /// [`GpuTimer::span_end`] on a later pass.
    pub fn span_begin(&self, label: &'static str) -> Option<wgpu::RenderPassTimestampWrites<'_>> {
        let slot = self.reserve(label)?;
        self.writes(Some(slot * 2), None)
    }

    /// The end of the span `label` begun by [`GpuTimer::span_begin`] this frame.
    pub fn span_end(&self, label: &'static str) -> Option<wgpu::RenderPassTimestampWrites<'_>> {
        let slot = self.labels.borrow().iter().rposition(|l| *l == label)? as u32;
        self.writes(None, Some(slot * 2 + 1))
    }

    /// Resolve this frame's queries; call after the last pass.
    pub fn resolve(&self, encoder: &mut wgpu::CommandEncoder) {
        let count = self.labels.borrow().len() as u32 * 2;
        if count == 0 {
            return;
        }
        encoder.resolve_query_set(&self.query_set, 0..count, &self.resolve_buffer, 0);
        encoder.copy_buffer_to_buffer(&self.resolve_buffer, 0, &self.read_buffer, 0, count as u64 * 8);
    }

    /// Wait for the frame and read its pass times.
    pub fn read(&self, device: &wgpu::Device) -> Result<Vec<PassTime>, GpuError> {
        let labels = self.labels.borrow();
        if labels.is_empty() {
            return Ok(Vec::new());
        }
        let bytes = map_buffer(device, &self.read_buffer)?;
        let ticks: &[u64] = bytemuck::cast_slice(&bytes);
        Ok(labels
            .iter()
            .enumerate()
            .map(|(i, label)| {
                let (start, end) = (ticks[i * 2], ticks[i * 2 + 1]);
                PassTime { label, ms: end.saturating_sub(start) as f64 * self.period_ns as f64 * 1e-6 }
            })
            .collect())
    }
}
