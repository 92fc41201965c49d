//! A sweep file checked and expanded: every run's world, parameters, seed and key, each run's
//! scenario validated before anything runs.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};
use std::str::FromStr;

use serde_json::Value;

use super::spec::{ParametersSpec, SweepSpec, WorldEntry};
use super::SweepError;
use crate::gen::{FloorPlan, GenSettings, Indent};
use crate::ron_file::RonFile;
use crate::scenario::{Scenario, ScenarioSpec};
use crate::world::{World, WorldSpec};

/// One parameter set: dotted path → value, sorted by path so keys do not depend on file order.
type Parameters = BTreeMap<String, Value>;

/// A world of the sweep with the scenario that drives it, as a JSON tree for editing.
pub struct PlannedWorld {
    /// The name rows and keys use.
    pub label: String,
    /// Names the scenario in errors and reports (a scenario file, or `SWEEP#label`).
    pub path: PathBuf,
    pub world: World,
    /// Where a generated floor's corridor graph has its junctions (none for scenario files):
    /// what `junctions.*` metrics match the graphs' junctions against.
    pub junctions_m: Vec<[f64; 2]>,
    /// A generated floor's indents (none for scenario files): what `indents.*` metrics read.
    pub indents: Vec<Indent>,
    spec: Value,
}

/// One run: a world, a parameter set and a seed.
pub struct PlannedRun {
    /// Position in the whole sweep (worlds, then parameter sets, then seeds): shards slice by it.
    pub index: usize,
    /// `world;path=value;…;seed=S;duration_s=D`: the same run has the same key in every shard and
    /// every resumed sweep.
    pub key: String,
    /// Index into [`Plan::worlds`].
    pub world: usize,
    pub parameters: Parameters,
    pub seed: u64,
    pub duration_s: f64,
    spec: ScenarioSpec,
}

/// A checked sweep.
pub struct Plan {
    pub path: PathBuf,
    pub worlds: Vec<PlannedWorld>,
    pub runs: Vec<PlannedRun>,
}

/// `--shard K/N`: the runs whose index is K − 1 modulo N, so N shards cover the sweep once.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Shard {
    /// K, from 1.
    pub index: usize,
    /// N.
    pub count: usize,
}

impl FromStr for Shard {
    type Err = String;

    fn from_str(text: &str) -> Result<Self, String> {
        let bad = || format!("`{text}` is not a shard, expected K/N with 1 ≤ K ≤ N, e.g. 1/4");
        let (k, n) = text.split_once('/').ok_or_else(bad)?;
        let index: usize = k.trim().parse().map_err(|_| bad())?;
        let count: usize = n.trim().parse().map_err(|_| bad())?;
        if index == 0 || index > count {
            return Err(bad());
        }
        Ok(Shard { index, count })
    }
}

impl Shard {
    pub fn contains(&self, run_index: usize) -> bool {
        run_index % self.count == self.index - 1
    }
}

impl Plan {
    /// Reads a sweep file, loads or generates its worlds and validates every run.
    pub fn load(path: &Path) -> Result<Plan, SweepError> {
        let file = RonFile::read(path)?;
        let spec: SweepSpec = file.parse(&crate::ron_file::implicit_some())?;
        Plan::from_spec(&spec, path, &file.text)
    }

