//! Shared helpers for the GLM criterion benchmarks (data generation).
