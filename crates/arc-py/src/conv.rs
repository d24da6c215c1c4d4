//! numpy ↔ Rust adapters shared by every binding.
//!
//! Inputs: [`read_vector`] (one length-n vector; [`read_vector_into`] fills a caller's buffer in
//! place) and [`read_batch`] (an (N, n) batch, one state per row). Each accepts any array-like that numpy turns into a real numeric array (float64,
//! float32, integers, lists) and checks the shape strictly:
//! `ShapeError("q: expected shape (9,), got (3, 3)")`. Strings, booleans, complex and object
//! data are rejected with a `TypeMismatchError` (an `ArcError` and a `TypeError`). A
//! C-contiguous float64 batch is borrowed without a copy; a float64 vector is copied entry by
//! entry into an inline buffer (no heap allocation and no numpy borrow, the cheapest read of the
//! short vectors of single calls); anything else is converted once. Finiteness is checked by
//! [`ensure_finite`] (the core re-checks at its own entry points).
//!
//! Outputs are new C-order float64 arrays: [`vector_out`] (n), [`RowMajor::to_pyarray`] (n × p,
//! written row-major in place, e.g. by the core's row-major regressor), [`matrix_out`] (n × p
//! from a nalgebra matrix), [`batch_vectors_out`] (N × n) and [`batch_matrices_out`]
//! (N × n × p) from row-major buffers. The hot single-state calls (`Robot.inverse_dynamics`,
//! `forward_dynamics`, `regressor`) keep inputs and results in inline buffers ([`Values`] up
//! to [`INLINE_VECTOR`] entries, [`RowMajor`] up to [`INLINE_MATRIX`]; larger ones spill to
//! the heap), so that for small robots numpy's output arrays are their only allocations
//! (docs/urdf.md, "The bindings' per-call cost"). Misaligned float64 arrays (a numpy view at an
//! odd byte offset) are converted, never read in place.

use nalgebra::constraint::{SameNumberOfColumns, SameNumberOfRows, ShapeConstraint};
use nalgebra::{DMatrixViewMut, Dyn};
use numpy::ndarray::{Array2, Array3, ArrayView2};
use numpy::{
    IntoPyArray, PyArray1, PyArray2, PyArray3, PyArrayDescrMethods, PyArrayMethods,
    PyReadonlyArray2, PyUntypedArray, PyUntypedArrayMethods,
};
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use smallvec::SmallVec;

use crate::errors::{ErrorKind, new_err};

/// Vector entries held inline: robots with up to this many coordinates read and stage their
/// vectors without a heap allocation.
const INLINE_VECTOR: usize = 32;

/// Matrix entries held inline by [`RowMajor`] (e.g. a 2-joint arm's 2 × 20 regressor).
const INLINE_MATRIX: usize = 64;

/// The entries of one vector (q, τ, f0, …), inline up to [`INLINE_VECTOR`] entries.
pub type Values = SmallVec<[f64; INLINE_VECTOR]>;

/// A length-n float64 vector read from Python.
///
/// The entries are always copied, into an inline buffer: for the short vectors of single calls
/// this costs less than registering a numpy borrow or allocating a `Vec` (measured with
/// `bench/urdf_callgrind.py`). Batches are borrowed instead. The dynamics calls read with
/// [`read_vector_into`] instead, into their own buffers (no moved buffer, no second type check
/// for [`Vector::source`]); this form serves the callers that want the caller's array back.
pub struct Vector<'py> {
    values: Values,
    source: Option<Bound<'py, PyArray1<f64>>>,
}

impl<'py> Vector<'py> {
    /// The entries, in order.
    #[must_use]
    pub fn as_slice(&self) -> &[f64] {
        &self.values
    }

    /// The caller's array when it already was a C-contiguous float64 array of shape (n,)
    /// (so a validating function can hand it back unchanged, like `numpy.asarray`).
    #[must_use]
    pub fn source(&self) -> Option<&Bound<'py, PyArray1<f64>>> {
        self.source.as_ref()
    }
}

/// A read-only (N, n) float64 batch from Python, row-major (row k = state k).
pub enum Batch<'py> {
    /// Zero-copy view of a C-contiguous float64 ndarray (contiguity checked on construction).
    Borrowed(PyReadonlyArray2<'py, f64>),
    /// A converted row-major copy with `rows` rows.
    Owned {
        /// The entries, row-major, `rows × n`.
        values: Vec<f64>,
        /// The number of rows N.
        rows: usize,
    },
}

