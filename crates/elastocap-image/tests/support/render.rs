//! Side-view frames rendered from known outlines: exact area coverage of a
//! polygon (the dense Young–Laplace profile, chords of < 0.05 px), an
//! uneven background, the drop's transmission and a bright spot inside,
//! a Gaussian point-spread, noise and quantisation.

use elastocap_image::Frame;
use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};

use super::young_laplace::{pendant, sessile, Profile};

/// The camera and the lighting.
#[derive(Clone, Debug)]
pub struct Look {
    pub width: usize,
    pub height: usize,
    /// Gaussian PSF sigma, px.
    pub blur: f64,
    /// Noise sigma relative to the background level.
    pub noise: f64,
    /// The drop's transmission (0 black).
    pub dark: f64,
    /// Peak of the bright spot inside the drop (0: none), relative to the background.
    pub spot: f64,
    /// Relative left-to-right and radial variation of the background.
    pub uneven: f64,
    /// Background level (<= 1).
    pub level: f64,
    /// 8 or 16: quantise; 0: keep floats.
    pub bits: u8,
    pub seed: u64,
}

impl Look {
    pub fn clean(width: usize, height: usize, blur: f64) -> Look {
        Look {
            width,
            height,
            blur,
            noise: 0.0,
            dark: 0.05,
            spot: 0.0,
            uneven: 0.0,
            level: 0.9,
            bits: 0,
            seed: 1,
        }
    }
    pub fn real(width: usize, height: usize, blur: f64, seed: u64) -> Look {
        Look {
            width,
            height,
            blur,
            noise: 0.01,
            dark: 0.08,
            spot: 0.7,
            uneven: 0.25,
            level: 0.85,
            bits: 8,
            seed,
        }
    }
}

/// Where the drop sits in the frame.
#[derive(Clone, Copy, Debug)]
pub struct Place {
    /// Apex position, px.
    pub apex: (f64, f64),
    /// Apex radius, px.
    pub b_px: f64,
    /// Tilt of the drop's down axis from +y, degrees (positive toward +x).
    pub tilt_deg: f64,
}

impl Place {
    fn down(&self) -> (f64, f64) {
        let t = self.tilt_deg.to_radians();
        (t.sin(), t.cos())
    }
    /// Axis frame (lateral right, along down) -> frame px.
    pub fn px_of(&self, u: f64, v: f64) -> (f64, f64) {
        let (dx, dy) = self.down();
        let (rx, ry) = (dy, -dx);
        (self.apex.0 + rx * u + dx * v, self.apex.1 + ry * u + dy * v)
    }
    /// The axis parameter v at which the point with lateral u reaches frame row y.
    fn v_at_row(&self, u: f64, y: f64) -> f64 {
        let (dx, dy) = self.down();
        let ry = -dx;
        (y - self.apex.1 - ry * u) / dy
    }
}

/// A rendered frame and its truth.
pub struct Rendered {
    pub frame: Frame,
    pub values: Vec<f32>,
    /// The drop's outline, px (dense polyline, one side to the other).
    pub drop: Vec<(f64, f64)>,
    /// The needle's outer diameter, px.
    pub needle_diameter_px: f64,
    /// The contact points, px (left, right).
    pub contacts: [(f64, f64); 2],
    /// The true needle walls / baseline as point pairs.
    pub walls: Vec<[(f64, f64); 2]>,
    pub place: Place,
}

const M: usize = 16;

/// A pendant drop (bond, needle radius in units of b).
pub fn render_pendant(bond: f64, rn: f64, place: Place, look: &Look, name: &str) -> Rendered {
    render_pendant_bent(bond, rn, place, 0.0, look, name)
}

