//! AFL target: [`glm_fuzz::extract`].
fn main() {
    afl::fuzz!(|data: &[u8]| {
        glm_fuzz::extract(data);
    });
}
