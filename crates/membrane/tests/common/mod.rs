//! Helpers shared by the integration tests (finite differences, torque, rigid motions, a small seeded LCG).
#![allow(dead_code)]

use membrane::{ForceModel, Mesh, Pt2, Vec2};

/// Central-difference gradient of `energy` at `x` with step `h`: returns −∇E (the force it implies).
pub fn fd_force(x: &[Pt2], h: f64, energy: impl Fn(&[Pt2]) -> f64) -> Vec<Vec2> {
    let mut y = x.to_vec();
    let mut out = vec![Vec2::zeros(); x.len()];
    for i in 0..x.len() {
        for c in 0..2 {
            let orig = y[i][c];
            y[i][c] = orig + h;
            let ep = energy(&y);
            y[i][c] = orig - h;
            let em = energy(&y);
            y[i][c] = orig;
            out[i][c] = -(ep - em) / (2.0 * h);
        }
    }
    out
}

/// Forces of one model at `x` (fresh zeroed buffer).
pub fn forces(model: &dyn ForceModel, mesh: &Mesh, x: &[Pt2]) -> Vec<Vec2> {
    let mut f = vec![Vec2::zeros(); x.len()];
    model.accumulate_forces(mesh, x, &mut f);
    f
}

/// Largest |a_i − b_i| and largest |a_i|.
pub fn max_diff(a: &[Vec2], b: &[Vec2]) -> (f64, f64) {
    let d = a
        .iter()
        .zip(b)
        .map(|(p, q)| (p - q).norm())
        .fold(0.0, f64::max);
    let m = a.iter().map(|p| p.norm()).fold(0.0, f64::max);
    (d, m)
}

/// Net force, net torque about the vertex mean, and the torque scale Σ|r||f| (for relative tolerances).
pub fn net(x: &[Pt2], f: &[Vec2]) -> (Vec2, f64, f64) {
    let c = x.iter().fold(Vec2::zeros(), |s, p| s + p.coords) / x.len() as f64;
    let mut sf = Vec2::zeros();
    let mut tq = 0.0;
    let mut scale = 0.0;
    for (p, fi) in x.iter().zip(f) {
        let r = p.coords - c;
        sf += fi;
        tq += r.x * fi.y - r.y * fi.x;
        scale += r.norm() * fi.norm();
    }
    (sf, tq, scale)
}

/// Applies the rigid motion x ↦ R(phi) x + t.
pub fn rigid(x: &[Pt2], phi: f64, t: Vec2) -> Vec<Pt2> {
    let (s, c) = phi.sin_cos();
    x.iter()
        .map(|p| Pt2::new(c * p.x - s * p.y + t.x, s * p.x + c * p.y + t.y))
        .collect()
}

/// Rotates vectors by phi.
pub fn rotate(v: &[Vec2], phi: f64) -> Vec<Vec2> {
    let (s, c) = phi.sin_cos();
    v.iter()
        .map(|p| Vec2::new(c * p.x - s * p.y, s * p.x + c * p.y))
        .collect()
}

/// Small deterministic generator (64-bit LCG, Knuth's MMIX constants) for test perturbations.
pub struct Lcg(pub u64);
impl Lcg {
    /// Uniform in [−1, 1).
    pub fn sym(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((self.0 >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
    }
}

/// Regular n-gon of radius r, vertex k at angle 2πk/n + phase.
pub fn ngon(n: usize, r: f64, phase: f64) -> Vec<Pt2> {
    (0..n)
        .map(|k| {
            let t = std::f64::consts::TAU * k as f64 / n as f64 + phase;
            Pt2::new(r * t.cos(), r * t.sin())
        })
        .collect()
}
