//! One integration test binary, a module per capability (as ripgrep does): one link, one run.

mod architecture;
mod bad_input;
mod carmen;
mod features;
mod gen;
mod grid;
mod mapping;
mod render;
mod replay;
mod run;
mod sim;
mod study;
mod suite;
mod sweep;
mod thinning;
mod topology;
mod truth;
