//! Every Moving AI map and scenario in `$LSTAR_DATA/movingai` parses, including the sets packed
//! in `more-sets.tgz` (bg512: spaces and 2-decimal lengths; cities: CRLF). Skips without data.

#[path = "../../../testing/external.rs"]
mod external;

use std::path::{Path, PathBuf};
use std::process::Command;

use lstar_io::{find_scen_map, MovingAiMap, Scenario};

fn files(dir: &Path, suffix: &str, out: &mut Vec<PathBuf>) {
    let Ok(rd) = std::fs::read_dir(dir) else {
        return;
    };
    for e in rd.flatten() {
        let p = e.path();
        if p.is_dir() {
            files(&p, suffix, out);
        } else if p.to_string_lossy().ends_with(suffix) {
            out.push(p);
        }
    }
}

fn check_tree(root: &Path) -> (usize, usize, usize) {
    let mut maps = Vec::new();
    files(&root.join("maps"), ".map", &mut maps);
    for m in &maps {
        let map = MovingAiMap::read(m, 1 << 26).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(map.passable.len(), map.width * map.height);
    }
    let mut scens = Vec::new();
    files(&root.join("scenarios"), ".scen", &mut scens);
    let mut entries = 0;
    for s in &scens {
        let scen = Scenario::read(s).unwrap_or_else(|e| panic!("{e}"));
        assert!(!scen.entries.is_empty(), "{}", s.display());
        entries += scen.entries.len();
        let map_path = find_scen_map(s, Some(&root.join("maps"))).unwrap_or_else(|e| panic!("{e}"));
        let map = MovingAiMap::read(&map_path, 1 << 26).unwrap();
        for e in &scen.entries {
            assert_eq!(
                (e.map_width, e.map_height),
                (map.width, map.height),
                "{}",
                s.display()
            );
            assert!(
                map.is_passable(e.start.0, e.start.1),
                "{}: start {:?} blocked",
                s.display(),
                e.start
            );
            assert!(
                map.is_passable(e.goal.0, e.goal.1),
                "{}: goal {:?} blocked",
                s.display(),
                e.goal
            );
        }
    }
    (maps.len(), scens.len(), entries)
}

#[test]
fn all_benchmark_files_parse() {
    let Some(root) = external::lstar_data("movingai") else {
        return;
    };
    let (m, s, e) = check_tree(&root);
    assert!(
        m > 100 && s > 100,
        "expected the unpacked sets in {}",
        root.display()
    );
    println!("movingai: {m} maps, {s} scenario files, {e} problems");
    let tgz = root.join("more-sets.tgz");
    if !tgz.exists() {
        println!("SKIP: no more-sets.tgz");
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    match Command::new("tar")
        .arg("xzf")
        .arg(&tgz)
        .arg("-C")
        .arg(dir.path())
        .status()
    {
        Ok(st) if st.success() => {
            let (m, s, e) = check_tree(dir.path());
            assert!(m > 0 && s > 0);
            println!("more-sets: {m} maps, {s} scenario files, {e} problems");
        }
        _ => println!("SKIP: tar unavailable or failed; more-sets.tgz not checked"),
    }
}
