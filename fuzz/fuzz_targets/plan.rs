#![no_main]
//! Small random terrains: L*, A* and Dijkstra must agree and return valid paths.
//! The property lives in `fuzz/plan_check.rs`, which the stable replay test shares.
use libfuzzer_sys::fuzz_target;

#[path = "../plan_check.rs"]
mod plan_check;

fuzz_target!(|data: &[u8]| {
    plan_check::check(data);
});
