//! The discretization: which unknowns exist, and where every node is as an
//! affine function of them.
//!
//! Unknowns (docs/theory.md §3):
//! - drop meridian, nodes 0 (apex, on the axis) .. n_drop (triple point):
//!   for each interior node i one normal offset h_i from a guide polyline P
//!   (equal arc length), the guide being dragged affinely with the triple
//!   point: x_i = P_i + w_i (x_T - P_N) + h_i n_i. One unknown per node: no
//!   node can slide along the curve, so the Hessian has no zero-energy
//!   tangential mode. The apex is not free: it is the vertex of the
//!   parabola z = c0 + c2 r^2 through nodes 1 and 2, so the meridian meets
//!   the axis horizontally by construction (no spike or dimple mode).
//! - the triple point x_T = (r_T, z_T), shared by drop, wet and dry membrane;
//! - wet membrane nodes 0 (centre, r = 0) .. n_wet (triple point): z_c,
//!   and for each interior node i a normal offset h_i from a guide
//!   polyline (dragged with the triple point as the drop's is) and its
//!   reference radius R_i: the node's place on the curve and its material
//!   label are separate unknowns (arbitrary Lagrangian-Eulerian). The
//!   surface energies (per current area) see only the geometry, the
//!   strain energy fixes the labels; re-guiding puts the nodes back at the
//!   material points R = A xi_i of the mesh family;
//! - dry membrane nodes 0 (triple point) .. n_dry (clamp, fixed at (1, 0),
//!   R = 1): (h_j, R_j), the family's labels R = A + (1 - A) xi_j;
//! - A, the reference radius of the contact circle: a free unknown, so
//!   stretch continuity (5.12) emerges from dH/dA = 0.

/// Which curve an element belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Part {
    /// the drop's meridian, apex to triple point
    Drop,
    /// the wet membrane, under the drop: centre to triple point
    Wet,
    /// the dry membrane, triple point to clamp
    Dry,
    /// a rigid substrate (`[substrate] rigid = true`): the wetted disc, axis
    /// to triple point, in place of the wet membrane
    Plane,
    /// a rigid substrate: the bare plane, triple point to r = 1, in place
    /// of the dry membrane
    Bare,
}

/// Element counts of the three curves.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Layout {
    /// elements of the drop's meridian
    pub n_drop: usize,
    /// elements of the wet membrane (or of the wetted disc on a rigid substrate)
    pub n_wet: usize,
    /// elements of the dry membrane (or of the bare plane on a rigid substrate)
    pub n_dry: usize,
    /// a rigid substrate: the triple point stays on z = 0 (z_T is no drop
    /// unknown) and the membrane's unknowns only describe the flat plane
    /// (`energy/rigid_plane.rs`)
    pub rigid: bool,
}

/// Slot that an element does not use.
pub const NONE: usize = usize::MAX;
/// Unknowns an element depends on, at most (an interior membrane element:
/// two offsets, two reference radii and the triple point's r, z).
pub const LOCAL: usize = 6;

impl Layout {
    /// Split a total element count over drop : wet : dry as 0.4 : 0.3 : 0.3.
    pub fn from_total(elements: usize) -> Layout {
        Layout::split(elements, 0.4)
    }

    /// A quarter of the elements to the dry membrane (graded towards the
    /// triple point), `drop_share` to the drop, the rest to the wet membrane.
    /// Counts are rounded to multiples of 4 where the total allows, so that
    /// the two coarser levels of the nested iteration halve every part
    /// exactly (the error estimate compares meshes of h and 2h).
    pub fn split(elements: usize, drop_share: f64) -> Layout {
        let drop_share = drop_share.clamp(0.2, 0.6);
        let q = if elements >= 96 { 4.0 } else { 1.0 };
        let round = |x: f64| ((x / q).round() * q) as usize;
        let n_drop = round(drop_share * elements as f64).max(8);
        let n_wet = round((0.75 - drop_share) * elements as f64).max(8);
        let n_dry = elements.saturating_sub(n_drop + n_wet).max(8);
        Layout {
            n_drop,
            n_wet,
            n_dry,
            rigid: false,
        }
    }

    /// The same layout on a rigid substrate (`rigid`) or on a membrane. On
    /// a rigid substrate the plane's elements carry no physics: the wetted
    /// disc and the bare plane get [`Layout::rigid_plane_elements`] each
    /// and the drop all the rest, rounded down to a multiple of 4 from 96
    /// elements on (the rounding's remainder goes to the bare plane), so
    /// that the two coarser levels of the error estimate halve every part,
    /// and so the total, exactly.
    pub fn on_rigid(self, rigid: bool) -> Layout {
        if !rigid {
            return Layout { rigid, ..self };
        }
        let elements = self.elements();
        let plane = Layout::rigid_plane_elements(elements);
        // the drop halves as often as the plane does
        let q = plane;
        let n_drop = (elements.saturating_sub(2 * plane) / q * q).max(8);
        Layout {
            n_drop,
            n_wet: plane,
            n_dry: elements.saturating_sub(n_drop + plane).max(plane),
            rigid,
        }
    }

    /// Elements of each part of a rigid plane at `elements` in all: 4 from
    /// 96 elements on (halved exactly twice: 4, 2, 1), 2 from 48 (once), 1
    /// below.
    pub fn rigid_plane_elements(elements: usize) -> usize {
        match elements {
            96.. => 4,
            48..96 => 2,
            _ => 1,
        }
    }

    /// Whether this layout may be a coarser level of a nested iteration or
    /// an error estimate: at least the scene's smallest element count on a
    /// membrane; on a rigid substrate a drop of at least 8 elements (the
    /// plane's few carry no physics).
    pub fn is_level(&self) -> bool {
        if self.rigid {
            self.n_drop >= 8
        } else {
            self.elements() >= elastocap_model::scene::MIN_ELEMENTS
        }
    }

