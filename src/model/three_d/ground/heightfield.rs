//! Uneven ground from a grid of heights: parry3d's `HeightField` (two flat
//! triangles per cell), queried for the point of the ground nearest each
//! foot's centre. That nearest point gives the foot's contact point, its
//! depth and its normal in one query, and the normal turns smoothly as a
//! foot rolls over a ridge or an edge between cells (the set of points at
//! a foot's radius from the ground is smooth where the ground is not). The
//! query descends a pyramid of block heights rather than visiting every
//! cell under the foot, so a finer grid costs a foot little more.

use super::Touch;
use crate::description::terrain;
use parry3d_f64::math::{Pose, Rotation, Vector};
use parry3d_f64::query::{PointProjection, PointQuery};
use parry3d_f64::shape::{HeightField, SharedShape};
use parry3d_f64::utils::Array2;
use smallvec::SmallVec;
use std::sync::{Arc, OnceLock};

/// The spacing the body's hull meets a finer grid at on the rigid ground
/// (m): a copy of the same surface sampled this coarse (see
/// [`HeightMap::hull_shape`]); the shipped grids' own.
pub const HULL_SPACING_M: f64 = 0.25;

/// A heightfield in the world frame (z up).
#[derive(Debug, Clone)]
pub struct HeightMap {
    /// parry's heightfield is y-up and centred on its origin: its local
    /// frame is (world y - cy, world z, world x - cx), a rotation. Shared,
    /// so that every landing's collider is this grid, not a copy of it.
    field: Arc<HeightField>,
    centre: [f64; 2],
    /// x from, x to, y from, y to (m).
    pub extent: [f64; 4],
    /// The file it was built from.
    pub source: Arc<terrain::Heightfield>,
    /// The grid's heights, least and most, over blocks of 2^k cells: what
    /// lets a foot's query skip every block out of its reach.
    pyramid: Arc<Pyramid>,
    /// The grid sampled at [`HULL_SPACING_M`] for the hull, made once.
    hull: Arc<OnceLock<Arc<HeightField>>>,
    /// Whether every height lies on one plane, to [`PLANAR_M`].
    planar: bool,
}

/// How far from vertical a disc's axis must be for the grid under its
/// face to be looked for (the z of its unit axis: 78 degrees of tilt).
pub const DISC_FACING: f64 = 0.2;

/// How near one plane every height of a flat grid or a ramp lies (m).
const PLANAR_M: f64 = 1e-6;

/// Least and most height over blocks of cells, level k's blocks 2^k cells
/// on a side; the top level is one block. Level 0, the cells themselves,
/// is read from the heights when needed rather than stored (a 4096 x 4096
/// grid's cells would take 256 MB more). Each block from level 2 up also
/// keeps a slab: a plane and how far the block's heights stray from it
/// (level 1's is formed from its nine heights when asked), which bounds a
/// sloping block far tighter than its box: on a ramp the box of every
/// block the foot's sphere reaches pokes up toward it by the slope times
/// the block's size, so the boxes alone let a foot visit cells as 1 /
/// spacing (242 at 2 mm).
#[derive(Debug)]
struct Pyramid {
    /// Cells along parry's i (rows, its z) and j (columns, its x).
    cells: (usize, usize),
    /// The grid's first corner and cell size in parry's x and z.
    origin: (f64, f64),
    cell: (f64, f64),
    /// Levels 1 and up.
    levels: Vec<Level>,
}

#[derive(Debug)]
struct Level {
    /// Blocks along i and j.
    rows: usize,
    cols: usize,
    /// Per block, row-major.
    lo: Vec<f64>,
    hi: Vec<f64>,
    /// Per block, its slab (empty on level 1).
    slabs: Vec<Slab>,
}

/// Heights within `stray` (m, vertically) of the plane through
/// `(centre x, height, centre z)` with slopes `slope` (dy/dx, dy/dz).
#[derive(Debug, Clone, Copy, Default)]
struct Slab {
    slope: (f64, f64),
    height: f64,
    stray: f64,
}

impl Slab {
    /// The plane's height at (x, z), the block's centre at (cx, cz).
    fn at(&self, (cx, cz): (f64, f64), x: f64, z: f64) -> f64 {
        self.height + self.slope.0 * (x - cx) + self.slope.1 * (z - cz)
    }

    /// Squared distance from `c` to any point of the slab over the
    /// footprint `x` by `z` (centre `centre`), a lower bound: c's distance
    /// across the plane, less the slab's half-thickness, and from c's foot
    /// on the plane to the footprint along the ground, less how far the
    /// thickness shifts it.
    fn bound(&self, c: Vector, centre: (f64, f64), x: (f64, f64), z: (f64, f64)) -> f64 {
        let (ax, az) = self.slope;
        let norm = (1.0 + ax * ax + az * az).sqrt();
        let (cos, sin) = (1.0 / norm, (ax * ax + az * az).sqrt() / norm);
        let across = (c.y - self.at(centre, c.x, c.z)) * cos;
        let gap_across = (across.abs() - self.stray * cos).max(0.0);
        // c's foot on the plane: c less `across` along the normal
        // (-ax, 1, -az) / norm.
        let (fx, fz) = (c.x + across * ax * cos, c.z + across * az * cos);
        let (gx, gz) = (gap(fx, x), gap(fz, z));
        let along = ((gx * gx + gz * gz).sqrt() - self.stray * sin * cos).max(0.0);
        gap_across * gap_across + along * along
    }
}

