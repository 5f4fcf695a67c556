//! Membrane surface energies per current area (fourth and fifth integrals of
//! (5.1)): gamma_sl + gamma_sv on the wet part, 2 gamma_sv on the dry part.

use num_dual::DualNum;

use super::{frustum_area, frustum_area_jet, Density, GeoJet};
use crate::assembly::Order;
use crate::mesh::{Element, Geometry, Part};

#[derive(Debug, Clone, Copy)]
/// The membrane's surface energy per current area (fourth and fifth
/// integrals of (5.1)), the tensions by the liquid-air tension.
pub struct MembraneSurface {
    /// gamma_sl + gamma_sv
    pub gamma_wet: f64,
    /// 2 gamma_sv
    pub gamma_dry: f64,
}

impl MembraneSurface {
    fn gamma(&self, part: Part) -> f64 {
        if part == Part::Wet {
            self.gamma_wet
        } else {
            self.gamma_dry
        }
    }
}

impl Density for MembraneSurface {
    const NAME: &'static str = "membrane_surface";
    fn applies(&self, part: Part) -> bool {
        matches!(part, Part::Wet | Part::Dry)
    }
    fn element<D: DualNum<Primitive = f64> + Copy>(&self, e: &Element, g: &Geometry<D>) -> D {
        frustum_area(g) * self.gamma(e.part)
    }
    fn geometric(&self, e: &Element, g: &Geometry<f64>, order: Order) -> Option<GeoJet> {
        let mut q = frustum_area_jet(g, order);
        q.scale(self.gamma(e.part));
        Some(q)
    }
}