/// A pendant drop whose needle leans `needle_extra_deg` away from the
/// drop's axis (gravity): a needle that is not vertical in a level camera.
pub fn render_pendant_bent(
    bond: f64,
    rn: f64,
    place: Place,
    needle_extra_deg: f64,
    look: &Look,
    name: &str,
) -> Rendered {
    let prof = pendant(bond, rn, 2e-4 / place.b_px.max(1.0) * 50.0);
    let b = place.b_px;
    let zc = prof.pts.last().unwrap().1;
    let drop = side_profile(&prof, &place, -1.0);
    let cl = *drop.first().unwrap();
    let cr = *drop.last().unwrap();
    let a = (place.tilt_deg + needle_extra_deg).to_radians();
    let (nx, ny) = (a.sin(), a.cos());
    let top = |c: (f64, f64)| {
        let l = (c.1 + M as f64 * 0.5) / ny;
        (c.0 - l * nx, c.1 - l * ny)
    };
    let mut poly = vec![top(cl)];
    poly.extend(drop.iter().copied());
    poly.push(top(cr));
    let cov = coverage(&poly, look.width, look.height);
    let values = shade(
        &[(cov, look.dark)],
        look,
        Some(place.px_of(0.0, -0.35 * zc * b)),
        0.12 * b,
    );
    let frame = Frame::from_luma(name, look.width, look.height, values.clone()).unwrap();
    Rendered {
        frame,
        values,
        drop,
        needle_diameter_px: 2.0 * rn * b * (needle_extra_deg.to_radians()).cos(),
        contacts: [cl, cr],
        walls: vec![[top(cl), cl], [top(cr), cr]],
        place,
    }
}

/// A sessile drop (bond, contact angle in degrees) on a dark substrate, or
/// above its mirror image (`mirror`, with its transmission).
pub fn render_sessile(
    bond: f64,
    theta_deg: f64,
    place: Place,
    look: &Look,
    mirror: Option<f64>,
    name: &str,
) -> Rendered {
    let prof = sessile(
        bond,
        theta_deg.to_radians(),
        2e-4 / place.b_px.max(1.0) * 50.0,
    );
    let b = place.b_px;
    let zc = prof.pts.last().unwrap().1;
    let drop = side_profile(&prof, &place, 1.0);
    let cl = *drop.first().unwrap();
    let cr = *drop.last().unwrap();
    let xc = prof.pts.last().unwrap().0 * b;
    let mut layers = Vec::new();
    let far = (look.width as f64) * 2.0;
    match mirror {
        None => {
            let mut poly = drop.clone();
            // substrate band to the frame's sides and bottom (vertices in the margin)
            let (ur, ul) = (
                lateral_at_col(&place, look.width as f64 + 4.0, zc * b),
                lateral_at_col(&place, -4.0, zc * b),
            );
            poly.push(place.px_of(ur, zc * b));
            poly.push(place.px_of(ur, zc * b + far));
            poly.push(place.px_of(ul, zc * b + far));
            poly.push(place.px_of(ul, zc * b));
            let poly = clamp_rows(poly, look.height);
            layers.push((coverage(&poly, look.width, look.height), look.dark));
        }
        Some(t) => {
            layers.push((coverage(&drop, look.width, look.height), look.dark));
            let img: Vec<(f64, f64)> = prof
                .pts
                .iter()
                .map(|&(x, z)| place.px_of(x * b, (2.0 * zc - z) * b))
                .collect();
            let mut m: Vec<(f64, f64)> = img.iter().rev().map(|&p| mirror_x(p, &place)).collect();
            m.extend(img.iter().copied());
            layers.push((coverage(&m, look.width, look.height), t));
        }
    }
    let values = shade(
        &layers,
        look,
        Some(place.px_of(0.0, 0.5 * zc * b)),
        0.12 * xc.min(zc * b),
    );
    let frame = Frame::from_luma(name, look.width, look.height, values.clone()).unwrap();
    Rendered {
        frame,
        values,
        drop,
        needle_diameter_px: 0.0,
        contacts: [cl, cr],
        walls: vec![[cl, cr]],
        place,
    }
}

