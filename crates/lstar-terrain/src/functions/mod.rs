//! Named cost functions from the literature, each a [`MoveCost`], and the registry that builds
//! one from a name such as `tobler`, `rwalk:a=0.8,b=7` or `table:vf.csv`.
//!
//! Every function is one file here, with its formula, its source and the package it was
//! checked against. [`CostFunction::parse`] reads `NAME[:k=v,…]`; [`FUNCTIONS`] lists the
//! names with their units and sources (for `lstar costs`). A search is monomorphised on the
//! chosen function: [`CostFunction::with_cost`] calls a [`CostVisitor`] once with the concrete
//! type, so no move pays for a `match`.
//!
//! ```
//! use lstar_terrain::functions::{CostFunction, CostVisitor};
//! use lstar_terrain::{CostUnit, MoveCost};
//!
//! let f: CostFunction = "herzog-vehicle:s_crit=8".parse().unwrap();
//! assert_eq!(f.unit(), CostUnit::Cost);
//!
//! // Monomorphised use: the visitor gets the concrete function.
//! struct CostOf(f64, f64);
//! impl CostVisitor<f64> for CostOf {
//!     fn visit<C: MoveCost + 'static>(self, cost: C) -> f64 {
//!         cost.cost(self.0, self.1)
//!     }
//! }
//! assert!((f.with_cost(CostOf(10.0, 0.8)) - 20.0).abs() < 1e-12); // 8 %: twice the flat cost
//!
//! let err = "hiking".parse::<CostFunction>().unwrap_err().to_string();
//! assert!(err.contains("tobler") && err.contains("rwalk"), "{err}");
//! assert!("herzog-vehicle:s_crit=0".parse::<CostFunction>().is_err());
//! ```

/// [`MoveCost`] for a function of the slope alone, with an inherent `per_metre(s)`: a move
/// costs `ds · per_metre(dh / ds)`. `min` is the least cost per metre on the slopes `[lo, hi]`
/// a limit allows (either end may be infinite); `max`, the largest on the finite `[lo, hi]` of
/// one move, defaults to the larger end (for a function that falls, then rises).
macro_rules! slope_function_cost {
    (
        $ty:ty, $unit:ident,
        min: |$this:ident, $lo:pat_param, $hi:pat_param| $min:expr
        $(, max: |$mthis:ident, $mlo:ident, $mhi:ident| $max:expr)? $(,)?
    ) => {
        impl $crate::move_cost::MoveCost for $ty {
            #[inline]
            fn cost(&self, ds: f64, dh: f64) -> f64 {
                ds * self.per_metre(dh / ds)
            }

            fn unit(&self) -> $crate::move_cost::CostUnit {
                $crate::move_cost::CostUnit::$unit
            }

            fn min_cost_per_metre(&self, limit: $crate::cost::SlopeLimit) -> f64 {
                let $this = self;
                let ($lo, $hi) = $crate::functions::bounds::slope_range(limit);
                $min
            }

            fn max_cost(&self, ds: f64, climb: f64, descent: f64) -> f64 {
                let (lo, hi) = $crate::functions::bounds::move_range(ds, climb, descent);
                ds * slope_function_cost!(@max self, lo, hi $(, |$mthis, $mlo, $mhi| $max)?)
            }
        }
    };
    (@max $self:ident, $lo:ident, $hi:ident) => {
        $crate::functions::bounds::max_of(&[$self.per_metre($lo), $self.per_metre($hi)])
    };
    (@max $self:ident, $lo:ident, $hi:ident, |$mthis:ident, $mlo:ident, $mhi:ident| $max:expr) => {{
        let ($mthis, $mlo, $mhi) = ($self, $lo, $hi);
        $max
    }};
}

mod bounds;
mod campbell2019;
mod error;
mod format;
mod herzog;
mod herzog_vehicle;
mod irmischer_clarke;
mod llobera_sluckin;
mod marquez_perez;
mod naismith_langmuir;
mod rwalk;
mod table;
mod tobler;

use core::fmt;
use core::str::FromStr;
use std::path::Path;

pub use campbell2019::Campbell2019;
pub use error::CostFnError;
pub use format::format_cost;
pub use herzog::Herzog;
pub use herzog_vehicle::HerzogVehicle;
pub use irmischer_clarke::IrmischerClarke;
pub use llobera_sluckin::LloberaSluckin;
pub use marquez_perez::MarquezPerez;
pub use naismith_langmuir::NaismithLangmuir;
pub use rwalk::Rwalk;
pub use table::{SlopeColumn, Table, ValueColumn};
pub use tobler::Tobler;

use crate::cost::SlopeCost;
use crate::move_cost::{CostUnit, MoveCost};

