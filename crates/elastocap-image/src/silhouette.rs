//! The drop's silhouette as a binary mask: the dark class of the flattened
//! frame (lightly smoothed against sensor noise), its connected pieces
//! large enough to be an object, and their holes filled — the bright spot a
//! lit drop shows inside is a hole, so it never becomes an edge.

/// One kept dark piece of the frame.
#[derive(Clone, Debug, PartialEq)]
pub struct Piece {
    /// Its area in px (holes included).
    pub area: usize,
    /// Bounding box: first and last column, first and last row.
    pub bbox: [usize; 4],
    /// Whether it reaches the top, bottom, left and right frame edge.
    pub touches: [bool; 4],
}

/// The silhouette mask (1 = object) and its pieces.
#[derive(Clone, Debug)]
pub struct Silhouette {
    /// Row-major mask, `1` inside an object.
    pub mask: Vec<u8>,
    /// Width in px.
    pub width: usize,
    /// Height in px.
    pub height: usize,
    /// The kept pieces, largest first.
    pub pieces: Vec<Piece>,
}

/// Pieces smaller than this fraction of the largest are noise.
const MIN_FRACTION: f64 = 0.004;
/// ... or than this many px.
const MIN_AREA: usize = 40;

/// The silhouette of the pixels of `img` (flattened) below `threshold`.
pub fn silhouette(img: &[f32], w: usize, h: usize, threshold: f32) -> Silhouette {
    let smooth = binomial3(img, w, h);
    // runs of dark pixels, row by row
    let mut dark = Runs::new(h);
    for j in 0..h {
        let row = &smooth[j * w..(j + 1) * w];
        let mut i = 0;
        while i < w {
            if row[i] < threshold {
                let s = i;
                while i < w && row[i] < threshold {
                    i += 1;
                }
                dark.push(j, s, i);
            } else {
                i += 1;
            }
        }
        dark.end_row();
    }
    // 4-connected dark pieces; keep the large ones
    let (dl, count) = dark.label(false);
    let mut pieces: Vec<Piece> = (0..count)
        .map(|_| Piece {
            area: 0,
            bbox: [usize::MAX, 0, usize::MAX, 0],
            touches: [false; 4],
        })
        .collect();
    for (r, &l) in dark.runs.iter().zip(&dl) {
        let p = &mut pieces[l as usize];
        p.area += r.2 - r.1;
        p.bbox = [
            p.bbox[0].min(r.1),
            p.bbox[1].max(r.2 - 1),
            p.bbox[2].min(r.0),
            p.bbox[3].max(r.0),
        ];
    }
    let largest = pieces.iter().map(|p| p.area).max().unwrap_or(0);
    let min_area = MIN_AREA.max((MIN_FRACTION * largest as f64) as usize);
    let keep: Vec<bool> = pieces.iter().map(|p| p.area >= min_area).collect();
    let mut mask = vec![0u8; w * h];
    let mut kept = Runs::new(h);
    for j in 0..h {
        for (k, r) in dark.row(j) {
            if keep[dl[k] as usize] {
                kept.push(j, r.1, r.2);
                mask[j * w + r.1..j * w + r.2].fill(1);
            }
        }
        kept.end_row();
    }
    // holes: background pieces (8-connected) that do not reach the border
    let mut back = Runs::new(h);
    for j in 0..h {
        let mut i = 0;
        for (_, r) in kept.row(j) {
            if r.1 > i {
                back.push(j, i, r.1);
            }
            i = r.2;
        }
        if i < w {
            back.push(j, i, w);
        }
        back.end_row();
    }
    let (bl, bcount) = back.label(true);
    let mut outside = vec![false; bcount];
    for (r, &l) in back.runs.iter().zip(&bl) {
        if r.0 == 0 || r.0 == h - 1 || r.1 == 0 || r.2 == w {
            outside[l as usize] = true;
        }
    }
    for (r, &l) in back.runs.iter().zip(&bl) {
        if !outside[l as usize] {
            mask[r.0 * w + r.1..r.0 * w + r.2].fill(1);
        }
    }
    let mut pieces: Vec<Piece> = pieces
        .into_iter()
        .zip(&keep)
        .filter(|(_, k)| **k)
        .map(|(p, _)| p)
        .collect();
    for p in &mut pieces {
        p.touches = [
            p.bbox[2] == 0,
            p.bbox[3] == h - 1,
            p.bbox[0] == 0,
            p.bbox[1] == w - 1,
        ];
    }
    pieces.sort_by(|a, b| b.area.cmp(&a.area).then(a.bbox.cmp(&b.bbox)));
    Silhouette {
        mask,
        width: w,
        height: h,
        pieces,
    }
}

