//! `table:FILE.csv`: a piecewise-linear slope → multiplier or speed table.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use crate::cost::SlopeLimit;
use crate::functions::bounds::{max_of, move_range, slope_range};
use crate::functions::error::CostFnError;
use crate::move_cost::{CostUnit, MoveCost};

/// A bound of the relative rounding of one interpolated value: three operations on the row
/// values, and a division for a speed, each within one ulp.
const ROUNDING: f64 = 8.0 * f64::EPSILON;

/// The piece of a table from one row to the next: `value(x) = v + (x - x)·rate`.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Segment {
    /// The first row's slope (the unit of [`Table::column`]).
    x: f64,
    /// The first row's value.
    v: f64,
    /// `(v_next - v) / (x_next - x)`.
    rate: f64,
}

/// How the first column measures the slope.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SlopeColumn {
    /// A gradient `dh/ds` (header `slope`).
    Gradient,
    /// Percent, `100·dh/ds` (header `slope_pct`).
    Percent,
    /// Degrees, `atan(dh/ds)` (header `slope_deg`; the default without a header, as in
    /// `ArcGIS`'s vertical-factor tables).
    Degrees,
}

/// What the second column holds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ValueColumn {
    /// A cost multiplier per planar metre (header `multiplier`; the default): unit `cost`.
    Multiplier,
    /// A speed in km/h (header `speed_kmh`): time in seconds.
    SpeedKmh,
    /// A speed in m/s (header `speed_ms`): time in seconds.
    SpeedMs,
}

/// A slope table, as `ArcGIS`'s vertical-factor tables: rows `slope, value` with strictly
/// increasing slopes and values `> 0`, linearly interpolated between rows (in the table's own
/// slope unit and on the value as written, so a speed table interpolates speeds). Slopes
/// outside the first and last rows are **cut**: such moves are forbidden.
///
/// A move of slope `s` costs `ds·m(s)` for a multiplier table, `ds / v(s)` seconds for a
/// speed table. The least and largest cost per metre over a slope interval are at a row or at
/// an end of the interval, since the values are piecewise linear; they are computed exactly.
///
/// File format: text, one row per line, two numbers separated by a comma or blanks; `#`
/// starts a comment; an optional first line names the columns (`slope`, `slope_pct` or
/// `slope_deg`, then `multiplier`, `speed_kmh` or `speed_ms`). Without it the columns are
/// degrees and multipliers.
///
/// ```
/// use lstar_terrain::functions::Table;
/// use lstar_terrain::MoveCost;
///
/// let t = Table::parse("slope_pct,speed_kmh\n-20,3\n0,5\n20,2\n", "demo.csv").unwrap();
/// assert!((t.cost(100.0, 0.0) - 72.0).abs() < 1e-9); // 5 km/h
/// assert!((t.cost(100.0, 10.0) - 100.0 * 3.6 / 3.5).abs() < 1e-9); // 10 %: 3.5 km/h
/// assert!(!t.allows(100.0, 25.0)); // beyond the last row: cut
/// let err = Table::parse("0,1\n0,2\n", "bad.csv").unwrap_err();
/// assert!(err.to_string().contains("line 2"), "{err}");
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct Table {
    slope: SlopeColumn,
    value: ValueColumn,
    /// The rows' slopes in the unit [`Table::column`] computes: as written, but radians for a
    /// degree table (so that a move pays an `atan` and no conversion).
    xs: Arc<[f64]>,
    vs: Arc<[f64]>,
    /// The segments between rows, with their rates, so that a move pays no division.
    segments: Arc<[Segment]>,
    source: PathBuf,
}

fn header(line: &str) -> Option<(SlopeColumn, ValueColumn)> {
    let mut cols = fields(line);
    let slope = match cols.next()?.to_ascii_lowercase().as_str() {
        "slope" => SlopeColumn::Gradient,
        "slope_pct" => SlopeColumn::Percent,
        "slope_deg" => SlopeColumn::Degrees,
        _ => return None,
    };
    let value = match cols.next()?.to_ascii_lowercase().as_str() {
        "multiplier" => ValueColumn::Multiplier,
        "speed_kmh" => ValueColumn::SpeedKmh,
        "speed_ms" => ValueColumn::SpeedMs,
        _ => return None,
    };
    cols.next().is_none().then_some((slope, value))
}