/// A sessile drop on a dark substrate with a needle of radius `rn_px`
/// dipped into it from the top (the profile cut where it meets the needle).
pub fn render_sessile_needle(
    bond: f64,
    theta_deg: f64,
    place: Place,
    rn_px: f64,
    look: &Look,
    name: &str,
) -> Rendered {
    let prof = sessile(
        bond,
        theta_deg.to_radians(),
        2e-4 / place.b_px.max(1.0) * 50.0,
    );
    let b = place.b_px;
    let zc = prof.pts.last().unwrap().1 * b;
    let full = side_profile(&prof, &place, 1.0);
    // the drop's points outside the needle, each side
    let lateral = |p: &(f64, f64)| {
        let t = place.tilt_deg.to_radians();
        let (dx, dy) = (t.sin(), t.cos());
        (p.0 - place.apex.0) * dy + (p.1 - place.apex.1) * -dx
    };
    let left: Vec<(f64, f64)> = full
        .iter()
        .copied()
        .take_while(|p| lateral(p) <= -rn_px)
        .collect();
    let right: Vec<(f64, f64)> = full
        .iter()
        .copied()
        .rev()
        .take_while(|p| lateral(p) >= rn_px)
        .collect::<Vec<_>>()
        .into_iter()
        .rev()
        .collect();
    let (vl, vr) = (
        place.v_at_row(-rn_px, -(M as f64) * 0.5),
        place.v_at_row(rn_px, -(M as f64) * 0.5),
    );
    let mut poly = Vec::new();
    let (ur, ul) = (
        lateral_at_col(&place, look.width as f64 + 4.0, zc),
        lateral_at_col(&place, -4.0, zc),
    );
    let far = look.height as f64;
    poly.push(place.px_of(ul, zc + far));
    poly.push(place.px_of(ul, zc));
    poly.extend(left.iter().copied());
    poly.push(place.px_of(-rn_px, vl));
    poly.push(place.px_of(rn_px, vr));
    poly.extend(right.iter().copied());
    poly.push(place.px_of(ur, zc));
    poly.push(place.px_of(ur, zc + far));
    let poly = clamp_rows(poly, look.height);
    let cov = coverage(&poly, look.width, look.height);
    let values = shade(&[(cov, look.dark)], look, None, 1.0);
    let frame = Frame::from_luma(name, look.width, look.height, values.clone()).unwrap();
    let mut drop = left.clone();
    drop.push((f64::NAN, f64::NAN));
    drop.extend(right.iter().copied());
    Rendered {
        frame,
        values,
        drop,
        needle_diameter_px: 2.0 * rn_px,
        contacts: [full[0], *full.last().unwrap()],
        walls: vec![],
        place,
    }
}

/// A sessile drop on a membrane band of `thickness` px whose top surface
/// leaves the contact line at `slope` (down and out), sagging under the drop.
pub fn render_membrane(
    bond: f64,
    theta_deg: f64,
    place: Place,
    thickness: f64,
    slope: f64,
    look: &Look,
    name: &str,
) -> Rendered {
    let prof = sessile(
        bond,
        theta_deg.to_radians(),
        2e-4 / place.b_px.max(1.0) * 50.0,
    );
    let b = place.b_px;
    let zc = prof.pts.last().unwrap().1 * b;
    let xc = prof.pts.last().unwrap().0 * b;
    let drop = side_profile(&prof, &place, 1.0);
    let top = |u: f64| -> f64 {
        let a = u.abs();
        if a >= xc {
            zc + slope * 40.0 * (1.0 - (-(a - xc) / 40.0).exp())
        } else {
            zc + 0.15 * thickness * (1.0 - (u / xc).powi(2))
        }
    };
    let (ul, ur) = (-(look.width as f64), look.width as f64);
    let mut poly: Vec<(f64, f64)> = Vec::new();
    let n = 400;
    let lo = lateral_at_col(&place, -4.0, zc);
    let hi = lateral_at_col(&place, look.width as f64 + 4.0, zc);
    let _ = (ul, ur);
    for k in 0..=n {
        let u = lo + (-xc - lo) * k as f64 / n as f64;
        poly.push(place.px_of(u, top(u)));
    }
    poly.extend(drop.iter().copied().skip(1).take(drop.len() - 2));
    for k in 0..=n {
        let u = xc + (hi - xc) * k as f64 / n as f64;
        poly.push(place.px_of(u, top(u)));
    }
    for k in 0..=2 * n {
        let u = hi + (lo - hi) * k as f64 / (2 * n) as f64;
        poly.push(place.px_of(u, top(u) + thickness));
    }
    let cov = coverage(&poly, look.width, look.height);
    let values = shade(
        &[(cov, look.dark)],
        look,
        Some(place.px_of(0.0, 0.45 * zc)),
        0.15 * b,
    );
    let frame = Frame::from_luma(name, look.width, look.height, values.clone()).unwrap();
    Rendered {
        frame,
        values,
        drop: drop.clone(),
        needle_diameter_px: 0.0,
        contacts: [drop[0], *drop.last().unwrap()],
        walls: vec![],
        place,
    }
}

