//! Schäfer & Turek (1996) benchmark 2D-1 (steady flow past a cylinder, Re = 20; docs/model.md §9.3) as a scene of
//! the coupler: [`ChannelBuilder`] (parabolic Zou–He inlet, pressure outlet, no-slip walls) with one fixed
//! rigid disk, [`Coupler::step`], and the drag read out both ways — by the study's normal probes
//! ([`Coupler::probe_load`]) and by the direct-forcing reaction ([`Coupler::reaction_load`]).
//!
//! Reference (Schäfer & Turek 1996; docs/model.md §9.3): C_D ∈ [5.57, 5.59], C_L ∈ [0.0104, 0.0110],
//! Δp ∈ [0.1172, 0.1176].
//!
//! Set-up (that of ibm-mls's `examples/schafer_turek/harness.rs`, markers on the true circle): D = N_D, channel
//! 22 N_D × 4.1 N_D (nx = 22 N_D + 1, ny = 4.1 N_D + 1), cylinder centre (2 N_D, 2 N_D), inlet u_max = 0.1
//! (U_mean = 2u_max/3), ν = U_mean D/20, BGK, the fluid started at ρ = 1 with the parabolic profile; MLS
//! exponential kernel, plain spreading, 3 half-shift direct-forcing iterations; round(πD) markers about 1 Δx apart;
//! probes 1.2 Δx out. C_D,L = 2F/(ρ U_mean² D); Δp = p(0.15, 0.2) − p(0.25, 0.2) (on the surface points, and probed
//! 1.2 Δx outside them), converted to the benchmark's units by (0.3/u_max)². Stopped when the reaction C_D changes
//! by less than `tol` (relative) over 20 N_D steps, or at `t_max` D/U_mean.
//!
//! Two configurations are validated:
//! - the markers on the true circle: both load methods err at first order in Δx/D from opposite sides (the probe
//!   sits in the diffuse layer, the reaction sees the larger effective cylinder);
//! - the markers **retracted** r_d = 0.5 Δx inside the circle (rigid-body's `RigidBody2Builder::marker_retraction`,
//!   Breugem 2012; r_d = `ibm_mls::RETRACTION_MLS_EXPONENTIAL`, the value that cancels the first-order term of the
//!   reaction drag across N_D = 10, 20, 40), the probes measured from the true surface, with the study's element
//!   rule and the probe-contour rule (`CouplingSettings::probe_integration`, a control-surface balance). Diffusive
//!   scaling at τ = 0.6 (u_max = 1/N_D, Ma ∝ Δx): at u_max = 0.1 (Ma = 0.17) the reaction drag is 2.4 % higher
//!   than at u_max = 0.05 at the same N_D (compressibility, measured at N_D = 20 and 40). Measured figures and
//!   their discussion: ibm-mls's VALIDATION.md §5.

mod support;
use capillary_cases::builder::ChannelBuilder;
use capillary_cases::config::{KernelKind, LoadMethod, SpreadingKind};
use capillary_cases::coupler::{BodyRole, Coupler, CouplingSettings, WallContact};
use ibm_mls::{GridShape, GridView, ProbeIntegration, Pt2, RETRACTION_MLS_EXPONENTIAL, Vec2};
use rigid_body::{BodyKind, RigidBody2, Shape2};
use support::richardson;

/// Centre of C_D ∈ [5.57, 5.59] (Schäfer & Turek 1996).
const CD_REF: f64 = 5.58;
/// Centre of C_L ∈ [0.0104, 0.0110].
const CL_REF: f64 = 0.0107;
/// Centre of Δp ∈ [0.1172, 0.1176].
const DP_REF: f64 = 0.1174;

struct Case {
    n_d: usize,
    kernel: KernelKind,
    u_max: f64,
    tol: f64,
    t_max: f64,
    /// Marker retraction r_d \[Δx\] inside the true circle.
    retraction: f64,
    /// Probe distances h \[Δx\] from the true surface read out after the run (the first is "probe").
    probes: Vec<f64>,
}

impl Case {
    fn new(n_d: usize) -> Self {
        Self {
            n_d,
            kernel: KernelKind::MlsExponential,
            u_max: 0.1,
            tol: 1e-5,
            t_max: 300.0,
            retraction: 0.0,
            probes: vec![1.2],
        }
    }

    /// Markers retracted by r_d = 0.5 Δx in diffusive scaling at τ = 0.6 (u_max = 1/N_D), probes at 1.2 and 2 Δx.
    fn retracted(n_d: usize) -> Self {
        Self {
            retraction: RETRACTION_MLS_EXPONENTIAL,
            u_max: 1.0 / n_d as f64,
            probes: vec![1.2, 2.0],
            ..Self::new(n_d)
        }
    }
}