    /// Checks `spec`; `path` anchors scenario paths and names the file in errors, `text` (the
    /// file's) is searched for the line an error is on.
    pub fn from_spec(spec: &SweepSpec, path: &Path, text: &str) -> Result<Plan, SweepError> {
        let at = |needle: &str| line_of(text, needle);
        if spec.worlds.is_empty() {
            return Err(SweepError::Empty {
                path: path.to_owned(),
                line: at("worlds"),
                field: "worlds".into(),
            });
        }
        if spec.seeds.as_ref().is_some_and(Vec::is_empty) {
            return Err(SweepError::Empty {
                path: path.to_owned(),
                line: at("seeds"),
                field: "seeds".into(),
            });
        }
        let sets = parameter_sets(&spec.parameters, path, text)?;
        let mut worlds = Vec::new();
        let mut labels = BTreeSet::new();
        for entry in &spec.worlds {
            let label = entry.label();
            let line = at(&world_needle(entry));
            if !labels.insert(label.clone()) {
                return Err(SweepError::RepeatedWorld {
                    path: path.to_owned(),
                    line,
                    world: label,
                });
            }
            worlds.push(plan_world(entry, label, line, path)?);
        }

        let mut runs = Vec::new();
        let mut keys = BTreeSet::new();
        for (w, world) in worlds.iter().enumerate() {
            for parameters in &sets {
                let seeds: Vec<Option<u64>> = match &spec.seeds {
                    Some(seeds) => seeds.iter().copied().map(Some).collect(),
                    None => vec![None],
                };
                for seed in seeds {
                    let run = plan_run(world, w, parameters, seed, spec.duration_s, runs.len())
                        .map_err(|e| e.located(path, text, world))?;
                    if !keys.insert(run.key.clone()) {
                        return Err(SweepError::RepeatedRun {
                            path: path.to_owned(),
                            line: at("parameters"),
                            key: run.key,
                        });
                    }
                    runs.push(run);
                }
            }
        }
        Ok(Plan {
            path: path.to_owned(),
            worlds,
            runs,
        })
    }

    /// The scenario of `run`, ready for [`crate::scenario::run_scenario`].
    pub fn scenario(&self, run: &PlannedRun) -> Result<Scenario, crate::scenario::ScenarioError> {
        let world = &self.worlds[run.world];
        Scenario::with_world(run.spec.clone(), &world.path, world.world.clone())
    }
}

/// What a sweep file writes for a world entry, to find its line.
fn world_needle(entry: &WorldEntry) -> String {
    match entry {
        WorldEntry::Scenario(path) => format!("\"{path}\""),
        WorldEntry::Generated { name: Some(n), .. } => format!("\"{n}\""),
        WorldEntry::Generated { seed, .. } => format!("seed: {seed}"),
    }
}

/// The 1-based line of the first occurrence of `needle` in `text`, 1 if there is none.
fn line_of(text: &str, needle: &str) -> usize {
    text.find(needle)
        .map_or(1, |at| text[..at].matches('\n').count() + 1)
}

fn parameter_sets(
    spec: &ParametersSpec,
    path: &Path,
    text: &str,
) -> Result<Vec<Parameters>, SweepError> {
    match spec {
        ParametersSpec::Grid(axes) => {
            let mut sets = vec![Parameters::new()];
            let mut seen = BTreeSet::new();
            for axis in axes {
                let line = line_of(text, &format!("\"{}\"", axis.path));
                if !seen.insert(&axis.path) {
                    return Err(SweepError::RepeatedParameter {
                        path: path.to_owned(),
                        line,
                        parameter: axis.path.clone(),
                    });
                }
                if axis.values.is_empty() {
                    return Err(SweepError::Empty {
                        path: path.to_owned(),
                        line,
                        field: format!("values of {}", axis.path),
                    });
                }
                // The first axis varies slowest, as nested loops in file order would.
                sets = sets
                    .iter()
                    .flat_map(|set| {
                        axis.values.iter().map(move |v| {
                            let mut set = set.clone();
                            set.insert(axis.path.clone(), v.clone());
                            set
                        })
                    })
                    .collect();
            }
            Ok(sets)
        }
        ParametersSpec::List(sets) if sets.is_empty() => Err(SweepError::Empty {
            path: path.to_owned(),
            line: line_of(text, "List"),
            field: "parameters".into(),
        }),
        ParametersSpec::List(sets) => Ok(sets.clone()),
    }
}

