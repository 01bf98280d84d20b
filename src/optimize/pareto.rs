//! Pareto bookkeeping for several objectives, all minimised: dominance and Deb's constrained
//! dominance, the fast non-dominated sort and the crowding distance of NSGA-II (Deb, Pratap,
//! Agarwal and Meyarivan 2002), the hypervolume of a front (two or three objectives), and the
//! knee of a front.

use std::cmp::Ordering;

/// One design as a multi-objective search sees it.
#[derive(Debug, Clone, PartialEq)]
pub struct Assessment {
    /// The objectives, each minimised (a maximised one enters negated).
    pub objectives: Vec<f64>,
    /// Total constraint violation, >= 0; zero exactly when the design is feasible. Designs
    /// that cannot be assembled carry a violation larger than any assembled design's.
    pub violation: f64,
}

impl Assessment {
    /// Whether every constraint holds.
    pub fn feasible(&self) -> bool {
        self.violation <= 0.0
    }
}

/// Whether `a` dominates `b`: no objective worse and at least one better (all minimised).
pub fn dominates(a: &[f64], b: &[f64]) -> bool {
    let mut better = false;
    for (x, y) in a.iter().zip(b) {
        if x > y {
            return false;
        }
        if x < y {
            better = true;
        }
    }
    better
}

/// Deb's constrained dominance: a feasible design beats an infeasible one, two infeasible ones
/// are ordered by their total violation, and two feasible ones by [`dominates`].
pub fn constrained_dominates(a: &Assessment, b: &Assessment) -> bool {
    match (a.feasible(), b.feasible()) {
        (true, false) => true,
        (false, true) => false,
        (false, false) => a.violation < b.violation,
        (true, true) => dominates(&a.objectives, &b.objectives),
    }
}

/// The fast non-dominated sort under constrained dominance: the fronts, best first, each a list
/// of indices into `items` in increasing order.
pub fn non_dominated_sort(items: &[Assessment]) -> Vec<Vec<usize>> {
    let n = items.len();
    let mut dominated_by_me: Vec<Vec<usize>> = vec![Vec::new(); n];
    let mut dominating_me = vec![0usize; n];
    for p in 0..n {
        for q in (p + 1)..n {
            if constrained_dominates(&items[p], &items[q]) {
                dominated_by_me[p].push(q);
                dominating_me[q] += 1;
            } else if constrained_dominates(&items[q], &items[p]) {
                dominated_by_me[q].push(p);
                dominating_me[p] += 1;
            }
        }
    }
    let mut fronts = Vec::new();
    let mut current: Vec<usize> = (0..n).filter(|&p| dominating_me[p] == 0).collect();
    while !current.is_empty() {
        let mut next = Vec::new();
        for &p in &current {
            for &q in &dominated_by_me[p] {
                dominating_me[q] -= 1;
                if dominating_me[q] == 0 {
                    next.push(q);
                }
            }
        }
        next.sort_unstable();
        fronts.push(current);
        current = next;
    }
    fronts
}

/// The crowding distance of each point of one front: per objective, the gap between its two
/// neighbours in that objective over the front's range, summed; the extremes of every
/// objective get infinity. Ties in an objective are ordered by index, so the result does not
/// depend on the sort's internals.
#[allow(clippy::needless_range_loop)]
pub fn crowding_distance(points: &[&[f64]]) -> Vec<f64> {
    let n = points.len();
    let mut distance = vec![0.0; n];
    if n == 0 {
        return distance;
    }
    let m = points[0].len();
    for k in 0..m {
        let mut order: Vec<usize> = (0..n).collect();
        order.sort_by(|&a, &b| {
            points[a][k]
                .total_cmp(&points[b][k])
                .then_with(|| a.cmp(&b))
        });
        let (first, last) = (order[0], order[n - 1]);
        distance[first] = f64::INFINITY;
        distance[last] = f64::INFINITY;
        let range = points[last][k] - points[first][k];
        if range <= 0.0 || !range.is_finite() {
            continue;
        }
        for w in order.windows(3) {
            distance[w[1]] += (points[w[2]][k] - points[w[0]][k]) / range;
        }
    }
    distance
}

