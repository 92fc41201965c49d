//! Declarative checks: a metric, the graph it is measured on, and a bound.

use std::fmt;

use serde::{Deserialize, Serialize};

use crate::out_of_range::OutOfRange;
pub use crate::truth::GraphKind;

/// What a check measures. Graph metrics take a [`GraphKind`]; run metrics do not.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Metric {
    BoundaryEdges,
    WeakMeetPoints,
    IndentMeetPoints,
    FrontierEndPoints,
    Junctions,
    EndPoints,
    Cycles,
    CycleRank,
    /// 1 when a cycle of the graph winds around the named object, else 0.
    LoopAround,
    /// The smallest clearance on the graph, any node or edge cell, m.
    MinClearanceM,
    /// Of the graph's junctions, the share matched one to one to the reference graph's within
    /// `claims.junction_tolerance_m` (1 when it has none).
    JunctionPrecision,
    /// Of the reference graph's junctions, the share matched (1 when it has none).
    JunctionRecall,
    /// Hausdorff distance between the graph's drawing and the reference graph's, m.
    HausdorffM,
    /// Hausdorff distance between the incremental graph and the batch thinning of the final grid, m.
    HausdorffToBatchM,
    /// 1 when the incremental graph's cycle rank equals the batch thinning's, else 0.
    CycleRankEqualsBatch,
    CornerPrecision,
    CornerRecall,
    LandmarkDuplicates,
    /// Mean distance of the matched landmarks from their true corners, m.
    LandmarkPositionErrorM,
    /// Mean orientation error of the matched landmarks, degrees.
    LandmarkOrientationErrorDeg,
    FeatureNodes,
    /// Scans per second of the paper's extractor (wall-clock, like the per-scan times).
    FeatureScansPerS,
    PerScanMsP50,
    PerScanMsP99,
    /// The global topology's bytes over a full grid's bytes.
    TopologyToGridRatio,
    /// What the map keeps beside the grids near the robot (the topology at the end and the most
    /// copies of evicted cells held at once, `memory.kept_bytes`) over a full grid's bytes.
    KeptToGridRatio,
    /// Holes of the thinned grid that hold no occupied cell (`topology.holes.unknown_only`):
    /// loops the sensor model made, not the building.
    ArtefactHoles,
    /// With `shift_beside`: the share of junctions matched one to one within 0.3 m to the
    /// shifted run's moved back, the smaller of the two ways (`stability.shift`).
    ShiftJunctionsMatched,
    /// With `shift_beside`: the larger relative change of the node and the edge counts.
    ShiftCountChange,
    /// `shift_junctions_matched` of the two final grids' batch graphs with the
    /// `open_free_space` stage on (`stability.shift_batch.open_free_space`).
    ShiftOpenedJunctionsMatched,
    /// `shift_count_change` of the same graphs.
    ShiftOpenedCountChange,
    /// Node appearances and disappearances in areas already seen, between snapshots of the
    /// graph (thinning or pruned; the baselines are drawn once, at the end, and are not
    /// measured).
    Flicker,
    /// Scans from the end of a named movable object's motion until the graph shows it: the first
    /// snapshot from which the cycle rank differs, through the end of the run, from the last
    /// snapshot before the motion began. Not measured when it never does.
    ScansToFollowChange,
    /// Root mean square distance of the poses the scans were inserted at from the true poses,
    /// m (`localization.ate_m`).
    AteM,
    /// …of their headings, degrees (`localization.ate_deg`).
    AteDeg,
}

impl Metric {
    /// Whether the metric is measured on one of the graphs.
    pub fn is_graph_metric(self) -> bool {
        matches!(
            self,
            Self::BoundaryEdges
                | Self::WeakMeetPoints
                | Self::IndentMeetPoints
                | Self::FrontierEndPoints
                | Self::Junctions
                | Self::EndPoints
                | Self::Cycles
                | Self::CycleRank
                | Self::LoopAround
                | Self::MinClearanceM
                | Self::JunctionPrecision
                | Self::JunctionRecall
                | Self::HausdorffM
                | Self::Flicker
        )
    }

    /// Whether the metric compares the graph with a reference graph.
    pub fn takes_reference(self) -> bool {
        matches!(
            self,
            Self::JunctionPrecision | Self::JunctionRecall | Self::HausdorffM
        )
    }

    /// The snake_case name used in files and reports.
    pub fn name(self) -> String {
        ron::to_string(&self).unwrap_or_default()
    }
}

/// A bound on a measured value, inclusive.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum Bound {
    Equal(f64),
    AtMost(f64),
    AtLeast(f64),
    Between(f64, f64),
}

