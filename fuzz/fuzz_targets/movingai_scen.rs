#![no_main]
use libfuzzer_sys::fuzz_target;
use lstar_io::ReadOptions;

fn opts() -> ReadOptions {
    ReadOptions {
        max_cells: 1 << 20,
        ..ReadOptions::default()
    }
}

fuzz_target!(|data: &[u8]| {
    let _ = lstar_io::Scenario::parse(data);
    let _ = opts();
});