#[derive(Debug)]
struct Outcome {
    n_d: usize,
    steps: u64,
    cd_probe: f64,
    cl_probe: f64,
    /// (h, C_D element rule, C_L element rule, C_D probe contour) for every probe distance.
    probes: Vec<(f64, f64, f64, f64)>,
    cd_reaction: f64,
    cl_reaction: f64,
    dp_surface: f64,
    dp_probe: f64,
    max_slip: f64,
}

fn build(case: &Case) -> Coupler {
    let n_d = case.n_d;
    let d = n_d as f64;
    let h = (41 * n_d / 10) as f64;
    let (nx, ny) = (22 * n_d + 1, 41 * n_d / 10 + 1);
    let u_max = case.u_max;
    let nu = 2.0 * u_max / 3.0 * d / 20.0;
    let disk = RigidBody2::builder(Shape2::disk(d / 2.0).unwrap())
        .centroid(Pt2::new(2.0 * d, 2.0 * d))
        .spacing(1.0)
        .marker_retraction(case.retraction)
        .kind(BodyKind::Fixed)
        .build()
        .unwrap();
    let mut settings = CouplingSettings::new(nu);
    settings.probe_distance = case.probes[0];
    ChannelBuilder::new(nx, ny, 3.0 * nu + 0.5, u_max)
        .ibm(case.kernel, SpreadingKind::Plain, 3)
        .settings(settings)
        .contact(None)
        .initial_field(move |_, j| {
            let y = j as f64;
            (1.0, Vec2::new(4.0 * u_max * y * (h - y) / (h * h), 0.0))
        })
        .rigid(
            "cylinder",
            BodyRole::Obstacle,
            disk,
            LoadMethod::Probe,
            WallContact::None,
        )
        .build()
        .expect("Schäfer–Turek scene")
}

fn run(case: &Case) -> Outcome {
    let t0 = std::time::Instant::now();
    let mut c = build(case);
    let d = case.n_d as f64;
    let u_mean = 2.0 * case.u_max / 3.0;
    let scale = 2.0 / (u_mean * u_mean * d);
    let chunk = (20.0 * d * 0.1 / case.u_max).round() as u64;
    let max_steps = (case.t_max * d / u_mean) as u64;
    let (mut last_cd, mut max_slip) = (f64::NAN, 0.0);
    while c.steps() < max_steps {
        for _ in 0..chunk {
            max_slip = c.step().expect("coupled step").max_slip;
        }
        let cd = c.reaction_load(0).unwrap().0.x * scale;
        if (cd - last_cd).abs() < case.tol * cd.abs() {
            break;
        }
        last_cd = cd;
    }
    let probes: Vec<(f64, f64, f64, f64)> = case
        .probes
        .iter()
        .map(|&h| {
            let mut params = c.settings().probe_params();
            params.distance = h;
            let (element, _) = c.probe_load_with(0, &params).expect("probe load");
            params.integration = ProbeIntegration::ProbeContour;
            let (contour, _) = c.probe_load_with(0, &params).expect("probe-contour load");
            (h, element.x * scale, element.y * scale, contour.x * scale)
        })
        .collect();
    let (f_reaction, _) = c.reaction_load(0).unwrap();
    let lat = c.fluid().lattice();
    let grid = GridView {
        shape: GridShape::new(lat.nx, lat.ny, false, false),
        rho: c.fluid().density(),
        u: c.fluid().velocity(),
    };
    let p = |x: f64| {
        ibm_mls::sample(c.kernel(), &grid, 0, Pt2::new(x, 2.0 * d))
            .unwrap()
            .pressure
    };
    let phys = (0.3 / case.u_max) * (0.3 / case.u_max);
    let o = Outcome {
        n_d: case.n_d,
        steps: c.steps(),
        cd_probe: probes[0].1,
        cl_probe: probes[0].2,
        probes,
        cd_reaction: f_reaction.x * scale,
        cl_reaction: f_reaction.y * scale,
        dp_surface: (p(1.5 * d) - p(2.5 * d)) * phys,
        dp_probe: (p(1.5 * d - 1.2) - p(2.5 * d + 1.2)) * phys,
        max_slip: max_slip / u_mean,
    };
    println!(
        "N_D = {} ({:?}, r_d {}, u_max {}): {} steps, {:.0} s: C_D probe {:.4}, C_L probe {:+.5}; C_D reaction \
         {:.4}, C_L reaction {:+.5}; Δp surface {:.4}, probed {:.4}; max slip/U_mean {:.1e}",
        o.n_d,
        case.kernel,
        case.retraction,
        case.u_max,
        o.steps,
        t0.elapsed().as_secs_f64(),
        o.cd_probe,
        o.cl_probe,
        o.cd_reaction,
        o.cl_reaction,
        o.dp_surface,
        o.dp_probe,
        o.max_slip
    );
    for (h, cd, cl, cs) in &o.probes {
        println!("    probe h = {h}: C_D {cd:.4}, C_L {cl:+.5}; probe-contour C_D {cs:.4}");
    }
    o
}

