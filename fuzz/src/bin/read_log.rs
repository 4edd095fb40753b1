//! AFL target: [`glm_fuzz::read_log`].
fn main() {
    afl::fuzz!(|data: &[u8]| {
        glm_fuzz::read_log(data);
    });
}
