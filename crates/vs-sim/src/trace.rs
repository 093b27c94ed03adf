//! Columnar traces of a run: named columns of equal length, pre-allocated for the horizon,
//! filled row by row with decimation by the closed loop, read back by name for the metrics,
//! and written as CSV (a header of names, then one line per recorded instant).

use std::io::Write;

use crate::SimError;

/// Named columns of `f64` of equal length.
#[derive(Debug, Clone, PartialEq)]
pub struct Trace {
    names: Vec<String>,
    columns: Vec<Vec<f64>>,
}

impl Trace {
    /// An empty trace with the given column names and room for `rows` rows in each.
    pub fn with_capacity(names: Vec<String>, rows: usize) -> Self {
        let columns = names.iter().map(|_| Vec::with_capacity(rows)).collect();
        Self { names, columns }
    }

    /// The column names, in order.
    pub fn names(&self) -> &[String] {
        &self.names
    }

    /// The number of recorded rows.
    pub fn len(&self) -> usize {
        self.columns.first().map_or(0, Vec::len)
    }

    /// Whether no row is recorded.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Appends one row (one value per column, in order). Allocates nothing while the
    /// pre-allocated capacity lasts.
    ///
    /// # Errors
    /// [`SimError::LengthMismatch`] when `row` does not have one value per column.
    pub fn push_row(&mut self, row: &[f64]) -> Result<(), SimError> {
        if row.len() != self.columns.len() {
            return Err(SimError::LengthMismatch {
                what: "trace row",
                expected: self.columns.len(),
                found: row.len(),
            });
        }
        for (column, &value) in self.columns.iter_mut().zip(row) {
            column.push(value);
        }
        Ok(())
    }

    /// The column called `name`.
    ///
    /// # Errors
    /// [`SimError::UnknownColumn`] when there is none, with the names that exist.
    pub fn column(&self, name: &str) -> Result<&[f64], SimError> {
        self.names
            .iter()
            .zip(&self.columns)
            .find(|(n, _)| *n == name)
            .map(|(_, column)| column.as_slice())
            .ok_or_else(|| SimError::UnknownColumn {
                name: name.to_owned(),
                available: self.names.clone(),
            })
    }

    /// The columns, in the order of [`Trace::names`].
    pub fn columns(&self) -> &[Vec<f64>] {
        &self.columns
    }

    /// A trace from named columns of equal length.
    ///
    /// # Errors
    /// [`SimError::LengthMismatch`] when the numbers of names and columns differ, or a column
    /// is not as long as the first.
    pub fn from_columns(names: Vec<String>, columns: Vec<Vec<f64>>) -> Result<Self, SimError> {
        if names.len() != columns.len() {
            return Err(SimError::LengthMismatch {
                what: "trace columns (one per name)",
                expected: names.len(),
                found: columns.len(),
            });
        }
        let rows = columns.first().map_or(0, Vec::len);
        if let Some(column) = columns.iter().find(|column| column.len() != rows) {
            return Err(SimError::LengthMismatch {
                what: "trace column rows",
                expected: rows,
                found: column.len(),
            });
        }
        Ok(Self { names, columns })
    }

    /// Writes the trace as CSV: a header line of column names, then one line per row with
    /// every value in Rust's shortest round-trip form (so parsing gives the same `f64`).
    ///
    /// # Errors
    /// [`SimError::Io`] when the writer fails.
    pub fn write_csv(&self, out: &mut impl Write) -> Result<(), SimError> {
        writeln!(out, "{}", self.names.join(","))?;
        for row in 0..self.len() {
            // Every column has `self.len()` values (`push_row` appends to all of them).
            let values = self.columns.iter().filter_map(|column| column.get(row));
            for (j, value) in values.enumerate() {
                if j > 0 {
                    out.write_all(b",")?;
                }
                write!(out, "{value}")?;
            }
            out.write_all(b"\n")?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rows_columns_and_errors() {
        let mut trace = Trace::with_capacity(vec!["t".into(), "x".into()], 2);
        assert!(trace.is_empty());
        trace.push_row(&[0.0, 1.5]).unwrap();
        trace.push_row(&[0.1, -2.0]).unwrap();
        assert_eq!(trace.len(), 2);
        assert_eq!(trace.column("x").unwrap(), &[1.5, -2.0]);
        assert!(matches!(
            trace.push_row(&[1.0]),
            Err(SimError::LengthMismatch {
                expected: 2,
                found: 1,
                ..
            })
        ));
        match trace.column("y") {
            Err(SimError::UnknownColumn { name, available }) => {
                assert_eq!(name, "y");
                assert_eq!(available, ["t", "x"]);
            }
            other => panic!("expected UnknownColumn, got {other:?}"),
        }
        assert_eq!(
            trace.column("y").unwrap_err().to_string(),
            r#"no trace column named "y"; the columns are t, x"#
        );
        let rebuilt = Trace::from_columns(trace.names().to_vec(), trace.columns().to_vec());
        assert_eq!(rebuilt.as_ref(), Ok(&trace));
        assert!(matches!(
            Trace::from_columns(vec!["a".into()], vec![]),
            Err(SimError::LengthMismatch {
                expected: 1,
                found: 0,
                ..
            })
        ));
        assert!(matches!(
            Trace::from_columns(vec!["a".into(), "b".into()], vec![vec![1.0], vec![]]),
            Err(SimError::LengthMismatch {
                what: "trace column rows",
                expected: 1,
                found: 0
            })
        ));
    }

    /// A writer that always fails, to reach the I/O error.
    struct Broken;
    impl Write for Broken {
        fn write(&mut self, _: &[u8]) -> std::io::Result<usize> {
            Err(std::io::Error::other("disk full"))
        }
        fn flush(&mut self) -> std::io::Result<()> {
            Ok(())
        }
    }

    #[test]
    fn csv_round_trip_and_io_error() {
        let mut trace = Trace::with_capacity(vec!["t".into(), "s".into()], 3);
        let values = [[0.0, 0.1], [1e-300, -3.25], [2.5, 1.0 / 3.0]];
        for row in &values {
            trace.push_row(row).unwrap();
        }
        let mut buffer = Vec::new();
        trace.write_csv(&mut buffer).unwrap();
        let text = String::from_utf8(buffer).unwrap();
        let mut lines = text.lines();
        assert_eq!(lines.next(), Some("t,s"));
        for row in &values {
            let parsed: Vec<f64> = lines
                .next()
                .unwrap()
                .split(',')
                .map(|v| v.parse().unwrap())
                .collect();
            // Shortest round-trip formatting: parsing gives back the exact bits.
            assert_eq!(parsed, row);
        }
        assert!(lines.next().is_none());
        assert!(matches!(
            trace.write_csv(&mut Broken),
            Err(SimError::Io { .. })
        ));
    }
}
