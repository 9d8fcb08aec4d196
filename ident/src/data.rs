//! Measurement files (docs/model.md §12.5): a CSV with a header row naming the columns
//! `t, q1..qN, tau1..tauN` (SI: s, rad, N·m), optionally `qd1..qdN` (rad/s),
//! `qdd1..qddN` (rad/s²) and `U` (m/s), in any order. Missing derivatives come from the
//! zero-phase differentiating filter ([`crate::filter`]), which drops the first and last
//! h samples.

use crate::filter::{self, FilterError};
use std::path::Path;
use thiserror::Error;

/// Why a measurement file was refused. Lines are 1-based file lines (the header is 1).
#[derive(Debug, Error)]
pub enum DataError {
    /// The file could not be read.
    #[error("{path}: {message}")]
    Read {
        /// The file.
        path: String,
        /// The reader's message.
        message: String,
    },
    /// A required column is missing from the header.
    #[error("{path}: line 1: missing column `{column}` (need t, q1..q{n}, tau1..tau{n})")]
    MissingColumn {
        /// The file.
        path: String,
        /// The column.
        column: String,
        /// Joint count of the model.
        n: usize,
    },
    /// A column the format does not know, or one given twice.
    #[error("{path}: line 1: column `{column}` {problem}")]
    BadColumn {
        /// The file.
        path: String,
        /// The column.
        column: String,
        /// What is wrong.
        problem: &'static str,
    },
    /// A field is not a finite number.
    #[error("{path}: line {line}: column `{column}`: `{value}` is not a finite number")]
    Field {
        /// The file.
        path: String,
        /// 1-based line.
        line: usize,
        /// The column.
        column: String,
        /// The text found.
        value: String,
    },
    /// Time does not increase.
    #[error("{path}: line {line}: t = {t} s does not increase (previous t = {previous} s)")]
    NonMonotone {
        /// The file.
        path: String,
        /// 1-based line.
        line: usize,
        /// The time found, s.
        t: f64,
        /// The previous time, s.
        previous: f64,
    },
    /// Neither a `U` column nor a speed was given.
    #[error("{path}: no `U` column and no swimming speed given (use --speed M_PER_S)")]
    NoSpeed {
        /// The file.
        path: String,
    },
    /// The derivatives could not be filtered.
    #[error("{path}: {source}")]
    Filter {
        /// The file.
        path: String,
        /// Why.
        source: FilterError,
    },
}

/// One sample of the identification: state, speed and measured torque (SI).
#[derive(Clone, Debug, PartialEq)]
pub struct Sample {
    /// Time, s.
    pub t: f64,
    /// Joint angles, rad.
    pub q: Vec<f64>,
    /// Joint rates, rad/s.
    pub qd: Vec<f64>,
    /// Joint accelerations, rad/s².
    pub qdd: Vec<f64>,
    /// Swimming speed, m/s.
    pub u: f64,
    /// Measured joint torques, N·m.
    pub tau: Vec<f64>,
}

/// The columns of a file as read (rows of samples).
#[derive(Clone, Debug, PartialEq)]
pub struct Record {
    /// Where it came from (for messages).
    pub source: String,
    /// Times, s.
    pub t: Vec<f64>,
    /// q per sample.
    pub q: Vec<Vec<f64>>,
    /// τ per sample.
    pub tau: Vec<Vec<f64>>,
    /// q̇ per sample, if given.
    pub qd: Option<Vec<Vec<f64>>>,
    /// q̈ per sample, if given.
    pub qdd: Option<Vec<Vec<f64>>>,
    /// U per sample, if given.
    pub u: Option<Vec<f64>>,
}

/// Reads a measurement file of an `n`-joint chain.
///
/// # Errors
///
/// Every [`DataError`] but `NoSpeed` and `Filter`, naming the file, line and column.
pub fn read(path: &Path, n: usize) -> Result<Record, DataError> {
    let text = std::fs::read_to_string(path).map_err(|e| DataError::Read {
        path: path.display().to_string(),
        message: e.to_string(),
    })?;
    parse(&text, &path.display().to_string(), n)
}