    /// The layout with half the elements in every part (rounded up; at
    /// least 8 per part on a membrane, 1 per part of a rigid plane).
    pub fn halved(&self) -> Layout {
        let h = |n: usize| n.div_ceil(2).max(8);
        let plane = |n: usize| if self.rigid { n.div_ceil(2) } else { h(n) };
        Layout {
            n_drop: h(self.n_drop),
            n_wet: plane(self.n_wet),
            n_dry: plane(self.n_dry),
            rigid: self.rigid,
        }
    }
    /// The total element count, drop, wet and dry.
    pub fn elements(&self) -> usize {
        self.n_drop + self.n_wet + self.n_dry
    }
    /// Normal offset of interior drop node i (1 <= i < n_drop).
    pub fn h(&self, i: usize) -> usize {
        debug_assert!(i >= 1 && i < self.n_drop);
        i - 1
    }
    /// Unknowns in order: the drop's offsets, the wet centre's z, the wet
    /// and the dry nodes' (offset, label) pairs, then the triple point's r
    /// and z and A last: the three couple to every node their guides drag
    /// (or, A, to every membrane element's label), so that eliminating the
    /// chains in this order creates no fill (`linear.rs`).
    pub fn z_centre(&self) -> usize {
        self.n_drop - 1
    }
    /// Normal offset of interior wet node i (1 <= i < n_wet).
    pub fn wet_h(&self, i: usize) -> usize {
        debug_assert!(i >= 1 && i < self.n_wet);
        self.n_drop + 2 * (i - 1)
    }
    /// Reference radius R_i of interior wet node i (1 <= i < n_wet).
    pub fn wet_ref(&self, i: usize) -> usize {
        self.wet_h(i) + 1
    }
    /// Normal offset of interior dry node j (1 <= j < n_dry).
    pub fn dry_h(&self, j: usize) -> usize {
        debug_assert!(j >= 1 && j < self.n_dry);
        self.n_drop + 2 * (self.n_wet - 1) + 2 * (j - 1)
    }
    /// Reference radius R_j of interior dry node j (1 <= j < n_dry).
    pub fn dry_ref(&self, j: usize) -> usize {
        self.dry_h(j) + 1
    }
    /// The unknown r_T, the triple point's r (the contact radius a).
    pub fn r_t(&self) -> usize {
        self.n_drop + 2 * (self.n_wet - 1) + 2 * (self.n_dry - 1)
    }
    /// The unknown z_T, the triple point's z.
    pub fn z_t(&self) -> usize {
        self.r_t() + 1
    }
    /// The unknown A, the contact circle's reference radius (the last unknown).
    pub fn contact_reference(&self) -> usize {
        self.r_t() + 2
    }
    /// The unknown a pinned contact line holds: A on a membrane, the
    /// contact radius a = r_T on a rigid plane (where A only follows r_T).
    pub fn pinned_unknown(&self) -> usize {
        if self.rigid {
            self.r_t()
        } else {
            self.contact_reference()
        }
    }
    /// Number of primal unknowns (the multiplier p is kept apart).
    pub fn n_unknowns(&self) -> usize {
        self.contact_reference() + 1
    }
}

/// A node position as an affine function of at most four unknowns.
#[derive(Debug, Clone, Copy)]
pub struct NodeMap {
    /// the node's (r, z) where every unknown is zero (by r0)
    pub base: [f64; 2],
    /// up to four (unknown, d(r, z)/d unknown) terms; unused ones have the unknown `NONE`
    pub terms: [(usize, [f64; 2]); 4],
}

impl NodeMap {
    fn fixed(base: [f64; 2]) -> NodeMap {
        NodeMap {
            base,
            terms: [(NONE, [0.0; 2]); 4],
        }
    }
    fn free(r: usize, z: usize) -> NodeMap {
        let mut m = NodeMap::fixed([0.0; 2]);
        m.terms[0] = (r, [1.0, 0.0]);
        m.terms[1] = (z, [0.0, 1.0]);
        m
    }
    /// The node's (r, z) at the unknowns `u` (by r0).
    pub fn eval(&self, u: &[f64]) -> [f64; 2] {
        let mut x = self.base;
        for &(k, c) in &self.terms {
            if k != NONE {
                x[0] += c[0] * u[k];
                x[1] += c[1] * u[k];
            }
        }
        x
    }

    /// The node of a guide: guide node i at offset `h` along its normal,
    /// the guide moved by `drag` times the triple point's displacement from
    /// the guide's node `at_tp` (`z_t` NONE: on a rigid plane, r only).
    fn on_guide(
        g: &Guide,
        i: usize,
        h: usize,
        drag: f64,
        at_tp: usize,
        r_t: usize,
        z_t: usize,
    ) -> NodeMap {
        let (pt, pi) = (g.p[at_tp], g.p[i]);
        let ptz = if z_t == NONE { 0.0 } else { pt[1] };
        NodeMap {
            base: [pi[0] - drag * pt[0], pi[1] - drag * ptz],
            terms: [
                (h, g.normal[i]),
                (r_t, [drag, 0.0]),
                (z_t, [0.0, drag]),
                (NONE, [0.0; 2]),
            ],
        }
    }
}

/// A node's reference radius R as an affine function of at most one
/// unknown: `base + coef u[dof]`.
#[derive(Debug, Clone, Copy)]
pub struct RefMap {
    /// R where the unknown is zero (by r0)
    pub base: f64,
    /// the unknown R depends on, or `NONE` for a fixed R
    pub dof: usize,
    /// dR / d unknown
    pub coef: f64,
}

impl RefMap {
    fn fixed(r: f64) -> RefMap {
        RefMap {
            base: r,
            dof: NONE,
            coef: 0.0,
        }
    }
    fn free(dof: usize) -> RefMap {
        RefMap {
            base: 0.0,
            dof,
            coef: 1.0,
        }
    }
    /// R at the unknowns `u` (by r0).
    pub fn eval(&self, u: &[f64]) -> f64 {
        if self.dof == NONE {
            self.base
        } else {
            self.base + self.coef * u[self.dof]
        }
    }
}

/// A guide polyline (the drop's, the wet or the dry membrane's): node i
/// sits at offset h_i along normal n_i of the guide, dragged with the
/// triple point.
#[derive(Debug, Clone)]
pub struct Guide {
    /// the guide's nodes P_i, (r, z) by r0
    pub p: Vec<[f64; 2]>,
    /// the unit normal n_i at each guide node, along which the offset h_i moves the node
    pub normal: Vec<[f64; 2]>,
    /// arc-length fraction of each guide node
    pub w: Vec<f64>,
}

impl Guide {
    /// Guide through `nodes` resampled to equal arc length along the polyline.
    pub fn equal_arc_length(nodes: &[[f64; 2]], n: usize) -> Guide {
        let mut s = vec![0.0; nodes.len()];
        for i in 1..nodes.len() {
            s[i] = s[i - 1] + dist(nodes[i - 1], nodes[i]);
        }
        let total = s[nodes.len() - 1];
        let mut p = Vec::with_capacity(n + 1);
        let mut k = 0;
        for i in 0..=n {
            let target = total * i as f64 / n as f64;
            while k + 2 < nodes.len() && s[k + 1] < target {
                k += 1;
            }
            let seg = (s[k + 1] - s[k]).max(f64::MIN_POSITIVE);
            let t = ((target - s[k]) / seg).clamp(0.0, 1.0);
            p.push([
                nodes[k][0] + t * (nodes[k + 1][0] - nodes[k][0]),
                nodes[k][1] + t * (nodes[k + 1][1] - nodes[k][1]),
            ]);
        }
        p[0] = [0.0, nodes[0][1]];
        p[n] = nodes[nodes.len() - 1];
        Guide::through(p)
    }

