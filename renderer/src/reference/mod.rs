//! CPU reference implementations of the renderer's GPU maths.
//!
//! Each module here is the plain-Rust, single-pixel version of something a WGSL shader
//! computes: [`tonemap`] the tone curves, white balance and grading; [`ssao`] the sample
//! kernel, the occlusion function, the limiter and the bilateral blur weights; [`dof`] the
//! circle of confusion, the levels' blur widths, the four-way blend and the depth-ordering
//! rule; [`environment`] the procedural sky and the GGX-prefiltered environment by
//! quadrature. The GPU tests read float targets back and compare them with these
//! functions, so a module's doc states its formulas precisely and the shader must
//! implement exactly the same steps in the same order.

pub mod dof;
pub mod environment;
pub mod ssao;
pub mod tonemap;
