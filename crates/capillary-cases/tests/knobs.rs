//! The accuracy/cost knobs of a scene configuration reach the physics: collision operator, IB kernel, forcing
//! iterations, spreading, load method, and the soft particle's numerical lift (config.rs docs).

mod support;

use capillary_cases::config::{KernelKind, LoadMethod, ParticleMechanics, SceneConfig};
use capillary_cases::coupling::fluid::{CollisionKind, Fluid};
use capillary_cases::coupling::kernel::SceneKernel;
use capillary_cases::scene::{BuildOptions, Scene};

fn cfg(edit: &str) -> SceneConfig {
    // append overrides as TOML so the test also covers the field names users write; the rigid adhering
    // particle's scene (the knobs below act on rigid bodies)
    let e = capillary_cases::scenes::find("cell_over_adhering_particle").unwrap();
    cfg_from(e.toml, edit)
}

fn soft_cfg() -> SceneConfig {
    let e = capillary_cases::scenes::find("cell_over_soft_particle").unwrap();
    cfg_from(e.toml, "")
}

fn cfg_from(text: &str, edit: &str) -> SceneConfig {
    SceneConfig::from_toml_str(&support::merged_toml(text, edit), "<test>").unwrap()
}

#[test]
fn collision_and_kernel_choices_are_built() {
    let s = Scene::build(
        &cfg("[lattice]\ncollision = \"trt\"\n[ibm]\nkernel = \"peskin4\"\niterations = 3\n"),
        &BuildOptions::default(),
    )
    .unwrap();
    assert!(
        matches!(s.fluid(), Fluid::Trt(_)),
        "lattice.collision = trt builds a TRT solver"
    );
    assert_eq!(s.fluid().kind(), CollisionKind::Trt);
    let ibm = s.coupler().ibm().expect("bodies need the IBM");
    assert!(
        matches!(ibm.kernel(), SceneKernel::Peskin4(_)),
        "ibm.kernel = peskin4"
    );
    assert_eq!(ibm.config().iterations, 3, "ibm.iterations reaches ibm-mls");
    let d = Scene::build(&cfg(""), &BuildOptions::default()).unwrap();
    assert!(
        matches!(d.fluid(), Fluid::Bgk(_)),
        "default collision is BGK (the study's)"
    );
    assert!(
        matches!(
            d.coupler().ibm().unwrap().kernel(),
            SceneKernel::MlsCubicSpline(_)
        ),
        "default kernel is the MLS cubic spline (KernelKind)"
    );
}

#[test]
fn out_of_range_iterations_are_refused_with_the_field_name() {
    for bad in [0usize, 51] {
        let mut c = cfg("");
        c.ibm.iterations = bad;
        let e = c.validate().unwrap_err().to_string();
        assert!(e.contains("ibm.iterations") && e.contains("[1, 50]"), "{e}");
    }
}

#[test]
fn structure_substeps_are_validated_and_refine_only_the_trajectory() {
    for bad in [0usize, 65] {
        let mut c = cfg("");
        c.ibm.structure_substeps = bad;
        let e = c.validate().unwrap_err().to_string();
        assert!(
            e.contains("ibm.structure_substeps") && e.contains("[1, 64]"),
            "{e}"
        );
    }
    // 20 coupled steps with s = 1 and s = 4: the same run to within the sub-step's O(Δt² |∇u| u) correction
    // (|u| ≲ 10⁻³, |∇u| ≲ 10⁻³ per step here), but not bitwise the same (the knob reaches the advection).
    let run = |s: usize| {
        let mut c = cfg("");
        c.ibm.structure_substeps = s;
        let mut sc = Scene::build(&c, &BuildOptions::default()).unwrap();
        for _ in 0..20 {
            sc.step().unwrap();
        }
        sc.cell().unwrap().vertices().to_vec()
    };
    let (a, b) = (run(1), run(4));
    let d = a
        .iter()
        .zip(&b)
        .map(|(p, q)| (p - q).norm())
        .fold(0.0, f64::max);
    assert!(
        d > 0.0,
        "ibm.structure_substeps = 4 must change the advection"
    );
    assert!(
        d < 1e-6,
        "sub-stepping moved a vertex by {d:e} Δx in 20 steps (> 1e-6)"
    );
}

