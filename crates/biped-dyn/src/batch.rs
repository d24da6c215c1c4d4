//! Batched dynamics over N states in parallel (rayon), for sweeps and for the Python batch
//! calls that release the GIL. Inputs are row-major (N, 9) slices, one state per row; outputs
//! are row-major too: (N, 9), (N, 9, 9), (N, 9, 3) or (N, 3), C order as numpy lays them out.
//! Each worker thread owns a clone of the biped (its own workspace); nothing is shared.

use nalgebra::{DMatrix, DVector};
use rayon::prelude::*;
use thiserror::Error;

use crate::{Biped, NDOF, NPARAMS};
use arc_core::DynamicsError;

/// A batch failed at one row (the first failing row in index order is reported).
#[derive(Debug, Clone, PartialEq, Error)]
#[error("row {row}: {source}")]
pub struct BatchError {
    /// The failing state's row index.
    pub row: usize,
    /// What went wrong there.
    #[source]
    pub source: DynamicsError,
}

/// Per-thread scratch: a biped clone and matrix buffers.
struct Scratch {
    biped: Biped,
    matrix: DMatrix<f64>,
    y: DMatrix<f64>,
    f0: DVector<f64>,
}

fn check_rows(
    what: &'static str,
    data: &[f64],
    rows: usize,
    width: usize,
) -> Result<(), BatchError> {
    if data.len() == rows * width {
        Ok(())
    } else {
        Err(BatchError {
            row: 0,
            source: DynamicsError::DimensionMismatch {
                what,
                expected: format!("{rows}x{width}"),
                got: format!("{} values", data.len()),
            },
        })
    }
}

