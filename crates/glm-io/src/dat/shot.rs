//! The thesis `.dat` range-image format (SPEC §3, thesis fig. C.4).
//!
//! Text, whitespace separated. Each shot is the robot pose `x y θ` (millimetres,
//! millimetres, degrees) followed by n pairs `angle range` (degrees relative to the
//! heading, millimetres):
//!
//! ```text
//! 1000.0 5000.0 71.6
//! -90.0 3161.5 -89.5 4288.7 -89.0 3336.7 ...
//! ```
//!
//! **Where a shot ends.** Line breaks carry no meaning (files may be wrapped at any
//! width), so the reader is told the number of beams per shot n: each shot is
//! exactly `3 + 2n` numbers. For a simulated run, n is `laser.beam_count()` of
//! `truth.json`. [`detect_beams_per_shot`] guesses n from the first shot's angle
//! sequence when it is not known.
//!
//! The reader ([`DatShotReader`]) streams over any `impl BufRead`, accepts blank lines,
//! CRLF, tabs and trailing spaces, and reports malformed input with the 1-based line
//! number. Values are converted to SI (metres, radians).
use crate::{DatError, OptionError};
use glm_fit::Pose2;
use std::io::{BufRead, Write};

/// How the writer formats numbers. Defaults: 1 decimal for lengths (0.1 mm), 2 for
/// angles (0.01°), 5 pairs per line (as in thesis fig. C.4).
///
/// ```
/// let f = glm_io::DatFormat::default();
/// assert_eq!((f.length_decimals, f.angle_decimals, f.pairs_per_line), (1, 2, 5));
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct DatFormat {
    /// Decimals of millimetre values (pose x, y and ranges). Default 1.
    pub length_decimals: usize,
    /// Decimals of degree values (heading and beam angles). Default 2.
    pub angle_decimals: usize,
    /// `angle range` pairs per line (at least 1). Default 5.
    pub pairs_per_line: usize,
}

impl DatFormat {
    /// Checks the format: at most 17 decimals (more than an `f64` holds), at least one
    /// pair per line.
    ///
    /// ```
    /// let f = glm_io::DatFormat { pairs_per_line: 0, ..Default::default() };
    /// assert_eq!(f.validate().unwrap_err().field, "pairs_per_line");
    /// ```
    pub fn validate(&self) -> Result<(), OptionError> {
        let bad = |field, reason| Err(OptionError { field, reason });
        if self.length_decimals > 17 {
            return bad("length_decimals", "must be at most 17");
        }
        if self.angle_decimals > 17 {
            return bad("angle_decimals", "must be at most 17");
        }
        if self.pairs_per_line == 0 {
            return bad("pairs_per_line", "must be at least 1");
        }
        Ok(())
    }
}

impl Default for DatFormat {
    fn default() -> Self {
        DatFormat {
            length_decimals: 1,
            angle_decimals: 2,
            pairs_per_line: 5,
        }
    }
}

/// One shot of a `.dat` file, in SI units.
///
/// ```
/// let text = "1000.0 5000.0 90.0\n-90.0 1500.0 0.0 2000.0\n";
/// let shot = glm_io::DatShotReader::new(text.as_bytes(), 2).unwrap().next().unwrap().unwrap();
/// assert_eq!(shot.pose.x(), 1.0);
/// assert!((shot.angles[0] + std::f64::consts::FRAC_PI_2).abs() < 1e-12);
/// assert_eq!(shot.ranges, vec![1.5, 2.0]);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct DatShot {
    /// The pose line: `world_from_robot` (metres, radians).
    pub pose: Pose2,
    /// Beam angles relative to the heading, radians.
    pub angles: Vec<f64>,
    /// Ranges, metres.
    pub ranges: Vec<f64>,
}

/// Writes one shot. `pose` in metres/radians, `angles` radians, `ranges` metres.
///
/// ```
/// use glm_fit::Pose2;
/// let mut out = Vec::new();
/// glm_io::write_dat_shot(&mut out, &Pose2::new(1.0, 5.0, 0.5f64.to_radians()), &[-0.1, 0.1], &[3.1615, 32.0],
///     &glm_io::DatFormat::default()).unwrap();
/// assert_eq!(String::from_utf8(out).unwrap(), "1000.0 5000.0 0.50\n-5.73 3161.5 5.73 32000.0\n");
/// ```
pub fn write_dat_shot<W: Write>(
    out: &mut W,
    pose: &Pose2,
    angles: &[f64],
    ranges: &[f64],
    format: &DatFormat,
) -> Result<(), DatError> {
    format.validate()?;
    if angles.len() != ranges.len() {
        return Err(DatError::LengthMismatch {
            angles: angles.len(),
            ranges: ranges.len(),
        });
    }
    let ld = format.length_decimals;
    let ad = format.angle_decimals;
    writeln!(
        out,
        "{:.ld$} {:.ld$} {:.ad$}",
        clean(pose.x() * 1000.0, ld),
        clean(pose.y() * 1000.0, ld),
        clean(pose.theta().to_degrees(), ad)
    )?;
    let per = format.pairs_per_line;
    for (i, (a, r)) in angles.iter().zip(ranges).enumerate() {
        if i % per != 0 {
            out.write_all(b" ")?;
        }
        write!(
            out,
            "{:.ad$} {:.ld$}",
            clean(a.to_degrees(), ad),
            clean(r * 1000.0, ld)
        )?;
        if i % per == per - 1 || i + 1 == angles.len() {
            out.write_all(b"\n")?;
        }
    }
    Ok(())
}