/// A frame of the union of the closed polygons `polys` (frame px): the
/// coverage is the largest of theirs (exact but where two edges meet), with
/// a bright spot of radius `spot_r` px at `spot_at` (inside the union).
pub fn render_union(
    polys: &[Vec<(f64, f64)>],
    look: &Look,
    spot_at: Option<(f64, f64)>,
    spot_r: f64,
    name: &str,
) -> (Frame, Vec<f32>) {
    let mut cov = vec![0.0f64; look.width * look.height];
    for p in polys {
        for (c, v) in cov.iter_mut().zip(coverage(p, look.width, look.height)) {
            *c = c.max(v);
        }
    }
    let values = shade(&[(cov, look.dark)], look, spot_at, spot_r);
    let frame = Frame::from_luma(name, look.width, look.height, values.clone()).unwrap();
    (frame, values)
}

/// The camera: scale, where the axis meets the clamp plane, tilt.
pub struct Camera {
    pub px_per_mm: f64,
    pub r0_mm: f64,
    pub origin: (f64, f64),
    pub tilt_deg: f64,
}

impl Camera {
    pub fn s(&self) -> f64 {
        self.px_per_mm * self.r0_mm
    }
    /// Scene (u lateral, z up) -> frame px (y down).
    pub fn px(&self, u: f64, z: f64) -> (f64, f64) {
        let t = self.tilt_deg.to_radians();
        let (dx, dy) = (t.sin(), t.cos());
        let (rx, ry) = (dy, -dx);
        let s = self.s();
        (
            self.origin.0 + s * (u * rx - z * dx),
            self.origin.1 + s * (u * ry - z * dy),
        )
    }
}

