//! Helpers shared by the integration tests of this crate (each test file includes this module with `mod support;`).

#![allow(dead_code)]

/// A registered scene's TOML `text` with the tables of `edit` merged over it (keys of a table of `edit` replace
/// those of the scene's table; other tables are added), parsed — the field names users write are covered too.
pub fn merged_toml(text: &str, edit: &str) -> String {
    let mut base: toml::Table = toml::from_str(text).unwrap();
    let over: toml::Table = toml::from_str(edit).unwrap();
    for (k, v) in over {
        match (base.get_mut(&k), v) {
            (Some(toml::Value::Table(b)), toml::Value::Table(o)) => b.extend(o),
            (_, v) => {
                base.insert(k, v);
            }
        }
    }
    toml::to_string(&base).unwrap()
}

/// Richardson extrapolation of three levels `c` at resolutions `n` (coarse to fine), the order p fitted to the three
/// (`(c₁ − c₂)/(c₂ − c₃) = (n₁^−p − n₂^−p)/(n₂^−p − n₃^−p)`, bisection on p ∈ [0.1, 8]): `(limit, p)`, or `None` for a
/// non-monotone ladder or no order in that range.
pub fn richardson(n: [f64; 3], c: [f64; 3]) -> Option<(f64, f64)> {
    let (d12, d23) = (c[0] - c[1], c[1] - c[2]);
    if d12 * d23 <= 0.0 {
        return None;
    }
    let target = d12 / d23;
    let f = |p: f64| (n[0].powf(-p) - n[1].powf(-p)) / (n[1].powf(-p) - n[2].powf(-p)) - target;
    let (mut lo, mut hi) = (0.1, 8.0);
    if f(lo) * f(hi) > 0.0 {
        return None;
    }
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if f(lo) * f(mid) <= 0.0 {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    let p = 0.5 * (lo + hi);
    let a = d23 / (n[1].powf(-p) - n[2].powf(-p));
    Some((c[2] - a * n[2].powf(-p), p))
}