fn plan_world(
    entry: &WorldEntry,
    label: String,
    line: usize,
    sweep: &Path,
) -> Result<PlannedWorld, SweepError> {
    let (scenario_path, spec, world, junctions_m, indents) = match entry {
        WorldEntry::Scenario(file) => {
            let scenario_path = sweep.parent().unwrap_or(Path::new("")).join(file);
            let scenario =
                Scenario::load(&scenario_path).map_err(|source| SweepError::Scenario {
                    path: sweep.to_owned(),
                    line,
                    world: label.clone(),
                    source: Box::new(source),
                })?;
            (
                scenario_path,
                scenario.spec,
                scenario.world,
                Vec::new(),
                Vec::new(),
            )
        }
        WorldEntry::Generated { seed, floor, .. } => {
            let gen_error = |source| SweepError::Gen {
                path: sweep.to_owned(),
                line,
                world: label.clone(),
                source,
            };
            let settings = GenSettings::try_from(floor).map_err(gen_error)?;
            let plan = FloorPlan::generate(&settings, *seed).map_err(gen_error)?;
            let scenario_path = PathBuf::from(format!("{}#{label}", sweep.display()));
            let unloadable = |message: String| SweepError::GenWorld {
                path: sweep.to_owned(),
                line,
                world: label.clone(),
                message,
            };
            let world_text = plan.world_ron(&[]);
            let world_spec: WorldSpec = RonFile::from_text(&scenario_path, world_text)
                .parse(&ron::Options::default())
                .map_err(|e| unloadable(e.to_string()))?;
            let world = World::from_spec(&world_spec, &scenario_path)
                .map_err(|e| unloadable(e.to_string()))?;
            let spec: ScenarioSpec = RonFile::from_text(&scenario_path, plan.scenario_ron("", &[]))
                .parse(&crate::ron_file::implicit_some())
                .map_err(|e| unloadable(e.to_string()))?;
            let junctions_m = plan.junctions.iter().map(|j| j.point_m).collect();
            (scenario_path, spec, world, junctions_m, plan.indents)
        }
    };
    let spec = serde_json::to_value(&spec).map_err(|e| SweepError::GenWorld {
        path: sweep.to_owned(),
        line,
        world: label.clone(),
        message: e.to_string(),
    })?;
    Ok(PlannedWorld {
        label,
        path: scenario_path,
        world,
        junctions_m,
        indents,
        spec,
    })
}

/// Why one run did not validate, before the sweep file's line is known.
enum RunProblem {
    BadPath {
        parameter: String,
        missing: String,
        available: String,
    },
    BadValue {
        parameter: String,
        value: String,
        message: String,
    },
    Scenario {
        /// The parameter that alone makes the scenario invalid, if one does.
        parameter: Option<String>,
        key: String,
        source: Box<crate::scenario::ScenarioError>,
    },
}

impl RunProblem {
    fn located(self, path: &Path, text: &str, world: &PlannedWorld) -> SweepError {
        let line_of_parameter = |p: &str| line_of(text, &format!("\"{p}\""));
        match self {
            RunProblem::BadPath {
                parameter,
                missing,
                available,
            } => SweepError::BadPath {
                path: path.to_owned(),
                line: line_of_parameter(&parameter),
                parameter,
                missing,
                available,
            },
            RunProblem::BadValue {
                parameter,
                value,
                message,
            } => SweepError::BadValue {
                path: path.to_owned(),
                line: line_of_parameter(&parameter),
                parameter,
                value,
                message,
            },
            RunProblem::Scenario {
                parameter,
                key,
                source,
            } => SweepError::Run {
                path: path.to_owned(),
                line: match &parameter {
                    Some(p) => line_of_parameter(p),
                    None => line_of(text, &world.label),
                },
                key,
                source,
            },
        }
    }
}

