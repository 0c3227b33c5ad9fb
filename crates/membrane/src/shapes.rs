//! Shape builders: reference polygons (counter-clockwise) with a controllable vertex spacing.
//!
//! `spacing` is the target edge length in lattice units (units of Δx; the workspace uses 0.5–1 Δx). Curved shapes
//! are sampled at equal arc length of the underlying smooth curve (vertices exactly on the curve), with
//! n = max(3, round(P/spacing)) vertices; the rectangle puts vertices on its sides with its four corners exact.
//! Feed the result to [`crate::Mesh::from_reference`].

use crate::error::{MembraneError, Result, positive};
use crate::{Pt2, Vec2};
use std::f64::consts::{FRAC_PI_2, PI, TAU};

/// Largest vertex count a builder will produce (guards against a spacing typo exhausting memory).
pub const MAX_VERTICES: usize = 10_000_000;

/// Pozrikidis' α = 1.3858189 (docs/model.md §8.1): the half-width is aα, a the equal-volume sphere radius.
pub const POZRIKIDIS_ALPHA: f64 = 1.385_818_9;

/// The study's stated swelling ratio of its red cell, 0.481 (docs/model.md §8.3), not reached by the literal form.
pub const SEED_REDUCED_AREA: f64 = 0.481;

/// Coefficients (c₀, c₂, c₄) of the Evans–Fung thickness profile in Pozrikidis' form (docs/model.md §8.1).
pub const BICONCAVE_COEFFICIENTS: [f64; 3] = [0.207, 2.003, -1.123];

fn vertex_count(perimeter: f64, spacing: f64) -> Result<usize> {
    let n = (perimeter / spacing).round();
    if n > MAX_VERTICES as f64 {
        return Err(MembraneError::InvalidParameter {
            name: "spacing",
            value: spacing,
            reason: "spacing too small: the shape would exceed MAX_VERTICES vertices",
        });
    }
    Ok((n as usize).max(3))
}

fn finite_point(name: &'static str, p: &Pt2) -> Result<()> {
    if p.x.is_finite() && p.y.is_finite() {
        Ok(())
    } else {
        Err(MembraneError::NonFiniteInput { name, index: 0 })
    }
}

/// Regular n-gon inscribed in the circle of `radius` about `center`, vertex k at angle 2πk/n.
///
/// Polygon-exact geometry: P = 2nR sin(π/n), A = ½ n R² sin(2π/n).
///
/// # Errors
/// n < 3, non-positive radius, non-finite centre.
pub fn circle_n(center: Pt2, radius: f64, n: usize) -> Result<Vec<Pt2>> {
    finite_point("center", &center)?;
    positive("radius", radius)?;
    if n < 3 {
        return Err(MembraneError::TooFewVertices { n, min: 3 });
    }
    Ok((0..n)
        .map(|k| {
            let t = TAU * k as f64 / n as f64;
            center + Vec2::new(radius * t.cos(), radius * t.sin())
        })
        .collect())
}

/// Regular polygon on the circle of `radius`, n = max(3, round(2πR/spacing)) vertices (edge ≈ spacing).
///
/// # Errors
/// Non-positive radius or spacing, too many vertices.
pub fn circle(center: Pt2, radius: f64, spacing: f64) -> Result<Vec<Pt2>> {
    positive("radius", radius)?;
    positive("spacing", spacing)?;
    circle_n(center, radius, vertex_count(TAU * radius, spacing)?)
}

/// Samples a closed smooth parametric curve `f(t)`, t ∈ [t0, t0 + period), at n points of equal arc length
/// (n from `spacing`), returned counter-clockwise.
fn equal_arc_length(
    f: impl Fn(f64) -> Pt2,
    t0: f64,
    period: f64,
    spacing: f64,
) -> Result<Vec<Pt2>> {
    // Dense reference polyline for the arc-length table.
    let dense = 20_000usize;
    let mut s = Vec::with_capacity(dense + 1);
    s.push(0.0);
    let mut prev = f(t0);
    for k in 1..=dense {
        let p = f(t0 + period * k as f64 / dense as f64);
        let last = *s.last().unwrap_or(&0.0);
        s.push(last + (p - prev).norm());
        prev = p;
    }
    let total = s[dense];
    let n = vertex_count(total, spacing)?;
    if n * 4 > dense {
        // Refine the table with the vertex count (keeps ~4+ table intervals per vertex).
        return equal_arc_length_with(f, t0, period, n, 8 * n);
    }
    Ok(resample(&f, t0, period, &s, n))
}

