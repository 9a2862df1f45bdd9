//! Property tests on the stable toolchain, a bounded number of cases each (the long runs are the
//! cargo fuzz targets of fuzz/): every reader, given a valid file with bytes flipped, cut or
//! inserted (and its checksum recomputed, so that the parse goes past it), returns Ok or an
//! error and never panics; random sequences of FMI calls, with hostile arguments among them,
//! never panic, never return a status outside the standard's, and never leave a value that is
//! not finite.

use std::ffi::CString;
use std::path::PathBuf;
use std::ptr::null_mut;

use fmi2_schema::types::*;
use mvms::fmi2::exports::*;
use proptest::prelude::*;
use proptest::test_runner::RngSeed;

fn data(name: &str) -> Vec<u8> {
    std::fs::read(PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("data").join(name)).expect("a data file")
}

/// The valid seed files, one per reader.
fn seeds() -> Vec<(&'static str, Vec<u8>)> {
    let matrix_market =
        b"%%MatrixMarket matrix coordinate real symmetric\n3 3 4\n1 1 2.0\n2 1 -1.0\n2 2 2.0\n3 3 1.5\n".to_vec();
    let dmig = b"DMIG,KAA,0,6,2,,,\nDMIG,KAA,1,1,,1,1,4.0,,1,2,-1.0\nDMIG,KAA,1,2,,1,2,3.0\n".to_vec();
    let op4 = b"       2       2       2       2KAA     1P,3E23.16\n       1       1       2\n 4.0000000000000000E+00-1.0000000000000000E+00\n       2       1       2\n-1.0000000000000000E+00 3.0000000000000000E+00\n       3       1       1\n 1.0000000000000000E+00\n".to_vec();
    vec![
        ("matrix_market", matrix_market),
        ("dmig", dmig),
        ("op4", op4),
        ("mat5", mat5_seed()),
        ("plant", data("mvms_condensed_cb.plant")),
        ("controller", data("hinf_controller.json")),
        ("state", state_seed()),
    ]
}

/// A small Level 5 MAT-file holding a 2 x 2 double matrix.
fn mat5_seed() -> Vec<u8> {
    fn element(kind: u32, data: &[u8]) -> Vec<u8> {
        let mut out = [kind.to_le_bytes(), (data.len() as u32).to_le_bytes()].concat();
        out.extend_from_slice(data);
        while !out.len().is_multiple_of(8) {
            out.push(0);
        }
        out
    }
    let mut file = vec![b' '; 116];
    file.extend_from_slice(&[0; 8]);
    file.extend_from_slice(&0x0100u16.to_le_bytes());
    file.extend_from_slice(b"IM");
    let mut body = element(6, &[6u32.to_le_bytes(), 0u32.to_le_bytes()].concat());
    body.extend(element(5, &[2i32.to_le_bytes(), 2i32.to_le_bytes()].concat()));
    body.extend(element(1, b"K"));
    body.extend(element(9, &[4.0f64, -1.0, -1.0, 3.0].iter().flat_map(|v| v.to_le_bytes()).collect::<Vec<u8>>()));
    file.extend(element(14, &body));
    file
}

fn mvms2dof_guid() -> CString {
    let spec = mvms::models::find_by_identifier("Mvms2Dof").expect("Mvms2Dof");
    CString::new(mvms::fmi2::describe::guid(spec).expect("guid")).unwrap()
}

fn resources() -> CString {
    CString::new(format!("file://{}/data", env!("CARGO_MANIFEST_DIR"))).unwrap()
}

fn instantiate() -> fmi2Component {
    let callbacks = fmi2CallbackFunctions::silent();
    let name = CString::new("property").unwrap();
    let (guid, resources) = (mvms2dof_guid(), resources());
    fmi2Instantiate(name.as_ptr(), fmi2CoSimulation, guid.as_ptr(), resources.as_ptr(), &callbacks, 0, 0)
}