/// The frame of a drop on a membrane from its curves (r, z by r0, z up: the
/// drop apex -> triple point, the wet membrane centre -> triple point, the
/// dry one triple point -> clamp): the drop's body and the film's band
/// (its envelopes over r >= |u|, offset vertically by `half_px`).
pub fn render_curves(
    drop: &[[f64; 2]],
    wet: &[[f64; 2]],
    dry: &[[f64; 2]],
    cam: &Camera,
    half_px: f64,
    look: &Look,
    name: &str,
) -> (Frame, Vec<f32>) {
    let mut body = Vec::new();
    for p in drop.iter().rev() {
        body.push(cam.px(-p[0], p[1]));
    }
    for p in drop.iter().skip(1) {
        body.push(cam.px(p[0], p[1]));
    }
    for p in wet.iter().rev().skip(1) {
        body.push(cam.px(p[0], p[1]));
    }
    for p in wet.iter().skip(1).take(wet.len() - 2) {
        body.push(cam.px(-p[0], p[1]));
    }
    let mut m = wet.to_vec();
    m.extend_from_slice(&dry[1..]);
    let n = m.len();
    let (mut top, mut bottom) = (vec![m[n - 1][1]; n], vec![m[n - 1][1]; n]);
    for i in (0..n - 1).rev() {
        top[i] = top[i + 1].max(m[i][1]);
        bottom[i] = bottom[i + 1].min(m[i][1]);
    }
    let s = cam.s();
    let reach = (cam.origin.0.max(look.width as f64 - cam.origin.0) + 60.0) / s;
    let idx: Vec<usize> = (0..n).filter(|&i| m[i][0] <= reach.min(1.0)).collect();
    let hz = half_px / s;
    let mut band = Vec::new();
    for &i in idx.iter().rev() {
        band.push(cam.px(-m[i][0], top[i] + hz));
    }
    for &i in idx.iter().skip(1) {
        band.push(cam.px(m[i][0], top[i] + hz));
    }
    for &i in idx.iter().rev() {
        band.push(cam.px(m[i][0], bottom[i] - hz));
    }
    for &i in idx.iter().skip(1) {
        band.push(cam.px(-m[i][0], bottom[i] - hz));
    }
    let a = drop.last().unwrap()[0];
    let zc = 0.5 * (drop[0][1] + wet[0][1]);
    render_union(
        &[body, band],
        look,
        Some(cam.px(0.0, zc)),
        0.15 * a * s,
        name,
    )
}

fn lateral_at_col(place: &Place, x: f64, v: f64) -> f64 {
    // solve x = apex.x + rx u + dx v for u
    let t = place.tilt_deg.to_radians();
    let (dx, dy) = (t.sin(), t.cos());
    let rx = dy;
    (x - place.apex.0 - dx * v) / rx
}

fn mirror_x(p: (f64, f64), place: &Place) -> (f64, f64) {
    // reflect across the axis (lateral -> -lateral)
    let t = place.tilt_deg.to_radians();
    let (dx, dy) = (t.sin(), t.cos());
    let (rx, ry) = (dy, -dx);
    let (qx, qy) = (p.0 - place.apex.0, p.1 - place.apex.1);
    let u = qx * rx + qy * ry;
    (p.0 - 2.0 * u * rx, p.1 - 2.0 * u * ry)
}

fn clamp_rows(poly: Vec<(f64, f64)>, h: usize) -> Vec<(f64, f64)> {
    poly.into_iter()
        .map(|(x, y)| (x, y.min(h as f64 + 4.0)))
        .collect()
}

/// The profile as px from the left contact over the apex to the right one.
/// `sign` -1: z up (pendant), +1: z down (sessile).
fn side_profile(prof: &Profile, place: &Place, sign: f64) -> Vec<(f64, f64)> {
    let b = place.b_px;
    let mut out: Vec<(f64, f64)> = prof
        .pts
        .iter()
        .rev()
        .map(|&(x, z)| place.px_of(-x * b, sign * z * b))
        .collect();
    out.extend(
        prof.pts
            .iter()
            .skip(1)
            .map(|&(x, z)| place.px_of(x * b, sign * z * b)),
    );
    // thin to chords of ~0.03 px (exact enough, faster coverage)
    let mut thin = vec![out[0]];
    for p in &out[1..] {
        let l = thin.last().unwrap();
        if (p.0 - l.0).hypot(p.1 - l.1) >= 0.03 {
            thin.push(*p);
        }
    }
    if thin.last() != out.last() {
        thin.push(*out.last().unwrap());
    }
    thin
}