/// Parses measurement CSV `text` (named `source` in messages).
///
/// # Errors
///
/// As [`read`].
pub fn parse(text: &str, source: &str, n: usize) -> Result<Record, DataError> {
    let path = source.to_string();
    let mut reader = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .from_reader(text.as_bytes());
    let read_err = |e: csv::Error| DataError::Read {
        path: path.clone(),
        message: e.to_string(),
    };
    let header: Vec<String> = reader
        .headers()
        .map_err(read_err)?
        .iter()
        .map(str::to_string)
        .collect();
    // Column roles: 0 t, 1 q, 2 tau, 3 qd, 4 qdd, 5 U; with the joint.
    let mut roles = Vec::with_capacity(header.len());
    let mut seen = std::collections::HashSet::new();
    for name in &header {
        let role = role_of(name, n).ok_or_else(|| DataError::BadColumn {
            path: path.clone(),
            column: name.clone(),
            problem: "is not t, qK, qdK, qddK, tauK (K = 1..N) or U",
        })?;
        if !seen.insert(role) {
            return Err(DataError::BadColumn {
                path: path.clone(),
                column: name.clone(),
                problem: "appears twice",
            });
        }
        roles.push(role);
    }
    let has = |r: (usize, usize)| seen.contains(&r);
    let mut required = vec![("t".to_string(), (0, 0))];
    for j in 0..n {
        required.push((format!("q{}", j + 1), (1, j)));
        required.push((format!("tau{}", j + 1), (2, j)));
    }
    for kind in [3, 4] {
        if (0..n).any(|j| has((kind, j))) {
            let prefix = if kind == 3 { "qd" } else { "qdd" };
            required.extend((0..n).map(|j| (format!("{prefix}{}", j + 1), (kind, j))));
        }
    }
    if let Some((column, _)) = required.iter().find(|(_, r)| !has(*r)) {
        return Err(DataError::MissingColumn {
            path,
            column: column.clone(),
            n,
        });
    }
    let mut rec = Record {
        source: path.clone(),
        t: Vec::new(),
        q: Vec::new(),
        tau: Vec::new(),
        qd: has((3, 0)).then(Vec::new),
        qdd: has((4, 0)).then(Vec::new),
        u: has((5, 0)).then(Vec::new),
    };
    for (row, result) in reader.records().enumerate() {
        let line = row + 2;
        let record = result.map_err(read_err)?;
        let mut v = [vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n]];
        let (mut t, mut u) = (0.0, 0.0);
        for (k, field) in record.iter().enumerate() {
            let x: f64 = field
                .parse()
                .ok()
                .filter(|x: &f64| x.is_finite())
                .ok_or_else(|| DataError::Field {
                    path: path.clone(),
                    line,
                    column: header[k].clone(),
                    value: field.to_string(),
                })?;
            match roles[k] {
                (0, _) => t = x,
                (5, _) => u = x,
                (kind, j) => v[kind - 1][j] = x,
            }
        }
        if let Some(&previous) = rec.t.last()
            && t <= previous
        {
            return Err(DataError::NonMonotone {
                path,
                line,
                t,
                previous,
            });
        }
        let [q, tau, qd, qdd] = v;
        rec.t.push(t);
        rec.q.push(q);
        rec.tau.push(tau);
        if let Some(x) = rec.qd.as_mut() {
            x.push(qd);
        }
        if let Some(x) = rec.qdd.as_mut() {
            x.push(qdd);
        }
        if let Some(x) = rec.u.as_mut() {
            x.push(u);
        }
    }
    Ok(rec)
}

fn role_of(name: &str, n: usize) -> Option<(usize, usize)> {
    if name == "t" {
        return Some((0, 0));
    }
    if name == "U" {
        return Some((5, 0));
    }
    for (prefix, kind) in [("qdd", 4), ("qd", 3), ("tau", 2), ("q", 1)] {
        if let Some(rest) = name.strip_prefix(prefix) {
            let j: usize = rest.parse().ok()?;
            return (1..=n).contains(&j).then_some((kind, j - 1));
        }
    }
    None
}

