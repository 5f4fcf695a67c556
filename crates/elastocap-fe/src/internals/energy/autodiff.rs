//! The num-dual path of a term, whatever closed forms it has.

use num_dual::DualNum;

use super::Density;
use crate::mesh::{Element, Geometry, Part};

/// `T` with [`Density::geometric`] hidden, so that every element's
/// derivatives come from num-dual on [`Density::element`]: the reference
/// for the closed forms (tests, timings).
#[derive(Debug, Clone, Copy)]
pub struct AutoDiff<T>(pub T);

impl<T: Density> Density for AutoDiff<T> {
    const NAME: &'static str = T::NAME;
    fn label(&self) -> &'static str {
        self.0.label()
    }
    fn applies(&self, part: Part) -> bool {
        self.0.applies(part)
    }
    fn element<D: DualNum<Primitive = f64> + Copy>(&self, e: &Element, g: &Geometry<D>) -> D {
        self.0.element(e, g)
    }
}
