//! Simulator settings are checked with the crate's one range error; `field` is the setting's
//! path in the scenario file, e.g. `laser.beams`.

/// A simulator setting outside its bounds.
pub type SettingsError = crate::out_of_range::OutOfRange;

pub(crate) use crate::out_of_range::in_range;
