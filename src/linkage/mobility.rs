//! Mobility by the Gruebler-Kutzbach count F = 3 (n - 1) - 2 j1 - j2 (seed 001, section 2.2),
//! from the links a mechanism declares: a point shared by k links is k - 1 revolute joints.

use super::Mechanism;
use std::collections::BTreeMap;

/// The counts behind a mobility figure.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Mobility {
    /// Links, the ground included.
    pub links: usize,
    /// Lower pairs (revolute joints).
    pub full_joints: usize,
    /// Higher pairs: gear meshes.
    pub half_joints: usize,
}

impl Mobility {
    /// Gruebler-Kutzbach count: 3 (n - 1) - 2 j1 - j2.
    pub fn degrees_of_freedom(&self) -> i64 {
        3 * (self.links as i64 - 1) - 2 * self.full_joints as i64 - self.half_joints as i64
    }
}

/// Count links and joints of a mechanism's declared links.
pub fn mobility(mechanism: &Mechanism) -> Mobility {
    let mut carried_by: BTreeMap<usize, usize> = BTreeMap::new();
    for link in mechanism.links() {
        for p in &link.points {
            *carried_by.entry(p.0).or_default() += 1;
        }
    }
    let full_joints = carried_by.values().map(|k| k.saturating_sub(1)).sum();
    Mobility {
        links: mechanism.links().len(),
        full_joints,
        half_joints: mechanism.gears().len(),
    }
}
