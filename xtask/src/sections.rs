//! Reading back the full sections that only a long run rewrites (docs/coverage.md's full
//! section, docs/crowdnav.md's full table, docs/pedestrians.md's AR, RBF and BP sections).
//!
//! A check cannot afford to rerun them, so it reads their figures back: each document's
//! module parses its tables into the figures its builder prints, renders the section again
//! from them with the builder's own formatting (which must give the committed text: headers,
//! labels in the code's order, the stated setup), and then tests what the figures must obey:
//! derived columns follow from the columns they are derived from, by the builder's rule and
//! to within the printed precision, and every figure a cheap run can give equals that run's.

use std::fmt;

/// A markdown table: its header cells and its rows' cells (the separator line dropped).
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    /// The header's cells.
    pub header: Vec<String>,
    /// Each row's cells.
    pub rows: Vec<Vec<String>>,
}

/// A line's cells, trimmed, without the outer pipes.
fn cells(line: &str) -> Vec<String> {
    let inner = line.trim().trim_start_matches('|').trim_end_matches('|');
    inner.split('|').map(|c| c.trim().to_string()).collect()
}

/// Every table of `text`, in order: runs of lines starting with `|`, the first its header.
pub fn tables(text: &str) -> Vec<Table> {
    let mut out = Vec::new();
    let mut current: Option<Table> = None;
    for line in text.lines() {
        if !line.trim_start().starts_with('|') {
            out.extend(current.take());
            continue;
        }
        let row = cells(line);
        match &mut current {
            None => {
                current = Some(Table {
                    header: row,
                    rows: Vec::new(),
                })
            }
            Some(_) if row.iter().all(|c| c.chars().all(|ch| ch == '-')) => {}
            Some(t) => t.rows.push(row),
        }
    }
    out.extend(current);
    out
}

/// What is wrong with a section, one sentence each.
#[derive(Debug, Default, Clone, PartialEq)]
pub struct Problems(pub Vec<String>);

impl Problems {
    /// Adds `message` unless `ok`.
    pub fn check(&mut self, ok: bool, message: impl FnOnce() -> String) {
        if !ok {
            self.0.push(message());
        }
    }

    /// Adds a problem unless `section` is exactly `rebuilt`, what the builder writes from the
    /// figures read back from it (exactly: figures read back print as they were printed).
    pub fn check_rendered(&mut self, section: &str, rebuilt: &str) {
        let (section, rebuilt) = (section.trim(), rebuilt.trim());
        self.check(section == rebuilt, || {
            format!(
                "the text is not what the builder writes from its own figures: {}",
                first_difference(section, rebuilt)
            )
        });
    }

    /// Adds a problem.
    pub fn push(&mut self, message: String) {
        self.0.push(message);
    }

    /// Whether nothing is wrong.
    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }
}

impl fmt::Display for Problems {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for p in &self.0 {
            writeln!(f, "- {p}")?;
        }
        Ok(())
    }
}

/// A printed figure: `None` for "n/a", else the number (an error names the cell).
pub fn figure(cell: &str) -> Result<Option<f64>, String> {
    let c = cell.trim();
    if c == "n/a" {
        return Ok(None);
    }
    c.parse::<f64>()
        .map(Some)
        .map_err(|_| format!("`{cell}` is not a figure"))
}

/// A printed figure that must be there.
pub fn number(cell: &str) -> Result<f64, String> {
    figure(cell)?.ok_or_else(|| format!("`{cell}`: a figure expected, not n/a"))
}

/// A printed count.
pub fn count(cell: &str) -> Result<u64, String> {
    cell.trim()
        .parse()
        .map_err(|_| format!("`{cell}` is not a count"))
}

/// Two figures separated by ` / ` (either may be "n/a").
pub fn pair(cell: &str) -> Result<(Option<f64>, Option<f64>), String> {
    let (a, b) = cell
        .split_once(" / ")
        .ok_or_else(|| format!("`{cell}` is not `a / b`"))?;
    Ok((figure(a)?, figure(b)?))
}

/// Whether `printed` (shown to within `unit`, its last digit) is `exact` rounded: they differ
/// by at most half a unit, and a hair for binary rounding.
pub fn shows(printed: f64, exact: f64, unit: f64) -> bool {
    (printed - exact).abs() <= 0.5 * unit * (1.0 + 1e-6) + 1e-12
}

