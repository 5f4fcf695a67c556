//! The problem, built once from a scene: the energy terms the scene
//! switches on (an absent `[gravity]` or `[surface]` adds no term at all),
//! the volume constraint, the membrane laws, and the derived numbers every
//! later stage reads (the solver never goes back to the scene).

use elastocap_model::scene::strain_term_name;
use elastocap_model::{Law, Material, MembraneLaw, Pin, Scene};

use crate::assembly::{Assembly, HessianPattern, Order};
use crate::energy::rigid_plane::FLAT_PLANE;
use crate::energy::{
    DropSurface, EnergyTerm, FlatPlane, Gravity, HyperelasticStrain, I2Strain, MembraneSurface,
    MidpointGravity, MidpointVolume, SubstrateSurface, Volume,
};
use crate::mesh::{Mesh, Part};

/// The membrane of a problem: its laws and surface energies.
#[derive(Debug, Clone, PartialEq)]
pub struct MembraneModel {
    /// the dry membrane's law (W per pre-stretched area)
    pub law: Law,
    /// the wet membrane's law (the dry one unless the wet part is swollen)
    pub wet_law: Law,
    /// wet over dry shear modulus
    pub wet_ratio: f64,
    /// T0^m = T0 - 2 gamma_sv
    pub t0m: f64,
    /// the pre-stretch from the unstretched state, when known
    pub lambda0: Option<f64>,
    /// one equibiaxial law on both sides: the mechanical tension is uniform
    /// (2.12), (5.13), and (3.15) holds
    pub uniform: bool,
}

impl MembraneModel {
    /// The law of the elements of `part`.
    pub fn law_of(&self, part: Part) -> &Law {
        if part == Part::Wet {
            &self.wet_law
        } else {
            &self.law
        }
    }
}

/// H_T without the constraint term, the constraint V(x) = V0, and the
/// scene's derived data.
#[derive(Debug)]
pub struct Problem {
    scene: Scene,
    /// j = +1 sessile, -1 pendent
    pub j: f64,
    pub(crate) terms: Vec<Box<dyn EnergyTerm>>,
    /// the liquid's volume: the polyline's exact integral on a membrane,
    /// the midpoint rule on a rigid substrate (`energy/axis_consistent_liquid.rs`)
    pub(crate) volume: Box<dyn EnergyTerm>,
    /// the drop volume V0 / r0^3 the constraint holds (eq. 5.2)
    pub target_volume: f64,
    /// the membrane (`None` on a rigid substrate)
    pub membrane: Option<MembraneModel>,
    /// omega^2 (0 without gravity)
    pub omega2: f64,
    /// the wet membrane's surface energy gamma_sl + gamma_sv, by the
    /// liquid-air tension (eq. 5.1; 0 without surface energies)
    pub gamma_wet: f64,
    /// the dry membrane's surface energy 2 gamma_sv, by the liquid-air
    /// tension (eq. 5.1; 0 without surface energies)
    pub gamma_dry: f64,
    /// the default cap angle of the initial guess: the Young angle, 90 deg
    /// without surface energies (radians)
    pub default_angle: f64,
    /// a pinned contact line (`[contact] pinned = true`): the coordinate it
    /// holds, A on a membrane, a on a rigid plane (`pinning.rs`)
    pub pin: Option<f64>,
}

