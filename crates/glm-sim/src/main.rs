//! The `glm-sim` command-line tool.

fn main() {
    eprintln!("glm-sim: not built yet");
    std::process::exit(2);
}
