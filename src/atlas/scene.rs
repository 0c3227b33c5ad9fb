//! The study's scene across the knobs: the registered scene `cell_over_adhering_particle` (a circular cell over a
//! rigid adhering particle, h/b = 0.25, t·u_max/H = 5; the default scene of `capillary run` when the atlas was
//! measured), stepped without output, single-threaded.
//!
//! Observables per run: δp max (cell stretching), N_L/N_L,0 at t·u_max/H = 2 and 5 (nearest sample) and the
//! detachment time (first N_L = 0 after bonds existed). There is no analytic or published reference at this
//! resolution (the study's numbers are not reproduced, see docs/validation.md), so every run is measured against
//! the **finest setting run**: the finest level of the N_H ladder, all other knobs at the base. Errors:
//! relative for δp max (the primary metric); absolute for N_L (a fraction in \[0, 1\], possibly 0) and for the
//! detachment time (in H/u_max; a run that detaches when the reference does not, or the reverse, has error
//! `t_end`). Bond kinetics are stochastic (seeded, counter-based): at a different resolution or time step the
//! draws differ, so N_L and the detachment time carry sampling noise besides the discretisation error.
//!
//! Knobs are applied as overrides ([`super::presets::Override`]); a knob whose configuration field does not exist
//! in this build of capillary-cases is skipped with a message.

use super::clock::Stopwatch;
use super::presets::{Override, apply_overrides};
use super::{AtlasError, Record};
use capillary_cases::config::SceneConfig;
use capillary_cases::observables::TimeSeries;
use capillary_cases::scene::{BuildOptions, Scene};
use lbm_core::Threads;

/// Advective times at which N_L is reported.
pub const N_L_TIMES: [f64; 2] = [2.0, 5.0];

/// Raw observables of one scene run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SceneOutcome {
    /// δp max.
    pub delta_p_max: f64,
    /// N_L/N_L,0 at t·u_max/H = 2.
    pub n_l_2: f64,
    /// N_L/N_L,0 at t·u_max/H = 5 (the end).
    pub n_l_5: f64,
    /// Detachment time (None: never detached).
    pub t_detach: Option<f64>,
    /// End time reached.
    pub t_end: f64,
}

/// Registered scene the atlas measures.
pub const BASE_SCENE: &str = "cell_over_adhering_particle";

/// The base scene: [`BASE_SCENE`] with the study's cell bending k_b = 0 and the exponential MLS weight, no output.
///
/// The atlas tables (docs/accuracy-cost.md) were measured with k_b = 0 for the circular cell (now its shape default
/// again, [`capillary_cases::config::CellShape::default_bending`]) and with the exponential MLS weight, the default
/// kernel until the cubic spline replaced it ([`capillary_cases::config::KernelKind`]). The atlas pins both to stay
/// reproducible; its `kernel` knob row `mls_cubic_spline` is the present default's.
///
/// # Errors
/// Parse errors of the embedded scene (none in a correct build).
pub fn base_scene() -> Result<SceneConfig, AtlasError> {
    let entry = capillary_cases::scenes::find(BASE_SCENE)?;
    let mut c = SceneConfig::from_toml_str(entry.toml, BASE_SCENE)?;
    if let Some(cell) = c.cell.as_mut() {
        cell.bending_ratio = 0.0;
        cell.bending_law = capillary_cases::config::BendingLaw::Seed;
    }
    c.ibm.kernel = capillary_cases::config::KernelKind::MlsExponential;
    c.output.png = false;
    c.output.vtk = false;
    Ok(c)
}

