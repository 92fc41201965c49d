//! Studies: families of small worlds built in code, each measured the way a scenario is, to
//! show where a claim holds and where it stops holding.

mod indents;
mod localization;
mod navigation;
mod relocalization;
mod rooms;

pub use indents::{
    indent_world, run_indent_study, smallest_branching_depth, IndentCase, IndentResult,
    IndentStudy, StudyError, CORRIDOR_LENGTH_M, CORRIDOR_WIDTH_M,
};
pub use localization::{
    default_cases, markdown_table, run_localization_study, LocalizationCase, LocalizationRow,
    LocalizationStudy, LocalizationStudyError, Variant, CORNER_GROUPS,
};
pub use navigation::{
    log_case, map_server_case, navigation_csv, navigation_markdown, run_navigation_study,
    world_case, world_case_of, MapKind, NavigationCase, NavigationRow, NavigationStudy,
    NavigationStudyError,
};
pub use relocalization::{
    run_relocalization_study, RelocalizationResult, RelocalizationStudy, RELOCALIZED_DEG,
    RELOCALIZED_M,
};
pub use rooms::{
    plan_cells, rooms_markdown, run_rooms_study, RoomsRow, RoomsStudyError, FREE_GREY,
    PLAN_RESOLUTION_M,
};