/// One entry of the registry, for listings.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct CostInfo {
    /// The name `--cost` takes.
    pub name: &'static str,
    /// The unit of its costs.
    pub unit: &'static str,
    /// Its parameters, `key=default`, or empty.
    pub params: &'static str,
    /// What it computes, in a few words.
    pub summary: &'static str,
    /// The paper it comes from.
    pub source: &'static str,
}

/// The named functions, in the order `lstar costs` lists them.
pub const FUNCTIONS: &[CostInfo] = &[
    CostInfo {
        name: "slope",
        unit: "cost",
        params: "up_weight=1,down_weight=0",
        summary: "the default: ds + up_weight·climb + down_weight·descent",
        source: "the founding L* paper's slope-limited model",
    },
    CostInfo {
        name: "tobler",
        unit: "s",
        params: "",
        summary: "walking time, 6·exp(−3.5·|s+0.05|) km/h",
        source: "Tobler 1993",
    },
    CostInfo {
        name: "tobler-offpath",
        unit: "s",
        params: "",
        summary: "walking time off path, Tobler × 0.6",
        source: "Tobler 1993",
    },
    CostInfo {
        name: "marquez-perez",
        unit: "s",
        params: "",
        summary: "modified Tobler, 4.8·exp(−5.3·|0.7·s+0.03|) km/h",
        source: "Márquez-Pérez et al. 2017",
    },
    CostInfo {
        name: "naismith-langmuir",
        unit: "s",
        params: "",
        summary: "0.72 s/m + 6 s/m climbed, Langmuir's descent corrections",
        source: "Naismith 1892, Langmuir 1984",
    },
    CostInfo {
        name: "rwalk",
        unit: "s",
        params: "a=0.72,b=6.0,c=1.9998,d=-1.9998,slope_factor=-0.2125",
        summary: "GRASS r.walk: a·ΔS + b·Δh up, c·Δh moderate down, d·Δh steep down",
        source: "GRASS GIS r.walk; Aitken 1977, Langmuir 1984",
    },
    CostInfo {
        name: "irmischer-clarke",
        unit: "s",
        params: "",
        summary: "walking speed on road, 0.11 + exp(−(S+5)²/1800) m/s, S in %",
        source: "Irmischer & Clarke 2018",
    },
    CostInfo {
        name: "irmischer-clarke-offpath",
        unit: "s",
        params: "",
        summary: "walking speed off road, 0.11 + 0.67·exp(−(S+2)²/1800) m/s",
        source: "Irmischer & Clarke 2018",
    },
    CostInfo {
        name: "llobera-sluckin",
        unit: "kJ",
        params: "",
        summary: "metabolic energy, 2.635 + 17.37s + 42.37s² − 21.43s³ + 14.93s⁴ kJ/m",
        source: "Llobera & Sluckin 2007",
    },
    CostInfo {
        name: "herzog",
        unit: "cost",
        params: "",
        summary: "energy of walking, sixth-degree fit to Minetti et al. 2002",
        source: "Herzog 2010/2013",
    },
    CostInfo {
        name: "herzog-vehicle",
        unit: "cost",
        params: "s_crit=12",
        summary: "wheeled vehicles, 1 + (100·|s|/s_crit)², s_crit in %",
        source: "Herzog 2013",
    },
    CostInfo {
        name: "campbell2019",
        unit: "s",
        params: "",
        summary: "travel rate, Lorentz curve in degrees, median coefficients",
        source: "Campbell et al. 2019",
    },
    CostInfo {
        name: "table",
        unit: "cost or s",
        params: "FILE.csv",
        summary: "piecewise-linear slope → multiplier or speed table, cut slopes",
        source: "ArcGIS vertical factor tables",
    },
];

/// A cost function chosen by name: one variant per entry of [`FUNCTIONS`].
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub enum CostFunction {
    /// `slope[:up_weight=…,down_weight=…]`: the default, [`SlopeCost`].
    Slope(SlopeCost),
    /// `tobler`.
    Tobler(Tobler),
    /// `tobler-offpath`.
    ToblerOffpath(Tobler),
    /// `marquez-perez`.
    MarquezPerez(MarquezPerez),
    /// `naismith-langmuir`.
    NaismithLangmuir(NaismithLangmuir),
    /// `rwalk[:a=…,b=…,c=…,d=…,slope_factor=…]`.
    Rwalk(Rwalk),
    /// `irmischer-clarke`.
    IrmischerClarke(IrmischerClarke),
    /// `irmischer-clarke-offpath`.
    IrmischerClarkeOffpath(IrmischerClarke),
    /// `llobera-sluckin`.
    LloberaSluckin(LloberaSluckin),
    /// `herzog`.
    Herzog(Herzog),
    /// `herzog-vehicle[:s_crit=…]`.
    HerzogVehicle(HerzogVehicle),
    /// `campbell2019`.
    Campbell2019(Campbell2019),
    /// `table:FILE`.
    Table(Table),
}

