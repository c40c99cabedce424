//! The results table of a sweep (`results.csv`, `results.parquet`): one row per run, columns
//! of numbers (absent values empty in CSV, null in Parquet: a failed run has no figures) or of
//! text (the status, class names).

use std::fs::File;
use std::io::BufWriter;
use std::path::Path;
use std::sync::Arc;

use anyhow::{Context, Result};
use parquet::basic::{Compression, ConvertedType, Repetition, Type as PhysicalType};
use parquet::column::writer::ColumnWriter;
use parquet::data_type::ByteArray;
use parquet::file::properties::{WriterProperties, WriterVersion};
use parquet::file::writer::SerializedFileWriter;
use parquet::schema::types::Type;
use serde_json::Value;

/// One column: numbers (f64, absent = None) or text.
pub enum Column {
    Number(Vec<Option<f64>>),
    Text(Vec<Option<String>>),
}

/// A table built from JSON values: a column is text if any of its values is a string.
pub struct Table {
    pub names: Vec<String>,
    pub columns: Vec<Column>,
}

impl Table {
    /// Builds the table: `cells(row, name)` gives each value.
    pub fn from_rows(names: Vec<String>, rows: usize, cell: impl Fn(usize, &str) -> Value) -> Table {
        let columns = names
            .iter()
            .map(|n| {
                let vals: Vec<Value> = (0..rows).map(|r| cell(r, n)).collect();
                if vals.iter().any(Value::is_string) {
                    Column::Text(
                        vals.iter()
                            .map(|v| match v {
                                Value::Null => None,
                                Value::String(s) => Some(s.clone()),
                                other => Some(other.to_string()),
                            })
                            .collect(),
                    )
                } else {
                    Column::Number(vals.iter().map(|v| v.as_f64().filter(|x| x.is_finite())).collect())
                }
            })
            .collect();
        Table { names, columns }
    }

    fn rows(&self) -> usize {
        match self.columns.first() {
            Some(Column::Number(v)) => v.len(),
            Some(Column::Text(v)) => v.len(),
            None => 0,
        }
    }

    /// CSV with a header; numbers in Rust's shortest round-trip form, absent values empty.
    pub fn write_csv(&self, path: &Path) -> Result<()> {
        let quote = |s: &str| {
            if s.contains([',', '"', '\n']) {
                format!("\"{}\"", s.replace('"', "\"\""))
            } else {
                s.to_string()
            }
        };
        let mut s = self.names.iter().map(|n| quote(n)).collect::<Vec<_>>().join(",");
        s.push('\n');
        for r in 0..self.rows() {
            let cells: Vec<String> = self
                .columns
                .iter()
                .map(|c| match c {
                    Column::Number(v) => v[r].map(|x| format!("{x}")).unwrap_or_default(),
                    Column::Text(v) => v[r].as_deref().map(quote).unwrap_or_default(),
                })
                .collect();
            s += &cells.join(",");
            s.push('\n');
        }
        std::fs::write(path, s).with_context(|| format!("writing {}", path.display()))
    }

    /// Parquet: OPTIONAL DOUBLE or OPTIONAL UTF8 columns, one row group, snappy.
    pub fn write_parquet(&self, path: &Path) -> Result<()> {
        let fields = self
            .names
            .iter()
            .zip(&self.columns)
            .map(|(n, c)| {
                let b = match c {
                    Column::Number(_) => Type::primitive_type_builder(n, PhysicalType::DOUBLE),
                    Column::Text(_) => Type::primitive_type_builder(n, PhysicalType::BYTE_ARRAY)
                        .with_converted_type(ConvertedType::UTF8),
                };
                b.with_repetition(Repetition::OPTIONAL).build().map(Arc::new)
            })
            .collect::<parquet::errors::Result<Vec<_>>>()
            .context("building the Parquet schema")?;
        let schema = Type::group_type_builder("bbsim_results").with_fields(fields).build()?;
        let props = WriterProperties::builder()
            .set_writer_version(WriterVersion::PARQUET_1_0)
            .set_compression(Compression::SNAPPY)
            .build();
        let f = File::create(path).with_context(|| format!("creating {}", path.display()))?;
        let mut w = SerializedFileWriter::new(BufWriter::new(f), Arc::new(schema), Arc::new(props))?;
        let mut rg = w.next_row_group()?;
        for c in &self.columns {
            let mut col = rg.next_column()?.context("one Parquet column per table column")?;
            match (col.untyped(), c) {
                (ColumnWriter::DoubleColumnWriter(cw), Column::Number(v)) => {
                    let vals: Vec<f64> = v.iter().flatten().copied().collect();
                    let defs: Vec<i16> = v.iter().map(|x| i16::from(x.is_some())).collect();
                    cw.write_batch(&vals, Some(&defs), None)?;
                }
                (ColumnWriter::ByteArrayColumnWriter(cw), Column::Text(v)) => {
                    let vals: Vec<ByteArray> = v.iter().flatten().map(|s| ByteArray::from(s.as_str())).collect();
                    let defs: Vec<i16> = v.iter().map(|x| i16::from(x.is_some())).collect();
                    cw.write_batch(&vals, Some(&defs), None)?;
                }
                _ => anyhow::bail!("internal: a Parquet column of the wrong type"),
            }
            col.close()?;
        }
        rg.close()?;
        w.close().with_context(|| format!("writing {}", path.display()))?;
        Ok(())
    }
}
