//! Arbitrary bytes and mangled records through every reader: errors or scans, never a
//! panic.
use glm_io::{LogFormat, ReadOptions, open_log};
use proptest::prelude::*;
use std::path::PathBuf;

fn temp(name: &str) -> PathBuf {
    std::env::temp_dir().join(format!("glm-io-nopanic-{}-{name}", std::process::id()))
}

fn read_every_way(bytes: &[u8], tag: &str) {
    let path = temp(tag);
    std::fs::write(&path, bytes).unwrap();
    // Detection, then every forced format.
    let mut formats: Vec<Option<LogFormat>> = vec![None];
    formats.extend(LogFormat::ALL.iter().copied().map(Some));
    for f in formats {
        let o = ReadOptions {
            format: f,
            ..Default::default()
        };
        if let Ok(r) = open_log(&path, &o) {
            for s in r.take(50) {
                if s.is_err() {
                    break;
                }
            }
        }
    }
    let _ = std::fs::remove_file(&path);
}

const TOKENS: &[&str] = &[
    "FLASER",
    "ROBOTLASER1",
    "ODOM",
    "PARAM",
    "3",
    "181",
    "-1",
    "1e308",
    "nan",
    "inf",
    "-inf",
    "0",
    "0.5",
    "x",
    ",",
    ";",
    "{",
    "}",
    "[",
    "]",
    "\"nrays\":",
    "\"readings\":",
    "\"ranges\":",
    "\"angle_min\":",
    "null",
    "\n",
    " ",
    "angle,range",
    "99999999999",
];

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, .. ProptestConfig::default() })]

    #[test]
    fn random_bytes_never_panic(bytes in proptest::collection::vec(any::<u8>(), 0..400)) {
        read_every_way(&bytes, "bytes");
    }

    #[test]
    fn random_token_soup_never_panics(idx in proptest::collection::vec(0..TOKENS.len(), 0..120)) {
        let text: String = idx.iter().map(|&i| TOKENS[i]).collect::<Vec<_>>().join(" ");
        read_every_way(text.as_bytes(), "tokens");
    }

    #[test]
    fn mangled_flaser_lines_never_panic(n in 0usize..400, k in 0usize..400, cut in 0usize..2000) {
        let mut line = format!("FLASER {n} {} 0 0 0 0 0 0 1.0 h 1.0\n", vec!["1.5"; k].join(" "));
        line.truncate(cut.min(line.len()));
        read_every_way(line.as_bytes(), "flaser");
    }
}
