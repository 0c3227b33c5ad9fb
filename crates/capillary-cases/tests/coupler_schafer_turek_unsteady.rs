//! Schäfer & Turek (1996) benchmark 2D-2: unsteady flow past a cylinder at Re = 100 (periodic vortex shedding), as a
//! scene of the coupler — the unsteady counterpart of `coupler_schafer_turek.rs` (2D-1), with the load evaluation
//! the crate recommends: markers retracted r_d = 0.5 Δx inside the circle (`RigidBody2Builder::marker_retraction`)
//! and the direct-forcing reaction ([`Coupler::reaction_load`]).
//!
//! Reference (Schäfer & Turek 1996, Table 4, benchmark 2D-2): c_D,max ∈ [3.22, 3.24], c_L,max ∈ [0.99, 1.01],
//! St = D f/Ū ∈ [0.295, 0.305].
//!
//! Set-up: the 2D-1 channel of `coupler_schafer_turek.rs` (D = N_D, 22 N_D × 4.1 N_D, on-node walls, cylinder at
//! (2 N_D, 2 N_D), parabolic Zou–He inlet of mean Ū, pressure outlet, MLS exponential kernel, plain spreading,
//! 3 direct-forcing iterations, markers about 1 Δx apart), ν = Ū D/100. c = 2F/(ρ Ū² D); time in D/Ū. Started
//! from the parabolic profile everywhere; the cylinder's 0.05 D offset from the channel's centre line starts the
//! shedding. St from the mean period between up-crossings of c_L through its mean over the last `window` D/Ū;
//! c_D,max and c_L,max are the maxima over that window.

mod support;
use capillary_cases::builder::{ChannelBuilder, Outlet};
use capillary_cases::config::{KernelKind, LoadMethod, SpreadingKind};
use capillary_cases::coupler::{BodyRole, Coupler, CouplingSettings, WallContact};
use capillary_cases::coupling::fluid::CollisionKind;
use ibm_mls::{ProbeIntegration, Pt2, RETRACTION_MLS_EXPONENTIAL, Vec2};
use rigid_body::{BodyKind, RigidBody2, Shape2};
use support::richardson;

/// c_D,max ∈ [3.22, 3.24] (Schäfer & Turek 1996).
const CD_MAX: [f64; 2] = [3.22, 3.24];
/// c_L,max ∈ [0.99, 1.01].
const CL_MAX: [f64; 2] = [0.99, 1.01];
/// St ∈ [0.295, 0.305].
const ST: [f64; 2] = [0.295, 0.305];

#[derive(Clone, Debug)]
struct Case {
    n_d: usize,
    /// Mean inlet velocity Ū \[lu\].
    u_mean: f64,
    /// Marker retraction r_d \[Δx\].
    retraction: f64,
    /// Direct-forcing iterations.
    iterations: usize,
    collision: CollisionKind,
    /// Run length \[D/Ū\].
    t_end: f64,
    /// Measurement window at the end \[D/Ū\].
    window: f64,
    /// Also evaluate the probe-contour load every step (h = 1.2 Δx from the true surface).
    probe_contour: bool,
    /// Channel length \[D\] (the benchmark's 22).
    length: usize,
    /// Outlet: Zou–He pressure (default) or convective at the mean velocity.
    convective_outlet: bool,
}

impl Case {
    /// Diffusive scaling: Ū = 1/N_D, so ν = 0.01 and τ = 0.53 at every N_D (Ma ∝ Δx); TRT, since lbm-core
    /// refuses BGK with Zou–He boundaries below τ = 0.565.
    fn new(n_d: usize) -> Self {
        Self {
            n_d,
            u_mean: 1.0 / n_d as f64,
            retraction: RETRACTION_MLS_EXPONENTIAL,
            iterations: 3,
            collision: CollisionKind::Trt,
            t_end: 120.0,
            window: 30.0,
            probe_contour: false,
            length: 22,
            convective_outlet: false,
        }
    }
}

#[derive(Debug, Clone, Copy)]
struct Signals {
    cd_max: f64,
    cl_max: f64,
    cl_min: f64,
    st: f64,
    periods: usize,
}

