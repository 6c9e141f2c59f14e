//! Every reader on small committed fixtures and bytes generated here (no LSTAR_DATA needed).

use std::path::{Path, PathBuf};

use lstar_io::{
    asc, find_scen_map, geotiff, hgt, npy, pngheight, read_raster, Format, IoError, IoErrorKind,
    MovingAiMap, ReadOptions, Scenario,
};

fn fixture(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fixtures")
        .join(name)
}

fn opts() -> ReadOptions {
    ReadOptions::default()
}

#[test]
fn moving_ai_map_fixture() {
    let map = MovingAiMap::read(&fixture("tiny.map"), 1 << 20).unwrap();
    assert_eq!((map.width, map.height), (5, 4));
    assert!(map.is_passable(0, 0));
    assert!(!map.is_passable(1, 1)); // @
    assert!(!map.is_passable(3, 1)); // T
    assert!(map.is_passable(1, 2)); // G
    assert!(!map.is_passable(3, 2)); // W
    assert!(map.is_passable(0, 3)); // S
    let r = read_raster(&fixture("tiny.map"), &opts()).unwrap();
    assert_eq!((r.width(), r.height()), (5, 4));
    assert_eq!(r.get(0, 0), Some(&0.0));
    assert!(r.get(2, 1).unwrap().is_nan());
}

#[test]
fn moving_ai_map_errors_name_the_line() {
    let e = MovingAiMap::parse(b"type octile\nheight 2\nwidth 3\nmap\n...\n.x.\n").unwrap_err();
    let msg = e.to_string();
    assert!(msg.contains("line 6, column 2"), "{msg}");
    let e = MovingAiMap::parse(b"type octile\nheight 3\nwidth 3\nmap\n...\n...\n").unwrap_err();
    assert!(
        matches!(
            e.kind(),
            IoErrorKind::Malformed { .. } | IoErrorKind::Truncated { .. }
        ),
        "{e}"
    );
    let e = MovingAiMap::parse(b"type octile\nheight 2\nwidth 3\nmap\n....\n...\n").unwrap_err();
    assert!(e.to_string().contains("line 5"), "{e}");
    // A lying header must not allocate.
    let e = MovingAiMap::parse(b"type octile\nheight 1000000000\nwidth 1000000000\nmap\n..\n")
        .unwrap_err();
    assert!(matches!(e.kind(), IoErrorKind::TooLarge { .. }), "{e}");
    let e = MovingAiMap::parse(b"type octile\nheight 99999999999999999999\nwidth 1\nmap\n")
        .unwrap_err();
    assert!(matches!(e.kind(), IoErrorKind::Malformed { .. }), "{e}");
    // CRLF and width-before-height are fine.
    let m = MovingAiMap::parse(b"type octile\r\nwidth 2\r\nheight 1\r\nmap\r\n.@\r\n").unwrap();
    assert_eq!(m.passable, vec![true, false]);
}

#[test]
fn scenario_fixture_and_map_lookup() {
    let scen = Scenario::read(&fixture("tiny.map.scen")).unwrap();
    assert_eq!(scen.version.as_deref(), Some("1"));
    assert_eq!(scen.entries.len(), 2);
    let e = &scen.entries[0];
    assert_eq!(
        (e.map_width, e.map_height, e.start, e.goal),
        (5, 4, (0, 0), (4, 3))
    );
    assert!((e.optimal_length - 5.414_213_56).abs() < 1e-12);
    // The map column names a path that does not exist; the lookup finds it by name.
    let found = find_scen_map(&fixture("tiny.map.scen"), None).unwrap();
    assert_eq!(found.file_name().unwrap(), "tiny.map");
    let found = find_scen_map(&fixture("tiny.map.scen"), Some(&fixture(""))).unwrap();
    assert!(found.is_file());
    let dir = tempfile::tempdir().unwrap();
    let lonely = dir.path().join("nothing.map.scen");
    std::fs::write(
        &lonely,
        "version 1\n0\tnothing.map\t5\t4\t0\t0\t1\t1\t1.41\n",
    )
    .unwrap();
    let e = find_scen_map(&lonely, None).unwrap_err();
    assert!(matches!(e.kind(), IoErrorKind::MapNotFound { .. }), "{e}");
}