impl Record {
    /// The samples of the record: with the given derivatives, or with q, q̇, q̈ from the
    /// differentiating filter (half-width `half_width`, default
    /// [`filter::default_half_width`]) when `qd`/`qdd` are absent; U from the file's `U`
    /// column, else `speed`.
    ///
    /// # Errors
    ///
    /// [`DataError::NoSpeed`], [`DataError::Filter`].
    pub fn samples(
        &self,
        speed: Option<f64>,
        half_width: Option<usize>,
    ) -> Result<Vec<Sample>, DataError> {
        let s = self.t.len();
        let u: Vec<f64> = match (&self.u, speed) {
            (Some(u), _) => u.clone(),
            (None, Some(v)) => vec![v; s],
            (None, None) => {
                return Err(DataError::NoSpeed {
                    path: self.source.clone(),
                });
            }
        };
        if let (Some(qd), Some(qdd)) = (&self.qd, &self.qdd) {
            return Ok((0..s)
                .map(|k| Sample {
                    t: self.t[k],
                    q: self.q[k].clone(),
                    qd: qd[k].clone(),
                    qdd: qdd[k].clone(),
                    u: u[k],
                    tau: self.tau[k].clone(),
                })
                .collect());
        }
        let n = self.q.first().map_or(0, Vec::len);
        let dt = if s > 1 {
            (self.t[s - 1] - self.t[0]) / (s - 1) as f64
        } else {
            1.0
        };
        let h = half_width.unwrap_or_else(|| filter::default_half_width(dt));
        let mut joints = Vec::with_capacity(n);
        for j in 0..n {
            let q: Vec<f64> = self.q.iter().map(|r| r[j]).collect();
            joints.push(filter::differentiate(&self.t, &q, h).map_err(|source| {
                DataError::Filter {
                    path: self.source.clone(),
                    source,
                }
            })?);
        }
        Ok((h..s - h)
            .enumerate()
            .map(|(k, c)| Sample {
                t: self.t[c],
                q: joints.iter().map(|x| x.0[k]).collect(),
                qd: match &self.qd {
                    Some(qd) => qd[c].clone(),
                    None => joints.iter().map(|x| x.1[k]).collect(),
                },
                qdd: match &self.qdd {
                    Some(qdd) => qdd[c].clone(),
                    None => joints.iter().map(|x| x.2[k]).collect(),
                },
                u: u[c],
                tau: self.tau[c].clone(),
            })
            .collect())
    }
}

/// Writes samples as CSV text with columns t, q, qd, qdd, U, tau (the format [`parse`]
/// reads); `tau` columns only when `with_torque`.
pub fn to_csv(samples: &[Sample], with_torque: bool) -> String {
    use std::fmt::Write;
    let n = samples.first().map_or(0, |s| s.q.len());
    let mut out = String::from("t");
    for prefix in ["q", "qd", "qdd"] {
        for j in 1..=n {
            let _ = write!(out, ",{prefix}{j}");
        }
    }
    out.push_str(",U");
    if with_torque {
        for j in 1..=n {
            let _ = write!(out, ",tau{j}");
        }
    }
    out.push('\n');
    for s in samples {
        let _ = write!(out, "{:e}", s.t);
        for v in [&s.q, &s.qd, &s.qdd] {
            for x in v {
                let _ = write!(out, ",{x:e}");
            }
        }
        let _ = write!(out, ",{:e}", s.u);
        if with_torque {
            for x in &s.tau {
                let _ = write!(out, ",{x:e}");
            }
        }
        out.push('\n');
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn columns_in_any_order_with_optional_speed() {
        let text = "tau1,t,q1,U\n0.5,0,0.1,1.2\n0.6,0.1,0.2,1.3\n";
        let r = parse(text, "x.csv", 1).unwrap();
        assert_eq!(r.t, [0.0, 0.1]);
        assert_eq!(r.tau, [[0.5], [0.6]]);
        assert_eq!(r.u, Some(vec![1.2, 1.3]));
        assert!(r.qd.is_none());
    }

    #[test]
    fn bad_input_names_file_line_and_column() {
        let e = parse("t,q1,tau1\n0,0.1,0.5\n0.1,nan,0.2\n", "d.csv", 1).unwrap_err();
        assert_eq!(
            e.to_string(),
            "d.csv: line 3: column `q1`: `nan` is not a finite number"
        );
        let e = parse("t,q1,tau1\n0,0.1,0.5\n0,0.2,0.2\n", "d.csv", 1).unwrap_err();
        assert!(
            e.to_string()
                .starts_with("d.csv: line 3: t = 0 s does not increase")
        );
        let e = parse("t,q1\n0,0.1\n", "d.csv", 1).unwrap_err();
        assert!(e.to_string().contains("missing column `tau1`"), "{e}");
        let e = parse("t,q1,tau1,q3\n", "d.csv", 2).unwrap_err();
        assert!(e.to_string().contains("`q3`"), "{e}");
        let e = parse("t,q1,q2,tau1,tau2,qd1\n", "d.csv", 2).unwrap_err();
        assert!(e.to_string().contains("missing column `qd2`"), "{e}");
        let r = parse("t,q1,tau1\n0,0,0\n", "d.csv", 1).unwrap();
        assert!(matches!(
            r.samples(None, None),
            Err(DataError::NoSpeed { .. })
        ));
    }

    #[test]
    fn csv_round_trip() {
        let s = vec![Sample {
            t: 0.25,
            q: vec![0.1, -0.2],
            qd: vec![1.0, 2.0],
            qdd: vec![-3.0, 4.5],
            u: 1.1,
            tau: vec![7.0, -8.0],
        }];
        let r = parse(&to_csv(&s, true), "x", 2).unwrap();
        assert_eq!(r.samples(None, None).unwrap(), s);
    }
}