    /// Guide with the given nodes, normals from central differences.
    pub fn through(p: Vec<[f64; 2]>) -> Guide {
        let n = p.len() - 1;
        let mut s = vec![0.0; n + 1];
        for i in 1..=n {
            s[i] = s[i - 1] + dist(p[i - 1], p[i]);
        }
        let w = s.iter().map(|x| x / s[n]).collect();
        let normal = (0..=n)
            .map(|i| {
                let a = p[i.saturating_sub(1)];
                let b = p[(i + 1).min(n)];
                let (tr, tz) = (b[0] - a[0], b[1] - a[1]);
                let l = (tr * tr + tz * tz).sqrt();
                [tz / l, -tr / l]
            })
            .collect();
        Guide { p, normal, w }
    }
}

fn slot(k: usize, dofs: &mut [usize; LOCAL]) -> usize {
    if let Some(s) = dofs.iter().position(|&d| d == k) {
        return s;
    }
    let s = dofs
        .iter()
        .position(|&d| d == NONE)
        .expect("at most 5 unknowns per element");
    dofs[s] = k;
    s
}

/// Distance between two points of the (r, z) plane.
pub(crate) fn dist(a: [f64; 2], b: [f64; 2]) -> f64 {
    ((b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2)).sqrt()
}

/// An element's two end nodes (and reference radii, and for the apex
/// element node c) as dense affine maps of its local unknowns l:
/// x_a = xa0 + sum_s xa_s l_s, and so on (the kernels' form, docs/theory.md §3).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AffineMap {
    /// x_a where the local unknowns are zero, (r, z) by r0
    pub xa0: [f64; 2],
    /// d x_a / d l_s, by local slot s
    pub xa: [[f64; 2]; LOCAL],
    /// x_b where the local unknowns are zero, (r, z) by r0
    pub xb0: [f64; 2],
    /// d x_b / d l_s, by local slot s
    pub xb: [[f64; 2]; LOCAL],
    /// reference radius R = R0 + sum_k R_k u_k (membrane only)
    pub ra0: f64,
    /// d R_a / d l_s, by local slot s
    pub ra: [f64; LOCAL],
    /// R_b where the local unknowns are zero (membrane only)
    pub rb0: f64,
    /// d R_b / d l_s, by local slot s
    pub rb: [f64; LOCAL],
    /// node c (the apex element only)
    pub xc0: [f64; 2],
    /// d x_c / d l_s, by local slot s
    pub xc: [[f64; 2]; LOCAL],
}

impl AffineMap {
    /// The map with every base and coefficient zero.
    pub const ZERO: AffineMap = AffineMap {
        xa0: [0.0; 2],
        xa: [[0.0; 2]; LOCAL],
        xb0: [0.0; 2],
        xb: [[0.0; 2]; LOCAL],
        ra0: 0.0,
        ra: [0.0; LOCAL],
        rb0: 0.0,
        rb: [0.0; LOCAL],
        xc0: [0.0; 2],
        xc: [[0.0; 2]; LOCAL],
    };
}

/// What a coefficient moves: r_a, z_a, r_b, z_b, R_a, R_b.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Target {
    /// r_a, node a's current radius
    Ra,
    /// z_a, node a's height
    Za,
    /// r_b, node b's current radius
    Rb,
    /// z_b, node b's height
    Zb,
    /// R_a, node a's reference radius
    RefA,
    /// R_b, node b's reference radius
    RefB,
}

const TARGETS: [Target; 6] = [
    Target::Ra,
    Target::Za,
    Target::Rb,
    Target::Zb,
    Target::RefA,
    Target::RefB,
];

/// Nonzero coefficients an element keeps inline: every mesh element but the
/// apex one has at most 10 (a drop or membrane node: its normal and its
/// guide weight to r_T and z_T; R_a and R_b: one each).
const INLINE: usize = 10;
/// `at` after the last inline coefficient.
const END: u8 = u8::MAX;

/// An element's affine map, compact: the bases and the nonzero
/// coefficients (slot ascending), or the dense map when it has more.
#[derive(Debug, Clone)]
struct Coefficients {
    /// xa0, xb0, ra0, rb0
    base: [f64; 6],
    coef: [f64; INLINE],
    /// slot * 6 + target of each coefficient, [`END`] after the last
    at: [u8; INLINE],
    /// a map with node c or more than [`INLINE`] nonzeros
    dense: Option<Box<AffineMap>>,
}

impl Coefficients {
    fn new(m: &AffineMap) -> Coefficients {
        let mut c = Coefficients {
            base: [m.xa0[0], m.xa0[1], m.xb0[0], m.xb0[1], m.ra0, m.rb0],
            coef: [0.0; INLINE],
            at: [END; INLINE],
            dense: None,
        };
        let mut n = 0;
        for s in 0..LOCAL {
            for (t, v) in dense_row(m, s).into_iter().enumerate() {
                // (a -0.0 is kept: the dense map is reproduced bit for bit)
                if v.to_bits() == 0 {
                    continue;
                }
                if n == INLINE {
                    c.dense = Some(Box::new(*m));
                    return c;
                }
                c.coef[n] = v;
                c.at[n] = (s * 6 + t) as u8;
                n += 1;
            }
        }
        let no_c = AffineMap {
            xc0: [0.0; 2],
            xc: [[0.0; 2]; LOCAL],
            ..*m
        };
        if *m != no_c {
            c.dense = Some(Box::new(*m));
        }
        c
    }
}

/// The coefficients of slot s in [`TARGETS`] order.
fn dense_row(m: &AffineMap, s: usize) -> [f64; 6] {
    [
        m.xa[s][0], m.xa[s][1], m.xb[s][0], m.xb[s][1], m.ra[s], m.rb[s],
    ]
}

/// One element: its unknowns and its two end nodes (and reference radii) as
/// affine functions of them, stored compactly (160 bytes, not the 456 of
/// the dense [`AffineMap`]).
#[derive(Debug, Clone)]
pub struct Element {
    /// the curve the element belongs to
    pub part: Part,
    /// first wet element: R_a = 0 and r_a = 0 identically
    pub on_axis: bool,
    /// first drop element: node a is the apex, the parabola's vertex through
    /// node b (drop node 1) and node c (drop node 2)
    pub apex: bool,
    /// index of the element within its part (0 = first from the axis, or the triple point for dry)
    pub index: u32,
    /// the unknowns of the local slots ([`Element::dofs`]), u32::MAX for [`NONE`]
    dofs: [u32; LOCAL],
    coefficients: Coefficients,
}

/// Element geometry in terms of (possibly dual) numbers.
pub struct Geometry<D> {
    /// node a's (r, z)
    pub xa: [D; 2],
    /// node b's (r, z)
    pub xb: [D; 2],
    /// node a's reference radius R_a (membrane elements)
    pub ra: D,
    /// node b's reference radius R_b (membrane elements)
    pub rb: D,
}

