//! Atomic file output: write to a temporary file in the target's directory, then
//! rename it over the target, so readers never see a half-written file. Built on
//! `tempfile::NamedTempFile` (unique name, removed on drop, `persist` = rename).
//!
//! Every temporary file or directory alive is also listed process-wide, so that a
//! command-line tool's Ctrl-C/SIGTERM handler, which ends the process without running
//! destructors, can remove them first ([`remove_temporary_files`]).
use crate::WriteError;
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use tempfile::NamedTempFile;

/// The temporary files and directories alive in this process.
static LIVE: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

/// A temporary path listed in [`LIVE`] for as long as this value lives.
pub(crate) struct Registered(PathBuf);

impl Registered {
    pub(crate) fn new(path: &Path) -> Registered {
        if let Ok(mut live) = LIVE.lock() {
            live.push(path.to_path_buf());
        }
        Registered(path.to_path_buf())
    }
}

impl Drop for Registered {
    fn drop(&mut self) {
        if let Ok(mut live) = LIVE.lock()
            && let Some(k) = live.iter().rposition(|p| *p == self.0)
        {
            live.swap_remove(k);
        }
    }
}

/// Removes every temporary file and directory that glm-io writers have open in this
/// process, and returns how many were removed. For a signal handler that is about to
/// end the process (Ctrl-C, SIGTERM), where the writers' own clean-up on drop never
/// runs; the targets are left as they were before the writers started.
///
/// ```
/// let dir = std::env::temp_dir().join(format!("glm-io-doc-rm-{}", std::process::id()));
/// std::fs::create_dir_all(&dir).unwrap();
/// let f = glm_io::AtomicFile::create(&dir.join("out.txt")).unwrap();
/// assert_eq!(glm_io::remove_temporary_files(), 1);
/// assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 0);
/// drop(f);
/// # std::fs::remove_dir_all(&dir).ok();
/// ```
pub fn remove_temporary_files() -> usize {
    let paths: Vec<PathBuf> = match LIVE.lock() {
        Ok(mut live) => live.drain(..).collect(),
        Err(_) => return 0,
    };
    paths
        .iter()
        .filter(|p| {
            if p.is_dir() {
                std::fs::remove_dir_all(p).is_ok()
            } else {
                std::fs::remove_file(p).is_ok()
            }
        })
        .count()
}

/// A file being written atomically: bytes go to a temporary file next to the target;
/// [`AtomicFile::commit`] renames it into place. Dropping without committing removes
/// the temporary file and leaves any existing target untouched.
///
/// ```
/// use std::io::Write;
/// let dir = std::env::temp_dir().join(format!("glm-io-doc-atomic-{}", std::process::id()));
/// std::fs::create_dir_all(&dir).unwrap();
/// let path = dir.join("out.txt");
/// let mut f = glm_io::AtomicFile::create(&path).unwrap();
/// writeln!(f, "hello").unwrap();
/// assert!(!path.exists()); // not visible until committed
/// f.commit().unwrap();
/// assert_eq!(std::fs::read_to_string(&path).unwrap(), "hello\n");
/// # std::fs::remove_dir_all(&dir).ok();
/// ```
pub struct AtomicFile {
    target: PathBuf,
    out: Option<BufWriter<NamedTempFile>>,
    // Dropped after `out` (field order), which deletes the file when not committed.
    _live: Registered,
}

impl AtomicFile {
    /// Starts writing `target` (its directory must exist).
    pub fn create(target: &Path) -> Result<AtomicFile, WriteError> {
        let dir = match target.parent() {
            Some(d) if !d.as_os_str().is_empty() => d,
            _ => Path::new("."),
        };
        let name = target.file_name().ok_or_else(|| {
            WriteError::Invalid(format!("{} is not a file path", target.display()))
        })?;
        // A hidden name that says whose temporary file it is.
        let prefix = format!(".{}.", name.to_string_lossy());
        let mut builder = tempfile::Builder::new();
        builder.prefix(&prefix).suffix(".tmp");
        // The mode a plain `File::create` gives (0666 less the umask), not tempfile's
        // private 0600: the temporary file becomes the output.
        #[cfg(unix)]
        {
            use std::os::unix::fs::PermissionsExt;
            builder.permissions(std::fs::Permissions::from_mode(0o666));
        }
        let file = builder.tempfile_in(dir).map_err(|source| WriteError::Io {
            path: target.to_path_buf(),
            source,
        })?;
        Ok(AtomicFile {
            target: target.to_path_buf(),
            _live: Registered::new(file.path()),
            out: Some(BufWriter::with_capacity(1 << 16, file)),
        })
    }