/// How far `v` lies outside the interval `(from, to)` (0 inside it).
fn gap(v: f64, (from, to): (f64, f64)) -> f64 {
    (from - v).max(v - to).max(0.0)
}

/// A slab's margin over the rounding of its fit (m).
const SLAB_MARGIN_M: f64 = 1e-9;

impl Pyramid {
    fn new(field: &HeightField) -> Pyramid {
        let h = field.heights();
        let cells = (h.nrows() - 1, h.ncols() - 1);
        let (rows, cols) = (cells.0.div_ceil(2), cells.1.div_ceil(2));
        let (mut lo, mut hi) = (
            Vec::with_capacity(rows * cols),
            Vec::with_capacity(rows * cols),
        );
        for bi in 0..rows {
            for bj in 0..cols {
                let (mut l, mut u) = (f64::INFINITY, f64::NEG_INFINITY);
                for i in 2 * bi..=(2 * bi + 2).min(cells.0) {
                    for j in 2 * bj..=(2 * bj + 2).min(cells.1) {
                        l = l.min(h[(i, j)]);
                        u = u.max(h[(i, j)]);
                    }
                }
                lo.push(l);
                hi.push(u);
            }
        }
        let mut pyramid = Pyramid {
            cells,
            origin: (field.x_at(0), field.z_at(0)),
            cell: (field.cell_width(), field.cell_height()),
            levels: vec![Level {
                rows,
                cols,
                lo,
                hi,
                slabs: Vec::new(),
            }],
        };
        while let Some(below) = pyramid.levels.last().filter(|l| l.rows > 1 || l.cols > 1) {
            let level = pyramid.levels.len() + 1;
            let (rows, cols) = (below.rows.div_ceil(2), below.cols.div_ceil(2));
            let (mut lo, mut hi) = (
                vec![f64::INFINITY; rows * cols],
                vec![f64::NEG_INFINITY; rows * cols],
            );
            for i in 0..below.rows {
                for j in 0..below.cols {
                    let (from, to) = (i * below.cols + j, (i / 2) * cols + j / 2);
                    lo[to] = lo[to].min(below.lo[from]);
                    hi[to] = hi[to].max(below.hi[from]);
                }
            }
            let slabs = (0..rows * cols)
                .map(|k| {
                    let (i, j) = (k / cols, k % cols);
                    let mut children = [(0, 0, Slab::default()); 4];
                    let mut n = 0;
                    for (ci, cj) in pyramid.children(level, i, j) {
                        children[n] = (ci, cj, pyramid.slab(h, level - 1, ci, cj));
                        n += 1;
                    }
                    pyramid.merge(level, i, j, &children[..n])
                })
                .collect();
            pyramid.levels.push(Level {
                rows,
                cols,
                lo,
                hi,
                slabs,
            });
        }
        pyramid
    }

    /// Block (i, j) at `level`: its centre and its extent in parry's x and z.
    fn footprint(&self, level: usize, i: usize, j: usize) -> ((f64, f64), (f64, f64), (f64, f64)) {
        let size = (1usize << level) as f64;
        let x = (
            self.origin.0 + j as f64 * size * self.cell.0,
            self.origin.0 + (j + 1) as f64 * size * self.cell.0,
        );
        let z = (
            self.origin.1 + i as f64 * size * self.cell.1,
            self.origin.1 + (i + 1) as f64 * size * self.cell.1,
        );
        ((0.5 * (x.0 + x.1), 0.5 * (z.0 + z.1)), x, z)
    }

    /// Vertex (i, j) of the cells: where it is in parry's x and z.
    fn vertex(&self, i: usize, j: usize) -> (f64, f64) {
        (
            self.origin.0 + j as f64 * self.cell.0,
            self.origin.1 + i as f64 * self.cell.1,
        )
    }

    /// Block (i, j)'s slab at `level` (1 and up): level 1's through its
    /// corner heights, straying by the most any of its nine does.
    fn slab(&self, heights: &Array2<f64>, level: usize, i: usize, j: usize) -> Slab {
        if level > 1 {
            return self.levels[level - 1].slabs[self.levels[level - 1].cols * i + j];
        }
        let (i0, i1) = (2 * i, (2 * i + 2).min(self.cells.0));
        let (j0, j1) = (2 * j, (2 * j + 2).min(self.cells.1));
        let (x, z) = (
            |j: usize| self.vertex(0, j).0,
            |i: usize| self.vertex(i, 0).1,
        );
        let h = |i: usize, j: usize| heights[(i, j)];
        let slope = (
            (h(i0, j1) + h(i1, j1) - h(i0, j0) - h(i1, j0)) / (2.0 * (x(j1) - x(j0))),
            (h(i1, j0) + h(i1, j1) - h(i0, j0) - h(i0, j1)) / (2.0 * (z(i1) - z(i0))),
        );
        let (centre, ..) = self.footprint(1, i, j);
        let mean = 0.25 * (h(i0, j0) + h(i0, j1) + h(i1, j0) + h(i1, j1));
        let height = mean
            - slope.0 * (0.5 * (x(j0) + x(j1)) - centre.0)
            - slope.1 * (0.5 * (z(i0) + z(i1)) - centre.1);
        let mut slab = Slab {
            slope,
            height,
            stray: 0.0,
        };
        let mut stray: f64 = 0.0;
        for a in i0..=i1 {
            for b in j0..=j1 {
                stray = stray.max((h(a, b) - slab.at(centre, x(b), z(a))).abs());
            }
        }
        slab.stray = stray + SLAB_MARGIN_M;
        slab
    }