#[test]
fn every_kernel_runs_a_few_coupled_steps() {
    for k in [
        KernelKind::MlsExponential,
        KernelKind::MlsCubicSpline,
        KernelKind::Roma3,
        KernelKind::Peskin4,
    ] {
        // Re 0.05: K_s = ν u_max/Ca = 0.087 at N_H = 16, inside the explicit membrane bound
        let mut c =
            cfg("[lattice]\nn_h = 16\nsimulated_re = 0.05\n[particle]\naspect_ratio = 0.75\n");
        c.ibm.kernel = k;
        let mut s = Scene::build(&c, &BuildOptions::default()).unwrap();
        for _ in 0..20 {
            s.step().unwrap_or_else(|e| panic!("{}: {e}", k.name()));
        }
        assert!(s.sample().delta_p.unwrap().is_finite(), "{}", k.name());
    }
}

#[test]
fn reaction_load_method_moves_a_rigid_particle_like_the_probe_method() {
    // A rigid particle released without bonds is dragged downstream by either load method; both loads are the
    // same physical force measured two ways, so the displacements agree in sign and order of magnitude.
    let mut dx = Vec::new();
    for m in [LoadMethod::Probe, LoadMethod::Reaction] {
        let mut c = cfg("[lattice]\nn_h = 16\n[particle]\naspect_ratio = 0.75\n");
        c.scene = capillary_cases::config::SceneKind::ParticleAlone;
        c.cell = None;
        let p = c.particle.as_mut().unwrap();
        p.mechanics = ParticleMechanics::Rigid;
        p.phys_gap = 0.5e-6;
        p.density_ratio = capillary_cases::config::MIN_DENSITY_RATIO_REACTION;
        let a = c.adhesion.as_mut().unwrap();
        a.phys_y_cr = 0.6e-6;
        a.phys_rest_length = 0.5e-6;
        a.sigma_tilde = 1e-9;
        c.ibm.load_method = m;
        let mut s = Scene::build(&c, &BuildOptions::default()).unwrap();
        let x0 = s.sample().particle_center.unwrap()[0];
        for _ in 0..3000 {
            s.step().unwrap_or_else(|e| panic!("{m:?}: {e}"));
        }
        dx.push(s.sample().particle_center.unwrap()[0] - x0);
    }
    // just below the density limit the reaction method is refused up front, naming the field and the limit
    let mut c =
        cfg("[lattice]\nn_h = 16\n[particle]\naspect_ratio = 0.75\nmechanics = \"rigid\"\n");
    c.ibm.load_method = LoadMethod::Reaction;
    c.particle.as_mut().unwrap().density_ratio = 3.9;
    let e = c.validate().unwrap_err().to_string();
    assert!(
        e.contains("particle.density_ratio") && e.contains(">= 4"),
        "{e}"
    );
    assert!(
        dx[0] > 0.0 && dx[1] > 0.0,
        "both methods drag the particle downstream: {dx:?}"
    );
    let ratio = dx[1] / dx[0];
    assert!(
        (0.5..2.0).contains(&ratio),
        "reaction/probe displacement ratio {ratio} outside [0.5, 2] (same force, two estimators): {dx:?}"
    );
}

#[test]
fn soft_particle_is_lifted_and_its_bonds_start_at_rest() {
    let c = soft_cfg();
    let p = c.particle.as_ref().unwrap();
    assert_eq!(p.mechanics, ParticleMechanics::Soft);
    let s = Scene::build(&c, &BuildOptions::default()).unwrap();
    let Some(m) = s.particle().and_then(|b| b.as_membrane()) else {
        panic!("default scene has a soft particle")
    };
    let y_min = m.vertices().iter().map(|v| v.y).fold(f64::MAX, f64::min);
    // N_H = 30: Δx = 250 nm, gap 12.5 nm = 0.05Δx < min_wall_gap = 0.5Δx → base at 0.5Δx
    assert!(
        (y_min - p.min_wall_gap).abs() < 1e-12,
        "base at min_wall_gap·Δx = {}: got {y_min}",
        p.min_wall_gap
    );
    let link = s.particle_bonds().unwrap();
    assert!(link.bond_fraction() == 1.0, "bonds in range at t = 0");
    // bonds measured from the virtual wall: the initial bond length equals the rest length, so no bond force
    let mut s = s;
    let x = s.particle().unwrap().vertices().to_vec();
    let p = s.coupler().body_index("particle").unwrap();
    let f = s
        .coupler_mut()
        .bonds_of_mut(p)
        .unwrap()
        .compute_forces(&x)
        .unwrap();
    let fmax = f.iter().map(|v| v.norm()).fold(0.0, f64::max);
    assert!(
        fmax < 1e-12,
        "bond force at rest {fmax} (virtual wall at the lift)"
    );
    // a rigid particle is not lifted
    let mut r = cfg("");
    r.particle.as_mut().unwrap().mechanics = ParticleMechanics::Rigid;
    assert_eq!(r.particle.as_ref().unwrap().lift(1e-7), 0.0);
}

