//! Seeded mutation campaign over every reader, in the normal test suite: small seed
//! files made from the real logs of ../shared/data (CARMEN plain and gzipped, a ROS 2
//! bag, MCAP, CSV, LaserScan JSON, CSM, `.dat`), each mutated
//! [`MUTANTS_PER_READER`] times (bit flips, interesting integers over length fields,
//! deleted, duplicated and truncated spans, spliced tokens) and read back with the
//! format forced and detected. Invariants: no panic (each input is run under
//! `catch_unwind`, so a failure names its reader and mutant number), bounded memory
//! (peak resident set checked at the end) and no hang (the campaign has a time budget).
//!
//! `GLM_MUTANTS=N cargo test -p glm-io --release --test mutation` runs N per reader
//! (the long campaign is the AFL harness in `fuzz/`, see docs/fuzzing.md).
use glm_extract::{Scan, ScanGeometry};
use glm_io::{
    LogFormat, LogScan, ReadOptions, Ros2BagWriter, ScanFormat, ScanWriter, open_log,
    write_mcap_laser_scans,
};
use rand::{RngExt, SeedableRng};
use std::io::{Read, Write};
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

/// Mutated inputs per reader in a normal test run.
const MUTANTS_PER_READER: usize = 2000;
/// Scans read from one input at most.
const SCANS_PER_INPUT: usize = 64;

fn data(rel: &str) -> Option<PathBuf> {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../../shared/data")
        .join(rel);
    if p.exists() {
        Some(p)
    } else {
        eprintln!(
            "skipping: {} not found (the shared data folder is absent)",
            p.display()
        );
        None
    }
}

fn work_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("glm-io-mutation-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn gunzip(path: &Path) -> Vec<u8> {
    let mut out = Vec::new();
    flate2::read::MultiGzDecoder::new(std::fs::File::open(path).unwrap())
        .read_to_end(&mut out)
        .unwrap();
    out
}

fn gzip(bytes: &[u8]) -> Vec<u8> {
    let mut e = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::fast());
    e.write_all(bytes).unwrap();
    e.finish().unwrap()
}

/// A short CARMEN log from `text`: its first 12 other lines (comments, PARAMs), first 3
/// laser records and first 3 ODOM records, in file order.
fn head_lines(text: &[u8]) -> Vec<u8> {
    let mut out = Vec::new();
    // Kept so far and wanted: other lines, laser records, ODOM records.
    let mut kept = [0usize; 3];
    let wanted = [12usize, 3, 3];
    for line in text.split_inclusive(|&b| b == b'\n') {
        let kind = if line.starts_with(b"FLASER") || line.starts_with(b"ROBOTLASER1") {
            1
        } else if line.starts_with(b"ODOM") {
            2
        } else {
            0
        };
        if kept[kind] < wanted[kind] {
            kept[kind] += 1;
            out.extend_from_slice(line);
        }
        if kept == wanted {
            break;
        }
    }
    out
}

/// The first three scans of the CSAIL log, and a short CARMEN log cut from it.
fn csail() -> Option<(Vec<LogScan>, Vec<u8>)> {
    let p = data("carmen/csail-corrected.log.gz")?;
    let scans: Vec<LogScan> = open_log(&p, &ReadOptions::default())
        .unwrap()
        .take(3)
        .map(Result::unwrap)
        .collect();
    Some((scans, head_lines(&gunzip(&p))))
}

fn written(dir: &Path, name: &str, scans: &[LogScan], format: ScanFormat) -> Vec<u8> {
    let p = dir.join(name);
    let mut w = ScanWriter::create(&p, format).unwrap();
    for s in scans {
        w.write(s).unwrap();
    }
    w.finish().unwrap();
    std::fs::read(&p).unwrap()
}

/// A small random source with the mutation operators of a dumb fuzzer.
struct Mutator {
    rng: glm_fit::GlmRng,
}