fn equal_arc_length_with(
    f: impl Fn(f64) -> Pt2,
    t0: f64,
    period: f64,
    n: usize,
    dense: usize,
) -> Result<Vec<Pt2>> {
    let mut s = Vec::with_capacity(dense + 1);
    s.push(0.0);
    let mut prev = f(t0);
    for k in 1..=dense {
        let p = f(t0 + period * k as f64 / dense as f64);
        let last = *s.last().unwrap_or(&0.0);
        s.push(last + (p - prev).norm());
        prev = p;
    }
    Ok(resample(&f, t0, period, &s, n))
}

fn resample(f: &impl Fn(f64) -> Pt2, t0: f64, period: f64, s: &[f64], n: usize) -> Vec<Pt2> {
    let dense = s.len() - 1;
    let total = s[dense];
    let mut out = Vec::with_capacity(n);
    let mut seg = 0usize;
    for k in 0..n {
        let target = total * k as f64 / n as f64;
        while seg + 1 < dense && s[seg + 1] < target {
            seg += 1;
        }
        let ds = s[seg + 1] - s[seg];
        let frac = if ds > 0.0 {
            ((target - s[seg]) / ds).clamp(0.0, 1.0)
        } else {
            0.0
        };
        let t = t0 + period * (seg as f64 + frac) / dense as f64;
        out.push(f(t));
    }
    if crate::geometry::signed_area(&out) < 0.0 {
        out[1..].reverse(); // keep vertex 0, reverse the orientation
    }
    out
}

/// Ellipse with semi-axes `a` (along x) and `b` (along y) about `center`, equal arc-length vertices.
///
/// # Errors
/// Non-positive semi-axes or spacing, too many vertices.
pub fn ellipse(center: Pt2, a: f64, b: f64, spacing: f64) -> Result<Vec<Pt2>> {
    finite_point("center", &center)?;
    positive("a", a)?;
    positive("b", b)?;
    positive("spacing", spacing)?;
    equal_arc_length(
        |t| center + Vec2::new(a * t.cos(), b * t.sin()),
        0.0,
        TAU,
        spacing,
    )
}

/// Thickness option of the biconcave section.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[non_exhaustive]
pub enum BiconcaveThickness {
    /// The literal Pozrikidis form (docs/model.md §8.1): reduced area 0.4610.
    #[default]
    Pozrikidis,
    /// The thickness (y amplitude) multiplied by the given factor.
    Scaled(f64),
    /// The thickness rescaled so that the smooth curve has this reduced area 4πA/P² (solved by bisection);
    /// `ReducedArea(SEED_REDUCED_AREA)` gives the study's stated 0.481 (factor ≈ 1.109, docs/model.md §8.3).
    ReducedArea(f64),
}

/// Point of the biconcave curve of half-width `r`, thickness factor `scale`, at parameter χ:
/// x = r sin χ, y = (r/2) scale (0.207 + 2.003 sin²χ − 1.123 sin⁴χ) cos χ (docs/model.md §8.1, with aα = r).
pub fn biconcave_point(r: f64, scale: f64, chi: f64) -> Pt2 {
    let s = chi.sin();
    let s2 = s * s;
    let [c0, c2, c4] = BICONCAVE_COEFFICIENTS;
    Pt2::new(
        r * s,
        0.5 * r * scale * (c0 + c2 * s2 + c4 * s2 * s2) * chi.cos(),
    )
}

/// Reduced area 4πA/P² of the smooth biconcave curve with thickness factor `scale` (evaluated on a
/// 20,000-vertex polygon, accurate to ~10⁻⁸).
pub fn biconcave_reduced_area(scale: f64) -> f64 {
    let m = 20_000;
    let pts: Vec<Pt2> = (0..m)
        .map(|k| biconcave_point(1.0, scale, -FRAC_PI_2 + TAU * k as f64 / m as f64))
        .collect();
    let a = crate::geometry::signed_area(&pts).abs();
    let p = crate::geometry::perimeter(&pts);
    4.0 * PI * a / (p * p)
}