impl<D: std::ops::AddAssign> Geometry<D> {
    /// Add `x` to the coordinate that `t` moves.
    pub fn add(&mut self, t: Target, x: D) {
        match t {
            Target::Ra => self.xa[0] += x,
            Target::Za => self.xa[1] += x,
            Target::Rb => self.xb[0] += x,
            Target::Zb => self.xb[1] += x,
            Target::RefA => self.ra += x,
            Target::RefB => self.rb += x,
        }
    }
}

impl Element {
    /// An element with the given unknowns and dense map (kept compact
    /// where it allows). An apex element needs node c of `map`.
    pub fn with_map(
        part: Part,
        index: usize,
        dofs: [usize; LOCAL],
        map: &AffineMap,
        on_axis: bool,
        apex: bool,
    ) -> Element {
        Element {
            part,
            on_axis,
            apex,
            index: u32::try_from(index).expect("fewer than 4e9 elements per part"),
            dofs: dofs.map(|k| match k {
                NONE => u32::MAX,
                k => u32::try_from(k)
                    .ok()
                    .filter(|&k| k != u32::MAX)
                    .expect("fewer than 4e9 unknowns"),
            }),
            coefficients: Coefficients::new(map),
        }
    }

    /// The unknown of each local slot ([`NONE`]: unused).
    #[inline]
    pub fn dofs(&self) -> [usize; LOCAL] {
        self.dofs
            .map(|k| if k == u32::MAX { NONE } else { k as usize })
    }

    /// An element of `part` from node a to node b with reference radii `ra`, `rb`.
    fn new(
        part: Part,
        index: usize,
        a: NodeMap,
        b: NodeMap,
        ra: RefMap,
        rb: RefMap,
        on_axis: bool,
    ) -> Element {
        let (map, dofs) = Element::dense(part, a, b, ra, rb);
        Element::with_map(part, index, dofs, &map, on_axis, false)
    }

    /// The dense map of [`Element::new`] and its unknowns.
    fn dense(
        part: Part,
        a: NodeMap,
        b: NodeMap,
        ra: RefMap,
        rb: RefMap,
    ) -> (AffineMap, [usize; LOCAL]) {
        let mut dofs = [NONE; LOCAL];
        let mut e = AffineMap {
            xa0: a.base,
            xb0: b.base,
            ra0: ra.base,
            rb0: rb.base,
            ..AffineMap::ZERO
        };
        for &(k, c) in &a.terms {
            if k != NONE {
                let s = slot(k, &mut dofs);
                e.xa[s][0] += c[0];
                e.xa[s][1] += c[1];
            }
        }
        for &(k, c) in &b.terms {
            if k != NONE {
                let s = slot(k, &mut dofs);
                e.xb[s][0] += c[0];
                e.xb[s][1] += c[1];
            }
        }
        if part != Part::Drop {
            if ra.dof != NONE {
                let s = slot(ra.dof, &mut dofs);
                e.ra[s] += ra.coef;
            }
            if rb.dof != NONE {
                let s = slot(rb.dof, &mut dofs);
                e.rb[s] += rb.coef;
            }
        }
        (e, dofs)
    }

    /// An element whose local unknowns are its end points' Cartesian
    /// coordinates (r_a, z_a, r_b, z_b) with fixed reference radii: used to
    /// take derivatives with respect to one node alone (reactions).
    pub fn cartesian(part: Part, index: usize, r_ref: (f64, f64), on_axis: bool) -> Element {
        let mut m = AffineMap {
            ra0: r_ref.0,
            rb0: r_ref.1,
            ..AffineMap::ZERO
        };
        m.xa[0] = [1.0, 0.0];
        m.xa[1] = [0.0, 1.0];
        m.xb[2] = [1.0, 0.0];
        m.xb[3] = [0.0, 1.0];
        Element::with_map(part, index, [0, 1, 2, 3, NONE, NONE], &m, on_axis, false)
    }

    /// The first drop element: apex (dependent) to node 1, with node 2's map.
    fn drop_apex(b: NodeMap, c: NodeMap) -> Element {
        let (mut e, mut dofs) = Element::dense(
            Part::Drop,
            NodeMap::fixed([0.0; 2]),
            b,
            RefMap::fixed(0.0),
            RefMap::fixed(0.0),
        );
        for &(k, coef) in &c.terms {
            if k != NONE {
                let sl = slot(k, &mut dofs);
                e.xc[sl][0] += coef[0];
                e.xc[sl][1] += coef[1];
            }
        }
        e.xc0 = c.base;
        Element::with_map(Part::Drop, 0, dofs, &e, false, true)
    }

    /// The element's dense map.
    pub fn map(&self) -> AffineMap {
        let c = &self.coefficients;
        if let Some(d) = &c.dense {
            return **d;
        }
        let mut m = AffineMap {
            xa0: [c.base[0], c.base[1]],
            xb0: [c.base[2], c.base[3]],
            ra0: c.base[4],
            rb0: c.base[5],
            ..AffineMap::ZERO
        };
        self.for_each_coefficient(|s, t, v| match t {
            Target::Ra => m.xa[s][0] = v,
            Target::Za => m.xa[s][1] = v,
            Target::Rb => m.xb[s][0] = v,
            Target::Zb => m.xb[s][1] = v,
            Target::RefA => m.ra[s] = v,
            Target::RefB => m.rb[s] = v,
        });
        m
    }

    /// The bases (r_a, z_a), (r_b, z_b), R_a, R_b of the map (node c's aside).
    pub fn base(&self) -> ([f64; 2], [f64; 2], f64, f64) {
        let c = &self.coefficients;
        match &c.dense {
            Some(d) => (d.xa0, d.xb0, d.ra0, d.rb0),
            None => (
                [c.base[0], c.base[1]],
                [c.base[2], c.base[3]],
                c.base[4],
                c.base[5],
            ),
        }
    }

    /// Every nonzero coefficient of nodes a, b and the reference radii
    /// (node c's aside) as (slot, target, value), slots ascending and in
    /// `TARGETS` order within a slot: the order the dense map's sums take.
    #[inline]
    pub fn for_each_coefficient(&self, mut f: impl FnMut(usize, Target, f64)) {
        let c = &self.coefficients;
        match &c.dense {
            Some(d) => {
                for s in 0..LOCAL {
                    for (t, v) in dense_row(d, s).into_iter().enumerate() {
                        if v.to_bits() != 0 {
                            f(s, TARGETS[t], v);
                        }
                    }
                }
            }
            None => {
                for k in 0..INLINE {
                    let at = c.at[k];
                    if at == END {
                        break;
                    }
                    let (s, t) = ((at / 6) as usize, (at % 6) as usize);
                    f(s, TARGETS[t], c.coef[k]);
                }
            }
        }
    }

