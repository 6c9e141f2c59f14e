//! `lstar replan`: per-step costs against `lstar plan` on the changed map (obstacles, and
//! friction changes against `lstar plan --friction` on the changed friction raster), the GeoJSON
//! of every step, replaying a rover's discoveries, and bad input (exit 2 naming the line), an
//! unreachable goal (exit 1).

mod support;

#[path = "../../../testing/external.rs"]
mod external;

use std::fs;
use std::path::{Path, PathBuf};
use std::process::Output;

use support::{assert_exit, lstar};

/// An ESRI ASCII grid of 1 m cells, height 0; `#` marks nodata.
fn write_asc(dir: &Path, name: &str, rows: &[&str]) -> PathBuf {
    let values: Vec<Vec<f32>> = rows
        .iter()
        .map(|row| {
            row.chars()
                .map(|c| if c == '#' { f32::NAN } else { 0.0 })
                .collect()
        })
        .collect();
    write_values(dir, name, &values)
}

/// `text` written as `changes.csv` in `dir`.
fn write_changes(dir: &Path, text: &str) -> PathBuf {
    let file = dir.join("changes.csv");
    fs::write(&file, text).unwrap();
    file
}

/// `lstar replan MAP --from FROM --to 7,3 --changes CHANGES extra…` (the maps here are 8 × 5).
fn replan(map: &Path, from: &str, changes: &Path, extra: &[&str]) -> Output {
    lstar()
        .arg("replan")
        .arg(map)
        .args(["--from", from, "--to", "7,3", "--changes"])
        .arg(changes)
        .args(extra)
        .output()
        .unwrap()
}

/// [`replan`] from (0, 3), advancing 1 cell a step, writing `paths.geojson` beside `map`; asserts
/// exit 0 and returns the run and the GeoJSON file.
fn replan_to_geojson(map: &Path, changes: &Path) -> (Output, PathBuf) {
    let geojson = map.with_file_name("paths.geojson");
    let flags = ["--advance", "1", "--geojson", geojson.to_str().unwrap()];
    let out = replan(map, "0,3", changes, &flags);
    assert_exit(&out, 0);
    (out, geojson)
}

/// Asserts a refused run: exit 2, no panic, and every needle in stderr (`what` names the case).
fn assert_refused(out: &Output, what: &str, needles: &[&str]) {
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{what}: {stderr}");
    for needle in needles {
        assert!(stderr.contains(needle), "{what}: {stderr} lacks {needle:?}");
    }
    assert!(!stderr.contains("panicked"), "{stderr}");
}

/// Asserts that every step found a path of the wanted cost, to the 3 decimals printed.
fn assert_costs(costs: &[Option<f64>], want: &[f64]) {
    assert_eq!(costs.len(), want.len(), "{costs:?} vs {want:?}");
    for (got, want) in costs.iter().zip(want) {
        let got = got.expect("a path");
        assert!((got - want).abs() <= 1e-3, "{got} vs {want}");
    }
}

/// The GeoJSON file `file`, parsed.
fn read_json(file: &Path) -> serde_json::Value {
    serde_json::from_slice(&fs::read(file).unwrap()).unwrap()
}

/// The `cost X` of each `step N:` line.
fn step_costs(stdout: &[u8]) -> Vec<Option<f64>> {
    String::from_utf8_lossy(stdout)
        .lines()
        .filter(|l| l.starts_with("step"))
        .map(|l| {
            l.split("cost ")
                .nth(1)
                .map(|rest| rest.split_whitespace().next().unwrap().parse().unwrap())
        })
        .collect()
}

/// The cost `lstar plan MAP --from FROM --to TO flags…` gives.
fn plan_cost(map: &Path, from: &str, to: &str, flags: &[&str]) -> f64 {
    let out = lstar()
        .arg("plan")
        .arg(map)
        .args(["--from", from, "--to", to, "--json"])
        .args(flags)
        .output()
        .unwrap();
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    v["cost"].as_f64().unwrap()
}

const OPEN: [&str; 5] = ["........", "........", "........", "........", "........"];
const WALLED: [&str; 5] = ["........", "...#....", "...#....", "...#....", "...#...."];

