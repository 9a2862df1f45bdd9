//! Packaging: `cargo build --release` alone leaves a ready `fmu/<id>.fmu` for every registered
//! model.
//!
//! A build script runs before its own crate is compiled, so it cannot package that crate's
//! library directly. It therefore builds the library once more in a nested cargo invocation
//! (into `target/fmu-build`, guarded by MVMS_NESTED_BUILD so the nested build does not recurse;
//! the same approach as substrate-wasm-builder), loads the resulting cdylib with libloading,
//! reads each model's modelDescription.xml and C header of value references out of it, and
//! zips the FMUs.

use std::collections::BTreeMap;
use std::env;
use std::fs;
use std::path::{Path, PathBuf};
use std::process::Command;

use fmu_archive::{Archive, Compression};

type Failure = Box<dyn std::error::Error>;

fn main() {
    if let Err(e) = run() {
        // A failed packaging must fail the build: FMUs that silently went stale are worse.
        eprintln!("mvms build.rs: {e}");
        std::process::exit(1);
    }
}

fn run() -> Result<(), Failure> {
    let manifest_dir = PathBuf::from(env::var("CARGO_MANIFEST_DIR")?);
    let out_dir = PathBuf::from(env::var("OUT_DIR")?);
    // The FMU library's own sources and those of the crates it is built from.
    for watched in [
        "src",
        "data",
        "ssp",
        "Cargo.toml",
        "Cargo.lock",
        "build.rs",
        "crates/files",
        "crates/signal",
        "crates/fmi2-schema",
    ] {
        println!("cargo:rerun-if-changed={watched}");
    }
    println!("cargo:rerun-if-env-changed=MVMS_SKIP_PACKAGING");

    let data_dir = manifest_dir.join("data");
    write_data_digests(&data_dir, &out_dir.join("data_digests.rs"))?;

    if env::var_os("MVMS_NESTED_BUILD").is_some() {
        return Ok(());
    }
    let profile = env::var("PROFILE")?;
    if profile != "release" || env::var_os("MVMS_SKIP_PACKAGING").is_some() {
        println!(
            "cargo:warning=FMUs are packaged by `cargo build --release`; this {profile} build leaves fmu/ as it is"
        );
        return Ok(());
    }

    let target_root = target_root(&out_dir)?;
    let library = nested_build(&manifest_dir, &target_root.join("fmu-build"))?;
    let models = read_models(&library)?;

    let description_dir = manifest_dir.join("modelDescription");
    let fmu_dir = manifest_dir.join("fmu");
    fs::create_dir_all(&description_dir)?;
    fs::create_dir_all(&fmu_dir)?;
    let platform = platform_folder()?;
    let binary = fs::read(&library)?;
    for model in &models {
        write_if_changed(&description_dir.join(format!("{}.xml", model.identifier)), model.description.as_bytes())?;
        package(
            model,
            &model.description,
            &binary,
            platform,
            &data_dir,
            &fmu_dir.join(format!("{}.fmu", model.identifier)),
        )?;
    }
    // The FMI 3.0 twins: the same binary (it exports both standards' functions) under FMI 3.0's
    // platform tuple, with the FMI 3.0 description.
    let platform_tuple = platform_tuple()?;
    fs::create_dir_all(fmu_dir.join("fmi3"))?;
    for model in &models {
        let name = format!("{}.xml", model.identifier);
        write_if_changed(&description_dir.join("fmi3").join(name), model.fmi3_description.as_bytes())?;
        let target = fmu_dir.join("fmi3").join(format!("{}.fmu", model.identifier));
        package(model, &model.fmi3_description, &binary, platform_tuple, &data_dir, &target)?;
    }
    // Each system twice: of the FMI 2.0 FMUs (fmu/<name>.ssp) and of their FMI 3.0 twins
    // (fmu/fmi3/<name>.ssp), from the same SystemStructure.ssd (the names carry over).
    package_system_structures(&manifest_dir.join("ssp"), &fmu_dir)?;
    package_system_structures(&manifest_dir.join("ssp"), &fmu_dir.join("fmi3"))?;
    // One header per FMU; the FMI types and functions are the standard headers' (an earlier
    // header of our own redeclared them and clashed with fmi2Functions.h).
    let include_dir = fmu_dir.join("include");
    for model in &models {
        write_if_changed(&include_dir.join(format!("{}.h", model.identifier)), model.c_header.as_bytes())?;
    }
    let _ = fs::remove_file(include_dir.join("mvms_fmi2.h"));
    for model in &models {
        let header = include_dir.join("fmi3").join(format!("{}.h", model.identifier));
        write_if_changed(&header, model.fmi3_c_header.as_bytes())?;
    }
    Ok(())
}

