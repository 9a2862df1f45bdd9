//! Loading FMUs: each file once, shared between simulations and threads, and one instance
//! per component.

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use super::fmu::{Fmu, Instance};
use super::CosimError;

/// One instance per component; a file that several components use is loaded once.
pub(crate) fn instantiate(
    names: &[String],
    sources: &[PathBuf],
    quiet: bool,
    cache: &FmuCache,
) -> Result<Vec<Instance>, CosimError> {
    let mut instances = Vec::with_capacity(names.len());
    for (name, source) in names.iter().zip(sources) {
        instances.push(Instance::new(&cache.load(source)?, name, quiet)?);
    }
    Ok(instances)
}

/// Loaded FMUs by file, shared between simulations (and threads). An FMU that may be
/// instantiated only once per process is loaded afresh for each use instead: each copy is
/// unpacked into its own folder, so its library is a library of its own.
#[derive(Default)]
pub struct FmuCache {
    loaded: std::sync::Mutex<HashMap<PathBuf, Arc<Fmu>>>,
}

impl FmuCache {
    /// The FMU at `path`, loaded once and shared.
    ///
    /// # Errors
    /// As [`crate::fmu::Fmu::load`].
    pub fn load(&self, path: &Path) -> Result<Arc<Fmu>, CosimError> {
        if let Some(fmu) = self.loaded.lock().map_err(|_| CosimError::Poisoned)?.get(path) {
            return Ok(fmu.clone());
        }
        let fmu = Fmu::load(path)?;
        if !fmu.description.instantiate_once {
            self.loaded.lock().map_err(|_| CosimError::Poisoned)?.insert(path.to_path_buf(), fmu.clone());
        }
        Ok(fmu)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_file_that_is_not_an_fmu_is_refused_by_its_path_and_not_kept() {
        let folder = std::env::temp_dir().join(format!("mvms-cosim-loading-{}", std::process::id()));
        std::fs::create_dir_all(&folder).unwrap();
        let not_an_fmu = folder.join("plant.fmu");
        std::fs::write(&not_an_fmu, b"not a zip archive").unwrap();
        let cache = FmuCache::default();
        for path in [not_an_fmu.clone(), folder.join("missing.fmu")] {
            let refused = cache.load(&path).err().map(|e| e.to_string()).unwrap_or_default();
            assert!(refused.contains(&path.display().to_string()), "{refused}");
        }
        assert!(cache.loaded.lock().unwrap().is_empty(), "a refused FMU is not cached");
        std::fs::remove_dir_all(&folder).unwrap();
    }
}