/// Exact area coverage of the closed polygon `poly` (frame px, pixel centres at
/// whole numbers) on a `w x h` frame.
pub fn coverage(poly: &[(f64, f64)], w: usize, h: usize) -> Vec<f64> {
    let (cw, ch) = (w + 2 * M, h + 2 * M);
    let stride = cw + 2;
    let mut acc = vec![0.0f64; stride * ch];
    let off = M as f64 + 0.5;
    let n = poly.len();
    for k in 0..n {
        let a = poly[k];
        let b = poly[(k + 1) % n];
        let clampx = |x: f64| x.clamp(0.0, cw as f64 - 1e-9);
        line(
            &mut acc,
            stride,
            ch,
            (clampx(a.0 + off), a.1 + off),
            (clampx(b.0 + off), b.1 + off),
        );
    }
    let mut out = vec![0.0; w * h];
    for j in 0..h {
        let row = (j + M) * stride;
        let mut s = 0.0;
        for c in 0..cw {
            s += acc[row + c];
            if c >= M && c < M + w {
                out[j * w + c - M] = s.abs().min(1.0);
            }
        }
    }
    out
}

fn line(acc: &mut [f64], stride: usize, ch: usize, p0: (f64, f64), p1: (f64, f64)) {
    if p0.1 == p1.1 {
        return;
    }
    let (dir, a, b) = if p0.1 < p1.1 {
        (1.0, p0, p1)
    } else {
        (-1.0, p1, p0)
    };
    let dxdy = (b.0 - a.0) / (b.1 - a.1);
    let y_lo = a.1.max(0.0);
    let y_hi = b.1.min(ch as f64);
    if y_lo >= y_hi {
        return;
    }
    for row in (y_lo.floor() as usize)..(y_hi.ceil() as usize) {
        let y0 = (row as f64).max(a.1);
        let y1 = ((row + 1) as f64).min(b.1);
        if y1 <= y0 {
            continue;
        }
        let xa = a.0 + (y0 - a.1) * dxdy;
        let xb = a.0 + (y1 - a.1) * dxdy;
        let mut ts = vec![0.0, 1.0];
        if (xb - xa).abs() > 0.0 {
            let (lo, hi) = (xa.min(xb), xa.max(xb));
            let mut k = lo.floor() + 1.0;
            while k < hi {
                ts.push((k - xa) / (xb - xa));
                k += 1.0;
            }
        }
        ts.sort_by(f64::total_cmp);
        for win in ts.windows(2) {
            let (t0, t1) = (win[0], win[1]);
            if t1 <= t0 {
                continue;
            }
            let d = dir * (y1 - y0) * (t1 - t0);
            let xm = xa + (xb - xa) * 0.5 * (t0 + t1);
            let col = xm.floor();
            let f = xm - col;
            let c = col as usize;
            acc[row * stride + c] += d * (1.0 - f);
            acc[row * stride + c + 1] += d * f;
        }
    }
}

/// Intensities: background (uneven) times the layers' transmission, a
/// bright spot, the PSF, noise, quantisation.
fn shade(
    layers: &[(Vec<f64>, f64)],
    look: &Look,
    spot_at: Option<(f64, f64)>,
    spot_r: f64,
) -> Vec<f32> {
    let (w, h) = (look.width, look.height);
    let mut img = vec![0.0f64; w * h];
    for j in 0..h {
        for i in 0..w {
            let u = i as f64 / w as f64 - 0.5;
            let v = j as f64 / h as f64 - 0.5;
            let bg = look.level * (1.0 - look.uneven * (0.6 * u + 0.8 * (u * u + v * v)));
            let mut t = 1.0;
            for (cov, dark) in layers {
                t -= cov[j * w + i] * (1.0 - dark);
            }
            let mut val = bg * t;
            if let (Some(c), true) = (spot_at, look.spot > 0.0) {
                let r2 = ((i as f64 - c.0).powi(2) + (j as f64 - c.1).powi(2)) / (spot_r * spot_r);
                // the spot lives inside the drop only (its coverage weights it)
                val += layers[0].0[j * w + i]
                    * look.spot
                    * bg
                    * (-r2).exp().min(1.0)
                    * (r2 < 9.0) as u8 as f64;
            }
            img[j * w + i] = val;
        }
    }
    let img = blur(&img, w, h, look.blur);
    let mut rng = StdRng::seed_from_u64(look.seed);
    img.iter()
        .map(|&v| {
            let mut v = v;
            if look.noise > 0.0 {
                let (u1, u2): (f64, f64) = (rng.random::<f64>().max(1e-300), rng.random::<f64>());
                v += look.noise
                    * look.level
                    * (-2.0 * u1.ln()).sqrt()
                    * (2.0 * std::f64::consts::PI * u2).cos();
            }
            let v = v.clamp(0.0, 1.0);
            (match look.bits {
                8 => (v * 255.0).round() / 255.0,
                16 => (v * 65535.0).round() / 65535.0,
                _ => v,
            }) as f32
        })
        .collect()
}