/// Runs a scene to its end without output and returns the record (primary error filled later) and outcome.
///
/// # Errors
/// Validation and physics errors of capillary-cases.
pub fn run(cfg: &SceneConfig) -> Result<(Record, SceneOutcome), AtlasError> {
    let conv = cfg.validate()?;
    let sw = Stopwatch::start();
    let mut scene = Scene::build(
        cfg,
        &BuildOptions {
            threads: Some(Threads::Serial),
            team: None,
            prerelaxed_cell: None,
        },
    )?;
    let total = capillary_cases::table::total_steps(cfg, &conv);
    let spu = conv.steps_for_convective_time(1.0);
    let every = ((cfg.run.sample_every * spu).round() as u64).max(1);
    let mut series = TimeSeries::default();
    series.push(scene.sample());
    while scene.steps() < total {
        scene.step()?;
        let n = scene.steps();
        if n.is_multiple_of(every) || n == total {
            series.push(scene.sample());
        }
    }
    let el = sw.elapsed();
    let sum = series.summary(&cfg.name);
    let at = |t: f64| {
        series
            .samples
            .iter()
            .min_by(|a, b| (a.t_star - t).abs().total_cmp(&(b.t_star - t).abs()))
            .and_then(|s| s.n_l)
            .unwrap_or(f64::NAN)
    };
    let o = SceneOutcome {
        delta_p_max: sum.delta_p_max.unwrap_or(f64::NAN),
        n_l_2: at(N_L_TIMES[0]),
        n_l_5: at(N_L_TIMES[1]),
        t_detach: sum.t_detach,
        t_end: sum.t_end,
    };
    let nodes = scene.fluid().lattice().len();
    let rec = Record::new(
        "scene",
        cfg.lattice.n_h,
        "delta_p_max_rel_err",
        f64::NAN,
        el,
        scene.steps(),
        nodes,
    )
    .with("delta_p_max", o.delta_p_max)
    .with("n_l_t2", o.n_l_2)
    .with("n_l_t5", o.n_l_5)
    .with("t_detach", o.t_detach.unwrap_or(-1.0))
    .with("tau", conv.tau())
    .with("u_max_lattice", conv.u_max());
    Ok((rec, o))
}

/// Fills the errors of a scene record against the reference outcome.
pub fn measure_against(r: &mut Record, reference: &SceneOutcome) {
    let get = |r: &Record, n: &str| r.get(n).unwrap_or(f64::NAN);
    let dp = get(r, "delta_p_max");
    r.error = (dp - reference.delta_p_max).abs() / reference.delta_p_max.abs();
    let e2 = (get(r, "n_l_t2") - reference.n_l_2).abs();
    let e5 = (get(r, "n_l_t5") - reference.n_l_5).abs();
    let td = get(r, "t_detach");
    let et = match (td >= 0.0, reference.t_detach) {
        (true, Some(t)) => (td - t).abs(),
        (false, None) => 0.0,
        _ => reference.t_end,
    };
    r.extra.retain(|(n, _)| {
        !matches!(
            n.as_str(),
            "n_l_t2_abs_err" | "n_l_t5_abs_err" | "t_detach_abs_err"
        )
    });
    r.extra.push(("n_l_t2_abs_err".into(), e2));
    r.extra.push(("n_l_t5_abs_err".into(), e5));
    r.extra.push(("t_detach_abs_err".into(), et));
}

/// A knob of the scene atlas: name and its values as overrides (the base value first).
pub type SceneKnob = (&'static str, Vec<(String, Vec<Override>)>);

/// The scene knobs (full atlas). Values naming configuration fields that this build lacks are skipped at run
/// time.
pub fn knobs(quick: bool) -> (Vec<usize>, Vec<SceneKnob>) {
    if quick {
        return (vec![28, 32, 36], Vec::new());
    }
    // N_H = 24 and below fail at the default scene (density drift near the particle; h/b = 0.25 needs
    // N_H ≥ 23 to span 1.5 Δx): the ladder starts at 28. Cost grows as N_H⁴ (τ and Re fixed).
    let ladder = vec![28, 30, 34, 38];
    let one = |k: &str, v: toml::Value| vec![Override::new(k, v)];
    let strings = |key: &'static str, vals: &[&str]| -> Vec<(String, Vec<Override>)> {
        vals.iter()
            .map(|c| (c.to_string(), vec![Override::new(key, *c)]))
            .collect()
    };
    let mut knobs: Vec<SceneKnob> = vec![
        (
            "simulated_re",
            [0.1, 0.2, 0.4]
                .iter()
                .map(|&r| (format!("{r}"), one("lattice.simulated_re", r.into())))
                .collect(),
        ),
        (
            "tau",
            [1.0, 1.5]
                .iter()
                .map(|&t| (format!("{t}"), one("lattice.tau", t.into())))
                .collect(),
        ),
        (
            "marker_spacing",
            [0.5, 0.75]
                .iter()
                .map(|&s| {
                    (
                        format!("{s}"),
                        vec![
                            Override::new("cell.marker_spacing", s),
                            Override::new("particle.marker_spacing", s),
                        ],
                    )
                })
                .collect(),
        ),
    ];
    knobs.push(("collision", strings("lattice.collision", &["bgk", "trt"])));
    knobs.push((
        "kernel",
        strings(
            "ibm.kernel",
            &["mls_exponential", "mls_cubic_spline", "roma3", "peskin4"],
        ),
    ));
    knobs.push((
        "iterations",
        [1i64, 3]
            .iter()
            .map(|&c| (c.to_string(), one("ibm.iterations", c.into())))
            .collect(),
    ));
    knobs.push(("spreading", strings("ibm.spreading", &["plain", "epsilon"])));
    knobs.push((
        "structure_substeps",
        [1i64, 4]
            .iter()
            .map(|&c| (c.to_string(), one("ibm.structure_substeps", c.into())))
            .collect(),
    ));
    knobs.push((
        "load_method",
        strings("ibm.load_method", &["probe", "reaction"]),
    ));
    knobs.push((
        "preset",
        super::presets::presets()
            .into_iter()
            .map(|p| (p.name.to_string(), p.overrides))
            .collect(),
    ));
    (ladder, knobs)
}

