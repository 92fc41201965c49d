use super::CellIndex;

/// A grid setting outside its valid range: the crate's one range error.
pub type GridSettingsError = crate::out_of_range::OutOfRange;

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
