//! A measured or simulated record read for `bbsim analyze`: a CSV file with a header, or a
//! Parquet file of DOUBLE columns (bbsim's own `timeseries.parquet`, or pandas' `to_parquet`).
//! Errors name the file, the column and the row.

use std::fs::File;
use std::path::{Path, PathBuf};

use anyhow::{bail, Context, Result};
use bbsim_core::units::Dim;

/// The columns of a record, by name, all as f64 in file units.
#[derive(Debug, Clone)]
pub struct Record {
    pub path: PathBuf,
    pub names: Vec<String>,
    pub columns: Vec<Vec<f64>>,
    /// Whether each column holds numbers (a Parquet column of another type does not).
    numeric: Vec<bool>,
    /// Parquet or CSV (CSV data row r is on line r + 1 of the file).
    pub(crate) csv: bool,
}

/// Where data row `r` (0-based) of a record is, for messages: CSV has a header line.
pub(crate) fn row_label(csv: bool, r: usize) -> String {
    if csv {
        format!("row {} (line {})", r + 1, r + 2)
    } else {
        format!("row {}", r + 1)
    }
}

impl Record {
    /// Reads `path`: Parquet if it starts with the Parquet magic bytes, CSV otherwise.
    pub fn read(path: &Path) -> Result<Record> {
        let head = {
            use std::io::Read;
            let mut f = File::open(path).with_context(|| format!("{}: cannot open", path.display()))?;
            let mut b = [0u8; 4];
            let n = f.read(&mut b).unwrap_or(0);
            b[..n].to_vec()
        };
        if head == b"PAR1" {
            read_parquet(path)
        } else {
            read_csv(path)
        }
    }

    /// Number of rows.
    pub fn rows(&self) -> usize {
        self.columns.first().map_or(0, Vec::len)
    }

    /// Where row `r` (0-based data row) is, for messages.
    pub fn row_label(&self, r: usize) -> String {
        row_label(self.csv, r)
    }

    /// The column `name`, or an error listing the columns there are (and the closest one).
    pub fn column(&self, name: &str) -> Result<&[f64]> {
        match self.names.iter().position(|n| n == name) {
            Some(i) => Ok(&self.columns[i]),
            None => {
                let closest = self
                    .names
                    .iter()
                    .map(|n| (strsim::jaro_winkler(n, name), n))
                    .filter(|(s, _)| *s > 0.8)
                    .max_by(|a, b| a.0.total_cmp(&b.0))
                    .map(|(_, n)| format!(" (did you mean `{n}`?)"))
                    .unwrap_or_default();
                bail!(
                    "{}: no column `{name}`{closest}; the columns are: {}",
                    self.path.display(),
                    self.names.iter().map(|n| format!("`{n}`")).collect::<Vec<_>>().join(", ")
                )
            }
        }
    }

    /// The column for a default name: `default` itself (e.g. `x_m`), or else one whose stem is
    /// `base` with any unit of `dim` (`x_um`, `x [mm]`, `x (um)`) or no unit (`x`).
    pub fn resolve(&self, default: &str, base: &str, dim: Dim) -> String {
        if self.names.iter().any(|n| n == default) {
            return default.to_string();
        }
        let stem = |n: &str| -> String {
            let n = n.trim();
            if let Some(i) = n.find(['[', '(']) {
                return n[..i].trim().to_string();
            }
            match n.rsplit_once('_') {
                Some((s, _)) if column_unit(n, dim).is_some() => s.to_string(),
                _ => n.to_string(),
            }
        };
        self.names.iter().find(|n| stem(n) == base).cloned().unwrap_or_else(|| default.to_string())
    }

    /// The column `name` checked finite, scaled by `factor`.
    pub fn finite_column(&self, name: &str, factor: f64) -> Result<Vec<f64>> {
        let c = self.column(name)?;
        if let Some(i) = self.names.iter().position(|n| n == name) {
            if !self.numeric[i] {
                bail!("{}: column `{name}` does not hold floating-point numbers", self.path.display());
            }
        }
        if let Some(r) = c.iter().position(|v| !v.is_finite()) {
            bail!(
                "{}: column `{name}`, {}: value {} is not a finite number",
                self.path.display(),
                self.row_label(r),
                c[r]
            );
        }
        Ok(c.iter().map(|v| v * factor).collect())
    }
}

pub use bbsim_core::units::{column_unit, column_unit_factor as unit_factor};

/// The SI factor of column `name` in `dim`: `unit` if the user gave one (`(flag, unit)`, e.g.
/// `("--length-unit", "um")`), else the unit the name states (`x_um`, `y [mm]`), else 1 (SI).
/// An error when the name states a unit of another dimension (`x_kg` as a length), or one that
/// the given unit contradicts (`x_mm` with `--length-unit um`): a silent choice would misread
/// the record by orders of magnitude.
pub fn column_factor(name: &str, dim: Dim, unit: Option<(&str, &str)>) -> Result<f64> {
    use bbsim_core::units::{parse_quantity, UnitError};
    let stated = bbsim_core::units::column_unit_text(name).map(|u| if u == "µm" { "um".to_string() } else { u });
    let stated_factor = match stated.as_deref().map(|u| (u, parse_quantity(&format!("1 {u}"), dim))) {
        Some((u, Err(UnitError::WrongDimension { found }))) => bail!(
            "column `{name}` states the unit `{u}`, which measures {found}: expected {} (name it with one, as `x_um` or \
             `x [mm]`, or choose another column)",
            dim.describe()
        ),
        Some((_, Ok(f))) => Some(f),
        _ => None,
    };
    match unit {
        Some((flag, u)) => {
            let f = parse_quantity(&format!("1 {u}"), dim).map_err(|e| anyhow::anyhow!("{flag} {u}: {e}"))?;
            if let (Some(s), Some(text)) = (stated_factor, &stated) {
                if (s - f).abs() > 1e-12 * s.abs() {
                    bail!("{flag} {u} contradicts column `{name}`, whose name states `{text}`: give one of them");
                }
            }
            Ok(f)
        }
        None => Ok(stated_factor.unwrap_or(1.0)),
    }
}