/// A serialised FMU state of Mvms2Dof after a few steps.
fn state_seed() -> Vec<u8> {
    let c = instantiate();
    assert!(!c.is_null());
    assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), fmi2OK);
    assert_eq!(fmi2EnterInitializationMode(c), fmi2OK);
    assert_eq!(fmi2ExitInitializationMode(c), fmi2OK);
    let force = 1.0;
    assert_eq!(fmi2SetReal(c, &22, 1, &force), fmi2OK);
    for k in 0..3 {
        assert_eq!(fmi2DoStep(c, k as f64 * 1e-3, 1e-3, 1), fmi2OK);
    }
    let mut state: fmi2FMUstate = null_mut();
    assert_eq!(fmi2GetFMUstate(c, &mut state), fmi2OK);
    let mut size = 0usize;
    assert_eq!(fmi2SerializedFMUstateSize(c, state, &mut size), fmi2OK);
    let mut blob = vec![0u8; size];
    assert_eq!(fmi2SerializeFMUstate(c, state, blob.as_mut_ptr() as *mut fmi2Byte, size), fmi2OK);
    fmi2FreeFMUstate(c, &mut state);
    fmi2FreeInstance(c);
    blob
}

fn fnv1a(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325u64, |h, b| (h ^ u64::from(*b)).wrapping_mul(0x0100_0000_01b3))
}

/// Recomputes the checksum of the formats that carry one, so that a mutation is parsed
/// beyond it.
fn with_checksum(kind: &str, mut bytes: Vec<u8>) -> Vec<u8> {
    match kind {
        "plant" if bytes.len() >= 8 => {
            let body = bytes.len() - 8;
            let digest = fnv1a(&bytes[..body]);
            bytes[body..].copy_from_slice(&digest.to_le_bytes());
        }
        "state" if bytes.len() >= 4 => {
            let body = bytes.len() - 4;
            let crc = crc32(&bytes[..body]);
            bytes[body..].copy_from_slice(&crc.to_le_bytes());
        }
        _ => {}
    }
    bytes
}

/// CRC-32 (IEEE), written out here so that the test does not lean on the crate's own.
fn crc32(bytes: &[u8]) -> u32 {
    let mut crc = 0xFFFF_FFFFu32;
    for &b in bytes {
        crc ^= u32::from(b);
        for _ in 0..8 {
            crc = if crc & 1 == 1 { (crc >> 1) ^ 0xEDB8_8320 } else { crc >> 1 };
        }
    }
    !crc
}

/// Parses `bytes` with the reader of `kind`; Ok or Err, never a panic.
fn parse(kind: &str, bytes: &[u8]) {
    let text = String::from_utf8_lossy(bytes);
    match kind {
        "matrix_market" => drop(mvms::io::matrix_market::parse(&text, "f.mtx")),
        "dmig" => drop(mvms::io::dmig::parse(&text, "f.pch")),
        "op4" => drop(mvms::io::op4::parse(bytes, "f.op4")),
        "mat5" => drop(mvms::io::mat5::parse(bytes, "f.mat")),
        "plant" => drop(mvms::structure::plant_data::PlantData::from_bytes(bytes)),
        "controller" => drop(mvms::io::controller::ControllerFile::parse(&text, "c.json")),
        "state" => {
            let c = instantiate();
            let mut state: fmi2FMUstate = null_mut();
            let status = fmi2DeSerializeFMUstate(c, bytes.as_ptr() as *const fmi2Byte, bytes.len(), &mut state);
            if status == fmi2OK {
                let restored = fmi2SetFMUstate(c, state);
                assert!(restored == fmi2OK || restored == fmi2Error);
                if restored == fmi2OK {
                    let mut value = 0.0;
                    for vr in 0..41 {
                        if fmi2GetReal(c, &vr, 1, &mut value) == fmi2OK {
                            assert!(value.is_finite(), "a restored state holds {value} at {vr}");
                        }
                    }
                }
                fmi2FreeFMUstate(c, &mut state);
            } else {
                assert_eq!(status, fmi2Error);
            }
            fmi2FreeInstance(c);
        }
        other => unreachable!("{other}"),
    }
}

