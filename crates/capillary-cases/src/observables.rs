//! Observables of the study (docs/model.md §1.1): the relative perimeter change `δp = (P − P₀)/P₀` of the cell, the
//! cell–particle centroid distance `r`, the bond fraction `N_L/N_L,0`; their time series against `t u_max/H`, and
//! the summary numbers (δp max, detachment time, final `N_L`).
//!
//! Polygon formulas for a closed counter-clockwise chain `x_0 … x_{n−1}` (docs/model.md §1.3.2, the study's missing ½):
//! `A = ½ Σ (x_i y_{i+1} − x_{i+1} y_i)`, `P = Σ |x_{i+1} − x_i|`,
//! centroid `C = 1/(6A) Σ (x_i + x_{i+1}) (x_i y_{i+1} − x_{i+1} y_i)` (y alike).

use nalgebra::{Point2, Vector2};
use serde::{Deserialize, Serialize};

/// 2D point (workspace convention).
pub type Pt2 = Point2<f64>;
/// 2D vector (workspace convention).
pub type Vec2 = Vector2<f64>;

/// Perimeter `P = Σ |x_{i+1} − x_i|` of a closed chain (any orientation; 0 for fewer than 2 points).
pub fn perimeter(x: &[Pt2]) -> f64 {
    let n = x.len();
    if n < 2 {
        return 0.0;
    }
    (0..n).map(|i| (x[(i + 1) % n] - x[i]).norm()).sum()
}

/// Signed area `A = ½ Σ (x_i y_{i+1} − x_{i+1} y_i)`, positive for counter-clockwise chains.
pub fn signed_area(x: &[Pt2]) -> f64 {
    let n = x.len();
    0.5 * (0..n)
        .map(|i| {
            let (a, b) = (x[i], x[(i + 1) % n]);
            a.x * b.y - b.x * a.y
        })
        .sum::<f64>()
}

/// Area centroid of a closed polygon; the vertex mean if the area vanishes.
pub fn centroid(x: &[Pt2]) -> Pt2 {
    let n = x.len();
    if n == 0 {
        return Pt2::origin();
    }
    let a = signed_area(x);
    if a.abs() < 1e-300 {
        let s = x.iter().fold(Vec2::zeros(), |s, p| s + p.coords);
        return Pt2::from(s / n as f64);
    }
    let mut c = Vec2::zeros();
    for i in 0..n {
        let (p, q) = (x[i], x[(i + 1) % n]);
        let cross = p.x * q.y - q.x * p.y;
        c += (p.coords + q.coords) * cross;
    }
    Pt2::from(c / (6.0 * a))
}

/// Relative perimeter change `δp = (P − P₀)/P₀`.
pub fn delta_p(x: &[Pt2], p0: f64) -> f64 {
    (perimeter(x) - p0) / p0
}

/// One sample of the time series.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Sample {
    /// Lattice step.
    pub step: u64,
    /// Advective time `t u_max/H` \[–\].
    pub t_star: f64,
    /// Cell perimeter change `δp` \[–\] (NaN-free: 0 without a cell).
    pub delta_p: Option<f64>,
    /// Cell–particle centroid distance over `H` \[–\].
    pub r_over_h: Option<f64>,
    /// Bond fraction `N_L/N_L,0` \[–\].
    pub n_l: Option<f64>,
    /// Cell centroid `(x, y)/H`.
    pub cell_center: Option<[f64; 2]>,
    /// Particle centroid `(x, y)/H`.
    pub particle_center: Option<[f64; 2]>,
}

/// The recorded time series (kept in memory, written atomically as CSV).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct TimeSeries {
    /// Samples in time order.
    pub samples: Vec<Sample>,
}