#[derive(Debug)]
struct Outcome {
    case: Case,
    reaction: Signals,
    /// The same over the window before the last one (periodicity check).
    reaction_before: Signals,
}

fn build(case: &Case) -> Coupler {
    let n_d = case.n_d;
    let d = n_d as f64;
    let h = (41 * n_d / 10) as f64;
    let (nx, ny) = (case.length * n_d + 1, 41 * n_d / 10 + 1);
    let u_max = 1.5 * case.u_mean;
    let nu = case.u_mean * d / 100.0;
    let disk = RigidBody2::builder(Shape2::disk(d / 2.0).unwrap())
        .centroid(Pt2::new(2.0 * d, 2.0 * d))
        .spacing(1.0)
        .marker_retraction(case.retraction)
        .kind(BodyKind::Fixed)
        .build()
        .unwrap();
    let mut settings = CouplingSettings::new(nu);
    settings.probe_distance = 1.2;
    ChannelBuilder::new(nx, ny, 3.0 * nu + 0.5, u_max)
        .collision(case.collision)
        .outlet(if case.convective_outlet {
            Outlet::Convective { speed: case.u_mean }
        } else {
            Outlet::Pressure
        })
        .ibm(
            KernelKind::MlsExponential,
            SpreadingKind::Plain,
            case.iterations,
        )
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
        .expect("Schäfer–Turek 2D-2 scene")
}

/// Maxima and Strouhal number of (c_D, c_L) samples taken every step, time in D/Ū per step `dt`.
fn signals(cd: &[f64], cl: &[f64], dt: f64) -> Signals {
    let mean = cl.iter().sum::<f64>() / cl.len() as f64;
    let mut ups = Vec::new();
    for k in 1..cl.len() {
        let (a, b) = (cl[k - 1] - mean, cl[k] - mean);
        if a < 0.0 && b >= 0.0 {
            ups.push((k - 1) as f64 + a / (a - b));
        }
    }
    let st = if ups.len() >= 2 {
        let period = (ups[ups.len() - 1] - ups[0]) / (ups.len() - 1) as f64 * dt;
        1.0 / period
    } else {
        f64::NAN
    };
    Signals {
        cd_max: cd.iter().copied().fold(f64::MIN, f64::max),
        cl_max: cl.iter().copied().fold(f64::MIN, f64::max),
        cl_min: cl.iter().copied().fold(f64::MAX, f64::min),
        st,
        periods: ups.len().saturating_sub(1),
    }
}

fn run(case: &Case) -> Outcome {
    let t0 = std::time::Instant::now();
    let mut c = build(case);
    let d = case.n_d as f64;
    let scale = 2.0 / (case.u_mean * case.u_mean * d);
    let dt = case.u_mean / d; // D/Ū per step
    let steps = (case.t_end / dt).round() as u64;
    let win = (case.window / dt).round() as usize;
    let keep = 2 * win;
    let (mut cd, mut cl) = (Vec::with_capacity(keep), Vec::with_capacity(keep));
    let (mut cd_c, mut cl_c) = (Vec::new(), Vec::new());
    let mut params = c.settings().probe_params();
    params.integration = ProbeIntegration::ProbeContour;
    for n in 0..steps {
        c.step().expect("coupled step");
        if n + keep as u64 >= steps {
            let (f, _) = c.reaction_load(0).unwrap();
            cd.push(f.x * scale);
            cl.push(f.y * scale);
            if case.probe_contour {
                let (f, _) = c.probe_load_with(0, &params).expect("probe-contour load");
                cd_c.push(f.x * scale);
                cl_c.push(f.y * scale);
            }
        }
    }
    let reaction = signals(&cd[win..], &cl[win..], dt);
    let reaction_before = signals(&cd[..win], &cl[..win], dt);
    let contour = case
        .probe_contour
        .then(|| signals(&cd_c[win..], &cl_c[win..], dt));
    let o = Outcome {
        case: case.clone(),
        reaction,
        reaction_before,
    };
    println!(
        "2D-2 N_D = {} (Ū {:.4}, r_d {}, {} iterations, {:?}, {} D, convective outlet {}): {} steps, {:.0} s; reaction: c_D,max {:.4}, \
         c_L,max {:.4}, c_L,min {:.4}, St {:.4} ({} periods); window before: c_D,max {:.4}, c_L,max {:.4}, St {:.4}{}",
        case.n_d,
        case.u_mean,
        case.retraction,
        case.iterations,
        case.collision,
        case.length,
        case.convective_outlet,
        steps,
        t0.elapsed().as_secs_f64(),
        reaction.cd_max,
        reaction.cl_max,
        reaction.cl_min,
        reaction.st,
        reaction.periods,
        reaction_before.cd_max,
        reaction_before.cl_max,
        reaction_before.st,
        contour.map_or(String::new(), |s| format!(
            "; probe contour: c_D,max {:.4}, c_L,max {:.4}, St {:.4}",
            s.cd_max, s.cl_max, s.st
        ))
    );
    o
}