/// Why the row `(x, v)` cannot follow a row of slope `prev` in a table whose slopes are
/// `slope`, if it cannot.
fn row_error(x: f64, v: f64, prev: Option<f64>, slope: SlopeColumn) -> Option<String> {
    if !x.is_finite() {
        return Some(format!("slope {x} is not finite"));
    }
    if let Some(prev) = prev.filter(|&prev| x <= prev) {
        return Some(format!("slope {x} is not above the previous row's {prev}"));
    }
    if !(v.is_finite() && v > 0.0) {
        return Some(format!("value {v} must be a finite number > 0"));
    }
    if slope == SlopeColumn::Degrees && !(x > -90.0 && x < 90.0) {
        return Some(format!("angle {x} must be within (-90, 90)"));
    }
    None
}

fn fields(line: &str) -> impl Iterator<Item = &str> {
    line.split(|c: char| c == ',' || c.is_whitespace())
        .filter(|f| !f.is_empty())
}

impl Table {
    /// Reads a table file.
    ///
    /// # Errors
    /// [`CostFnError::TableIo`] if the file cannot be read, else as [`Table::parse`].
    pub fn from_file(path: &Path) -> Result<Self, CostFnError> {
        let text = std::fs::read_to_string(path).map_err(|source| CostFnError::TableIo {
            path: path.to_path_buf(),
            source,
        })?;
        Self::parse(&text, path)
    }

    /// Parses a table; `source` names it in errors.
    ///
    /// # Errors
    /// [`CostFnError::Table`] naming the line: a row that is not two numbers, a slope not
    /// above the previous row's, a value that is not finite and `> 0`, an unknown header; or
    /// (line 0) fewer than two rows.
    pub fn parse(text: &str, source: impl AsRef<Path>) -> Result<Self, CostFnError> {
        let source = source.as_ref().to_path_buf();
        let fail = |line: usize, message: String| CostFnError::Table {
            path: source.clone(),
            line,
            message,
        };
        let (mut slope, mut value) = (SlopeColumn::Degrees, ValueColumn::Multiplier);
        let (mut xs, mut vs) = (Vec::new(), Vec::new());
        let mut seen_row = false;
        for (n, raw) in text.lines().enumerate() {
            let line_no = n + 1;
            let line = raw.split('#').next().unwrap_or("").trim();
            if line.is_empty() {
                continue;
            }
            let nums: Vec<&str> = fields(line).collect();
            let parsed: Option<Vec<f64>> = nums.iter().map(|f| f.parse().ok()).collect();
            let (x, v) = match parsed.as_deref() {
                Some(&[x, v]) => (x, v),
                _ if !seen_row && parsed.is_none() => {
                    (slope, value) = header(line).ok_or_else(|| {
                        fail(
                            line_no,
                            format!(
                                "expected a header `slope|slope_pct|slope_deg, \
                                 multiplier|speed_kmh|speed_ms` or two numbers, got `{line}`"
                            ),
                        )
                    })?;
                    seen_row = true;
                    continue;
                }
                _ => return Err(fail(line_no, format!("expected two numbers, got `{line}`"))),
            };
            seen_row = true;
            if let Some(message) = row_error(x, v, xs.last().copied(), slope) {
                return Err(fail(line_no, message));
            }
            xs.push(x);
            vs.push(v);
        }
        if xs.len() < 2 {
            return Err(fail(
                0,
                format!("a table needs at least two rows, found {}", xs.len()),
            ));
        }
        Ok(Self::from_rows(slope, value, xs, vs, source))
    }

