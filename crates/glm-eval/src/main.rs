//! The `glm-eval` command-line tool.

fn main() {
    eprintln!("glm-eval: not built yet");
    std::process::exit(2);
}