impl Bound {
    pub fn holds(self, measured: f64) -> bool {
        match self {
            Self::Equal(v) => measured == v,
            Self::AtMost(v) => measured <= v,
            Self::AtLeast(v) => measured >= v,
            Self::Between(lo, hi) => (lo..=hi).contains(&measured),
        }
    }

    fn values(self) -> Vec<f64> {
        match self {
            Self::Equal(v) | Self::AtMost(v) | Self::AtLeast(v) => vec![v],
            Self::Between(lo, hi) => vec![lo, hi],
        }
    }
}

impl fmt::Display for Bound {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Equal(v) => write!(f, "= {v}"),
            Self::AtMost(v) => write!(f, "<= {v}"),
            Self::AtLeast(v) => write!(f, ">= {v}"),
            Self::Between(lo, hi) => write!(f, "in [{lo}, {hi}]"),
        }
    }
}

/// One check as written in a scenario file, e.g.
/// `(metric: boundary_edges, graph: gvg, bound: AtLeast(4))` or
/// `(metric: loop_around, object: "O", bound: Equal(1))`.
#[derive(Clone, Debug, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct CheckSpec {
    pub metric: Metric,
    /// The graph a graph metric is measured on (default: thinning); run metrics take none.
    #[serde(default)]
    pub graph: Option<GraphKind>,
    /// The named world object, for `loop_around` (default: none).
    #[serde(default)]
    pub object: Option<String>,
    /// The graph that `junction_precision`, `junction_recall` and `hausdorff_m` compare with
    /// (default: gvg, the graph of the true walls).
    #[serde(default)]
    pub reference: Option<GraphKind>,
    pub bound: Bound,
}

/// A check that has been validated: the graph is set exactly for graph metrics.
#[derive(Clone, Debug, PartialEq)]
pub struct Check {
    pub metric: Metric,
    pub graph: Option<GraphKind>,
    pub object: Option<String>,
    /// Set exactly for the metrics that compare two graphs.
    pub reference: Option<GraphKind>,
    pub bound: Bound,
}

#[derive(Debug, PartialEq, thiserror::Error)]
pub enum CheckError {
    #[error("check {index} (`{metric}`): `graph` does not apply to a run metric")]
    GraphOnRunMetric { index: usize, metric: String },
    #[error("check {index} (`{metric}`): `object` is required, the name of a world object")]
    MissingObject { index: usize, metric: String },
    #[error(
        "check {index} (`{metric}`): `object` applies only to `loop_around` and \
         `scans_to_follow_change`"
    )]
    ObjectOnOtherMetric { index: usize, metric: String },
    /// A bound value that is not finite, or `Between(lo, hi)` with lo > hi; the field is the
    /// value's path in the scenario file, `checks[2].bound.1`.
    #[error(transparent)]
    BadBound(OutOfRange),
    #[error(
        "check {index} (`{metric}`): `reference` applies only to `junction_precision`, \
         `junction_recall` and `hausdorff_m`"
    )]
    ReferenceOnOtherMetric { index: usize, metric: String },
    #[error(
        "check {index} (`flicker`): `graph` must be thinning or pruned; the baselines are \
         drawn once, at the end, and have no snapshots"
    )]
    FlickerOnBaseline { index: usize },
}

impl Check {
    pub fn validate(index: usize, spec: &CheckSpec) -> Result<Check, CheckError> {
        let metric = spec.metric.name();
        let graph = match (spec.metric.is_graph_metric(), spec.graph) {
            (true, graph) => Some(graph.unwrap_or(GraphKind::Thinning)),
            (false, None) => None,
            (false, Some(_)) => return Err(CheckError::GraphOnRunMetric { index, metric }),
        };
        match (spec.metric, &spec.object) {
            (Metric::LoopAround | Metric::ScansToFollowChange, None) => {
                return Err(CheckError::MissingObject { index, metric })
            }
            (Metric::LoopAround | Metric::ScansToFollowChange, Some(_)) | (_, None) => {}
            (_, Some(_)) => return Err(CheckError::ObjectOnOtherMetric { index, metric }),
        }
        if spec.metric == Metric::Flicker
            && matches!(graph, Some(GraphKind::Gvg | GraphKind::GridGvd))
        {
            return Err(CheckError::FlickerOnBaseline { index });
        }
        let reference = match (spec.metric.takes_reference(), spec.reference) {
            (true, reference) => Some(reference.unwrap_or(GraphKind::Gvg)),
            (false, None) => None,
            (false, Some(_)) => return Err(CheckError::ReferenceOnOtherMetric { index, metric }),
        };
        let field = |k: usize| format!("checks[{index}].bound.{k}");
        let values = spec.bound.values();
        if let Some(k) = values.iter().position(|v| !v.is_finite()) {
            let error = OutOfRange::new(field(k), values[k], "a finite number");
            return Err(CheckError::BadBound(error));
        }
        if let Bound::Between(lo, hi) = spec.bound {
            if lo > hi {
                let error = OutOfRange::new(field(1), hi, format!("a number ≥ lo = {lo}"));
                return Err(CheckError::BadBound(error));
            }
        }
        Ok(Check {
            metric: spec.metric,
            graph,
            object: spec.object.clone(),
            reference,
            bound: spec.bound,
        })
    }

