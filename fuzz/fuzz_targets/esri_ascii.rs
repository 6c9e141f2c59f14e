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
    let _ = lstar_io::asc::parse(data, None, &opts());
    let _ = lstar_io::asc::crs_from_wkt(&String::from_utf8_lossy(data));
});