/// Thickness factor giving the smooth biconcave curve the reduced area `target`.
///
/// # Errors
/// [`MembraneError::InvalidParameter`] if `target` is outside the range reachable with factors 0.1–1.5.
pub fn biconcave_scale_for_reduced_area(target: f64) -> Result<f64> {
    let (mut lo, mut hi) = (0.1, 1.5);
    let (flo, fhi) = (biconcave_reduced_area(lo), biconcave_reduced_area(hi));
    if !(target.is_finite() && target > flo && target < fhi) {
        return Err(MembraneError::InvalidParameter {
            name: "reduced_area",
            value: target,
            reason: "reachable reduced areas of the biconcave family lie between s*(0.1) and s*(1.5), about 0.13-0.88",
        });
    }
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if biconcave_reduced_area(mid) < target {
            lo = mid;
        } else {
            hi = mid;
        }
        if hi - lo < 1e-12 {
            break;
        }
    }
    Ok(0.5 * (lo + hi))
}

/// Biconcave red-cell section (Pozrikidis 2003 form, docs/model.md §8) of half-width `half_width` (= aα; the study's
/// cell 3.5 μm) about `center`, long axis along x, equal arc-length vertices.
///
/// Geometry of the literal form for half-width R [docs/model.md §8.2]: A = 0.891231 R², P = 4.928845 R, reduced
/// area 4πA/P² = 0.4610, dimple thickness 0.207 R, maximum thickness 2 × 0.32809 R at x = ±0.700 R.
///
/// # Errors
/// Non-positive size/spacing/scale, unreachable reduced area, too many vertices.
pub fn biconcave(
    center: Pt2,
    half_width: f64,
    spacing: f64,
    thickness: BiconcaveThickness,
) -> Result<Vec<Pt2>> {
    finite_point("center", &center)?;
    positive("half_width", half_width)?;
    positive("spacing", spacing)?;
    let scale = match thickness {
        BiconcaveThickness::Pozrikidis => 1.0,
        BiconcaveThickness::Scaled(s) => positive("thickness scale", s)?,
        BiconcaveThickness::ReducedArea(t) => biconcave_scale_for_reduced_area(t)?,
    };
    equal_arc_length(
        |chi| center + biconcave_point(half_width, scale, chi).coords,
        -FRAC_PI_2,
        TAU,
        spacing,
    )
}

/// The study's rectangular particle: length `b` (along x) and height `h` (along y) centred on `center`
/// (the study's h/b = 0.25–1, b = 2 μm; any positive sizes accepted). Each side is divided into
/// max(1, round(side/spacing)) equal edges; the four corners are vertices, vertex 0 is the bottom-left corner,
/// so the rest turning angles keep π/2 at the corners and 0 elsewhere. Polygon-exact: P = 2(b + h), A = b h.
///
/// # Errors
/// Non-positive sizes or spacing, too many vertices.
pub fn rectangle(center: Pt2, b: f64, h: f64, spacing: f64) -> Result<Vec<Pt2>> {
    finite_point("center", &center)?;
    positive("b", b)?;
    positive("h", h)?;
    positive("spacing", spacing)?;
    vertex_count(2.0 * (b + h), spacing)?;
    let nb = ((b / spacing).round() as usize).max(1);
    let nh = ((h / spacing).round() as usize).max(1);
    let x0 = center.x - 0.5 * b;
    let y0 = center.y - 0.5 * h;
    let mut out = Vec::with_capacity(2 * (nb + nh));
    for k in 0..nb {
        out.push(Pt2::new(x0 + b * k as f64 / nb as f64, y0));
    }
    for k in 0..nh {
        out.push(Pt2::new(x0 + b, y0 + h * k as f64 / nh as f64));
    }
    for k in 0..nb {
        out.push(Pt2::new(x0 + b - b * k as f64 / nb as f64, y0 + h));
    }
    for k in 0..nh {
        out.push(Pt2::new(x0, y0 + h - h * k as f64 / nh as f64));
    }
    Ok(out)
}