/// Avoids printing "-0.0": values that round to zero print as zero.
fn clean(v: f64, decimals: usize) -> f64 {
    let scale = 10f64.powi(decimals as i32);
    if (v * scale).round() == 0.0 { 0.0 } else { v }
}

/// The start of the comment line that states a file's no-return range:
/// `# no-return range 50 m`.
pub(crate) const NO_RETURN_COMMENT: &str = "no-return range";

/// Streams numbers from a reader with their line numbers; lines starting with `#`
/// are comments.
struct Tokens<R> {
    input: R,
    line: String,
    line_no: usize,
    pos: usize,
    /// The last `# no-return range R m` comment, metres.
    no_return: Option<f64>,
}

impl<R: BufRead> Tokens<R> {
    fn new(input: R) -> Tokens<R> {
        Tokens {
            input,
            line: String::new(),
            line_no: 0,
            pos: 0,
            no_return: None,
        }
    }

    /// The next number and its line; `Ok(None)` at end of input.
    fn next_number(&mut self) -> Result<Option<(f64, usize, &str)>, DatError> {
        loop {
            let rest = &self.line[self.pos..];
            let trimmed = rest.trim_start();
            if !trimmed.is_empty() {
                let start = self.pos + (rest.len() - trimmed.len());
                let len = trimmed
                    .find(|c: char| c.is_whitespace())
                    .unwrap_or(trimmed.len());
                self.pos = start + len;
                let tok = &self.line[start..start + len];
                let v: f64 = tok.parse().map_err(|_| DatError::NotANumber {
                    line: self.line_no,
                    token: tok.to_string(),
                })?;
                if !v.is_finite() {
                    return Err(DatError::InvalidValue {
                        line: self.line_no,
                        token: tok.to_string(),
                        reason: "not finite",
                    });
                }
                return Ok(Some((v, self.line_no, tok)));
            }
            self.line.clear();
            self.pos = 0;
            if self.input.read_line(&mut self.line)? == 0 {
                return Ok(None);
            }
            self.line_no += 1;
            if let Some(comment) = self.line.trim_start().strip_prefix('#') {
                if let Some(rest) = comment.trim().strip_prefix(NO_RETURN_COMMENT)
                    && let Some(Ok(v)) = rest.split_whitespace().next().map(str::parse::<f64>)
                    && v > 0.0
                {
                    self.no_return = Some(v);
                }
                self.line.clear();
            }
        }
    }
}

/// A streaming reader of `.dat` shots over any `impl BufRead`; an iterator of
/// `Result<DatShot, DatError>` that stops after the first error.
///
/// ```
/// // Any wrapping, CRLF, blank lines and trailing spaces are fine.
/// let text = "0 0 0\r\n\r\n -90 1000.0  \r\n-89.5\r\n1001.5 10 \n 20 90 \n-90 500 -89.5 501\n";
/// let shots: Vec<_> = glm_io::DatShotReader::new(text.as_bytes(), 2).unwrap()
///     .collect::<Result<_, _>>().unwrap();
/// assert_eq!(shots.len(), 2);
/// assert_eq!(shots[1].ranges, vec![0.5, 0.501]);
/// // Malformed input names the line.
/// let err = glm_io::DatShotReader::new("0 0 0\n-90 x\n".as_bytes(), 1).unwrap().next().unwrap();
/// assert!(err.unwrap_err().to_string().starts_with("line 2:"));
/// ```
pub struct DatShotReader<R> {
    tokens: Tokens<R>,
    beams: usize,
    done: bool,
}

impl<R: BufRead> DatShotReader<R> {
    /// A reader of shots of `beams_per_shot` beams each.
    pub fn new(input: R, beams_per_shot: usize) -> Result<DatShotReader<R>, DatError> {
        if beams_per_shot == 0 {
            return Err(DatError::ZeroBeams);
        }
        Ok(DatShotReader {
            tokens: Tokens::new(input),
            beams: beams_per_shot,
            done: false,
        })
    }

