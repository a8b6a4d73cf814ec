//! The two ways a command can fail, and the exit codes they map to (SPEC §10).

use std::fmt;

/// A failure: bad input (exit 2) or an internal fault (exit 1).
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Error {
    /// The user's input is wrong: a malformed file, an impossible size, a missing path.
    Input(String),
    /// Something failed that the input cannot explain (an I/O fault while writing, a bug).
    Internal(String),
}

impl Error {
    pub fn input(message: impl Into<String>) -> Self {
        Self::Input(message.into())
    }

    pub fn internal(message: impl Into<String>) -> Self {
        Self::Internal(message.into())
    }

    /// The process exit code of SPEC §10.
    pub fn exit_code(&self) -> i32 {
        match self {
            Self::Input(_) => 2,
            Self::Internal(_) => 1,
        }
    }

    /// Prefixes the message with where it happened (a path, a path with line and column).
    pub fn context(self, place: impl fmt::Display) -> Self {
        match self {
            Self::Input(m) => Self::Input(format!("{place}: {m}")),
            Self::Internal(m) => Self::Internal(format!("{place}: {m}")),
        }
    }
}

impl Error {
    /// Prefixes the message with the file it is about: `file:line:col: …` when the message
    /// starts with a `line:col:` position (SPEC §10's form), `file: …` otherwise.
    pub fn in_file(self, path: &std::path::Path) -> Self {
        let positioned = |m: &str| {
            let mut parts = m.splitn(3, ':');
            let mut number = || parts.next().is_some_and(|p| !p.is_empty() && p.bytes().all(|b| b.is_ascii_digit()));
            number() && number()
        };
        let join = |m: String| if positioned(&m) { format!("{}:{m}", path.display()) } else { format!("{}: {m}", path.display()) };
        match self {
            Self::Input(m) => Self::Input(join(m)),
            Self::Internal(m) => Self::Internal(join(m)),
        }
    }
}

impl From<ron::error::SpannedError> for Error {
    /// A RON syntax or schema error as bad input, positioned `line:col: …`.
    fn from(e: ron::error::SpannedError) -> Self {
        Self::Input(format!("{}:{}: {}", e.span.start.line, e.span.start.col, e.code))
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Input(m) | Self::Internal(m) => f.write_str(m),
        }
    }
}

impl std::error::Error for Error {}

pub type Result<T> = std::result::Result<T, Error>;

/// Bytes of one input file (a scenario, a field, a map, a map's image); see `crate::limits`.
pub const MAX_FILE_BYTES: u64 = 64 << 20;

/// Opens a file the user named for reading. A directory is refused; a FIFO opens without
/// waiting for a writer (`O_NONBLOCK` on the open only: reads then block as usual), so one
/// nobody writes to reads as empty instead of holding the command for ever.
pub fn open_input(path: &std::path::Path) -> Result<std::fs::File> {
    let fail = |e: std::io::Error| Error::input(format!("{}: cannot read: {e}", path.display()));
    let mut options = std::fs::OpenOptions::new();
    options.read(true);
    #[cfg(all(target_os = "linux", target_env = "gnu"))]
    std::os::unix::fs::OpenOptionsExt::custom_flags(&mut options, libc::O_NONBLOCK);
    let file = options.open(path).map_err(fail)?;
    #[cfg(all(target_os = "linux", target_env = "gnu"))]
    {
        use std::os::fd::AsRawFd;
        // SAFETY: F_GETFL/F_SETFL on a descriptor this function owns; no memory is passed.
        let cleared = unsafe {
            let flags = libc::fcntl(file.as_raw_fd(), libc::F_GETFL);
            flags >= 0 && libc::fcntl(file.as_raw_fd(), libc::F_SETFL, flags & !libc::O_NONBLOCK) == 0
        };
        if !cleared {
            return Err(fail(std::io::Error::last_os_error()));
        }
    }
    if file.metadata().is_ok_and(|m| m.is_dir()) {
        return Err(Error::input(format!("{}: is a directory, not a file", path.display())));
    }
    Ok(file)
}

