//! The study's reported numbers drawn as reference marks, and the titles of figures in words.
//!
//! [`STUDY_VALUES`] is the one table of the study's reported outcomes the figures mark (Coclite, Pascazio,
//! de Tullio & Decuzzi, J. Fluids Struct., arXiv:2210.06043; listed in docs/model.md §9.5 and compared with our
//! runs in docs/reproduction.md). Each entry is keyed by a scene [`Family`]; [`values_for`] picks the entries
//! that apply to a configuration.

use crate::config::{CellShape, ParticleMechanics, ParticleShape, SceneConfig, SceneKind};

/// Where the study's numbers come from (every entry of [`STUDY_VALUES`] carries it).
pub const STUDY_SOURCE: &str = "Coclite, Pascazio, de Tullio & Decuzzi, J. Fluids Struct. (arXiv:2210.06043); \
     docs/model.md §9.5, docs/reproduction.md";

/// Scene family a reported number belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Family {
    /// A circular cell in the channel without a particle (the study's Cell Alone). Its mark is also drawn on
    /// every scene with a circular cell as the Cell Alone baseline.
    CellAlone,
    /// A circular cell over a fixed rectangular particle (σ = ∞, Ca = 0).
    FixedRectangle,
    /// A circular cell over a rigid adhering rectangular particle (σ̃ = 1, Ca = 0).
    RigidRectangle,
    /// A circular cell over a soft adhering rectangular particle.
    SoftRectangle,
    /// A soft rectangular particle on the wall without a cell (the study's Particle Alone).
    SoftParticleAlone,
}

/// Observable a reported number is about.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Observable {
    /// Cell perimeter change `δp = (P − P_0)/P_0` \[–\].
    DeltaP,
    /// Bond fraction `N_L/N_L,0` \[–\].
    BondFraction,
}

/// How a reported number is drawn.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Mark {
    /// A value at one time `t·u_max/H` (a marker at `(t, value)`); detachment is `N_L/N_L,0 = 0` at its time.
    At {
        /// Advective time `t·u_max/H` \[–\].
        t_star: f64,
    },
    /// A level over the whole run (a horizontal line): a maximum or a plateau.
    Level,
}

/// One reported number of the study.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StudyValue {
    /// Scene family.
    pub family: Family,
    /// Particle `h/b` (or `d/b`) it was reported for; `None`: every thickness of the family.
    pub aspect_ratio: Option<f64>,
    /// Observable.
    pub observable: Observable,
    /// How it is drawn.
    pub mark: Mark,
    /// The value \[–\].
    pub value: f64,
    /// Legend text (ASCII subscripts, as every figure label).
    pub label: &'static str,
    /// Where the number is reported.
    pub source: &'static str,
}