    /// The final path.
    pub fn target(&self) -> &Path {
        &self.target
    }

    /// Flushes, syncs and renames the temporary file over the target.
    pub fn commit(mut self) -> Result<(), WriteError> {
        let err = |source| WriteError::Io {
            path: self.target.clone(),
            source,
        };
        let out = self
            .out
            .take()
            .ok_or_else(|| err(io::Error::other("already committed")))?;
        let file = out.into_inner().map_err(|e| err(e.into_error()))?;
        file.as_file().sync_all().map_err(err)?;
        file.persist(&self.target).map_err(|e| err(e.error))?;
        Ok(())
    }

    fn writer(&mut self) -> io::Result<&mut BufWriter<NamedTempFile>> {
        self.out
            .as_mut()
            .ok_or_else(|| io::Error::other("already committed"))
    }

    /// Maps an I/O error of this file into a [`WriteError`] naming the target.
    pub fn error(&self, source: io::Error) -> WriteError {
        WriteError::Io {
            path: self.target.clone(),
            source,
        }
    }
}

impl Write for AtomicFile {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        self.writer()?.write(buf)
    }

    fn flush(&mut self) -> io::Result<()> {
        self.writer()?.flush()
    }
}

impl io::Seek for AtomicFile {
    fn seek(&mut self, pos: io::SeekFrom) -> io::Result<u64> {
        self.writer()?.seek(pos)
    }
}

/// Writes `bytes` to `target` atomically (see [`AtomicFile`]).
///
/// ```
/// let p = std::env::temp_dir().join(format!("glm-io-doc-write-{}.txt", std::process::id()));
/// glm_io::write_file_atomic(&p, b"42\n").unwrap();
/// assert_eq!(std::fs::read_to_string(&p).unwrap(), "42\n");
/// # std::fs::remove_file(&p).ok();
/// ```
pub fn write_file_atomic(target: &Path, bytes: &[u8]) -> Result<(), WriteError> {
    write_atomic(target, |f| f.write_all(bytes))
}

/// Writes `target` atomically with `f`, which gets a buffered writer.
pub(crate) fn write_atomic<F>(target: &Path, f: F) -> Result<(), WriteError>
where
    F: FnOnce(&mut AtomicFile) -> io::Result<()>,
{
    let mut file = AtomicFile::create(target)?;
    f(&mut file).map_err(|e| file.error(e))?;
    file.commit()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn temp_dir(name: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("glm-io-atomic-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    fn names(dir: &Path) -> Vec<String> {
        let mut v: Vec<String> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    }

    #[test]
    fn replaces_the_target_only_on_commit_and_leaves_no_temporary_file() {
        let dir = temp_dir("commit");
        let target = dir.join("a.txt");
        std::fs::write(&target, "old").unwrap();
        let mut f = AtomicFile::create(&target).unwrap();
        f.write_all(b"new").unwrap();
        assert_eq!(
            names(&dir).len(),
            2,
            "the temporary file sits beside the target"
        );
        assert_eq!(std::fs::read_to_string(&target).unwrap(), "old");
        f.commit().unwrap();
        assert_eq!(std::fs::read_to_string(&target).unwrap(), "new");
        assert_eq!(names(&dir), vec!["a.txt"]);
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn dropping_without_commit_keeps_the_old_target() {
        let dir = temp_dir("drop");
        let target = dir.join("b.txt");
        std::fs::write(&target, "old").unwrap();
        let mut f = AtomicFile::create(&target).unwrap();
        f.write_all(b"half").unwrap();
        drop(f);
        assert_eq!(std::fs::read_to_string(&target).unwrap(), "old");
        assert_eq!(names(&dir), vec!["b.txt"]);
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn errors_name_the_target() {
        let dir = temp_dir("errors");
        let missing = dir.join("no/such/dir/c.txt");
        let e = AtomicFile::create(&missing).err().unwrap();
        assert!(e.to_string().contains("c.txt"), "{e}");
        assert!(matches!(
            AtomicFile::create(Path::new("/")),
            Err(WriteError::Invalid(_))
        ));
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[cfg(unix)]
    #[test]
    fn output_has_the_usual_mode_not_a_private_one() {
        use std::os::unix::fs::PermissionsExt;
        let dir = temp_dir("mode");
        let plain = dir.join("plain.txt");
        std::fs::write(&plain, "x").unwrap();
        let atomic = dir.join("atomic.txt");
        write_file_atomic(&atomic, b"x").unwrap();
        let mode = |p: &Path| std::fs::metadata(p).unwrap().permissions().mode() & 0o777;
        assert_eq!(mode(&atomic), mode(&plain));
        let _ = std::fs::remove_dir_all(&dir);
    }
}
