//! The library's errors as the exceptions of the `structura` package
//! (defined there, in Python, so that `ParamsError` can also be a
//! `ValueError`), with the CLI's messages (`format!("{e}")`).

use pyo3::PyErr;
use structura::Error;
use structura::selection::SelectionError;

pyo3::import_exception!(structura, StructuraError);
pyo3::import_exception!(structura, InputError);
pyo3::import_exception!(structura, ParamsError);
pyo3::import_exception!(structura, NoModelError);
pyo3::import_exception!(structura, TimeLimitError);

/// The exception for an error of [`structura::pipeline::simplify::simplify`], by
/// `structura simplify`'s exit codes (and `structura batch`'s failure
/// kinds, [`structura::tools::batch::Failure::of`]): a solver time-out or the
/// run's time limit is `TimeLimitError` (exit 5), no model `NoModelError`
/// (exit 4), bad parameters `ParamsError` and an input with no usable
/// structure `InputError` (exit 3), anything else `StructuraError` (exit 1).
pub fn raise(e: Error) -> PyErr {
    let message = e.to_string();
    match e {
        Error::NoModel(m) if matches!(m.cause, SelectionError::TimeOut { .. }) => {
            TimeLimitError::new_err(message)
        }
        Error::TimeLimit(_) => TimeLimitError::new_err(message),
        Error::NoModel(_) => NoModelError::new_err(message),
        Error::Params(_) => ParamsError::new_err(message),
        Error::Read(_) | Error::Structure(_) => InputError::new_err(message),
        _ => StructuraError::new_err(message),
    }
}
