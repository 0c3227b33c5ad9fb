//! The Markdown report of an atlas: per problem the base setting, the figure, the convergence order in the
//! resolution, one table per knob, and the ranking of knob changes by accuracy bought per CPU second.

use super::{Record, convergence_order};
use std::fmt::Write as _;

/// Extra columns shown per problem: (CSV name, column title).
fn columns(problem: &str) -> &'static [(&'static str, &'static str)] {
    match problem {
        "poiseuille" => &[
            ("dpdx_rel_err", "dp/dx rel. err"),
            ("tau", "τ"),
            ("mach", "Ma"),
        ],
        "schafer_turek" => &[
            ("cd_probe", "C_D probe"),
            ("cd_reaction", "C_D reaction"),
            ("cl_probe", "C_L probe"),
            ("cl_reaction", "C_L reaction"),
            ("dp_probe", "Δp"),
            ("max_slip_over_u_mean", "slip/U"),
            ("tau", "τ"),
        ],
        "scene" => &[
            ("delta_p_max", "δp max"),
            ("n_l_t2", "N_L(2)"),
            ("n_l_t5", "N_L(5)"),
            ("t_detach", "t_detach"),
            ("n_l_t2_abs_err", "N_L(2) err"),
            ("n_l_t5_abs_err", "N_L(5) err"),
            ("t_detach_abs_err", "t_detach err"),
        ],
        _ => &[],
    }
}

fn title(problem: &str) -> &'static str {
    match problem {
        "poiseuille" => "Plane Poiseuille (analytic reference; lbm-core)",
        "schafer_turek" => "Schäfer–Turek 2D-1, Re = 20 (published reference; lbm-core + ibm-mls)",
        "scene" => {
            "The study's scene cell_over_adhering_particle (reference: the finest setting run)"
        }
        _ => "other",
    }
}

fn metric_doc(problem: &str) -> &'static str {
    match problem {
        "poiseuille" => {
            "Error: relative L2 error of the velocity against u = 4u_max y(H − y)/H² (pressure-driven: the \
             mid-channel column; force-driven: the periodic column). Diffusive scaling: τ and Re = u_max H/ν fixed, \
             u_max = Re ν/N_H. Base: pressure-driven Zou–He channel (parabolic Zou–He inlet, pressure outlet, \
             on-node Zou–He walls, L = 5H), BGK, τ = 1, Re = 1, N_H = 32. Each run starts from rest and runs 3 \
             diffusive times H²/ν (+ 400τ, + 20 nx steps for the pressure-driven channel). `n_h@X`, `tau@X`, \
             `collision@X` are the same knob for the force-driven variant X (periodic in x, Guo force \
             F = 8ρνu_max/H²)."
        }
        "schafer_turek" => {
            "Error: |C_D − 5.58|/5.58 (published 5.57–5.59) by the study's normal probes unless the knob says \
             `reaction`; C_L against 0.0107 (0.0104–0.0110) and Δp against 0.1174 (0.1172–0.1176) in the extra \
             columns (Schäfer & Turek 1996). Base: N_D = 20, u_max = 0.1 lu (τ = 0.7 at Re = 20), BGK, MLS \
             exponential kernel, 3 multi-direct iterations, markers 1 Δx apart, plain spreading, half-shift direct \
             forcing, markers on the true surface (no retraction), probes 1.2 Δx out with the study's element \
             rule, run to t U_mean/D = 40 from the undisturbed parabola. `retraction` moves the markers r_d \
             inside the surface (Breugem 2012; probes stay on the true surface); `probe_integration = contour` \
             integrates the probe contour with the momentum flux (ibm-mls `ProbeIntegration::ProbeContour`). \
             The probe and reaction values come from the same simulation (same cost)."
        }
        "scene" => {
            "Error: |δp_max − δp_max,ref|/δp_max,ref, with the reference the finest N_H of the ladder at the base \
             of every other knob (there is no analytic or published value at these resolutions: the study's \
             numbers are not reproduced, docs/validation.md). N_L(t) = bonds/N_L,0 at t·u_max/H = 2 and 5 and \
             the detachment time are compared in absolute terms (N_L may be 0). Base: the registered scene \
             `cell_over_adhering_particle` (circular cell, Ca = 10⁻³, over a rigid adhering particle h/b = 0.25), N_H = 30, \
             τ = 1, simulated Re = 0.1, to t·u_max/H = 5. Bond kinetics are stochastic (seeded): N_L and \
             t_detach differences include sampling noise."
        }
        _ => "",
    }
}

