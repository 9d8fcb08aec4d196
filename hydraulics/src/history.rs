//! Torque and motion histories as CSV: one header line, then one sample per line.
//!
//! Columns (any order, names exact, SI units as the suffixes say): `t_s`, and for joints
//! 1..N `q{i}_rad`, `qd{i}_rad_s`, `tau{i}_nm`. N is the number of `q` columns; every
//! joint needs all three. Blank lines and lines starting with `#` are skipped; other
//! columns are ignored. The computed-torque simulation, or any logger, can write this.

use std::collections::HashMap;
use std::fmt::Write as _;
use std::path::Path;

use crate::error::HydraulicsError;
use crate::plant::History;

/// Parses CSV `text`; `source_name` (a path or `<stdin>`) names errors.
pub fn parse_csv(text: &str, source_name: &str) -> Result<History, HydraulicsError> {
    let error = |line: usize, problem: String| HydraulicsError::Csv {
        source_name: source_name.to_string(),
        line,
        problem,
    };
    let mut lines = text
        .lines()
        .enumerate()
        .map(|(k, l)| (k + 1, l.trim()))
        .filter(|(_, l)| !l.is_empty() && !l.starts_with('#'));
    let (header_line, header) = lines.next().ok_or_else(|| {
        error(
            1,
            "no header line (t_s, q1_rad, …, qd1_rad_s, …, tau1_nm, …)".into(),
        )
    })?;
    let names: Vec<&str> = header.split(',').map(str::trim).collect();
    let mut index: HashMap<&str, usize> = HashMap::new();
    for (k, name) in names.iter().enumerate() {
        if index.insert(name, k).is_some() {
            return Err(error(header_line, format!("column {name} appears twice")));
        }
    }
    let column = |name: &str| {
        index
            .get(name)
            .copied()
            .ok_or_else(|| error(header_line, format!("missing column {name}")))
    };
    let t_col = column("t_s")?;
    let joints = (1..)
        .take_while(|i| index.contains_key(format!("q{i}_rad").as_str()))
        .count();
    if joints == 0 {
        return Err(error(header_line, "missing column q1_rad".into()));
    }
    let cols = |prefix: &str, suffix: &str| -> Result<Vec<usize>, HydraulicsError> {
        (1..=joints)
            .map(|i| column(&format!("{prefix}{i}_{suffix}")))
            .collect()
    };
    let (q_cols, qd_cols, tau_cols) = (cols("q", "rad")?, cols("qd", "rad_s")?, cols("tau", "nm")?);
    let mut history = History::default();
    for (line, text) in lines {
        let values = text
            .split(',')
            .map(str::trim)
            .enumerate()
            .map(|(k, v)| {
                v.parse::<f64>()
                    .ok()
                    .filter(|x| x.is_finite())
                    .ok_or_else(|| {
                        error(
                            line,
                            format!(
                                "column {}: {v:?} is not a finite number",
                                names.get(k).unwrap_or(&"?")
                            ),
                        )
                    })
            })
            .collect::<Result<Vec<f64>, _>>()?;
        if values.len() != names.len() {
            return Err(error(
                line,
                format!("{} values for {} columns", values.len(), names.len()),
            ));
        }
        let pick = |cols: &[usize]| cols.iter().map(|&c| values[c]).collect::<Vec<f64>>();
        history.t.push(values[t_col]);
        history.q.push(pick(&q_cols));
        history.qd.push(pick(&qd_cols));
        history.tau.push(pick(&tau_cols));
    }
    if history.t.is_empty() {
        return Err(error(header_line, "no samples after the header".into()));
    }
    history.validate(joints)?;
    Ok(history)
}

/// Reads and parses the CSV file at `path`.
pub fn read_csv(path: &Path) -> Result<History, HydraulicsError> {
    let text = std::fs::read_to_string(path).map_err(|e| HydraulicsError::Io {
        path: path.display().to_string(),
        problem: e.to_string(),
    })?;
    parse_csv(&text, &path.display().to_string())
}

/// Writes `history` as CSV in the column layout [`parse_csv`] reads (full `f64` precision,
/// so a round trip is exact).
pub fn to_csv(history: &History) -> String {
    let joints = history.q.first().map_or(0, Vec::len);
    let mut out = String::from("t_s");
    for (prefix, suffix) in [("q", "rad"), ("qd", "rad_s"), ("tau", "nm")] {
        for i in 1..=joints {
            let _ = write!(out, ",{prefix}{i}_{suffix}");
        }
    }
    out.push('\n');
    for k in 0..history.t.len() {
        let _ = write!(out, "{:?}", history.t[k]);
        for row in [&history.q[k], &history.qd[k], &history.tau[k]] {
            for v in row {
                let _ = write!(out, ",{v:?}");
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
    fn columns_are_found_by_name_in_any_order() {
        let text = "# a comment\n\
                    tau1_nm, t_s, q1_rad, extra, qd1_rad_s, q2_rad, qd2_rad_s, tau2_nm\n\
                    \n\
                    1.5, 0.0, 0.1, 9, 0.2, 0.3, 0.4, -2.5\n\
                    1.0, 0.01, 0.11, 9, 0.21, 0.31, 0.41, -2e0\n";
        let h = parse_csv(text, "test.csv").unwrap();
        assert_eq!(h.t, vec![0.0, 0.01]);
        assert_eq!(h.q, vec![vec![0.1, 0.3], vec![0.11, 0.31]]);
        assert_eq!(h.qd, vec![vec![0.2, 0.4], vec![0.21, 0.41]]);
        assert_eq!(h.tau, vec![vec![1.5, -2.5], vec![1.0, -2.0]]);
    }

    #[test]
    fn writing_then_reading_is_exact() {
        let h = History {
            t: vec![0.0, 0.1, 0.2],
            q: vec![vec![0.1, -1.0 / 3.0]; 3],
            qd: vec![vec![std::f64::consts::PI, 1e-300]; 3],
            tau: vec![vec![-7.25, 1e20]; 3],
        };
        assert_eq!(parse_csv(&to_csv(&h), "round trip").unwrap(), h);
    }

    #[test]
    fn errors_name_the_line_and_the_problem() {
        let e = parse_csv("t_s,q1_rad,qd1_rad_s\n0,0,0\n", "a.csv").unwrap_err();
        assert_eq!(e.to_string(), "a.csv:1: missing column tau1_nm");
        let e = parse_csv(
            "t_s,q1_rad,qd1_rad_s,tau1_nm\n0,0,0,0\n0.1,x,0,0\n",
            "b.csv",
        )
        .unwrap_err();
        assert_eq!(
            e.to_string(),
            "b.csv:3: column q1_rad: \"x\" is not a finite number"
        );
        let e = parse_csv("t_s,q1_rad,qd1_rad_s,tau1_nm\n0,0,0\n", "c.csv").unwrap_err();
        assert_eq!(e.to_string(), "c.csv:2: 3 values for 4 columns");
        let e = parse_csv("t_s,q1_rad,qd1_rad_s,tau1_nm\n0,0,0,0\n0,0,0,0\n", "d.csv").unwrap_err();
        assert!(matches!(e, HydraulicsError::History { sample: 2, .. }));
        assert!(parse_csv("", "e.csv").is_err());
        assert!(parse_csv("t_s,q1_rad,qd1_rad_s,tau1_nm\n", "f.csv").is_err());
        assert!(parse_csv("t_s,q1_rad,qd1_rad_s,tau1_nm\n0,NaN,0,0\n", "g.csv").is_err());
    }
}