    /// A name for tables: the metric, with the object for `loop_around` or the reference graph
    /// of a comparison (`junction_recall(gvg)`).
    pub fn name(&self) -> String {
        check_name(self.metric, self.object.as_deref(), self.reference)
    }

    /// Judges a measurement; a metric the run could not measure fails.
    pub fn judge(&self, measured: Option<f64>) -> CheckOutcome {
        CheckOutcome {
            metric: self.metric,
            graph: self.graph,
            object: self.object.clone(),
            reference: self.reference,
            measured,
            bound: self.bound,
            passed: measured.is_some_and(|m| self.bound.holds(m)),
        }
    }
}

fn check_name(metric: Metric, object: Option<&str>, reference: Option<GraphKind>) -> String {
    match (object, reference) {
        (Some(object), _) => format!("{}({object})", metric.name()),
        (None, Some(reference)) => format!("{}({})", metric.name(), reference.name()),
        (None, None) => metric.name(),
    }
}

/// One line of the report's `checks`, typed: what is measured on which graph, so a list of
/// outcomes can be matched on (the suite's known failures are `(Metric, GraphKind)` pairs).
/// Serialized as it always was: `name`, `graph`, `measured`, `bound` and `passed`, with the
/// name and the bound as text.
#[derive(Clone, Debug, PartialEq)]
pub struct CheckOutcome {
    pub metric: Metric,
    pub graph: Option<GraphKind>,
    pub object: Option<String>,
    pub reference: Option<GraphKind>,
    /// None when the run could not measure it (which fails the check).
    pub measured: Option<f64>,
    pub bound: Bound,
    pub passed: bool,
}

impl CheckOutcome {
    /// As [`Check::name`]: `loop_around(O)`, `junction_recall(gvg)`.
    pub fn name(&self) -> String {
        check_name(self.metric, self.object.as_deref(), self.reference)
    }
}

/// The report's form of a [`CheckOutcome`].
#[derive(Serialize)]
struct CheckOutcomeJson {
    name: String,
    graph: Option<&'static str>,
    measured: Option<f64>,
    bound: String,
    passed: bool,
}

impl Serialize for CheckOutcome {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        CheckOutcomeJson {
            name: self.name(),
            graph: self.graph.map(GraphKind::name),
            measured: self.measured,
            bound: self.bound.to_string(),
            passed: self.passed,
        }
        .serialize(serializer)
    }
}

