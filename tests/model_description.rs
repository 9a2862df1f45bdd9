//! The committed modelDescription/ files are what the code generates now, every variable
//! table is well formed, and every model has its own GUID.

use std::path::PathBuf;

/// The committed descriptions of one standard in `dir` are those `describe` generates, and
/// there are no others.
fn check_committed(dir: &std::path::Path, describe: fn(&mvms::model::ModelSpec) -> String) {
    let mut stale = Vec::new();
    for spec in mvms::models::catalogue() {
        let generated = describe(spec);
        let path = dir.join(format!("{}.xml", spec.identifier));
        match std::fs::read_to_string(&path) {
            Ok(committed) if committed == generated => {}
            _ => stale.push(path.display().to_string()),
        }
    }
    assert!(stale.is_empty(), "stale or missing (run `cargo build --release` and commit): {stale:?}");
    let files = std::fs::read_dir(dir)
        .expect("the descriptions' folder")
        .filter(|e| e.as_ref().is_ok_and(|e| e.path().extension().is_some_and(|x| x == "xml")))
        .count();
    assert_eq!(files, mvms::models::catalogue().len(), "{} holds files of models that no longer exist", dir.display());
}

#[test]
fn committed_model_descriptions_are_current() {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("modelDescription");
    check_committed(&dir, |spec| mvms::fmi2::describe::model_description(spec).expect("description"));
    check_committed(&dir.join("fmi3"), |spec| mvms::fmi3::describe::model_description(spec).expect("description"));
}

#[test]
fn variable_tables_are_well_formed_and_guids_unique() {
    let mut guids = std::collections::BTreeSet::new();
    for spec in mvms::models::catalogue() {
        let table = (spec.variables)();
        assert!(!table.is_empty(), "{}", spec.identifier);
        let guid = mvms::fmi2::describe::guid(spec).expect("guid");
        assert!(guids.insert(guid), "{} shares a GUID", spec.identifier);
        assert_eq!(
            mvms::fmi2::describe::find_by_guid(&mvms::fmi2::describe::guid(spec).unwrap()).unwrap().identifier,
            spec.identifier
        );
    }
}