impl Batch<'_> {
    /// The number of rows N.
    #[must_use]
    pub fn rows(&self) -> usize {
        match self {
            Self::Borrowed(array) => array.shape()[0],
            Self::Owned { rows, .. } => *rows,
        }
    }

    /// All entries, row-major (N·n values).
    #[must_use]
    pub fn as_slice(&self) -> &[f64] {
        match self {
            // Contiguity was checked on construction.
            Self::Borrowed(array) => array.as_slice().unwrap_or(&[]),
            Self::Owned { values, .. } => values,
        }
    }

    /// The row-major rows, each of length `n`.
    pub fn rows_iter(&self, n: usize) -> impl Iterator<Item = &[f64]> {
        self.as_slice().chunks_exact(n.max(1)).take(self.rows())
    }
}

/// Formats a shape the way Python prints a tuple: `(9,)`, `(3, 3)`, `()`.
#[must_use]
pub fn format_shape(shape: &[usize]) -> String {
    match shape {
        [only] => format!("({only},)"),
        _ => {
            let parts: Vec<String> = shape.iter().map(ToString::to_string).collect();
            format!("({})", parts.join(", "))
        }
    }
}

fn shape_error(py: Python<'_>, name: &str, expected: &str, got: &[usize]) -> PyErr {
    new_err(
        py,
        ErrorKind::Shape,
        format!(
            "{name}: expected shape {expected}, got {}",
            format_shape(got)
        ),
    )
}

/// `numpy.asarray`, looked up once per interpreter.
fn asarray(py: Python<'_>) -> PyResult<&Bound<'_, PyAny>> {
    static ASARRAY: PyOnceLock<Py<PyAny>> = PyOnceLock::new();
    ASARRAY.import(py, "numpy", "asarray")
}

/// Slow path: any array-like → a float64 ndarray with its shape checked by `shape_ok`.
///
/// Accepts real numeric data (numpy kinds `f`, `i`, `u`); rejects booleans, complex, strings,
/// bytes, datetimes and objects with a `TypeMismatchError`. A ragged nested list is a `ShapeError`.
fn convert<'py>(
    name: &str,
    obj: &Bound<'py, PyAny>,
    expected: &str,
    shape_ok: impl Fn(&[usize]) -> bool,
) -> PyResult<Bound<'py, PyUntypedArray>> {
    let py = obj.py();
    let array = match obj.cast::<PyUntypedArray>() {
        Ok(array) => array.clone(),
        Err(_) => {
            let converted = asarray(py)?.call1((obj,)).map_err(|err| {
                if err.is_instance_of::<pyo3::exceptions::PyValueError>(py) {
                    // numpy's "inhomogeneous shape" error for ragged nested sequences.
                    let out = new_err(
                        py,
                        ErrorKind::Shape,
                        format!("{name}: expected shape {expected}, got a ragged sequence"),
                    );
                    out.set_cause(py, Some(err));
                    out
                } else if err.is_instance_of::<pyo3::exceptions::PyTypeError>(py) {
                    let out = new_err(
                        py,
                        ErrorKind::TypeMismatch,
                        format!("{name}: expected a real numeric array, got {err}"),
                    );
                    out.set_cause(py, Some(err));
                    out
                } else {
                    err
                }
            })?;
            converted.cast_into::<PyUntypedArray>()?
        }
    };
    let dtype = array.dtype();
    let kind = dtype.kind();
    if !matches!(kind, b'f' | b'i' | b'u') {
        let dtype_repr = dtype.str()?;
        return Err(new_err(
            py,
            ErrorKind::TypeMismatch,
            format!(
                "{name}: expected a real numeric array (float or integer), got dtype {dtype_repr}"
            ),
        ));
    }
    if !shape_ok(array.shape()) {
        return Err(shape_error(py, name, expected, array.shape()));
    }
    // a misaligned float64 array is copied too: its entries cannot be referenced in place
    if kind == b'f' && dtype.is_equiv_to(&numpy::dtype::<f64>(py)) && array.is_aligned() {
        return Ok(array);
    }
    let float64 = numpy::dtype::<f64>(py);
    Ok(array
        .call_method1("astype", (float64,))?
        .cast_into::<PyUntypedArray>()?)
}

/// Reads a length-`n` float64 vector named `name` from any array-like (see [`read_vector_into`]).
///
/// # Errors
/// As [`read_vector_into`].
pub fn read_vector<'py>(name: &str, obj: &Bound<'py, PyAny>, n: usize) -> PyResult<Vector<'py>> {
    let mut values = Values::new();
    read_vector_into(name, obj, n, &mut values)?;
    let source = obj
        .cast::<PyArray1<f64>>()
        .ok()
        .filter(|array| array.is_c_contiguous() && array.is_aligned())
        .cloned();
    Ok(Vector { values, source })
}