    /// Local unknown values gathered from the global vector.
    pub fn gather(&self, u: &[f64]) -> [f64; LOCAL] {
        let mut l = [0.0; LOCAL];
        for (s, k) in self.dofs().into_iter().enumerate() {
            if k != NONE {
                l[s] = u[k];
            }
        }
        l
    }

    /// Geometry from local unknowns.
    pub fn geometry<D: num_dual::DualNum<Primitive = f64> + Copy>(
        &self,
        l: &[D; LOCAL],
    ) -> Geometry<D> {
        if let Some(m) = &self.coefficients.dense {
            return self.dense_geometry(m, l);
        }
        let (xa0, xb0, ra0, rb0) = self.base();
        let mut g = Geometry {
            xa: [D::from(xa0[0]), D::from(xa0[1])],
            xb: [D::from(xb0[0]), D::from(xb0[1])],
            ra: D::from(ra0),
            rb: D::from(rb0),
        };
        self.for_each_coefficient(|s, t, v| {
            // (as the dense sums: zero coefficients skipped)
            if self.dofs[s] == u32::MAX || v == 0.0 {
                return;
            }
            g.add(t, l[s] * v);
        });
        g
    }

    /// [`Element::geometry`] of a dense map (the apex element's, with node c).
    fn dense_geometry<D: num_dual::DualNum<Primitive = f64> + Copy>(
        &self,
        m: &AffineMap,
        l: &[D; LOCAL],
    ) -> Geometry<D> {
        let mut xa = [D::from(m.xa0[0]), D::from(m.xa0[1])];
        let mut xb = [D::from(m.xb0[0]), D::from(m.xb0[1])];
        let mut ra = D::from(m.ra0);
        let mut rb = D::from(m.rb0);
        let mut xc = [D::from(m.xc0[0]), D::from(m.xc0[1])];
        for s in 0..LOCAL {
            if self.dofs[s] == u32::MAX {
                continue;
            }
            let v = l[s];
            if self.apex {
                for c in 0..2 {
                    if m.xc[s][c] != 0.0 {
                        xc[c] += v * m.xc[s][c];
                    }
                }
            }
            for c in 0..2 {
                if m.xa[s][c] != 0.0 {
                    xa[c] += v * m.xa[s][c];
                }
                if m.xb[s][c] != 0.0 {
                    xb[c] += v * m.xb[s][c];
                }
            }
            if m.ra[s] != 0.0 {
                ra += v * m.ra[s];
            }
            if m.rb[s] != 0.0 {
                rb += v * m.rb[s];
            }
        }
        if self.apex {
            xa = [D::from(0.0), apex_height(xb, xc)];
        }
        Geometry { xa, xb, ra, rb }
    }
}

impl<D: num_dual::DualNum<Primitive = f64> + Copy> Geometry<D> {
    /// Segment length |x_b - x_a|.
    pub fn length(&self) -> D {
        let dr = self.xb[0] - self.xa[0];
        let dz = self.xb[1] - self.xa[1];
        (dr * dr + dz * dz).sqrt()
    }
}

/// Height of the vertex of z = c0 + c2 r^2 through nodes 1 and 2.
pub fn apex_height<D: num_dual::DualNum<Primitive = f64> + Copy>(x1: [D; 2], x2: [D; 2]) -> D {
    let (q1, q2) = (x1[0] * x1[0], x2[0] * x2[0]);
    x1[1] + (x1[1] - x2[1]) * q1 / (q2 - q1)
}

/// The reference parameters shared by every level of a nested iteration:
/// the contact radius the dry grading was built for and the grading's
/// exponent, so that a coarse level's nodes are every other node of the
/// next finer level.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MeshFamily {
    /// the contact circle's reference radius A the dry grading was built
    /// for (by r0)
    pub a_ref: f64,
    /// dry nodes at xi = (e^{k s} - 1)/(e^k - 1), s = j / n_dry
    pub k: f64,
}

impl MeshFamily {
    /// The family whose finest layout is `finest`: the first dry element
    /// matches the wet ones at `a_ref`.
    pub fn new(finest: Layout, a_ref: f64) -> MeshFamily {
        MeshFamily {
            a_ref,
            k: grading_exponent(finest.n_dry, a_ref, a_ref / finest.n_wet as f64),
        }
    }

    /// The wet and dry label fractions xi of `layout` in this family.
    pub fn labels(&self, layout: Layout) -> (Vec<f64>, Vec<f64>) {
        let xi_wet = (0..=layout.n_wet)
            .map(|i| i as f64 / layout.n_wet as f64)
            .collect();
        (xi_wet, dry_grading(layout.n_dry, self.k))
    }
}

/// The whole mesh: layout, drop guide and membrane reference parameters.
#[derive(Debug, Clone)]
pub struct Mesh {
    /// the element counts of the three curves
    pub layout: Layout,
    /// the drop's guide, apex to triple point
    pub guide: Guide,
    /// the wet membrane's guide, centre to triple point
    pub wet_guide: Guide,
    /// the dry membrane's guide, triple point to clamp
    pub dry_guide: Guide,
    /// the family's wet labels: R = A xi (xi in [0, 1]), where re-guiding
    /// puts the wet nodes
    pub xi_wet: Vec<f64>,
    /// the family's dry labels: R = A + (1 - A) xi
    pub xi_dry: Vec<f64>,
    /// the family the labels belong to (shared by every level of a nested iteration)
    pub family: MeshFamily,
    /// shared between clones (rebuilt, not changed, when the guide changes)
    pub elements: std::sync::Arc<Vec<Element>>,
}

impl Mesh {
    /// A mesh on the given guides (drop, wet and dry membrane), with the
    /// family's labels: uniform wet ones and dry ones graded geometrically
    /// from the triple point.
    pub fn new(layout: Layout, guides: [Guide; 3], family: MeshFamily) -> Mesh {
        let (xi_wet, xi_dry) = family.labels(layout);
        let [guide, wet_guide, dry_guide] = guides;
        let mut m = Mesh {
            layout,
            guide,
            wet_guide,
            dry_guide,
            xi_wet,
            xi_dry,
            family,
            elements: std::sync::Arc::new(Vec::new()),
        };
        m.build_elements();
        m
    }

    /// The map of drop node i (1 <= i <= n_drop; n_drop is the triple
    /// point). Panics at the apex, i = 0: it depends on nodes 1 and 2 (see
    /// [`Mesh::curves`]).
    pub fn drop_node(&self, i: usize) -> NodeMap {
        let l = &self.layout;
        let n = l.n_drop;
        assert!(i > 0, "the apex is a dependent node, see Mesh::curves");
        // on a rigid substrate the triple point is (r_T, 0): z_T is not a
        // drop unknown
        let z_t = if l.rigid { NONE } else { l.z_t() };
        if i == n {
            let mut m = NodeMap::fixed([0.0; 2]);
            m.terms[0] = (l.r_t(), [1.0, 0.0]);
            m.terms[1] = (z_t, [0.0, 1.0]);
            return m;
        }
        let g = &self.guide;
        let w = g.w[i];
        let (pn, pi) = (g.p[n], g.p[i]);
        // x_i = P_i + w (x_T - P_N) + h_i n_i (on a rigid substrate z_T =
        // P_N,z = 0)
        let pnz = if l.rigid { 0.0 } else { pn[1] };
        let base = [pi[0] - w * pn[0], pi[1] - w * pnz];
        NodeMap {
            base,
            terms: [
                (l.h(i), g.normal[i]),
                (l.r_t(), [w, 0.0]),
                (z_t, [0.0, w]),
                (NONE, [0.0; 2]),
            ],
        }
    }