/// What to do with the concrete function: called once, monomorphised on its type.
pub trait CostVisitor<R> {
    /// Runs with the concrete function.
    fn visit<C: MoveCost + 'static>(self, cost: C) -> R;
}

/// The `k=v` pairs of a specification, checked against the keys a function takes.
fn params<'s>(
    function: &'static str,
    text: Option<&'s str>,
    accepted: &'static [&'static str],
) -> Result<Vec<(&'s str, f64)>, CostFnError> {
    let listed = if accepted.is_empty() {
        "none".to_string()
    } else {
        accepted.join(", ")
    };
    let mut out: Vec<(&str, f64)> = Vec::new();
    for pair in text
        .unwrap_or("")
        .split(',')
        .filter(|p| !p.trim().is_empty())
    {
        let (key, value) = pair.split_once('=').unwrap_or((pair, ""));
        let (key, value) = (key.trim(), value.trim());
        if !accepted.contains(&key) {
            return Err(CostFnError::UnknownParameter {
                function,
                key: key.to_string(),
                accepted: listed.clone(),
            });
        }
        let bad = |expected| CostFnError::BadParameter {
            function,
            key: key.to_string(),
            value: value.to_string(),
            expected,
        };
        if out.iter().any(|(k, _)| *k == key) {
            return Err(bad("each parameter once"));
        }
        let v: f64 = value.parse().map_err(|_| bad("a number"))?;
        if !v.is_finite() {
            return Err(bad("a finite number"));
        }
        out.push((key, v));
    }
    Ok(out)
}

fn rwalk_from(text: Option<&str>) -> Result<Rwalk, CostFnError> {
    const KEYS: &[&str] = &["a", "b", "c", "d", "slope_factor"];
    let mut r = Rwalk::default();
    for (key, v) in params("rwalk", text, KEYS)? {
        match key {
            "a" => r.a = v,
            "b" => r.b = v,
            "c" => r.c = v,
            "d" => r.d = v,
            _ => r.slope_factor = v,
        }
    }
    r.check()
        .map_err(|(key, expected)| CostFnError::BadParameter {
            function: "rwalk",
            key: key.to_string(),
            value: text.unwrap_or("").to_string(),
            expected,
        })?;
    Ok(r)
}

fn slope_from(text: Option<&str>) -> Result<SlopeCost, CostFnError> {
    let mut f = SlopeCost::default();
    for (key, v) in params("slope", text, &["up_weight", "down_weight"])? {
        if v < 0.0 {
            return Err(CostFnError::BadParameter {
                function: "slope",
                key: key.to_string(),
                value: v.to_string(),
                expected: "a weight >= 0",
            });
        }
        if key == "up_weight" {
            f.up_weight = v;
        } else {
            f.down_weight = v;
        }
    }
    Ok(f)
}

fn vehicle_from(text: Option<&str>) -> Result<HerzogVehicle, CostFnError> {
    let mut s_crit = 12.0;
    for (_, v) in params("herzog-vehicle", text, &["s_crit"])? {
        s_crit = v;
    }
    HerzogVehicle::new(s_crit).ok_or_else(|| CostFnError::BadParameter {
        function: "herzog-vehicle",
        key: "s_crit".to_string(),
        value: s_crit.to_string(),
        expected: "a critical slope in percent, > 0",
    })
}

impl CostFunction {
    /// Parses `NAME[:k=v,…]` (or `table:FILE`), reading a table file if named.
    ///
    /// # Errors
    /// [`CostFnError`]: an unknown name (the message lists the known ones), an unknown
    /// parameter, a value that is not a finite number or out of range, a table that cannot be
    /// read or has a bad line.
    pub fn parse(spec: &str) -> Result<Self, CostFnError> {
        let spec = spec.trim();
        let (name, rest) = match spec.split_once(':') {
            Some((n, r)) => (n.trim(), Some(r)),
            None => (spec, None),
        };
        let name = name.to_ascii_lowercase();
        let plain = |f: &'static str, v: Self| params(f, rest, &[]).map(|_| v);
        match name.as_str() {
            "slope" => Ok(Self::Slope(slope_from(rest)?)),
            "tobler" => plain("tobler", Self::Tobler(Tobler::on_path())),
            "tobler-offpath" => plain("tobler-offpath", Self::ToblerOffpath(Tobler::off_path())),
            "marquez-perez" => plain("marquez-perez", Self::MarquezPerez(MarquezPerez)),
            "naismith-langmuir" => plain(
                "naismith-langmuir",
                Self::NaismithLangmuir(NaismithLangmuir),
            ),
            "rwalk" => Ok(Self::Rwalk(rwalk_from(rest)?)),
            "irmischer-clarke" => plain(
                "irmischer-clarke",
                Self::IrmischerClarke(IrmischerClarke::on_road()),
            ),
            "irmischer-clarke-offpath" => plain(
                "irmischer-clarke-offpath",
                Self::IrmischerClarkeOffpath(IrmischerClarke::off_road()),
            ),
            "llobera-sluckin" => plain("llobera-sluckin", Self::LloberaSluckin(LloberaSluckin)),
            "herzog" => plain("herzog", Self::Herzog(Herzog)),
            "herzog-vehicle" => Ok(Self::HerzogVehicle(vehicle_from(rest)?)),
            "campbell2019" => plain("campbell2019", Self::Campbell2019(Campbell2019)),
            "table" => match rest.map(str::trim).filter(|p| !p.is_empty()) {
                Some(path) => Ok(Self::Table(Table::from_file(Path::new(path))?)),
                None => Err(CostFnError::BadParameter {
                    function: "table",
                    key: "FILE".to_string(),
                    value: String::new(),
                    expected: "a file name: table:FILE.csv",
                }),
            },
            _ => Err(CostFnError::UnknownFunction {
                name: name.clone(),
                known: known_names(),
            }),
        }
    }

