//! One Python exception class per error type of the toolkit, all subclasses of `vs.VsError`,
//! raised with the Rust error's message. A wrapper variant that only carries an error of a
//! lower layer (`SimError::Design`, `ControlError::Plant`, …, all `#[error(transparent)]`)
//! is unwrapped, so the class names the layer the refusal comes from. The exception's `kind`
//! attribute holds the variant's name (`"Uncontrollable"`, `"InvalidParameter"`, …).

use pyo3::prelude::*;
use vs_cli::CliError;
use vs_cli::error::LibraryError;
use vs_control::ControlError;
use vs_design::DesignError;
use vs_plant::PlantError;
use vs_sim::SimError;

/// The classes, named as in Python (apart from the Rust error types they stand for).
mod classes {
    use pyo3::create_exception;
    use pyo3::exceptions::PyException;

    create_exception!(
        vs,
        VsError,
        PyException,
        "Base class of every error raised by vs."
    );
    create_exception!(
        vs,
        DesignError,
        VsError,
        "A refusal of the design layer (vs-design's DesignError): shapes, non-finite entries, \
         uncontrollable pairs, inaccurate placements, singular CB, …"
    );
    create_exception!(
        vs,
        PlantError,
        VsError,
        "A refusal of the plant layer (vs-plant's PlantError): element parameters, initial \
         outputs outside a loop, amplitudes out of range, …"
    );
    create_exception!(
        vs,
        ControlError,
        VsError,
        "A refusal of the control layer (vs-control's ControlError): controller parameters, \
         surfaces singular for the plant, gain limits, …"
    );
    create_exception!(
        vs,
        SimError,
        VsError,
        "A refusal of the simulator (vs-sim's SimError): steps, horizons, non-finite states, \
         campaign settings, …"
    );
    create_exception!(
        vs,
        DescriptionError,
        VsError,
        "A loop or campaign document refused, or a shard file that cannot be read, written or \
         merged (vs-cli's CliError); the message names the key path and the value."
    );
}

/// Registers the exception classes under their Python names.
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("VsError", py.get_type::<classes::VsError>())?;
    m.add("DesignError", py.get_type::<classes::DesignError>())?;
    m.add("PlantError", py.get_type::<classes::PlantError>())?;
    m.add("ControlError", py.get_type::<classes::ControlError>())?;
    m.add("SimError", py.get_type::<classes::SimError>())?;
    m.add(
        "DescriptionError",
        py.get_type::<classes::DescriptionError>(),
    )?;
    Ok(())
}

/// The variant's name: the `Debug` form up to its fields.
fn variant_name(debug: &str) -> &str {
    let end = debug
        .find(|c: char| !(c.is_alphanumeric() || c == '_'))
        .unwrap_or(debug.len());
    debug.get(..end).unwrap_or(debug)
}

/// The exception `E(message)` with its `kind` attribute.
fn raise<E: pyo3::PyTypeInfo>(message: String, debug: &str) -> PyErr {
    let err = PyErr::new::<E, _>(message);
    let kind = variant_name(debug).to_owned();
    Python::attach(|py| {
        // Setting an attribute on a fresh exception instance cannot fail but for memory
        // exhaustion, when the exception without `kind` is still the right one to raise.
        let _ = err.value(py).setattr("kind", kind);
    });
    err
}

/// A [`DesignError`] as `vs.DesignError`.
pub(crate) fn design(e: DesignError) -> PyErr {
    raise::<classes::DesignError>(e.to_string(), &format!("{e:?}"))
}

/// A [`PlantError`] as `vs.PlantError`, or the design error it carries.
pub(crate) fn plant(e: PlantError) -> PyErr {
    match e {
        PlantError::Design(inner) => design(inner),
        other => raise::<classes::PlantError>(other.to_string(), &format!("{other:?}")),
    }
}

/// A [`ControlError`] as `vs.ControlError`, or the lower-layer error it carries.
pub(crate) fn control(e: ControlError) -> PyErr {
    match e {
        ControlError::Design(inner) => design(inner),
        ControlError::Plant(inner) => plant(inner),
        other => raise::<classes::ControlError>(other.to_string(), &format!("{other:?}")),
    }
}

/// A [`SimError`] as `vs.SimError`, or the lower-layer error it carries.
pub(crate) fn sim(e: SimError) -> PyErr {
    match e {
        SimError::Design(inner) => design(inner),
        SimError::Plant(inner) => plant(inner),
        SimError::Control(inner) => control(inner),
        other => raise::<classes::SimError>(other.to_string(), &format!("{other:?}")),
    }
}

/// A [`CliError`] as `vs.DescriptionError`; a value of a description that the library refused
/// (or a computation on it that failed) raises the library's class instead (`vs.ControlError`
/// for a controller the control layer refuses, …), with the description's message, which
/// names the key, and the library's variant as `kind`.
pub(crate) fn cli(e: CliError) -> PyErr {
    let message = e.to_string();
    match e {
        CliError::Invalid {
            source: Some(library),
            ..
        }
        | CliError::Computation {
            source: Some(library),
            ..
        } => match (*library).innermost() {
            LibraryError::Design(inner) => {
                raise::<classes::DesignError>(message, &format!("{inner:?}"))
            }
            LibraryError::Plant(inner) => {
                raise::<classes::PlantError>(message, &format!("{inner:?}"))
            }
            LibraryError::Control(inner) => {
                raise::<classes::ControlError>(message, &format!("{inner:?}"))
            }
            LibraryError::Sim(inner) => raise::<classes::SimError>(message, &format!("{inner:?}")),
            other => raise::<classes::DescriptionError>(message, &format!("{other:?}")),
        },
        other => raise::<classes::DescriptionError>(message, &format!("{other:?}")),
    }
}