/// Summary numbers of a run (written as `summary.json`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Summary {
    /// Scene name.
    pub scene: String,
    /// Steps run.
    pub steps: u64,
    /// Final advective time.
    pub t_end: f64,
    /// Maximum `δp` and the time it occurred (None without a cell).
    pub delta_p_max: Option<f64>,
    /// Time of `δp` max \[t u_max/H\].
    pub t_delta_p_max: Option<f64>,
    /// Final `δp`.
    pub delta_p_final: Option<f64>,
    /// Initial centroid distance `r₀/H` (docs/model.md §1.3.1).
    pub r0_over_h: Option<f64>,
    /// Minimum centroid distance `r/H`.
    pub r_min_over_h: Option<f64>,
    /// First time with `N_L = 0` after bonds existed \[t u_max/H\] (None if never detached or no bonds).
    pub t_detach: Option<f64>,
    /// Final `N_L/N_L,0`.
    pub n_l_final: Option<f64>,
    /// Maximum `N_L/N_L,0`.
    pub n_l_max: Option<f64>,
    /// Wall-clock seconds of the run.
    pub wall_seconds: f64,
    /// What produced the run: code version, git commit and dirty flag, configuration hash (absent in summaries
    /// written before provenance was recorded).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub provenance: Option<crate::provenance::Provenance>,
    /// The full resolved parameter set (the rows of `parameters.md`, machine-readable; absent in older
    /// summaries).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub parameters: Option<crate::provenance::ResolvedParameters>,
}

impl TimeSeries {
    /// Appends a sample.
    pub fn push(&mut self, s: Sample) {
        self.samples.push(s);
    }

    /// CSV text: `step,t_star,delta_p,r_over_h,n_l,cell_x,cell_y,particle_x,particle_y` (empty cell = absent).
    pub fn to_csv(&self) -> String {
        use std::fmt::Write as _;
        let o = |v: Option<f64>| v.map(|x| format!("{x:.9e}")).unwrap_or_default();
        let mut s =
            String::from("step,t_star,delta_p,r_over_h,n_l,cell_x,cell_y,particle_x,particle_y\n");
        for x in &self.samples {
            let c = x.cell_center;
            let p = x.particle_center;
            let _ = writeln!(
                s,
                "{},{:.9e},{},{},{},{},{},{},{}",
                x.step,
                x.t_star,
                o(x.delta_p),
                o(x.r_over_h),
                o(x.n_l),
                o(c.map(|c| c[0])),
                o(c.map(|c| c[1])),
                o(p.map(|p| p[0])),
                o(p.map(|p| p[1])),
            );
        }
        s
    }

