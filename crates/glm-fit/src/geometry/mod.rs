//! Plane geometry: polar lines, segments, SE(2) poses and line similarity.
pub mod line;
pub mod pose;
pub mod segment;
pub mod similarity;