fn rel(x: f64, range: [f64; 2]) -> f64 {
    x / (0.5 * (range[0] + range[1])) - 1.0
}

/// The last window against the one before: c_L,max and St within `tol`, c_D,max (which settles more slowly)
/// within `tol_cd`.
fn check_periodic(o: &Outcome, tol: f64, tol_cd: f64) {
    let (a, b) = (o.reaction, o.reaction_before);
    assert!(
        a.periods >= 5,
        "N_D = {}: {} shedding periods in the window (expected ≥ 5 at St ≈ 0.3)",
        o.case.n_d,
        a.periods
    );
    for (what, x, y, tol) in [
        ("c_L,max", a.cl_max, b.cl_max, tol),
        ("c_D,max", a.cd_max, b.cd_max, tol_cd),
        ("St", a.st, b.st, tol),
    ] {
        assert!(
            (x / y - 1.0).abs() < tol,
            "N_D = {}: {what} {x:.4} in the last window against {y:.4} in the one before: not yet periodic",
            o.case.n_d
        );
    }
}

/// N_D = 20 in CI: the shedding is periodic, St within 3 % of the benchmark's band centre (measured +2.0 %), and
/// the peaks pinned as a regression at their measured values (c_L,max 18.5 % below the benchmark at this
/// resolution, c_D,max 2.1 % below; the ladder below shows both errors fall with Δx).
#[test]
fn schafer_turek_2d2_sheds_periodically_at_n_d_20() {
    let o = run(&Case::new(20));
    check_periodic(&o, 5e-3, 1.5e-2);
    let r = o.reaction;
    assert!(
        rel(r.st, ST).abs() < 0.03,
        "N_D = 20: St {:.4} more than 3 % off the centre of [0.295, 0.305] (Schäfer & Turek 1996; measured +2.0 %)",
        r.st
    );
    for (what, got, pin) in [("c_L,max", r.cl_max, 0.8146), ("c_D,max", r.cd_max, 3.1629)] {
        assert!(
            (got / pin - 1.0).abs() < 0.01,
            "N_D = 20: {what} {got:.4} moved from the measured {pin} by more than 1 % (benchmark: c_L,max 0.99–1.01, \
             c_D,max 3.22–3.24, Schäfer & Turek 1996)"
        );
    }
}

