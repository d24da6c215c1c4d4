//! The dynamics of N states in one call, one workspace reused across rows: inputs and outputs
//! are row-major (row r of an (N, n) input is state r; an (N, a, b) output holds row r's a × b
//! matrix in C order). Sequential; the caller may run it with the interpreter lock released.
//! The regressor's batch is [`crate::urdf::SelectedRegressor::regressor_batch`].

use nalgebra::DMatrix;

use super::{
    coriolis_matrix_into, forward_dynamics_into, gravity_into, mass_matrix_into, rnea_into,
};
use crate::{DynamicsError, Model, Workspace};

/// Checks that every input holds `rows` rows of `n` and the output `rows · per_row` values.
fn check_rows(
    n: usize,
    inputs: &[(&'static str, &[f64])],
    output: usize,
    per_row: usize,
) -> Result<usize, DynamicsError> {
    let rows = inputs.first().map_or(0, |(_, v)| v.len() / n.max(1));
    for (what, values) in inputs {
        if values.len() != rows * n {
            return Err(DynamicsError::DimensionMismatch {
                what,
                expected: format!("{rows}x{n}"),
                got: format!("{} values", values.len()),
            });
        }
    }
    if output != rows * per_row {
        return Err(DynamicsError::DimensionMismatch {
            what: "batch output",
            expected: format!("{} values", rows * per_row),
            got: format!("{output} values"),
        });
    }
    Ok(rows)
}

/// Copies a column-major n_r × n_c matrix into `out` row-major.
fn write_row_major(m: &DMatrix<f64>, out: &mut [f64]) {
    let ncols = m.ncols();
    for (r, row) in out.chunks_exact_mut(ncols).enumerate() {
        for (c, v) in row.iter_mut().enumerate() {
            *v = m[(r, c)];
        }
    }
}

/// M(q) for each row of `q` (N × n) into `out` (N × n × n).
///
/// # Errors
/// Bad shapes or non-finite inputs (the row is named by the core's error).
pub fn mass_matrix_batch(
    model: &Model,
    ws: &mut Workspace,
    q: &[f64],
    out: &mut [f64],
) -> Result<(), DynamicsError> {
    let n = model.ndof();
    check_rows(n, &[("q", q)], out.len(), n * n)?;
    let mut m = DMatrix::zeros(n, n);
    for (qi, o) in q.chunks_exact(n).zip(out.chunks_exact_mut(n * n)) {
        mass_matrix_into(model, ws, qi, &mut m)?;
        write_row_major(&m, o);
    }
    Ok(())
}

/// C(q, q̇) for each row into `out` (N × n × n).
///
/// # Errors
/// Bad shapes or non-finite inputs.
pub fn coriolis_matrix_batch(
    model: &Model,
    ws: &mut Workspace,
    q: &[f64],
    qd: &[f64],
    out: &mut [f64],
) -> Result<(), DynamicsError> {
    let n = model.ndof();
    check_rows(n, &[("q", q), ("qd", qd)], out.len(), n * n)?;
    let mut c = DMatrix::zeros(n, n);
    for ((qi, qdi), o) in q
        .chunks_exact(n)
        .zip(qd.chunks_exact(n))
        .zip(out.chunks_exact_mut(n * n))
    {
        coriolis_matrix_into(model, ws, qi, qdi, &mut c)?;
        write_row_major(&c, o);
    }
    Ok(())
}

/// G(q) for each row into `out` (N × n).
///
/// # Errors
/// Bad shapes or non-finite inputs.
pub fn gravity_batch(
    model: &Model,
    ws: &mut Workspace,
    q: &[f64],
    out: &mut [f64],
) -> Result<(), DynamicsError> {
    let n = model.ndof();
    check_rows(n, &[("q", q)], out.len(), n)?;
    for (qi, o) in q.chunks_exact(n).zip(out.chunks_exact_mut(n)) {
        gravity_into(model, ws, qi, o)?;
    }
    Ok(())
}

/// τ = M q̈ + C q̇ + G for each row into `out` (N × n).
///
/// # Errors
/// Bad shapes or non-finite inputs.
pub fn inverse_dynamics_batch(
    model: &Model,
    ws: &mut Workspace,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
    out: &mut [f64],
) -> Result<(), DynamicsError> {
    let n = model.ndof();
    check_rows(n, &[("q", q), ("qd", qd), ("qdd", qdd)], out.len(), n)?;
    for (((qi, qdi), qddi), o) in q
        .chunks_exact(n)
        .zip(qd.chunks_exact(n))
        .zip(qdd.chunks_exact(n))
        .zip(out.chunks_exact_mut(n))
    {
        rnea_into(model, ws, qi, qdi, qddi, o)?;
    }
    Ok(())
}

/// q̈ = M⁻¹ (τ − C q̇ − G) for each row into `out` (N × n).
///
/// # Errors
/// Bad shapes, non-finite inputs, a singular M.
pub fn forward_dynamics_batch(
    model: &Model,
    ws: &mut Workspace,
    q: &[f64],
    qd: &[f64],
    tau: &[f64],
    out: &mut [f64],
) -> Result<(), DynamicsError> {
    let n = model.ndof();
    check_rows(n, &[("q", q), ("qd", qd), ("tau", tau)], out.len(), n)?;
    for (((qi, qdi), ti), o) in q
        .chunks_exact(n)
        .zip(qd.chunks_exact(n))
        .zip(tau.chunks_exact(n))
        .zip(out.chunks_exact_mut(n))
    {
        forward_dynamics_into(model, ws, qi, qdi, ti, o)?;
    }
    Ok(())
}