fn fmt(v: f64) -> String {
    if !v.is_finite() {
        "—".into()
    } else if v == 0.0 {
        "0".into()
    } else if v.abs() >= 1e4 || v.abs() < 1e-3 {
        format!("{v:.2e}")
    } else if v.abs() >= 100.0 {
        format!("{v:.1}")
    } else {
        format!("{v:.4}")
    }
}

fn knob_order(rows: &[&Record]) -> Vec<String> {
    let mut ks: Vec<String> = Vec::new();
    for r in rows {
        if !ks.contains(&r.knob) {
            ks.push(r.knob.clone());
        }
    }
    ks
}

/// Ladder knobs: those whose values are the resolution.
fn is_ladder(knob: &str) -> bool {
    knob == "n_h" || knob == "n_d" || knob.starts_with("n_h@") || knob.starts_with("n_d@")
}

/// A resolution ladder: knob, (resolution, error) points, least-squares order, pairwise orders.
pub type Ladder = (String, Vec<(usize, f64)>, Option<f64>, Vec<f64>);

/// Observed orders of every ladder of a problem: (knob, ladder points, least-squares order, pairwise orders).
pub fn orders(rows: &[&Record]) -> Vec<Ladder> {
    let mut out = Vec::new();
    for k in knob_order(rows).into_iter().filter(|k| is_ladder(k)) {
        let mut pts: Vec<(usize, f64)> = rows
            .iter()
            .filter(|r| r.knob == k && r.get("is_reference") != Some(1.0))
            .map(|r| (r.resolution, r.error))
            .collect();
        pts.sort_by_key(|p| p.0);
        let lsq = convergence_order(&pts);
        let pair: Vec<f64> = pts.windows(2).filter_map(convergence_order).collect();
        out.push((k, pts, lsq, pair));
    }
    out
}

/// A knob change from the base: (knob, value, error ratio base/new, CPU ratio new/base, decades of error per
/// extra CPU second, dominates the base).
type Gain = (String, String, f64, f64, f64, bool);

fn gains(rows: &[&Record]) -> Vec<Gain> {
    let mut out = Vec::new();
    for k in knob_order(rows) {
        let group: Vec<&&Record> = rows.iter().filter(|r| r.knob == k).collect();
        let Some(base) = group.iter().find(|r| r.is_base()) else {
            continue;
        };
        for r in &group {
            if r.is_base() || !(r.error.is_finite() && base.error.is_finite()) {
                continue;
            }
            // only changes that buy accuracy
            if r.error >= base.error {
                continue;
            }
            if r.error <= 0.0 || base.error <= 0.0 {
                continue;
            }
            let er = base.error / r.error;
            let cr = r.cpu_s / base.cpu_s.max(1e-9);
            let dcpu = r.cpu_s - base.cpu_s;
            let per_s = if dcpu > 0.0 {
                er.log10() / dcpu
            } else {
                f64::INFINITY
            };
            out.push((
                k.clone(),
                r.value.clone(),
                er,
                cr,
                per_s,
                er > 1.0 && cr <= 1.0,
            ));
        }
    }
    out.sort_by(|a, b| {
        b.5.cmp(&a.5)
            .then(b.4.total_cmp(&a.4))
            .then(b.2.total_cmp(&a.2))
    });
    out
}