#[test]
fn the_seed_files_are_valid() {
    let text = |b: &[u8]| String::from_utf8(b.to_vec()).unwrap();
    for (kind, bytes) in seeds() {
        let ok = match kind {
            "matrix_market" => mvms::io::matrix_market::parse(&text(&bytes), "f.mtx").is_ok(),
            "dmig" => mvms::io::dmig::parse(&text(&bytes), "f.pch").is_ok(),
            "op4" => mvms::io::op4::parse(&bytes, "f.op4").is_ok(),
            "mat5" => {
                mvms::io::mat5::parse(&bytes, "f.mat").map(|v| v.len() == 1 && v[0].matrix.is_ok()).unwrap_or(false)
            }
            "plant" => mvms::structure::plant_data::PlantData::from_bytes(&bytes).is_ok(),
            "controller" => mvms::io::controller::ControllerFile::parse(&text(&bytes), "c.json").is_ok(),
            "state" => {
                let c = instantiate();
                let mut state: fmi2FMUstate = null_mut();
                let ok = fmi2DeSerializeFMUstate(c, bytes.as_ptr() as *const fmi2Byte, bytes.len(), &mut state)
                    == fmi2OK
                    && fmi2SetFMUstate(c, state) == fmi2OK;
                fmi2FreeFMUstate(c, &mut state);
                fmi2FreeInstance(c);
                ok
            }
            _ => false,
        };
        assert!(ok, "the {kind} seed does not parse");
    }
}

#[derive(Debug, Clone)]
enum Mutation {
    Flip { at: usize, mask: u8 },
    Set { at: usize, byte: u8 },
    Truncate { at: usize },
    Insert { at: usize, bytes: Vec<u8> },
}

fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        (any::<usize>(), 1u8..).prop_map(|(at, mask)| Mutation::Flip { at, mask }),
        (any::<usize>(), prop_oneof![Just(0u8), Just(0xFF), Just(b'-'), Just(b'9'), any::<u8>()])
            .prop_map(|(at, byte)| Mutation::Set { at, byte }),
        any::<usize>().prop_map(|at| Mutation::Truncate { at }),
        (any::<usize>(), proptest::collection::vec(any::<u8>(), 1..16))
            .prop_map(|(at, bytes)| Mutation::Insert { at, bytes }),
    ]
}

fn mutate(mut bytes: Vec<u8>, mutations: &[Mutation]) -> Vec<u8> {
    for m in mutations {
        if bytes.is_empty() {
            break;
        }
        match m {
            Mutation::Flip { at, mask } => {
                let i = at % bytes.len();
                bytes[i] ^= mask;
            }
            Mutation::Set { at, byte } => {
                let i = at % bytes.len();
                bytes[i] = *byte;
            }
            Mutation::Truncate { at } => bytes.truncate(at % bytes.len()),
            Mutation::Insert { at, bytes: inserted } => {
                let i = at % bytes.len();
                bytes.splice(i..i, inserted.iter().copied());
            }
        }
    }
    bytes
}

proptest! {
    // A fixed seed: the same cases on every run and every machine.
    #![proptest_config(ProptestConfig { cases: 5000, failure_persistence: None, rng_seed: RngSeed::Fixed(20_261_217), ..ProptestConfig::default() })]

    #[test]
    fn readers_never_panic_on_a_mutated_valid_file(
        which in 0usize..7,
        mutations in proptest::collection::vec(mutation(), 1..6),
        recompute_checksum in any::<bool>(),
    ) {
        let (kind, seed) = seeds().swap_remove(which);
        let bytes = mutate(seed, &mutations);
        let bytes = if recompute_checksum { with_checksum(kind, bytes) } else { bytes };
        parse(kind, &bytes);
    }
}