/// NSGA-II's crowded comparison: lower rank first, then larger crowding distance.
pub fn crowded_order(rank_a: usize, crowd_a: f64, rank_b: usize, crowd_b: f64) -> Ordering {
    rank_a
        .cmp(&rank_b)
        .then_with(|| crowd_b.total_cmp(&crowd_a))
}

/// The hypervolume (area in two objectives, volume in three) dominated by `points` and
/// bounded by `reference`, all minimised. Points that do not dominate the reference add
/// nothing. `None` for another number of objectives.
pub fn hypervolume(points: &[Vec<f64>], reference: &[f64]) -> Option<f64> {
    let inside: Vec<&Vec<f64>> = points
        .iter()
        .filter(|p| p.len() == reference.len() && p.iter().zip(reference).all(|(x, r)| x < r))
        .collect();
    match reference.len() {
        2 => Some(area(
            &inside.iter().map(|p| (p[0], p[1])).collect::<Vec<_>>(),
            (reference[0], reference[1]),
        )),
        3 => {
            // Slices between successive third objectives: each slab's area is the
            // two-objective hypervolume of the points at or below it.
            let mut sorted = inside.clone();
            sorted.sort_by(|a, b| a[2].total_cmp(&b[2]));
            let mut volume = 0.0;
            for (i, p) in sorted.iter().enumerate() {
                let top = sorted.get(i + 1).map_or(reference[2], |q| q[2]);
                let height = top - p[2];
                if height > 0.0 {
                    let below: Vec<(f64, f64)> =
                        sorted[..=i].iter().map(|q| (q[0], q[1])).collect();
                    volume += height * area(&below, (reference[0], reference[1]));
                }
            }
            Some(volume)
        }
        _ => None,
    }
}

/// The area dominated by two-objective points up to `reference` (each point strictly inside).
fn area(points: &[(f64, f64)], reference: (f64, f64)) -> f64 {
    let mut sorted = points.to_vec();
    sorted.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
    let mut total = 0.0;
    let mut ceiling = reference.1;
    for (x, y) in sorted {
        if y < ceiling {
            total += (reference.0 - x) * (ceiling - y);
            ceiling = y;
        }
    }
    total
}

/// Each objective of `points` scaled to 0..1 over the points' own range (0 where the range is
/// empty).
pub fn normalised(points: &[Vec<f64>]) -> Vec<Vec<f64>> {
    let Some(m) = points.first().map(Vec::len) else {
        return Vec::new();
    };
    let low: Vec<f64> = (0..m)
        .map(|k| points.iter().map(|p| p[k]).fold(f64::INFINITY, f64::min))
        .collect();
    let high: Vec<f64> = (0..m)
        .map(|k| {
            points
                .iter()
                .map(|p| p[k])
                .fold(f64::NEG_INFINITY, f64::max)
        })
        .collect();
    points
        .iter()
        .map(|p| {
            (0..m)
                .map(|k| {
                    let range = high[k] - low[k];
                    if range > 0.0 {
                        (p[k] - low[k]) / range
                    } else {
                        0.0
                    }
                })
                .collect()
        })
        .collect()
}