    /// Block (i, j)'s slab at `level` from its children's: their mean
    /// plane, straying by the most a child's plane strays from it at the
    /// child's corners (planes differ most at corners), plus the child's.
    fn merge(&self, level: usize, i: usize, j: usize, children: &[(usize, usize, Slab)]) -> Slab {
        let (centre, ..) = self.footprint(level, i, j);
        let n = children.len() as f64;
        let mut slab = Slab {
            slope: (
                children.iter().map(|c| c.2.slope.0).sum::<f64>() / n,
                children.iter().map(|c| c.2.slope.1).sum::<f64>() / n,
            ),
            height: 0.0,
            stray: 0.0,
        };
        slab.height = children
            .iter()
            .map(|&(ci, cj, c)| c.at(self.footprint(level - 1, ci, cj).0, centre.0, centre.1))
            .sum::<f64>()
            / n;
        let stray = children
            .iter()
            .map(|&(ci, cj, c)| {
                let (at, x, z) = self.footprint(level - 1, ci, cj);
                [(x.0, z.0), (x.0, z.1), (x.1, z.0), (x.1, z.1)]
                    .into_iter()
                    .map(|(px, pz)| (c.at(at, px, pz) - slab.at(centre, px, pz)).abs())
                    .fold(0.0, f64::max)
                    + c.stray
            })
            .fold(0.0, f64::max);
        slab.stray = stray + SLAB_MARGIN_M;
        slab
    }

    /// The top level: one block.
    fn top(&self) -> usize {
        self.levels.len()
    }

    /// Blocks along i and j at `level`.
    fn size(&self, level: usize) -> (usize, usize) {
        match level {
            0 => self.cells,
            _ => (self.levels[level - 1].rows, self.levels[level - 1].cols),
        }
    }

    /// Block (i, j)'s children at `level - 1`: up to four, where the grid
    /// ends.
    fn children(&self, level: usize, i: usize, j: usize) -> impl Iterator<Item = (usize, usize)> {
        let (rows, cols) = self.size(level - 1);
        (2 * i..(2 * i + 2).min(rows))
            .flat_map(move |ci| (2 * j..(2 * j + 2).min(cols)).map(move |cj| (ci, cj)))
    }

    /// Block (i, j)'s children at `level - 1` onto a search's stack with
    /// their bounds, those `bound` keeps only, the least bound last (taken
    /// off first).
    fn push_children(
        &self,
        stack: &mut impl Extend<(f64, usize, usize, usize)>,
        level: usize,
        i: usize,
        j: usize,
        mut bound: impl FnMut(usize, usize) -> Option<f64>,
    ) {
        let mut children = [(0.0, 0, 0); 4];
        let mut n = 0;
        for (ci, cj) in self.children(level, i, j) {
            if let Some(b) = bound(ci, cj) {
                children[n] = (b, ci, cj);
                n += 1;
            }
        }
        children[..n].sort_by(|a, b| b.0.total_cmp(&a.0));
        stack.extend(
            children[..n]
                .iter()
                .map(|&(b, ci, cj)| (b, level - 1, ci, cj)),
        );
    }

    /// Least and most height of block (i, j) at `level`.
    fn range(&self, heights: &Array2<f64>, level: usize, i: usize, j: usize) -> (f64, f64) {
        if level == 0 {
            let corners = [
                heights[(i, j)],
                heights[(i + 1, j)],
                heights[(i, j + 1)],
                heights[(i + 1, j + 1)],
            ];
            return (
                corners.into_iter().fold(f64::INFINITY, f64::min),
                corners.into_iter().fold(f64::NEG_INFINITY, f64::max),
            );
        }
        let l = &self.levels[level - 1];
        let k = l.cols * i + j;
        (l.lo[k], l.hi[k])
    }
}

/// Whether every height lies on the plane through the grid's three
/// corners (rows of x, one per y), to [`PLANAR_M`].
fn planar(heights: &[Vec<f64>]) -> bool {
    let (ny, nx) = (heights.len(), heights[0].len());
    let z0 = heights[0][0];
    let rise_x = (heights[0][nx - 1] - z0) / (nx - 1) as f64;
    let rise_y = (heights[ny - 1][0] - z0) / (ny - 1) as f64;
    heights.iter().enumerate().all(|(j, row)| {
        row.iter()
            .enumerate()
            .all(|(i, z)| (z - z0 - rise_x * i as f64 - rise_y * j as f64).abs() <= PLANAR_M)
    })
}

impl PartialEq for HeightMap {
    fn eq(&self, other: &Self) -> bool {
        self.source == other.source
    }
}

impl HeightMap {
    pub fn new(source: Arc<terrain::Heightfield>) -> HeightMap {
        let (nx, ny) = source.size();
        let extent = source.extent();
        let centre = [0.5 * (extent[0] + extent[1]), 0.5 * (extent[2] + extent[3])];
        // parry's rows run along its z (world x), its columns along its x
        // (world y), column-major: exactly the file's rows laid end to end.
        let heights = Array2::new(nx, ny, source.heights_m.concat());
        let scale = Vector::new(extent[3] - extent[2], 1.0, extent[1] - extent[0]);
        let field = HeightField::new(heights, scale);
        HeightMap {
            pyramid: Arc::new(Pyramid::new(&field)),
            field: Arc::new(field),
            centre,
            extent,
            planar: planar(&source.heights_m),
            source,
            hull: Arc::default(),
        }
    }