#[derive(Debug, Clone)]
enum Call {
    Setup(f64),
    Enter,
    Exit,
    SetReal(u32, f64),
    SetInteger(u32, i32),
    GetReal(u32),
    Step(f64, f64),
    StepOnTime(f64),
    Save,
    Restore,
    Reset,
    Terminate,
}

fn hostile_real() -> impl Strategy<Value = f64> {
    prop_oneof![
        -10.0..10.0f64,
        Just(0.0),
        Just(f64::NAN),
        Just(f64::INFINITY),
        Just(-f64::INFINITY),
        Just(1e300),
        Just(-1e300),
        Just(5e-324),
        Just(1e308),
        // Finite, yet A h overflows in A^8: the step that hung nalgebra's exponential.
        Just(1e50),
    ]
}

fn call() -> impl Strategy<Value = Call> {
    prop_oneof![
        hostile_real().prop_map(Call::Setup),
        Just(Call::Enter),
        Just(Call::Exit),
        (0u32..45, hostile_real()).prop_map(|(vr, x)| Call::SetReal(vr, x)),
        (0u32..45, prop_oneof![Just(0), Just(1), Just(2), Just(3), Just(99), Just(-1), Just(i32::MAX)])
            .prop_map(|(vr, x)| Call::SetInteger(vr, x)),
        (0u32..45).prop_map(Call::GetReal),
        (hostile_real(), hostile_real()).prop_map(|(t, h)| Call::Step(t, h)),
        prop_oneof![Just(1e-3), Just(1e-4), Just(1e-12), Just(0.0), Just(-1e-3), Just(1.0)].prop_map(Call::StepOnTime),
        Just(Call::Save),
        Just(Call::Restore),
        Just(Call::Reset),
        Just(Call::Terminate),
    ]
}

fn valid_status(status: fmi2Status) -> bool {
    [fmi2OK, fmi2Warning, fmi2Discard, fmi2Error, fmi2Fatal, fmi2Pending].contains(&status)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 2000, failure_persistence: None, rng_seed: RngSeed::Fixed(20_261_218), ..ProptestConfig::default() })]

    #[test]
    fn random_call_sequences_never_panic_and_never_leave_a_value_that_is_not_finite(
        calls in proptest::collection::vec(call(), 1..40),
    ) {
        let c = instantiate();
        prop_assert!(!c.is_null());
        let mut saved: fmi2FMUstate = null_mut();
        let mut time = 0.0;
        for call in &calls {
            let status = match *call {
                Call::Setup(t) => fmi2SetupExperiment(c, 0, 0.0, t, 0, 0.0),
                Call::Enter => fmi2EnterInitializationMode(c),
                Call::Exit => fmi2ExitInitializationMode(c),
                Call::SetReal(vr, x) => fmi2SetReal(c, &vr, 1, &x),
                Call::SetInteger(vr, x) => fmi2SetInteger(c, &vr, 1, &x),
                Call::GetReal(vr) => {
                    let mut value = 0.0;
                    let status = fmi2GetReal(c, &vr, 1, &mut value);
                    if status == fmi2OK {
                        prop_assert!(value.is_finite(), "value reference {} reads {}", vr, value);
                    }
                    status
                }
                Call::Step(t, h) => fmi2DoStep(c, t, h, 1),
                Call::StepOnTime(h) => {
                    let status = fmi2DoStep(c, time, h, 1);
                    if status == fmi2OK {
                        time += h;
                    }
                    status
                }
                Call::Save => {
                    if !saved.is_null() {
                        fmi2FreeFMUstate(c, &mut saved);
                    }
                    fmi2GetFMUstate(c, &mut saved)
                }
                Call::Restore if !saved.is_null() => fmi2SetFMUstate(c, saved),
                Call::Restore => fmi2OK,
                Call::Reset => {
                    time = 0.0;
                    fmi2Reset(c)
                }
                Call::Terminate => fmi2Terminate(c),
            };
            prop_assert!(valid_status(status), "{:?} returned {}", call, status);
            prop_assert!(status != fmi2Fatal, "{:?} returned fmi2Fatal (a caught panic)", call);
        }
        if !saved.is_null() {
            fmi2FreeFMUstate(c, &mut saved);
        }
        fmi2FreeInstance(c);
    }
}

