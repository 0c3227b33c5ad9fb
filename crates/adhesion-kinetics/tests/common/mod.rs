//! Shared fixtures: "flat chains" whose vertex i is the site of ligand i (fraction 0), so each ligand's gap
//! can be set independently.
#![allow(dead_code)]

use adhesion_kinetics::{Ligand, Pt2};

/// Vertex i at (i, y).
pub fn flat_chain(n: usize, y: f64) -> Vec<Pt2> {
    (0..n).map(|i| Pt2::new(i as f64, y)).collect()
}

/// One ligand per vertex, id = index, at fraction 0 (site = vertex).
pub fn vertex_ligands(n: usize) -> Vec<Ligand> {
    (0..n)
        .map(|i| Ligand::new(i as u64, i, 0.0).unwrap())
        .collect()
}

/// Mean and standard error of the mean of a sample.
pub fn mean_se(x: &[f64]) -> (f64, f64) {
    let n = x.len() as f64;
    let m = x.iter().sum::<f64>() / n;
    let var = x.iter().map(|v| (v - m) * (v - m)).sum::<f64>() / (n - 1.0);
    (m, (var / n).sqrt())
}
