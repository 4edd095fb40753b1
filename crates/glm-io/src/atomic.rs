//! Atomic file output: write to a temporary file in the target's directory, then
//! rename it over the target, so readers never see a half-written file.
use crate::WriteError;
use std::fs::File;
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

static COUNTER: AtomicU64 = AtomicU64::new(0);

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
    temp: PathBuf,
    out: Option<BufWriter<File>>,
}

impl AtomicFile {
    /// Starts writing `target` (its directory must exist).
    pub fn create(target: &Path) -> Result<AtomicFile, WriteError> {
        let dir = match target.parent() {
            Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
            _ => PathBuf::from("."),
        };
        let name = target.file_name().ok_or_else(|| {
            WriteError::Invalid(format!("{} is not a file path", target.display()))
        })?;
        let temp = dir.join(format!(
            ".{}.tmp-{}-{}",
            name.to_string_lossy(),
            std::process::id(),
            COUNTER.fetch_add(1, Ordering::Relaxed)
        ));
        let file = File::create(&temp).map_err(|source| WriteError::Io {
            path: target.to_path_buf(),
            source,
        })?;
        Ok(AtomicFile {
            target: target.to_path_buf(),
            temp,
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
        file.sync_all().map_err(err)?;
        drop(file);
        std::fs::rename(&self.temp, &self.target).map_err(err)
    }

    fn writer(&mut self) -> io::Result<&mut BufWriter<File>> {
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

impl Drop for AtomicFile {
    fn drop(&mut self) {
        if self.out.take().is_some() {
            let _ = std::fs::remove_file(&self.temp);
        }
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
