//! What the targets on the C interface share: an Mvms2Dof instance from the project's data/.

use std::ffi::CString;

use mvms::fmi2::exports::*;
use fmi2_schema::types::*;

pub fn instantiate() -> fmi2Component {
    let spec = mvms::models::find_by_identifier("Mvms2Dof").expect("Mvms2Dof");
    let guid = CString::new(mvms::fmi2::describe::guid(spec).expect("guid")).unwrap();
    let resources = CString::new(format!("file://{}/../data", env!("CARGO_MANIFEST_DIR"))).unwrap();
    let name = CString::new("fuzz").unwrap();
    let callbacks = fmi2CallbackFunctions::silent();
    fmi2Instantiate(name.as_ptr(), fmi2CoSimulation, guid.as_ptr(), resources.as_ptr(), &callbacks, 0, 0)
}

/// Every Real the instance reads is finite.
pub fn assert_finite(c: fmi2Component) {
    let mut value = 0.0;
    for vr in 0..41 {
        if fmi2GetReal(c, &vr, 1, &mut value) == fmi2OK {
            assert!(value.is_finite(), "value reference {vr} reads {value}");
        }
    }
}
