//! CPU reference implementations of the renderer's GPU maths.
//!
//! Each module here is the plain-Rust, single-pixel version of something a WGSL shader
//! computes (tone curves and grading now; circle of confusion, the SSAO occlusion
//! function and the bilateral weights later). The GPU tests read float targets back and
//! compare them with these functions, so a module's doc states its formulas precisely
//! and the shader must implement exactly the same steps in the same order.

pub mod dof;
pub mod ssao;
pub mod tonemap;