fn read_csv(path: &Path) -> Result<Record> {
    let mut rd = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .comment(Some(b'#'))
        .from_path(path)
        .with_context(|| format!("{}: cannot open", path.display()))?;
    let names: Vec<String> = rd
        .headers()
        .with_context(|| format!("{}: cannot read the header line", path.display()))?
        .iter()
        .map(str::to_string)
        .collect();
    if names.is_empty() || names.iter().all(String::is_empty) {
        bail!("{}: empty file (a CSV record needs a header line naming its columns)", path.display());
    }
    let mut columns = vec![Vec::new(); names.len()];
    for (r, rec) in rd.records().enumerate() {
        let rec = rec.with_context(|| format!("{}: row {} (line {})", path.display(), r + 1, r + 2))?;
        if rec.len() != names.len() {
            bail!(
                "{}: row {} (line {}) has {} fields, the header {}",
                path.display(),
                r + 1,
                r + 2,
                rec.len(),
                names.len()
            );
        }
        for (j, field) in rec.iter().enumerate() {
            let v: f64 = match field.to_ascii_lowercase().as_str() {
                "nan" | "" => f64::NAN,
                f => f.parse().map_err(|_| {
                    anyhow::anyhow!(
                        "{}: column `{}`, row {} (line {}): `{field}` is not a number",
                        path.display(),
                        names[j],
                        r + 1,
                        r + 2
                    )
                })?,
            };
            columns[j].push(v);
        }
    }
    let numeric = vec![true; names.len()];
    Ok(Record { path: path.to_path_buf(), names, columns, numeric, csv: true })
}

fn read_parquet(path: &Path) -> Result<Record> {
    use parquet::basic::Type as PhysicalType;
    use parquet::column::reader::ColumnReader;
    use parquet::file::reader::{FileReader, SerializedFileReader};
    let file = File::open(path).with_context(|| format!("{}: cannot open", path.display()))?;
    let reader =
        SerializedFileReader::new(file).with_context(|| format!("{}: not a readable Parquet file", path.display()))?;
    let meta = reader.metadata();
    let schema = meta.file_metadata().schema_descr();
    let names: Vec<String> = schema.columns().iter().map(|c| c.name().to_string()).collect();
    let mut columns = vec![Vec::new(); names.len()];
    for g in 0..reader.num_row_groups() {
        let rg = reader.get_row_group(g).with_context(|| format!("{}: row group {g}", path.display()))?;
        let n = rg.metadata().num_rows() as usize;
        for (j, col) in columns.iter_mut().enumerate() {
            if schema.column(j).physical_type() != PhysicalType::DOUBLE {
                continue; // not a number column: left empty, named in errors if asked for
            }
            let ColumnReader::DoubleColumnReader(mut r) = rg.get_column_reader(j)? else { continue };
            let mut values = Vec::with_capacity(n);
            let mut defs = Vec::with_capacity(n);
            let mut got = 0;
            while got < n {
                let (records, _, _) = r
                    .read_records(n - got, Some(&mut defs), None, &mut values)
                    .with_context(|| format!("{}: column `{}`", path.display(), names[j]))?;
                if records == 0 {
                    break;
                }
                got += records;
            }
            // nullable columns: a null is a missing sample
            if defs.len() == n && values.len() < n {
                let mut it = values.into_iter();
                let max_def = schema.column(j).max_def_level();
                col.extend(defs.iter().map(|d| if *d == max_def { it.next().unwrap_or(f64::NAN) } else { f64::NAN }));
            } else {
                col.extend(values);
            }
        }
    }
    let rows = meta.file_metadata().num_rows() as usize;
    let mut numeric = vec![true; names.len()];
    for (j, c) in columns.iter_mut().enumerate() {
        if c.len() != rows {
            numeric[j] = false;
            c.clear();
            c.resize(rows, f64::NAN);
        }
    }
    Ok(Record { path: path.to_path_buf(), names, columns, numeric, csv: false })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn units_in_column_names() {
        let l = |n: &str| unit_factor(n, Dim::LENGTH);
        assert_eq!(l("x_m"), Some(1.0));
        assert_eq!(l("bb1_x_m"), Some(1.0));
        assert!((l("x_um").unwrap() - 1e-6).abs() < 1e-18);
        assert!((l("x_µm").unwrap() - 1e-6).abs() < 1e-18);
        assert!((l("y [mm]").unwrap() - 1e-3).abs() < 1e-15);
        assert!((l("y (um)").unwrap() - 1e-6).abs() < 1e-18);
        assert_eq!(l("x"), None);
        assert!((unit_factor("t_ms", Dim::TIME).unwrap() - 1e-3).abs() < 1e-15);
        assert_eq!(unit_factor("x_um", Dim::TIME), None, "a length unit is not a time");
    }
}
