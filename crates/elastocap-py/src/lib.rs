//! Python bindings of elastocap (`import elastocap`): the library, not the
//! command line. The native module is `elastocap._native`; the package's
//! `__init__.py` re-exports it and adds the pure-Python tables (sweeps,
//! families, `.to_pandas()`). Every Rust error becomes a typed Python
//! exception (`elastocap/_errors.py`); solves release the GIL. The
//! libraries' log records go to Python's `logging` (logger "elastocap").

use pyo3::prelude::*;

mod compare;
mod convert;
mod errors;
mod infer;
mod log_bridge;
mod photo;
mod result;
mod scene;
mod solver;
mod sweep;
mod table;

#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    log_bridge::install();
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    // the float columns of a sweep (names from `Quantity`), for the pure-Python table
    m.add("_SWEEP_FLOATS", elastocap_app::sweep::float_columns())?;
    m.add_class::<scene::PyScene>()?;
    m.add_class::<solver::PySettings>()?;
    m.add_class::<solver::PySolver>()?;
    m.add_class::<result::PyRes>()?;
    m.add_class::<result::PyErrors>()?;
    m.add_class::<compare::PyVerification>()?;
    m.add_function(wrap_pyfunction!(solver::solve, m)?)?;
    m.add_function(wrap_pyfunction!(compare::shoot, m)?)?;
    m.add_function(wrap_pyfunction!(compare::verify, m)?)?;
    m.add_function(wrap_pyfunction!(compare::_family, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::_sweep, m)?)?;
    m.add_function(wrap_pyfunction!(infer::infer, m)?)?;
    m.add_function(wrap_pyfunction!(photo::_fit_image, m)?)?;
    Ok(())
}