/// Every ssp/<name>.ssd becomes `fmu_dir`/<name>.ssp: the description as SystemStructure.ssd
/// and the FMUs of `fmu_dir` it names (source="resources/<id>.fmu") under resources/.
fn package_system_structures(ssp_dir: &Path, fmu_dir: &Path) -> Result<(), Failure> {
    let Ok(entries) = fs::read_dir(ssp_dir) else { return Ok(()) };
    let mut descriptions: Vec<PathBuf> = entries
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "ssd"))
        .collect();
    descriptions.sort();
    for ssd in descriptions {
        let text = fs::read_to_string(&ssd)?;
        let mut sources: Vec<&str> =
            text.split("source=\"resources/").skip(1).filter_map(|rest| rest.split('"').next()).collect();
        sources.sort();
        sources.dedup();
        let target = fmu_dir.join(ssd.with_extension("ssp").file_name().ok_or("ssd without a name")?);
        let mut archive = Archive::new(Compression::Stored);
        archive.add("SystemStructure.ssd", text.as_bytes().to_vec())?;
        for source in sources {
            let fmu =
                fs::read(fmu_dir.join(source)).map_err(|e| format!("{}: component {source}: {e}", ssd.display()))?;
            archive.add(format!("resources/{source}"), fmu)?;
        }
        archive.write(&target)?;
    }
    Ok(())
}

/// `target/` (or CARGO_TARGET_DIR) from OUT_DIR = <target>/<profile>/build/<pkg>-<hash>/out.
fn target_root(out_dir: &Path) -> Result<PathBuf, Failure> {
    out_dir
        .ancestors()
        .nth(4)
        .map(Path::to_path_buf)
        .ok_or_else(|| format!("cannot find the target directory above {}", out_dir.display()).into())
}

fn write_data_digests(data_dir: &Path, target: &Path) -> Result<(), Failure> {
    let mut digests = BTreeMap::new();
    if data_dir.is_dir() {
        let mut stack = vec![data_dir.to_path_buf()];
        while let Some(dir) = stack.pop() {
            for entry in fs::read_dir(&dir)? {
                let path = entry?.path();
                if path.is_dir() {
                    stack.push(path);
                } else {
                    let relative = path.strip_prefix(data_dir)?.to_string_lossy().replace('\\', "/");
                    digests.insert(relative, format!("{:016x}", mvms_files::digest::fnv1a(&fs::read(&path)?)));
                }
            }
        }
    }
    let mut code = String::from(
        "/// (path under data/, digest) of every data file.\npub static DATA_DIGESTS: &[(&str, &str)] = &[\n",
    );
    for (path, digest) in digests {
        code.push_str(&format!("    ({path:?}, {digest:?}),\n"));
    }
    code.push_str("];\n");
    write_if_changed(target, code.as_bytes())
}

fn nested_build(manifest_dir: &Path, target_dir: &Path) -> Result<PathBuf, Failure> {
    let cargo = env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let features: Vec<String> = env::vars()
        .filter_map(|(k, _)| k.strip_prefix("CARGO_FEATURE_").map(|f| f.to_lowercase().replace('_', "-")))
        .filter(|f| f != "default")
        .collect();
    let mut command = Command::new(cargo);
    command
        .args(["build", "--release", "--lib", "--package", "mvms-fmu", "--manifest-path"])
        .arg(manifest_dir.join("Cargo.toml"))
        .arg("--target-dir")
        .arg(target_dir)
        .env("MVMS_NESTED_BUILD", "1")
        .env_remove("CARGO_TARGET_DIR");
    if !features.is_empty() {
        command.arg("--features").arg(features.join(","));
    }
    let status = command.status()?;
    if !status.success() {
        return Err(format!("the nested build of the FMU library failed ({status})").into());
    }
    let name = format!("{}mvms{}", env::consts::DLL_PREFIX, env::consts::DLL_SUFFIX);
    Ok(target_dir.join("release").join(name))
}

struct ModelInfo {
    identifier: String,
    description: String,
    fmi3_description: String,
    fmi3_c_header: String,
    resource_files: Vec<String>,
    c_header: String,
}

