//! Malformed and hostile files, each a reproduction of a host abort or a panic found by
//! probing the readers: every one must come back as an error that names the place and the
//! problem, without a panic and without an allocation sized by the file's claims.

use std::io::Write;

use mvms::io::{dmig, mat5, matrix::MAX_INFLATED_BYTES};
use mvms::structure::plant_data::PlantData;

/// The 128-byte header of a little-endian Level 5 MAT-file.
fn mat_header() -> Vec<u8> {
    let mut header = vec![b' '; 116];
    header[..24].copy_from_slice(b"MATLAB 5.0 MAT-file test");
    header.extend_from_slice(&[0; 8]);
    header.extend_from_slice(&0x0100u16.to_le_bytes());
    header.extend_from_slice(b"IM");
    header
}

/// One data element: tag and data, padded to 8 bytes.
fn element(kind: u32, data: &[u8]) -> Vec<u8> {
    let mut out = Vec::new();
    out.extend_from_slice(&kind.to_le_bytes());
    out.extend_from_slice(&(data.len() as u32).to_le_bytes());
    out.extend_from_slice(data);
    while !out.len().is_multiple_of(8) {
        out.push(0);
    }
    out
}

fn doubles(values: &[f64]) -> Vec<u8> {
    values.iter().flat_map(|v| v.to_le_bytes()).collect()
}

const MI_UINT32: u32 = 6;
const MI_INT8: u32 = 1;
const MI_DOUBLE: u32 = 9;
const MI_MATRIX: u32 = 14;
const MI_COMPRESSED: u32 = 15;
const CLASS_DOUBLE: u32 = 6;
const CLASS_SPARSE: u32 = 5;

/// A miMATRIX of `class` with dimensions stored as doubles (which the format allows) and the
/// given parts after the name.
fn matrix(class: u32, dims: &[f64], parts: &[Vec<u8>]) -> Vec<u8> {
    let mut body = element(MI_UINT32, &[class.to_le_bytes(), 0u32.to_le_bytes()].concat());
    body.extend(element(MI_DOUBLE, &doubles(dims)));
    body.extend(element(MI_INT8, b"K"));
    for part in parts {
        body.extend_from_slice(part);
    }
    element(MI_MATRIX, &body)
}

fn mat_error(file: &[u8]) -> String {
    match mat5::parse(file, "test.mat") {
        Ok(variables) => match &variables[0].matrix {
            Err(e) => e.to_string(),
            Ok(m) => panic!("accepted a {}x{} matrix", m.rows, m.cols),
        },
        Err(e) => e.to_string(),
    }
}

#[test]
fn mat_file_cut_inside_a_small_element_is_an_error_not_a_panic() {
    let mut file = mat_header();
    file.extend_from_slice(&[0x01, 0x00, 0x04, 0x00]);
    let message = mat_error(&file);
    assert!(message.contains("test.mat: byte 0") && message.contains("ends inside"), "{message}");
}

#[test]
fn mat_file_dimensions_that_wrap_around_are_refused() {
    let mut file = mat_header();
    file.extend(matrix(CLASS_DOUBLE, &[2f64.powi(63), 2.0], &[element(MI_DOUBLE, &doubles(&[1.0]))]));
    let message = mat_error(&file);
    assert!(message.contains("larger than the 1000000 rows and columns"), "{message}");
}

#[test]
fn mat_file_sparse_matrix_with_1e19_columns_is_refused() {
    let mut file = mat_header();
    let parts = [
        element(MI_DOUBLE, &doubles(&[0.0])),
        element(MI_DOUBLE, &doubles(&[0.0, 1.0])),
        element(MI_DOUBLE, &doubles(&[1.0])),
    ];
    file.extend(matrix(CLASS_SPARSE, &[2.0, 1.9e19], &parts));
    let message = mat_error(&file);
    assert!(message.contains("variable \"K\"") && message.contains("larger than"), "{message}");
}

#[test]
fn mat_file_negative_sparse_row_index_is_not_read_as_row_1() {
    let mut file = mat_header();
    let parts = [
        element(MI_DOUBLE, &doubles(&[-1.0])),
        element(MI_DOUBLE, &doubles(&[0.0, 1.0])),
        element(MI_DOUBLE, &doubles(&[4.0])),
    ];
    file.extend(matrix(CLASS_SPARSE, &[2.0, 1.0], &parts));
    let message = mat_error(&file);
    assert!(message.contains("the index -1 is not a non-negative whole number"), "{message}");
}

#[test]
fn mat_file_nan_dimensions_are_refused() {
    let mut file = mat_header();
    file.extend(matrix(CLASS_DOUBLE, &[f64::NAN, 1.0], &[element(MI_DOUBLE, &doubles(&[1.0]))]));
    let message = mat_error(&file);
    assert!(message.contains("dimension NaN is not a non-negative whole number"), "{message}");
}

