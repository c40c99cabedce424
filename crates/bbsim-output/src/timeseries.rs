//! Streaming time-series output of `bbsim run`: `timeseries.parquet` always, `timeseries.csv` on request.
//!
//! Samples are buffered column by column and written out as a Parquet row group every
//! [`ROW_GROUP_ROWS`] rows, so memory stays bounded however long the simulation is. The
//! Parquet file has one `REQUIRED DOUBLE` column per channel (named exactly like the channel,
//! units in the name), plain encoding, snappy compression, format version 1 data pages: the
//! most widely readable flavour (pandas/pyarrow, polars, MATLAB `parquetread`, DuckDB, Spark).
//! The file's key-value metadata carries `bbsim_version`.

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::Arc;

use anyhow::{bail, Context, Result};
use parquet::basic::{Compression, Repetition, Type as PhysicalType};
use parquet::column::writer::ColumnWriter;
use parquet::file::metadata::KeyValue;
use parquet::file::properties::{WriterProperties, WriterVersion};
use parquet::file::writer::SerializedFileWriter;
use parquet::schema::types::Type;

/// Rows per Parquet row group (the buffer holds at most this many rows of every channel).
pub const ROW_GROUP_ROWS: usize = 8192;

/// Writes the time series of a run to `timeseries.parquet` (and optionally `timeseries.csv`).
///
/// Call [`finish`](Self::finish) at the end, also after a failed run, to see write errors. If
/// the writer is dropped without `finish` (an early return), it still flushes what it has and
/// writes the Parquet footer, best effort, ignoring errors, so the file stays readable.
pub struct TimeSeriesWriter {
    inner: Option<Inner>,
}

struct Inner {
    channels: Vec<String>,
    parquet: ParquetWorker,
    /// Column-major buffer of the current row group.
    columns: Vec<Vec<f64>>,
    csv: Option<CsvOut>,
    rows: u64,
}

/// The Parquet file, encoded and written on a thread of its own while the simulation runs on
/// (the run does not wait for the encoding): full row groups go to it through a channel of
/// [`IN_FLIGHT`] groups, so memory stays bounded; the bytes are those the same writer makes in
/// line.
struct ParquetWorker {
    path: PathBuf,
    to_writer: Option<std::sync::mpsc::SyncSender<Vec<Vec<f64>>>>,
    /// Emptied buffers coming back, to be filled again.
    spare: std::sync::mpsc::Receiver<Vec<Vec<f64>>>,
    thread: Option<std::thread::JoinHandle<Result<()>>>,
}

/// Row groups queued for the Parquet thread at most.
const IN_FLIGHT: usize = 2;

impl ParquetWorker {
    fn start(parquet: SerializedFileWriter<BufWriter<File>>, path: PathBuf) -> Result<Self> {
        let (to_writer, groups) = std::sync::mpsc::sync_channel::<Vec<Vec<f64>>>(IN_FLIGHT);
        let (give_back, spare) = std::sync::mpsc::channel();
        let p = path.clone();
        let thread = std::thread::Builder::new()
            .name("bbsim-parquet".into())
            .spawn(move || -> Result<()> {
                let mut parquet = parquet;
                let at = || format!("writing {}", p.display());
                for mut columns in groups {
                    write_row_group(&mut parquet, &mut columns).with_context(at)?;
                    let _ = give_back.send(columns);
                }
                let w = parquet.into_inner().with_context(at)?;
                w.into_inner().map_err(|e| e.into_error()).and_then(|f| f.sync_all()).with_context(at)
            })
            .context("starting the Parquet writer thread")?;
        Ok(ParquetWorker { path, to_writer: Some(to_writer), spare, thread: Some(thread) })
    }

    /// Hands a full row group over, and gives back an empty buffer for the next one. A closed
    /// channel means the thread stopped on an error, which [`finish`](Self::finish) returns.
    fn send(&mut self, columns: &mut Vec<Vec<f64>>) -> Result<()> {
        let next = match self.spare.try_recv() {
            Ok(v) => v,
            Err(_) => vec![Vec::with_capacity(ROW_GROUP_ROWS); columns.len()],
        };
        let full = std::mem::replace(columns, next);
        let sent = self.to_writer.as_ref().is_some_and(|tx| tx.send(full).is_ok());
        if !sent {
            self.to_writer = None;
            return self.join().and_then(|()| bail!("writing {}: the writer thread stopped", self.path.display()));
        }
        Ok(())
    }

