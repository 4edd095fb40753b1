//! Runs one target on saved inputs, without AFL: `replay TARGET FILE...` (a crash
//! AFL found, or a whole corpus directory's files), printing each file it runs.
fn main() {
    let mut args = std::env::args().skip(1);
    let target = args.next().unwrap_or_default();
    let run: fn(&[u8]) = match target.as_str() {
        "read_log" => glm_fuzz::read_log,
        "sim_json" => glm_fuzz::sim_json,
        "extract" => glm_fuzz::extract,
        "align" => glm_fuzz::align,
        _ => {
            eprintln!("usage: replay read_log|sim_json|extract|align FILE...");
            std::process::exit(2);
        }
    };
    for path in args {
        let p = std::path::Path::new(&path);
        let files: Vec<std::path::PathBuf> = if p.is_dir() {
            std::fs::read_dir(p)
                .map(|d| {
                    d.flatten()
                        .map(|e| e.path())
                        .filter(|f| f.is_file())
                        .collect()
                })
                .unwrap_or_default()
        } else {
            vec![p.to_path_buf()]
        };
        for f in files {
            eprintln!("{}", f.display());
            match std::fs::read(&f) {
                Ok(bytes) => run(&bytes),
                Err(e) => eprintln!("{}: {e}", f.display()),
            }
        }
    }
}
