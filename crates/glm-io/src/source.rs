//! Byte sources: files, transparently gunzipped, read line by line with line numbers.
//! Every text source caps its line length ([`MAX_LINE_BYTES`]), so a file without line
//! breaks (`/dev/zero`, a gzip bomb of one line) is an error, not an allocation.
use crate::error::{Location, ReadError, ReadErrorKind};
use flate2::read::MultiGzDecoder;
use std::fs::File;
use std::io::{BufRead, BufReader, Read};
use std::path::{Path, PathBuf};

/// The longest line any text reader accepts, in bytes (after decompression): 32 MiB,
/// room for a million beams of CARMEN or LaserScan JSON text on one line
/// ([`crate::MAX_BEAMS`]).
///
/// ```
/// assert_eq!(glm_io::MAX_LINE_BYTES, 32 << 20);
/// ```
pub const MAX_LINE_BYTES: usize = 32 << 20;

/// A [`BufRead`] that fails with [`std::io::ErrorKind::InvalidData`] once more than
/// `cap` bytes pass without a line break, so no reader ever buffers a longer line.
pub(crate) struct LineCap<R> {
    inner: R,
    since_newline: usize,
    cap: usize,
}

impl<R: BufRead> LineCap<R> {
    pub(crate) fn new(inner: R, cap: usize) -> LineCap<R> {
        LineCap {
            inner,
            since_newline: 0,
            cap,
        }
    }
}

impl<R: BufRead> Read for LineCap<R> {
    fn read(&mut self, out: &mut [u8]) -> std::io::Result<usize> {
        let buf = self.fill_buf()?;
        let n = buf.len().min(out.len());
        out[..n].copy_from_slice(&buf[..n]);
        self.consume(n);
        Ok(n)
    }
}

impl<R: BufRead> BufRead for LineCap<R> {
    fn fill_buf(&mut self) -> std::io::Result<&[u8]> {
        if self.since_newline > self.cap {
            return Err(std::io::Error::new(
                std::io::ErrorKind::InvalidData,
                format!(
                    "a line longer than {} MiB (the limit of a text log line)",
                    self.cap >> 20
                ),
            ));
        }
        self.inner.fill_buf()
    }

    fn consume(&mut self, n: usize) {
        if let Ok(buf) = self.inner.fill_buf() {
            let taken = &buf[..n.min(buf.len())];
            self.since_newline = match taken.iter().rposition(|&b| b == b'\n') {
                Some(i) => taken.len() - 1 - i,
                None => self.since_newline.saturating_add(taken.len()),
            };
        }
        self.inner.consume(n);
    }
}

/// The first bytes of every gzip stream.
pub(crate) const GZIP_MAGIC: [u8; 2] = [0x1f, 0x8b];

/// Opens `path` for buffered reading, gunzipping when the content starts with the gzip
/// magic (whatever the extension).
pub(crate) fn open_text(path: &Path) -> Result<Box<dyn BufRead + Send>, ReadError> {
    let file = File::open(path).map_err(|e| io_err(path, Location::File, e))?;
    let mut raw = BufReader::with_capacity(1 << 16, file);
    let head = raw
        .fill_buf()
        .map_err(|e| io_err(path, Location::Byte(0), e))?;
    if head.starts_with(&GZIP_MAGIC) {
        Ok(Box::new(LineCap::new(
            BufReader::with_capacity(1 << 16, MultiGzDecoder::new(raw)),
            MAX_LINE_BYTES,
        )))
    } else {
        Ok(Box::new(LineCap::new(raw, MAX_LINE_BYTES)))
    }
}

/// Reads up to `n` bytes of the (decompressed) start of `path`, for format detection.
pub(crate) fn peek(path: &Path, n: usize) -> Result<Vec<u8>, ReadError> {
    let mut reader = open_text(path)?;
    let mut out = vec![0u8; n];
    let mut got = 0;
    while got < n {
        match reader.read(&mut out[got..]) {
            Ok(0) => break,
            Ok(k) => got += k,
            Err(e) if e.kind() == std::io::ErrorKind::Interrupted => continue,
            // A stream that breaks later (truncated gzip) is reported by the reader,
            // with its line number; detection works on what could be read.
            Err(_) if got > 0 => break,
            Err(e) => return Err(io_err(path, Location::Byte(0), e)),
        }
    }
    out.truncate(got);
    Ok(out)
}

pub(crate) fn io_err(path: &Path, at: Location, e: std::io::Error) -> ReadError {
    ReadError::new(path, at, ReadErrorKind::Io(e))
}

/// A text file read one line at a time into a reused buffer, counting lines (1-based).
pub(crate) struct Lines {
    reader: Box<dyn BufRead + Send>,
    path: PathBuf,
    buf: Vec<u8>,
    line: u64,
    done: bool,
}

impl Lines {
    pub(crate) fn open(path: &Path) -> Result<Lines, ReadError> {
        Ok(Lines {
            reader: open_text(path)?,
            path: path.to_path_buf(),
            buf: Vec::with_capacity(1 << 12),
            line: 0,
            done: false,
        })
    }

    /// The number of the line last returned.
    pub(crate) fn line(&self) -> u64 {
        self.line
    }

    pub(crate) fn path(&self) -> &Path {
        &self.path
    }

    /// An error at the current line.
    pub(crate) fn error(&self, kind: ReadErrorKind) -> ReadError {
        ReadError::new(&self.path, Location::Line(self.line), kind)
    }

    /// The next line without its line terminator; `None` at the end of the file.
    pub(crate) fn next_line(&mut self) -> Option<Result<&str, ReadError>> {
        if self.done {
            return None;
        }
        self.buf.clear();
        match self.reader.read_until(b'\n', &mut self.buf) {
            Ok(0) => {
                self.done = true;
                None
            }
            Ok(_) => {
                self.line += 1;
                while matches!(self.buf.last(), Some(b'\n' | b'\r')) {
                    self.buf.pop();
                }
                match std::str::from_utf8(&self.buf) {
                    Ok(s) => Some(Ok(s)),
                    Err(e) => {
                        self.done = true;
                        Some(Err(ReadError::new(
                            &self.path,
                            Location::Line(self.line),
                            ReadErrorKind::Syntax(format!(
                                "not UTF-8 text (byte {} of the line)",
                                e.valid_up_to() + 1
                            )),
                        )))
                    }
                }
            }
            Err(e) => {
                self.done = true;
                Some(Err(io_err(&self.path, Location::Line(self.line + 1), e)))
            }
        }
    }
}

/// Parses a number token; `what` names the field for the error message.
pub(crate) fn parse_f64(token: &str, what: &str) -> Result<f64, ReadErrorKind> {
    token
        .parse::<f64>()
        .map_err(|_| ReadErrorKind::Syntax(format!("{what}: {token:?} is not a number")))
}
