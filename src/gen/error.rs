use crate::out_of_range::OutOfRange;

/// Why generator settings were refused. Every variant names the field (its path in a settings
/// file, e.g. `size_m.0`) and the bound it broke.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum GenError {
    #[error(transparent)]
    OutOfRange(#[from] OutOfRange),
    #[error(
        "`rooms` is {rooms}, but a {width_m} m × {height_m} m floor holds between {min} and {max} rooms \
         (one room band at least per corridor side, rooms at least {min_room_width_m} m wide)"
    )]
    Rooms {
        rooms: usize,
        min: usize,
        max: usize,
        width_m: f64,
        height_m: f64,
        min_room_width_m: f64,
    },
}