/// The check table `thinmap run` prints.
pub fn format_table(outcomes: &[CheckOutcome]) -> String {
    let rows: Vec<[String; 5]> = outcomes
        .iter()
        .map(|o| {
            [
                o.name(),
                o.graph.map_or("-", GraphKind::name).to_owned(),
                o.measured.map_or("not measured".into(), |m| {
                    format!("{m:.4}")
                        .trim_end_matches('0')
                        .trim_end_matches('.')
                        .to_owned()
                }),
                o.bound.to_string(),
                if o.passed { "pass" } else { "FAIL" }.to_owned(),
            ]
        })
        .collect();
    let header = ["check", "graph", "measured", "bound", "result"].map(String::from);
    let mut widths = header.clone().map(|h| h.len());
    for row in &rows {
        for (w, cell) in widths.iter_mut().zip(row) {
            *w = (*w).max(cell.chars().count());
        }
    }
    let mut out = String::new();
    for row in std::iter::once(&header).chain(&rows) {
        let line: Vec<String> = row
            .iter()
            .zip(widths)
            .map(|(cell, w)| format!("{cell:<w$}"))
            .collect();
        out.push_str(line.join("  ").trim_end());
        out.push('\n');
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spec(text: &str) -> CheckSpec {
        crate::ron_file::implicit_some()
            .from_str(text)
            .expect("test check parses")
    }

    #[test]
    fn every_bound_can_fail() {
        for (bound, pass, fail) in [
            (Bound::Equal(0.0), 0.0, 1.0),
            (Bound::AtMost(1.0), 1.0, 1.5),
            (Bound::AtLeast(4.0), 4.0, 3.0),
            (Bound::Between(1.0, 2.0), 2.0, 2.5),
        ] {
            assert!(bound.holds(pass), "{bound} should hold for {pass}");
            assert!(!bound.holds(fail), "{bound} should fail for {fail}");
        }
    }

    #[test]
    fn graph_metrics_default_to_thinning_and_run_metrics_take_none() {
        let c = Check::validate(0, &spec("(metric: boundary_edges, bound: Equal(0))")).unwrap();
        assert_eq!(c.graph, Some(GraphKind::Thinning));
        let c = Check::validate(0, &spec("(metric: per_scan_ms_p50, bound: AtMost(1))")).unwrap();
        assert_eq!(c.graph, None);
        let err = Check::validate(
            2,
            &spec("(metric: corner_recall, graph: gvg, bound: AtLeast(0.85))"),
        );
        assert!(matches!(
            err,
            Err(CheckError::GraphOnRunMetric { index: 2, .. })
        ));
    }

    #[test]
    fn loop_around_needs_an_object_and_bounds_must_be_sane() {
        let err = Check::validate(0, &spec("(metric: loop_around, bound: Equal(1))"));
        assert!(matches!(
            err,
            Err(CheckError::MissingObject { index: 0, .. })
        ));
        let err = Check::validate(
            0,
            &spec("(metric: junctions, object: \"O\", bound: Equal(1))"),
        );
        assert!(matches!(err, Err(CheckError::ObjectOnOtherMetric { .. })));
        let err = Check::validate(0, &spec("(metric: junctions, bound: Between(2, 1))"));
        match err {
            Err(CheckError::BadBound(e)) => {
                assert_eq!(
                    e.to_string(),
                    "checks[0].bound.1 = 1: expected a number ≥ lo = 2"
                )
            }
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn comparisons_take_a_reference_graph_and_name_it_and_nothing_else_takes_one() {
        let c =
            Check::validate(0, &spec("(metric: junction_recall, bound: AtLeast(0.9))")).unwrap();
        assert_eq!(
            (c.graph, c.reference),
            (Some(GraphKind::Thinning), Some(GraphKind::Gvg))
        );
        assert_eq!(c.name(), "junction_recall(gvg)");
        let c = Check::validate(
            0,
            &spec("(metric: hausdorff_m, graph: pruned, reference: grid_gvd, bound: AtMost(1))"),
        )
        .unwrap();
        assert_eq!(c.name(), "hausdorff_m(grid_gvd)");
        let err = Check::validate(
            3,
            &spec("(metric: junctions, reference: gvg, bound: Equal(1))"),
        );
        assert!(matches!(
            err,
            Err(CheckError::ReferenceOnOtherMetric { index: 3, .. })
        ));
        let err = Check::validate(1, &spec("(metric: flicker, graph: gvg, bound: Equal(0))"));
        assert!(matches!(
            err,
            Err(CheckError::FlickerOnBaseline { index: 1 })
        ));
    }

    #[test]
    fn unmeasured_fails_and_the_table_says_so() {
        let c = Check::validate(
            0,
            &spec("(metric: loop_around, object: \"O\", bound: Equal(1))"),
        )
        .unwrap();
        let outcomes = [c.judge(None), c.judge(Some(1.0))];
        assert!(!outcomes[0].passed && outcomes[1].passed);
        let table = format_table(&outcomes);
        assert!(
            table.contains("loop_around(O)  thinning  not measured  = 1    FAIL"),
            "{table}"
        );
        assert!(table.lines().nth(2).unwrap().ends_with("pass"));
    }

    #[test]
    fn an_outcome_is_typed_but_reported_as_text() {
        let c = Check::validate(
            0,
            &spec("(metric: junction_recall, graph: pruned, bound: Between(0.5, 1))"),
        )
        .unwrap();
        let outcome = c.judge(Some(0.75));
        assert_eq!(
            (outcome.metric, outcome.graph),
            (Metric::JunctionRecall, Some(GraphKind::Pruned))
        );
        assert_eq!(
            serde_json::to_string(&outcome).unwrap(),
            r#"{"name":"junction_recall(gvg)","graph":"pruned","measured":0.75,"bound":"in [0.5, 1]","passed":true}"#
        );
    }

    #[test]
    fn unknown_metric_is_rejected_by_name() {
        let err =
            ron::from_str::<CheckSpec>("(metric: boundry_edges, bound: Equal(0))").unwrap_err();
        assert!(err.to_string().contains("boundry_edges"), "{err}");
    }
}
