//! AFL target: [`glm_fuzz::align`].
fn main() {
    afl::fuzz!(|data: &[u8]| {
        glm_fuzz::align(data);
    });
}
