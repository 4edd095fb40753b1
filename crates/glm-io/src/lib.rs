//! File formats in and out: thesis .dat, CARMEN, ROS 2 bags, MCAP, CSV, JSON, CSM laser_data and SVG.
#![warn(missing_docs)]