/// The ladder N_D = 20, 30, 40 (diffusive scaling, τ = 0.53, Ma ∝ Δx): St inside the benchmark's band from
/// N_D = 30 on; the errors of c_L,max and c_D,max fall monotonically; each level and the Richardson limit of c_L,max
/// pinned at their measured values. Measured (22 December 2026): c_L,max 0.8146 / 0.9132 / 0.9453, Richardson limit
/// 0.982 (observed order 2.2) — 1.8 % below the band's centre, outside [0.99, 1.01]; c_D,max 3.163 / 3.202 / 3.206,
/// 0.5 % below [3.22, 3.24]; St 0.3059 / 0.3042 / 0.3038. The limit is not established: without the retraction the
/// lift is 0.9836 at N_D = 40 and still rising (docs/validation.md); the pins are regressions, not a converged value.
#[test]
#[ignore = "N_D = 20, 30 and 40 to 120 D/U: about 15 minutes in release on 2 shared cores"]
fn schafer_turek_2d2_ladder_converges() {
    let out: Vec<Outcome> = [20, 30, 40].map(|n| run(&Case::new(n))).into();
    for o in &out {
        check_periodic(o, 5e-3, 1.5e-2);
    }
    for w in out.windows(2) {
        let (a, b) = (&w[0].reaction, &w[1].reaction);
        assert!(
            rel(b.cl_max, CL_MAX).abs() < rel(a.cl_max, CL_MAX).abs()
                && rel(b.cd_max, CD_MAX).abs() < rel(a.cd_max, CD_MAX).abs(),
            "N_D {} → {}: c_L,max {:.4} → {:.4}, c_D,max {:.4} → {:.4}: the errors must fall (Schäfer & Turek \
             1996: 0.99–1.01, 3.22–3.24)",
            w[0].case.n_d,
            w[1].case.n_d,
            a.cl_max,
            b.cl_max,
            a.cd_max,
            b.cd_max
        );
    }
    for o in &out[1..] {
        assert!(
            (ST[0]..=ST[1]).contains(&o.reaction.st),
            "N_D = {}: St {:.4} outside [0.295, 0.305] (Schäfer & Turek 1996)",
            o.case.n_d,
            o.reaction.st
        );
    }
    for (o, pin) in out.iter().zip([0.8146, 0.9132, 0.9453]) {
        assert!(
            (o.reaction.cl_max / pin - 1.0).abs() < 0.01,
            "N_D = {}: c_L,max {:.4} moved from the measured {pin} by more than 1 %",
            o.case.n_d,
            o.reaction.cl_max
        );
    }
    let n = [20.0, 30.0, 40.0];
    let (limit, p) =
        richardson(n, [0, 1, 2].map(|k| out[k].reaction.cl_max)).expect("monotone c_L,max ladder");
    println!("c_L,max Richardson limit {limit:.4}, observed order {p:.2}");
    assert!(
        (limit / 0.982 - 1.0).abs() < 0.01,
        "Richardson limit of c_L,max {limit:.4} (order {p:.2}) moved from the measured 0.982 by more than 1 % \
         (benchmark 0.99–1.01)"
    );
}

#[test]
#[ignore = "one run with the settings of the environment (ND, UMEAN, RD, ITER, LX, TEND, CONTOUR, CONVECTIVE, BGK): 20 s to 1 h"]
fn explore() {
    let n: usize = std::env::var("ND")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(20);
    let mut case = Case::new(n);
    if let Some(u) = std::env::var("UMEAN").ok().and_then(|s| s.parse().ok()) {
        case.u_mean = u;
    }
    if let Some(r) = std::env::var("RD").ok().and_then(|s| s.parse().ok()) {
        case.retraction = r;
    }
    if let Some(t) = std::env::var("TEND").ok().and_then(|s| s.parse().ok()) {
        case.t_end = t;
    }
    if let Some(i) = std::env::var("ITER").ok().and_then(|s| s.parse().ok()) {
        case.iterations = i;
    }
    if std::env::var("BGK").is_ok() {
        case.collision = CollisionKind::Bgk;
    }
    case.probe_contour = std::env::var("CONTOUR").is_ok();
    case.convective_outlet = std::env::var("CONVECTIVE").is_ok();
    if let Some(l) = std::env::var("LX").ok().and_then(|s| s.parse().ok()) {
        case.length = l;
    }
    let o = run(&case);
    println!(
        "rel: c_D,max {:+.4}, c_L,max {:+.4}, St {:+.4}",
        rel(o.reaction.cd_max, CD_MAX),
        rel(o.reaction.cl_max, CL_MAX),
        rel(o.reaction.st, ST)
    );
    // every setting explored sheds periodically with a Strouhal number near the benchmark's (all measured
    // within 3 %, docs/validation.md); a setting that does not is reported as a failure, not printed
    check_periodic(&o, 1e-2, 3e-2);
    assert!(
        rel(o.reaction.st, ST).abs() < 0.05,
        "St {:.4} more than 5 % off the centre of [0.295, 0.305] (Schäfer & Turek 1996)",
        o.reaction.st
    );
}
