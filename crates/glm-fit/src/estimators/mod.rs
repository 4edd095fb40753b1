//! Single-line estimators, one file each (SPEC §1.1–1.3).
pub mod tls;
