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
    let dark: Vec<bool> = smooth.iter().map(|&v| v < threshold).collect();
    // 4-connected dark pieces
    let mut label = vec![u32::MAX; w * h];
    let mut areas: Vec<usize> = Vec::new();
    let mut stack = Vec::new();
    for start in 0..w * h {
        if !dark[start] || label[start] != u32::MAX {
            continue;
        }
        let id = areas.len() as u32;
        let mut area = 0;
        label[start] = id;
        stack.push(start);
        while let Some(p) = stack.pop() {
            area += 1;
            let (i, j) = (p % w, p / w);
            let mut visit = |q: usize| {
                if dark[q] && label[q] == u32::MAX {
                    label[q] = id;
                    stack.push(q);
                }
            };
            if i > 0 {
                visit(p - 1);
            }
            if i + 1 < w {
                visit(p + 1);
            }
            if j > 0 {
                visit(p - w);
            }
            if j + 1 < h {
                visit(p + w);
            }
        }
        areas.push(area);
    }
    let largest = areas.iter().copied().max().unwrap_or(0);
    let min_area = MIN_AREA.max((MIN_FRACTION * largest as f64) as usize);
    let keep: Vec<bool> = areas.iter().map(|&a| a >= min_area).collect();
    let mut mask: Vec<u8> = label
        .iter()
        .map(|&l| (l != u32::MAX && keep[l as usize]) as u8)
        .collect();
    fill_holes(&mut mask, w, h);
    let pieces = pieces(&mask, w, h);
    Silhouette {
        mask,
        width: w,
        height: h,
        pieces,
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

/// Set to 1 every background pixel not 8-connected to the frame's border.
fn fill_holes(mask: &mut [u8], w: usize, h: usize) {
    let mut outside = vec![false; w * h];
    let mut stack = Vec::new();
    for i in 0..w {
        for j in [0, h - 1] {
            stack.push(j * w + i);
        }
    }
    for j in 0..h {
        for i in [0, w - 1] {
            stack.push(j * w + i);
        }
    }
    while let Some(p) = stack.pop() {
        if mask[p] == 1 || outside[p] {
            continue;
        }
        outside[p] = true;
        let (i, j) = ((p % w) as isize, (p / w) as isize);
        for dj in -1..=1isize {
            for di in -1..=1isize {
                let (a, b) = (i + di, j + dj);
                if a >= 0 && b >= 0 && (a as usize) < w && (b as usize) < h {
                    let q = b as usize * w + a as usize;
                    if mask[q] == 0 && !outside[q] {
                        stack.push(q);
                    }
                }
            }
        }
    }
    for (m, o) in mask.iter_mut().zip(&outside) {
        if !o {
            *m = 1;
        }
    }
}

fn pieces(mask: &[u8], w: usize, h: usize) -> Vec<Piece> {
    let mut seen = vec![false; w * h];
    let mut out = Vec::new();
    let mut stack = Vec::new();
    for start in 0..w * h {
        if mask[start] == 0 || seen[start] {
            continue;
        }
        let mut p = Piece {
            area: 0,
            bbox: [usize::MAX, 0, usize::MAX, 0],
            touches: [false; 4],
        };
        seen[start] = true;
        stack.push(start);
        while let Some(q) = stack.pop() {
            let (i, j) = (q % w, q / w);
            p.area += 1;
            p.bbox = [p.bbox[0].min(i), p.bbox[1].max(i), p.bbox[2].min(j), p.bbox[3].max(j)];
            let mut visit = |r: usize| {
                if mask[r] == 1 && !seen[r] {
                    seen[r] = true;
                    stack.push(r);
                }
            };
            if i > 0 {
                visit(q - 1);
            }
            if i + 1 < w {
                visit(q + 1);
            }
            if j > 0 {
                visit(q - w);
            }
            if j + 1 < h {
                visit(q + w);
            }
        }
        p.touches = [p.bbox[2] == 0, p.bbox[3] == h - 1, p.bbox[0] == 0, p.bbox[1] == w - 1];
        out.push(p);
    }
    out.sort_by(|a, b| b.area.cmp(&a.area));
    out
}