/// Reads a length-`n` float64 vector named `name` from any array-like into `out` (replacing
/// its entries).
///
/// Fast path: an aligned float64 ndarray of shape (n,) (any strides), copied entry by entry:
/// neither a numpy borrow nor a heap buffer. Otherwise the input is converted once (lists,
/// float32, integers, byte-swapped or misaligned arrays).
///
/// # Errors
/// `ShapeError` if the shape is not (n,); `TypeMismatchError` for non-numeric data.
pub fn read_vector_into(
    name: &str,
    obj: &Bound<'_, PyAny>,
    n: usize,
    out: &mut Values,
) -> PyResult<()> {
    out.clear();
    if let Some(array) = obj.cast::<PyArray1<f64>>().ok().filter(|a| a.is_aligned()) {
        if array.len() != n {
            return Err(shape_error(
                obj.py(),
                name,
                &format!("({n},)"),
                array.shape(),
            ));
        }
        out.extend((0..n).map_while(|i| array.get_owned(i)));
        if out.len() == n {
            return Ok(());
        }
        out.clear();
    }
    let array = convert(name, obj, &format!("({n},)"), |shape| shape == [n])?;
    let array = array.cast_into::<PyArray1<f64>>()?;
    out.extend(array.try_readonly()?.as_array().iter().copied());
    Ok(())
}

/// Reads an (N, `n`) float64 batch named `name` (one state per row; N ≥ 0) from any array-like.
///
/// Fast path (no copy): a C-contiguous, aligned float64 ndarray of shape (N, n).
///
/// # Errors
/// `ShapeError` if the array is not 2-D with n columns; `TypeMismatchError` for non-numeric data.
pub fn read_batch<'py>(name: &str, obj: &Bound<'py, PyAny>, n: usize) -> PyResult<Batch<'py>> {
    let expected = format!("(N, {n})");
    if let Some(array) = obj.cast::<PyArray2<f64>>().ok().filter(|a| a.is_aligned()) {
        if array.shape()[1] != n {
            return Err(shape_error(obj.py(), name, &expected, array.shape()));
        }
        let rows = array.shape()[0];
        if array.is_c_contiguous() {
            return Ok(Batch::Borrowed(array.try_readonly()?));
        }
        let values = array.try_readonly()?.as_array().iter().copied().collect();
        return Ok(Batch::Owned { values, rows });
    }
    let array = convert(
        name,
        obj,
        &expected,
        |shape| matches!(shape, [_, cols] if *cols == n),
    )?;
    let array = array.cast_into::<PyArray2<f64>>()?;
    let rows = array.shape()[0];
    let values = array.try_readonly()?.as_array().iter().copied().collect();
    Ok(Batch::Owned { values, rows })
}

/// Checks that every entry is finite.
///
/// # Errors
/// `NonFiniteError("q: entry 2 is not finite (NaN)")` naming the first offending entry.
pub fn ensure_finite(py: Python<'_>, name: &str, values: &[f64]) -> PyResult<()> {
    match values.iter().position(|v| !v.is_finite()) {
        None => Ok(()),
        Some(index) => Err(new_err(
            py,
            ErrorKind::NonFinite,
            format!("{name}: entry {index} is not finite ({})", values[index]),
        )),
    }
}

/// Like [`ensure_finite`] for a row-major batch, naming the row and column.
///
/// # Errors
/// `NonFiniteError("qs: entry (3, 2) is not finite (inf)")`.
pub fn ensure_finite_rows(py: Python<'_>, name: &str, values: &[f64], n: usize) -> PyResult<()> {
    match values.iter().position(|v| !v.is_finite()) {
        None => Ok(()),
        Some(index) => Err(new_err(
            py,
            ErrorKind::NonFinite,
            format!(
                "{name}: entry ({}, {}) is not finite ({})",
                index / n.max(1),
                index % n.max(1),
                values[index]
            ),
        )),
    }
}

/// A new 1-D float64 array holding `values`.
#[must_use]
pub fn vector_out<'py>(py: Python<'py>, values: &[f64]) -> Bound<'py, PyArray1<f64>> {
    PyArray1::from_slice(py, values)
}

/// A matrix held row-major, ready to become a C-order numpy array (inline up to
/// [`INLINE_MATRIX`] entries): written by the core or copied from a nalgebra matrix, so that a
/// binding can release its lock before it builds the array (`Robot` does; `Biped` builds its
/// outputs under its state lock, see biped.rs).
#[derive(Default)]
pub struct RowMajor {
    rows: usize,
    cols: usize,
    values: SmallVec<[f64; INLINE_MATRIX]>,
}