fn read_models(library: &Path) -> Result<Vec<ModelInfo>, Failure> {
    type Count = unsafe extern "C" fn() -> usize;
    type Info = unsafe extern "C" fn(usize, u32, *mut std::os::raw::c_char, usize) -> isize;
    // SAFETY: the library is the one just built from this crate; its symbols have these types
    // (src/packaging.rs).
    unsafe {
        let lib = libloading::Library::new(library)?;
        let count: libloading::Symbol<Count> = lib.get(b"mvms_model_count")?;
        let info: libloading::Symbol<Info> = lib.get(b"mvms_model_info")?;
        let text = |index: usize, what: u32| -> Result<String, Failure> {
            let len = info(index, what, std::ptr::null_mut(), 0);
            if len < 0 {
                return Err(format!("the library could not describe model {index} (info {what})").into());
            }
            let mut buffer = vec![0u8; len as usize];
            info(index, what, buffer.as_mut_ptr() as *mut _, buffer.len());
            Ok(String::from_utf8(buffer)?)
        };
        (0..count())
            .map(|i| {
                Ok(ModelInfo {
                    identifier: text(i, 0)?,
                    description: text(i, 1)?,
                    resource_files: text(i, 2)?.lines().map(str::to_owned).collect(),
                    c_header: text(i, 3)?,
                    fmi3_description: text(i, 4)?,
                    fmi3_c_header: text(i, 5)?,
                })
            })
            .collect()
    }
}

fn platform_folder() -> Result<&'static str, Failure> {
    let os = env::var("CARGO_CFG_TARGET_OS")?;
    let width = env::var("CARGO_CFG_TARGET_POINTER_WIDTH")?;
    Ok(match (os.as_str(), width.as_str()) {
        ("linux", "64") => "linux64",
        ("linux", _) => "linux32",
        ("macos", _) => "darwin64",
        ("windows", "64") => "win64",
        ("windows", _) => "win32",
        _ => return Err(format!("no FMI 2.0 platform folder for {os}").into()),
    })
}

/// FMI 3.0's platform tuple, `<architecture>-<operating system>`.
fn platform_tuple() -> Result<&'static str, Failure> {
    let arch = env::var("CARGO_CFG_TARGET_ARCH")?;
    let os = env::var("CARGO_CFG_TARGET_OS")?;
    Ok(match (arch.as_str(), os.as_str()) {
        ("x86_64", "linux") => "x86_64-linux",
        ("x86", "linux") => "x86-linux",
        ("aarch64", "linux") => "aarch64-linux",
        ("x86_64", "windows") => "x86_64-windows",
        ("x86", "windows") => "x86-windows",
        ("x86_64", "macos") => "x86_64-darwin",
        ("aarch64", "macos") => "aarch64-darwin",
        _ => return Err(format!("no FMI 3.0 platform tuple for {arch} {os}").into()),
    })
}

/// The file suffix of a shared library on the target (not the host: the two differ in a cross
/// build, and an FMU's binary must carry its own platform's).
fn library_suffix() -> Result<&'static str, Failure> {
    Ok(match env::var("CARGO_CFG_TARGET_OS")?.as_str() {
        "windows" => ".dll",
        "macos" => ".dylib",
        _ => ".so",
    })
}

fn write_if_changed(path: &Path, content: &[u8]) -> Result<(), Failure> {
    if fs::read(path).map(|old| old == content).unwrap_or(false) {
        return Ok(());
    }
    if let Some(parent) = path.parent() {
        fs::create_dir_all(parent)?;
    }
    fs::write(path, content)?;
    Ok(())
}

/// An FMU: the description, the binary under binaries/<platform>/, the resources.
fn package(
    model: &ModelInfo,
    description: &str,
    binary: &[u8],
    platform: &str,
    data_dir: &Path,
    target: &Path,
) -> Result<(), Failure> {
    let mut fmu = Archive::new(Compression::Deflated);
    fmu.add("modelDescription.xml", description.as_bytes().to_vec())?;
    fmu.add(format!("binaries/{platform}/{}{}", model.identifier, library_suffix()?), binary.to_vec())?;
    for file in &model.resource_files {
        let content = fs::read(data_dir.join(file)).map_err(|e| format!("data/{file}: {e}"))?;
        fmu.add(format!("resources/{file}"), content)?;
    }
    Ok(fmu.write(target)?)
}
