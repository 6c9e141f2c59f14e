//! Replays every file under `fuzz/corpus/<target>/` and `fuzz/regressions/<target>/` through the
//! parser that target fuzzes, so CI checks "no panic" on them without a nightly toolchain.

use std::path::Path;

use lstar_io::ReadOptions;

fn opts() -> ReadOptions {
    ReadOptions {
        max_cells: 1 << 20,
        ..ReadOptions::default()
    }
}

fn run(target: &str, data: &[u8]) {
    match target {
        "movingai_map" => {
            if let Ok(map) = lstar_io::MovingAiMap::parse_with_budget(data, 1 << 20) {
                assert_eq!(map.passable.len(), map.width * map.height);
                let _ = map.to_raster();
            }
        }
        "movingai_scen" => {
            let _ = lstar_io::Scenario::parse(data);
        }
        "esri_ascii" => {
            let _ = lstar_io::asc::parse(data, None, &opts());
            let _ = lstar_io::asc::crs_from_wkt(&String::from_utf8_lossy(data));
        }
        "geotiff" => {
            let _ = lstar_io::geotiff::parse(data, &opts());
        }
        "hgt" => {
            let _ = lstar_io::hgt::parse(data, (44, -72), &opts());
            let _ = lstar_io::hgt::corner_from_name(&String::from_utf8_lossy(data));
        }
        "npy" => {
            let _ = lstar_io::npy::parse(data, &opts());
        }
        "png_height" => {
            let _ = lstar_io::pngheight::parse(data, &opts());
        }
        "path_import" => {
            let _ = lstar_io::export::parse_geojson_path(data);
            let _ = lstar_io::export::parse_csv_path(data);
        }
        // Needs the searches: replayed by crates/lstar-cli/tests/robustness.rs.
        "plan" => {}
        other => panic!("unknown fuzz target directory {other}"),
    }
}

#[test]
fn replay_fuzz_corpus_and_regressions() {
    let fuzz = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fuzz");
    let mut n = 0;
    for kind in ["corpus", "regressions"] {
        let Ok(targets) = std::fs::read_dir(fuzz.join(kind)) else {
            continue;
        };
        for t in targets.flatten() {
            let name = t.file_name().to_string_lossy().into_owned();
            for f in std::fs::read_dir(t.path()).unwrap().flatten() {
                let data = std::fs::read(f.path()).unwrap();
                run(&name, &data);
                n += 1;
            }
        }
    }
    println!("replayed {n} fuzz inputs");
    assert!(n > 0, "no fuzz corpus found under {}", fuzz.display());
}