/// The Markdown report; `figures` maps problems to figure links.
pub fn markdown(
    records: &[Record],
    figures: &[(super::Problem, String)],
    csv_link: &str,
) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "# Accuracy–cost atlas\n");
    let _ = writeln!(s, "## How the atlas was measured\n");
    let _ = writeln!(
        s,
        "Generated by `capillary atlas` (module `capillary::atlas`, `src/atlas/`); every run is in \
         [{csv_link}]({csv_link}). Each run is single-threaded; cost is the CPU time of the thread that ran it \
         (`/proc/thread-self/schedstat`, falling back to `/proc/thread-self/stat`, `/proc/self/stat`, then the \
         wall clock; the clock is in the CSV), because the machine (2 cores) was shared with other jobs and wall \
         time is contaminated — both are listed. MLUPS = nodes × steps / CPU seconds / 10⁶, IBM and boundary work \
         included. Knobs are varied one at a time around a base setting, plus a ladder in the lattice \
         resolution; rows marked **base** are the base setting (the same run is reused wherever a knob value \
         equals the base).\n"
    );
    let problems: Vec<&str> = ["poiseuille", "schafer_turek", "scene"]
        .into_iter()
        .filter(|p| records.iter().any(|r| r.problem == *p))
        .collect();
    for p in problems {
        let rows: Vec<&Record> = records.iter().filter(|r| r.problem == p).collect();
        let _ = writeln!(s, "## {}\n", title(p));
        let _ = writeln!(s, "{}\n", metric_doc(p));
        if let Some((_, link)) = figures.iter().find(|(q, _)| q.name() == p) {
            let _ = writeln!(
                s,
                "![Pareto: error against CPU time, {p}]({link})\n\n*Error against CPU time (log–log); one \
                 colour per knob, the base setting circled, the lower-left frontier is the Pareto front.*\n"
            );
        }
        let ords = orders(&rows);
        if !ords.is_empty() {
            let _ = writeln!(s, "### Observed convergence order in the resolution\n");
            let _ = writeln!(
                s,
                "| ladder | resolutions | errors | order (least squares) | pairwise orders |\n|---|---|---|---|---|"
            );
            for (k, pts, lsq, pair) in &ords {
                let res: Vec<String> = pts.iter().map(|p| p.0.to_string()).collect();
                let errs: Vec<String> = pts.iter().map(|p| fmt(p.1)).collect();
                let pw: Vec<String> = pair.iter().map(|o| format!("{o:.2}")).collect();
                let _ = writeln!(
                    s,
                    "| {k} | {} | {} | {} | {} |",
                    res.join(", "),
                    errs.join(", "),
                    lsq.map_or("—".into(), |o| format!("{o:.2}")),
                    pw.join(", ")
                );
            }
            s.push('\n');
        }
        let cols = columns(p);
        for k in knob_order(&rows) {
            let _ = writeln!(s, "### Knob `{k}`\n");
            let metric = rows
                .iter()
                .find(|r| r.knob == k)
                .map_or("error", |r| r.metric.as_str());
            let mut head = format!("| {k} | error: {} |", metric.replace('|', "/"));
            let mut sep = String::from("|---|---|");
            for (_, t) in cols {
                head.push_str(&format!(" {t} |"));
                sep.push_str("---|");
            }
            head.push_str(" CPU s | wall s | steps | nodes | MLUPS |");
            sep.push_str("---|---|---|---|---|");
            let _ = writeln!(s, "{head}\n{sep}");
            for r in rows.iter().filter(|r| r.knob == k) {
                let mut tag = String::new();
                if r.is_base() {
                    tag.push_str(" **base**");
                }
                if r.get("is_reference") == Some(1.0) {
                    tag.push_str(" (reference)");
                }
                let mut line = format!("| {}{tag} | {} |", r.value, fmt(r.error));
                for (c, _) in cols {
                    let v = r.get(c).unwrap_or(f64::NAN);
                    let v = if *c == "t_detach" && v < 0.0 {
                        "never".into()
                    } else {
                        fmt(v)
                    };
                    line.push_str(&format!(" {v} |"));
                }
                line.push_str(&format!(
                    " {:.2} | {:.2} | {} | {} | {:.1} |",
                    r.cpu_s, r.wall_s, r.steps, r.nodes, r.mlups
                ));
                let _ = writeln!(s, "{line}");
            }
            s.push('\n');
        }
        let g = gains(&rows);
        if !g.is_empty() {
            let _ = writeln!(
                s,
                "### Accuracy bought per CPU second (knob values more accurate than the base)\n\n\
                 Error ratio = base error / this error (> 1: more accurate); CPU ratio = this CPU time / base; \
                 decades per second = log10(error ratio) / (extra CPU seconds) (∞: at no extra cost). Sorted: \
                 changes that are both more accurate and no dearer first, then by decades per second. Against \
                 the base of the same knob group (the `@` groups have their own base).\n"
            );
            let _ = writeln!(
                s,
                "| knob | value | error ratio | CPU ratio | decades / extra CPU s | dominates base |\n|---|---|---|---|---|---|"
            );
            for (k, v, er, cr, ps, dom) in &g {
                let _ = writeln!(
                    s,
                    "| {k} | {v} | {} | {} | {} | {} |",
                    fmt(*er),
                    fmt(*cr),
                    if ps.is_infinite() {
                        "∞".into()
                    } else {
                        fmt(*ps)
                    },
                    if *dom { "yes" } else { "" }
                );
            }
            s.push('\n');
        }
    }
    s
}
