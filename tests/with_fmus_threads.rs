//! Eight instances stepping in eight threads of one process, through the C interface of one
//! loaded binary, give bit for bit what the same instances give one after the other.

mod common;

use common::Api;
use fmi::traits::FmiImport;
use fmi2_schema::types::*;

/// Runs one instance with parameter `m1` and a force `amplitude`; returns the bits of every
/// output sample.
fn trajectory(api: Api, guid: &str, resources: &str, m1: f64, amplitude: f64) -> Vec<u64> {
    let vr = |name| common::vr("Mvms2Dof", name);
    let inputs = [vr("f_c1"), vr("f_iut")];
    let outputs = [vr("a1"), vr("u1"), vr("d_mplat")];
    let mut y = [0.0; 3];
    let mut bits = Vec::new();
    let step = 1e-3;
    // SAFETY: the functions come from the FMU binary and are called as the standard says.
    unsafe {
        let c = common::start(&api, guid, resources, &[(vr("m1"), m1)]);
        for k in 0..20_000 {
            let t = k as f64 * step;
            let u = [amplitude * (3.0 * t).sin(), 0.01 * (17.0 * t).cos()];
            assert_eq!((api.set_real)(c, inputs.as_ptr(), 2, u.as_ptr()), fmi2OK);
            assert_eq!((api.get_real)(c, outputs.as_ptr(), 3, y.as_mut_ptr()), fmi2OK);
            bits.extend(y.iter().map(|v| v.to_bits()));
            assert_eq!((api.do_step)(c, t, step, 1), fmi2OK);
        }
        (api.free)(c);
    }
    bits
}

#[test]
#[ignore = "needs fmu/ from `cargo build --release`: tests/run.sh runs it"]
fn eight_threads_give_the_same_bits_as_one() {
    let import: fmi::fmi2::import::Fmi2Import = fmi::import::from_path(common::fmu("Mvms2Dof")).expect("import");
    let guid = import.model_description().guid.clone();
    let resources = import.canonical_resource_path_string();
    let (_library, api) = common::load(&import, "Mvms2Dof");
    let cases: Vec<(f64, f64)> = (0..8).map(|k| (150.0 + 20.0 * k as f64, 0.5 + 0.1 * k as f64)).collect();
    let sequential: Vec<Vec<u64>> = cases.iter().map(|&(m1, a)| trajectory(api, &guid, &resources, m1, a)).collect();
    let parallel: Vec<Vec<u64>> = std::thread::scope(|scope| {
        let handles: Vec<_> = cases
            .iter()
            .map(|&(m1, a)| {
                let (guid, resources) = (&guid, &resources);
                scope.spawn(move || trajectory(api, guid, resources, m1, a))
            })
            .collect();
        handles.into_iter().map(|h| h.join().expect("thread")).collect()
    });
    for (k, (s, p)) in sequential.iter().zip(&parallel).enumerate() {
        assert!(s == p, "instance {k} differs between the sequential and the threaded run");
    }
    // Different parameters really gave different trajectories.
    assert!(sequential[0] != sequential[1]);
}
