//! Diagnostic: maps a scenario twice, grid eviction on (the default) and off, and reports where
//! and when the two global skeletons and graphs first differ (eviction off agrees with batch).
//!
//! `cargo run --release --example divergence -- scenarios/large_floor.ron [every_scans] [duration_s]`

use std::collections::BTreeSet;
use std::path::PathBuf;

use thinmap::geom::CellState;
use thinmap::grid::CellIndex;
use thinmap::mapping::{hausdorff_m, Mapper};
use thinmap::scenario::{PoseSourceSpec, Scenario};
use thinmap::sim::{SimEvent, Simulation};

fn cells(mapper: &Mapper) -> BTreeSet<(i64, i64)> {
    let Some((raster, rect)) = mapper.skeleton() else {
        return BTreeSet::new();
    };
    raster
        .iter_ones()
        .map(|(c, r)| (rect.min.x + c as i64, rect.max.y - r as i64))
        .collect()
}

fn main() -> anyhow::Result<()> {
    let args: Vec<String> = std::env::args().collect();
    let path = PathBuf::from(
        args.get(1)
            .map_or("scenarios/large_floor.ron", String::as_str),
    );
    let every: usize = args.get(2).map_or(Ok(50), |s| s.parse())?;
    let mut scenario = Scenario::load(&path)?;
    if let Some(d) = args.get(3) {
        scenario.set_duration(d.parse()?)?;
    }
    let mut off = scenario.mapping.clone();
    off.grid.evict_far_windows = false;
    let mut evicting = Mapper::new(scenario.mapping.clone());
    let mut full = Mapper::new(off);
    let sim = Simulation::new(&scenario.world, scenario.config.clone())?;
    let mut scans = 0usize;
    let mut last_rank = None;
    let dump: Option<usize> = args.get(4).map(|s| s.parse()).transpose()?;
    for event in sim {
        let SimEvent::Scan { frame, .. } = event else {
            continue;
        };
        let pose = match scenario.spec.pose_source {
            PoseSourceSpec::Truth => frame.truth.unwrap_or(frame.odom),
            PoseSourceSpec::Odometry => frame.odom,
        };
        let stats = evicting.process(&frame, pose);
        full.process(&frame, pose);
        scans += 1;
        if !scans.is_multiple_of(every) {
            continue;
        }
        let (a, b) = (evicting.graph(), full.graph());
        let ranks = (a.cycle_rank(), b.cycle_rank());
        let (ca, cb) = (cells(&evicting), cells(&full));
        let only_a: Vec<_> = ca.difference(&cb).copied().collect();
        let only_b: Vec<_> = cb.difference(&ca).copied().collect();
        let bbox = |v: &[(i64, i64)]| {
            v.iter()
                .fold(None, |acc: Option<(i64, i64, i64, i64)>, &(x, y)| {
                    Some(acc.map_or((x, y, x, y), |(a, b, c, d)| {
                        (a.min(x), b.min(y), c.max(x), d.max(y))
                    }))
                })
        };
        let revisited: Vec<_> = evicting
            .grid()
            .windows()
            .into_iter()
            .filter(|w| w.drops > 0 && w.has_grid)
            .map(|w| (w.key.x, w.key.y))
            .collect();
        if last_rank != Some(ranks) || !only_a.is_empty() || !only_b.is_empty() {
            println!(
                "scan {scans} t {:.1} pose ({:.2},{:.2}) ranks evict/full {:?} H {:.2} m; skeleton only-evict {} {:?} only-full {} {:?}; zone {:?}; revisited-with-grid {:?}",
                frame.time_s,
                pose.x,
                pose.y,
                ranks,
                hausdorff_m(&a, &b),
                only_a.len(),
                bbox(&only_a),
                only_b.len(),
                bbox(&only_b),
                stats.zone.map(|z| (z.min.x, z.min.y, z.max.x, z.max.y)),
                revisited,
            );
            last_rank = Some(ranks);
        }
        if dump == Some(scans) {
            let (x0, y0, x1, y1) = bbox(&only_a)
                .into_iter()
                .chain(bbox(&only_b))
                .fold((i64::MAX, i64::MAX, i64::MIN, i64::MIN), |a, b| {
                    (a.0.min(b.0), a.1.min(b.1), a.2.max(b.2), a.3.max(b.3))
                });
            for y in (y0 - 15..=y1 + 15).rev() {
                let row = |m: &Mapper, s: &BTreeSet<(i64, i64)>| -> String {
                    (x0 - 15..=x1 + 15)
                        .map(|x| {
                            let c = CellIndex::new(x, y);
                            let on = s.contains(&(x, y));
                            match (m.grid().state(c), on) {
                                (_, true) => 'o',
                                (CellState::Occupied, _) => '#',
                                (CellState::Free, _) => '.',
                                (CellState::Unknown, _) => ' ',
                            }
                        })
                        .collect()
                };
                println!("{y:4} {} | {}", row(&evicting, &ca), row(&full, &cb));
            }
            return Ok(());
        }
    }
    println!("{:?}", evicting.memory());
    println!("{:?}", evicting.topology_bytes_by_part());
    Ok(())
}
