//! Single-line estimators, one file each (SPEC §1.1–1.3).
pub mod loss;
pub mod tls;
