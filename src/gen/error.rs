/// Why generator settings were refused. Every variant names the field (its path in a settings
/// file, e.g. `size_m.0`) and the bound it broke.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum GenError {
    #[error("`{field}` is {value}, expected a number in [{min}, {max}]")]
    OutOfRange {
        field: &'static str,
        value: f64,
        min: f64,
        max: f64,
    },
    #[error("`indent_depths_m[{index}]` is {value} m, expected a depth in [{min}, {max}] m")]
    IndentDepth {
        index: usize,
        value: f64,
        min: f64,
        max: f64,
    },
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
