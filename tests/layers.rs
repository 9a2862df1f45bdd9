//! The layering of ARCHITECTURE.md, checked: which crate of the workspace may depend on which
//! (read from `cargo metadata`), and inside the FMU crate, which module may import which (read
//! from the sources). A wrong arrow between crates does not compile; these tests say so in
//! words, and catch the arrows a crate boundary cannot (between the FMU crate's modules).

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};
use std::process::Command;

/// Every crate of the workspace, with the workspace crates it may depend on (normal, build or
/// dev dependency alike). The FMU crate and the co-simulation crate never meet: the master
/// knows FMI, not the MVMS, and the FMUs do not carry the master.
const CRATES: &[(&str, &[&str])] = &[
    ("mvms-files", &[]),
    ("mvms-signal", &[]),
    ("fmi2-schema", &[]),
    ("fmi3-schema", &[]),
    ("mvms-plot", &["mvms-files"]),
    ("fmu-archive", &["mvms-files"]),
    // fmu-archive only as build.rs's dependency (`@build`): the FMU binary does not zip.
    ("mvms-fmu", &["mvms-files", "mvms-signal", "fmi2-schema", "fmi3-schema", "fmu-archive@build"]),
    ("mvms-cosim", &["mvms-files", "mvms-signal", "mvms-plot", "fmi2-schema", "fmi3-schema"]),
    ("mvms-plant-export", &["mvms-fmu", "mvms-files", "fmi2-schema", "fmu-archive"]),
    (
        "mvms-cli",
        &[
            "mvms-fmu",
            "mvms-cosim",
            "mvms-plant-export",
            "mvms-files",
            "mvms-signal",
            "mvms-plot",
            "fmi2-schema",
            "fmu-archive",
        ],
    ),
];

/// The FMU crate's top-level modules, each with the modules it may import outside its tests.
/// From the bottom: the numerics, the plants and controllers, the file formats, the model
/// contract, the catalogue, the FMI plumbing, and what build.rs reads out of the library.
const MODULES: &[(&str, &[&str])] = &[
    ("validate", &[]),
    ("sparse", &["validate"]),
    ("lti", &["validate"]),
    ("sensors", &["lti", "validate"]),
    ("structure", &["sparse", "lti", "validate"]),
    ("control", &["structure", "lti", "validate"]),
    ("io", &["structure", "sparse", "lti", "validate"]),
    ("model", &["validate"]),
    ("models", &["model", "io", "control", "structure", "sensors", "lti", "sparse", "validate"]),
    ("fmi", &["model"]),
    ("fmi2", &["fmi", "model", "models", "lib"]),
    // FMI 3.0 takes FMI 2.0's GUID as its instantiation token, and the description parts the
    // standards share (units, categories, the default experiment) from fmi2::describe.
    ("fmi3", &["fmi", "fmi2", "model"]),
    ("packaging", &["fmi2", "fmi3", "models"]),
];

/// Items at the crate's root and the module they belong to: the declaration macros of `model`
/// (exported at the root, as `macro_rules!` must be) and the data digests of `lib.rs`.
const ROOT_ITEMS: &[(&str, &str)] = &[
    ("variables", "model"),
    ("variable_group", "model"),
    ("choice", "model"),
    ("__variable_entries", "model"),
    ("__variable_constants", "model"),
    ("data_digest", "lib"),
];

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

#[test]
fn each_crate_depends_only_on_the_crates_below_it() {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let output = Command::new(cargo)
        .args(["metadata", "--format-version", "1", "--no-deps", "--offline", "--manifest-path"])
        .arg(root().join("Cargo.toml"))
        .output()
        .expect("cargo metadata runs");
    assert!(output.status.success(), "cargo metadata: {}", String::from_utf8_lossy(&output.stderr));
    let metadata: serde_json::Value = serde_json::from_slice(&output.stdout).expect("cargo metadata's JSON");
    let packages = metadata["packages"].as_array().expect("packages");
    let members: BTreeSet<&str> = packages.iter().map(|p| p["name"].as_str().unwrap()).collect();
    let declared: BTreeSet<&str> = CRATES.iter().map(|(name, _)| *name).collect();
    assert_eq!(
        members, declared,
        "the workspace's crates and this test's table differ: update both and ARCHITECTURE.md"
    );
    let allowed: BTreeMap<&str, &[&str]> = CRATES.iter().copied().collect();
    let mut wrong = Vec::new();
    for package in packages {
        let name = package["name"].as_str().unwrap();
        for dependency in package["dependencies"].as_array().unwrap() {
            let on = dependency["name"].as_str().unwrap();
            let kind = dependency["kind"].as_str().unwrap_or("normal");
            let permitted = allowed[name].iter().any(|a| *a == on || (kind == "build" && *a == format!("{on}@build")));
            if members.contains(on) && !permitted {
                wrong.push(format!("{name} depends on {on} ({kind})"));
            }
        }
    }
    assert!(wrong.is_empty(), "arrows against the layering:\n{}", wrong.join("\n"));
}

