//! AFL target: [`glm_fuzz::sim_json`].
fn main() {
    afl::fuzz!(|data: &[u8]| {
        glm_fuzz::sim_json(data);
    });
}