/// The study's reported numbers that the figures mark (docs/model.md §9.5; the comparison with our runs is in
/// docs/reproduction.md). The study does not say which cell the particle results were obtained under; they are
/// read as the circular cell's \[assumption\], so they are marked on circular-cell scenes only.
pub const STUDY_VALUES: &[StudyValue] = &[
    StudyValue {
        family: Family::CellAlone,
        aspect_ratio: None,
        observable: Observable::DeltaP,
        mark: Mark::At { t_star: 5.0 },
        value: 0.034,
        label: "study, Cell Alone: δp = 0.034 at t·u_max/H = 5",
        source: STUDY_SOURCE,
    },
    StudyValue {
        family: Family::FixedRectangle,
        aspect_ratio: Some(1.0),
        observable: Observable::DeltaP,
        mark: Mark::Level,
        value: 0.088,
        label: "study, fixed h/b = 1: δp_max = 0.088",
        source: STUDY_SOURCE,
    },
    StudyValue {
        family: Family::SoftRectangle,
        aspect_ratio: None,
        observable: Observable::DeltaP,
        mark: Mark::Level,
        value: 0.062,
        label: "study, soft particles: δp_max = 0.062",
        source: STUDY_SOURCE,
    },
    StudyValue {
        family: Family::RigidRectangle,
        aspect_ratio: None,
        observable: Observable::BondFraction,
        mark: Mark::At { t_star: 2.0 },
        value: 0.0,
        label: "study, rigid adhering: N_L → 0 by t·u_max/H ≈ 2",
        source: STUDY_SOURCE,
    },
    StudyValue {
        family: Family::RigidRectangle,
        aspect_ratio: Some(0.25),
        observable: Observable::BondFraction,
        mark: Mark::Level,
        value: 0.25,
        label: "study, rigid h/b = 0.25: rebinding peaks 0.25",
        source: STUDY_SOURCE,
    },
    StudyValue {
        family: Family::RigidRectangle,
        aspect_ratio: Some(0.5),
        observable: Observable::BondFraction,
        mark: Mark::Level,
        value: 0.5,
        label: "study, rigid h/b = 0.5: rebinding peaks 0.5",
        source: STUDY_SOURCE,
    },
    StudyValue {
        family: Family::SoftRectangle,
        aspect_ratio: Some(0.5),
        observable: Observable::BondFraction,
        mark: Mark::At { t_star: 3.4 },
        value: 0.0,
        label: "study, soft h/b = 0.5: detached at t·u_max/H = 3.4",
        source: STUDY_SOURCE,
    },
    StudyValue {
        family: Family::SoftRectangle,
        aspect_ratio: Some(0.75),
        observable: Observable::BondFraction,
        mark: Mark::At { t_star: 2.18 },
        value: 0.0,
        label: "study, soft h/b = 0.75: detached at t·u_max/H = 2.18",
        source: STUDY_SOURCE,
    },
    StudyValue {
        family: Family::SoftRectangle,
        aspect_ratio: Some(1.0),
        observable: Observable::BondFraction,
        mark: Mark::At { t_star: 2.18 },
        value: 0.0,
        label: "study, soft h/b = 1: detached at t·u_max/H = 2.18",
        source: STUDY_SOURCE,
    },
    StudyValue {
        family: Family::SoftParticleAlone,
        aspect_ratio: Some(0.75),
        observable: Observable::BondFraction,
        mark: Mark::Level,
        value: 0.41,
        label: "study, Particle Alone soft h/b = 0.75: N_L plateau 0.41",
        source: STUDY_SOURCE,
    },
];

/// Families a configuration belongs to (several: a circular cell over a particle is also compared with the
/// Cell Alone mark).
pub fn families(cfg: &SceneConfig) -> Vec<Family> {
    let circular_cell = cfg
        .cell
        .as_ref()
        .is_some_and(|c| c.shape == CellShape::Circular);
    let mut out = Vec::new();
    if circular_cell
        && matches!(
            cfg.scene,
            SceneKind::CellAlone | SceneKind::CellOverParticle
        )
    {
        out.push(Family::CellAlone);
    }
    if let Some(p) = &cfg.particle
        && p.shape == ParticleShape::Rectangle
    {
        match (cfg.scene, p.mechanics) {
            (SceneKind::CellOverParticle, m) if circular_cell => out.push(match m {
                ParticleMechanics::Fixed => Family::FixedRectangle,
                ParticleMechanics::Rigid => Family::RigidRectangle,
                ParticleMechanics::Soft => Family::SoftRectangle,
            }),
            (SceneKind::ParticleAlone, ParticleMechanics::Soft) => {
                out.push(Family::SoftParticleAlone)
            }
            _ => {}
        }
    }
    out
}

/// Whether two particle thicknesses are the same reported case (to 10⁻⁹).
fn same_ratio(a: f64, b: f64) -> bool {
    (a - b).abs() < 1e-9
}

/// The entries of [`STUDY_VALUES`] that apply to `cfg` (its families, and its particle thickness where the entry
/// names one).
pub fn values_for(cfg: &SceneConfig) -> Vec<&'static StudyValue> {
    let fams = families(cfg);
    let ar = cfg.particle.as_ref().map(|p| p.aspect_ratio);
    STUDY_VALUES
        .iter()
        .filter(|v| fams.contains(&v.family))
        .filter(|v| match (v.aspect_ratio, ar) {
            (None, _) => true,
            (Some(a), Some(b)) => same_ratio(a, b),
            (Some(_), None) => false,
        })
        .collect()
}

/// A number in short form: up to three decimals, trailing zeros dropped (`0.25`, `0.5`, `1`).
pub fn short_number(x: f64) -> String {
    let s = format!("{x:.3}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s.is_empty() || s == "-" {
        "0".into()
    } else {
        s.into()
    }
}

/// Cell shape in words (`"circular"`, …).
pub fn cell_words(s: CellShape) -> &'static str {
    match s {
        CellShape::Circular => "circular",
        CellShape::Biconcave => "biconcave",
        CellShape::Bullet => "bullet-shaped",
        CellShape::Parachute => "parachute-shaped",
    }
}