/// The lines of `text` outside `#[cfg(test)]` items and outside comments.
fn production_lines(text: &str) -> Vec<(usize, &str)> {
    let mut lines = Vec::new();
    let mut skipping = false;
    let mut depth = 0i64;
    let mut opened = false;
    for (number, line) in text.lines().enumerate() {
        let code = line.split("//").next().unwrap_or("");
        if !skipping && line.trim() == "#[cfg(test)]" {
            skipping = true;
            depth = 0;
            opened = false;
            continue;
        }
        if skipping {
            depth += code.matches('{').count() as i64 - code.matches('}').count() as i64;
            opened |= code.contains('{');
            // An item without a body (`#[cfg(test)] use ...;`) ends at its semicolon.
            if (opened && depth <= 0) || (!opened && code.trim_end().ends_with(';')) {
                skipping = false;
            }
            continue;
        }
        lines.push((number + 1, code));
    }
    lines
}

fn rust_files(folder: &Path, found: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(folder).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            rust_files(&path, found);
        } else if path.extension().is_some_and(|e| e == "rs") {
            found.push(path);
        }
    }
}

/// Every `crate::<module>` that the production code of the files under `folder` names, as
/// (file, line, module).
fn imports(folder: &Path) -> Vec<(PathBuf, usize, String)> {
    let mut files = Vec::new();
    rust_files(folder, &mut files);
    files.sort();
    let mut found = Vec::new();
    for file in files {
        let text = std::fs::read_to_string(&file).unwrap();
        for (number, code) in production_lines(&text) {
            for (at, _) in code.match_indices("crate::") {
                // `$crate::` in a macro and `mvms_cosim::crate` never occur; a preceding
                // identifier character means another path (`fmi2_schema::...` has no `crate`).
                if code[..at].ends_with(|c: char| c.is_alphanumeric() || c == '_' || c == '$') {
                    continue;
                }
                let module: String = code[at + 7..].chars().take_while(|c| c.is_alphanumeric() || *c == '_').collect();
                found.push((file.clone(), number, module));
            }
        }
    }
    found
}

#[test]
fn each_module_of_the_fmu_crate_imports_only_the_modules_below_it() {
    let source = root().join("src");
    let allowed: BTreeMap<&str, &[&str]> = MODULES.iter().copied().collect();
    let mut wrong = Vec::new();
    let mut seen = 0;
    for (file, line, module) in imports(&source) {
        let relative = file.strip_prefix(&source).unwrap();
        let first = relative.components().next().unwrap().as_os_str().to_string_lossy().into_owned();
        let owner = first.trim_end_matches(".rs");
        let module = ROOT_ITEMS.iter().find(|(item, _)| *item == module).map_or(module.as_str(), |(_, m)| m);
        if owner == "lib" || owner == module {
            continue;
        }
        seen += 1;
        match allowed.get(owner) {
            None => wrong.push(format!("src/{}: module {owner} is not in this test's table", relative.display())),
            Some(list) if !list.contains(&module) => {
                wrong.push(format!("src/{}:{line}: {owner} imports {module}", relative.display()))
            }
            Some(_) => {}
        }
    }
    assert!(seen > 50, "only {seen} imports between modules found: the scan is broken");
    assert!(wrong.is_empty(), "imports against the layering (ARCHITECTURE.md):\n{}", wrong.join("\n"));
}

#[test]
fn the_master_never_imports_the_campaigns_above_it() {
    let source = root().join("crates/cosim/src");
    let wrong: Vec<String> = imports(&source)
        .into_iter()
        .filter(|(file, _, module)| !file.starts_with(source.join("campaign")) && module == "campaign")
        .map(|(file, line, _)| format!("{}:{line}", file.display()))
        .collect();
    assert!(wrong.is_empty(), "the master imports the campaigns: {wrong:?}");
}

#[test]
fn the_scan_skips_tests_and_comments_but_not_the_code_after_them() {
    let text = "use crate::a;\n// crate::b\n#[cfg(test)]\nmod tests {\n    use crate::c;\n    fn f() { g(\"{x}\") }\n}\nuse crate::d; // crate::e\n#[cfg(test)]\nuse crate::f;\nuse crate::g;\n";
    let kept: Vec<&str> = production_lines(text).into_iter().map(|(_, code)| code.trim()).collect();
    assert_eq!(kept, ["use crate::a;", "", "use crate::d;", "use crate::g;"]);
}
