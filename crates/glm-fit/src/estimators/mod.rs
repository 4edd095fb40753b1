//! Single-line estimators, one file each (SPEC §1.1–1.3).
pub mod consensus;
mod consensus_refine;
pub mod hough;
pub mod irls;
mod irls_soa;
mod irls_sums;
pub mod loss;
pub mod lqs;
pub mod ls;
pub mod minipran;
pub mod mlesac;
pub mod msac;
pub mod ransac;
pub mod tls;
