//! The localization study (`thinmap study localization`): the paper's second conclusion, that
//! its corners "serve as natural landmarks in localization", as an ablation of the pose
//! estimator's correctors (none, corners, scan matching, both) on simulated runs, scored by
//! their truth, and on raw logs, scored by their relations; and the error split by how many
//! corners each scan held, since the paper says corridors show few and rooms many. Beside them,
//! scan matching with loop closure, by each loop detector and by both.

use std::path::{Path, PathBuf};

use rayon::prelude::*;

use crate::io::carmen_read::{CarmenError, LogOptions, PoseSource};
use crate::localization::{
    bridged_loop_errors, is_false_loop, read_poses_txt, relation_loop_errors, Corrector,
    LocalizationParams, LocalizationSettings, LocalizationTally, LoopDetector, LoopSettings,
    LoopTruth, Relations, RelationsError,
};
use crate::mapping::MappingConfig;
use crate::replay::{default_mapping_settings, replay_log, ReplayError};
use crate::scenario::{run_scenario, PoseSourceSpec, RunOptions, Scenario, ScenarioError};

/// Why the study stopped.
#[derive(Debug, thiserror::Error)]
pub enum LocalizationStudyError {
    #[error(transparent)]
    Scenario(#[from] ScenarioError),
    #[error(transparent)]
    Replay(#[from] ReplayError),
    /// A relations file's error, or a truth poses file's (the same table reader).
    #[error(transparent)]
    Relations(#[from] RelationsError),
    #[error(transparent)]
    Log(#[from] CarmenError),
}

/// What the estimator is scored on.
#[derive(Clone, Debug, PartialEq)]
pub enum LocalizationCase {
    /// A scenario file, run with `pose_source: slam`: scored by the simulator's truth (ATE).
    Scenario(PathBuf),
    /// A raw CARMEN log and its relations file: scored by the relations; its accepted loops
    /// are checked against `truth` where given (poses of some of its scans, poses.txt's
    /// format: the shared corrected poses at raw timestamps).
    Log {
        log: PathBuf,
        relations: PathBuf,
        truth: Option<PathBuf>,
    },
}

impl LocalizationCase {
    pub fn name(&self) -> String {
        let path = match self {
            LocalizationCase::Scenario(path) | LocalizationCase::Log { log: path, .. } => path,
        };
        path.file_name().map_or_else(
            || path.display().to_string(),
            |n| n.to_string_lossy().into(),
        )
    }
}

/// One way of estimating the poses: the correctors, and the loop detectors where loop
/// closure is on.
#[derive(Clone, Debug, PartialEq)]
pub struct Variant {
    pub correctors: Vec<Corrector>,
    pub loops: Option<Vec<LoopDetector>>,
}

impl Variant {
    /// As the table writes it: the correctors as the command line does, then the detectors
    /// (`scan_matching+loops:scan_to_submap,corners`).
    pub fn name(&self) -> String {
        let mut name = match self.correctors.is_empty() {
            true => "none".to_owned(),
            false => (self.correctors.iter().map(|c| c.name()))
                .collect::<Vec<_>>()
                .join("+"),
        };
        if let Some(detectors) = &self.loops {
            let names: Vec<_> = detectors.iter().map(|d| d.name()).collect();
            name = format!("{name}+loops:{}", names.join(","));
        }
        name
    }
}

/// The ablation: every case with every variant.
#[derive(Clone, Debug, PartialEq)]
pub struct LocalizationStudy {
    pub cases: Vec<LocalizationCase>,
    pub variants: Vec<Variant>,
}

impl LocalizationStudy {
    /// The issue's ablation on `cases`: none (odometry), corners, scan matching, both, with
    /// no loop closure; then scan matching with loop closure by each detector and by both.
    pub fn ablation(cases: Vec<LocalizationCase>) -> Self {
        use Corrector::{Corners, ScanMatching};
        use LoopDetector::{Corners as CornerLoops, ScanToSubmap};
        let front = |correctors: Vec<Corrector>| Variant {
            correctors,
            loops: None,
        };
        let closed = |detectors: Vec<LoopDetector>| Variant {
            correctors: vec![ScanMatching],
            loops: Some(detectors),
        };
        Self {
            cases,
            variants: vec![
                front(vec![]),
                front(vec![Corners]),
                front(vec![ScanMatching]),
                front(vec![ScanMatching, Corners]),
                closed(vec![ScanToSubmap]),
                closed(vec![CornerLoops]),
                closed(vec![ScanToSubmap, CornerLoops]),
            ],
        }
    }
}

/// Corners in view, grouped: none, one, two or more.
pub const CORNER_GROUPS: [&str; 3] = ["0", "1", "2+"];

fn corner_group(corners: usize) -> usize {
    corners.min(2)
}

/// One case with one variant.
#[derive(Clone, Debug, PartialEq)]
pub struct LocalizationRow {
    pub case: String,
    pub variant: Variant,
    pub scans: usize,
    /// Against the relations (logs): means and the translation's standard deviation.
    pub translation_m_mean: Option<f64>,
    pub translation_m_std: Option<f64>,
    pub rotation_deg_mean: Option<f64>,
    /// Against the truth (scenarios).
    pub ate_m: Option<f64>,
    pub ate_deg: Option<f64>,
    /// The estimator's median time per scan, ms (wall-clock).
    pub per_scan_ms_p50: Option<f64>,
    /// The mean position error (scenarios: of the scans; logs: of the relations, by their
    /// second scan) and how many were averaged, grouped by the corners the scan held
    /// ([`CORNER_GROUPS`]), counted by the paper's extractor.
    pub by_corners: [(Option<f64>, usize); 3],
    /// With loop closure: the loops proposed and accepted over all detectors, and the
    /// accepted ones against the truth (scenarios: the simulator's; logs: their `truth`).
    pub loops: Option<[usize; 2]>,
    pub loop_truth: Option<LoopTruth>,
    /// Logs: the accepted loops against the relations that join their ends
    /// ([`relation_loop_errors`]), and the loops both truths check: `[checked, false by both]`.
    pub loop_truth_relations: Option<LoopTruth>,
    pub loops_false_by_both: Option<[usize; 2]>,
}

/// Each scan's corners in view, by the paper's extractor: the same frames whatever the
/// correctors, so the rows of a case share them.
fn corners_per_scan(tally: &LocalizationTally) -> Vec<usize> {
    tally.estimates().iter().map(|e| e.corners.seen).collect()
}

/// What one run of a case gives before its corner split.
struct Scored {
    tally: LocalizationTally,
    /// Per scan (scenarios) or per relation (logs): the position error and the index of the
    /// scan it is grouped by.
    errors: Vec<(f64, usize)>,
    translation: [Option<f64>; 3],
    ate: [Option<f64>; 2],
    per_scan_ms_p50: Option<f64>,
    loop_truth: Option<LoopTruth>,
    loop_truth_relations: Option<LoopTruth>,
    loops_false_by_both: Option<[usize; 2]>,
}

fn params_with(variant: &Variant) -> LocalizationParams {
    let settings = LocalizationSettings {
        correctors: variant.correctors.clone(),
        loop_closure: variant.loops.is_some(),
        loops: LoopSettings {
            detectors: variant.loops.clone().unwrap_or_default(),
            ..LoopSettings::default()
        },
        ..LocalizationSettings::default()
    };
    LocalizationParams::try_from(&settings).expect("the default settings are in range")
}

fn run_case(case: &LocalizationCase, variant: &Variant) -> Result<Scored, LocalizationStudyError> {
    let params = params_with(variant);
    match case {
        LocalizationCase::Scenario(path) => {
            let mut scenario = Scenario::load(path)?;
            scenario.spec.pose_source = PoseSourceSpec::Slam;
            scenario.localization = params;
            let out = run_scenario(&scenario, &RunOptions::default())?;
            let errors = (out.localization.errors().iter().enumerate())
                .filter_map(|(i, e)| e.map(|[m, _]| (m, i)))
                .collect();
            let l = &out.report.localization;
            Ok(Scored {
                errors,
                translation: [None; 3],
                ate: [l.ate_m, l.ate_deg],
                per_scan_ms_p50: l.per_scan_ms_p50,
                loop_truth: l.loop_truth,
                loop_truth_relations: None,
                loops_false_by_both: None,
                tally: out.localization,
            })
        }
        LocalizationCase::Log {
            log,
            relations,
            truth,
        } => {
            let relations = Relations::read(relations)?;
            let options = LogOptions {
                poses: PoseSource::Slam,
                ..LogOptions::default()
            };
            let mapping = MappingConfig::try_from(default_mapping_settings())
                .expect("the default mapping settings are valid");
            let out = replay_log(log, options, mapping, &params, None)?;
            let poses = out.localization.timed_poses();
            let score = relations.score(&poses);
            let index_of = |t: f64| poses.iter().position(|(s, _)| *s == t);
            let errors = (relations.errors(&poses).iter().zip(relations.relations()))
                .filter_map(|(e, r)| Some((e.as_ref()?[0], index_of(r.t2_s)?)))
                .collect();
            let truth = truth.as_deref().map(read_poses_txt).transpose()?;
            let loops = out.localization.loop_relations();
            let bridged =
                (truth.zip(loops)).map(|(truth, loops)| bridged_loop_errors(loops, &truth, &poses));
            let by_relations =
                loops.map(|loops| relation_loop_errors(loops, relations.relations(), &poses));
            let of = |errors: &Option<Vec<_>>| {
                (errors.as_ref()).and_then(|e| LoopTruth::of_errors(e.iter().copied()))
            };
            Ok(Scored {
                loop_truth: of(&bridged),
                loop_truth_relations: of(&by_relations),
                loops_false_by_both: bridged.as_ref().zip(by_relations.as_ref()).map(|(a, b)| {
                    let both: Vec<_> = (a.iter().zip(b)).filter_map(|(a, b)| a.zip(*b)).collect();
                    let false_by_both = (both.iter())
                        .filter(|(a, b)| is_false_loop(a) && is_false_loop(b))
                        .count();
                    [both.len(), false_by_both]
                }),
                errors,
                translation: [
                    score.translation_m_mean,
                    score.translation_m_std,
                    score.rotation_deg_mean,
                ],
                ate: [None; 2],
                per_scan_ms_p50: out.report.localization.estimate.per_scan_ms_p50,
                tally: out.localization,
            })
        }
    }
}

/// Runs every case with every set of correctors (in parallel) and splits each row's errors by
/// the corners in view, counted in the case's run with the corner corrector on.
pub fn run_localization_study(
    study: &LocalizationStudy,
) -> Result<Vec<LocalizationRow>, LocalizationStudyError> {
    let jobs: Vec<_> = (study.cases.iter())
        .flat_map(|case| study.variants.iter().map(move |v| (case, v)))
        .collect();
    let scored: Vec<_> = jobs
        .par_iter()
        .map(|(case, variant)| run_case(case, variant))
        .collect::<Result<_, _>>()?;
    // The corner counts of each case, from whichever of its runs extracted corners.
    let counts: Vec<Vec<usize>> = (jobs.iter())
        .map(|(case, _)| {
            (jobs.iter().zip(&scored))
                .find(|((c, v), _)| c == case && v.correctors.contains(&Corrector::Corners))
                .map(|(_, s)| corners_per_scan(&s.tally))
                .unwrap_or_default()
        })
        .collect();
    Ok((jobs.iter().zip(scored).zip(counts))
        .map(|(((case, variant), s), counts)| {
            let mut sums = [(0.0, 0usize); 3];
            for &(error, scan) in &s.errors {
                if let Some(&n) = counts.get(scan) {
                    let group = &mut sums[corner_group(n)];
                    group.0 += error;
                    group.1 += 1;
                }
            }
            let report = s.tally.report("slam", variant.correctors.clone());
            let loops = report.loops.map(|tallies| {
                let sum = |f: fn(&crate::localization::LoopTally) -> usize| {
                    tallies.values().map(f).sum::<usize>()
                };
                [sum(|t| t.proposed), sum(|t| t.accepted)]
            });
            LocalizationRow {
                case: case.name(),
                variant: (*variant).clone(),
                scans: s.tally.poses().len(),
                translation_m_mean: s.translation[0],
                translation_m_std: s.translation[1],
                rotation_deg_mean: s.translation[2],
                ate_m: s.ate[0],
                ate_deg: s.ate[1],
                per_scan_ms_p50: s.per_scan_ms_p50,
                by_corners: sums.map(|(sum, n)| ((n > 0).then(|| sum / n as f64), n)),
                loops,
                loop_truth: s.loop_truth,
                loop_truth_relations: s.loop_truth_relations,
                loops_false_by_both: s.loops_false_by_both,
            }
        })
        .collect())
}

/// The study's cases beside the repository: the simulated office with odometry noise, the
/// noisy scenario, and the two raw logs with their relations.
pub fn default_cases(repo: &Path, shared: &Path) -> Vec<LocalizationCase> {
    vec![
        LocalizationCase::Scenario(repo.join("scenarios/office.ron")),
        LocalizationCase::Scenario(repo.join("scenarios/noisy.ron")),
        LocalizationCase::Log {
            log: shared.join("data/intel/intel.clf.gz"),
            relations: shared.join("data/intel/intel.relations"),
            truth: Some(shared.join("data/intel/intel-corrected.poses_at_raw_timestamps.txt")),
        },
        LocalizationCase::Log {
            log: shared.join("data/fr079/fr079.clf.gz"),
            relations: shared.join("data/fr079/fr079.relations"),
            truth: Some(
                shared.join("data/fr079/freiburg-079-corrected.poses_at_raw_timestamps.txt"),
            ),
        },
    ]
}

/// The rows as a Markdown table (the findings' form).
pub fn markdown_table(rows: &[LocalizationRow]) -> String {
    let opt =
        |v: Option<f64>, digits: usize| v.map_or("–".to_owned(), |v| format!("{v:.digits$}"));
    let mut text = String::from(
        "| case | correctors | relations: translation m (std) | rotation ° | ATE m | ATE ° | estimator ms/scan p50 | error m by corners in view: 0 / 1 / 2+ (count) | loops proposed / accepted | loops checked / false (worst m) | by the relations: checked / false (worst °) | by both: checked / false |\n|---|---|---|---|---|---|---|---|---|---|---|---|\n",
    );
    for r in rows {
        let by = (r.by_corners.iter())
            .map(|(e, n)| format!("{} ({n})", opt(*e, 3)))
            .collect::<Vec<_>>()
            .join(" / ");
        let translation = match (r.translation_m_mean, r.translation_m_std) {
            (Some(m), Some(s)) => format!("{m:.3} ({s:.3})"),
            _ => "–".to_owned(),
        };
        let loops = r
            .loops
            .map_or("–".to_owned(), |[p, a]| format!("{p} / {a}"));
        let checked = r.loop_truth.map_or("–".to_owned(), |t| {
            format!("{} / {} ({:.2})", t.checked, t.false_loops, t.worst_m)
        });
        let by_relations = r.loop_truth_relations.map_or("–".to_owned(), |t| {
            format!("{} / {} ({:.2})", t.checked, t.false_loops, t.worst_deg)
        });
        let by_both =
            (r.loops_false_by_both).map_or("–".to_owned(), |[c, f]| format!("{c} / {f}"));
        text.push_str(&format!(
            "| {} | {} | {translation} | {} | {} | {} | {} | {by} | {loops} | {checked} | {by_relations} | {by_both} |\n",
            r.case,
            r.variant.name(),
            opt(r.rotation_deg_mean, 2),
            opt(r.ate_m, 3),
            opt(r.ate_deg, 2),
            opt(r.per_scan_ms_p50, 3),
        ));
    }
    text
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn corners_group_as_none_one_and_more() {
        assert_eq!([0, 1, 2, 7].map(corner_group), [0, 1, 2, 2]);
    }

    #[test]
    fn the_ablation_has_the_four_sets_of_the_issue_and_loop_closure_beside() {
        let study = LocalizationStudy::ablation(Vec::new());
        let names: Vec<_> = study.variants.iter().map(Variant::name).collect();
        assert_eq!(
            names,
            [
                "none",
                "corners",
                "scan_matching",
                "scan_matching+corners",
                "scan_matching+loops:scan_to_submap",
                "scan_matching+loops:corners",
                "scan_matching+loops:scan_to_submap,corners",
            ]
        );
    }
}