impl Problem {
    /// The problem of `scene`. Every material of the scene format is
    /// matched here: a new one cannot be silently solved as another.
    pub fn new(scene: &Scene) -> Problem {
        let j = scene.j();
        let mut terms: Vec<Box<dyn EnergyTerm>> = vec![Box::new(DropSurface)];
        let membrane = scene.membrane().map(|m| {
            let (law, wet_law) = (m.law(), m.wet_law());
            let t0m = m.mechanical_pretension();
            let name = strain_term_name(m.material(), m.swollen());
            match m.material() {
                // one I2 law on both sides: the exact hoop integral (`hoop.rs`)
                Material::I2 { .. } if !m.swollen() => terms.push(Box::new(I2Strain { t0m })),
                // two laws (a swollen wet part) or T_s != T_phi: quadrature
                // with num-dual derivatives (`hyperelastic.rs`)
                Material::I2 { .. }
                | Material::MooneyRivlin { .. }
                | Material::NeoHookean { .. } => terms.push(Box::new(HyperelasticStrain {
                    wet: wet_law,
                    dry: law,
                    name,
                })),
            }
            if scene.surface().is_some() {
                terms.push(Box::new(MembraneSurface {
                    gamma_wet: scene.gamma_wet(),
                    gamma_dry: scene.gamma_dry(),
                }));
            }
            MembraneModel {
                law,
                wet_law,
                wet_ratio: m.wet_alpha0_ratio(),
                t0m,
                lambda0: m.pre_stretch(),
                uniform: law.equibiaxial() && !m.swollen(),
            }
        });
        let rigid = membrane.is_none();
        if rigid {
            // a rigid substrate: the wetted disc's energy, and the plane's
            // nodes held flat (`energy/rigid_plane.rs`)
            if scene.surface().is_some() {
                terms.push(Box::new(SubstrateSurface {
                    gamma_diff: scene.gamma_sl() - scene.gamma_sv(),
                }));
            }
            terms.push(Box::new(FlatPlane));
        }
        // the liquid's integrals: by the midpoint rule on a rigid substrate,
        // whose discrete cap balance has no h^2 / r error at the axis
        // (`energy/axis_consistent_liquid.rs`)
        if let Some(omega2) = scene.omega2() {
            if rigid {
                terms.push(Box::new(MidpointGravity { omega2, j }));
            } else {
                terms.push(Box::new(Gravity { omega2, j }));
            }
        }
        let volume: Box<dyn EnergyTerm> = if rigid {
            Box::new(MidpointVolume { j })
        } else {
            Box::new(Volume { j })
        };
        let default_angle = scene
            .surface()
            .map_or(std::f64::consts::FRAC_PI_2, |s| s.young_angle());
        Problem {
            scene: scene.clone(),
            j,
            terms,
            volume,
            target_volume: scene.volume(),
            membrane,
            omega2: scene.gravity(),
            gamma_wet: scene.gamma_wet(),
            gamma_dry: scene.gamma_dry(),
            default_angle,
            pin: match scene.pin() {
                Some(Pin::Reference(a) | Pin::Radius(a)) => Some(a),
                // a needle's rim has no FE mesh yet (`Request::validate` refuses it)
                Some(Pin::Rim) | None => None,
            },
        }
    }

    /// The scene this problem was built from.
    pub fn scene(&self) -> &Scene {
        &self.scene
    }

    /// The membrane; panics on a rigid substrate (for membrane-only stages).
    pub fn membrane(&self) -> &MembraneModel {
        self.membrane
            .as_ref()
            .expect("a membrane scene (the caller checked the support)")
    }

    /// Names of the assembled terms, the volume constraint last.
    pub fn effects(&self) -> Vec<String> {
        // (the rigid plane's node holder is no physical effect)
        let mut e: Vec<String> = self
            .terms
            .iter()
            .map(|t| t.name())
            .filter(|n| *n != FLAT_PLANE)
            .map(str::to_string)
            .collect();
        e.push("volume_constraint".to_string());
        e
    }

    /// The energy terms.
    pub fn terms(&self) -> &[Box<dyn EnergyTerm>] {
        &self.terms
    }

    /// The volume of the constraint (5.2), as a term.
    pub fn volume_term(&self) -> &dyn EnergyTerm {
        self.volume.as_ref()
    }

    /// E (all energy terms) at u.
    pub fn energy(
        &self,
        mesh: &Mesh,
        u: &[f64],
        pattern: &HessianPattern,
        order: Order,
    ) -> Assembly {
        let mut a = Assembly::new(pattern, order);
        for t in &self.terms {
            t.add_to(mesh, u, pattern, &mut a);
        }
        a
    }

    /// V at u.
    pub fn liquid_volume(
        &self,
        mesh: &Mesh,
        u: &[f64],
        pattern: &HessianPattern,
        order: Order,
    ) -> Assembly {
        let mut a = Assembly::new(pattern, order);
        self.volume.add_to(mesh, u, pattern, &mut a);
        a
    }
}

impl std::fmt::Debug for dyn EnergyTerm {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}