#[test]
fn scenario_spaces_two_decimals_no_version() {
    let s = Scenario::parse(b"version 1.0\n0 maps/bg512/AR0011SR.map 512 512 10 20 30 40 28.28\n")
        .unwrap();
    assert_eq!(s.version.as_deref(), Some("1.0"));
    assert_eq!(s.entries[0].optimal_length, 28.28);
    let s = Scenario::parse(b"0\ta.map\t4\t4\t0\t0\t3\t3\t4.24264\n").unwrap();
    assert_eq!(s.version, None);
    let e = Scenario::parse(b"version 1\n0\ta.map\t4\t4\t0\t0\t3\n").unwrap_err();
    assert!(e.to_string().contains("line 2"), "{e}");
    let e = Scenario::parse(b"version 1\n0\ta.map\t4\t4\t0\t0\t9\t3\t1\n").unwrap_err();
    assert!(e.to_string().contains("goal"), "{e}");
    let e = Scenario::parse(b"version 1\n0\ta.map\t4\t4\t0\t0\t3\t3\tfast\n").unwrap_err();
    assert!(e.to_string().contains("optimal_length"), "{e}");
}

#[test]
fn esri_ascii_fixture_with_prj() {
    let r = read_raster(&fixture("tiny.asc"), &opts()).unwrap();
    assert_eq!((r.width(), r.height()), (6, 5));
    assert_eq!(
        r.geotransform.to_gdal(),
        [500_000.0, 30.0, 0.0, 4_000_150.0, 0.0, -30.0]
    );
    assert_eq!(r.crs.epsg, Some(32611));
    assert!(!r.crs.geographic);
    assert_eq!(r.nodata, Some(-9999.0));
    assert!(r.get(2, 2).unwrap().is_nan());
    assert_eq!(r.get(1, 1), Some(&111.5));
    assert_eq!(r.get(5, 4), Some(&150.25));
}

#[test]
fn esri_ascii_center_and_guess() {
    let text = b"NCOLS 2\nNROWS 2\nXLLCENTER -84.5\nYLLCENTER 36.5\nCELLSIZE 0.5\n1 2\n3 nan\n";
    let r = asc::parse(text, None, &opts()).unwrap();
    assert_eq!(
        r.geotransform.to_gdal(),
        [-84.75, 0.5, 0.0, 37.25, 0.0, -0.5]
    );
    assert!(
        r.crs.geographic,
        "degree-sized cells inside lon/lat range are guessed geographic"
    );
    assert!(r.get(1, 1).unwrap().is_nan());
    let text = b"ncols 2\nnrows 1\nxllcorner 600000\nyllcorner 5000000\ncellsize 10\n1 2\n";
    assert!(!asc::parse(text, None, &opts()).unwrap().crs.geographic);
    // dx/dy variant
    let text = b"ncols 2\nnrows 1\nxllcorner 0\nyllcorner 0\ndx 2\ndy 3\n1 2\n";
    let r = asc::parse(text, None, &opts()).unwrap();
    assert_eq!(r.geotransform.to_gdal(), [0.0, 2.0, 0.0, 3.0, 0.0, -3.0]);
}

#[test]
fn esri_ascii_errors() {
    let e = asc::parse(
        b"ncols 2\nnrows 2\nxllcorner 0\nyllcorner 0\ncellsize 1\n1 2\n3\n",
        None,
        &opts(),
    )
    .unwrap_err();
    assert!(matches!(e.kind(), IoErrorKind::Truncated { .. }), "{e}");
    let e = asc::parse(
        b"ncols 2\nnrows 2\nxllcorner 0\nyllcorner 0\ncellsize 1\n1 2\n3 x\n",
        None,
        &opts(),
    )
    .unwrap_err();
    assert!(e.to_string().contains("line 7"), "{e}");
    let e = asc::parse(
        b"ncols 2\nnrows 2\nyllcorner 0\ncellsize 1\n1 2\n3 4\n",
        None,
        &opts(),
    )
    .unwrap_err();
    assert!(e.to_string().contains("xllcorner"), "{e}");
    let e = asc::parse(
        b"ncols 1000000000\nnrows 1000000000\nxllcorner 0\nyllcorner 0\ncellsize 1\n1 2\n",
        None,
        &opts(),
    )
    .unwrap_err();
    assert!(matches!(e.kind(), IoErrorKind::TooLarge { .. }), "{e}");
}