    /// The table of the checked rows `(xs, vs)`, at least two, slopes in the file's unit.
    fn from_rows(
        slope: SlopeColumn,
        value: ValueColumn,
        mut xs: Vec<f64>,
        vs: Vec<f64>,
        source: PathBuf,
    ) -> Self {
        if slope == SlopeColumn::Degrees {
            for x in &mut xs {
                *x = x.to_radians();
            }
        }
        let segments: Vec<Segment> = (1..xs.len())
            .map(|i| Segment {
                x: xs[i - 1],
                v: vs[i - 1],
                rate: (vs[i] - vs[i - 1]) / (xs[i] - xs[i - 1]),
            })
            .collect();
        Self {
            slope,
            value,
            xs: xs.into(),
            vs: vs.into(),
            segments: segments.into(),
            source,
        }
    }

    /// The file the table came from.
    #[must_use]
    pub fn source(&self) -> &Path {
        &self.source
    }

    /// The slope `s = dh/ds` in the unit of `xs` (the first column's, radians for degrees).
    #[inline]
    fn column(&self, s: f64) -> f64 {
        match self.slope {
            SlopeColumn::Gradient => s,
            SlopeColumn::Percent => 100.0 * s,
            SlopeColumn::Degrees => s.atan(),
        }
    }

    /// The interpolated value at `x` (table unit), `x` within the rows.
    #[inline]
    fn value_at(&self, x: f64) -> f64 {
        // A linear scan: tables are short, and it beats a binary search on a handful of rows.
        let (first, rest) = self.segments.split_first().expect("two rows or more");
        let mut at = first;
        for segment in rest {
            if segment.x > x {
                break;
            }
            at = segment;
        }
        at.v + (x - at.x) * at.rate
    }

    /// Cost per planar metre from a table value.
    #[inline]
    fn per_value(&self, v: f64) -> f64 {
        match self.value {
            ValueColumn::Multiplier => v,
            ValueColumn::SpeedKmh => 3.6 / v,
            ValueColumn::SpeedMs => 1.0 / v,
        }
    }

    /// Cost per planar metre at slope `s`, inside the cut slopes.
    #[inline]
    #[must_use]
    pub fn per_metre(&self, s: f64) -> f64 {
        self.per_value(self.value_at(self.column(s)))
    }

    /// The cost per metre at the rows inside `[lo, hi]` (slopes) and at its ends, clipped to
    /// the table.
    fn candidates(&self, lo: f64, hi: f64) -> Vec<f64> {
        let (first, last) = (self.xs[0], self.xs[self.xs.len() - 1]);
        let (a, b) = (self.column(lo).max(first), self.column(hi).min(last));
        if a > b {
            return self.vs.iter().map(|&v| self.per_value(v)).collect();
        }
        let mut out = vec![
            self.per_value(self.value_at(a)),
            self.per_value(self.value_at(b)),
        ];
        for (&x, &v) in self.xs.iter().zip(self.vs.iter()) {
            if x >= a && x <= b {
                out.push(self.per_value(v));
            }
        }
        out
    }
}

impl MoveCost for Table {
    #[inline]
    fn cost(&self, ds: f64, dh: f64) -> f64 {
        ds * self.per_metre(dh / ds)
    }

    /// Inside the first and last rows' slopes.
    #[inline]
    fn allows(&self, ds: f64, dh: f64) -> bool {
        let x = self.column(dh / ds);
        x >= self.xs[0] && x <= self.xs[self.xs.len() - 1]
    }

    fn unit(&self) -> CostUnit {
        match self.value {
            ValueColumn::Multiplier => CostUnit::Cost,
            ValueColumn::SpeedKmh | ValueColumn::SpeedMs => CostUnit::Seconds,
        }
    }

    /// The least value at a row or an end of the range, less the rounding of the interpolation
    /// (a few ulps of the largest value), so that it bounds every move's cost to the last bit.
    fn min_cost_per_metre(&self, limit: SlopeLimit) -> f64 {
        let (lo, hi) = slope_range(limit);
        let candidates = self.candidates(lo, hi);
        let least = candidates.iter().copied().fold(f64::INFINITY, f64::min);
        least - ROUNDING * max_of(&candidates)
    }

    fn max_cost(&self, ds: f64, climb: f64, descent: f64) -> f64 {
        let (lo, hi) = move_range(ds, climb, descent);
        ds * max_of(&self.candidates(lo, hi)) * (1.0 + ROUNDING)
    }
}
