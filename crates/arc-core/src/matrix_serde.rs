//! Serde forms of nalgebra's dynamic matrices and vectors as plain nested lists (row-major),
//! the form a TOML file or a Python dict holds: `#[serde(with = "matrix_serde::rows")]` on a
//! `DMatrix<f64>` field, `#[serde(with = "matrix_serde::vector")]` on a `DVector<f64>`.
//!
//! Sizes are not known here (n and p belong to the model that uses the gains); they are
//! checked when the gains are validated. A number written for a whole matrix (s meaning s·I)
//! is expanded by the reader of a setup, which knows the size from the default it overrides.

/// `DMatrix<f64>` ↔ a list of rows (every row the same length).
pub mod rows {
    use nalgebra::DMatrix;
    use serde::de::Error as _;
    use serde::{Deserialize, Deserializer, Serialize, Serializer};

    /// Serializes as a list of rows.
    ///
    /// # Errors
    /// The serializer's.
    pub fn serialize<S: Serializer>(m: &DMatrix<f64>, s: S) -> Result<S::Ok, S::Error> {
        let rows: Vec<Vec<f64>> = m.row_iter().map(|r| r.iter().copied().collect()).collect();
        rows.serialize(s)
    }

    /// Deserializes a list of rows of equal length.
    ///
    /// # Errors
    /// Not a list of lists of numbers, or rows of different lengths.
    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<DMatrix<f64>, D::Error> {
        let rows = Vec::<Vec<f64>>::deserialize(d)?;
        let ncols = rows.first().map_or(0, Vec::len);
        if let Some((i, row)) = rows.iter().enumerate().find(|(_, r)| r.len() != ncols) {
            return Err(D::Error::custom(format!(
                "expected rows of equal length, row 0 has {ncols} entries and row {i} has {}",
                row.len()
            )));
        }
        Ok(DMatrix::from_fn(rows.len(), ncols, |i, j| rows[i][j]))
    }
}

/// `DVector<f64>` ↔ a list of numbers.
pub mod vector {
    use nalgebra::DVector;
    use serde::{Deserialize, Deserializer, Serializer};

    /// Serializes as a list.
    ///
    /// # Errors
    /// The serializer's.
    pub fn serialize<S: Serializer>(v: &DVector<f64>, s: S) -> Result<S::Ok, S::Error> {
        s.collect_seq(v.iter())
    }

    /// Deserializes a list of numbers.
    ///
    /// # Errors
    /// Not a list of numbers.
    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<DVector<f64>, D::Error> {
        Ok(DVector::from_vec(Vec::<f64>::deserialize(d)?))
    }
}
