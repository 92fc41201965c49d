//! The room segmentation benchmark's scores (Bormann et al., ICRA 2016): regions of at most 100
//! pixels dropped on both sides; recall the mean over ground-truth rooms of the largest share of
//! each covered by one found room, precision the mean over found rooms of the largest share of
//! each inside one ground-truth room.

use std::collections::BTreeMap;

use serde::Serialize;

/// Regions of this many pixels or fewer do not count (the benchmark's rule).
pub const SMALLEST_COUNTED_PX: usize = 100;

#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct SegmentationScore {
    pub recall: f64,
    pub precision: f64,
    pub truth_rooms: usize,
    pub found_rooms: usize,
}

/// `truth` and `found` label the same pixels (0: no room).
pub fn score_segmentation(truth: &[u32], found: &[u32]) -> SegmentationScore {
    let counted = |labels: &[u32]| -> BTreeMap<u32, usize> {
        let mut sizes = BTreeMap::new();
        for &l in labels.iter().filter(|&&l| l != 0) {
            *sizes.entry(l).or_insert(0) += 1;
        }
        sizes.retain(|_, n| *n > SMALLEST_COUNTED_PX);
        sizes
    };
    let (truth_sizes, found_sizes) = (counted(truth), counted(found));
    let mut overlap: BTreeMap<(u32, u32), usize> = BTreeMap::new();
    for (&t, &f) in truth.iter().zip(found) {
        if truth_sizes.contains_key(&t) && found_sizes.contains_key(&f) {
            *overlap.entry((t, f)).or_insert(0) += 1;
        }
    }
    let mut best_truth: BTreeMap<u32, usize> = BTreeMap::new();
    let mut best_found: BTreeMap<u32, usize> = BTreeMap::new();
    for (&(t, f), &n) in &overlap {
        let bt = best_truth.entry(t).or_insert(0);
        *bt = (*bt).max(n);
        let bf = best_found.entry(f).or_insert(0);
        *bf = (*bf).max(n);
    }
    let mean = |sizes: &BTreeMap<u32, usize>, best: &BTreeMap<u32, usize>| {
        let shares: f64 = (sizes.iter())
            .map(|(l, &n)| best.get(l).copied().unwrap_or(0) as f64 / n as f64)
            .sum();
        shares / sizes.len().max(1) as f64
    };
    SegmentationScore {
        recall: mean(&truth_sizes, &best_truth),
        precision: mean(&found_sizes, &best_found),
        truth_rooms: truth_sizes.len(),
        found_rooms: found_sizes.len(),
    }
}

/// The ground truth's rooms: 8-connected regions of pixels above 250, labelled from 1.
pub fn truth_rooms(grey: &[u8], width: usize, height: usize) -> Vec<u32> {
    let mut labels = vec![0u32; grey.len()];
    let mut next = 0;
    let mut stack = Vec::new();
    for start in 0..grey.len() {
        if grey[start] <= 250 || labels[start] != 0 {
            continue;
        }
        next += 1;
        labels[start] = next;
        stack.push(start);
        while let Some(i) = stack.pop() {
            let (c, r) = ((i % width) as isize, (i / width) as isize);
            for dr in -1..=1 {
                for dc in -1..=1 {
                    let (nc, nr) = (c + dc, r + dr);
                    if nc < 0 || nr < 0 || nc >= width as isize || nr >= height as isize {
                        continue;
                    }
                    let j = nr as usize * width + nc as usize;
                    if grey[j] > 250 && labels[j] == 0 {
                        labels[j] = next;
                        stack.push(j);
                    }
                }
            }
        }
    }
    labels
}