    /// The map of wet node i, 0 (the centre, on the axis) ..= n_wet (the triple point).
    pub fn wet_node(&self, i: usize) -> NodeMap {
        let l = &self.layout;
        if i == 0 {
            let mut m = NodeMap::fixed([0.0, 0.0]);
            m.terms[0] = (l.z_centre(), [0.0, 1.0]);
            m
        } else if i == l.n_wet {
            NodeMap::free(l.r_t(), l.z_t())
        } else {
            // x_i = P_i + w_i (x_T - P_n) + h_i n_i, w_i the arc-length
            // fraction from the centre
            let z_t = if l.rigid { NONE } else { l.z_t() };
            let g = &self.wet_guide;
            NodeMap::on_guide(g, i, l.wet_h(i), g.w[i], l.n_wet, l.r_t(), z_t)
        }
    }

    /// The map of dry node j, 0 (the triple point) ..= n_dry (the clamp, fixed at (1, 0)).
    pub fn dry_node(&self, j: usize) -> NodeMap {
        let l = &self.layout;
        if j == 0 {
            NodeMap::free(l.r_t(), l.z_t())
        } else if j == l.n_dry {
            NodeMap::fixed([1.0, 0.0])
        } else {
            // dragged by the arc-length fraction from the clamp
            let z_t = if l.rigid { NONE } else { l.z_t() };
            let g = &self.dry_guide;
            NodeMap::on_guide(g, j, l.dry_h(j), 1.0 - g.w[j], 0, l.r_t(), z_t)
        }
    }

    /// Reference radius of wet node i: 0 at the centre, A at the triple
    /// point, the unknown R_i between.
    pub fn wet_reference(&self, i: usize) -> RefMap {
        let l = &self.layout;
        if i == 0 {
            RefMap::fixed(0.0)
        } else if i == l.n_wet {
            RefMap::free(l.contact_reference())
        } else {
            RefMap::free(l.wet_ref(i))
        }
    }
    /// Reference radius of dry node j: A at the triple point, 1 at the
    /// clamp, the unknown R_j between.
    pub fn dry_reference(&self, j: usize) -> RefMap {
        let l = &self.layout;
        if j == 0 {
            RefMap::free(l.contact_reference())
        } else if j == l.n_dry {
            RefMap::fixed(1.0)
        } else {
            RefMap::free(l.dry_ref(j))
        }
    }
    /// The family's label of wet node i at contact reference `a`.
    pub fn wet_label(&self, i: usize, a: f64) -> f64 {
        a * self.xi_wet[i]
    }
    /// The family's label of dry node j at contact reference `a`.
    pub fn dry_label(&self, j: usize, a: f64) -> f64 {
        let xi = self.xi_dry[j];
        xi + (1.0 - xi) * a
    }

    fn build_elements(&mut self) {
        let l = self.layout;
        let mut els = Vec::with_capacity(l.elements());
        els.push(Element::drop_apex(self.drop_node(1), self.drop_node(2)));
        for i in 1..l.n_drop {
            els.push(Element::new(
                Part::Drop,
                i,
                self.drop_node(i),
                self.drop_node(i + 1),
                RefMap::fixed(0.0),
                RefMap::fixed(0.0),
                false,
            ));
        }
        let (wet, dry) = if l.rigid {
            (Part::Plane, Part::Bare)
        } else {
            (Part::Wet, Part::Dry)
        };
        for i in 0..l.n_wet {
            els.push(Element::new(
                wet,
                i,
                self.wet_node(i),
                self.wet_node(i + 1),
                self.wet_reference(i),
                self.wet_reference(i + 1),
                i == 0,
            ));
        }
        for j in 0..l.n_dry {
            els.push(Element::new(
                dry,
                j,
                self.dry_node(j),
                self.dry_node(j + 1),
                self.dry_reference(j),
                self.dry_reference(j + 1),
                false,
            ));
        }
        self.elements = std::sync::Arc::new(els);
    }

    /// [`Mesh::curves`] into existing vectors (no allocation once they
    /// have the capacity).
    pub fn curves_into(&self, u: &[f64], c: &mut Curves) {
        let l = &self.layout;
        c.drop.clear();
        c.drop.push([0.0; 2]);
        for i in 1..=l.n_drop {
            c.drop.push(self.drop_node(i).eval(u));
        }
        c.drop[0] = [0.0, apex_height(c.drop[1], c.drop[2])];
        c.wet.clear();
        c.wet
            .extend((0..=l.n_wet).map(|i| self.wet_node(i).eval(u)));
        c.dry.clear();
        c.dry
            .extend((0..=l.n_dry).map(|j| self.dry_node(j).eval(u)));
        c.wet_reference.clear();
        c.wet_reference
            .extend((0..=l.n_wet).map(|i| self.wet_reference(i).eval(u)));
        c.dry_reference.clear();
        c.dry_reference
            .extend((0..=l.n_dry).map(|j| self.dry_reference(j).eval(u)));
    }

    /// Node positions of the three curves (drop apex→TP, wet centre→TP, dry TP→clamp).
    pub fn curves(&self, u: &[f64]) -> Curves {
        let l = &self.layout;
        let mut drop: Vec<[f64; 2]> = (0..=l.n_drop)
            .map(|i| {
                if i == 0 {
                    [0.0; 2]
                } else {
                    self.drop_node(i).eval(u)
                }
            })
            .collect();
        drop[0] = [0.0, apex_height(drop[1], drop[2])];
        Curves {
            drop,
            wet: (0..=l.n_wet).map(|i| self.wet_node(i).eval(u)).collect(),
            dry: (0..=l.n_dry).map(|j| self.dry_node(j).eval(u)).collect(),
            wet_reference: (0..=l.n_wet)
                .map(|i| self.wet_reference(i).eval(u))
                .collect(),
            dry_reference: (0..=l.n_dry)
                .map(|j| self.dry_reference(j).eval(u))
                .collect(),
        }
    }
}