#[test]
fn wkt_epsg_is_top_level_only() {
    let prj = std::fs::read_to_string(fixture("tiny.prj")).unwrap();
    let crs = asc::crs_from_wkt(&prj);
    assert_eq!(crs.epsg, Some(32611));
    assert!(!crs.geographic);
    let crs = asc::crs_from_wkt(
        r#"PROJCS["x",GEOGCS["WGS 84",AUTHORITY["EPSG","4326"]],UNIT["metre",1]]"#,
    );
    assert_eq!(
        crs.epsg, None,
        "the nested GEOGCS code is not the projected CRS's code"
    );
    let crs = asc::crs_from_wkt(r#"GEOGCRS["WGS 84",CS[ellipsoidal,2],ID["EPSG",4326]]"#);
    assert_eq!((crs.epsg, crs.geographic), (Some(4326), true));
}

#[test]
fn geotiff_fixtures() {
    for name in ["tiny_int16_lzw_tiled.tif", "tiny_f32_deflate.tif"] {
        let r = read_raster(&fixture(name), &opts()).unwrap();
        assert_eq!((r.width(), r.height()), (6, 5), "{name}");
        assert_eq!(
            r.geotransform.to_gdal(),
            [500_000.0, 30.0, 0.0, 4_000_150.0, 0.0, -30.0]
        );
        assert_eq!(r.crs.epsg, Some(32611), "{name}");
        assert_eq!(r.nodata, Some(-9999.0), "{name}");
        assert!(r.get(2, 2).unwrap().is_nan(), "{name}");
        assert_eq!(r.get(0, 0), Some(&100.0));
        assert_eq!(r.get(4, 4), Some(&144.0));
    }
    let f = read_raster(&fixture("tiny_f32_deflate.tif"), &opts()).unwrap();
    assert_eq!(f.get(5, 4), Some(&150.25));
    let i = read_raster(&fixture("tiny_int16_lzw_tiled.tif"), &opts()).unwrap();
    assert_eq!(i.get(5, 4), Some(&150.0)); // GDAL truncated 150.25 to Int16
}

#[test]
fn geotiff_garbage_is_an_error() {
    assert!(geotiff::parse(b"II*\0\x08\0\0\0\xff\xff", &opts()).is_err());
    assert!(geotiff::parse(b"not a tiff", &opts()).is_err());
    let mut bytes = std::fs::read(fixture("tiny_int16_lzw_tiled.tif")).unwrap();
    bytes.truncate(bytes.len() / 2);
    assert!(geotiff::parse(&bytes, &opts()).is_err());
}

fn hgt_bytes(n: usize) -> Vec<u8> {
    let mut out = Vec::with_capacity(n * n * 2);
    for row in 0..n {
        for col in 0..n {
            let v: i16 = if (row, col) == (3, 4) {
                hgt::VOID
            } else {
                i16::try_from(row * 2 + col % 7).unwrap()
            };
            out.extend_from_slice(&v.to_be_bytes());
        }
    }
    out
}

#[test]
fn hgt_3_arc_second_tile() {
    let bytes = hgt_bytes(1201);
    let r = hgt::parse(&bytes, (44, -72), &opts()).unwrap();
    assert_eq!((r.width(), r.height()), (1201, 1201));
    let px = 1.0 / 1200.0;
    let gt = r.geotransform.to_gdal();
    assert!(
        (gt[0] - (-72.0 - px / 2.0)).abs() < 1e-12 && (gt[3] - (45.0 + px / 2.0)).abs() < 1e-12
    );
    assert!((gt[1] - px).abs() < 1e-15 && (gt[5] + px).abs() < 1e-15);
    // Cell centres on whole degrees: the SW cell's centre is the corner itself.
    let (x, y) = r.cell_to_map(0, 1200);
    assert!((x + 72.0).abs() < 1e-9 && (y - 44.0).abs() < 1e-9);
    assert_eq!(r.crs.epsg, Some(4326));
    assert!(r.get(4, 3).unwrap().is_nan());
    assert_eq!(r.get(5, 10), Some(&25.0));
    // Through a file named like a tile.
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("S03E017.hgt");
    std::fs::write(&p, &bytes).unwrap();
    let r = read_raster(&p, &opts()).unwrap();
    assert!((r.geotransform.origin_y - (-2.0 + px / 2.0)).abs() < 1e-12);
    // A bad name or size is refused.
    let bad = dir.path().join("tile.hgt");
    std::fs::write(&bad, &bytes).unwrap();
    assert!(read_raster(&bad, &opts())
        .unwrap_err()
        .to_string()
        .contains("N44W072"));
    assert!(hgt::parse(&bytes[..bytes.len() - 2], (0, 0), &opts()).is_err());
    let small = ReadOptions {
        max_cells: 1000,
        ..opts()
    };
    assert!(matches!(
        hgt::parse(&bytes, (0, 0), &small),
        Err(IoError {
            kind: IoErrorKind::TooLarge { .. },
            ..
        })
    ));
}

fn npy(descr: &str, fortran: bool, shape: &str, data: &[u8]) -> Vec<u8> {
    let mut header = format!(
        "{{'descr': '{descr}', 'fortran_order': {}, 'shape': {shape}, }}",
        if fortran { "True" } else { "False" }
    );
    while (10 + header.len() + 1) % 64 != 0 {
        header.push(' ');
    }
    header.push('\n');
    let mut out = b"\x93NUMPY\x01\x00".to_vec();
    out.extend_from_slice(&u16::try_from(header.len()).unwrap().to_le_bytes());
    out.extend_from_slice(header.as_bytes());
    out.extend_from_slice(data);
    out
}

#[test]
fn npy_dtypes_and_orders() {
    let f4: Vec<u8> = [1.0f32, 2.0, f32::INFINITY, 4.5, 5.0, 6.0]
        .iter()
        .flat_map(|v| v.to_le_bytes())
        .collect();
    let r = npy::parse(&npy("<f4", false, "(2, 3)", &f4), &opts()).unwrap();
    assert_eq!((r.width(), r.height()), (3, 2));
    assert_eq!(r.get(0, 1), Some(&4.5));
    assert!(r.get(2, 0).unwrap().is_nan());
    let f8: Vec<u8> = [1.0f64, -2.5]
        .iter()
        .flat_map(|v| v.to_be_bytes())
        .collect();
    let r = npy::parse(
        &npy(">f8", false, "(1, 2)", &f8),
        &ReadOptions {
            cell_size: Some(5.0),
            ..opts()
        },
    )
    .unwrap();
    assert_eq!(r.data(), &[1.0, -2.5]);
    assert_eq!(r.geotransform.pixel_x, 5.0);
    let i2: Vec<u8> = [-3i16, 700].iter().flat_map(|v| v.to_le_bytes()).collect();
    assert_eq!(
        npy::parse(&npy("<i2", false, "(2, 1)", &i2), &opts())
            .unwrap()
            .data(),
        &[-3.0, 700.0]
    );
    let i4: Vec<u8> = [-70000i32, 5]
        .iter()
        .flat_map(|v| v.to_be_bytes())
        .collect();
    assert_eq!(
        npy::parse(&npy(">i4", false, "(1, 2)", &i4), &opts())
            .unwrap()
            .data(),
        &[-70000.0, 5.0]
    );
    let u2: Vec<u8> = [65535u16, 1].iter().flat_map(|v| v.to_le_bytes()).collect();
    assert_eq!(
        npy::parse(&npy("<u2", false, "(1, 2)", &u2), &opts())
            .unwrap()
            .data(),
        &[65535.0, 1.0]
    );
    // Refusals.
    let e = npy::parse(&npy("<f4", true, "(2, 3)", &f4), &opts()).unwrap_err();
    assert!(e.to_string().contains("Fortran"), "{e}");
    let e = npy::parse(&npy("<f4", false, "(2, 4)", &f4), &opts()).unwrap_err();
    assert!(matches!(e.kind(), IoErrorKind::Truncated { .. }), "{e}");
    let e = npy::parse(&npy("<c8", false, "(1, 1)", &f4), &opts()).unwrap_err();
    assert!(matches!(e.kind(), IoErrorKind::Unsupported { .. }), "{e}");
    let e = npy::parse(&npy("<f4", false, "(6,)", &f4), &opts()).unwrap_err();
    assert!(e.to_string().contains("1-D"), "{e}");
    let e = npy::parse(
        &npy("<f4", false, "(100000000000, 100000000000)", &f4),
        &opts(),
    )
    .unwrap_err();
    assert!(matches!(e.kind(), IoErrorKind::TooLarge { .. }), "{e}");
    assert!(npy::parse(b"\x93NUMPY\x01\x00\xff\xff{", &opts()).is_err());
}

fn png_gray(width: u32, height: u32, depth: png::BitDepth, data: &[u8]) -> Vec<u8> {
    let mut out = Vec::new();
    let mut enc = png::Encoder::new(&mut out, width, height);
    enc.set_color(png::ColorType::Grayscale);
    enc.set_depth(depth);
    enc.write_header().unwrap().write_image_data(data).unwrap();
    out
}

#[test]
fn png_heightmaps() {
    let bytes = png_gray(3, 2, png::BitDepth::Eight, &[0, 10, 255, 1, 2, 3]);
    let o = ReadOptions {
        vertical_scale: 0.5,
        cell_size: Some(2.0),
        ..opts()
    };
    let r = pngheight::parse(&bytes, &o).unwrap();
    assert_eq!(r.data(), &[0.0, 5.0, 127.5, 0.5, 1.0, 1.5]);
    assert_eq!(r.geotransform.pixel_x, 2.0);
    let bytes = png_gray(2, 1, png::BitDepth::Sixteen, &[0x12, 0x34, 0xff, 0xff]);
    let r = pngheight::parse(&bytes, &opts()).unwrap();
    assert_eq!(r.data(), &[4660.0, 65535.0]);
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("h.png");
    std::fs::write(&p, &bytes).unwrap();
    assert_eq!(read_raster(&p, &opts()).unwrap().data(), &[4660.0, 65535.0]);
    // Colour images are refused.
    let mut rgb = Vec::new();
    let mut enc = png::Encoder::new(&mut rgb, 1, 1);
    enc.set_color(png::ColorType::Rgb);
    enc.write_header()
        .unwrap()
        .write_image_data(&[1, 2, 3])
        .unwrap();
    assert!(matches!(
        pngheight::parse(&rgb, &opts()),
        Err(IoError {
            kind: IoErrorKind::Unsupported { .. },
            ..
        })
    ));
    let small = ReadOptions {
        max_cells: 2,
        ..opts()
    };
    assert!(matches!(
        pngheight::parse(&png_gray(3, 2, png::BitDepth::Eight, &[0; 6]), &small),
        Err(IoError {
            kind: IoErrorKind::TooLarge { .. },
            ..
        })
    ));
}

#[test]
fn format_from_path_and_override() {
    assert_eq!(
        Format::from_path(Path::new("x.MAP")),
        Some(Format::MovingAi)
    );
    assert_eq!(
        Format::from_path(Path::new("x.asc")),
        Some(Format::EsriAscii)
    );
    assert_eq!(Format::from_path(Path::new("x.npy")), Some(Format::Npy));
    assert_eq!(Format::from_path(Path::new("x")), None);
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("grid.txt");
    std::fs::copy(fixture("tiny.map"), &p).unwrap();
    assert!(matches!(
        read_raster(&p, &opts()),
        Err(IoError {
            kind: IoErrorKind::UnknownFormat,
            ..
        })
    ));
    let r = read_raster(
        &p,
        &ReadOptions {
            format: Some(Format::MovingAi),
            ..opts()
        },
    )
    .unwrap();
    assert_eq!(r.width(), 5);
    let e = read_raster(&dir.path().join("missing.asc"), &opts()).unwrap_err();
    assert!(
        matches!(e.kind(), IoErrorKind::Io { .. }) && e.path().ends_with("missing.asc"),
        "{e}"
    );
}

/// A float32 GeoTIFF written with the `tiff` encoder and arbitrary GeoTIFF tags.
fn tiff_with_tags(w: u32, h: u32, tags: &[(u16, Vec<f64>)], keys: &[u16]) -> Vec<u8> {
    use tiff::encoder::{colortype::Gray32Float, TiffEncoder};
    use tiff::tags::Tag;
    let mut out = std::io::Cursor::new(Vec::new());
    let mut enc = TiffEncoder::new(&mut out).unwrap();
    let mut img = enc.new_image::<Gray32Float>(w, h).unwrap();
    for (code, values) in tags {
        img.encoder()
            .write_tag(Tag::Unknown(*code), &values[..])
            .unwrap();
    }
    if !keys.is_empty() {
        img.encoder().write_tag(Tag::Unknown(34735), keys).unwrap();
    }
    let data: Vec<f32> = (0..w * h).map(|i| i as f32 * 0.5).collect();
    img.write_data(&data).unwrap();
    out.into_inner()
}

#[test]
fn geotiff_model_transformation_pixel_is_point_and_rotation() {
    let m = vec![
        10.0, 0.0, 0.0, 1000.0, 0.0, -20.0, 0.0, 5000.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0,
    ];
    let keys = [1, 1, 0, 3, 1024, 0, 1, 1, 1025, 0, 1, 1, 3072, 0, 1, 32632];
    let r = geotiff::parse(&tiff_with_tags(4, 3, &[(34264, m.clone())], &keys), &opts()).unwrap();
    assert_eq!(
        r.geotransform.to_gdal(),
        [1000.0, 10.0, 0.0, 5000.0, 0.0, -20.0]
    );
    assert_eq!((r.crs.epsg, r.crs.geographic), (Some(32632), false));
    assert_eq!(r.get(3, 2), Some(&5.5));
    // PixelIsPoint: the tie point is a cell centre, so the corner is half a cell up-left.
    let keys = [1, 1, 0, 3, 1024, 0, 1, 2, 1025, 0, 1, 2, 2048, 0, 1, 4326];
    let tags = [
        (33550, vec![0.5, 0.25, 0.0]),
        (33922, vec![0.0, 0.0, 0.0, 7.0, 46.0, 0.0]),
    ];
    let r = geotiff::parse(&tiff_with_tags(4, 3, &tags, &keys), &opts()).unwrap();
    assert_eq!(
        r.geotransform.to_gdal(),
        [6.75, 0.5, 0.0, 46.125, 0.0, -0.25]
    );
    assert_eq!((r.crs.epsg, r.crs.geographic), (Some(4326), true));
    // Rotation is refused.
    let mut rot = m;
    rot[1] = 0.5;
    let e = geotiff::parse(&tiff_with_tags(4, 3, &[(34264, rot)], &[]), &opts()).unwrap_err();
    assert!(e.to_string().contains("rotated"), "{e}");
    // Several tie points (GCPs) are refused.
    let tags = [(33550, vec![1.0, 1.0, 0.0]), (33922, vec![0.0; 12])];
    assert!(matches!(
        geotiff::parse(&tiff_with_tags(2, 2, &tags, &[]), &opts()),
        Err(IoError {
            kind: IoErrorKind::Unsupported { .. },
            ..
        })
    ));
    // No georeferencing: unit cells.
    let r = geotiff::parse(&tiff_with_tags(2, 2, &[], &[]), &opts()).unwrap();
    assert_eq!(r.geotransform.pixel_x, 1.0);
    assert!(r.crs.is_unknown());
}

#[test]
fn geotiff_lying_size_does_not_allocate() {
    // Patch the ImageWidth/ImageLength of a valid file to 10^9: refused before decoding.
    let mut bytes = tiff_with_tags(2, 2, &[], &[]);
    let ifd = u32::from_le_bytes([bytes[4], bytes[5], bytes[6], bytes[7]]) as usize;
    let n = u16::from_le_bytes([bytes[ifd], bytes[ifd + 1]]) as usize;
    for k in 0..n {
        let e = ifd + 2 + 12 * k;
        let tag = u16::from_le_bytes([bytes[e], bytes[e + 1]]);
        if tag == 256 || tag == 257 {
            // Rewrite as LONG 1_000_000_000.
            bytes[e + 2..e + 4].copy_from_slice(&4u16.to_le_bytes());
            bytes[e + 4..e + 8].copy_from_slice(&1u32.to_le_bytes());
            bytes[e + 8..e + 12].copy_from_slice(&1_000_000_000u32.to_le_bytes());
        }
    }
    let e = geotiff::parse(&bytes, &ReadOptions::default()).unwrap_err();
    assert!(
        matches!(
            e.kind(),
            IoErrorKind::TooLarge { .. } | IoErrorKind::Truncated { .. } | IoErrorKind::Tiff { .. }
        ),
        "{e}"
    );
}

/// `lzw_edge_tile_int32.tif` is `lzw_edge_tile_int32.asc` written by GDAL 3.6
/// (`gdal_translate -ot Int32 -co COMPRESS=LZW -co PREDICTOR=2 -co TILED=YES -co BLOCKXSIZE=32
/// -co BLOCKYSIZE=16`). The `tiff` crate refuses its edge tile ("no lzw end code found"), which
/// is why LZW chunks are decoded by lstar-io itself (src/tiff_lzw.rs). When this test fails
/// because the crate reads every chunk, the shim can go.
#[test]
fn tiff_crate_still_refuses_lzw_edge_tile() {
    let bytes = std::fs::read(fixture("lzw_edge_tile_int32.tif")).unwrap();
    let mut dec = tiff::decoder::Decoder::new(std::io::Cursor::new(&bytes)).unwrap();
    let refused: Vec<String> = (0..2)
        .filter_map(|i| dec.read_chunk(i).err().map(|e| e.to_string()))
        .collect();
    assert_eq!(
        refused.len(),
        1,
        "the tiff crate now reads every chunk: {refused:?}"
    );
    assert!(refused[0].contains("lzw"), "{refused:?}");

    let ours = read_raster(&fixture("lzw_edge_tile_int32.tif"), &opts()).unwrap();
    let text = read_raster(&fixture("lzw_edge_tile_int32.asc"), &opts()).unwrap();
    assert_eq!((ours.width(), ours.height()), (52, 16));
    assert_eq!(ours.data(), text.data());
}

#[test]
fn one_format_table() {
    for f in lstar_io::FORMATS {
        assert_eq!(lstar_io::Format::from_name(f.name), Some(f.format));
        assert_eq!(f.format.info().name, f.name);
        for ext in f.extensions {
            let file = PathBuf::from(format!("x.{}", ext.to_uppercase()));
            assert_eq!(lstar_io::Format::from_path(&file), Some(f.format));
        }
    }
    let e = read_raster(Path::new("dem.xyz"), &opts()).unwrap_err();
    let text = e.to_string();
    for f in lstar_io::FORMATS {
        for ext in f.extensions {
            assert!(text.contains(&format!(".{ext}")), "{text}");
        }
    }
    // Moving AI has the reader shape of the others: cell size from the options.
    let options = ReadOptions {
        cell_size: Some(2.5),
        ..opts()
    };
    let r = lstar_io::movingai::read(&fixture("tiny.map"), &options).unwrap();
    assert_eq!(r.geotransform.pixel_x, 2.5);
    let same = read_raster(&fixture("tiny.map"), &options).unwrap();
    assert_eq!(r.geotransform, same.geotransform);
    let bits = |r: &lstar_io::Raster<f32>| r.data().iter().map(|v| v.to_bits()).collect::<Vec<_>>();
    assert_eq!(bits(&r), bits(&same));
}