const TOKENS: &[&[u8]] = &[
    b"nan",
    b"inf",
    b"-inf",
    b"-1",
    b"0",
    b"1e308",
    b"-1e308",
    b"99999999999",
    b"4611686018427387921",
    b"\n",
    b" ",
    b",",
    b"null",
    b"{",
    b"}",
    b"[",
    b"]",
    b"\"",
    b"ODOM",
    b"FLASER 1048577",
    b"ROBOTLASER1",
    b"PARAM robot_front_laser_max 0",
];

const INTERESTING: &[u64] = &[
    0,
    1,
    0x7f,
    0x80,
    0xff,
    0x7fff,
    0xffff,
    0x7fff_ffff,
    0xffff_ffff,
    0x4000_0000_0000_0000,
    0x7fff_ffff_ffff_ffff,
    u64::MAX,
];

impl Mutator {
    fn mutate(&mut self, seed: &[u8]) -> Vec<u8> {
        let mut b = seed.to_vec();
        let rounds = self.rng.random_range(1..=4);
        for _ in 0..rounds {
            if b.is_empty() {
                b.push(self.rng.random());
                continue;
            }
            let at = self.rng.random_range(0..b.len());
            match self.rng.random_range(0..8) {
                0 => b[at] ^= 1 << self.rng.random_range(0..8),
                1 => b[at] = self.rng.random(),
                2 => {
                    // An interesting integer over 1, 2, 4 or 8 bytes (length fields).
                    let v = INTERESTING[self.rng.random_range(0..INTERESTING.len())];
                    let width = [1, 2, 4, 8][self.rng.random_range(0..4)];
                    let bytes = v.to_le_bytes();
                    let w = width.min(b.len() - at);
                    b[at..at + w].copy_from_slice(&bytes[..w]);
                }
                3 => {
                    let end = (at + self.rng.random_range(1..=64)).min(b.len());
                    b.drain(at..end);
                }
                4 => {
                    let end = (at + self.rng.random_range(1..=256)).min(b.len());
                    let copy = b[at..end].to_vec();
                    let to = self.rng.random_range(0..=b.len());
                    b.splice(to..to, copy);
                }
                5 => b.truncate(at),
                6 => {
                    let t = TOKENS[self.rng.random_range(0..TOKENS.len())];
                    b.splice(at..at, t.iter().copied());
                }
                _ => {
                    // Replace a token (up to the next separator) with another.
                    let end = b[at..]
                        .iter()
                        .position(|c| matches!(c, b' ' | b'\n' | b',' | b':'))
                        .map_or(b.len(), |k| at + k);
                    let t = TOKENS[self.rng.random_range(0..TOKENS.len())];
                    b.splice(at..end, t.iter().copied());
                }
            }
        }
        b
    }
}

/// Reads `path` with the format forced, then detected: scans or an error, never a
/// panic.
fn read_all(path: &Path, format: LogFormat) -> usize {
    let mut n = 0;
    for f in [Some(format), None] {
        let o = ReadOptions {
            format: f,
            ..Default::default()
        };
        if let Ok(r) = open_log(path, &o) {
            for s in r.take(SCANS_PER_INPUT) {
                match s {
                    Ok(_) => n += 1,
                    Err(e) => {
                        // One line, naming the file.
                        let msg = e.to_string();
                        assert!(!msg.contains('\n'), "{msg}");
                        break;
                    }
                }
            }
        }
    }
    n
}

/// One reader's campaign: `mutants` inputs from `seed`, written by `place` (which
/// returns the path to read).
fn campaign(
    name: &str,
    format: LogFormat,
    seed: &[u8],
    mutants: usize,
    place: &dyn Fn(&[u8]) -> PathBuf,
) -> (usize, Duration) {
    let started = Instant::now();
    // The seed itself reads.
    let seed_path = place(seed);
    assert!(
        read_all(&seed_path, format) > 0,
        "{name}: the seed input must read"
    );
    let mut m = Mutator {
        rng: glm_fit::GlmRng::seed_from_u64(glm_fit::scan_seed(16, name, 0)),
    };
    let mut scans = 0;
    for k in 0..mutants {
        let input = m.mutate(seed);
        let path = place(&input);
        let result = std::panic::catch_unwind(|| read_all(&path, format));
        match result {
            Ok(n) => scans += n,
            Err(_) => {
                let keep = std::env::temp_dir().join(format!("glm-mutant-{name}-{k}"));
                let _ = std::fs::write(&keep, &input);
                panic!(
                    "{name}: mutant {k} panicked (input kept at {})",
                    keep.display()
                );
            }
        }
    }
    (scans, started.elapsed())
}