#[test]
fn every_step_costs_what_plan_gives_on_the_changed_map() {
    let dir = tempfile::tempdir().unwrap();
    let map = write_asc(dir.path(), "open.asc", &OPEN);
    let walled = write_asc(dir.path(), "walled.asc", &WALLED);
    let changes = write_changes(
        dir.path(),
        "step,col,row,kind,value\n# a wall appears, then the robot is put at (1, 3)\n\
         1,3,1,obstacle\n1,3,2,obstacle\n1,3,3,obstacle\n1,3,4,obstacle\n2,1,3,start\n",
    );
    let (out, geojson) = replan_to_geojson(&map, &changes);
    let want = [
        plan_cost(&map, "0,3", "7,3", &[]),
        plan_cost(&walled, "1,3", "7,3", &[]),
        plan_cost(&walled, "1,3", "7,3", &[]),
    ];
    assert_costs(&step_costs(&out.stdout), &want);
    assert!(want[1] > want[0]);
    let v = read_json(&geojson);
    assert_eq!(v["type"], "FeatureCollection");
    let features = v["features"].as_array().unwrap();
    assert_eq!(features.len(), 3);
    assert_eq!(features[2]["properties"]["step"], 2);
    assert_eq!(features[2]["properties"]["cost_unit"], "cost");
}

#[test]
fn a_named_cost_function_replans_in_its_unit() {
    let dir = tempfile::tempdir().unwrap();
    let map = write_asc(dir.path(), "open.asc", &OPEN);
    let walled = write_asc(dir.path(), "walled.asc", &WALLED);
    let wall: String = (1..5).map(|r| format!("1,3,{r},obstacle\n")).collect();
    let changes = write_changes(dir.path(), &wall);
    let geojson = dir.path().join("paths.geojson");
    let flags = ["--advance", "0", "--cost", "tobler", "--geojson"];
    let out = replan(
        &map,
        "0,3",
        &changes,
        &[&flags[..], &[geojson.to_str().unwrap()]].concat(),
    );
    assert_exit(&out, 0);
    let tobler = ["--cost", "tobler"];
    let want = [
        plan_cost(&map, "0,3", "7,3", &tobler),
        plan_cost(&walled, "0,3", "7,3", &tobler),
    ];
    assert_costs(&step_costs(&out.stdout), &want);
    // Seconds, not metres: 7 m on the flat at Tobler's 5.04 km/h.
    assert!((want[0] - 7.0 / (6.0 * (-3.5f64 * 0.05).exp() / 3.6)).abs() < 1e-9);
    let v = read_json(&geojson);
    for feature in v["features"].as_array().unwrap() {
        assert_eq!(feature["properties"]["cost_unit"], "s");
    }
}

#[test]
fn a_goal_walled_in_is_an_answer_exit_1() {
    let dir = tempfile::tempdir().unwrap();
    let map = write_asc(dir.path(), "open.asc", &OPEN);
    let wall: String = (0..5).map(|r| format!("1,6,{r},obstacle\n")).collect();
    let changes = write_changes(dir.path(), &wall);
    let out = replan(&map, "0,3", &changes, &[]);
    assert_eq!(out.status.code(), Some(1));
    assert_eq!(step_costs(&out.stdout).last(), Some(&None));
    assert!(String::from_utf8_lossy(&out.stdout).contains("no path"));
}

/// An ESRI ASCII grid of the given values, rows from the north; NaN is written as nodata.
fn write_values(dir: &Path, name: &str, rows: &[Vec<f32>]) -> PathBuf {
    let mut text = format!(
        "ncols {}\nnrows {}\nxllcorner 0\nyllcorner 0\ncellsize 1\nNODATA_value -9999\n",
        rows[0].len(),
        rows.len()
    );
    for row in rows {
        let cells: Vec<String> = row
            .iter()
            .map(|v| {
                if v.is_nan() {
                    "-9999".into()
                } else {
                    v.to_string()
                }
            })
            .collect();
        text.push_str(&cells.join(" "));
        text.push('\n');
    }
    let file = dir.join(name);
    fs::write(&file, text).unwrap();
    file
}