/// The soft particle's bending modulus is a physical group, `B = bending_size_ratio · k_s b²`, so trading
/// resolution does not soften the particle (formerly it was `B = 0.5 k_s Δx²`, which fell as
/// (30/N_H)²). References independent of the converter: `k_s = ρνu_max/Ca` in SI (docs/model.md §1.2) for the table,
/// and for the membrane the scene builds `k_s,lu = ν_lu u_lu/Ca` with `ν_lu = (τ − ½)/3`, `u_lu = Re_sim ν_lu/N_H`
/// (docs/model.md §2.1), `B_lu = ratio·(b/Δx)² k_s,lu` and the exact law's vertex constant `k_b = B_lu/ℓ̄₀`.
#[test]
fn particle_bending_modulus_does_not_change_with_resolution() {
    use capillary_cases::table::ParameterTable;
    use membrane::Model;
    let mut b_phys = Vec::new();
    for n_h in [30usize, 45, 60] {
        let mut c = soft_cfg();
        c.lattice.n_h = n_h;
        let conv = c.validate().unwrap();
        let p = c.particle.clone().unwrap();
        let ch = &c.channel;
        let k_s = ch.phys_rho * ch.phys_nu * ch.phys_u_max / p.ca;
        let expected = p.bending_size_ratio * k_s * p.phys_base * p.phys_base;
        let table = ParameterTable::new(&c, &conv).unwrap();
        let row = table.rows.iter().find(|r| r.symbol == "B_P").unwrap();
        let got = row.si.unwrap();
        assert!(
            ((got - expected) / expected).abs() < 1e-9,
            "N_H = {n_h}: B_P = {got:e} J, expected bending_size_ratio·k_s·b² = {expected:e} J"
        );
        b_phys.push(got);
        // the membrane the scene builds carries that modulus
        let tau = c.lattice.tau.unwrap();
        let re = c.lattice.simulated_re.unwrap();
        let nu = (tau - 0.5) / 3.0;
        let k_s_lu = nu * (re * nu / n_h as f64) / p.ca;
        let b_lu = p.phys_base / (ch.phys_height / n_h as f64);
        let modulus_lu = p.bending_size_ratio * b_lu * b_lu * k_s_lu;
        let s = Scene::build(&c, &BuildOptions::default()).unwrap();
        let Some(m) = s.particle().and_then(|b| b.as_membrane()) else {
            panic!("soft particle")
        };
        let mesh = m.membrane.mesh();
        let l0 = mesh.rest_perimeter() / mesh.len() as f64;
        let k_b = m
            .membrane
            .models()
            .iter()
            .find_map(|md| match md {
                Model::ExactBending(b) => Some(b.k_b()),
                _ => None,
            })
            .expect("the soft particle has exact bending");
        assert!(
            ((k_b - modulus_lu / l0) / k_b).abs() < 1e-9,
            "N_H = {n_h}: built vertex constant k_b = {k_b:e}, expected B_lu/ℓ̄₀ = {:e}",
            modulus_lu / l0
        );
    }
    assert!(
        (b_phys[0] - b_phys[2]).abs() <= 1e-9 * b_phys[0],
        "B_P at N_H = 30 and 60: {b_phys:?}"
    );
}