    /// Closes the channel and waits for the file's footer and sync.
    fn finish(mut self) -> Result<()> {
        self.join()
    }

    fn join(&mut self) -> Result<()> {
        self.to_writer = None;
        match self.thread.take() {
            Some(t) => t.join().map_err(|_| anyhow::anyhow!("writing {}: the writer thread panicked", self.path.display()))?,
            None => Ok(()),
        }
    }
}

/// One row group of `columns` (one buffer per column, all of one length), the buffers emptied.
fn write_row_group(parquet: &mut SerializedFileWriter<BufWriter<File>>, columns: &mut [Vec<f64>]) -> Result<()> {
    let mut rg = parquet.next_row_group()?;
    for data in columns.iter_mut() {
        let mut col = rg.next_column()?.expect("one Parquet column per channel");
        match col.untyped() {
            ColumnWriter::DoubleColumnWriter(w) => {
                w.write_batch(data, None, None)?;
            }
            _ => unreachable!("every column is DOUBLE"),
        }
        col.close()?;
        data.clear();
    }
    rg.close()?;
    Ok(())
}

struct CsvOut {
    w: BufWriter<File>,
    path: PathBuf,
    line: String,
}

impl TimeSeriesWriter {
    /// Opens the requested outputs in `dir`: always `timeseries.parquet`, and `timeseries.csv` when `csv`.
    pub fn create(dir: &Path, channels: &[String], csv: bool) -> Result<Self> {
        if channels.is_empty() {
            bail!("no channels to write");
        }
        for (i, c) in channels.iter().enumerate() {
            if c.is_empty() {
                bail!("channel {i} has an empty name");
            }
            if channels[..i].contains(c) {
                bail!("channel name {c:?} appears twice");
            }
        }
        let fields = channels
            .iter()
            .map(|c| {
                Type::primitive_type_builder(c, PhysicalType::DOUBLE)
                    .with_repetition(Repetition::REQUIRED)
                    .build()
                    .map(Arc::new)
            })
            .collect::<parquet::errors::Result<Vec<_>>>()
            .context("building the Parquet schema")?;
        let schema = Type::group_type_builder("bbsim_timeseries")
            .with_fields(fields)
            .build()
            .context("building the Parquet schema")?;
        let props = WriterProperties::builder()
            .set_writer_version(WriterVersion::PARQUET_1_0)
            .set_compression(Compression::SNAPPY)
            // floating-point signals rarely repeat: a dictionary would only be built to be dropped
            .set_dictionary_enabled(false)
            .set_key_value_metadata(Some(vec![KeyValue::new(
                "bbsim_version".to_string(),
                env!("CARGO_PKG_VERSION").to_string(),
            )]))
            .build();

        let parquet_path = dir.join("timeseries.parquet");
        let f = File::create(&parquet_path).with_context(|| format!("creating {}", parquet_path.display()))?;
        let parquet = SerializedFileWriter::new(BufWriter::new(f), Arc::new(schema), Arc::new(props))
            .with_context(|| format!("writing {}", parquet_path.display()))?;

        let csv = if csv {
            let path = dir.join("timeseries.csv");
            let f = File::create(&path).with_context(|| format!("creating {}", path.display()))?;
            let mut w = BufWriter::new(f);
            writeln!(w, "{}", channels.join(",")).with_context(|| format!("writing {}", path.display()))?;
            Some(CsvOut { w, path, line: String::with_capacity(24 * channels.len()) })
        } else {
            None
        };

        Ok(Self {
            inner: Some(Inner {
                channels: channels.to_vec(),
                parquet: ParquetWorker::start(parquet, parquet_path)?,
                columns: vec![Vec::with_capacity(ROW_GROUP_ROWS); channels.len()],
                csv,
                rows: 0,
            }),
        })
    }

