//! Tables of already formatted cells, shared by the report (`report::document` renders
//! them as Markdown and HTML) and the commands' terminal output ([`Table::to_text`]).

/// A table: a caption, a header row and body rows of already formatted cells.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Table {
    /// One sentence saying what the table shows (and its units when they are common).
    pub caption: String,
    /// Column headings.
    pub header: Vec<String>,
    /// Body rows; each as long as `header`.
    pub rows: Vec<Vec<String>>,
}

impl Table {
    /// An empty table with a caption and column headings.
    pub fn new(caption: impl Into<String>, header: &[&str]) -> Self {
        Self {
            caption: caption.into(),
            header: header.iter().map(|h| (*h).to_owned()).collect(),
            rows: Vec::new(),
        }
    }

    /// An empty table whose headings are computed.
    pub fn with_header(caption: impl Into<String>, header: Vec<String>) -> Self {
        Self {
            caption: caption.into(),
            header,
            rows: Vec::new(),
        }
    }

    /// Adds a row.
    ///
    /// # Panics
    ///
    /// If the row's length differs from the header's (a programming error in the report).
    #[track_caller]
    pub fn row(&mut self, cells: Vec<String>) {
        assert_eq!(
            cells.len(),
            self.header.len(),
            "table `{}`: row of {} cells under {} headings",
            self.caption,
            cells.len(),
            self.header.len()
        );
        self.rows.push(cells);
    }
}

impl Table {
    /// The table as plain text for a terminal: the caption on its own line (none if empty),
    /// then the headings and the rows indented by two spaces, columns two spaces apart. The
    /// first column is left-aligned, and so is any column with a body cell that does not
    /// start like a number (a digit, a sign, `.`, `[` or `—`); the numeric columns are
    /// right-aligned, so numbers formatted to the same decimals line up at their last
    /// digit. Widths count characters, not bytes (`°`, `·`, `Δ` are one each).
    pub fn to_text(&self) -> String {
        let width = |s: &str| s.chars().count();
        let columns = self.header.len();
        let widths: Vec<usize> = (0..columns)
            .map(|c| {
                std::iter::once(&self.header)
                    .chain(&self.rows)
                    .map(|r| r.get(c).map_or(0, |s| width(s)))
                    .max()
                    .unwrap_or(0)
            })
            .collect();
        let numeric = |s: &String| {
            s.is_empty() || s.starts_with(|c: char| c.is_ascii_digit() || "+-−.[—".contains(c))
        };
        let right: Vec<bool> = (0..columns)
            .map(|c| c > 0 && self.rows.iter().all(|r| r.get(c).is_none_or(numeric)))
            .collect();
        let line = |cells: &[String]| {
            let mut out = String::from("  ");
            for (c, (cell, w)) in cells.iter().zip(&widths).enumerate() {
                let pad = " ".repeat(w - width(cell));
                if c > 0 {
                    out.push_str("  ");
                }
                if !right[c] {
                    out.push_str(cell);
                    out.push_str(&pad);
                } else {
                    out.push_str(&pad);
                    out.push_str(cell);
                }
            }
            out.truncate(out.trim_end().len());
            out.push('\n');
            out
        };
        let mut out = String::new();
        if !self.caption.is_empty() {
            out.push_str(&self.caption);
            out.push('\n');
        }
        out.push_str(&line(&self.header));
        for row in &self.rows {
            out.push_str(&line(row));
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::Table;

    #[test]
    fn text_aligns_by_characters_first_column_left_the_rest_right() {
        let mut t = Table::new("per joint", &["joint", "ΔP psi", "flow gpm"]);
        t.row(vec!["1".into(), "12.5".into(), "0.1234".into()]);
        t.row(vec!["hip°".into(), "1250.0".into(), "1.2".into()]);
        assert_eq!(
            t.to_text(),
            "per joint\n\
             \x20 joint  ΔP psi  flow gpm\n\
             \x20 1        12.5    0.1234\n\
             \x20 hip°   1250.0       1.2\n"
        );
    }

    #[test]
    fn text_columns_stay_left_aligned() {
        let mut t = Table::new("", &["id", "unit", "value"]);
        t.row(vec!["a".into(), "deg".into(), "-1.5".into()]);
        t.row(vec!["bb".into(), "body lengths".into(), "10.25".into()]);
        assert_eq!(
            t.to_text(),
            "  id  unit          value\n\
             \x20 a   deg            -1.5\n\
             \x20 bb  body lengths  10.25\n"
        );
    }

    #[test]
    fn text_without_a_caption_starts_with_the_headings() {
        let mut t = Table::new("", &["a", "b"]);
        t.row(vec!["x".into(), String::new()]);
        assert_eq!(t.to_text(), "  a  b\n  x\n");
    }
}
