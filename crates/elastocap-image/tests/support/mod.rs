//! Test support: an independent Young–Laplace integrator and a renderer of
//! side-view frames with exact area coverage (no code shared with the
//! crate's edge finder or any fitting solver).
#![allow(dead_code)]

pub mod render;
pub mod young_laplace;