/// Particle mechanics in words.
pub fn mechanics_words(m: ParticleMechanics) -> &'static str {
    match m {
        ParticleMechanics::Fixed => "fixed",
        ParticleMechanics::Rigid => "rigid",
        ParticleMechanics::Soft => "soft",
    }
}

/// `h/b = 0.25` for a rectangle, `d/b = 0.25` for a circle.
pub fn thickness_words(shape: ParticleShape, aspect_ratio: f64) -> String {
    match shape {
        ParticleShape::Rectangle => format!("h/b = {}", short_number(aspect_ratio)),
        ParticleShape::Circle => format!("d/b = {}", short_number(aspect_ratio)),
    }
}

fn capitalise(s: &str) -> String {
    let mut c = s.chars();
    c.next()
        .map_or_else(String::new, |f| f.to_uppercase().chain(c).collect())
}

/// A human title of the scene, from its configuration: e.g. "Circular cell over a soft rectangular particle,
/// h/b = 0.25", "Circular cell alone", "Soft rectangular particle alone, h/b = 0.75".
pub fn scene_title(cfg: &SceneConfig) -> String {
    let particle = cfg.particle.as_ref().map(|p| {
        let shape = match p.shape {
            ParticleShape::Rectangle => "rectangular",
            ParticleShape::Circle => "circular",
        };
        (
            format!("{} {shape} particle", mechanics_words(p.mechanics)),
            thickness_words(p.shape, p.aspect_ratio),
        )
    });
    let cell = cfg
        .cell
        .as_ref()
        .map(|c| format!("{} cell", cell_words(c.shape)));
    match (cfg.scene, cell, particle) {
        (SceneKind::CellOverParticle, Some(c), Some((p, t))) => {
            let article = if p.starts_with(['a', 'e', 'i', 'o', 'u']) {
                "an"
            } else {
                "a"
            };
            format!("{} over {article} {p}, {t}", capitalise(&c))
        }
        (SceneKind::CellAlone, Some(c), _) => format!("{} alone", capitalise(&c)),
        (SceneKind::ParticleAlone, _, Some((p, t))) => format!("{} alone, {t}", capitalise(&p)),
        _ => "Poiseuille flow in the channel, no bodies".into(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scene(name: &str) -> SceneConfig {
        crate::scenes::find(name).unwrap().config().unwrap()
    }

    #[test]
    fn titles_are_words_from_the_configuration() {
        assert_eq!(
            scene_title(&scene("cell_over_soft_particle")),
            "Circular cell over a soft rectangular particle, h/b = 0.25"
        );
        assert_eq!(scene_title(&scene("cell_alone")), "Circular cell alone");
        let mut c = scene("cell_over_adhering_particle");
        c.particle.as_mut().unwrap().shape = ParticleShape::Circle;
        c.particle.as_mut().unwrap().aspect_ratio = 1.0;
        c.cell.as_mut().unwrap().shape = CellShape::Parachute;
        assert!(
            scene_title(&c)
                .starts_with("Parachute-shaped cell over a rigid circular particle, d/b = 1"),
            "{}",
            scene_title(&c)
        );
    }

    #[test]
    fn the_study_marks_follow_the_scene_family() {
        // docs/model.md §9.5: Cell Alone δp → 0.034 (docs/reproduction.md: at t·u_max/H = 5)
        let ca = values_for(&scene("cell_alone"));
        assert_eq!(ca.len(), 1);
        assert_eq!((ca[0].value, ca[0].mark), (0.034, Mark::At { t_star: 5.0 }));
        // the default scene: Cell Alone baseline mark and the soft particles' δp_max = 0.062
        let soft = values_for(&scene("cell_over_soft_particle"));
        let v: Vec<f64> = soft.iter().map(|v| v.value).collect();
        assert_eq!(v, vec![0.034, 0.062]);
        // fixed h/b = 1: δp_max = 0.088; not at h/b = 0.25
        let mut f = scene("cell_over_adhering_particle");
        f.particle.as_mut().unwrap().mechanics = ParticleMechanics::Fixed;
        assert!(!values_for(&f).iter().any(|v| v.value == 0.088));
        f.particle.as_mut().unwrap().aspect_ratio = 1.0;
        assert!(values_for(&f).iter().any(|v| v.value == 0.088));
        // a biconcave cell gets no circular-cell mark
        let mut b = scene("cell_over_soft_particle");
        b.cell.as_mut().unwrap().shape = CellShape::Biconcave;
        assert!(values_for(&b).is_empty());
        assert!(STUDY_VALUES.iter().all(|v| v.source == STUDY_SOURCE));
    }
}