    /// The registry name.
    #[must_use]
    pub fn name(&self) -> &'static str {
        match self {
            Self::Slope(_) => "slope",
            Self::Tobler(_) => "tobler",
            Self::ToblerOffpath(_) => "tobler-offpath",
            Self::MarquezPerez(_) => "marquez-perez",
            Self::NaismithLangmuir(_) => "naismith-langmuir",
            Self::Rwalk(_) => "rwalk",
            Self::IrmischerClarke(_) => "irmischer-clarke",
            Self::IrmischerClarkeOffpath(_) => "irmischer-clarke-offpath",
            Self::LloberaSluckin(_) => "llobera-sluckin",
            Self::Herzog(_) => "herzog",
            Self::HerzogVehicle(_) => "herzog-vehicle",
            Self::Campbell2019(_) => "campbell2019",
            Self::Table(_) => "table",
        }
    }

    /// The unit of its costs.
    #[must_use]
    pub fn unit(&self) -> CostUnit {
        struct Unit;
        impl CostVisitor<CostUnit> for Unit {
            fn visit<C: MoveCost + 'static>(self, cost: C) -> CostUnit {
                cost.unit()
            }
        }
        self.with_cost(Unit)
    }

    /// Calls `visitor` with the concrete function (one `match`, then monomorphised code).
    pub fn with_cost<R>(&self, visitor: impl CostVisitor<R>) -> R {
        match self.clone() {
            Self::Slope(f) => visitor.visit(f),
            Self::Tobler(f) | Self::ToblerOffpath(f) => visitor.visit(f),
            Self::MarquezPerez(f) => visitor.visit(f),
            Self::NaismithLangmuir(f) => visitor.visit(f),
            Self::Rwalk(f) => visitor.visit(f),
            Self::IrmischerClarke(f) | Self::IrmischerClarkeOffpath(f) => visitor.visit(f),
            Self::LloberaSluckin(f) => visitor.visit(f),
            Self::Herzog(f) => visitor.visit(f),
            Self::HerzogVehicle(f) => visitor.visit(f),
            Self::Campbell2019(f) => visitor.visit(f),
            Self::Table(f) => visitor.visit(f),
        }
    }
}

/// The registry names, comma-separated (`table:FILE` for tables).
fn known_names() -> String {
    FUNCTIONS
        .iter()
        .map(|f| {
            if f.name == "table" {
                "table:FILE".to_string()
            } else {
                f.name.to_string()
            }
        })
        .collect::<Vec<_>>()
        .join(", ")
}

impl FromStr for CostFunction {
    type Err = CostFnError;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Self::parse(s)
    }
}

/// The specification that parses back to the same function.
impl fmt::Display for CostFunction {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Rwalk(r) if *r != Rwalk::default() => write!(
                f,
                "rwalk:a={},b={},c={},d={},slope_factor={}",
                r.a, r.b, r.c, r.d, r.slope_factor
            ),
            Self::Slope(s) if *s != SlopeCost::default() => write!(
                f,
                "slope:up_weight={},down_weight={}",
                s.up_weight, s.down_weight
            ),
            Self::HerzogVehicle(v) => write!(f, "herzog-vehicle:s_crit={}", v.s_crit()),
            Self::Table(t) => write!(f, "table:{}", t.source().display()),
            other => f.write_str(other.name()),
        }
    }
}

impl Default for CostFunction {
    /// `slope`: the founding paper's model with its default weights.
    fn default() -> Self {
        Self::Slope(SlopeCost::default())
    }
}
