//! Herzog's cost for wheeled vehicles, with a critical slope.

/// Herzog's cost for wheeled vehicles (carts), per planar metre:
/// `1 + (100·|s| / s_crit)²`, with the slope `s = dh/ds` and the critical slope `s_crit` in
/// percent (default 12 %, settable: `herzog-vehicle:s_crit=8`). An abstract cost: 1 on the
/// flat, 2 at the critical slope, either way.
///
/// Source: I. Herzog, "The potential and limits of optimal path analysis", in A. Bevan,
/// M. Lake (eds.), *Computational Approaches to Archaeological Spaces*, 2013. Checked against R `leastcostpath` (`cost.R`, function `"wheeled transport"`, which returns
/// the reciprocal `1/(1 + (100·|x|/crit_slope)²)`, default `crit_slope = 12`).
///
/// ```
/// use lstar_terrain::functions::HerzogVehicle;
/// use lstar_terrain::MoveCost;
///
/// let v = HerzogVehicle::default();
/// assert!((v.cost(10.0, 1.2) - 20.0).abs() < 1e-12); // 12 %: twice the flat cost
/// assert!(HerzogVehicle::new(0.0).is_none());
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HerzogVehicle {
    /// `100 / s_crit`.
    scale: f64,
    s_crit: f64,
}

impl Default for HerzogVehicle {
    fn default() -> Self {
        Self::new(12.0).expect("12 % is a valid critical slope")
    }
}

impl HerzogVehicle {
    /// With a critical slope in percent; `None` unless finite and `> 0`.
    #[must_use]
    pub fn new(s_crit: f64) -> Option<Self> {
        (s_crit.is_finite() && s_crit > 0.0).then(|| Self {
            scale: 100.0 / s_crit,
            s_crit,
        })
    }

    /// The critical slope, in percent.
    #[must_use]
    pub fn s_crit(&self) -> f64 {
        self.s_crit
    }

    /// Cost per planar metre at slope `s`.
    #[inline]
    #[must_use]
    pub fn per_metre(&self, s: f64) -> f64 {
        let x = self.scale * s;
        1.0 + x * x
    }
}

// The least cost per metre is 1: the flat is always allowed.
slope_function_cost!(HerzogVehicle, Cost, min: |_f, _, _| 1.0);