/// A config written for the former key is refused, naming the key and its replacement (no silent default).
#[test]
fn the_former_particle_bending_key_is_refused_naming_the_new_one() {
    let text = capillary_cases::DEFAULT_SCENE_TOML
        .replace("bending_size_ratio = 0.0078125", "bending_ratio = 0.5");
    assert!(text.contains("bending_ratio = 0.5"), "edit applied");
    let e = SceneConfig::from_toml_str(&text, "<old>")
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("bending_ratio") && e.contains("bending_size_ratio"),
        "the error should name the unknown key and the accepted one: {e}"
    );
}

#[test]
fn particle_wall_truncation_reaches_the_contact_and_removes_the_jump_at_the_cut_off() {
    use capillary_cases::coupling::contact::Contact;
    use ibm_mls::{Pt2, Vec2};
    // The study's law |F| = C (Δx/d)^{5/2} (docs/model.md §6.1), evaluated here from the formula.
    let law = |c: f64, d: f64| c * d.powf(-2.5);
    let soft = soft_cfg();
    assert_eq!(
        soft.contact.particle_wall_truncation,
        membrane::Truncation::ForceShifted,
        "the default (config.rs doc of `particle_wall_truncation`)"
    );
    let hard = cfg_from(
        capillary_cases::DEFAULT_SCENE_TOML,
        "[contact]\nparticle_wall_truncation = \"hard\"",
    );
    assert_eq!(
        hard.contact.particle_wall_truncation,
        membrane::Truncation::Hard
    );
    let conv = soft.validate().unwrap();
    let d_c = conv.length_to_lattice(soft.contact.phys_particle_wall_range);
    assert!(
        (d_c - 0.025).abs() < 1e-12,
        "6.25 nm at Δx = 250 nm (N_H = 30): {d_c}"
    );
    let floor = 0.45; // the default scene's virtual wall: lift 0.5Δx minus the 12.5 nm gap (lu)
    let force_at = |cfg: &SceneConfig, d: f64| {
        let mut c = Contact::new(&cfg.contact, 30.0, d_c, floor).unwrap();
        let mut f = vec![Vec2::zeros()];
        c.particle_wall(&[Pt2::new(50.0, floor + d)], &mut f)
            .unwrap();
        f[0]
    };
    let c = soft.contact.repulsion_strength;
    let jump = law(c, d_c);
    // the size the config doc states for the hard cut-off's jump: ≈ 1.9 k_s, k_s = ν_lu u_max,lu/Ca (docs/model.md
    // §2.1), measured on the force the contact applies just inside the cut-off
    let k_s = conv.nu() * conv.u_max() / soft.particle.as_ref().unwrap().ca;
    let ratio = force_at(&hard, d_c * (1.0 - 1e-9)).y / k_s;
    assert!(
        (ratio - 1.93).abs() < 0.01,
        "hard cut-off jump F(d_c)/k_s = {ratio}, config.rs states ≈ 1.9 (0.089 lu against k_s = 0.046 lu)"
    );
    let inside = 0.999 * d_c;
    let f_hard = force_at(&hard, inside);
    let f_shift = force_at(&soft, inside);
    assert!(
        (f_hard.y - law(c, inside)).abs() < 1e-12 * jump && f_hard.x == 0.0,
        "hard: the literal law just inside the cut-off: {} vs {}",
        f_hard.y,
        law(c, inside)
    );
    assert!(
        (f_shift.y - (law(c, inside) - jump)).abs() < 1e-12 * jump,
        "force-shifted: F(d) − F(d_c) = {} vs {}",
        f_shift.y,
        law(c, inside) - jump
    );
    assert!(
        f_shift.y > 0.0 && f_shift.y < 3e-3 * jump,
        "force-shifted is continuous at the cut-off (≈ 2.5·10⁻³ F(d_c) at 0.999 d_c): {} of {jump}",
        f_shift.y
    );
    for cfg in [&soft, &hard] {
        assert_eq!(
            force_at(cfg, 1.001 * d_c),
            Vec2::zeros(),
            "no force beyond the cut-off"
        );
    }
    // a misspelt value is refused naming the field
    assert!(
        !capillary_cases::DEFAULT_SCENE_TOML.contains("[contact]"),
        "the default scene has no [contact] table to merge into"
    );
    let bad = format!(
        "{}\n[contact]\nparticle_wall_truncation = \"shifted\"\n",
        capillary_cases::DEFAULT_SCENE_TOML
    );
    let e = SceneConfig::from_toml_str(&bad, "<bad>")
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("particle_wall_truncation") || e.contains("force_shifted"),
        "the error should name the field or the accepted values: {e}"
    );
}

