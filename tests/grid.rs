//! Integration tests: grid.
