//! Parameter sweeps: worlds (scenario files or generated floors) × parameter values × seeds,
//! each a scenario run, reduced to one results row; shards of one sweep merge into one table.
//!
//! [`SweepSpec`] (a sweep file) is checked into a [`Plan`] of keyed runs; [`run_parallel`] runs a
//! selection of them on a thread pool and hands each [`Row`] over as it finishes; [`merge`] and
//! [`rank`] turn the rows of one or more `results.jsonl` into tables.

mod error;
mod plan;
mod report;
mod run;
mod spec;

pub use error::SweepError;
pub use plan::{Plan, PlannedRun, PlannedWorld, Shard};
pub use report::{
    merge, rank, ranking_csv, ranking_plot, read_results, results_csv, Direction, Ranked,
    ResultsFile,
};
pub use run::{run_parallel, Row, RowTiming};
pub use spec::{ParameterSpec, ParametersSpec, SweepSpec, WorldEntry};