#[test]
fn friction_changes_cost_what_plan_gives_on_the_changed_friction() {
    let dir = tempfile::tempdir().unwrap();
    let map = write_asc(dir.path(), "open.asc", &OPEN);
    let before = vec![vec![2.0f32; 8]; 5];
    // Step 1: row 2 becomes cheap, (4, 3) impassable, row 3 dearer.
    let mut after = before.clone();
    after[2] = vec![0.5; 8];
    after[3] = vec![3.0; 8];
    after[3][4] = f32::NAN;
    let friction = write_values(dir.path(), "friction.asc", &before);
    let changed = write_values(dir.path(), "changed.asc", &after);
    let mut lines = String::from("step,col,row,kind,value\n1,0,3,start\n");
    for (r, row) in after.iter().enumerate() {
        for (c, v) in row.iter().enumerate() {
            if v.to_bits() != before[r][c].to_bits() {
                let value = if v.is_nan() {
                    "nan".into()
                } else {
                    v.to_string()
                };
                lines.push_str(&format!("1,{c},{r},friction,{value}\n"));
            }
        }
    }
    let changes = write_changes(dir.path(), &lines);
    let out = replan(
        &map,
        "0,3",
        &changes,
        &["--friction", friction.to_str().unwrap()],
    );
    assert_exit(&out, 0);
    let plan = |friction: &Path| {
        plan_cost(
            &map,
            "0,3",
            "7,3",
            &["--friction", friction.to_str().unwrap()],
        )
    };
    let want = [plan(&friction), plan(&changed)];
    assert_costs(&step_costs(&out.stdout), &want);
    assert!(want[1] < want[0], "the cheap row is used: {want:?}");
    assert!(String::from_utf8_lossy(&out.stdout).contains("(fresh search)"));
}

#[test]
fn bad_friction_changes_are_exit_2_naming_the_step_and_value() {
    let dir = tempfile::tempdir().unwrap();
    let map = write_asc(dir.path(), "open.asc", &OPEN);
    let friction = write_values(dir.path(), "friction.asc", &vec![vec![1.0f32; 8]; 5]);
    let cases: [(&str, bool, &[&str]); 4] = [
        (
            "1,2,2,friction,0.5\n",
            false,
            &[
                "step 1",
                "change 0",
                "needs a space built with a friction raster",
            ],
        ),
        (
            "1,2,2,obstacle\n1,2,3,friction,0\n",
            true,
            &["step 1", "change 1", "friction 0 at cell (2, 3)", "> 0"],
        ),
        (
            "1,2,2,friction\n",
            true,
            &["line 1", "a friction change needs a value"],
        ),
        (
            "1,2,2,friction,soft\n",
            true,
            &["line 1", "friction \"soft\" is not a number"],
        ),
    ];
    for (text, with_friction, needles) in cases {
        let changes = write_changes(dir.path(), text);
        let flags = ["--friction", friction.to_str().unwrap()];
        let flags: &[&str] = if with_friction { &flags } else { &[] };
        let out = replan(&map, "0,3", &changes, flags);
        assert_refused(&out, &format!("{text:?}"), needles);
    }
}

#[test]
fn bad_input_is_exit_2_naming_the_line_or_cell() {
    let cases: [(&str, &str, &[&str]); 7] = [
        (
            "1,2,2,obstacle\n1,9,1,obstacle\n",
            "0,3",
            &["line 2", "(9, 1) is outside"],
        ),
        ("1,2,2,wall\n", "0,3", &["line 1", "unknown kind \"wall\""]),
        ("1,2,2,height\n", "0,3", &["line 1", "needs a value"]),
        ("1,2,x,obstacle\n", "0,3", &["line 1", "row \"x\""]),
        (
            "2,2,2,obstacle\n1,2,3,obstacle\n",
            "0,3",
            &["line 2", "steps must not decrease"],
        ),
        (
            "1,2,2,obstacle\n2,2,2,start\n",
            "0,3",
            &["step 2", "(2, 2) is an obstacle"],
        ),
        ("1,2,2,obstacle\n", "8,3", &["start cell (8, 3) is outside"]),
    ];
    let dir = tempfile::tempdir().unwrap();
    let map = write_asc(dir.path(), "open.asc", &OPEN);
    for (text, from, needles) in cases {
        let changes = write_changes(dir.path(), text);
        let out = replan(&map, from, &changes, &[]);
        assert_refused(&out, &format!("{text:?}"), needles);
    }
}