/// Relative deviation |x − r|/r.
fn rel(x: f64, r: f64) -> f64 {
    (x - r).abs() / r
}

/// The trend of the no-retraction configuration: both C_D
/// errors fall with N_D, the probe C_D below and the reaction C_D above the range, C_L positive, the steady slip
/// below 3 × 10⁻², Δp probed 1.2 Δx outside the surface within 5 %.
fn check_trend(out: &[Outcome]) {
    for w in out.windows(2) {
        let (a, b) = (&w[0], &w[1]);
        assert!(
            rel(b.cd_probe, CD_REF) < rel(a.cd_probe, CD_REF),
            "probe C_D error does not fall from N_D = {} ({}) to {} ({}) (reference 5.57–5.59)",
            a.n_d,
            a.cd_probe,
            b.n_d,
            b.cd_probe
        );
        assert!(
            rel(b.cd_reaction, CD_REF) < rel(a.cd_reaction, CD_REF),
            "reaction C_D error does not fall from N_D = {} ({}) to {} ({}) (reference 5.57–5.59)",
            a.n_d,
            a.cd_reaction,
            b.n_d,
            b.cd_reaction
        );
    }
    for o in out {
        assert!(
            o.cd_probe < 5.57 && o.cd_reaction > 5.59,
            "N_D = {}: probe C_D {} and reaction C_D {} do not bracket 5.57–5.59 (Schäfer & Turek 1996)",
            o.n_d,
            o.cd_probe,
            o.cd_reaction
        );
        assert!(
            o.cl_probe > 0.0 && o.cl_reaction > 0.0,
            "N_D = {}: C_L must be positive (off-centre cylinder): probe {}, reaction {}",
            o.n_d,
            o.cl_probe,
            o.cl_reaction
        );
        assert!(
            o.max_slip < 3e-2,
            "N_D = {}: steady slip/U_mean {} > 3e-2 (3 iterations, measured bound)",
            o.n_d,
            o.max_slip
        );
        assert!(
            rel(o.dp_probe, DP_REF) < 0.05,
            "N_D = {}: Δp probed 1.2 Δx outside the surface {} not within the measured 5 % of 0.1174",
            o.n_d,
            o.dp_probe
        );
    }
}

/// N_D = 10 and 20, stopped at t U_mean/D = 40 or a C_D change below 10⁻⁴ per 4/3 D/U_mean: both load methods
/// converge at first order from opposite sides of 5.57–5.59; Δp on the surface points pinned as measured by
/// the hand-coupled lbm-core + ibm-mls run of the same set-up (0.0696 and 0.0667, within 1 %).
#[test]
fn schafer_turek_2d1_fixed_disk_both_load_methods_err_at_first_order_from_opposite_sides() {
    let out: Vec<Outcome> = [10, 20]
        .map(|n| {
            run(&Case {
                tol: 1e-4,
                t_max: 40.0,
                ..Case::new(n)
            })
        })
        .into();
    check_trend(&out);
    for (o, pin) in out.iter().zip([0.0696, 0.0667]) {
        assert!(
            (o.dp_surface / pin - 1.0).abs() < 0.01,
            "N_D = {}: Δp on the surface points {:.4} moved from the pinned {pin} by more than 1 % (re-measure; \
             the benchmark's Δp 0.1174, Schäfer & Turek 1996)",
            o.n_d,
            o.dp_surface
        );
    }
    // First order: the error halves (within 25 %) when Δx/D halves.
    let ratio = (out[0].cd_reaction - CD_REF) / (out[1].cd_reaction - CD_REF);
    assert!(
        (1.5..2.5).contains(&ratio),
        "reaction C_D error ratio N_D 10/20 = {ratio}, not first order (2 ± 0.5; ibm-mls measured 1.9)"
    );
}