#[test]
fn mat_file_zlib_bomb_is_refused_at_the_limit() {
    // A compressed element that inflates to one MiB more than the limit: a few hundred KB on
    // disk.
    let mut encoder = flate2::write::ZlibEncoder::new(Vec::new(), flate2::Compression::best());
    let zeros = vec![0u8; 1 << 20];
    for _ in 0..(MAX_INFLATED_BYTES >> 20) + 1 {
        encoder.write_all(&zeros).unwrap();
    }
    let compressed = encoder.finish().unwrap();
    assert!(compressed.len() < 2 << 20);
    let mut file = mat_header();
    file.extend_from_slice(&MI_COMPRESSED.to_le_bytes());
    file.extend_from_slice(&(compressed.len() as u32).to_le_bytes());
    file.extend_from_slice(&compressed);
    let message = mat_error(&file);
    assert!(message.contains("inflates to more than 268435456 bytes"), "{message}");
}

#[test]
fn dmig_ncol_of_1e12_is_refused_before_anything_is_sized_by_it() {
    for ncol in ["1000000000000", "100000000"] {
        let text = format!("DMIG,KAA,0,9,2,,,,{ncol}\nDMIG,KAA,1,0,,1,1,4.0\n");
        let message = dmig::parse(&text, "f.pch").unwrap_err().to_string();
        assert!(
            message.contains("f.pch: line 1") && message.contains(&format!("NCOL = {ncol} is more than")),
            "{message}"
        );
    }
}

#[test]
fn dmig_form_that_does_not_fit_32_bits_is_not_cut_to_its_low_bits() {
    let message = dmig::parse("DMIG,KAA,0,4294967297,2\nDMIG,KAA,1,0,,1,1,4.0\n", "f.pch").unwrap_err().to_string();
    assert!(message.contains("IFO = 4294967297 (field 4) is out of range"), "{message}");
}

fn fnv1a(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325u64, |h, b| (h ^ u64::from(*b)).wrapping_mul(0x0100_0000_01b3))
}

#[test]
fn plant_file_announcing_four_billion_ground_groups_is_an_error_not_an_abort() {
    let mut body = b"MVMSPLNT".to_vec();
    for word in [1u32, 0, 0, 0xFFFF_FFFF, 0, 0] {
        body.extend_from_slice(&word.to_le_bytes());
    }
    body.extend_from_slice(&[0; 8]);
    let digest = fnv1a(&body);
    body.extend_from_slice(&digest.to_le_bytes());
    let message = PlantData::from_bytes(&body).unwrap_err().to_string();
    assert!(message.contains("ends inside"), "{message}");
    // And with n = 0 and four billion ports.
    let mut body = b"MVMSPLNT".to_vec();
    for word in [1u32, 0, 0, 0, 0, 0xFFFF_FFFF] {
        body.extend_from_slice(&word.to_le_bytes());
    }
    body.extend_from_slice(&[0; 8]);
    let digest = fnv1a(&body);
    body.extend_from_slice(&digest.to_le_bytes());
    assert!(PlantData::from_bytes(&body).is_err());
}

#[test]
fn plant_file_announcing_more_dofs_than_the_limit_is_refused_by_name() {
    let mut body = b"MVMSPLNT".to_vec();
    for word in [1u32, 6000, 0, 0, 0, 0] {
        body.extend_from_slice(&word.to_le_bytes());
    }
    let digest = fnv1a(&body);
    body.extend_from_slice(&digest.to_le_bytes());
    let message = PlantData::from_bytes(&body).unwrap_err().to_string();
    assert!(message.contains("6000 DoFs, more than the 5000"), "{message}");
}

/// Every input a fuzz target of this crate's readers ever crashed on, kept in
/// tests/fuzz_regressions/ as `<reader>-<what>.<extension>`: each must now parse to Ok or an
/// error. The master's and the campaign's inputs there are the co-simulation crate's test
/// (crates/cosim/tests/hostile_inputs.rs).
#[test]
fn every_input_that_crashed_a_fuzz_target_is_now_an_error_or_ok() {
    let folder = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests").join("fuzz_regressions");
    let mut seen = 0;
    for entry in std::fs::read_dir(&folder).unwrap() {
        let path = entry.unwrap().path();
        let bytes = std::fs::read(&path).unwrap();
        let name = path.file_name().unwrap().to_string_lossy().into_owned();
        let text = String::from_utf8_lossy(&bytes);
        match name.split('-').next().unwrap() {
            "op4" => drop(mvms::io::op4::parse(&bytes, &name)),
            "mat5" => drop(mat5::parse(&bytes, &name)),
            "dmig" => drop(dmig::parse(&text, &name)),
            "plant" => drop(PlantData::from_bytes(&bytes)),
            "mtx" => drop(mvms::io::matrix_market::parse(&text, &name)),
            "controller" => drop(mvms::io::controller::ControllerFile::parse(&text, &name)),
            "ssd" | "ssv" | "md" | "campaign" | "ingest" => continue,
            other => panic!("{name}: no reader named {other}"),
        }
        seen += 1;
    }
    assert!(seen >= 1);
}

#[test]
fn op4_format_with_a_zero_field_width_is_refused_not_a_panic() {
    // Found by the op4 fuzz target: "E0.16" made the value-line scan step by 0.
    let text = "       1       1       2       2KAA     1P,3E0.16\n       1       1       1\n 1.0\n";
    let message = mvms::io::op4::parse(text.as_bytes(), "f.op4").unwrap_err().to_string();
    assert!(message.contains("f.op4: line 1") && message.contains("cannot read the value format"), "{message}");
}
