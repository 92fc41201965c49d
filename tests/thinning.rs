//! Integration tests: thinning.