fn blur(img: &[f64], w: usize, h: usize, sigma: f64) -> Vec<f64> {
    if sigma <= 0.0 {
        return img.to_vec();
    }
    let r = (4.0 * sigma).ceil() as isize;
    let k: Vec<f64> = (-r..=r)
        .map(|d| (-(d * d) as f64 / (2.0 * sigma * sigma)).exp())
        .collect();
    let s: f64 = k.iter().sum();
    let k: Vec<f64> = k.iter().map(|v| v / s).collect();
    let mut tmp = vec![0.0; w * h];
    for j in 0..h {
        for i in 0..w {
            let mut a = 0.0;
            for (t, kv) in k.iter().enumerate() {
                let ii = (i as isize + t as isize - r).clamp(0, w as isize - 1) as usize;
                a += kv * img[j * w + ii];
            }
            tmp[j * w + i] = a;
        }
    }
    let mut out = vec![0.0; w * h];
    for j in 0..h {
        for i in 0..w {
            let mut a = 0.0;
            for (t, kv) in k.iter().enumerate() {
                let jj = (j as isize + t as isize - r).clamp(0, h as isize - 1) as usize;
                a += kv * tmp[jj * w + i];
            }
            out[j * w + i] = a;
        }
    }
    out
}

/// Distance from `p` to the polyline `poly` (brute force over a window of
/// segments found through a coarse sort by y).
pub struct Truth {
    segs: Vec<((f64, f64), (f64, f64))>,
    grid: std::collections::HashMap<(i64, i64), Vec<usize>>,
}

const CELL: f64 = 3.0;

impl Truth {
    pub fn new(poly: &[(f64, f64)]) -> Truth {
        let mut grid: std::collections::HashMap<(i64, i64), Vec<usize>> = Default::default();
        let segs: Vec<_> = poly
            .windows(2)
            .filter(|w| w[0].0.is_finite() && w[1].0.is_finite())
            .map(|w| (w[0], w[1]))
            .collect();
        for (k, s) in segs.iter().enumerate() {
            let c = (
                (s.0 .0 / CELL).floor() as i64,
                (s.0 .1 / CELL).floor() as i64,
            );
            grid.entry(c).or_default().push(k);
        }
        Truth { segs, grid }
    }
    pub fn distance(&self, p: (f64, f64)) -> f64 {
        let c = ((p.0 / CELL).floor() as i64, (p.1 / CELL).floor() as i64);
        let mut best = f64::INFINITY;
        for di in -2..=2 {
            for dj in -2..=2 {
                if let Some(v) = self.grid.get(&(c.0 + di, c.1 + dj)) {
                    for &k in v {
                        best = best.min(seg_dist(p, self.segs[k]));
                    }
                }
            }
        }
        best
    }
}

fn seg_dist(p: (f64, f64), s: ((f64, f64), (f64, f64))) -> f64 {
    let (a, b) = s;
    let (vx, vy) = (b.0 - a.0, b.1 - a.1);
    let l2 = vx * vx + vy * vy;
    let t = if l2 > 0.0 {
        (((p.0 - a.0) * vx + (p.1 - a.1) * vy) / l2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    ((p.0 - a.0 - t * vx).powi(2) + (p.1 - a.1 - t * vy).powi(2)).sqrt()
}
