//! Plane geometry: polar lines (also with a cached normal), segments, SE(2) poses and line similarity.
pub mod line;
pub mod normal;
pub mod pose;
pub mod segment;
pub mod similarity;