/// Converged runs (C_D change < 10⁻⁵ per 4/3 D/U_mean) at N_D = 20 and 40, with the measured 6 % bounds at
/// N_D = 40, and the Roma 3-point kernel at N_D = 20 for comparison.
#[test]
#[ignore = "converged N_D = 20 and 40 runs: about 12 minutes in release on 2 shared cores"]
fn schafer_turek_2d1_fixed_disk_converged_fine() {
    let out = vec![run(&Case::new(20)), run(&Case::new(40))];
    check_trend(&out);
    let f = &out[1];
    assert!(
        rel(f.cd_probe, CD_REF) < 0.06,
        "N_D = 40 probe C_D {} off 5.58 by more than the measured 6 %",
        f.cd_probe
    );
    assert!(
        rel(f.cd_reaction, CD_REF) < 0.06,
        "N_D = 40 reaction C_D {} off 5.58 by more than the measured 6 %",
        f.cd_reaction
    );
    run(&Case {
        kernel: KernelKind::Roma3,
        ..Case::new(20)
    });
}

/// Distance of `x` from the accepted range [lo, hi], relative to the range centre (0 inside the range).
fn off_range(x: f64, lo: f64, hi: f64) -> f64 {
    (lo - x).max(x - hi).max(0.0) / (0.5 * (lo + hi))
}

/// A measured figure pinned as a regression: within `band` (relative) of `pin`, with the benchmark's gap.
fn check_pin(what: &str, o: &Outcome, got: f64, pin: f64, band: f64) {
    assert!(
        (got / pin - 1.0).abs() < band,
        "N_D = {}: {what} {got:.4} moved from the pinned {pin} by more than {:.1} % (re-measure; the benchmark's \
         Δp 0.1174, C_D 5.57–5.59, Schäfer & Turek 1996)",
        o.n_d,
        100.0 * band
    );
}

/// The target at the finest resolution CI affords, with the markers retracted by r_d = 0.5 Δx in diffusive
/// scaling (u_max = 1/N_D, τ = 0.6): the reaction C_D within 2 % of 5.57–5.59 at N_D = 20 (3 % at N_D = 10, where
/// u_max = 0.1 puts it 2.1 % above by compressibility); the probe-contour rule of the same samples within 2 % at
/// N_D = 20; the study's element rule stays low (inside the diffuse layer, first order in h/R), pinned. Stopped at
/// t U_mean/D = 40 or a C_D change below 10⁻⁴ per 4/3 D/U_mean. Pins measured by the hand-coupled lbm-core +
/// ibm-mls run of the same set-up (ibm-mls VALIDATION.md §5: Δp on the surface points 0.0974 and 0.0897, the
/// element-rule C_D 4.9524 at N_D = 20). About 30 s in release on 2 cores.
#[test]
fn schafer_turek_2d1_retracted_markers_drag_within_two_percent() {
    let out: Vec<Outcome> = [10, 20]
        .map(|n| {
            run(&Case {
                tol: 1e-4,
                t_max: 40.0,
                ..Case::retracted(n)
            })
        })
        .into();
    for o in &out {
        let bound = if o.n_d >= 20 { 0.02 } else { 0.03 };
        let dev = off_range(o.cd_reaction, 5.57, 5.59);
        assert!(
            dev < bound,
            "N_D = {}: reaction C_D {} is {:.1} % outside 5.57–5.59 (> {:.0} %; Schäfer & Turek 1996)",
            o.n_d,
            o.cd_reaction,
            100.0 * dev,
            100.0 * bound
        );
        assert!(
            o.cl_reaction > 0.0 && rel(o.cl_reaction, CL_REF) < 0.2,
            "N_D = {}: reaction C_L {} not within 20 % of 0.0107 (docs/model.md §9.3: 10–30 % usual)",
            o.n_d,
            o.cl_reaction
        );
        assert!(
            o.max_slip < 4e-2,
            "N_D = {}: steady slip/U_mean {} > 4e-2 (3 iterations, measured bound)",
            o.n_d,
            o.max_slip
        );
    }
    // Pressure on the surface points (ibm_mls::sample's docs): the diffuse interface puts it ≈ 25 % low.
    for (o, pin) in out.iter().zip([0.0974, 0.0897]) {
        check_pin(
            "Δp on the surface points (retracted)",
            o,
            o.dp_surface,
            pin,
            0.01,
        );
    }
    assert!(
        out[1].dp_surface < 0.8 * DP_REF,
        "N_D = 20: Δp on the surface points {} is no longer ≥ 20 % below 0.1174: update ibm_mls::sample's docs",
        out[1].dp_surface
    );
    let f = &out[1];
    // Short variant of schafer_turek_2d1_study_probe_rule_gap_is_pinned: the study's element rule at N_D = 20.
    check_pin(
        "study-rule probe C_D (retracted)",
        f,
        f.cd_probe,
        4.9524,
        0.005,
    );
    let dev = off_range(f.probes[0].3, 5.57, 5.59);
    assert!(
        dev < 0.02,
        "N_D = 20: probe-contour C_D (h = 1.2 Δx from the true surface) {} is {:.1} % outside 5.57–5.59 (> 2 %)",
        f.probes[0].3,
        100.0 * dev
    );
    // The study's element integration: measured −11 % at N_D = 20, rising with N_D (first order).
    assert!(
        f.cd_probe > out[0].cd_probe && rel(f.cd_probe, CD_REF) < 0.13,
        "N_D = 20: study-rule probe C_D {} (N_D = 10: {}) not within the measured 13 % or not rising",
        f.cd_probe,
        out[0].cd_probe
    );
    assert!(
        rel(f.dp_probe, DP_REF) < 0.05,
        "N_D = 20: Δp probed 1.2 Δx outside the surface {} not within the measured 5 % of 0.1174",
        f.dp_probe
    );
}