/// The knee of a front (objectives minimised): with each objective normalised to 0..1 over
/// the front, the point farthest below the hyperplane through the unit points (the sum of the
/// normalised objectives equal to 1). For two objectives that plane is the line between the
/// front's two extremes. Ties go to the lower index; `None` for an empty front.
pub fn knee(points: &[Vec<f64>]) -> Option<usize> {
    let scaled = normalised(points);
    let depth: Vec<f64> = scaled.iter().map(|p| 1.0 - p.iter().sum::<f64>()).collect();
    (0..depth.len()).reduce(|best, i| if depth[i] > depth[best] { i } else { best })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn feasible(objectives: &[f64]) -> Assessment {
        Assessment {
            objectives: objectives.to_vec(),
            violation: 0.0,
        }
    }

    fn infeasible(violation: f64) -> Assessment {
        Assessment {
            objectives: vec![0.0, 0.0],
            violation,
        }
    }

    #[test]
    fn dominance_needs_one_strictly_better_objective() {
        assert!(dominates(&[1.0, 2.0], &[1.0, 3.0]));
        assert!(!dominates(&[1.0, 2.0], &[1.0, 2.0]));
        assert!(!dominates(&[1.0, 4.0], &[2.0, 3.0]));
        // Any feasible design beats an infeasible one, even one with better objectives.
        assert!(constrained_dominates(
            &feasible(&[9.0, 9.0]),
            &infeasible(0.1)
        ));
        assert!(!constrained_dominates(
            &infeasible(0.1),
            &feasible(&[9.0, 9.0])
        ));
        assert!(constrained_dominates(&infeasible(0.1), &infeasible(0.2)));
        assert!(!constrained_dominates(&infeasible(0.2), &infeasible(0.2)));
    }

    /// A hand case: the fronts by inspection of the points on paper.
    #[test]
    fn the_sort_finds_the_fronts_drawn_by_hand() {
        let items = vec![
            feasible(&[1.0, 5.0]), // 0: front 1
            feasible(&[2.0, 3.0]), // 1: front 1
            feasible(&[4.0, 1.0]), // 2: front 1
            feasible(&[3.0, 4.0]), // 3: dominated by 1 only -> front 2
            feasible(&[5.0, 2.0]), // 4: dominated by 2 only -> front 2
            feasible(&[5.0, 5.0]), // 5: dominated by 3 and 4 -> front 3
            infeasible(0.5),       // 6: behind every feasible design
            infeasible(0.25),      // 7: ahead of 6
            feasible(&[2.0, 3.0]), // 8: equal to 1 -> front 1 too
        ];
        let fronts = non_dominated_sort(&items);
        assert_eq!(
            fronts,
            vec![vec![0, 1, 2, 8], vec![3, 4], vec![5], vec![7], vec![6]]
        );
    }

    /// A hand case: four points of one front at x = 0, 1, 3, 4 with y = 4 - x; each
    /// objective's range is 4, so an inner point's distance is twice its neighbours' gap / 4.
    #[test]
    fn crowding_distance_of_a_hand_front() {
        let points = [[0.0, 4.0], [1.0, 3.0], [3.0, 1.0], [4.0, 0.0]];
        let refs: Vec<&[f64]> = points.iter().map(|p| p.as_slice()).collect();
        let d = crowding_distance(&refs);
        assert!(d[0].is_infinite() && d[3].is_infinite());
        assert!((d[1] - 2.0 * (3.0 - 0.0) / 4.0).abs() < 1e-15, "{}", d[1]);
        assert!((d[2] - 2.0 * (4.0 - 1.0) / 4.0).abs() < 1e-15, "{}", d[2]);
        assert_eq!(
            crowded_order(0, 1.0, 0, f64::INFINITY),
            std::cmp::Ordering::Greater
        );
        assert_eq!(crowded_order(0, 0.1, 1, 9.0), std::cmp::Ordering::Less);
    }

    /// Hand cases: the staircase areas and a two-box volume added up on paper.
    #[test]
    fn hypervolume_of_hand_cases() {
        let r = [4.0, 4.0];
        // Staircase (1,3), (2,2), (3,1): 3x1 + 2x1 + 1x1 = 6; a dominated point and one
        // outside the reference change nothing.
        let points = vec![
            vec![1.0, 3.0],
            vec![2.0, 2.0],
            vec![3.0, 1.0],
            vec![3.0, 3.0],
            vec![5.0, 0.0],
        ];
        assert!((hypervolume(&points, &r).unwrap() - 6.0).abs() < 1e-12);
        assert_eq!(hypervolume(&[], &r), Some(0.0));
        // Three objectives, reference (2,2,2): (0,0,1) gives 2x2x1 = 4, (1,1,0) adds the box
        // 1x1x1 below z = 1: 5 in all.
        let points = vec![vec![0.0, 0.0, 1.0], vec![1.0, 1.0, 0.0]];
        let v = hypervolume(&points, &[2.0, 2.0, 2.0]).unwrap();
        assert!((v - 5.0).abs() < 1e-12, "{v}");
        assert_eq!(hypervolume(&[vec![0.0]], &[1.0]), None);
    }

    #[test]
    fn the_knee_lies_farthest_below_the_line_between_the_extremes() {
        // Extremes (0,10) and (10,0); (3,3) is 4/10 below the normalised line, (1,8) 1/10.
        let front = vec![
            vec![0.0, 10.0],
            vec![1.0, 8.0],
            vec![3.0, 3.0],
            vec![10.0, 0.0],
        ];
        assert_eq!(knee(&front), Some(2));
        assert_eq!(knee(&[]), None);
    }
}
