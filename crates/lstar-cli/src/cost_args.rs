//! `--cost NAME[:k=v,…]`: the cost-function flag, a clap `Args` struct that `plan`, `info` and
//! any later command flatten.

use anyhow::{bail, Context, Result};
use clap::Args;
use lstar_terrain::functions::CostFunction;
use lstar_terrain::CostModel;

/// The examples `--help` shows under `--cost`.
pub const COST_HELP: &str = "\
The move cost function, NAME[:k=v,...]; `lstar costs` lists them with units and sources.
Examples:
  --cost slope                      the default: ds + climb (see --uphill-weight, --surface)
  --cost tobler                     walking time in seconds (Tobler's hiking function)
  --cost rwalk:b=7,slope_factor=-0.25   GRASS r.walk's walking time, other coefficients
  --cost herzog-vehicle:s_crit=8    carts, critical slope 8 %
  --cost table:vf.csv               a slope -> multiplier (or speed) table, cut slopes";

/// The cost-function flag.
#[derive(Clone, Debug, Args)]
pub struct CostArgs {
    /// The move cost function, NAME[:k=v,...] (`lstar costs` lists them).
    #[arg(long, value_name = "NAME[:k=v,...]", default_value = "slope", long_help = COST_HELP)]
    pub cost: String,
}

impl CostArgs {
    /// The chosen function. `slope` without parameters takes its weights and length from the
    /// model (`--uphill-weight`, `--downhill-weight`, `--surface`); those flags belong to it and
    /// are refused with any other function.
    ///
    /// # Errors
    /// An unknown name, a bad parameter or table (naming the flag), or slope-model flags given
    /// with another function.
    pub fn resolve(&self, model: &CostModel) -> Result<CostFunction> {
        let f: CostFunction = self
            .cost
            .parse()
            .with_context(|| format!("--cost {}", self.cost))?;
        match f {
            CostFunction::Slope(_) if !self.cost.contains(':') => {
                Ok(CostFunction::Slope(model.slope_cost()))
            }
            CostFunction::Slope(_) => Ok(f),
            _ if model.slope_cost() != CostModel::slope_rule().slope_cost() => bail!(
                "--uphill-weight, --downhill-weight and --surface apply to --cost slope only, \
                 not to --cost {}",
                f.name()
            ),
            _ => Ok(f),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use lstar_terrain::CostUnit;

    fn args(cost: &str) -> CostArgs {
        CostArgs { cost: cost.into() }
    }

    #[test]
    fn slope_takes_the_model_weights_and_others_refuse_them() {
        let heavy = CostModel::slope_rule().with_up_weight(3.0).unwrap();
        let CostFunction::Slope(s) = args("slope").resolve(&heavy).unwrap() else {
            panic!("slope expected")
        };
        assert!((s.up_weight - 3.0).abs() < f64::EPSILON);
        let e = args("tobler").resolve(&heavy).unwrap_err().to_string();
        assert!(e.contains("--uphill-weight"), "{e}");
        let plain = CostModel::slope_rule();
        assert_eq!(
            args("tobler").resolve(&plain).unwrap().unit(),
            CostUnit::Seconds
        );
        let e = format!("{:#}", args("nope").resolve(&plain).unwrap_err());
        assert!(e.contains("--cost nope") && e.contains("tobler"), "{e}");
    }
}