/// Resolution study with retraction, converged (C_D change < 10⁻⁵ per 4/3 D/U_mean), N_D = 20, 30, 40 in diffusive
/// scaling, with Richardson extrapolation of the reaction and element-rule C_D: the reaction and the
/// probe-contour C_D within 2 % of 5.57–5.59 at every N_D. 15 (idle) to 40 (shared) minutes on 2 cores (the
/// N_D = 40 run takes 1.9 × 10⁵ steps).
#[test]
#[ignore = "converged N_D = 20, 30, 40 runs with retraction in diffusive scaling: 15-40 minutes"]
fn schafer_turek_2d1_resolution_study_with_retraction() {
    let out = [20, 30, 40].map(|n| run(&Case::retracted(n)));
    let n = [20.0, 30.0, 40.0];
    for o in &out {
        for (what, cd) in [
            ("reaction", o.cd_reaction),
            ("probe-contour", o.probes[0].3),
        ] {
            let dev = off_range(cd, 5.57, 5.59);
            assert!(
                dev < 0.02,
                "N_D = {}: {what} C_D {cd} is {:.1} % outside 5.57–5.59 (> 2 %; Schäfer & Turek 1996)",
                o.n_d,
                100.0 * dev
            );
        }
    }
    let cd = [out[0].cd_reaction, out[1].cd_reaction, out[2].cd_reaction];
    match richardson(n, cd) {
        Some((c, p)) => println!("reaction C_D Richardson: {c:.4} (observed order {p:.2})"),
        None => println!("reaction C_D not monotone: {cd:?}"),
    }
    let cp = [out[0].cd_probe, out[1].cd_probe, out[2].cd_probe];
    match richardson(n, cp) {
        Some((c, p)) => println!("study-rule probe C_D Richardson: {c:.4} (observed order {p:.2})"),
        None => println!("study-rule probe C_D not monotone: {cp:?}"),
    }
}

/// The study's probe rule alone (the study's eqs. 14–15, element integration, 1.2 Δx) at the finest affordable
/// resolution, pinned as a regression of its measured gap: N_D = 40 retracted, u_max = 0.025: C_D 5.184, −7.1 % of
/// 5.57–5.59. It converges at an observed order of 0.56 (N_D = 20, 30, 40), so the 2 % of the benchmark would need
/// N_D of several hundred. The short variant CI runs is the N_D = 20 pin of
/// `schafer_turek_2d1_retracted_markers_drag_within_two_percent`. About 30 minutes.
#[test]
#[ignore = "cost: a converged N_D = 40 run, about 30 minutes (CI pins the N_D = 20 value)"]
fn schafer_turek_2d1_study_probe_rule_gap_is_pinned() {
    let o = run(&Case::retracted(40));
    let pin = 5.184;
    assert!(
        (o.cd_probe / pin - 1.0).abs() < 0.005,
        "study-rule probe C_D at N_D = 40 (retracted) {} moved from the pinned {pin} (−7.1 % off 5.57–5.59, \
         Schäfer & Turek 1996; now {:+.1} %): re-measure and update ibm-mls's VALIDATION.md",
        o.cd_probe,
        -100.0 * off_range(o.cd_probe, 5.57, 5.59)
    );
}