    /// Summary numbers; `wall_seconds`, `provenance` and `parameters` are filled by the caller.
    pub fn summary(&self, scene: &str) -> Summary {
        let last = self.samples.last();
        let mut dp_max: Option<(f64, f64)> = None;
        let mut r_min: Option<f64> = None;
        let mut n_max: Option<f64> = None;
        let mut t_detach = None;
        let mut had_bonds = false;
        for s in &self.samples {
            if let Some(d) = s.delta_p
                && dp_max.is_none_or(|(m, _)| d > m)
            {
                dp_max = Some((d, s.t_star));
            }
            if let Some(r) = s.r_over_h {
                r_min = Some(r_min.map_or(r, |m: f64| m.min(r)));
            }
            if let Some(n) = s.n_l {
                n_max = Some(n_max.map_or(n, |m: f64| m.max(n)));
                if n > 0.0 {
                    had_bonds = true;
                } else if had_bonds && t_detach.is_none() {
                    t_detach = Some(s.t_star);
                }
            }
        }
        Summary {
            scene: scene.to_string(),
            steps: last.map_or(0, |s| s.step),
            t_end: last.map_or(0.0, |s| s.t_star),
            delta_p_max: dp_max.map(|d| d.0),
            t_delta_p_max: dp_max.map(|d| d.1),
            delta_p_final: last.and_then(|s| s.delta_p),
            r0_over_h: self.samples.first().and_then(|s| s.r_over_h),
            r_min_over_h: r_min,
            t_detach,
            n_l_final: last.and_then(|s| s.n_l),
            n_l_max: n_max,
            wall_seconds: 0.0,
            provenance: None,
            parameters: None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn circle(n: usize, r: f64, c: Pt2) -> Vec<Pt2> {
        (0..n)
            .map(|i| {
                let t = 2.0 * std::f64::consts::PI * i as f64 / n as f64;
                c + Vec2::new(r * t.cos(), r * t.sin())
            })
            .collect()
    }

    #[test]
    fn polygon_measures_of_a_regular_polygon_are_exact() {
        let n = 64;
        let x = circle(n, 2.0, Pt2::new(3.0, -1.0));
        let t = std::f64::consts::PI / n as f64;
        // regular n-gon of circumradius R: P = 2nR sin(π/n), A = ½ n R² sin(2π/n) (analytic)
        let p = 2.0 * n as f64 * 2.0 * t.sin();
        let a = 0.5 * n as f64 * 4.0 * (2.0 * t).sin();
        assert!(
            (perimeter(&x) - p).abs() < 1e-12,
            "perimeter {} vs {p}",
            perimeter(&x)
        );
        assert!(
            (signed_area(&x) - a).abs() < 1e-12,
            "area {} vs {a}",
            signed_area(&x)
        );
        let c = centroid(&x);
        assert!((c - Pt2::new(3.0, -1.0)).norm() < 1e-12, "centroid {c}");
        // clockwise order flips the sign of the area only
        let mut rev = x.clone();
        rev.reverse();
        assert!((signed_area(&rev) + a).abs() < 1e-12);
        assert!((centroid(&rev) - c).norm() < 1e-12);
    }

    #[test]
    fn rectangle_centroid_and_delta_p() {
        let x = [
            Pt2::new(0.0, 0.0),
            Pt2::new(4.0, 0.0),
            Pt2::new(4.0, 1.0),
            Pt2::new(0.0, 1.0),
        ];
        assert_eq!(perimeter(&x), 10.0);
        assert_eq!(signed_area(&x), 4.0);
        assert!((centroid(&x) - Pt2::new(2.0, 0.5)).norm() < 1e-15);
        // stretched to 11: δp = 0.1
        let y = [
            Pt2::new(0.0, 0.0),
            Pt2::new(4.5, 0.0),
            Pt2::new(4.5, 1.0),
            Pt2::new(0.0, 1.0),
        ];
        assert!((delta_p(&y, 10.0) - 0.1).abs() < 1e-15);
    }

    fn sample(step: u64, t: f64, dp: f64, n: f64) -> Sample {
        Sample {
            step,
            t_star: t,
            delta_p: Some(dp),
            r_over_h: Some(1.1 - 0.1 * t),
            n_l: Some(n),
            cell_center: None,
            particle_center: None,
        }
    }

    #[test]
    fn summary_finds_maximum_detachment_and_final_values() {
        let mut ts = TimeSeries::default();
        for (i, (dp, n)) in [
            (0.0, 1.0),
            (0.05, 0.5),
            (0.08, 0.1),
            (0.03, 0.0),
            (0.02, 0.2),
        ]
        .iter()
        .enumerate()
        {
            ts.push(sample(i as u64 * 10, i as f64 * 0.5, *dp, *n));
        }
        let s = ts.summary("x");
        assert_eq!(s.delta_p_max, Some(0.08));
        assert_eq!(s.t_delta_p_max, Some(1.0));
        assert_eq!(s.t_detach, Some(1.5), "first N_L = 0 after bonds existed");
        assert_eq!(s.n_l_final, Some(0.2));
        assert_eq!(s.n_l_max, Some(1.0));
        assert_eq!(s.steps, 40);
        assert_eq!(s.r0_over_h, Some(1.1));
        assert!((s.r_min_over_h.unwrap() - 0.9).abs() < 1e-15);
        let csv = ts.to_csv();
        assert_eq!(csv.lines().count(), 6);
        assert!(csv.lines().nth(4).unwrap().starts_with("30,1.5"));
    }

    #[test]
    fn summaries_without_provenance_still_parse() {
        // a summary.json as written before provenance and parameters were recorded
        let old = r#"{"scene":"x","steps":4,"t_end":0.5,"delta_p_max":0.1,"t_delta_p_max":0.2,
            "delta_p_final":0.05,"r0_over_h":null,"r_min_over_h":null,"t_detach":null,"n_l_final":null,
            "n_l_max":null,"wall_seconds":1.5}"#;
        let s: Summary = serde_json::from_str(old).unwrap();
        assert_eq!((s.steps, &s.provenance, &s.parameters), (4, &None, &None));
        let text = serde_json::to_string(&s).unwrap();
        assert!(
            !text.contains("provenance"),
            "absent fields are not written as null: {text}"
        );
    }

    #[test]
    fn never_bonded_means_no_detachment() {
        let mut ts = TimeSeries::default();
        ts.push(sample(0, 0.0, 0.0, 0.0));
        ts.push(sample(1, 0.1, 0.0, 0.0));
        assert_eq!(ts.summary("x").t_detach, None);
    }
}