/// A table's cells by row, checked against the labels the code puts in its first
/// `labels[0].len()` columns, row by row.
pub fn labelled<'t>(
    table: &'t Table,
    what: &str,
    labels: &[Vec<String>],
) -> Result<Vec<&'t [String]>, String> {
    if table.rows.len() != labels.len() {
        return Err(format!(
            "{what}: {} rows, the code writes {}",
            table.rows.len(),
            labels.len()
        ));
    }
    table
        .rows
        .iter()
        .zip(labels)
        .enumerate()
        .map(|(i, (row, want))| {
            let k = want.len();
            if row.len() < k || row[..k] != want[..] {
                return Err(format!(
                    "{what}, row {}: labelled {:?}, the code writes {want:?}",
                    i + 1,
                    row.get(..k.min(row.len())).unwrap_or_default()
                ));
            }
            Ok(&row[k..])
        })
        .collect()
}

/// The first line where `a` and `b` differ, both sides shown (for a check's message).
pub fn first_difference(a: &str, b: &str) -> String {
    let (mut la, mut lb) = (a.lines(), b.lines());
    for n in 1.. {
        match (la.next(), lb.next()) {
            (None, None) => return "no line differs".into(),
            (x, y) if x == y => continue,
            (x, y) => {
                return format!(
                    "line {n}: committed `{}`, rebuilt `{}`",
                    x.unwrap_or("(end)"),
                    y.unwrap_or("(end)")
                );
            }
        }
    }
    unreachable!("the loop returns")
}

/// `text` with one cell replaced by `f(cell)`: in the `table`-th table (from 0), the `row`-th
/// row after the separator, the `col`-th cell. `None` if there is no such cell. For the
/// checks' own tests: a figure altered in a copy must be caught.
pub fn with_cell(
    text: &str,
    (table, row, col): (usize, usize, usize),
    f: impl Fn(&str) -> String,
) -> Option<String> {
    let (mut t, mut r, mut inside, mut done) = (0, 0, false, false);
    let mut out = String::new();
    for line in text.split_inclusive('\n') {
        let is_row = line.trim_start().starts_with('|');
        if inside && !is_row {
            (t, r, inside) = (t + 1, 0, false);
        }
        let mut line = line.to_string();
        if is_row {
            if inside && t == table && r >= 2 && r - 2 == row {
                let mut c = cells(&line);
                let cell = c.get_mut(col)?;
                *cell = f(cell);
                line = format!("| {} |\n", c.join(" | "));
                done = true;
            }
            inside = true;
            r += 1;
        }
        out.push_str(&line);
    }
    done.then_some(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tables_are_read_back_with_their_cells() {
        let text =
            "intro\n\n| a | b |\n|---|---|\n| 1 | 2 / n/a |\n| x | 3 |\n\nafter\n| c |\n|---|\n";
        let t = tables(text);
        assert_eq!(t.len(), 2);
        assert_eq!(t[0].header, vec!["a", "b"]);
        assert_eq!(t[0].rows.len(), 2);
        assert_eq!(pair(&t[0].rows[0][1]), Ok((Some(2.0), None)));
        assert_eq!(t[1].rows.len(), 0);
        assert!(figure("1.2.3").is_err() && number("n/a").is_err() && count("1.5").is_err());
        let labels = vec![vec!["1".to_string()], vec!["y".to_string()]];
        assert!(labelled(&t[0], "t", &labels).is_err());
        let labels = vec![vec!["1".to_string()], vec!["x".to_string()]];
        assert_eq!(labelled(&t[0], "t", &labels).unwrap()[1], ["3".to_string()]);
        assert!(shows(95.9, 95.94, 0.1) && !shows(95.9, 95.96, 0.1));
        let changed = with_cell(text, (0, 1, 1), |c| format!("{c}0")).unwrap();
        assert_eq!(tables(&changed)[0].rows[1], vec!["x", "30"]);
        assert!(with_cell(text, (0, 2, 0), |c| c.into()).is_none());
        assert!(first_difference(text, &changed).starts_with("line 6:"));
    }
}
