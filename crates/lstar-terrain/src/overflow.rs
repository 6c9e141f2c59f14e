//! Parameter values that make heights or costs overflow on one raster, refused when the space is
//! built, with the parameter and the range that works.
//!
//! Each parameter alone may be valid (a roughness factor of 10³⁰⁰ is a number), but with the
//! relief, the cell sizes and the number of cells of a raster it can turn heights or path costs
//! into infinity, and then every move looks forbidden or every cost equal. The checks are cheap:
//! they look at the extreme move only.

use crate::{CostModel, TerrainError};

/// The most a move may cost, so that a path through every one of `cells` cells, and its key
/// `g + w·h`, stay finite (the factor 4 leaves room for the heuristic and for rounding).
#[allow(clippy::cast_precision_loss)]
fn room_per_move(cells: usize) -> f64 {
    f64::MAX / 4.0 / cells.max(1) as f64
}

/// Checks the magnitudes of a space being built with `model` over a raster whose free cells span
/// `span` in height, whose roughness per cell is `rough` (empty without roughness), whose
/// costliest move costs `costliest` by the cost function alone, and which has `cells` cells.
///
/// # Errors
/// [`TerrainError::Overflow`] naming `vertical_scale`, the weight of the cost function or
/// `roughness k`, with the largest value that keeps heights and costs finite.
pub(crate) fn check(
    model: &CostModel,
    span: f64,
    rough: &[f32],
    costliest: f64,
    cells: usize,
) -> Result<(), TerrainError> {
    let vs = model.vertical_scale;
    if span.is_finite() && span > 0.0 && !(vs * span).is_finite() {
        return Err(TerrainError::Overflow {
            what: "heights (relief × vertical scale)",
            field: "vertical_scale",
            value: vs,
            max: f64::MAX / span,
        });
    }
    let room = room_per_move(cells);
    // False for NaN too: an undefined cost does not fit.
    let fits = |cost: f64| cost <= room;
    if !fits(costliest) {
        return Err(weight_overflow(model, costliest, room, vs * span));
    }
    let k = model.roughness.as_ref().map_or(0.0, |r| r.k);
    let r_max = rough
        .iter()
        .map(|&r| f64::from(r))
        .filter(|r| r.is_finite())
        .fold(0.0, f64::max);
    if !fits((1.0 + k * r_max) * costliest) {
        // The costliest move times 1 + k·r_max must stay within room.
        let max_k = (room / costliest.max(f64::MIN_POSITIVE) - 1.0).max(0.0) / r_max;
        return Err(TerrainError::Overflow {
            what: "the costliest move (roughness multiplier × move cost)",
            field: "roughness k",
            value: k,
            max: max_k,
        });
    }
    Ok(())
}

/// The overflow of a move's cost alone: blame the larger slope weight when it is what scales
/// the cost (the default cost function), the move cost itself otherwise.
fn weight_overflow(model: &CostModel, costliest: f64, room: f64, relief: f64) -> TerrainError {
    let (field, weight) = if model.up_weight >= model.down_weight {
        ("up_weight", model.up_weight)
    } else {
        ("down_weight", model.down_weight)
    };
    if weight > 1.0 && costliest.is_finite() {
        // The cost grows at most linearly with the weight, so scaling it by room/costliest fits.
        TerrainError::Overflow {
            what: "the costliest move (its climb or descent times the weight)",
            field,
            value: weight,
            max: weight * (room / costliest),
        }
    } else if weight > 1.0 {
        // No climb or descent exceeds the relief, so weight · relief within room fits.
        TerrainError::Overflow {
            what: "the costliest move (its climb or descent times the weight)",
            field,
            value: weight,
            max: room / relief.max(1.0),
        }
    } else {
        TerrainError::Overflow {
            what: "the costliest move of the cost function",
            field: "move cost",
            value: costliest,
            max: room,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::check;
    use crate::{CostModel, Roughness, TerrainError};

    fn field(result: Result<(), TerrainError>) -> Option<&'static str> {
        match result {
            Err(TerrainError::Overflow { field, max, .. }) => {
                assert!(max.is_finite() && max >= 0.0, "{field}: max {max}");
                Some(field)
            }
            Err(e) => panic!("unexpected {e}"),
            Ok(()) => None,
        }
    }

    fn model(up: f64, vs: f64, k: Option<f64>) -> CostModel {
        let mut m = CostModel::slope_rule()
            .with_up_weight(up)
            .unwrap()
            .with_vertical_scale(vs)
            .unwrap();
        if let Some(k) = k {
            m = m.with_roughness(Roughness::relief(k)).unwrap();
        }
        m
    }

    #[test]
    fn each_overflow_names_its_parameter() {
        let cells = 160_000;
        let rough = [0.5f32, 3.0, f32::NAN];
        assert_eq!(
            field(check(&model(1.0, 1.0, Some(1.0)), 45.0, &rough, 2.0, cells)),
            None
        );
        assert_eq!(
            field(check(&model(1.0, 1e308, None), 45.0, &[], 2.0, cells)),
            Some("vertical_scale")
        );
        assert_eq!(
            field(check(
                &model(1e308, 1.0, None),
                45.0,
                &[],
                f64::INFINITY,
                cells
            )),
            Some("up_weight")
        );
        assert_eq!(
            field(check(&model(1e305, 1.0, None), 45.0, &[], 1e305, cells)),
            Some("up_weight")
        );
        assert_eq!(
            field(check(&model(1.0, 1.0, None), 45.0, &[], 1e305, cells)),
            Some("move cost")
        );
        assert_eq!(
            field(check(
                &model(1.0, 1.0, Some(1e308)),
                45.0,
                &rough,
                2.0,
                cells
            )),
            Some("roughness k")
        );
        assert_eq!(
            field(check(
                &model(1e200, 1.0, Some(1e200)),
                45.0,
                &rough,
                1e200,
                cells
            )),
            Some("roughness k")
        );
    }

    #[test]
    fn the_suggested_value_passes() {
        let (cells, rough) = (160_000, [3.0f32]);
        let Err(TerrainError::Overflow { max, .. }) =
            check(&model(1e200, 1.0, Some(1e200)), 45.0, &rough, 1e200, cells)
        else {
            panic!("expected an overflow");
        };
        assert_eq!(
            check(&model(1e200, 1.0, Some(max)), 45.0, &rough, 1e200, cells),
            Ok(())
        );
        let Err(TerrainError::Overflow { max, .. }) =
            check(&model(1e305, 1.0, None), 45.0, &[], 1e305, cells)
        else {
            panic!("expected an overflow");
        };
        // The cost scales with the weight here: 1e305 · max / 1e305.
        assert_eq!(check(&model(max, 1.0, None), 45.0, &[], max, cells), Ok(()));
    }
}