    /// Appends one sample (`values.len() == channels.len()`). A non-finite value is an error
    /// naming its channel, and nothing of that sample is written.
    pub fn push(&mut self, values: &[f64]) -> Result<()> {
        let inner = self.inner.as_mut().expect("TimeSeriesWriter used after finish");
        inner.push(values)
    }

    /// Rows pushed so far.
    #[cfg(test)]
    pub fn rows(&self) -> u64 {
        self.inner.as_ref().map_or(0, |i| i.rows)
    }

    /// Flushes and closes the files (also writes the Parquet footer). Returns the number of rows written.
    pub fn finish(mut self) -> Result<u64> {
        let inner = self.inner.take().expect("TimeSeriesWriter finished twice");
        inner.finish()
    }
}

impl std::fmt::Debug for TimeSeriesWriter {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let mut d = f.debug_struct("TimeSeriesWriter");
        if let Some(i) = &self.inner {
            d.field("parquet", &i.parquet.path)
                .field("csv", &i.csv.as_ref().map(|c| &c.path))
                .field("channels", &i.channels.len())
                .field("rows", &i.rows);
        }
        d.finish_non_exhaustive()
    }
}

impl Drop for TimeSeriesWriter {
    fn drop(&mut self) {
        if let Some(inner) = self.inner.take() {
            let _ = inner.finish();
        }
    }
}

impl Inner {
    fn push(&mut self, values: &[f64]) -> Result<()> {
        if values.len() != self.channels.len() {
            bail!("time-series sample has {} values for {} channels", values.len(), self.channels.len());
        }
        if let Some(i) = values.iter().position(|v| !v.is_finite()) {
            let at = match values.first() {
                Some(t) if i != 0 && self.channels[0] == "t_s" => format!(" at t = {t} s"),
                _ => String::new(),
            };
            bail!("channel {} is {} in sample {}{at}", self.channels[i], values[i], self.rows);
        }
        if let Some(csv) = self.csv.as_mut() {
            use std::fmt::Write as _;
            csv.line.clear();
            for (i, v) in values.iter().enumerate() {
                if i > 0 {
                    csv.line.push(',');
                }
                // `{:e}` is the shortest representation that reads back bit for bit
                let _ = write!(csv.line, "{v:e}");
            }
            csv.line.push('\n');
            csv.w.write_all(csv.line.as_bytes()).with_context(|| format!("writing {}", csv.path.display()))?;
        }
        for (c, v) in self.columns.iter_mut().zip(values) {
            c.push(*v);
        }
        self.rows += 1;
        if self.columns[0].len() >= ROW_GROUP_ROWS {
            self.flush_row_group()?;
        }
        Ok(())
    }

    fn flush_row_group(&mut self) -> Result<()> {
        if self.columns[0].is_empty() {
            return Ok(());
        }
        self.parquet.send(&mut self.columns)
    }