/// Runs the scene atlas.
///
/// # Errors
/// [`AtlasError`] if the base scene does not parse or the reference (finest) run fails.
pub fn atlas(
    opts: &super::AtlasOptions,
    on_record: &(dyn Fn(&Record) + Sync),
    on_failure: &(dyn Fn(&str, &str, &AtlasError) + Sync),
) -> Result<Vec<Record>, AtlasError> {
    let (quick, jobs) = (opts.quick, opts.jobs);
    let mut base = base_scene()?;
    if quick {
        // CI-sized: a short run (no N_L at t = 5 then: the t = 5 figure is the value at the end)
        base.run.t_end = 0.4;
    }
    let base_n_h = if quick { 32 } else { base.lattice.n_h };
    base.lattice.n_h = base_n_h;
    // through the override round trip once, so that equal settings compare equal
    let base = apply_overrides(&base, &[])?;
    let (ladder, knobs) = knobs(quick);
    // cases: (knob, value, config)
    let mut cases: Vec<(String, String, SceneConfig)> = Vec::new();
    for &n in &ladder {
        match apply_overrides(&base, &[Override::new("lattice.n_h", n as i64)]) {
            Ok(c) => cases.push(("n_h".into(), n.to_string(), c)),
            Err(e) => on_failure("n_h", &n.to_string(), &e.into()),
        }
    }
    for (knob, values) in &knobs {
        for (label, ov) in values {
            match apply_overrides(&base, ov) {
                Ok(c) => cases.push(((*knob).into(), label.clone(), c)),
                Err(e) => on_failure(knob, label, &e.into()),
            }
        }
    }
    // the reference always runs
    let keep_all = opts.knobs.is_empty();
    cases.retain(|c| {
        keep_all
            || opts.knobs.contains(&c.0)
            || (c.0 == "n_h" && c.1 == finest_of(&ladder).to_string())
    });
    // every distinct setting runs once (in parallel with `jobs`); the finest ladder level is the reference
    let finest = *ladder.iter().max().unwrap_or(&base_n_h);
    let rows = super::run_cases(
        &cases,
        &base,
        jobs,
        &|c| run(c).map(|r| r.0),
        on_record,
        on_failure,
    );
    let reference_row = rows
        .iter()
        .find(|r| r.knob == "n_h" && r.resolution == finest)
        .cloned()
        .ok_or_else(|| {
            AtlasError::Physics(format!("the reference scene run (N_H = {finest}) failed"))
        })?;
    let get = |n: &str| reference_row.get(n).unwrap_or(f64::NAN);
    let td = get("t_detach");
    let reference = SceneOutcome {
        delta_p_max: get("delta_p_max"),
        n_l_2: get("n_l_t2"),
        n_l_5: get("n_l_t5"),
        t_detach: (td >= 0.0).then_some(td),
        t_end: base.run.t_end,
    };
    let mut out = Vec::new();
    for mut r in rows {
        measure_against(&mut r, &reference);
        if r.knob == "n_h" && r.resolution == finest {
            r.extra.push(("is_reference".into(), 1.0));
        }
        out.push(r);
    }
    Ok(out)
}

fn finest_of(ladder: &[usize]) -> usize {
    ladder.iter().copied().max().unwrap_or(0)
}
