//! One integration test binary, a module per capability (as ripgrep does): one link, one run.

mod features;
mod grid;
mod sim;
mod thinning;
mod topology;
mod truth;
