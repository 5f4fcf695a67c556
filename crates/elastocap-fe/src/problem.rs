//! The problem, built once from a scene: the energy terms the scene
//! switches on (an absent `[gravity]` or `[surface]` adds no term at all),
//! the volume constraint, the membrane law, and the derived numbers every
//! later stage reads (the solver never goes back to the scene).

use elastocap_model::{Law, Material, Scene};

use crate::assembly::{Assembly, HessianPattern, Order};
use crate::energy::{DropSurface, EnergyTerm, Gravity, I2Strain, MembraneSurface, Volume};
use crate::mesh::Mesh;

/// H_T without the constraint term, the constraint V(x) = V0, and the
/// scene's derived data.
#[derive(Debug)]
pub struct Problem {
    scene: Scene,
    /// j = +1 sessile, -1 pendent
    pub j: f64,
    pub(crate) terms: Vec<Box<dyn EnergyTerm>>,
    pub(crate) volume: Volume,
    pub target_volume: f64,
    /// the membrane law (tensions at the triple point, the report)
    pub law: Law,
    /// omega^2 (0 without gravity)
    pub omega2: f64,
    /// T0^m = T0 - 2 gamma_sv
    pub t0m: f64,
    /// gamma_sl + gamma_sv and 2 gamma_sv (0 without surface energies)
    pub gamma_wet: f64,
    pub gamma_dry: f64,
    /// the default cap angle of the initial guess: the Young angle, 90 deg
    /// without surface energies (radians)
    pub default_angle: f64,
}

impl Problem {
    /// The problem of `scene`. Every material of the scene format is
    /// matched here: a new one cannot be silently solved as another.
    pub fn new(scene: &Scene) -> Problem {
        let j = scene.j();
        let t0m = scene.mechanical_pretension();
        let law = scene.material().law(t0m);
        let mut terms: Vec<Box<dyn EnergyTerm>> = vec![Box::new(DropSurface)];
        match scene.material() {
            Material::I2 { .. } => terms.push(Box::new(I2Strain { t0m })),
        }
        if scene.surface().is_some() {
            terms.push(Box::new(MembraneSurface {
                gamma_wet: scene.gamma_wet(),
                gamma_dry: scene.gamma_dry(),
            }));
        }
        if let Some(omega2) = scene.omega2() {
            terms.push(Box::new(Gravity { omega2, j }));
        }
        let default_angle = scene
            .surface()
            .map_or(std::f64::consts::FRAC_PI_2, |s| s.young_angle());
        Problem {
            scene: scene.clone(),
            j,
            terms,
            volume: Volume { j },
            target_volume: scene.volume(),
            law,
            omega2: scene.gravity(),
            t0m,
            gamma_wet: scene.gamma_wet(),
            gamma_dry: scene.gamma_dry(),
            default_angle,
        }
    }

    /// The scene this problem was built from.
    pub fn scene(&self) -> &Scene {
        &self.scene
    }

    /// Names of the assembled terms, the volume constraint last.
    pub fn effects(&self) -> Vec<String> {
        let mut e: Vec<String> = self.terms.iter().map(|t| t.name().to_string()).collect();
        e.push("volume_constraint".to_string());
        e
    }

    /// The energy terms.
    pub fn terms(&self) -> &[Box<dyn EnergyTerm>] {
        &self.terms
    }

    /// The volume of the constraint (5.2), as a term.
    pub fn volume_term(&self) -> &Volume {
        &self.volume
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
