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
    let _ = lstar_io::export::parse_geojson_path(data);
    let _ = lstar_io::export::parse_csv_path(data);
    let _ = opts();
});