#[test]
fn rigid_particle_wall_constraint_holds_an_anchored_particle_that_the_repulsion_lets_into_the_wall()
{
    use capillary_cases::config::RigidWallContact;
    assert_eq!(
        cfg("").contact.rigid_particle_wall,
        RigidWallContact::Constraint,
        "the default (config.rs doc of `rigid_particle_wall`)"
    );
    // The circular cell over the rigid h/b = 0.25 particle with anchored bonds (Hammer & Apte), N_H = 30: the
    // passing cell presses the particle towards the wall. Measured: with the repulsion (stiffness 5F/(2d), far
    // beyond the explicit bound k Δt²/m < 4 inside its 0.025Δx range) the base goes through the wall at
    // t·u_max/H = 1.089 (a marker at y = −0.013); with the constraint the run continues to t* = 5 (N_L 1).
    // Measured with the four base ligands of the per-element placement (ρ_L = 0.5 of 8 elements), kept here
    // because it is the case the repulsion cannot hold; with the 60 ligands of the default spacing placement the
    // repulsion holds it too (`capillary run cell_over_adhering_particle --set adhesion.bond_geometry=anchored
    // --set contact.rigid_particle_wall=repulsion`: to t* = 5, N_L 1, δp max 0.0252).
    let t_end = 1.2;
    let run = |mode: &str| {
        let c = cfg(&format!(
            "[adhesion]\nbond_geometry = \"anchored\"\nligand_placement = \"per_element\"\n\
             [contact]\nrigid_particle_wall = \"{mode}\"\n[run]\nt_end = {t_end}"
        ));
        let d_c = c
            .validate()
            .unwrap()
            .length_to_lattice(c.contact.phys_particle_wall_range);
        let mut s = Scene::build(&c, &BuildOptions::default()).unwrap();
        let (mut lowest, mut pressed) = (f64::INFINITY, 0usize);
        while s.t_star() < t_end {
            if let Err(e) = s.step() {
                return (Err(e.to_string()), lowest, pressed, d_c);
            }
            let Some(b) = s.particle().and_then(|b| b.as_rigid()) else {
                panic!("a rigid particle")
            };
            let y = b
                .vertex_positions()
                .iter()
                .map(|p| p.y)
                .fold(f64::INFINITY, f64::min);
            lowest = lowest.min(y);
            if y < d_c + 1e-9 {
                pressed += 1;
            }
        }
        (Ok(s.t_star()), lowest, pressed, d_c)
    };
    let (rep, rep_lowest, _, d_c) = run("repulsion");
    let e = rep.expect_err(
        "with the repulsion the anchored particle is pulled into the wall before t* = 1.2",
    );
    assert!(
        (e.contains("contact") && e.contains("from the wall")) || e.contains("outside the domain"),
        "a typed stop at the wall (the contact's signed distance, or a marker the IBM finds outside the domain, \
         measured at t* 1.089 at y = −0.013): {e} (lowest vertex {rep_lowest})"
    );
    assert!(
        rep_lowest < d_c,
        "before the stop the particle was inside the repulsion range {d_c}: lowest vertex {rep_lowest}"
    );
    let (con, lowest, pressed, _) = run("constraint");
    assert!(
        con.is_ok(),
        "with the constraint the run reaches t* = {t_end}: {con:?}"
    );
    assert!(
        lowest >= d_c - 1e-9,
        "the constraint keeps the outline at the particle–wall range {d_c} lu: lowest vertex {lowest}"
    );
    assert!(
        pressed > 0,
        "the constraint was engaged (the cell presses the particle onto the range): {pressed} steps"
    );
}

