//! Recorded data as columns: a CSV whose first column is `t` (seconds, uniform step) and
//! whose other columns are signals named by the header.

use crate::stl::Columns;
use std::collections::BTreeMap;

/// Largest CSV file `dyad monitor --csv` reads: 1 GiB is some 50 million rows of a few
/// columns, more than an hour at 1 kHz.
pub const MAX_CSV_BYTES: u64 = 1 << 30;

/// Columns read from a CSV file.
#[derive(Clone, Debug)]
pub struct CsvColumns {
    names: Vec<String>,
    columns: BTreeMap<String, Vec<f64>>,
    period: f64,
    len: usize,
}

/// Why a CSV file cannot be monitored.
#[derive(Clone, Debug, PartialEq)]
pub struct CsvError {
    /// 1-based line (0: the whole file).
    pub line: usize,
    /// What is wrong.
    pub message: String,
}

impl std::fmt::Display for CsvError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        if self.line > 0 {
            write!(f, "line {}: {}", self.line, self.message)
        } else {
            f.write_str(&self.message)
        }
    }
}

fn err(line: usize, message: impl Into<String>) -> CsvError {
    CsvError {
        line,
        message: message.into(),
    }
}

impl CsvColumns {
    /// Parses CSV text.
    pub fn parse(text: &str) -> Result<CsvColumns, CsvError> {
        let mut lines = text.lines().enumerate().filter(|(_, l)| !l.trim().is_empty());
        let (_, header) = lines.next().ok_or_else(|| err(0, "the file is empty"))?;
        let names: Vec<String> = header.split(',').map(|s| s.trim().to_string()).collect();
        if names.first().map(String::as_str) != Some("t") {
            return Err(err(1, "the first column must be `t` (seconds)"));
        }
        // A set, not a scan of the names before each: 50,000 columns once took 11 s.
        let mut seen = std::collections::BTreeSet::new();
        for (i, n) in names.iter().enumerate() {
            if n.is_empty() || !seen.insert(n.as_str()) {
                return Err(err(1, format!("column {} has an empty or repeated name `{n}`", i + 1)));
            }
        }
        let mut cols: Vec<Vec<f64>> = vec![Vec::new(); names.len()];
        for (no, line) in lines {
            let cells: Vec<&str> = line.split(',').collect();
            if cells.len() != names.len() {
                return Err(err(
                    no + 1,
                    format!("{} cells, the header has {}", cells.len(), names.len()),
                ));
            }
            for (i, c) in cells.iter().enumerate() {
                let v: f64 = c.trim().parse().map_err(|_| {
                    err(
                        no + 1,
                        format!("`{}` in column `{}` is not a number", c.trim(), names[i]),
                    )
                })?;
                if v.is_nan() {
                    return Err(err(no + 1, format!("column `{}` is NaN", names[i])));
                }
                cols[i].push(v);
            }
        }
        let t = &cols[0];
        if t.len() < 2 {
            return Err(err(0, "at least two samples are needed to know the step"));
        }
        let period = t[1] - t[0];
        if period <= 0.0 || !period.is_finite() {
            return Err(err(3, "t must increase"));
        }
        for k in 1..t.len() {
            let step = t[k] - t[k - 1];
            if (step - period).abs() > 1e-6 * period.max(1e-9) + 1e-12 {
                return Err(err(
                    k + 2,
                    format!("the time step changes from {period} s to {step} s: `t` must be uniform"),
                ));
            }
        }
        let len = t.len();
        let columns = names.iter().cloned().zip(cols).collect();
        Ok(CsvColumns {
            names,
            columns,
            period,
            len,
        })
    }

    /// The column names (header order).
    pub fn names(&self) -> &[String] {
        &self.names
    }
}

impl Columns for CsvColumns {
    fn column(&self, name: &str) -> Option<&[f64]> {
        self.columns.get(name).map(Vec::as_slice)
    }
    fn samples(&self) -> usize {
        self.len
    }
    fn period(&self) -> f64 {
        self.period
    }
}

/// The vocabulary of a CSV file: every header column is a scalar signal of unknown unit.
pub struct CsvVocabulary<'a>(pub &'a [String]);

impl dyad_dsl::formula::Vocabulary for CsvVocabulary<'_> {
    fn signal(&self, name: &str) -> Option<dyad_dsl::formula::NameInfo> {
        self.0
            .iter()
            .any(|n| n == name)
            .then_some(dyad_dsl::formula::NameInfo::Scalar(None))
    }
    fn signal_names(&self) -> Vec<String> {
        self.0.to_vec()
    }
    fn is_point(&self, _: &str) -> bool {
        false
    }
    fn is_body(&self, _: &str) -> bool {
        false
    }
    fn point_names(&self) -> Vec<String> {
        Vec::new()
    }
}