    /// Whether the grid is one plane (flat, or a ramp), to a micrometre:
    /// then the body's hull meets it along its lowest line alone.
    pub fn is_planar(&self) -> bool {
        self.planar
    }

    /// The grid's greatest height (m): nothing above it touches it.
    pub fn top_m(&self) -> f64 {
        let pyramid = &*self.pyramid;
        pyramid.range(self.field.heights(), pyramid.top(), 0, 0).1
    }

    /// The point of the grid nearest local point `c` within `max_dist`, and
    /// how many cells were looked into. parry's own query looks into every
    /// cell within `max_dist` of `c` across, (2 max_dist / spacing)^2 of
    /// them; this one descends the pyramid nearest block first and skips
    /// every block farther than the nearest point found so far, so that on
    /// smooth ground its cost does not grow as the grid gets finer. Each
    /// cell's two triangles are parry's, and so is the projection on them.
    fn nearest(&self, c: Vector, max_dist: f64) -> (Option<PointProjection>, usize) {
        let f = &*self.field;
        let (pyramid, heights) = (&*self.pyramid, f.heights());
        let top = pyramid.top();
        // Squared distance from c to block (level, i, j), a lower bound:
        // to its box, and from level 1 up to its slab, asked only where the
        // box leaves the block within `reach` (squared).
        let bound = |level: usize, i: usize, j: usize, reach: f64| {
            let (lo, hi) = pyramid.range(heights, level, i, j);
            let (centre, x, z) = pyramid.footprint(level, i, j);
            let (dx, dy, dz) = (gap(c.x, x), gap(c.y, (lo, hi)), gap(c.z, z));
            let to_box = dx * dx + dy * dy + dz * dz;
            if level == 0 || to_box > reach {
                return to_box;
            }
            to_box.max(pyramid.slab(heights, level, i, j).bound(c, centre, x, z))
        };
        let mut best = (max_dist * max_dist, None);
        let mut cells = 0;
        // Blocks to visit with their bounds: a block farther than the
        // nearest point found by the time it comes off is skipped, and one
        // farther than it when it goes on is never put on.
        let mut stack = vec![(bound(top, 0, 0, best.0), top, 0, 0)];
        while let Some((near, level, i, j)) = stack.pop() {
            if near > best.0 {
                continue;
            }
            if level == 0 {
                cells += 1;
                let (a, b) = f.triangles_at(i, j);
                for t in [a, b].into_iter().flatten() {
                    let p = t.project_local_point(c, false);
                    let d2 = (c - p.point).length_squared();
                    // As parry's: the first of equals, and one at max_dist.
                    if d2 < best.0 || (best.1.is_none() && d2 == best.0) {
                        best = (d2, Some(p));
                    }
                }
                continue;
            }
            pyramid.push_children(&mut stack, level, i, j, |ci, cj| {
                Some(bound(level - 1, ci, cj, best.0)).filter(|&near| near <= best.0)
            });
        }
        (best.1, cells)
    }

    /// The grid's vertex under a disc (the body's base: `centre`, unit
    /// `axis`, `radius`) that rises nearest it, or furthest into it, if one
    /// comes nearer than `below` (m): the point of the disc straight above
    /// it (world) and the height between (negative: into the disc). The
    /// disc's rim meets the grid at its lowest point ([`Terrain::disc_clearance`]);
    /// relief under its face (a boulder under the base's centre) only
    /// here. Descends the pyramid, nearest block first, skipping every
    /// block whose highest point is no nearer the disc's lowest over it
    /// than what was found. None for a disc within [`DISC_FACING`] of
    /// vertical (a lying booster's base), whose lowest points are its rim's.
    ///
    /// [`Terrain::disc_clearance`]: super::terrain::Terrain::disc_clearance
    pub fn under_disc(
        &self,
        centre: Vector,
        axis: Vector,
        radius: f64,
        below: f64,
    ) -> Option<(Vector, f64)> {
        if axis.z.abs() < DISC_FACING {
            return None;
        }
        let (pyramid, heights) = (&*self.pyramid, self.field.heights());
        // In parry's frame: up is y.
        let (c, a) = (self.local(centre), Vector::new(axis.y, axis.z, axis.x));
        let disc_y = |x: f64, z: f64| c.y - (a.x * (x - c.x) + a.z * (z - c.z)) / a.y;
        // The disc's lowest height (`disc_lowest`'s, in closed form: which
        // of a flat top's equal vertices is met first hangs on its bits).
        let lowest = c.y - radius * (1.0 - a.y * a.y).max(0.0).sqrt();
        let half = |t: f64| radius * (1.0 - t * t).max(0.0).sqrt();
        let (reach_x, reach_z) = (
            (c.x - half(a.x), c.x + half(a.x)),
            (c.z - half(a.z), c.z + half(a.z)),
        );
        // The least height from a block's points to the disc over them, a
        // lower bound: the disc's lowest over the block (where the block
        // meets its footprint) less the block's highest point, and from
        // level 1 up, where that is not already past `best`, the least of
        // the disc less the block's slab (both planes: least at a corner)
        // less its stray. None for a block off the disc's footprint.
        let bound = |level: usize, i: usize, j: usize, best: f64| {
            let (at, x, z) = pyramid.footprint(level, i, j);
            // Off the footprint: a point of the disc is at least as far
            // from its centre as its projection is.
            if gap(c.x, x).powi(2) + gap(c.z, z).powi(2) > radius * radius {
                return None;
            }
            let x = (x.0.max(reach_x.0), x.1.min(reach_x.1));
            let z = (z.0.max(reach_z.0), z.1.min(reach_z.1));
            if x.0 > x.1 || z.0 > z.1 {
                return None;
            }
            let corners = [(x.0, z.0), (x.0, z.1), (x.1, z.0), (x.1, z.1)];
            let low = corners
                .iter()
                .map(|&(x, z)| disc_y(x, z))
                .fold(f64::INFINITY, f64::min);
            let to_box = low.max(lowest) - pyramid.range(heights, level, i, j).1;
            if level == 0 || to_box >= best {
                return Some(to_box);
            }
            let slab = pyramid.slab(heights, level, i, j);
            let to_slab = corners
                .iter()
                .map(|&(x, z)| disc_y(x, z) - slab.at(at, x, z))
                .fold(f64::INFINITY, f64::min)
                - slab.stray;
            Some(to_box.max(to_slab))
        };
        let mut best: (f64, Option<Vector>) = (below, None);
        let top = pyramid.top();
        let mut stack: SmallVec<[(f64, usize, usize, usize); 64]> = SmallVec::new();
        stack.extend(bound(top, 0, 0, below).map(|b| (b, top, 0, 0)));
        while let Some((near, level, i, j)) = stack.pop() {
            if near >= best.0 {
                continue;
            }
            if level == 0 {
                for (vi, vj) in [(i, j), (i + 1, j), (i, j + 1), (i + 1, j + 1)] {
                    let (x, z) = pyramid.vertex(vi, vj);
                    let on_disc = Vector::new(x, disc_y(x, z), z);
                    let gap = on_disc.y - heights[(vi, vj)];
                    if gap < best.0 && (on_disc - c).length() <= radius {
                        best = (gap, Some(on_disc));
                    }
                }
                continue;
            }
            pyramid.push_children(&mut stack, level, i, j, |ci, cj| {
                bound(level - 1, ci, cj, best.0).filter(|&b| b < best.0)
            });
        }
        Some((self.world(best.1?), best.0))
    }

