//! The discretization's building blocks, public for tests, benchmarks and
//! readers, not a stable API (the solver is): the mesh and its unknowns,
//! the energy terms of H_T, the sparse assembly, the factorization with
//! inertia, and the initial guess.

pub mod assembly;
pub mod energy;
pub mod initial_guess;
pub mod linear;
pub mod mesh;