/// An output on the map or on the changes file, or both outputs on one file, is refused
/// before any step: exit 2, the inputs untouched.
#[test]
fn outputs_on_an_input_or_on_each_other_are_exit_2() {
    let dir = tempfile::tempdir().unwrap();
    let map = write_asc(dir.path(), "open.asc", &OPEN);
    let changes = write_changes(dir.path(), "1,2,2,obstacle\n");
    let (map_bytes, changes_bytes) = (fs::read(&map).unwrap(), fs::read(&changes).unwrap());
    let both = dir.path().join("out.txt");
    let (m, c, b) = (
        map.to_str().unwrap(),
        changes.to_str().unwrap(),
        both.to_str().unwrap(),
    );
    let cases: [(&[&str], &str); 3] = [
        (&["--geojson", m], "would overwrite the map"),
        (&["--geojson", c], "would overwrite --changes"),
        (&["--geojson", b, "--write-changes", b], "same file"),
    ];
    for (flags, needle) in cases {
        let out = replan(&map, "0,3", &changes, flags);
        assert_refused(&out, &format!("{flags:?}"), &[needle]);
        assert_eq!(fs::read(&map).unwrap(), map_bytes);
        assert_eq!(fs::read(&changes).unwrap(), changes_bytes);
        assert!(!both.exists());
    }
}

#[test]
fn a_rover_drive_replays_from_its_changes_file() {
    let dir = tempfile::tempdir().unwrap();
    let log = dir.path().join("found.csv");
    let out = lstar()
        .args([
            "replan",
            "--demo",
            "--steps",
            "40",
            "--density",
            "20",
            "--advance",
            "4",
        ])
        .args(["--write-changes", log.to_str().unwrap()])
        .output()
        .unwrap();
    assert_exit(&out, 0);
    let live = step_costs(&out.stdout);
    assert!(live.len() > 10);
    let text = fs::read_to_string(&log).unwrap();
    assert!(
        text.lines().count() > 10,
        "the rover found obstacles: {text}"
    );
    let replay = lstar()
        .args(["replan", "--demo", "--advance", "4"])
        .args(["--changes", log.to_str().unwrap()])
        .output()
        .unwrap();
    assert_eq!(replay.status.code(), Some(0));
    let replayed = step_costs(&replay.stdout);
    // The replay ends with the last step that found something.
    assert!(replayed.len() > 1 && replayed.len() <= live.len());
    assert_eq!(replayed[..], live[..replayed.len()]);
}

/// A uniform index below `n` drawn from `rng`.
#[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
fn index_below(rng: &mut lstar_core::rng::SplitMix64, n: usize) -> usize {
    (rng.next_f64() * n as f64) as usize
}

/// About 30 cells within 3 of `centre` (clamped to the `w` × `h` map), all but `at` and `to`,
/// each made an obstacle (9 in 10) or freed.
fn obstacles_near(
    rng: &mut lstar_core::rng::SplitMix64,
    centre: (usize, usize),
    (w, h): (usize, usize),
    keep: [(usize, usize); 2],
) -> Vec<lstar_terrain::CellChange> {
    let mut near =
        |c: usize, limit: usize| (c + index_below(rng, 7)).saturating_sub(3).min(limit - 1);
    let cells: Vec<(usize, usize)> = (0..30)
        .map(|_| (near(centre.0, w), near(centre.1, h)))
        .collect();
    cells
        .into_iter()
        .filter(|c| !keep.contains(c))
        .map(|(col, row)| lstar_terrain::CellChange {
            col,
            row,
            change: lstar_terrain::Change::Obstacle(rng.next_f64() < 0.9),
        })
        .collect()
}