/// Runs `op` on every row: `inputs` are K arrays of N × 9 values, `out` is N × `out_width`.
fn run<const K: usize>(
    biped: &Biped,
    names: [&'static str; K],
    inputs: [&[f64]; K],
    out: &mut [f64],
    out_width: usize,
    op: impl Fn(&mut Scratch, [&[f64]; K], &mut [f64]) -> Result<(), DynamicsError> + Sync,
) -> Result<(), BatchError> {
    if out_width == 0 || out.len() % out_width != 0 {
        return Err(BatchError {
            row: 0,
            source: DynamicsError::DimensionMismatch {
                what: "batch output",
                expected: format!("a multiple of {out_width}"),
                got: out.len().to_string(),
            },
        });
    }
    let rows = out.len() / out_width;
    for (name, data) in names.iter().zip(&inputs) {
        check_rows(name, data, rows, NDOF)?;
    }
    let init = || Scratch {
        biped: biped.clone(),
        matrix: DMatrix::zeros(NDOF, NDOF),
        y: DMatrix::zeros(NDOF, NPARAMS),
        f0: DVector::zeros(NDOF),
    };
    let result = out.par_chunks_mut(out_width).enumerate().try_for_each_init(
        init,
        |scratch, (row, chunk)| {
            let row_inputs = inputs.map(|data| &data[row * NDOF..(row + 1) * NDOF]);
            op(scratch, row_inputs, chunk).map_err(|source| (row, source))
        },
    );
    result.map_err(|(row, source)| BatchError { row, source })
}

/// Copies a column-major matrix into a row-major chunk.
fn write_row_major(m: &DMatrix<f64>, out: &mut [f64]) {
    let cols = m.ncols();
    for i in 0..m.nrows() {
        for j in 0..cols {
            out[i * cols + j] = m[(i, j)];
        }
    }
}

/// M(q) for N states: q (N × 9) → out (N × 9 × 9).
///
/// # Errors
/// [`BatchError`] naming the first bad row.
pub fn mass_matrix_batch(biped: &Biped, q: &[f64], out: &mut [f64]) -> Result<(), BatchError> {
    run(biped, ["q"], [q], out, NDOF * NDOF, |s, [q], o| {
        s.biped.mass_matrix_into(q, &mut s.matrix)?;
        write_row_major(&s.matrix, o);
        Ok(())
    })
}

/// C(q, q̇) for N states → out (N × 9 × 9).
///
/// # Errors
/// [`BatchError`] naming the first bad row.
pub fn coriolis_matrix_batch(
    biped: &Biped,
    q: &[f64],
    qd: &[f64],
    out: &mut [f64],
) -> Result<(), BatchError> {
    run(
        biped,
        ["q", "qd"],
        [q, qd],
        out,
        NDOF * NDOF,
        |s, [q, qd], o| {
            s.biped.coriolis_matrix_into(q, qd, &mut s.matrix)?;
            write_row_major(&s.matrix, o);
            Ok(())
        },
    )
}

/// G(q) for N states → out (N × 9).
///
/// # Errors
/// [`BatchError`] naming the first bad row.
pub fn gravity_batch(biped: &Biped, q: &[f64], out: &mut [f64]) -> Result<(), BatchError> {
    run(biped, ["q"], [q], out, NDOF, |s, [q], o| {
        s.biped.gravity_into(q, o)
    })
}

/// τ = M q̈ + C q̇ + G for N states → out (N × 9).
///
/// # Errors
/// [`BatchError`] naming the first bad row.
pub fn inverse_dynamics_batch(
    biped: &Biped,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
    out: &mut [f64],
) -> Result<(), BatchError> {
    run(
        biped,
        ["q", "qd", "qdd"],
        [q, qd, qdd],
        out,
        NDOF,
        |s, [q, qd, qdd], o| s.biped.inverse_dynamics_into(q, qd, qdd, o),
    )
}

/// q̈ = M⁻¹(τ − C q̇ − G) for N states → out (N × 9).
///
/// # Errors
/// [`BatchError`] naming the first bad row.
pub fn forward_dynamics_batch(
    biped: &Biped,
    q: &[f64],
    qd: &[f64],
    tau: &[f64],
    out: &mut [f64],
) -> Result<(), BatchError> {
    run(
        biped,
        ["q", "qd", "tau"],
        [q, qd, tau],
        out,
        NDOF,
        |s, [q, qd, tau], o| s.biped.forward_dynamics_into(q, qd, tau, o),
    )
}

/// (Y, f0) for N states → `y_out` (N × 9 × 3) and `f0_out` (N × 9), as
/// [`Biped::regressor_into`] (f0 ≡ 0 for this robot: every inertial term is in β).
///
/// # Errors
/// [`BatchError`] naming the first bad row, or a `y_out` / `f0_out` length that does not
/// match the rows.
pub fn regressor_batch(
    biped: &Biped,
    q: &[f64],
    qd: &[f64],
    qd_r: &[f64],
    qdd_r: &[f64],
    y_out: &mut [f64],
    f0_out: &mut [f64],
) -> Result<(), BatchError> {
    const Y_WIDTH: usize = NDOF * NPARAMS;
    let rows = f0_out.len() / NDOF;
    check_rows("f0 output", f0_out, rows, NDOF)?;
    check_rows("Y output", y_out, rows, Y_WIDTH)?;
    let mut packed = vec![0.0; rows * (Y_WIDTH + NDOF)];
    run(
        biped,
        ["q", "qd", "qd_r", "qdd_r"],
        [q, qd, qd_r, qdd_r],
        &mut packed,
        Y_WIDTH + NDOF,
        |s, [q, qd, qdr, qddr], o| {
            s.biped
                .regressor_into(q, qd, qdr, qddr, &mut s.y, &mut s.f0)?;
            let (y, f0) = o.split_at_mut(Y_WIDTH);
            write_row_major(&s.y, y);
            f0.copy_from_slice(s.f0.as_slice());
            Ok(())
        },
    )?;
    for (row, chunk) in packed.chunks_exact(Y_WIDTH + NDOF).enumerate() {
        y_out[row * Y_WIDTH..(row + 1) * Y_WIDTH].copy_from_slice(&chunk[..Y_WIDTH]);
        f0_out[row * NDOF..(row + 1) * NDOF].copy_from_slice(&chunk[Y_WIDTH..]);
    }
    Ok(())
}

/// Swing foot position (world, m) for N states → out (N × 3).
///
/// # Errors
/// [`BatchError`] naming the first bad row.
pub fn swing_foot_position_batch(
    biped: &Biped,
    q: &[f64],
    out: &mut [f64],
) -> Result<(), BatchError> {
    run(biped, ["q"], [q], out, 3, |s, [q], o| {
        let p = s.biped.swing_foot_position(q)?;
        o.copy_from_slice(p.as_slice());
        Ok(())
    })
}
