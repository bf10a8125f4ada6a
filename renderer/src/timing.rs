//! GPU pass timings from timestamp queries: each pass asks for a pair of queries (start and
//! end of the pass), the queries are resolved after the frame and read back as milliseconds.
//! Used by `lookdev bench` and the editor's timing readout; a no-op when the adapter lacks
//! TIMESTAMP_QUERY.

use crate::gpu::{GpuError, map_buffer};

const MAX_PASSES: u32 = 32;

pub struct GpuTimer {
    query_set: wgpu::QuerySet,
    resolve_buffer: wgpu::Buffer,
    read_buffer: wgpu::Buffer,
    period_ns: f32,
    labels: Vec<&'static str>,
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
            labels: Vec::new(),
        })
    }

    pub fn begin_frame(&mut self) {
        self.labels.clear();
    }

    /// Reserve the queries for one pass; returns its slot.
    pub fn slot(&mut self, label: &'static str) -> Option<u32> {
        if self.labels.len() as u32 >= MAX_PASSES {
            return None;
        }
        self.labels.push(label);
        Some(self.labels.len() as u32 - 1)
    }

    pub fn writes(&self, slot: Option<u32>) -> Option<wgpu::RenderPassTimestampWrites<'_>> {
        slot.map(|s| wgpu::RenderPassTimestampWrites {
            query_set: &self.query_set,
            beginning_of_pass_write_index: Some(s * 2),
            end_of_pass_write_index: Some(s * 2 + 1),
        })
    }

    /// Only the start of a span that ends in a later pass ([`GpuTimer::writes_end`]).
    pub fn writes_begin(&self, slot: Option<u32>) -> Option<wgpu::RenderPassTimestampWrites<'_>> {
        slot.map(|s| wgpu::RenderPassTimestampWrites {
            query_set: &self.query_set,
            beginning_of_pass_write_index: Some(s * 2),
            end_of_pass_write_index: None,
        })
    }

    /// Only the end of a span begun by [`GpuTimer::writes_begin`].
    pub fn writes_end(&self, slot: Option<u32>) -> Option<wgpu::RenderPassTimestampWrites<'_>> {
        slot.map(|s| wgpu::RenderPassTimestampWrites {
            query_set: &self.query_set,
            beginning_of_pass_write_index: None,
            end_of_pass_write_index: Some(s * 2 + 1),
        })
    }

    /// Resolve this frame's queries; call after the last pass.
    pub fn resolve(&self, encoder: &mut wgpu::CommandEncoder) {
        let count = self.labels.len() as u32 * 2;
        if count == 0 {
            return;
        }
        encoder.resolve_query_set(&self.query_set, 0..count, &self.resolve_buffer, 0);
        encoder.copy_buffer_to_buffer(&self.resolve_buffer, 0, &self.read_buffer, 0, count as u64 * 8);
    }

    /// Wait for the frame and read its pass times.
    pub fn read(&self, device: &wgpu::Device) -> Result<Vec<PassTime>, GpuError> {
        if self.labels.is_empty() {
            return Ok(Vec::new());
        }
        let bytes = map_buffer(device, &self.read_buffer)?;
        let ticks: &[u64] = bytemuck::cast_slice(&bytes);
        Ok(self
            .labels
            .iter()
            .enumerate()
            .map(|(i, label)| {
                let (start, end) = (ticks[i * 2], ticks[i * 2 + 1]);
                PassTime { label, ms: end.saturating_sub(start) as f64 * self.period_ns as f64 * 1e-6 }
            })
            .collect())
    }
}
