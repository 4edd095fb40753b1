//! The `glm` command-line tool over real laser logs.

fn main() {
    eprintln!("glm: not built yet");
    std::process::exit(2);
}
