//! File-system calls whose errors name the path (a read-only `--out` says which file could not
//! be written, not only "Permission denied").

use std::path::Path;

use anyhow::{Context, Result};

/// `std::fs::write`, with the path in the error.
pub fn write(path: &Path, contents: impl AsRef<[u8]>) -> Result<()> {
    std::fs::write(path, contents).with_context(|| format!("writing {}", path.display()))
}

/// `std::fs::create_dir_all`, with the path in the error.
pub fn create_dir_all(path: &Path) -> Result<()> {
    std::fs::create_dir_all(path).with_context(|| format!("creating the folder {}", path.display()))
}

/// `File::create`, with the path in the error.
pub fn create(path: &Path) -> Result<std::fs::File> {
    std::fs::File::create(path).with_context(|| format!("creating {}", path.display()))
}

/// [`write`] of a file that must not exist yet, unless `force` (the `--force` of the commands
/// that write one file the user names).
pub fn write_new(path: &Path, contents: impl AsRef<[u8]>, force: bool) -> Result<()> {
    if path.exists() && !force {
        anyhow::bail!("{} exists; pass --force to overwrite it", path.display());
    }
    write(path, contents)
}

/// Replaces `path` with `contents` as one step: written and synced to `<path>.tmp`, then renamed
/// over it (a journal rewritten without its bad lines is never left half written).
pub fn replace_synced(path: &Path, contents: &[u8]) -> Result<()> {
    use std::io::Write as _;
    let mut name = path.file_name().unwrap_or_default().to_os_string();
    name.push(".tmp");
    let tmp = path.with_file_name(name);
    {
        let mut f = create(&tmp)?;
        f.write_all(contents).and_then(|_| f.sync_all()).with_context(|| format!("writing {}", tmp.display()))?;
    }
    std::fs::rename(&tmp, path).with_context(|| format!("replacing {}", path.display()))
}
