//! Atomic file writes: write `<name>.tmp` in the same directory, flush and sync, then rename over the target.
//!
//! A reader (or a crash) therefore sees either the old file or the complete new one, never a torn file. The
//! rename is atomic on POSIX file systems when source and target share a directory.

use crate::error::CasesError;
use std::io::Write;
use std::path::{Path, PathBuf};

fn tmp_path(path: &Path) -> PathBuf {
    let mut name = path
        .file_name()
        .map(|n| n.to_os_string())
        .unwrap_or_default();
    name.push(".tmp");
    path.with_file_name(name)
}

/// Writes `bytes` to `path` atomically (tmp file + fsync + rename), creating parent directories.
///
/// # Errors
/// [`CasesError::Io`] naming the file that failed; the target is left untouched on failure.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), CasesError> {
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|e| CasesError::io(dir, e))?;
    }
    let tmp = tmp_path(path);
    let result = (|| {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()?;
        drop(f);
        std::fs::rename(&tmp, path)
    })();
    if let Err(e) = result {
        let _ = std::fs::remove_file(&tmp);
        return Err(CasesError::io(path, e));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn atomic_write_replaces_content_and_leaves_no_tmp() {
        let dir = std::env::temp_dir().join(format!("capillary-atomic-{}", std::process::id()));
        let p = dir.join("sub").join("a.txt");
        write_atomic(&p, b"first").unwrap();
        write_atomic(&p, b"second").unwrap();
        assert_eq!(std::fs::read(&p).unwrap(), b"second");
        assert!(
            !tmp_path(&p).exists(),
            "temporary file must be renamed away"
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn failed_write_reports_the_path() {
        // a directory cannot be replaced by a file: rename fails, error names the target
        let dir =
            std::env::temp_dir().join(format!("capillary-atomic-fail-{}", std::process::id()));
        std::fs::create_dir_all(dir.join("target_is_dir")).unwrap();
        std::fs::write(dir.join("target_is_dir").join("x"), b"keep").unwrap();
        let err = write_atomic(&dir.join("target_is_dir"), b"data").unwrap_err();
        assert!(err.to_string().contains("target_is_dir"), "{err}");
        assert_eq!(
            std::fs::read(dir.join("target_is_dir").join("x")).unwrap(),
            b"keep"
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
