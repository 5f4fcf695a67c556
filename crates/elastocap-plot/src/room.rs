//! Free room on the page: an occupancy grid of what is drawn (curves,
//! reference lines, the frame, placed texts) at a fine resolution, with a
//! summed-area table so that "is this box free?" costs four look-ups. Labels
//! and legends are placed by scanning candidate boxes against it.

/// Grid cell size, points.
const RES: f64 = 0.5;

/// An occupancy grid over the page.
#[derive(Debug, Clone)]
pub(crate) struct Room {
    w: usize,
    h: usize,
    cells: Vec<u8>,
    sat: Vec<u32>,
    dirty: bool,
}

impl Room {
    /// An empty grid over a page `width` x `height` points.
    pub fn new(width: f64, height: f64) -> Room {
        let w = (width / RES).ceil().max(1.0) as usize + 1;
        let h = (height / RES).ceil().max(1.0) as usize + 1;
        Room {
            w,
            h,
            cells: vec![0; w * h],
            sat: vec![0; (w + 1) * (h + 1)],
            dirty: true,
        }
    }

    fn cell(&self, x: f64, y: f64) -> (isize, isize) {
        ((x / RES).floor() as isize, (y / RES).floor() as isize)
    }

    fn set(&mut self, i: isize, j: isize) {
        if i >= 0 && j >= 0 && (i as usize) < self.w && (j as usize) < self.h {
            self.cells[j as usize * self.w + i as usize] = 1;
        }
    }

    /// Marks everything within `half` points of the segment `a`–`b`.
    pub fn segment(&mut self, a: [f64; 2], b: [f64; 2], half: f64) {
        if !(a.iter().chain(&b).all(|v| v.is_finite())) {
            return;
        }
        self.dirty = true;
        let len = (b[0] - a[0]).hypot(b[1] - a[1]);
        let steps = ((len / (RES * 0.5)).ceil() as usize).clamp(1, 1_000_000);
        let r = half.max(0.0);
        for k in 0..=steps {
            let t = k as f64 / steps as f64;
            let p = [a[0] + (b[0] - a[0]) * t, a[1] + (b[1] - a[1]) * t];
            let (i0, j0) = self.cell(p[0] - r, p[1] - r);
            let (i1, j1) = self.cell(p[0] + r, p[1] + r);
            for j in j0..=j1 {
                for i in i0..=i1 {
                    self.set(i, j);
                }
            }
        }
    }

    /// Marks a polyline.
    pub fn polyline(&mut self, pts: &[[f64; 2]], half: f64) {
        for w in pts.windows(2) {
            self.segment(w[0], w[1], half);
        }
        if pts.len() == 1 {
            self.segment(pts[0], pts[0], half);
        }
    }

    /// Marks a box.
    pub fn rect(&mut self, r: [f64; 4]) {
        self.dirty = true;
        let (i0, j0) = self.cell(r[0], r[1]);
        let (i1, j1) = self.cell(r[2], r[3]);
        for j in j0..=j1 {
            for i in i0..=i1 {
                self.set(i, j);
            }
        }
    }

    fn update(&mut self) {
        if !self.dirty {
            return;
        }
        let w1 = self.w + 1;
        for j in 0..self.h {
            let mut row = 0u32;
            for i in 0..self.w {
                row += u32::from(self.cells[j * self.w + i]);
                self.sat[(j + 1) * w1 + i + 1] = self.sat[j * w1 + i + 1] + row;
            }
        }
        self.dirty = false;
    }

    /// Whether no marked cell touches the box `r`.
    pub fn free(&mut self, r: [f64; 4]) -> bool {
        self.update();
        let (i0, j0) = self.cell(r[0], r[1]);
        let (i1, j1) = self.cell(r[2], r[3]);
        let clamp = |v: isize, n: usize| v.clamp(0, n as isize - 1) as usize;
        if i1 < 0 || j1 < 0 || i0 >= self.w as isize || j0 >= self.h as isize {
            return true;
        }
        let (i0, i1) = (clamp(i0, self.w), clamp(i1, self.w));
        let (j0, j1) = (clamp(j0, self.h), clamp(j1, self.h));
        let w1 = self.w + 1;
        let s = |i: usize, j: usize| self.sat[j * w1 + i];
        let n = s(i1 + 1, j1 + 1) + s(i0, j0) - s(i0, j1 + 1) - s(i1 + 1, j0);
        n == 0
    }
}

/// `r` grown by `d` on every side.
pub(crate) fn grow(r: [f64; 4], d: f64) -> [f64; 4] {
    [r[0] - d, r[1] - d, r[2] + d, r[3] + d]
}

/// Whether two boxes overlap (touching edges do not).
pub(crate) fn overlaps(a: [f64; 4], b: [f64; 4]) -> bool {
    a[0] < b[2] && b[0] < a[2] && a[1] < b[3] && b[1] < a[3]
}

/// Shortest distance from point `p` to box `r` (0 inside).
pub(crate) fn distance(p: [f64; 2], r: [f64; 4]) -> f64 {
    let dx = (r[0] - p[0]).max(0.0).max(p[0] - r[2]);
    let dy = (r[1] - p[1]).max(0.0).max(p[1] - r[3]);
    dx.hypot(dy)
}

/// The point of box `r` nearest `p`.
pub(crate) fn nearest(p: [f64; 2], r: [f64; 4]) -> [f64; 2] {
    [p[0].clamp(r[0], r[2]), p[1].clamp(r[1], r[3])]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn marked_segments_block_boxes_they_cross() {
        let mut room = Room::new(100.0, 100.0);
        room.segment([10.0, 50.0], [90.0, 50.0], 0.5);
        assert!(!room.free([40.0, 45.0, 60.0, 55.0]));
        assert!(room.free([40.0, 10.0, 60.0, 40.0]));
        assert!(room.free([40.0, 52.0, 60.0, 60.0]));
        room.rect([0.0, 0.0, 5.0, 5.0]);
        assert!(!room.free([4.0, 4.0, 8.0, 8.0]));
        assert!(room.free([200.0, 200.0, 210.0, 210.0]));
        assert!(overlaps([0.0, 0.0, 2.0, 2.0], [1.0, 1.0, 3.0, 3.0]));
        assert!(!overlaps([0.0, 0.0, 1.0, 1.0], [1.0, 0.0, 2.0, 1.0]));
        assert_eq!(distance([0.0, 0.0], [3.0, 4.0, 5.0, 6.0]), 5.0);
    }
}