/// `ibm.load_method = "reaction_internal"` (the reaction plus the rate of change of the enclosed fluid's momentum,
/// Kempe & Fröhlich 2012) runs at the study's density ratio 1.1, below the bare reaction's limit
/// (`MIN_DENSITY_RATIO_REACTION` = 4), and drags a released rigid particle downstream like the probe loads do
/// (the same physical force measured two ways: displacement ratio within [0.5, 2]).
#[test]
fn reaction_with_internal_momentum_runs_at_the_study_density_ratio() {
    let mut dx = Vec::new();
    for m in [LoadMethod::Probe, LoadMethod::ReactionInternal] {
        let mut c = cfg("[lattice]\nn_h = 16\n[particle]\naspect_ratio = 0.75\n");
        c.scene = capillary_cases::config::SceneKind::ParticleAlone;
        c.cell = None;
        let p = c.particle.as_mut().unwrap();
        p.mechanics = ParticleMechanics::Rigid;
        p.phys_gap = 0.5e-6;
        p.density_ratio = 1.1;
        let a = c.adhesion.as_mut().unwrap();
        a.phys_y_cr = 0.6e-6;
        a.phys_rest_length = 0.5e-6;
        a.sigma_tilde = 1e-9;
        c.ibm.load_method = m;
        let mut s = Scene::build(&c, &BuildOptions::default()).unwrap();
        let x0 = s.sample().particle_center.unwrap()[0];
        for _ in 0..3000 {
            s.step().unwrap_or_else(|e| panic!("{m:?}: {e}"));
        }
        dx.push(s.sample().particle_center.unwrap()[0] - x0);
    }
    println!("displacements over 3000 steps, probe and reaction + internal: {dx:?}");
    assert!(
        dx[0] > 0.0 && dx[1] > 0.0,
        "both methods drag the particle downstream: {dx:?}"
    );
    let ratio = dx[1] / dx[0];
    assert!(
        (0.5..2.0).contains(&ratio),
        "reaction + internal / probe displacement ratio {ratio} outside [0.5, 2] (same force, two estimators): {dx:?}"
    );
}

/// `ibm.probe_integration = "probe_contour"` (written in TOML, as users do) reaches the rigid particle's probe
/// loads: a released particle is dragged downstream under both rules, by a different amount (the contour rule
/// adds the momentum flux and integrates over the longer probe contour: the same physical force estimated two
/// ways, displacement ratio within [0.5, 2]); an unknown rule is refused naming the field.
#[test]
fn probe_integration_rule_reaches_the_rigid_particle_loads() {
    let mut dx = Vec::new();
    for rule in ["element", "probe_contour"] {
        let mut c = cfg(&format!(
            "[lattice]\nn_h = 16\n[particle]\naspect_ratio = 0.75\n[ibm]\nprobe_integration = \"{rule}\"\n"
        ));
        c.scene = capillary_cases::config::SceneKind::ParticleAlone;
        c.cell = None;
        let p = c.particle.as_mut().unwrap();
        p.mechanics = ParticleMechanics::Rigid;
        p.phys_gap = 0.5e-6;
        let a = c.adhesion.as_mut().unwrap();
        a.phys_y_cr = 0.6e-6;
        a.phys_rest_length = 0.5e-6;
        a.sigma_tilde = 1e-9;
        let mut s = Scene::build(&c, &BuildOptions::default()).unwrap();
        let x0 = s.sample().particle_center.unwrap()[0];
        for _ in 0..3000 {
            s.step().unwrap_or_else(|e| panic!("{rule}: {e}"));
        }
        dx.push(s.sample().particle_center.unwrap()[0] - x0);
    }
    println!("displacements over 3000 steps, element and probe-contour rules: {dx:?}");
    assert!(
        dx[0] > 0.0 && dx[1] > 0.0,
        "both rules drag the particle downstream: {dx:?}"
    );
    assert!(
        dx[0] != dx[1],
        "the probe-contour rule did not change the particle's motion: the knob does not reach the loads ({dx:?})"
    );
    let ratio = dx[1] / dx[0];
    assert!(
        (0.5..2.0).contains(&ratio),
        "probe-contour / element displacement ratio {ratio} outside [0.5, 2]: {dx:?}"
    );
    let e = SceneConfig::from_toml_str("[ibm]\nprobe_integration = \"contour\"\n", "<test>")
        .unwrap_err()
        .to_string();
    assert!(e.contains("probe_integration"), "{e}");
}