/// An Mvms2Dof instance through the FMI 3.0 entry points, without a logger.
fn instantiate_fmi3() -> *mut std::ffi::c_void {
    let name = CString::new("property").unwrap();
    let resources = CString::new(format!("{}/data/", env!("CARGO_MANIFEST_DIR"))).unwrap();
    let token = mvms2dof_guid();
    mvms::fmi3::exports::fmi3InstantiateCoSimulation(
        name.as_ptr(),
        token.as_ptr(),
        resources.as_ptr(),
        false,
        false,
        false,
        false,
        std::ptr::null(),
        0,
        null_mut(),
        None,
        None,
    )
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 1000, failure_persistence: None, rng_seed: RngSeed::Fixed(20_261_222), ..ProptestConfig::default() })]

    /// The same hostile sequences through FMI 3.0: the experiment comes with entering
    /// initialisation, an integer goes to an Enumeration through Int64, and a read may name the
    /// independent variable (value reference 41 of Mvms2Dof's 41 variables).
    #[test]
    fn random_fmi3_call_sequences_never_panic_and_never_leave_a_value_that_is_not_finite(
        calls in proptest::collection::vec(call(), 1..40),
    ) {
        use mvms::fmi3::exports::*;
        use mvms::fmi3::types::*;
        let c = instantiate_fmi3();
        prop_assert!(!c.is_null());
        let mut saved: fmi3FMUState = null_mut();
        let mut time = 0.0;
        let (mut event, mut terminate, mut early, mut last) = (false, false, false, 0.0);
        for call in &calls {
            let status = match *call {
                Call::Setup(t) => fmi3EnterInitializationMode(c, false, 0.0, t, false, 0.0),
                Call::Enter => fmi3EnterInitializationMode(c, false, 0.0, 0.0, true, 10.0),
                Call::Exit => fmi3ExitInitializationMode(c),
                Call::SetReal(vr, x) => fmi3SetFloat64(c, &vr, 1, &x, 1),
                Call::SetInteger(vr, x) => fmi3SetInt64(c, &vr, 1, &i64::from(x), 1),
                Call::GetReal(vr) => {
                    let mut value = 0.0;
                    let status = fmi3GetFloat64(c, &vr, 1, &mut value, 1);
                    if status == fmi3OK {
                        prop_assert!(value.is_finite(), "value reference {} reads {}", vr, value);
                    }
                    status
                }
                Call::Step(t, h) => fmi3DoStep(c, t, h, true, &mut event, &mut terminate, &mut early, &mut last),
                Call::StepOnTime(h) => {
                    let status = fmi3DoStep(c, time, h, true, &mut event, &mut terminate, &mut early, &mut last);
                    if status == fmi3OK {
                        time += h;
                        prop_assert_eq!(last, time);
                    }
                    status
                }
                Call::Save => {
                    if !saved.is_null() {
                        fmi3FreeFMUState(c, &mut saved);
                    }
                    fmi3GetFMUState(c, &mut saved)
                }
                Call::Restore if !saved.is_null() => fmi3SetFMUState(c, saved),
                Call::Restore => fmi3OK,
                Call::Reset => {
                    time = 0.0;
                    fmi3Reset(c)
                }
                Call::Terminate => fmi3Terminate(c),
            };
            prop_assert!(status <= fmi3Error, "{:?} returned {} (fatal is a caught panic)", call, status);
            prop_assert!(!event && !terminate && !early, "{:?} raised a flag of fmi3DoStep", call);
        }
        if !saved.is_null() {
            fmi3FreeFMUState(c, &mut saved);
        }
        fmi3FreeInstance(c);
    }
}
