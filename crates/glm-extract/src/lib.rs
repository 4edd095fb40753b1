//! Laser scans, breakpoint detectors and multi-line extractors: the baselines of the thesis comparison, WSAC and WSAC-GE (SPEC §2).
#![warn(missing_docs)]