    /// The no-return range (metres) the input last stated in a
    /// `# no-return range R m` comment line, if any.
    ///
    /// ```
    /// let text = "# no-return range 50 m\n0 0 0 -90 1000\n";
    /// let mut r = glm_io::DatShotReader::new(text.as_bytes(), 1).unwrap();
    /// assert!(r.next().unwrap().is_ok());
    /// assert_eq!(r.no_return_range(), Some(50.0));
    /// ```
    pub fn no_return_range(&self) -> Option<f64> {
        self.tokens.no_return
    }

    /// Beams per shot this reader expects.
    ///
    /// ```
    /// assert_eq!(glm_io::DatShotReader::new(&b""[..], 361).unwrap().beams_per_shot(), 361);
    /// ```
    pub fn beams_per_shot(&self) -> usize {
        self.beams
    }

    /// Reads the next shot; `Ok(None)` at a clean end of input.
    pub fn read_shot(&mut self) -> Result<Option<DatShot>, DatError> {
        let expected = 3 + 2 * self.beams;
        let mut head = [0.0; 3];
        for (i, slot) in head.iter_mut().enumerate() {
            match self.tokens.next_number()? {
                Some((v, _, _)) => *slot = v,
                None if i == 0 => return Ok(None),
                None => {
                    return Err(DatError::Truncated {
                        line: self.tokens.line_no,
                        expected,
                        got: i,
                    });
                }
            }
        }
        let mut angles = Vec::with_capacity(self.beams);
        let mut ranges = Vec::with_capacity(self.beams);
        for k in 0..2 * self.beams {
            match self.tokens.next_number()? {
                Some((v, line, tok)) => {
                    if k % 2 == 0 {
                        angles.push(v.to_radians());
                    } else {
                        if v < 0.0 {
                            return Err(DatError::InvalidValue {
                                line,
                                token: tok.to_string(),
                                reason: "negative range",
                            });
                        }
                        ranges.push(v / 1000.0);
                    }
                }
                None => {
                    return Err(DatError::Truncated {
                        line: self.tokens.line_no,
                        expected,
                        got: 3 + k,
                    });
                }
            }
        }
        Ok(Some(DatShot {
            pose: Pose2::new(head[0] / 1000.0, head[1] / 1000.0, head[2].to_radians()),
            angles,
            ranges,
        }))
    }
}

impl<R: BufRead> Iterator for DatShotReader<R> {
    type Item = Result<DatShot, DatError>;
    fn next(&mut self) -> Option<Self::Item> {
        if self.done {
            return None;
        }
        match self.read_shot() {
            Ok(Some(s)) => Some(Ok(s)),
            Ok(None) => {
                self.done = true;
                None
            }
            Err(e) => {
                self.done = true;
                Some(Err(e))
            }
        }
    }
}