/// Reading a file the user named: a missing or unreadable file is bad input, and so is one
/// past [`MAX_FILE_BYTES`], refused without reading more (so `/dev/zero` ends at once).
pub fn read_input(path: &std::path::Path) -> Result<Vec<u8>> {
    use std::io::Read;
    let fail = |e: std::io::Error| Error::input(format!("{}: cannot read: {e}", path.display()));
    let file = open_input(path)?;
    let fifo = is_fifo(&file);
    let mut bytes = Vec::new();
    file.take(MAX_FILE_BYTES + 1).read_to_end(&mut bytes).map_err(fail)?;
    if bytes.len() as u64 > MAX_FILE_BYTES {
        return Err(Error::input(format!("{}: larger than the limit of {MAX_FILE_BYTES} bytes (docs/reliability.md)", path.display())));
    }
    if fifo && bytes.is_empty() {
        return Err(Error::input(format!("{}: a FIFO with nothing written to it", path.display())));
    }
    Ok(bytes)
}

fn is_fifo(file: &std::fs::File) -> bool {
    use std::os::unix::fs::FileTypeExt;
    file.metadata().is_ok_and(|m| m.file_type().is_fifo())
}

/// Writes `bytes` to `path` through a sibling temporary file and a rename, so a reader never
/// sees a half-written file and a failed write leaves any earlier file untouched. The
/// temporary file has a name nobody can guess and is created new (`O_EXCL`: a symlink or file
/// planted under that name is never followed or truncated).
pub fn write_atomically(path: &std::path::Path, bytes: &[u8]) -> Result<()> {
    use std::io::Write;
    let file_name = path.file_name().ok_or_else(|| Error::input(format!("{}: not a file path", path.display())))?;
    let (tmp, mut file) = create_temporary(path, &file_name.to_string_lossy())?;
    let fail = |e: std::io::Error| {
        // A disk-full or failed rename leaves no temporary file behind.
        let _ = std::fs::remove_file(&tmp);
        Error::internal(format!("{}: cannot write: {e}", path.display()))
    };
    file.write_all(bytes).map_err(fail)?;
    drop(file);
    std::fs::rename(&tmp, path).map_err(fail)
}

/// A new file beside `path`, `.NAME.tmp-PID-RANDOM`, created with `O_EXCL`.
pub fn create_temporary(path: &std::path::Path, name: &str) -> Result<(std::path::PathBuf, std::fs::File)> {
    use std::hash::{BuildHasher, RandomState};
    let mut last = None;
    for attempt in 0..16u32 {
        let random = RandomState::new().hash_one((std::process::id(), attempt, std::time::SystemTime::now()));
        let tmp = path.with_file_name(format!(".{name}.tmp-{}-{random:016x}", std::process::id()));
        match std::fs::OpenOptions::new().write(true).create_new(true).open(&tmp) {
            Ok(file) => return Ok((tmp, file)),
            Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => last = Some(e),
            Err(e) => return Err(Error::internal(format!("{}: cannot write: {e}", path.display()))),
        }
    }
    Err(Error::internal(format!("{}: cannot create a temporary file beside it: {}", path.display(), last.expect("an attempt"))))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The temporary file of an atomic write is created new under a name nobody can guess: a
    /// symlink planted at the name it used to have (`.NAME.tmp-PID`) is left as it was.
    #[test]
    fn an_atomic_write_never_writes_through_a_planted_temporary_name() {
        let dir = std::env::temp_dir().join(format!("usar-atomic-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let target = dir.join("precious");
        std::fs::write(&target, "keep me").unwrap();
        std::os::unix::fs::symlink(&target, dir.join(format!(".out.csv.tmp-{}", std::process::id()))).unwrap();
        write_atomically(&dir.join("out.csv"), b"a,b\n").unwrap();
        assert_eq!(std::fs::read_to_string(&target).unwrap(), "keep me");
        assert_eq!(std::fs::read_to_string(dir.join("out.csv")).unwrap(), "a,b\n");
        let left: Vec<_> = std::fs::read_dir(&dir).unwrap().map(|e| e.unwrap().file_name()).collect();
        assert_eq!(left.len(), 3, "the target, the planted link and out.csv, no temporary file: {left:?}");
        std::fs::remove_dir_all(&dir).unwrap();
    }

    /// A FIFO nobody writes to is refused at once instead of holding the command for ever.
    #[test]
    fn a_fifo_with_no_writer_reads_as_an_error_not_a_wait() {
        let dir = std::env::temp_dir().join(format!("usar-fifo-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let fifo = dir.join("field.ron");
        let made = std::process::Command::new("mkfifo").arg(&fifo).status().unwrap();
        assert!(made.success());
        let err = read_input(&fifo).unwrap_err();
        assert!(err.exit_code() == 2 && err.to_string().contains("FIFO"), "{err}");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
