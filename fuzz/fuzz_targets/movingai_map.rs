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
    if let Ok(map) = lstar_io::MovingAiMap::parse_with_budget(data, 1 << 20) {
        assert_eq!(map.passable.len(), map.width * map.height);
        let _ = map.to_raster();
    }
    let _ = opts();
});
