use std::path::PathBuf;

use crate::gen::GenError;
use crate::ron_file::RonFileError;
use crate::scenario::ScenarioError;

/// Why a sweep could not be planned, run or reported. Every variant names the file it is about
/// and, for sweep files, the line the problem is on.
#[derive(Debug, thiserror::Error)]
pub enum SweepError {
    #[error("{}: cannot read", path.display())]
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error(transparent)]
    File(#[from] RonFileError),
    #[error("{}:{line}: `{field}` is empty, expected at least one entry", path.display())]
    Empty {
        path: PathBuf,
        line: usize,
        field: String,
    },
    #[error("{}:{line}: parameter `{parameter}`: the scenario has no `{missing}` there; \
             expected one of: {available}", path.display())]
    BadPath {
        path: PathBuf,
        line: usize,
        parameter: String,
        missing: String,
        available: String,
    },
    #[error("{}:{line}: parameter `{parameter}` = {value}: {message}", path.display())]
    BadValue {
        path: PathBuf,
        line: usize,
        parameter: String,
        value: String,
        message: String,
    },
    #[error("{}:{line}: parameter `{parameter}` appears twice", path.display())]
    RepeatedParameter {
        path: PathBuf,
        line: usize,
        parameter: String,
    },
    #[error("{}:{line}: world `{world}` appears twice; give one a `name`", path.display())]
    RepeatedWorld {
        path: PathBuf,
        line: usize,
        world: String,
    },
    #[error("{}:{line}: world `{world}`", path.display())]
    Scenario {
        path: PathBuf,
        line: usize,
        world: String,
        source: Box<ScenarioError>,
    },
    #[error("{}:{line}: world `{world}`: cannot generate the floor", path.display())]
    Gen {
        path: PathBuf,
        line: usize,
        world: String,
        source: GenError,
    },
    #[error("{}:{line}: world `{world}`: the generated world file does not load: {message}", path.display())]
    GenWorld {
        path: PathBuf,
        line: usize,
        world: String,
        message: String,
    },
    #[error("{}:{line}: run `{key}` appears twice: two parameter sets are the same", path.display())]
    RepeatedRun {
        path: PathBuf,
        line: usize,
        key: String,
    },
    #[error("{}:{line}: run `{key}`", path.display())]
    Run {
        path: PathBuf,
        line: usize,
        key: String,
        source: Box<ScenarioError>,
    },
    #[error("{}:{line}: not a results row: {message}", path.display())]
    Row {
        path: PathBuf,
        line: usize,
        message: String,
    },
    #[error("run `{key}` has different results in {} and {} (timing aside)", first.display(), second.display())]
    Conflict {
        key: String,
        first: PathBuf,
        second: PathBuf,
    },
    #[error("no row has metric `{metric}`; metrics are: {available}")]
    UnknownMetric { metric: String, available: String },
    #[error("cannot start {jobs} worker threads")]
    Threads {
        jobs: usize,
        source: rayon::ThreadPoolBuildError,
    },
}
