//! Scoring of line extractors against simulator ground truth and the thesis comparison tables (SPEC §4).
#![warn(missing_docs)]
