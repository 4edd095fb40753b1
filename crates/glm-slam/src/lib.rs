//! Scan matching (ICP, point-to-tangent, PCA-Lorentz, GLM) and global map building from line maps (SPEC §5).
#![warn(missing_docs)]
