//! Liquid–air surface energy of the drop, 1 per current area (first integral of (5.1)).

use num_dual::DualNum;

use super::{frustum_area, frustum_area_jet, Density, GeoJet};
use crate::assembly::Order;
use crate::mesh::{Element, Geometry, Part};

/// gamma = 1 times the drop's area: sum of frustum areas pi (r_a + r_b) L.
#[derive(Debug, Clone, Copy, Default)]
pub struct DropSurface;

impl Density for DropSurface {
    const NAME: &'static str = "drop_surface";
    fn applies(&self, part: Part) -> bool {
        part == Part::Drop
    }
    fn element<D: DualNum<Primitive = f64> + Copy>(&self, _e: &Element, g: &Geometry<D>) -> D {
        frustum_area(g)
    }
    fn geometric(&self, _e: &Element, g: &Geometry<f64>, order: Order) -> Option<GeoJet> {
        Some(frustum_area_jet(g, order))
    }
}