    /// The grid as a collider's shape, and where it sits: parry's frame in
    /// the world's (its x along world y, y along z, z along x, centred).
    pub fn shape(&self) -> (SharedShape, Pose) {
        let turn = Rotation::from_mat3(&parry3d_f64::math::Matrix::from_cols(
            Vector::Y,
            Vector::Z,
            Vector::X,
        ));
        let at = Vector::new(self.centre[0], self.centre[1], 0.0);
        (SharedShape(self.field.clone()), Pose::from_parts(at, turn))
    }

    /// The grid as the body's hull meets it through an engine's collision
    /// pipeline: where the grid is finer than [`HULL_SPACING_M`], the same
    /// surface sampled that coarse over the same extent (its points on the
    /// fine grid's triangles, so a plane or a ramp is the same plane).
    /// parry's cylinder-heightfield manifold visits every triangle under the
    /// hull's box, a lying booster's 12 m by 4 m or more: a 6 s tip-over on
    /// the rigid ground took 24 s on a 10 cm grid. Relief finer than the
    /// shipped grids' 25 cm under a hull metres across is not what holds it.
    pub fn hull_shape(&self) -> (SharedShape, Pose) {
        let (shape, at) = self.shape();
        if self.source.spacing_m >= HULL_SPACING_M {
            return (shape, at);
        }
        let field = self.hull.get_or_init(|| {
            let [x0, x1, y0, y1] = self.extent;
            let points = |from: f64, to: f64| ((to - from) / HULL_SPACING_M).ceil() as usize + 1;
            let (nx, ny) = (points(x0, x1), points(y0, y1));
            let at = |from: f64, to: f64, n: usize, k: usize| {
                (from + (to - from) * k as f64 / (n - 1) as f64).clamp(from, to)
            };
            // Laid out as `new` lays out the file's: rows of x, one per y.
            let heights = (0..ny)
                .flat_map(|j| (0..nx).map(move |i| (at(x0, x1, nx, i), at(y0, y1, ny, j))))
                .map(|(x, y)| self.height_at(x, y).expect("a point of the grid"))
                .collect();
            let scale = Vector::new(y1 - y0, 1.0, x1 - x0);
            Arc::new(HeightField::new(Array2::new(nx, ny, heights), scale))
        });
        (SharedShape(field.clone()), at)
    }

    fn local(&self, p: Vector) -> Vector {
        Vector::new(p.y - self.centre[1], p.z, p.x - self.centre[0])
    }

    /// A point of parry's frame in the world's.
    fn world(&self, l: Vector) -> Vector {
        Vector::new(l.z + self.centre[0], l.x + self.centre[1], l.y)
    }

    /// A direction of parry's frame in the world's.
    fn world_direction(l: Vector) -> Vector {
        Vector::new(l.z, l.x, l.y)
    }

    /// Whether the grid covers (x, y).
    pub fn covers(&self, p: Vector) -> bool {
        let [x0, x1, y0, y1] = self.extent;
        (x0..=x1).contains(&p.x) && (y0..=y1).contains(&p.y)
    }

    /// The ground's height at (x, y) (m); None off the grid. On parry's
    /// two triangles of the cell, split along the diagonal from its
    /// (x1, y0) corner to its (x0, y1) corner.
    pub fn height_at(&self, x: f64, y: f64) -> Option<f64> {
        self.surface_at(x, y).map(|(z, _)| z)
    }