/// Guesses the beams per shot from the first shot of a `.dat` text: after the three
/// pose numbers, beam angles go up by a constant step; the first shot ends where the
/// number at an angle position no longer continues that sequence (within a quarter
/// step) or the input ends. Needs at least two beams in the first shot; returns
/// `None` when no sequence is found. Prefer giving the count when it is known.
///
/// ```
/// let text = "0 0 0 -90 1000 -89.5 1000 -89 1200 5 5 0 -90 800 -89.5 900 -89 950";
/// assert_eq!(glm_io::detect_beams_per_shot(text.as_bytes()), Some(3));
/// ```
pub fn detect_beams_per_shot<R: BufRead>(input: R) -> Option<usize> {
    let mut t = Tokens::new(input);
    let mut next = || t.next_number().ok().flatten().map(|(v, _, _)| v);
    for _ in 0..3 {
        next()?;
    }
    let a0 = next()?;
    next()?;
    let a1 = match next() {
        Some(v) => v,
        None => return Some(1),
    };
    next()?;
    let step = a1 - a0;
    if step <= 0.0 {
        return None;
    }
    let mut n = 2usize;
    loop {
        // Beyond any laser: the reader reports the count as too many beams.
        if n > crate::MAX_BEAMS {
            return Some(n);
        }
        match next() {
            None => return Some(n),
            Some(a) => {
                let predicted = a0 + n as f64 * step;
                if (a - predicted).abs() > 0.25 * step {
                    return Some(n);
                }
                next()?;
                n += 1;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn read_all(text: &str, beams: usize) -> Result<Vec<DatShot>, DatError> {
        DatShotReader::new(text.as_bytes(), beams)?.collect()
    }

    #[test]
    fn reads_the_thesis_example() {
        let text = "1000.0 5000.0 71.6\n\n-90.0 3161.5 -89.5 4288.7 -89.0 3336.7\n\n1031.3 5093.8 71.6\n\n-90.0 3935.6 -89.5 3553.0 -89.0 3649.5\n";
        let shots = read_all(text, 3).unwrap();
        assert_eq!(shots.len(), 2);
        assert!((shots[1].pose.x() - 1.0313).abs() < 1e-12);
        assert!((shots[1].pose.theta() - 71.6f64.to_radians()).abs() < 1e-12);
        assert!((shots[0].ranges[1] - 4.2887).abs() < 1e-12);
        assert!((shots[0].angles[2] - (-89.0f64).to_radians()).abs() < 1e-12);
    }

    #[test]
    fn tolerant_of_wrapping_crlf_blank_lines_and_spaces() {
        let a = "0 0 0\n1 100 2 200 3 300\n5 5 10\n1 10 2 20 3 30\n";
        let b = "  0\t0 0 1\r\n\r\n100 2 \r\n 200 3 300 5 5\n\n\n10 1 10 2 20 3     30   \r\n\n";
        assert_eq!(read_all(a, 3).unwrap(), read_all(b, 3).unwrap());
        assert_eq!(detect_beams_per_shot(b.as_bytes()), Some(3));
    }

    #[test]
    fn malformed_input_names_the_line() {
        let e = read_all("0 0 0\n1 100\n2 abc\n", 2).unwrap_err();
        assert!(matches!(e, DatError::NotANumber { line: 3, .. }), "{e}");
        assert!(e.to_string().contains("line 3"));
        let e = read_all("0 0 0\n1 100\n2\n", 2).unwrap_err();
        assert!(
            matches!(
                e,
                DatError::Truncated {
                    line: 3,
                    expected: 7,
                    got: 6
                }
            ),
            "{e}"
        );
        let e = read_all("0 0\n", 2).unwrap_err();
        assert!(matches!(e, DatError::Truncated { got: 2, .. }), "{e}");
        let e = read_all("0 0 0\n\n1 -100\n", 1).unwrap_err();
        assert!(matches!(e, DatError::InvalidValue { line: 3, .. }), "{e}");
        let e = read_all("0 0 NaN 1 100\n", 1).unwrap_err();
        assert!(matches!(e, DatError::InvalidValue { line: 1, .. }), "{e}");
        assert!(matches!(
            DatShotReader::new(&b""[..], 0),
            Err(DatError::ZeroBeams)
        ));
        assert!(read_all("", 5).unwrap().is_empty());
        assert!(read_all("\n \r\n", 5).unwrap().is_empty());
        let e = DatShotReader::new(&[0xff, 0xfe, b'\n'][..], 1)
            .unwrap()
            .next()
            .unwrap();
        assert!(matches!(e, Err(DatError::Io(_))));
    }

    #[test]
    fn round_trip_is_exact_at_the_written_precision() {
        use rand::RngExt;
        let mut rng = glm_fit::rng_from_seed(5);
        let format = DatFormat::default();
        let mut text = Vec::new();
        let mut shots = Vec::new();
        for _ in 0..20 {
            let pose = Pose2::new(
                rng.random_range(-50.0..50.0),
                rng.random_range(-50.0..50.0),
                rng.random_range(-3.2..3.2),
            );
            let angles: Vec<f64> = (0..37)
                .map(|k| (-90.0 + 5.0 * k as f64).to_radians())
                .collect();
            let ranges: Vec<f64> = (0..37).map(|_| rng.random_range(0.0..32.0)).collect();
            write_dat_shot(&mut text, &pose, &angles, &ranges, &format).unwrap();
            shots.push((pose, angles, ranges));
        }
        let read: Vec<DatShot> = DatShotReader::new(&text[..], 37)
            .unwrap()
            .collect::<Result<_, _>>()
            .unwrap();
        assert_eq!(read.len(), 20);
        let mut again = Vec::new();
        for (s, (pose, _, ranges)) in read.iter().zip(&shots) {
            assert!((s.pose.x() - pose.x()).abs() <= 0.5e-4 + 1e-12);
            for (a, b) in s.ranges.iter().zip(ranges) {
                assert!((a - b).abs() <= 0.5e-4 + 1e-12);
            }
            write_dat_shot(&mut again, &s.pose, &s.angles, &s.ranges, &format).unwrap();
        }
        assert_eq!(
            String::from_utf8(again).unwrap(),
            String::from_utf8(text).unwrap()
        );
    }

    #[test]
    fn writer_checks_lengths_and_avoids_negative_zero() {
        let mut out = Vec::new();
        assert!(matches!(
            write_dat_shot(
                &mut out,
                &Pose2::identity(),
                &[0.0],
                &[],
                &DatFormat::default()
            ),
            Err(DatError::LengthMismatch { .. })
        ));
        let mut out = Vec::new();
        write_dat_shot(
            &mut out,
            &Pose2::new(-1e-9, 0.0, -1e-9),
            &[-1e-9],
            &[1.0],
            &DatFormat::default(),
        )
        .unwrap();
        assert_eq!(
            String::from_utf8(out).unwrap(),
            "0.0 0.0 0.00\n0.00 1000.0\n"
        );
    }
}