/// Interpolate a state onto a mesh of another layout (nested iteration),
/// or of the same one (re-guiding): the drop resampled at equal arc
/// length, each membrane node placed at the material point of its family
/// label (positions linear in R along the membrane), with offset 0 and
/// that label as its reference radius. Linear in the node counts (one
/// merge-like pass per curve).
pub fn prolongate(coarse: &Mesh, u: &[f64], layout: Layout) -> (Mesh, Vec<f64>) {
    let c = coarse.curves(u);
    let lc = coarse.layout;
    let a = u[lc.contact_reference()];
    let family = coarse.family;
    let (xi_wet, xi_dry) = family.labels(layout);
    // a cursor that only moves forward: the fine radii increase
    struct Cursor<'a> {
        refs: &'a [f64],
        pts: &'a [[f64; 2]],
        k: usize,
    }
    impl Cursor<'_> {
        fn at(&mut self, r: f64) -> [f64; 2] {
            let n = self.refs.len();
            while self.k + 1 < n - 1 && self.refs[self.k + 1] < r {
                self.k += 1;
            }
            let (k0, k1) = (self.k, self.k + 1);
            let t = (r - self.refs[k0]) / (self.refs[k1] - self.refs[k0]);
            [
                self.pts[k0][0] + t * (self.pts[k1][0] - self.pts[k0][0]),
                self.pts[k0][1] + t * (self.pts[k1][1] - self.pts[k0][1]),
            ]
        }
    }
    let mut wet = Cursor {
        refs: &c.wet_reference,
        pts: &c.wet,
        k: 0,
    };
    let wet_labels: Vec<f64> = xi_wet.iter().map(|xi| a * xi).collect();
    let mut wet_pts = Vec::with_capacity(layout.n_wet + 1);
    wet_pts.push(c.wet[0]);
    for &r in &wet_labels[1..layout.n_wet] {
        wet_pts.push(wet.at(r));
    }
    wet_pts.push(c.wet[lc.n_wet]);
    let mut dry = Cursor {
        refs: &c.dry_reference,
        pts: &c.dry,
        k: 0,
    };
    let dry_labels: Vec<f64> = xi_dry.iter().map(|xi| xi + (1.0 - xi) * a).collect();
    let mut dry_pts = Vec::with_capacity(layout.n_dry + 1);
    dry_pts.push(c.dry[0]);
    for &r in &dry_labels[1..layout.n_dry] {
        dry_pts.push(dry.at(r));
    }
    dry_pts.push(c.dry[lc.n_dry]);
    let guides = [
        Guide::equal_arc_length(&c.drop, layout.n_drop),
        Guide::through(wet_pts),
        Guide::through(dry_pts),
    ];
    let fine = Mesh::new(layout, guides, family);
    let mut v = vec![0.0; layout.n_unknowns()];
    v[layout.r_t()] = u[lc.r_t()];
    v[layout.z_t()] = u[lc.z_t()];
    v[layout.z_centre()] = u[lc.z_centre()];
    v[layout.contact_reference()] = a;
    for i in 1..layout.n_wet {
        v[layout.wet_ref(i)] = wet_labels[i];
    }
    for j in 1..layout.n_dry {
        v[layout.dry_ref(j)] = dry_labels[j];
    }
    (fine, v)
}

/// The state re-guided on its own layout and family ([`prolongate`]): the
/// drop at equal arc length, the membrane nodes back at their labels.
pub fn reguided(mesh: &Mesh, u: &[f64]) -> (Mesh, Vec<f64>) {
    prolongate(mesh, u, mesh.layout)
}

/// The state on a mesh of the same layout in `family` (the membrane nodes
/// interpolated in R, the drop re-guided at equal arc length).
pub fn remesh(mesh: &Mesh, u: &[f64], family: MeshFamily) -> (Mesh, Vec<f64>) {
    if mesh.family == family {
        return (mesh.clone(), u.to_vec());
    }
    let mut m = mesh.clone();
    m.family = family;
    prolongate(&m, u, mesh.layout)
}

/// The three discrete curves of a state.
#[derive(Debug, Clone, Default)]
pub struct Curves {
    /// the drop's nodes (r, z), apex to triple point (by r0)
    pub drop: Vec<[f64; 2]>,
    /// the wet membrane's nodes (r, z), centre to triple point (by r0)
    pub wet: Vec<[f64; 2]>,
    /// the dry membrane's nodes (r, z), triple point to clamp (by r0)
    pub dry: Vec<[f64; 2]>,
    /// the wet nodes' reference radii R, centre to triple point (by r0)
    pub wet_reference: Vec<f64>,
    /// the dry nodes' reference radii R, triple point to clamp (by r0)
    pub dry_reference: Vec<f64>,
}

/// The exponent k >= 0 of xi(s) = (e^{k s} - 1)/(e^k - 1), s = j/n, for
/// which the first dry element's reference length (1 - A) xi_1 is about
/// `h_first`.
fn grading_exponent(n: usize, a_ref: f64, h_first: f64) -> f64 {
    let span = 1.0 - a_ref;
    let first = |k: f64| {
        if k < 1e-12 {
            span / n as f64
        } else {
            span * ((k / n as f64).exp_m1() / k.exp_m1())
        }
    };
    if first(0.0) <= h_first {
        return 0.0;
    }
    let (mut lo, mut hi) = (0.0, 1.0);
    while first(hi) > h_first && hi < 200.0 {
        hi *= 2.0;
    }
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if first(mid) > h_first {
            lo = mid
        } else {
            hi = mid
        }
    }
    0.5 * (lo + hi)
}