/// Drives a robot over one Moving AI map, dropping obstacles near its path up to 12 times; each
/// replan must equal a fresh L* search and Dijkstra. Returns how many replans were checked.
fn replan_on_map(file: &Path, rng: &mut lstar_core::rng::SplitMix64) -> usize {
    use lstar_core::{Dijkstra, LStar, Space};
    use lstar_terrain::{CostModel, Neighbourhood, Replanner, TerrainSpace};

    let map = lstar_io::MovingAiMap::read(file, 1 << 24).unwrap();
    let dem = map.to_raster().unwrap();
    let space = TerrainSpace::new(&dem, Neighbourhood::Eight, CostModel::slope_rule()).unwrap();
    let free: Vec<(usize, usize)> = (0..space.len() as u32)
        .filter(|&n| space.is_free_node(n))
        .map(|n| space.cell(n))
        .collect();
    let from = free[index_below(rng, free.len())];
    let to = free[index_below(rng, free.len())];
    let goal = space.node(to.0, to.1).unwrap();
    let mut planner = Replanner::new(space, from, to).unwrap();
    let mut step = planner.replan().unwrap();
    let mut checked = 0;
    for _ in 0..12 {
        let Some(path) = step.path.clone() else { break };
        let at = planner.space().cell(path[5.min(path.len() - 1)]);
        planner.move_start(at).unwrap();
        let centre = planner.space().cell(path[index_below(rng, path.len())]);
        let changes = obstacles_near(rng, centre, (dem.width(), dem.height()), [at, to]);
        planner.update_cells(&changes).unwrap();
        step = planner.replan().unwrap();
        let start = planner.start();
        let l = LStar::default()
            .search(planner.space(), start, goal)
            .unwrap()
            .cost();
        let d = Dijkstra
            .search(planner.space(), start, goal)
            .unwrap()
            .cost();
        match (step.cost, l, d) {
            (Some(a), Some(b), Some(c)) => {
                let what = file.display();
                assert!(
                    (a - c).abs() <= 1e-9 * c.max(1.0),
                    "{what}: replan {a} vs Dijkstra {c}"
                );
                assert!(
                    (b - c).abs() <= 1e-9 * c.max(1.0),
                    "{what}: L* {b} vs Dijkstra {c}"
                );
            }
            (None, None, None) => {}
            other => panic!("{}: reachability differs: {other:?}", file.display()),
        }
        checked += 1;
    }
    checked
}

/// Moving AI maps (`LSTAR_DATA`) with obstacles dropped on and beside the current path while
/// the robot drives: every replan equals a fresh L* search and Dijkstra on the changed map.
#[test]
fn movingai_maps_with_obstacles_dropped_in_replan_exactly() {
    let Some(dir) = external::lstar_data("movingai/maps/dao") else {
        return;
    };
    let mut maps: Vec<PathBuf> = fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "map"))
        .collect();
    maps.sort();
    assert!(!maps.is_empty(), "no .map in {}", dir.display());
    let mut rng = lstar_core::rng::SplitMix64::new(15);
    let checked: usize = maps
        .iter()
        .take(4)
        .map(|file| replan_on_map(file, &mut rng))
        .sum();
    assert!(checked > 10, "only {checked} replans checked");
}

/// GDAL opens the replan GeoJSON of a projected raster (UTM 11N from a `.prj`): one RFC 7946
/// feature per step, 3-D line strings in WGS 84 (EPSG:4979, since heights are written).
#[test]
fn gdal_opens_the_replan_geojson() {
    let has_ogrinfo = std::process::Command::new("ogrinfo")
        .arg("--version")
        .output()
        .is_ok_and(|o| o.status.success());
    if !has_ogrinfo {
        return external::missing("ogrinfo not found (apt-get install gdal-bin)");
    }
    let dir = tempfile::tempdir().unwrap();
    let mut text =
        String::from("ncols 8\nnrows 5\nxllcorner 500000\nyllcorner 4000000\ncellsize 30\n");
    for _ in 0..5 {
        text.push_str("0 0 0 0 0 0 0 0\n");
    }
    let map = dir.path().join("utm.asc");
    fs::write(&map, text).unwrap();
    let prj = Path::new(env!("CARGO_MANIFEST_DIR")).join("../lstar-io/tests/fixtures/tiny.prj");
    fs::copy(prj, dir.path().join("utm.prj")).unwrap();
    let changes = write_changes(dir.path(), "1,3,2,obstacle\n1,3,3,obstacle\n2,1,3,start\n");
    let (_, geojson) = replan_to_geojson(&map, &changes);
    let summary = std::process::Command::new("ogrinfo")
        .args(["-ro", "-al", "-so"])
        .arg(&geojson)
        .output()
        .unwrap();
    let summary = String::from_utf8_lossy(&summary.stdout).into_owned();
    assert!(summary.contains("Feature Count: 3"), "{summary}");
    assert!(summary.contains("Geometry: 3D Line String"), "{summary}");
    assert!(summary.contains("ID[\"EPSG\",4979]"), "{summary}");
    let v = read_json(&geojson);
    let first = &v["features"][0]["geometry"]["coordinates"][0];
    // UTM zone 11's central meridian is −117°; easting 500,000 lies on it.
    let lon = first[0].as_f64().unwrap();
    assert!((lon + 117.0).abs() < 0.01, "{first}");
}