    /// The ground's height at (x, y) (m) and its unit normal there, up: the
    /// plane of the triangle under (x, y); None off the grid.
    pub fn surface_at(&self, x: f64, y: f64) -> Option<(f64, Vector)> {
        if !self.covers(Vector::new(x, y, 0.0)) {
            return None;
        }
        let (nx, ny) = self.source.size();
        let s = self.source.spacing_m;
        let (u, v) = ((x - self.extent[0]) / s, (y - self.extent[2]) / s);
        let i = (u.floor() as usize).min(nx - 2);
        let j = (v.floor() as usize).min(ny - 2);
        let (fu, fv) = (u - i as f64, v - j as f64);
        let h = |di: usize, dj: usize| self.source.heights_m[j + dj][i + di];
        // The height and its rises along x and y, per cell.
        let (z, rise_x, rise_y) = if fu + fv <= 1.0 {
            let (dx, dy) = (h(1, 0) - h(0, 0), h(0, 1) - h(0, 0));
            (h(0, 0) + fu * dx + fv * dy, dx, dy)
        } else {
            let (dx, dy) = (h(1, 1) - h(0, 1), h(1, 1) - h(1, 0));
            (h(1, 1) - (1.0 - fu) * dx - (1.0 - fv) * dy, dx, dy)
        };
        Some((z, Vector::new(-rise_x, -rise_y, s).normalize()))
    }

    /// Where a spherical foot of `radius` centred at `centre` meets the
    /// ground, if the ground comes within `reach` of the foot's surface;
    /// `depth = -reach` when it does not (clear, by at least that much).
    /// The foot's centre must be over the grid ([`covers`](Self::covers)).
    pub fn touch(&self, centre: Vector, radius: f64, reach: f64) -> Touch {
        let c = self.local(centre);
        let near = |max_dist: f64| self.nearest(c, max_dist).0;
        // Nothing within the foot's radius and reach: clear by more than the
        // reach, or sunk further than that below the ground (a soft ground
        // under a heavy foot), where the ground straight above is at most
        // as far as its height.
        let nearest = near(radius + reach).or_else(|| {
            let ground = self.height_at(centre.x, centre.y)?;
            (centre.z < ground).then(|| near(2.0 * (ground - centre.z)))?
        });
        let Some(p) = nearest else {
            return clear(centre, radius, reach);
        };
        let offset = c - p.point;
        let dist = offset.length();
        // The ground is a graph over (x, y): every normal of it points up,
        // so a centre above the ground has its nearest point below it.
        let above = offset.y >= 0.0;
        let normal_local = if dist > 1e-12 {
            if above { offset / dist } else { -offset / dist }
        } else {
            Vector::Y
        };
        let normal = Self::world_direction(normal_local);
        let depth = if above { radius - dist } else { radius + dist };
        Touch {
            point: centre - normal * radius,
            normal,
            tangents: tangents(normal),
            depth,
        }
    }
}

/// No ground within `reach`: a touch that says so.
pub(super) fn clear(centre: Vector, radius: f64, reach: f64) -> Touch {
    Touch {
        point: centre - Vector::Z * radius,
        normal: Vector::Z,
        tangents: [Vector::X, Vector::Y],
        depth: -reach,
    }
}

