//! One writer per campaign directory: an exclusive OS file lock (`flock`, through std's
//! `File::try_lock`) on `DIR/.usar.lock`, held for the command's life and released by the OS
//! when the process ends, however it ends. A second process is refused at once, told who
//! holds it; nothing of the first one's is touched.

use std::fs::{File, OpenOptions, TryLockError};
use std::io::{Read, Seek, SeekFrom, Write};
use std::path::{Path, PathBuf};

use crate::error::{Error, Result};

/// The lock file's name inside a campaign directory.
pub const LOCK: &str = ".usar.lock";

/// A held lock; dropping it releases the directory.
#[derive(Debug)]
pub struct DirLock {
    _file: File,
    pub dir: PathBuf,
}

impl DirLock {
    /// Locks `dir` (created if needed) for this process, or says which process holds it.
    pub fn acquire(dir: &Path) -> Result<Self> {
        if dir.exists() && !dir.is_dir() {
            return Err(Error::input(format!("{}: exists and is not a directory", dir.display())));
        }
        std::fs::create_dir_all(dir).map_err(|e| Error::internal(format!("{}: cannot create: {e}", dir.display())))?;
        let path = dir.join(LOCK);
        let fail = |e: std::io::Error| Error::internal(format!("{}: {e}", path.display()));
        let mut options = OpenOptions::new();
        options.read(true).write(true).create(true).truncate(false);
        // Never through a symbolic link planted under the lock's name: its target would be
        // overwritten with the holder's line.
        #[cfg(all(target_os = "linux", target_env = "gnu"))]
        std::os::unix::fs::OpenOptionsExt::custom_flags(&mut options, libc::O_NOFOLLOW);
        let mut file = options.open(&path).map_err(|e| {
            if std::fs::symlink_metadata(&path).is_ok_and(|m| m.file_type().is_symlink()) {
                Error::input(format!("{}: is a symbolic link; usar writes no lock through one: remove it", path.display()))
            } else {
                fail(e)
            }
        })?;
        if !file.metadata().is_ok_and(|m| m.is_file()) {
            return Err(Error::input(format!("{}: is not a regular file; remove it", path.display())));
        }
        match file.try_lock() {
            Ok(()) => {}
            Err(TryLockError::WouldBlock) => {
                let mut holder = String::new();
                let _ = file.read_to_string(&mut holder);
                let holder = holder.trim();
                let holder = if holder.is_empty() { "another process".to_string() } else { holder.to_string() };
                return Err(Error::input(format!("{}: in use by {holder}; wait for it to end, or use another directory", dir.display())));
            }
            Err(TryLockError::Error(e)) => return Err(fail(e)),
        }
        let args: Vec<String> = std::env::args().collect();
        let who = format!("process {} ({})\n", std::process::id(), args.join(" "));
        file.set_len(0).and_then(|_| file.seek(SeekFrom::Start(0))).and_then(|_| file.write_all(who.as_bytes())).map_err(fail)?;
        Ok(Self { _file: file, dir: dir.to_path_buf() })
    }

    /// Locks every directory of `dirs` once (a directory named twice, or by two spellings,
    /// is locked once: two locks of one file in one process would refuse each other).
    pub fn acquire_all<'a>(dirs: impl IntoIterator<Item = &'a Path>) -> Result<Vec<Self>> {
        let mut held: Vec<(PathBuf, Self)> = Vec::new();
        for dir in dirs {
            let lock = match dir.canonicalize() {
                Ok(real) if held.iter().any(|(p, _)| *p == real) => continue,
                _ => Self::acquire(dir)?,
            };
            let real = dir.canonicalize().unwrap_or_else(|_| dir.to_path_buf());
            held.push((real, lock));
        }
        Ok(held.into_iter().map(|(_, lock)| lock).collect())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_second_lock_on_a_directory_is_refused_naming_the_holder_and_freed_on_drop() {
        let dir = std::env::temp_dir().join(format!("usar-lock-{}", std::process::id()));
        let first = DirLock::acquire(&dir).unwrap();
        let err = DirLock::acquire(&dir).unwrap_err();
        assert_eq!(err.exit_code(), 2);
        assert!(err.to_string().contains(&format!("process {}", std::process::id())), "{err}");
        drop(first);
        let again = DirLock::acquire_all([dir.as_path(), dir.join(".").as_path()]).unwrap();
        assert_eq!(again.len(), 1, "one directory, named twice, locked once");
        drop(again);
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_symlink_planted_as_the_lock_is_refused_and_its_target_untouched() {
        let dir = std::env::temp_dir().join(format!("usar-lock-link-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let target = dir.join("precious");
        std::fs::write(&target, "keep me").unwrap();
        std::os::unix::fs::symlink(&target, dir.join(LOCK)).unwrap();
        let err = DirLock::acquire(&dir).unwrap_err();
        assert!(err.exit_code() == 2 && err.to_string().contains("symbolic link"), "{err}");
        assert_eq!(std::fs::read_to_string(&target).unwrap(), "keep me");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