/// Dry grading xi_j = (e^{k s} - 1)/(e^k - 1), s = j/n.
fn dry_grading(n: usize, k: f64) -> Vec<f64> {
    (0..=n)
        .map(|j| {
            let s = j as f64 / n as f64;
            if k < 1e-12 {
                s
            } else {
                (k * s).exp_m1() / k.exp_m1()
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn layout_indices_are_a_partition() {
        let l = Layout::from_total(50);
        let mut seen = vec![0; l.n_unknowns()];
        for i in 1..l.n_drop {
            seen[l.h(i)] += 1;
        }
        seen[l.r_t()] += 1;
        seen[l.z_t()] += 1;
        seen[l.z_centre()] += 1;
        for i in 1..l.n_wet {
            seen[l.wet_h(i)] += 1;
            seen[l.wet_ref(i)] += 1;
        }
        for j in 1..l.n_dry {
            seen[l.dry_h(j)] += 1;
            seen[l.dry_ref(j)] += 1;
        }
        seen[l.contact_reference()] += 1;
        assert!(seen.iter().all(|&c| c == 1));
    }

    /// The bits of every number of a dense map.
    fn bits(m: &AffineMap) -> Vec<u64> {
        let mut v = vec![];
        v.extend(
            m.xa0
                .iter()
                .chain(&m.xb0)
                .chain(&m.xc0)
                .map(|x| x.to_bits()),
        );
        for s in 0..LOCAL {
            let row = [m.xa[s], m.xb[s], m.xc[s], [m.ra[s], m.rb[s]]];
            v.extend(row.iter().flatten().map(|x| x.to_bits()));
        }
        v.extend([m.ra0.to_bits(), m.rb0.to_bits()]);
        v
    }

    #[test]
    fn compact_elements_keep_their_dense_maps_bit_for_bit() {
        // a mesh's elements: inline but for the apex one, each the dense map
        // its node maps give
        for rigid in [false, true] {
            let layout = Layout::from_total(40).on_rigid(rigid);
            let cap = [[0.0, 0.3], [0.2, 0.25], [0.35, 0.0]];
            let guide = Guide::equal_arc_length(&cap, layout.n_drop);
            let flat = |n: usize, r0: f64, r1: f64| {
                Guide::through(
                    (0..=n)
                        .map(|i| [r0 + (r1 - r0) * i as f64 / n as f64, 0.0])
                        .collect(),
                )
            };
            let guides = [
                guide,
                flat(layout.n_wet, 0.0, 0.35),
                flat(layout.n_dry, 0.35, 1.0),
            ];
            let mesh = Mesh::new(layout, guides, MeshFamily::new(layout, 0.35));
            for e in mesh.elements.iter() {
                assert_eq!(e.coefficients.dense.is_some(), e.apex);
                let i = e.index as usize;
                let (map, dofs) = match e.part {
                    _ if e.apex => continue,
                    Part::Drop => {
                        let nodes = (mesh.drop_node(i), mesh.drop_node(i + 1));
                        let zero = RefMap::fixed(0.0);
                        Element::dense(e.part, nodes.0, nodes.1, zero, zero)
                    }
                    Part::Wet | Part::Plane => Element::dense(
                        e.part,
                        mesh.wet_node(i),
                        mesh.wet_node(i + 1),
                        mesh.wet_reference(i),
                        mesh.wet_reference(i + 1),
                    ),
                    Part::Dry | Part::Bare => Element::dense(
                        e.part,
                        mesh.dry_node(i),
                        mesh.dry_node(i + 1),
                        mesh.dry_reference(i),
                        mesh.dry_reference(i + 1),
                    ),
                };
                assert_eq!(dofs, e.dofs());
                assert_eq!(bits(&map), bits(&e.map()));
            }
        }
        // any map: 10 nonzeros (one a -0.0) inline, 11 and node c boxed
        let mut m = AffineMap::ZERO;
        m.xa0 = [0.25, -1.5];
        m.rb0 = 3.0;
        let cells = [
            (0, 0),
            (0, 3),
            (1, 1),
            (2, 4),
            (2, 5),
            (3, 2),
            (4, 0),
            (4, 5),
            (5, 1),
            (5, 4),
        ];
        for (k, &(s, t)) in cells.iter().enumerate() {
            let v = if k == 3 { -0.0 } else { 0.1 * (k as f64 + 1.0) };
            match t {
                0 => m.xa[s][0] = v,
                1 => m.xa[s][1] = v,
                2 => m.xb[s][0] = v,
                3 => m.xb[s][1] = v,
                4 => m.ra[s] = v,
                _ => m.rb[s] = v,
            }
        }
        let dofs = [4, 7, 9, 11, 12, 13];
        let e = Element::with_map(Part::Dry, 2, dofs, &m, false, false);
        assert!(e.coefficients.dense.is_none());
        assert_eq!(bits(&e.map()), bits(&m));
        let mut order = vec![];
        e.for_each_coefficient(|s, t, _| order.push((s, t)));
        assert_eq!(order.len(), 10);
        assert!(order.windows(2).all(|w| w[0].0 <= w[1].0));
        m.xb[1][1] = 2.0;
        let e = Element::with_map(Part::Dry, 2, dofs, &m, false, false);
        assert!(e.coefficients.dense.is_some());
        assert_eq!(bits(&e.map()), bits(&m));
        m.xb[1][1] = 0.0;
        m.xc[0] = [1.0, 0.0];
        let e = Element::with_map(Part::Drop, 0, dofs, &m, false, true);
        assert!(e.coefficients.dense.is_some());
        assert_eq!(bits(&e.map()), bits(&m));
        // about a third of the dense form
        assert!(std::mem::size_of::<Element>() <= 192);
    }

    #[test]
    fn rigid_layout_gives_the_drop_all_but_the_plane_and_halves_exactly() {
        // the default mesh: 392 drop elements, 4 + 4 on the plane; the two
        // coarser levels halve every part and the total (the estimate's
        // mesh ratio is the drop's), the plane never below 1 per part
        let l = Layout::split(400, 0.45).on_rigid(true);
        assert_eq!((l.n_drop, l.n_wet, l.n_dry, l.elements()), (392, 4, 4, 400));
        let (h, hh) = (l.halved(), l.halved().halved());
        assert_eq!((h.n_drop, h.n_wet, h.n_dry, h.elements()), (196, 2, 2, 200));
        assert_eq!(
            (hh.n_drop, hh.n_wet, hh.n_dry, hh.elements()),
            (98, 1, 1, 100)
        );
        assert_eq!((hh.halved().n_wet, hh.halved().n_dry), (1, 1));
        for n in [24, 95, 96, 128, 401, 1000, 1_000_000] {
            let m = Layout::from_total(n);
            let l = m.on_rigid(true);
            let plane = Layout::rigid_plane_elements(m.elements());
            assert!(
                l.rigid && l.n_wet == plane && l.n_dry >= plane,
                "{n}: {l:?}"
            );
            assert_eq!(l.elements(), m.elements(), "{l:?}");
            if m.elements() >= 96 {
                assert_eq!(l.n_drop % 4, 0, "{l:?}");
                assert_eq!(l.halved().halved().n_drop * 4, l.n_drop);
            }
            // a small rigid mesh still has a coarser level for its estimate
            assert!(l.halved().is_level(), "{l:?}");
        }
        // a membrane's layout is not touched
        let m = Layout::split(400, 0.45);
        assert_eq!(m.on_rigid(false), m);
        assert_eq!(m.halved().n_wet, m.n_wet.div_ceil(2).max(8));
    }

    #[test]
    fn grading_is_monotone_and_matches_first_element() {
        let xi = dry_grading(100, grading_exponent(100, 0.05, 0.05 / 75.0));
        assert!((xi[0]).abs() < 1e-15 && (xi[100] - 1.0).abs() < 1e-12);
        assert!(xi.windows(2).all(|w| w[1] > w[0]));
        let first = 0.95 * xi[1];
        assert!((first / (0.05 / 75.0) - 1.0).abs() < 1e-6);
        // a coarse level's nodes are every other node of the fine one
        let k = grading_exponent(100, 0.05, 0.05 / 75.0);
        let (fine, coarse) = (dry_grading(100, k), dry_grading(50, k));
        for j in 0..=50 {
            assert!((coarse[j] - fine[2 * j]).abs() < 1e-15);
        }
    }
}