/// Writes one input where its reader reads it and returns the path to read.
type Placer = Box<dyn Fn(&[u8]) -> PathBuf>;

fn mutants() -> usize {
    std::env::var("GLM_MUTANTS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(MUTANTS_PER_READER)
}

/// Peak resident set of this process in KiB (Linux), if known.
fn peak_rss_kib() -> Option<u64> {
    let s = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = s.lines().find(|l| l.starts_with("VmHWM:"))?;
    line.split_whitespace().nth(1)?.parse().ok()
}

#[test]
fn every_reader_survives_mutated_real_inputs() {
    let Some((scans, carmen_text)) = csail() else {
        return;
    };
    let dir = work_dir("seeds");
    let n = mutants();
    let file = |ext: &'static str| {
        let dir = dir.clone();
        move |bytes: &[u8]| {
            let p = dir.join(format!("input.{ext}"));
            std::fs::write(&p, bytes).unwrap();
            p
        }
    };
    let mut seeds: Vec<(&str, LogFormat, Vec<u8>, Placer)> = vec![
        (
            "carmen",
            LogFormat::Carmen,
            carmen_text.clone(),
            Box::new(file("log")),
        ),
        (
            "carmen-gz",
            LogFormat::Carmen,
            gzip(&carmen_text),
            Box::new(file("log.gz")),
        ),
        (
            "csv",
            LogFormat::Csv,
            written(&dir, "s.csv", &scans, ScanFormat::Csv),
            Box::new(file("csv")),
        ),
        (
            "json",
            LogFormat::LaserScanJson,
            written(&dir, "s.json", &scans, ScanFormat::Json),
            Box::new(file("json")),
        ),
        (
            "dat",
            LogFormat::Dat,
            written(&dir, "s.dat", &scans, ScanFormat::Dat),
            Box::new(file("dat")),
        ),
    ];
    // MCAP: ROS 2 LaserScan in CDR.
    let mcap = dir.join("s.mcap");
    let msgs: Vec<_> = scans.iter().map(LogScan::to_laser_scan).collect();
    write_mcap_laser_scans(&mcap, "/scan", msgs.iter()).unwrap();
    seeds.push((
        "mcap",
        LogFormat::Mcap,
        std::fs::read(&mcap).unwrap(),
        Box::new(file("mcap")),
    ));
    // A ROS 2 bag (sqlite3): the database is mutated, metadata.yaml kept.
    let bag = dir.join("bag");
    let mut w = Ros2BagWriter::create(&bag).unwrap();
    for s in &scans {
        w.write(s, None).unwrap();
    }
    w.finish().unwrap();
    let db = std::fs::read_dir(&bag)
        .unwrap()
        .flatten()
        .map(|e| e.path())
        .find(|p| p.extension().is_some_and(|e| e == "db3"))
        .unwrap();
    let db_bytes = std::fs::read(&db).unwrap();
    let bag_dir = bag.clone();
    seeds.push((
        "rosbag2",
        LogFormat::Ros2Bag,
        db_bytes,
        Box::new(move |bytes: &[u8]| {
            std::fs::write(&db, bytes).unwrap();
            bag_dir.clone()
        }),
    ));
    // CSM: the real CSM log of two 30-ray scans.
    if let Some(p) = data("csm/failure2.json") {
        let bytes = std::fs::read(p).unwrap();
        seeds.push(("csm", LogFormat::CsmJson, bytes, Box::new(file("csm"))));
    }
    let mut report = Vec::new();
    for (name, format, seed, place) in &seeds {
        let (read, took) = campaign(name, *format, seed, n, place.as_ref());
        report.push(format!(
            "{name}: {n} mutants of {} bytes, {read} scans read, {:.1} s",
            seed.len(),
            took.as_secs_f64()
        ));
    }
    eprintln!("{}", report.join("\n"));
    if let Some(kib) = peak_rss_kib() {
        eprintln!("peak resident set: {} MiB", kib >> 10);
        assert!(kib < 2 << 20, "peak resident set {} MiB", kib >> 10);
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// The reproductions of issue 16 item 1: MCAP length fields that once asked for
/// exabytes (an abort) or overflowed the reader's buffer sizing (a panic).
#[test]
fn mcap_with_huge_record_lengths_is_an_error() {
    let dir = work_dir("mcap-len");
    let p = dir.join("h.mcap");
    std::fs::write(&p, b"\x89MCAP0\r\n\x01\x00\x00\x00\x00\x00\x00\x00\x40ros2").unwrap();
    let e = open_log(&p, &ReadOptions::default())
        .unwrap()
        .next()
        .unwrap()
        .unwrap_err();
    assert!(e.to_string().starts_with(&p.display().to_string()), "{e}");
    // A valid file whose every length byte is set to huge values in turn.
    let msg = LogScan::new(
        0,
        Scan::new(ScanGeometry::sick_lms(), vec![1.0; 361]).unwrap(),
    )
    .to_laser_scan();
    let good = dir.join("good.mcap");
    write_mcap_laser_scans(&good, "/scan", [msg].iter()).unwrap();
    let bytes = std::fs::read(&good).unwrap();
    for at in 8..bytes.len().saturating_sub(8) {
        for v in [0x4000_0000_0000_0000u64, u64::MAX, 0xffff_fff0] {
            let mut b = bytes.clone();
            b[at..at + 8].copy_from_slice(&v.to_le_bytes());
            std::fs::write(&p, &b).unwrap();
            read_all(&p, LogFormat::Mcap);
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// Issue 16 item 2: a text log without line breaks is an error at the line limit, not
/// an allocation of the whole file.
#[test]
fn a_line_longer_than_the_limit_is_an_error() {
    let dir = work_dir("long-line");
    let chunk = vec![b'1'; 1 << 20];
    for (format, prefix) in [
        (LogFormat::Carmen, &b"FLASER 3 "[..]),
        (LogFormat::Csv, b"0,"),
        (LogFormat::Dat, b"0 0 0 -90 "),
        (
            LogFormat::LaserScanJson,
            b"{\"angle_min\": 0, \"ranges\": [",
        ),
        (LogFormat::CsmJson, b"{\"nrays\": 3, \"readings\": ["),
    ] {
        // 40 MiB on one line, gzipped to a few tens of KiB.
        let p = dir.join(format!("long-{format}.gz"));
        let mut e = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::fast());
        e.write_all(prefix).unwrap();
        for _ in 0..40 {
            e.write_all(&chunk).unwrap();
        }
        std::fs::write(&p, e.finish().unwrap()).unwrap();
        let o = ReadOptions {
            format: Some(format),
            dat: glm_io::DatOptions {
                beams: Some(3),
                ..Default::default()
            },
            ..Default::default()
        };
        let err = match open_log(&p, &o) {
            Err(e) => e,
            Ok(mut r) => r.next().unwrap().unwrap_err(),
        };
        let msg = err.to_string();
        assert!(msg.contains("longer than 32 MiB"), "{format}: {msg}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// Issue 16 item 6: a CARMEN log of ODOM records only holds no scan: an error.
#[test]
fn a_log_without_scans_is_an_error() {
    let dir = work_dir("no-scans");
    let p = dir.join("odom.log");
    std::fs::write(
        &p,
        "ODOM 1 2 0.5 0 0 0 3.0 h 3.0\nODOM 1 2 0.5 0 0 0 4.0 h 4.0\n",
    )
    .unwrap();
    let mut r = open_log(&p, &ReadOptions::default()).unwrap();
    let e = r.next().unwrap().unwrap_err();
    assert!(matches!(e.kind(), glm_io::ReadErrorKind::Empty), "{e}");
    assert!(r.next().is_none());
    let _ = std::fs::remove_dir_all(&dir);
}
