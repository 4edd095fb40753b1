//! Integration tests of the scans, breakpoint detectors and baseline extractors
//! (SPEC §2.1–2.4, issue 4). Each topic is one module under `tests/extract/`.
#[path = "extract/alloc.rs"]
mod alloc;
#[path = "extract/breakpoints.rs"]
mod breakpoints;
#[path = "extract/common.rs"]
mod common;
#[path = "extract/degenerate.rs"]
mod degenerate;
#[path = "extract/moving.rs"]
mod moving;
#[path = "extract/noise.rs"]
mod noise;
#[path = "extract/polygons.rs"]
mod polygons;
#[path = "extract/registry.rs"]
mod registry;