impl RowMajor {
    /// Makes this a zero (rows × cols) matrix, to be written through [`Self::as_mut_slice`]
    /// (in place: the inline buffer is never moved).
    pub fn set_zeros(&mut self, rows: usize, cols: usize) {
        (self.rows, self.cols) = (rows, cols);
        self.values.clear();
        self.values.resize(rows * cols, 0.0);
    }

    /// The entries, row-major: entry (i, j) at i · cols + j.
    pub fn as_mut_slice(&mut self) -> &mut [f64] {
        &mut self.values
    }

    /// Replaces the staged entries by those of a nalgebra matrix (which is column-major).
    pub fn stage<R, C, S>(&mut self, matrix: &nalgebra::Matrix<f64, R, C, S>)
    where
        R: nalgebra::Dim,
        C: nalgebra::Dim,
        S: nalgebra::RawStorage<f64, R, C>,
        ShapeConstraint: SameNumberOfRows<R, Dyn> + SameNumberOfColumns<C, Dyn>,
    {
        let (rows, cols) = matrix.shape();
        self.set_zeros(rows, cols);
        // the row-major entries are the column-major entries of the transpose
        matrix.transpose_to(&mut DMatrixViewMut::from_slice(
            &mut self.values,
            cols,
            rows,
        ));
    }

    /// A new C-order (rows × cols) float64 array of the staged entries.
    ///
    /// # Errors
    /// `ArcError` if the entries do not fill the shape (a bug in the calling binding).
    pub fn to_pyarray<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        ArrayView2::from_shape((self.rows, self.cols), &self.values)
            .map(|view| PyArray2::from_array(py, &view))
            .map_err(|err| layout_error(py, &err))
    }
}

/// A new C-order (rows × cols) float64 array holding a nalgebra matrix (which is column-major).
///
/// # Errors
/// As [`RowMajor::to_pyarray`].
pub fn matrix_out<'py, R, C, S>(
    py: Python<'py>,
    matrix: &nalgebra::Matrix<f64, R, C, S>,
) -> PyResult<Bound<'py, PyArray2<f64>>>
where
    R: nalgebra::Dim,
    C: nalgebra::Dim,
    S: nalgebra::RawStorage<f64, R, C>,
    ShapeConstraint: SameNumberOfRows<R, Dyn> + SameNumberOfColumns<C, Dyn>,
{
    let mut staged = RowMajor::default();
    staged.stage(matrix);
    staged.to_pyarray(py)
}

/// Appends `matrix` to `buffer` in row-major order (the layout [`batch_matrices_out`] expects).
pub fn push_row_major<R, C, S>(buffer: &mut Vec<f64>, matrix: &nalgebra::Matrix<f64, R, C, S>)
where
    R: nalgebra::Dim,
    C: nalgebra::Dim,
    S: nalgebra::RawStorage<f64, R, C>,
{
    buffer.reserve(matrix.len());
    for row in matrix.row_iter() {
        buffer.extend(row.iter());
    }
}

fn layout_error(py: Python<'_>, err: &numpy::ndarray::ShapeError) -> PyErr {
    new_err(
        py,
        ErrorKind::Arc,
        format!("internal output layout error: {err}"),
    )
}

/// A new C-order (rows × n) float64 array from a row-major buffer of `rows · n` values.
///
/// # Errors
/// `ArcError` if the buffer length is not `rows · n` (a bug in the calling binding).
pub fn batch_vectors_out(
    py: Python<'_>,
    rows: usize,
    n: usize,
    values: Vec<f64>,
) -> PyResult<Bound<'_, PyArray2<f64>>> {
    Array2::from_shape_vec((rows, n), values)
        .map(|array| array.into_pyarray(py))
        .map_err(|err| layout_error(py, &err))
}

/// A new C-order (N × n × p) float64 array from a row-major buffer of `N · n · p` values
/// (item k is the k-th n × p block, e.g. filled by [`push_row_major`]).
///
/// # Errors
/// `ArcError` if the buffer length is not `N · n · p` (a bug in the calling binding).
pub fn batch_matrices_out(
    py: Python<'_>,
    shape: (usize, usize, usize),
    values: Vec<f64>,
) -> PyResult<Bound<'_, PyArray3<f64>>> {
    Array3::from_shape_vec(shape, values)
        .map(|array| array.into_pyarray(py))
        .map_err(|err| layout_error(py, &err))
}