/// Runs of pixels `(row, first column, end column)`, by row.
struct Runs {
    runs: Vec<(usize, usize, usize)>,
    /// Index of each row's first run (and one past the last row's).
    starts: Vec<usize>,
}

impl Runs {
    fn new(h: usize) -> Runs {
        let mut starts = Vec::with_capacity(h + 1);
        starts.push(0);
        Runs {
            runs: Vec::new(),
            starts,
        }
    }
    fn push(&mut self, j: usize, a: usize, b: usize) {
        self.runs.push((j, a, b));
    }
    fn end_row(&mut self) {
        self.starts.push(self.runs.len());
    }
    fn row(&self, j: usize) -> impl Iterator<Item = (usize, &(usize, usize, usize))> {
        (self.starts[j]..self.starts[j + 1]).map(move |k| (k, &self.runs[k]))
    }
    /// Label the runs' connected pieces (4- or, `eight`, 8-connected) by
    /// union–find over overlapping runs of adjacent rows.
    fn label(&self, eight: bool) -> (Vec<u32>, usize) {
        let n = self.runs.len();
        let mut parent: Vec<u32> = (0..n as u32).collect();
        fn find(parent: &mut [u32], mut x: u32) -> u32 {
            while parent[x as usize] != x {
                let p = parent[x as usize];
                parent[x as usize] = parent[p as usize];
                x = p;
            }
            x
        }
        let grow = eight as usize;
        for j in 1..self.starts.len() - 1 {
            let (mut a, a_end) = (self.starts[j - 1], self.starts[j]);
            for k in self.starts[j]..self.starts[j + 1] {
                let r = self.runs[k];
                // runs of the row above that overlap [r.1 - grow, r.2 + grow)
                while a < a_end && self.runs[a].2 + grow <= r.1 {
                    a += 1;
                }
                let mut b = a;
                while b < a_end && self.runs[b].1 < r.2 + grow {
                    let (x, y) = (find(&mut parent, k as u32), find(&mut parent, b as u32));
                    if x != y {
                        let (lo, hi) = if x < y { (x, y) } else { (y, x) };
                        parent[hi as usize] = lo;
                    }
                    b += 1;
                }
            }
        }
        let mut lab = vec![u32::MAX; n];
        let mut count = 0u32;
        for k in 0..n {
            let r = find(&mut parent, k as u32) as usize;
            if lab[r] == u32::MAX {
                lab[r] = count;
                count += 1;
            }
            lab[k] = lab[r];
        }
        (lab, count as usize)
    }
}

/// The 3x3 binomial smoothing ([1 2 1] / 4 in each direction).
fn binomial3(img: &[f32], w: usize, h: usize) -> Vec<f32> {
    let mut tmp = vec![0f32; w * h];
    for j in 0..h {
        let r = &img[j * w..(j + 1) * w];
        let o = &mut tmp[j * w..(j + 1) * w];
        for i in 0..w {
            let l = r[i.saturating_sub(1)];
            let rr = r[(i + 1).min(w - 1)];
            o[i] = 0.25 * (l + rr) + 0.5 * r[i];
        }
    }
    let mut out = vec![0f32; w * h];
    for j in 0..h {
        let up = j.saturating_sub(1) * w;
        let dn = (j + 1).min(h - 1) * w;
        let c = j * w;
        for i in 0..w {
            out[c + i] = 0.25 * (tmp[up + i] + tmp[dn + i]) + 0.5 * tmp[c + i];
        }
    }
    out
}