fn plan_run(
    world: &PlannedWorld,
    world_index: usize,
    parameters: &Parameters,
    seed: Option<u64>,
    duration_s: Option<f64>,
    index: usize,
) -> Result<PlannedRun, RunProblem> {
    let mut base = world.spec.clone();
    if let Some(seed) = seed {
        base["seed"] = Value::from(seed);
    }
    if let Some(duration_s) = duration_s {
        base["duration_s"] = Value::from(duration_s);
    }
    // Parameters apply last, so a parameter `seed` or `duration_s` wins over the sweep's.
    let mut tree = base.clone();
    for (parameter, value) in parameters {
        set_path(&mut tree, parameter, value.clone())?;
    }
    let spec = match serde_json::from_value::<ScenarioSpec>(tree) {
        Ok(spec) => spec,
        Err(e) => return Err(blame_value(&base, parameters, e)),
    };
    let key_parameters: Vec<String> = parameters.iter().map(|(p, v)| format!("{p}={v}")).collect();
    let scenario = Scenario::with_world(spec.clone(), &world.path, world.world.clone());
    let (seed, duration_s) = match &scenario {
        Ok(s) => (s.config.seed, s.config.duration_s),
        Err(_) => (spec.seed, spec.duration_s),
    };
    let mut key = world.label.clone();
    for p in &key_parameters {
        key.push(';');
        key.push_str(p);
    }
    key.push_str(&format!(";seed={seed};duration_s={duration_s}"));
    if let Err(source) = scenario {
        let parameter = parameters
            .iter()
            .find(|(p, v)| {
                let mut alone = base.clone();
                set_path(&mut alone, p, (*v).clone()).is_ok()
                    && serde_json::from_value::<ScenarioSpec>(alone).is_ok_and(|s| {
                        Scenario::with_world(s, &world.path, world.world.clone()).is_err()
                    })
            })
            .map(|(p, _)| p.clone());
        return Err(RunProblem::Scenario {
            parameter,
            key,
            source: Box::new(source),
        });
    }
    Ok(PlannedRun {
        index,
        key,
        world: world_index,
        parameters: parameters.clone(),
        seed,
        duration_s,
        spec,
    })
}

/// The parameter whose value alone does not deserialize (the first, if none does alone).
fn blame_value(base: &Value, parameters: &Parameters, error: serde_json::Error) -> RunProblem {
    for (parameter, value) in parameters {
        let mut alone = base.clone();
        if set_path(&mut alone, parameter, value.clone()).is_ok() {
            if let Err(e) = serde_json::from_value::<ScenarioSpec>(alone) {
                return RunProblem::BadValue {
                    parameter: parameter.clone(),
                    value: value.to_string(),
                    message: e.to_string(),
                };
            }
        }
    }
    let (parameter, value) = parameters
        .iter()
        .next()
        .map_or_else(Default::default, |(p, v)| (p.clone(), v.to_string()));
    RunProblem::BadValue {
        parameter,
        value,
        message: error.to_string(),
    }
}

/// Replaces the value at dotted `path` (object fields, or list indices) in `tree`; every step
/// must exist, since the spec tree holds every field with its default.
fn set_path(tree: &mut Value, path: &str, value: Value) -> Result<(), RunProblem> {
    let mut at = tree;
    for step in path.split('.') {
        let missing = |available: String| RunProblem::BadPath {
            parameter: path.to_owned(),
            missing: step.to_owned(),
            available,
        };
        at = match at {
            Value::Object(fields) => {
                if !fields.contains_key(step) {
                    let names: Vec<&str> = fields.keys().map(String::as_str).collect();
                    return Err(missing(names.join(", ")));
                }
                &mut fields[step]
            }
            Value::Array(items) => {
                let len = items.len();
                match step.parse::<usize>().ok().filter(|&i| i < len) {
                    Some(i) => &mut items[i],
                    None => return Err(missing(format!("an index below {len}"))),
                }
            }
            _ => return Err(missing("nothing: it is a single value".into())),
        };
    }
    *at = value;
    Ok(())
}
