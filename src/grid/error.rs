use super::CellIndex;

/// A grid setting outside its valid range.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("grid setting `{field}` = {value}: expected {bound}")]
pub struct GridSettingsError {
    /// The field's name as written in settings files.
    pub field: &'static str,
    /// The rejected value.
    pub value: f64,
    /// The bound it broke, in words, e.g. "a finite number in (0, 10]".
    pub bound: String,
}

/// A request the grid cannot answer.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum GridError {
    #[error("region from {min:?} to {max:?} is empty: expected min ≤ max on both axes")]
    EmptyRegion { min: CellIndex, max: CellIndex },
    #[error("region from {min:?} to {max:?} has {cells} cells, above the limit of {limit} cells")]
    RegionTooLarge {
        min: CellIndex,
        max: CellIndex,
        cells: u128,
        limit: usize,
    },
}
