//! The problem data: which energy terms a scene switches on, and the volume
//! constraint. Only the effects a scene names are assembled (an absent
//! `[gravity]` or `[surface]` adds no term at all).

use elastocap_model::Scene;

use crate::assembly::{Assembly, HessianPattern, Order};
use crate::energy::{DropSurface, EnergyTerm, Gravity, I2Strain, MembraneSurface, Volume};
use crate::mesh::Mesh;

/// H_T without the constraint term, and the constraint V(x) = V0.
pub struct Problem {
    pub scene: Scene,
    /// j = +1 sessile, -1 pendent
    pub j: f64,
    pub terms: Vec<Box<dyn EnergyTerm>>,
    pub volume: Volume,
    pub target_volume: f64,
}

impl Problem {
    pub fn new(scene: &Scene) -> Problem {
        let j = scene.kind.j();
        let mut terms: Vec<Box<dyn EnergyTerm>> = vec![
            Box::new(DropSurface),
            Box::new(I2Strain {
                t0m: scene.mechanical_pretension(),
            }),
        ];
        if scene.surface.is_some() {
            terms.push(Box::new(MembraneSurface {
                gamma_wet: scene.gamma_wet(),
                gamma_dry: scene.gamma_dry(),
            }));
        }
        if let Some(omega2) = scene.omega2 {
            terms.push(Box::new(Gravity { omega2, j }));
        }
        Problem {
            scene: scene.clone(),
            j,
            terms,
            volume: Volume { j },
            target_volume: scene.volume,
        }
    }

    /// Names of the assembled terms.
    pub fn effects(&self) -> Vec<String> {
        let mut e: Vec<String> = self.terms.iter().map(|t| t.name().to_string()).collect();
        e.push("volume_constraint".to_string());
        e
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
