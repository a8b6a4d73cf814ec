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

/// Reading a file the user named: a missing or unreadable file is bad input, and so is one
/// past [`MAX_FILE_BYTES`], refused without reading more (so `/dev/zero` ends at once).
pub fn read_input(path: &std::path::Path) -> Result<Vec<u8>> {
    use std::io::Read;
    let fail = |e: std::io::Error| Error::input(format!("{}: cannot read: {e}", path.display()));
    let file = std::fs::File::open(path).map_err(fail)?;
    if file.metadata().is_ok_and(|m| m.is_dir()) {
        return Err(Error::input(format!("{}: is a directory, not a file", path.display())));
    }
    let mut bytes = Vec::new();
    file.take(MAX_FILE_BYTES + 1).read_to_end(&mut bytes).map_err(fail)?;
    if bytes.len() as u64 > MAX_FILE_BYTES {
        return Err(Error::input(format!("{}: larger than the limit of {MAX_FILE_BYTES} bytes (docs/reliability.md)", path.display())));
    }
    Ok(bytes)
}

/// Writes `bytes` to `path` through a sibling temporary file and a rename, so a reader never
/// sees a half-written file and a failed write leaves any earlier file untouched.
pub fn write_atomically(path: &std::path::Path, bytes: &[u8]) -> Result<()> {
    let file_name = path.file_name().ok_or_else(|| Error::input(format!("{}: not a file path", path.display())))?;
    let tmp = path.with_file_name(format!(".{}.tmp-{}", file_name.to_string_lossy(), std::process::id()));
    let fail = |e: std::io::Error| {
        // A disk-full or failed rename leaves no temporary file behind.
        let _ = std::fs::remove_file(&tmp);
        Error::internal(format!("{}: cannot write: {e}", path.display()))
    };
    std::fs::write(&tmp, bytes).map_err(fail)?;
    std::fs::rename(&tmp, path).map_err(fail)
}