/// Two unit tangents of the plane normal to `n` (n up): the first in the
/// plane of n and x, so that flat ground gets (x, y) exactly.
pub(super) fn tangents(n: Vector) -> [Vector; 2] {
    // A ground near vertical across x takes y instead.
    let along = if n.x.abs() < 0.9 {
        Vector::X
    } else {
        Vector::Y
    };
    let first = (along - n * n.dot(along)).normalize();
    [first, n.cross(first)]
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Uniform numbers in [0, 1) from `seed` (a fixed LCG: the same points
    /// every run).
    fn uniform(mut seed: u64) -> impl FnMut() -> f64 {
        move || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64
        }
    }

    /// A grid `side` m square centred on the origin at `spacing`.
    fn square(side: f64, spacing: f64, f: impl Fn(f64, f64) -> f64) -> HeightMap {
        let n = (side / spacing).round() as usize + 1;
        let at = |k: usize| -0.5 * side + k as f64 * spacing;
        HeightMap::new(Arc::new(terrain::Heightfield {
            spacing_m: spacing,
            origin_m: Some([-0.5 * side, -0.5 * side]),
            heights_m: (0..n)
                .map(|j| (0..n).map(|i| f(at(i), at(j))).collect())
                .collect(),
        }))
    }

    /// The pyramid's nearest point is parry's own query's, over rough
    /// ground, points above and below it and reaches short and long.
    #[test]
    fn the_pyramid_finds_what_parry_finds() {
        let map = square(6.0, 0.25, |x, y| {
            0.3 * (1.7 * x).sin() * (1.1 * y).cos() + 0.05 * ((13.0 * x * y).sin())
        });
        let mut next = uniform(12345u64);
        let mut found = 0;
        for _ in 0..3000 {
            let p = Vector::new(6.4 * next() - 3.2, 6.4 * next() - 3.2, 1.6 * next() - 0.6);
            let c = map.local(p);
            for max_dist in [0.05, 0.35, 2.0] {
                let ours = map.nearest(c, max_dist).0;
                let theirs = map
                    .field
                    .project_local_point_with_max_dist(c, false, max_dist);
                match (ours, theirs) {
                    (None, None) => {}
                    (Some(a), Some(b)) => {
                        found += 1;
                        let (da, db) = ((c - a.point).length(), (c - b.point).length());
                        assert!((da - db).abs() <= 1e-12, "{p:?} {max_dist}: {da} vs {db}");
                        assert!((a.point - b.point).length() <= 1e-9, "{p:?} {max_dist}");
                    }
                    (a, b) => panic!("{p:?} {max_dist}: {a:?} vs {b:?}"),
                }
            }
        }
        assert!(found > 3000, "{found}");
    }

    /// A foot resting on flat ground, or on a 12 deg slope, looks into the
    /// same few cells at any spacing (parry's query: (2 x 0.35 /
    /// spacing)^2, 8 at 0.25 m and 122,500 at 2 mm; the blocks' boxes
    /// alone, without their slabs, as 1 / spacing on the slope).
    #[test]
    fn a_finer_grid_costs_a_foot_no_more() {
        let foot = |map: &HeightMap, ground: f64| {
            map.nearest(map.local(Vector::new(0.013, -0.021, ground + 0.29)), 0.35)
                .1
        };
        let slope = 12f64.to_radians().tan();
        let mut counts = vec![];
        for spacing in [0.25, 0.05, 0.01, 0.002] {
            let flat = foot(&square(2.0, spacing, |_, _| 0.0), 0.0);
            let ramp = foot(&square(2.0, spacing, |x, _| slope * x), 0.013 * slope);
            counts.push((spacing, flat, ramp));
        }
        // Measured: flat 1, 1, 1, 1 cells; the ramp 1, 4, 4, 8 (on the
        // blocks' boxes alone 2, 14, 52, 242, as 1 / spacing; parry's own
        // query: 8, 196, 4,900, 122,500).
        for &(spacing, flat, ramp) in &counts {
            assert!(flat <= 4, "{counts:?}");
            assert!(ramp <= 16, "{spacing}: {counts:?}");
        }
    }

    fn grid(nx: usize, ny: usize, spacing: f64, f: impl Fn(f64, f64) -> f64) -> HeightMap {
        let origin = [-0.5 * (nx - 1) as f64 * spacing, -2.0];
        let heights_m = (0..ny)
            .map(|j| {
                (0..nx)
                    .map(|i| {
                        f(
                            origin[0] + i as f64 * spacing,
                            origin[1] + j as f64 * spacing,
                        )
                    })
                    .collect()
            })
            .collect();
        HeightMap::new(Arc::new(terrain::Heightfield {
            spacing_m: spacing,
            origin_m: Some(origin),
            heights_m,
        }))
    }

    /// A flat grid and a ramp along x and y are one plane; a bump of 2 um
    /// in one cell is relief; the highest point is the grid's.
    #[test]
    fn a_plane_is_told_from_relief() {
        assert!(grid(9, 7, 0.5, |_, _| 0.0).is_planar());
        let ramp = grid(9, 7, 0.5, |x, y| 0.2 * x - 0.1 * y + 3.0);
        assert!(ramp.is_planar());
        assert_eq!(ramp.top_m(), 0.2 * 2.0 - 0.1 * -2.0 + 3.0);
        let bump = |x: f64, y: f64| if (x, y) == (0.5, 0.0) { 2e-6 } else { 0.0 };
        let bumpy = grid(9, 7, 0.5, bump);
        assert!(!bumpy.is_planar());
        assert_eq!(bumpy.top_m(), 2e-6);
    }

    /// The grid's axes are the world's: a ramp rising along +x (not y, not
    /// backwards) at 12 degrees tilts the foot's normal back toward -x by
    /// 12 degrees, and the height under a point is the ramp's.
    #[test]
    fn a_ramp_along_x_has_its_slope_along_x() {
        let rise = 12f64.to_radians().tan();
        let ramp = grid(9, 7, 0.5, |x, _| rise * x);
        assert_eq!(ramp.extent, [-2.0, 2.0, -2.0, 1.0]);
        let h = ramp.height_at(1.3, -0.4).unwrap();
        assert!((h - rise * 1.3).abs() < 1e-12, "{h}");
        let t = ramp.touch(Vector::new(0.6, 0.2, rise * 0.6 + 0.5), 0.3, 1.0);
        let n = Vector::new(-rise, 0.0, 1.0).normalize();
        assert!((t.normal - n).length() < 1e-12, "{:?}", t.normal);
        // Vertically 0.5 m above the ground is 0.5 cos(12) from it.
        let gap = 0.5 * 12f64.to_radians().cos();
        assert!((t.depth - (0.3 - gap)).abs() < 1e-12, "{}", t.depth);
        for (a, b) in [(t.normal, t.tangents[0]), (t.tangents[0], t.tangents[1])] {
            assert!(a.dot(b).abs() < 1e-15);
        }
        assert_eq!(ramp.height_at(2.5, 0.0), None);
        // The surface's normal is the plane's, on either triangle of a cell.
        for (x, y) in [(1.3, -0.4), (1.45, -0.05)] {
            let (z, normal) = ramp.surface_at(x, y).unwrap();
            assert!((z - rise * x).abs() < 1e-12 && (normal - n).length() < 1e-12);
        }
    }

    /// The surface's normal under a point is its triangle's: the normal a
    /// foot of a micrometre resting there meets, inside a triangle of a
    /// bumpy grid (to the rounding of its offset, 1e-16 m in 1e-6 m).
    #[test]
    fn the_normal_is_the_triangles() {
        let bumpy = grid(7, 6, 0.5, |x, y| 0.3 * (2.0 * x).sin() * (3.0 * y).cos());
        for (x, y) in [(0.1, -1.3), (0.37, -0.2), (-1.2, 0.33), (1.45, 0.45)] {
            let (h, normal) = bumpy.surface_at(x, y).unwrap();
            let t = bumpy.touch(Vector::new(x, y, h + 1e-6), 1e-6, 0.1);
            assert!(
                (normal - t.normal).length() < 1e-8,
                "({x}, {y}): {normal:?} {:?}",
                t.normal
            );
            assert!((normal.length() - 1.0).abs() < 1e-15 && normal.z > 0.0);
        }
    }

    /// The height under a point is on parry's own triangles: a foot of a
    /// nanometre resting there touches, on a bumpy grid whose two
    /// diagonals would differ by centimetres.
    #[test]
    fn the_height_is_on_parrys_triangles() {
        let bumpy = grid(7, 6, 0.5, |x, y| 0.3 * (2.0 * x).sin() * (3.0 * y).cos());
        for (x, y) in [
            (0.1, -1.3),
            (0.37, -0.2),
            (-1.2, 0.33),
            (1.49, 0.49),
            (0.0, -1.0),
        ] {
            let h = bumpy.height_at(x, y).unwrap();
            let r = 1e-9;
            let t = bumpy.touch(Vector::new(x, y, h + r), r, 0.1);
            assert!(t.depth.abs() < 1e-9, "({x}, {y}): depth {}", t.depth);
        }
    }

    /// A foot sunk below its centre's height is deeper than its radius,
    /// with the normal still up, however deep; one far above is clear by
    /// the reach.
    #[test]
    fn sunk_and_clear_feet() {
        let flat = grid(5, 5, 1.0, |_, _| 0.5);
        let t = flat.touch(Vector::new(0.2, 0.1, 0.4), 0.3, 0.1);
        assert!((t.depth - 0.4).abs() < 1e-12, "{t:?}");
        assert!((t.normal - Vector::Z).length() < 1e-12, "{t:?}");
        let t = flat.touch(Vector::new(0.2, 0.1, 2.0), 0.3, 0.1);
        assert_eq!(t.depth, -0.1);
        // Sunk 1.2 m, further than its radius and reach: still held.
        let t = flat.touch(Vector::new(0.2, 0.1, -0.7), 0.3, 0.1);
        assert!((t.depth - 1.5).abs() < 1e-12, "{t:?}");
        assert!((t.normal - Vector::Z).length() < 1e-12, "{t:?}");
    }

    /// The vertex under a disc nearest it (or furthest into it) is the one
    /// every vertex of the grid, visited one by one, finds: rough ground,
    /// discs level and tilted to 78 degrees, above the ground and into it.
    #[test]
    fn the_vertex_under_a_disc_is_the_nearest_of_all() {
        let map = square(8.0, 0.25, |x, y| {
            0.4 * (1.3 * x).sin() * (0.9 * y).cos() + 0.1 * (7.0 * x * y).sin()
        });
        let mut next = uniform(99u64);
        let heights = &map.source.heights_m;
        let (mut found, mut into) = (0, 0);
        for _ in 0..400 {
            let centre = Vector::new(5.0 * next() - 2.5, 5.0 * next() - 2.5, 1.2 * next() - 0.4);
            let tilt = (78.0 * next()).to_radians();
            let azimuth = std::f64::consts::TAU * next();
            let axis = Vector::new(
                tilt.sin() * azimuth.cos(),
                tilt.sin() * azimuth.sin(),
                tilt.cos(),
            );
            let radius = 0.3 + 1.2 * next();
            // Every vertex: the disc's point straight above it, if on the disc.
            let mut all: Option<(f64, Vector)> = None;
            for (j, row) in heights.iter().enumerate() {
                for (i, &h) in row.iter().enumerate() {
                    let (x, y) = (-4.0 + 0.25 * i as f64, -4.0 + 0.25 * j as f64);
                    let z = centre.z - (axis.x * (x - centre.x) + axis.y * (y - centre.y)) / axis.z;
                    let q = Vector::new(x, y, z);
                    if (q - centre).length() <= radius && all.is_none_or(|(g, _)| z - h < g) {
                        all = Some((z - h, q));
                    }
                }
            }
            let ours = map.under_disc(centre, axis, radius, f64::INFINITY);
            match (ours, all) {
                (Some((q, gap)), Some((g, p))) => {
                    found += 1;
                    into += usize::from(g < 0.0);
                    assert!(
                        (gap - g).abs() <= 1e-12,
                        "{centre:?} {axis:?}: {gap} vs {g}"
                    );
                    assert!((q - p).length() <= 1e-9, "{q:?} vs {p:?}");
                }
                (None, None) => {}
                (a, b) => panic!("{centre:?} {axis:?} {radius}: {a:?} vs {b:?}"),
            }
            // Asked for less than it is, it finds nothing.
            if let Some((g, _)) = all {
                assert!(map.under_disc(centre, axis, radius, g - 1e-9).is_none());
            }
        }
        assert!(
            found > 390 && into > 50,
            "{found} found, {into} into the disc"
        );
        // Within 12 degrees of vertical, none is looked for.
        let lying = Vector::new(0.99, 0.0, 0.1).normalize();
        assert!(
            map.under_disc(Vector::ZERO, lying, 1.0, f64::INFINITY)
                .is_none()
        );
    }
}
