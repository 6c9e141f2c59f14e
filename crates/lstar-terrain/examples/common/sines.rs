//! The examples' generated terrain: a sum of sines on 10 m cells.

/// Appends the heights of the `n × n` sines DEM to `z`, row by row.
#[allow(clippy::cast_precision_loss, clippy::cast_possible_truncation)]
pub fn push_sines(z: &mut Vec<f32>, n: usize) {
    for r in 0..n {
        for c in 0..n {
            let (x, y) = (c as f64 * 10.0, r as f64 * 10.0);
            let v = 40.0 * (x / 900.0).sin() * (y / 1300.0).cos()
                + 15.0 * (x / 230.0 + y / 310.0).sin()
                + 4.0 * (x / 47.0).cos() * (y / 61.0).sin();
            z.push(v as f32);
        }
    }
}