    fn finish(mut self) -> Result<u64> {
        // close both files even if one of them fails; report the first error
        let parquet = self.flush_row_group().and_then(|()| self.parquet.finish());
        let csv = match self.csv {
            Some(csv) => csv
                .w
                .into_inner()
                .map_err(|e| e.into_error())
                .and_then(|f| f.sync_all())
                .with_context(|| format!("writing {}", csv.path.display())),
            None => Ok(()),
        };
        parquet?;
        csv?;
        Ok(self.rows)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use parquet::column::reader::ColumnReader;
    use parquet::file::reader::{FileReader, SerializedFileReader};

    fn temp_dir(tag: &str) -> PathBuf {
        use std::sync::atomic::{AtomicU32, Ordering};
        static N: AtomicU32 = AtomicU32::new(0);
        let d = std::env::temp_dir().join(format!(
            "bbsim-timeseries-{tag}-{}-{}",
            std::process::id(),
            N.fetch_add(1, Ordering::Relaxed)
        ));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    fn channels() -> Vec<String> {
        ["t_s", "rotor_speed_rpm", "bb1_x_m", "bb1_normal_force_n", "bb1_contact"]
            .iter()
            .map(|s| s.to_string())
            .collect()
    }

    /// Sample `i`: values with full mantissas, tiny and huge magnitudes, negatives and 0/1 flags.
    fn sample(i: usize) -> Vec<f64> {
        let t = i as f64 / 1.0e5;
        let in_contact = (i % 3).min(1) as f64;
        vec![
            t,
            5543.0 - 1234.5678 * t + (t * 7.0).sin() * 1e-9,
            1.0e-4 * (t * 2.0e3).sin() * std::f64::consts::PI,
            in_contact * 1.0e5 / 3.0 * (i as f64).sqrt(),
            in_contact,
        ]
    }

    /// What [`read_parquet`] found in a file.
    struct ReadBack {
        names: Vec<String>,
        /// Column-major values.
        cols: Vec<Vec<f64>>,
        kv: Vec<(String, Option<String>)>,
        groups: usize,
    }

    /// Reads a whole Parquet file back.
    fn read_parquet(path: &Path) -> ReadBack {
        let reader = SerializedFileReader::new(File::open(path).unwrap()).unwrap();
        let meta = reader.metadata();
        let schema = meta.file_metadata().schema_descr();
        let names: Vec<String> = schema.columns().iter().map(|c| c.name().to_string()).collect();
        for c in schema.columns() {
            assert_eq!(c.physical_type(), PhysicalType::DOUBLE);
            assert_eq!(c.self_type().get_basic_info().repetition(), Repetition::REQUIRED);
        }
        let mut cols = vec![Vec::new(); names.len()];
        for g in 0..reader.num_row_groups() {
            let rg = reader.get_row_group(g).unwrap();
            let n = rg.metadata().num_rows() as usize;
            for (j, col) in cols.iter_mut().enumerate() {
                let ColumnReader::DoubleColumnReader(mut r) = rg.get_column_reader(j).unwrap() else {
                    panic!("column {j} is not DOUBLE")
                };
                let mut buf = Vec::new();
                let mut got = 0;
                while got < n {
                    let (records, _, _) = r.read_records(n - got, None, None, &mut buf).unwrap();
                    assert!(records > 0);
                    got += records;
                }
                assert_eq!(buf.len(), n);
                col.extend(buf);
            }
        }
        assert_eq!(meta.file_metadata().num_rows() as usize, cols[0].len());
        let kv = meta
            .file_metadata()
            .key_value_metadata()
            .map(|v| v.iter().map(|k| (k.key.clone(), k.value.clone())).collect())
            .unwrap_or_default();
        ReadBack { names, cols, kv, groups: reader.num_row_groups() }
    }

    #[test]
    fn timeseries_parquet_and_csv_round_trip() {
        let dir = temp_dir("roundtrip");
        let ch = channels();
        let n = 20_000;
        let mut w = TimeSeriesWriter::create(&dir, &ch, true).unwrap();
        for i in 0..n {
            w.push(&sample(i)).unwrap();
        }
        assert_eq!(w.rows(), n as u64);
        assert_eq!(w.finish().unwrap(), n as u64);

        let ReadBack { names, cols, kv, groups } = read_parquet(&dir.join("timeseries.parquet"));
        assert_eq!(names, ch);
        assert_eq!(cols[0].len(), n);
        assert_eq!(groups, n.div_ceil(ROW_GROUP_ROWS));
        // several rows, including both ends of every row group, bit for bit
        for i in [0, 1, 2, 777, ROW_GROUP_ROWS - 1, ROW_GROUP_ROWS, 2 * ROW_GROUP_ROWS + 1, 12_345, n - 1] {
            let s = sample(i);
            for (j, col) in cols.iter().enumerate() {
                assert_eq!(col[i].to_bits(), s[j].to_bits(), "row {i}, column {}", ch[j]);
            }
        }
        // and every value, for good measure
        for (i, row) in (0..n).map(|i| (i, sample(i))) {
            assert!(cols.iter().zip(&row).all(|(c, v)| c[i].to_bits() == v.to_bits()), "row {i}");
        }
        assert!(kv.contains(&("bbsim_version".to_string(), Some(env!("CARGO_PKG_VERSION").to_string()))), "{kv:?}");

        let text = std::fs::read_to_string(dir.join("timeseries.csv")).unwrap();
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines.len(), n + 1);
        assert_eq!(lines[0], "t_s,rotor_speed_rpm,bb1_x_m,bb1_normal_force_n,bb1_contact");
        for i in [0, 1, 9999, n - 1] {
            let vals: Vec<f64> = lines[i + 1].split(',').map(|v| v.parse().unwrap()).collect();
            let s = sample(i);
            assert_eq!(vals.len(), s.len());
            for (a, b) in vals.iter().zip(&s) {
                assert_eq!(a.to_bits(), b.to_bits(), "csv row {i}: {}", lines[i + 1]);
            }
        }
        assert_eq!(lines[1], "0e0,5.543e3,0e0,0e0,0e0");
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn timeseries_rejects_non_finite_values_naming_the_channel() {
        let dir = temp_dir("nan");
        let ch = channels();
        let mut w = TimeSeriesWriter::create(&dir, &ch, true).unwrap();
        w.push(&sample(0)).unwrap();
        let mut bad = sample(1);
        bad[2] = f64::NAN;
        let e = w.push(&bad).unwrap_err().to_string();
        assert!(e.contains("bb1_x_m") && e.contains("NaN"), "{e}");
        let mut bad = sample(1);
        bad[3] = f64::INFINITY;
        let e = w.push(&bad).unwrap_err().to_string();
        assert!(e.contains("bb1_normal_force_n") && e.contains("inf"), "{e}");
        let e = w.push(&[1.0, 2.0]).unwrap_err().to_string();
        assert!(e.contains("2 values for 5 channels"), "{e}");
        // the rejected samples left nothing behind
        w.push(&sample(1)).unwrap();
        assert_eq!(w.finish().unwrap(), 2);
        let ReadBack { cols, .. } = read_parquet(&dir.join("timeseries.parquet"));
        assert_eq!(cols[2], vec![sample(0)[2], sample(1)[2]]);
        let text = std::fs::read_to_string(dir.join("timeseries.csv")).unwrap();
        assert_eq!(text.lines().count(), 3);
        assert!(!text.contains("NaN") && !text.contains("inf"));
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn timeseries_empty_file_is_valid() {
        let dir = temp_dir("empty");
        let ch = channels();
        let w = TimeSeriesWriter::create(&dir, &ch, false).unwrap();
        assert_eq!(w.finish().unwrap(), 0);
        let ReadBack { names, cols, kv, groups } = read_parquet(&dir.join("timeseries.parquet"));
        assert_eq!(names, ch);
        assert_eq!(groups, 0);
        assert!(cols.iter().all(|c| c.is_empty()));
        assert!(kv.iter().any(|(k, _)| k == "bbsim_version"));
        assert!(!dir.join("timeseries.csv").exists());
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn timeseries_dropped_without_finish_is_still_readable() {
        let dir = temp_dir("drop");
        let ch = channels();
        {
            let mut w = TimeSeriesWriter::create(&dir, &ch, true).unwrap();
            for i in 0..ROW_GROUP_ROWS + 10 {
                w.push(&sample(i)).unwrap();
            }
        }
        let ReadBack { cols, groups, .. } = read_parquet(&dir.join("timeseries.parquet"));
        assert_eq!(groups, 2);
        assert_eq!(cols[0].len(), ROW_GROUP_ROWS + 10);
        let text = std::fs::read_to_string(dir.join("timeseries.csv")).unwrap();
        assert_eq!(text.lines().count(), ROW_GROUP_ROWS + 11);
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn timeseries_rejects_bad_channel_lists() {
        let dir = temp_dir("channels");
        assert!(TimeSeriesWriter::create(&dir, &[], false).is_err());
        let dup = vec!["t_s".to_string(), "t_s".to_string()];
        assert!(TimeSeriesWriter::create(&dir, &dup, false).unwrap_err().to_string().contains("twice"));
        let _ = std::fs::remove_dir_all(&dir);
    }
}
