//! 2D robot and laser simulator with exact ray casting, the thesis error model (cases A/B/C), trajectories and the benchmark world (SPEC §3).
#![warn(missing_docs)]
