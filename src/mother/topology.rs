//! The mother's topological map (§6.2.5, Fig 6.12), after Thrun and Bücken [TB96]: the free
//! space of her global grid is thinned to its skeleton (the Voronoi diagram of a grid);
//! critical points are skeleton cells where the clearance is a local minimum between wider
//! space — narrow passages such as doorways; their critical lines, from the point to its two
//! nearest obstacles on opposite sides, cut the free space into regions; the regions are the
//! nodes and the critical lines the edges of a graph (petgraph), and Dijkstra over it gives
//! the route a re-dispatched agent follows from door to door.
//!
//! The grid is already 0/1 (§6.2.5: "we can skip the thresholding"): a cell is free where the
//! mother's map holds a pathway. Everything here is plain passes over a few thousand cells,
//! run only when she sends someone in.

use bevy::prelude::*;
use petgraph::algo::astar;
use petgraph::graph::{NodeIndex, UnGraph};
use petgraph::visit::EdgeRef;

use crate::field::{NEIGHBOURS_4, NEIGHBOURS_8, Pos};

/// Skeleton steps either way over which a critical point's clearance must be least (ε of
/// [TB96]), and the least distance between two critical points.
const NEIGHBOURHOOD: usize = 4;

/// An agent sent in again: the doors of the mother's topological route still to pass, the
/// next last (§6.2.5).
#[derive(Component, Debug, Clone, Default, PartialEq, Eq)]
pub struct Route(pub Vec<Pos>);

/// A region of free space between critical lines.
#[derive(Debug, Clone, PartialEq)]
pub struct Region {
    pub cells: usize,
    pub centre: Vec2,
}

/// A critical line: the narrow passage between two regions.
#[derive(Debug, Clone, PartialEq)]
pub struct Door {
    /// Its critical point, on the skeleton.
    pub at: Pos,
    /// The distance from the critical point to its nearest obstacle.
    pub clearance: f32,
    /// The free cells of the line, the critical point included.
    pub line: Vec<Pos>,
}

/// The topological map of a grid's free space.
#[derive(Resource, Debug, Clone, Default)]
pub struct Topology {
    width: i32,
    height: i32,
    /// Region of every free cell (cells of a critical line belong to a region beside it).
    region: Vec<Option<NodeIndex>>,
    pub skeleton: Vec<Pos>,
    pub graph: UnGraph<Region, Door>,
}

/// A boolean grid with everything outside it blocked.
struct Mask {
    width: i32,
    height: i32,
    cells: Vec<bool>,
}

/// The index of `p` in a row-major `width` × `height` grid, if inside.
fn index_in(width: i32, height: i32, p: Pos) -> Option<usize> {
    (p.x >= 0 && p.y >= 0 && p.x < width && p.y < height).then(|| (p.y * width + p.x) as usize)
}

impl Mask {
    fn index(&self, p: Pos) -> Option<usize> {
        index_in(self.width, self.height, p)
    }

    fn get(&self, p: Pos) -> bool {
        self.index(p).is_some_and(|i| self.cells[i])
    }

    fn positions(&self) -> impl Iterator<Item = Pos> + use<> {
        let (w, h) = (self.width, self.height);
        (0..h).flat_map(move |y| (0..w).map(move |x| Pos::new(x, y)))
    }
}

impl Topology {
    /// The topological map of the cells of a `width` × `height` grid for which `free` holds.
    pub fn extract(width: u32, height: u32, free: impl Fn(Pos) -> bool) -> Self {
        let mut mask = Mask { width: width as i32, height: height as i32, cells: Vec::new() };
        mask.cells = mask.positions().map(&free).collect();
        let (clearance, basis) = clearance(&mask);
        let skeleton = thin(&mask);
        let doors: Vec<Door> = critical_points(&mask, &skeleton, &clearance)
            .into_iter()
            .map(|c| Door {
                at: c,
                clearance: clearance[mask.index(c).unwrap()],
                line: critical_line(&mask, c, basis[mask.index(c).unwrap()]),
            })
            .collect();
        let mut cut = Mask { width: mask.width, height: mask.height, cells: vec![false; mask.cells.len()] };
        for p in doors.iter().flat_map(|door| &door.line) {
            cut.cells[mask.index(*p).unwrap()] = true;
        }
        let mut topology = Self {
            width: mask.width,
            height: mask.height,
            region: vec![None; mask.cells.len()],
            skeleton: Vec::new(),
            graph: UnGraph::default(),
        };
        topology.label(&mask, &cut);
        for door in doors {
            let mut beside: Vec<NodeIndex> = door
                .line
                .iter()
                .flat_map(|&p| NEIGHBOURS_4.map(|d| p + d))
                .filter(|&q| !cut.get(q))
                .filter_map(|q| topology.region_of(q))
                .collect();
            beside.sort();
            beside.dedup();
            // A line that separates nothing (its sides join elsewhere) is no passage; one
            // that meets a third region (at a junction) joins each pair.
            for (k, &a) in beside.iter().enumerate() {
                for &b in &beside[k + 1..] {
                    topology.graph.add_edge(a, b, door.clone());
                }
            }
        }
        topology.join_cut_cells(&mask, &cut);
        topology.skeleton = mask.positions().filter(|&p| skeleton.get(p)).collect();
        topology
    }

    fn index(&self, p: Pos) -> Option<usize> {
        index_in(self.width, self.height, p)
    }

    /// The region holding `p`, if it is free.
    pub fn region_of(&self, p: Pos) -> Option<NodeIndex> {
        self.index(p).and_then(|i| self.region[i])
    }

    /// Regions: the 4-connected components of the free cells off every critical line (an
    /// 8-connected line separates 4-connected sets).
    fn label(&mut self, mask: &Mask, cut: &Mask) {
        for start in mask.positions() {
            let i = mask.index(start).unwrap();
            if !mask.cells[i] || cut.cells[i] || self.region[i].is_some() {
                continue;
            }
            let node = self.graph.add_node(Region { cells: 0, centre: Vec2::ZERO });
            let mut stack = vec![start];
            self.region[i] = Some(node);
            let mut sum = Vec2::ZERO;
            let mut cells = 0;
            while let Some(p) = stack.pop() {
                cells += 1;
                sum += p.as_vec2();
                for d in NEIGHBOURS_4 {
                    let q = p + d;
                    if let Some(j) = mask.index(q)
                        && mask.cells[j]
                        && !cut.cells[j]
                        && self.region[j].is_none()
                    {
                        self.region[j] = Some(node);
                        stack.push(q);
                    }
                }
            }
            self.graph[node] = Region { cells, centre: sum / cells as f32 };
        }
    }

    /// The cells of critical lines join a region beside them, so that every free cell has one.
    fn join_cut_cells(&mut self, mask: &Mask, cut: &Mask) {
        let mut left: Vec<Pos> = mask.positions().filter(|&p| cut.get(p)).collect();
        while !left.is_empty() {
            let before = left.len();
            left.retain(|&p| {
                let Some(node) = NEIGHBOURS_4.iter().find_map(|&d| self.region_of(p + d)) else { return true };
                let i = self.index(p).unwrap();
                self.region[i] = Some(node);
                self.graph[node].cells += 1;
                false
            });
            if left.len() == before {
                break;
            }
        }
    }

    /// Dijkstra over the region graph (A* with no estimate), edges weighed by the way from
    /// region centre to door to region centre: the doors to pass, in order, from `from` to
    /// `to`. Empty within one region; `None` when no free way joins them.
    pub fn route(&self, from: Pos, to: Pos) -> Option<Vec<Pos>> {
        let (a, b) = (self.region_of(from)?, self.region_of(to)?);
        let weight = |e: petgraph::graph::EdgeReference<'_, Door>| {
            let door = e.weight();
            a_to_b(&self.graph[e.source()], door.at) + a_to_b(&self.graph[e.target()], door.at)
        };
        let (_, nodes) = astar(&self.graph, a, |n| n == b, weight, |_| 0.0)?;
        Some(
            nodes
                .windows(2)
                .map(|pair| {
                    let best = self.graph.edges_connecting(pair[0], pair[1]).min_by(|x, y| weight(*x).total_cmp(&weight(*y)));
                    best.expect("consecutive nodes share an edge").weight().at
                })
                .collect(),
        )
    }
}

fn a_to_b(region: &Region, p: Pos) -> f32 {
    region.centre.distance(p.as_vec2())
}

/// Every free cell's distance to the nearest blocked cell (outside the grid included) and that
/// cell, by propagating nearest obstacles between 8-neighbours (a vector distance transform;
/// exact to within a fraction of a cell on grids like these).
fn clearance(mask: &Mask) -> (Vec<f32>, Vec<Pos>) {
    let n = mask.cells.len();
    let mut best = vec![i32::MAX; n];
    let mut basis = vec![Pos::ZERO; n];
    let mut queue = std::collections::VecDeque::new();
    for p in mask.positions() {
        let i = mask.index(p).unwrap();
        if !mask.cells[i] {
            continue;
        }
        if let Some(b) = NEIGHBOURS_8.iter().map(|&d| p + d).filter(|&q| !mask.get(q)).min_by_key(|&q| (q - p).length_squared()) {
            best[i] = (b - p).length_squared();
            basis[i] = b;
            queue.push_back(p);
        }
    }
    while let Some(p) = queue.pop_front() {
        let b = basis[mask.index(p).unwrap()];
        for d in NEIGHBOURS_8 {
            let q = p + d;
            let Some(j) = mask.index(q) else { continue };
            let d2 = (b - q).length_squared();
            if mask.cells[j] && d2 < best[j] {
                best[j] = d2;
                basis[j] = b;
                queue.push_back(q);
            }
        }
    }
    (best.iter().map(|&d| if d == i32::MAX { 0.0 } else { (d as f32).sqrt() }).collect(), basis)
}

/// P2 … P9 of Zhang–Suen, clockwise from north (y grows upward; the order only has to go
/// round): bit k of a cell's ring is its neighbour `RING[k]`.
const RING: [Pos; 8] =
    [Pos::new(0, 1), Pos::new(1, 1), Pos::new(1, 0), Pos::new(1, -1), Pos::new(0, -1), Pos::new(-1, -1), Pos::new(-1, 0), Pos::new(-1, 1)];

/// Whether Zhang–Suen's sub-iteration `pass` peels a cell of ring `ring`, the two
/// sub-iterations as the paper writes them: 2 ≤ B ≤ 6 neighbours, A = 1 transition from
/// empty to set going round, and the sub-iteration's own side condition.
const fn peels(ring: u8, pass: usize) -> bool {
    const fn bit(ring: u8, k: usize) -> bool {
        ring >> (k % 8) & 1 == 1
    }
    let b = ring.count_ones();
    let mut a = 0;
    let mut k = 0;
    while k < 8 {
        a += (!bit(ring, k) && bit(ring, k + 1)) as u32;
        k += 1;
    }
    let (p2, p4, p6, p8) = (bit(ring, 0), bit(ring, 2), bit(ring, 4), bit(ring, 6));
    // As the paper writes them.
    #[allow(clippy::nonminimal_bool)]
    let side = if pass == 0 { !(p2 && p4 && p6) && !(p4 && p6 && p8) } else { !(p2 && p4 && p8) && !(p2 && p6 && p8) };
    b >= 2 && b <= 6 && a == 1 && side
}

/// [`peels`] for every ring, per sub-iteration.
const PEELS: [[bool; 256]; 2] = {
    let mut table = [[false; 256]; 2];
    let mut ring = 0;
    while ring < 256 {
        table[0][ring] = peels(ring as u8, 0);
        table[1][ring] = peels(ring as u8, 1);
        ring += 1;
    }
    table
};

/// Zhang–Suen thinning: the free space peeled to an 8-connected skeleton one cell wide.
///
/// The grid is held with a border of empty cells, so a ring is eight loads at fixed offsets,
/// read in [`PEELS`]; each sub-iteration looks only at the cells still set. (Every extraction
/// of the mother's map thins it; looking at all cells through bounds-checked reads was a
/// tenth of a TeSLiSMA step.)
fn thin(mask: &Mask) -> Mask {
    let (w, h) = (mask.width as usize, mask.height as usize);
    let stride = w + 2;
    let padded = |p: Pos| (p.y as usize + 1) * stride + p.x as usize + 1;
    let mut set = vec![false; stride * (h + 2)];
    let mut alive: Vec<usize> = mask.positions().filter(|&p| mask.get(p)).map(padded).collect();
    for &i in &alive {
        set[i] = true;
    }
    let offsets = RING.map(|d| d.y as isize * stride as isize + d.x as isize);
    let mut peel = Vec::new();
    loop {
        let mut changed = false;
        for table in &PEELS {
            peel.clear();
            peel.extend(alive.iter().copied().filter(|&i| {
                let ring = offsets.iter().enumerate().fold(0u8, |ring, (k, &o)| ring | (set[(i as isize + o) as usize] as u8) << k);
                table[ring as usize]
            }));
            changed |= !peel.is_empty();
            for &i in &peel {
                set[i] = false;
            }
            alive.retain(|&i| set[i]);
        }
        if !changed {
            let cells = mask.positions().map(|p| set[padded(p)]).collect();
            return Mask { width: mask.width, height: mask.height, cells };
        }
    }
}

/// Critical points [TB96]: skeleton cells whose clearance is the least within
/// [`NEIGHBOURHOOD`] skeleton steps, where the skeleton leads off on at least two sides and
/// at least one side widens (a narrowing, not the middle of an even corridor); of points
/// closer than the neighbourhood the narrowest (then the first) is kept.
fn critical_points(mask: &Mask, skeleton: &Mask, clearance: &[f32]) -> Vec<Pos> {
    let clear = |p: Pos| clearance[mask.index(p).unwrap()];
    let bordered = Bordered::new(skeleton);
    let mut candidates: Vec<Pos> = skeleton.positions().filter(|&c| skeleton.get(c) && narrowing(&bordered, c, clear)).collect();
    candidates.sort_by(|&a, &b| clear(a).total_cmp(&clear(b)));
    let mut kept: Vec<Pos> = Vec::new();
    for c in candidates {
        if kept.iter().all(|&k| (k - c).length_squared() >= (NEIGHBOURHOOD * NEIGHBOURHOOD) as i32) {
            kept.push(c);
        }
    }
    kept
}

/// A mask with a border of [`NEIGHBOURHOOD`] empty cells around it: every cell a
/// [`narrowing`] test of one of its cells reaches is inside, and read without bounds checks.
struct Bordered {
    stride: usize,
    cells: Vec<bool>,
}

impl Bordered {
    const BORDER: i32 = NEIGHBOURHOOD as i32;

    fn new(mask: &Mask) -> Self {
        let stride = (mask.width + 2 * Self::BORDER) as usize;
        let mut bordered = Self { stride, cells: vec![false; stride * (mask.height + 2 * Self::BORDER) as usize] };
        for p in mask.positions().filter(|&p| mask.get(p)) {
            let i = bordered.index(p);
            bordered.cells[i] = true;
        }
        bordered
    }

    #[inline]
    fn index(&self, p: Pos) -> usize {
        (p.y + Self::BORDER) as usize * self.stride + (p.x + Self::BORDER) as usize
    }

    /// Whether `p`, within the border of the mask, is set.
    #[inline]
    fn get(&self, p: Pos) -> bool {
        self.cells[self.index(p)]
    }
}

/// Whether the skeleton cell `c` is a narrowing: the skeleton cells within [`NEIGHBOURHOOD`]
/// steps of it along the skeleton, not through `c`, lie on at least two sides of it (the
/// sides grown one after another from its skeleton neighbours, in direction order, none
/// entering a cell an earlier one holds), none is narrower than `c` and one is wider.
///
/// Every cell reached lies within `NEIGHBOURHOOD` of `c` in both axes, so what was reached
/// is a fixed box around `c`, the skeleton is read inside its border, and the sides are
/// walked in fixed arrays: this runs for every skeleton cell each time the mother's map is
/// extracted, and allocating the sides was a sixth of a TeSLiSMA step.
fn narrowing(skeleton: &Bordered, c: Pos, clear: impl Fn(Pos) -> f32) -> bool {
    const REACH: i32 = NEIGHBOURHOOD as i32;
    const SPAN: usize = 2 * NEIGHBOURHOOD + 1;
    let slot = |q: Pos| ((q.y - c.y + REACH) as usize) * SPAN + (q.x - c.x + REACH) as usize;
    let mut seen = [false; SPAN * SPAN];
    seen[slot(c)] = true;
    let here = clear(c);
    let (mut sides, mut wider) = (0, false);
    let (mut frontier, mut next) = ([Pos::ZERO; SPAN * SPAN], [Pos::ZERO; SPAN * SPAN]);
    for d in NEIGHBOURS_8 {
        let start = c + d;
        if !skeleton.get(start) || seen[slot(start)] {
            continue;
        }
        seen[slot(start)] = true;
        sides += 1;
        let mut reached = |q: Pos| {
            let v = clear(q);
            wider |= v > here;
            v >= here
        };
        if !reached(start) {
            return false;
        }
        frontier[0] = start;
        let mut len = 1;
        for _ in 1..NEIGHBOURHOOD {
            let mut grown = 0;
            for &p in &frontier[..len] {
                for e in NEIGHBOURS_8 {
                    let q = p + e;
                    if (q - c).abs().max_element() <= REACH && skeleton.get(q) && !seen[slot(q)] {
                        seen[slot(q)] = true;
                        if !reached(q) {
                            return false;
                        }
                        next[grown] = q;
                        grown += 1;
                    }
                }
            }
            std::mem::swap(&mut frontier, &mut next);
            len = grown;
        }
    }
    sides >= 2 && wider
}

/// The free cells from the critical point `c` to its nearest obstacle `basis` and to the
/// nearest obstacle on the other side of it.
fn critical_line(mask: &Mask, c: Pos, basis: Pos) -> Vec<Pos> {
    let toward = basis - c;
    let reach = toward.abs().max_element() + 2;
    let mut other: Option<Pos> = None;
    for y in -reach..=reach {
        for x in -reach..=reach {
            let d = Pos::new(x, y);
            if mask.get(c + d) || d.dot(toward) >= 0 {
                continue;
            }
            if other.is_none_or(|o| d.length_squared() < (o - c).length_squared()) {
                other = Some(c + d);
            }
        }
    }
    let mut line = vec![c];
    for end in [Some(basis), other].into_iter().flatten() {
        line.extend(cells_between(c, end).into_iter().filter(|&p| mask.get(p)));
    }
    line.sort_by_key(|p| (p.y, p.x));
    line.dedup();
    line
}

/// The cells of the digital line from `a` to `b`, both ends left out (Bresenham; 8-connected).
fn cells_between(a: Pos, b: Pos) -> Vec<Pos> {
    let d = b - a;
    let steps = d.abs().max_element();
    (1..steps).map(|k| a + (d.as_vec2() * k as f32 / steps as f32).round().as_ivec2()).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// [`narrowing`] as [TB96]'s rule reads, the sides grown as lists: the reference the
    /// fixed-array walk must agree with.
    fn narrowing_as_lists(skeleton: &Mask, c: Pos, clear: impl Fn(Pos) -> f32) -> bool {
        let mut seen = vec![c];
        let mut sides: Vec<Vec<Pos>> = Vec::new();
        for d in NEIGHBOURS_8 {
            let start = c + d;
            if !skeleton.get(start) || seen.contains(&start) {
                continue;
            }
            seen.push(start);
            let (mut side, mut frontier) = (vec![start], vec![start]);
            for _ in 1..NEIGHBOURHOOD {
                let mut next = Vec::new();
                for p in frontier {
                    for e in NEIGHBOURS_8 {
                        let q = p + e;
                        if skeleton.get(q) && !seen.contains(&q) && (q - c).abs().max_element() <= NEIGHBOURHOOD as i32 {
                            seen.push(q);
                            side.push(q);
                            next.push(q);
                        }
                    }
                }
                frontier = next;
            }
            sides.push(side);
        }
        let here = clear(c);
        sides.len() >= 2
            && sides.iter().all(|side| side.iter().all(|&p| clear(p) >= here))
            && sides.iter().any(|side| side.iter().any(|&p| clear(p) > here))
    }

    /// Zhang–Suen as the paper writes it, every cell looked at in every sub-iteration through
    /// bounds-checked reads: the reference of the table-driven [`thin`].
    fn thin_as_written(mask: &Mask) -> Mask {
        let mut skeleton = Mask { width: mask.width, height: mask.height, cells: mask.cells.clone() };
        loop {
            let mut changed = false;
            for pass in 0..2 {
                let remove: Vec<usize> = skeleton
                    .positions()
                    .filter(|&p| skeleton.get(p))
                    .filter(|&p| {
                        let v = RING.map(|d| skeleton.get(p + d));
                        let b = v.iter().filter(|&&x| x).count();
                        let a = (0..8).filter(|&k| !v[k] && v[(k + 1) % 8]).count();
                        let [p2, _, p4, _, p6, _, p8, _] = v;
                        #[allow(clippy::nonminimal_bool)]
                        let side = if pass == 0 { !(p2 && p4 && p6) && !(p4 && p6 && p8) } else { !(p2 && p4 && p8) && !(p2 && p6 && p8) };
                        (2..=6).contains(&b) && a == 1 && side
                    })
                    .map(|p| skeleton.index(p).unwrap())
                    .collect();
                changed |= !remove.is_empty();
                for i in remove {
                    skeleton.cells[i] = false;
                }
            }
            if !changed {
                return skeleton;
            }
        }
    }

    /// The table-driven thinning gives the skeleton as written, on random maps of every
    /// density and on a map free to its borders.
    #[test]
    fn thinning_by_table_is_thinning_as_written() {
        use rand::RngExt;
        for seed in 0..40 {
            let mut rng = crate::rng::rng_from(seed);
            let density = 0.5 + 0.5 * (seed as f64 / 40.0);
            let (w, h) = (20 + seed as i32, 45 - seed as i32 / 2);
            let free: Vec<bool> = (0..w * h).map(|_| rng.random_bool(density)).collect();
            let mask = Mask { width: w, height: h, cells: free };
            let skeleton = thin(&mask);
            assert_eq!(skeleton.cells, thin_as_written(&mask).cells, "seed {seed}");
            assert!(skeleton.cells.iter().filter(|&&c| c).count() < mask.cells.iter().filter(|&&c| c).count());
        }
    }

    /// On the skeletons of random maps, with their clearances, every cell is a narrowing by
    /// the fixed-array walk exactly when it is one by the lists.
    #[test]
    fn the_narrowing_walk_agrees_with_the_rule() {
        use rand::RngExt;
        let (mut cells, mut narrowings) = (0, 0);
        for seed in 0..30 {
            let mut rng = crate::rng::rng_from(seed);
            let free: Vec<bool> = (0..40 * 30).map(|_| rng.random_bool(0.75)).collect();
            let mask = Mask { width: 40, height: 30, cells: free };
            let (clearance, _) = clearance(&mask);
            let skeleton = thin(&mask);
            let clear = |p: Pos| clearance[mask.index(p).unwrap()];
            let bordered = Bordered::new(&skeleton);
            for c in skeleton.positions().filter(|&c| skeleton.get(c)) {
                let fast = narrowing(&bordered, c, clear);
                assert_eq!(fast, narrowing_as_lists(&skeleton, c, clear), "seed {seed}, cell {c}");
                (cells, narrowings) = (cells + 1, narrowings + fast as u32);
            }
        }
        assert!(cells > 10_000 && narrowings > 100, "{cells} skeleton cells, {narrowings} narrowings");
    }

    /// A grid from rows of text, the first row the highest y: '.' free, '#' blocked.
    fn grid(rows: &[&str]) -> (u32, u32, impl Fn(Pos) -> bool) {
        let h = rows.len() as i32;
        let w = rows[0].len() as i32;
        let cells: Vec<Vec<bool>> = rows.iter().map(|r| r.chars().map(|c| c == '.').collect()).collect();
        (w as u32, h as u32, move |p: Pos| p.x >= 0 && p.y >= 0 && p.x < w && p.y < h && cells[(h - 1 - p.y) as usize][p.x as usize])
    }

    const TWO_ROOMS: [&str; 9] = [
        "#################",
        "#.......#.......#",
        "#.......#.......#",
        "#.......#.......#",
        "#...............#",
        "#.......#.......#",
        "#.......#.......#",
        "#.......#.......#",
        "#################",
    ];

    #[test]
    fn two_rooms_and_a_door_give_two_regions_joined_at_the_door() {
        let (w, h, free) = grid(&TWO_ROOMS);
        let t = Topology::extract(w, h, free);
        assert_eq!(t.graph.node_count(), 2, "{:?}", t.graph);
        assert_eq!(t.graph.edge_count(), 1);
        let door = &t.graph.edge_weights().next().unwrap();
        assert_eq!(door.at, Pos::new(8, 4), "the doorway");
        assert_eq!(door.line, vec![Pos::new(8, 4)]);
        let (west, east) = (t.region_of(Pos::new(2, 2)).unwrap(), t.region_of(Pos::new(14, 6)).unwrap());
        assert_ne!(west, east);
        assert_eq!(t.graph[west].cells + t.graph[east].cells, 7 * 7 * 2 + 1);
        assert_eq!(t.route(Pos::new(1, 1), Pos::new(15, 7)), Some(vec![Pos::new(8, 4)]));
        assert_eq!(t.route(Pos::new(1, 1), Pos::new(3, 7)), Some(vec![]));
        assert_eq!(t.route(Pos::new(1, 1), Pos::new(8, 1)), None, "a wall is in no region");
    }

    #[test]
    fn a_corridor_between_rooms_is_a_region_and_dijkstra_takes_the_shorter_way() {
        // West and east rooms joined by a short corridor in the middle and a long one round
        // the top.
        let rows = [
            "###################",
            "#.................#",
            "#.###############.#",
            "#.###############.#",
            "#.....#######.....#",
            "#.....#######.....#",
            "#.................#",
            "#.....#######.....#",
            "#.....#######.....#",
            "###################",
        ];
        let (w, h, free) = grid(&rows);
        let t = Topology::extract(w, h, free);
        let (west, east) = (Pos::new(2, 2), Pos::new(16, 2));
        let route = t.route(west, east).unwrap();
        assert!(route.len() >= 2, "in and out of a corridor: {route:?}");
        assert!(route.iter().all(|d| d.y <= 4), "through the short corridor (y = 3), not round the top: {route:?}");
        assert!(t.graph.node_count() >= 4, "two rooms and two corridors: {}", t.graph.node_count());
        for y in 0..h as i32 {
            for x in 0..w as i32 {
                let p = Pos::new(x, y);
                let (_, _, free) = grid(&rows);
                assert_eq!(t.region_of(p).is_some(), free(p), "every free cell has a region, no wall has one: {p}");
            }
        }
    }

    #[test]
    fn the_skeleton_of_a_corridor_is_its_middle_line() {
        let rows = ["##############", "#............#", "#............#", "#............#", "##############"];
        let (w, h, free) = grid(&rows);
        let t = Topology::extract(w, h, free);
        assert!(t.skeleton.iter().all(|p| p.y == 2), "{:?}", t.skeleton);
        assert!(t.skeleton.len() >= 8, "{:?}", t.skeleton);
        assert_eq!(t.graph.node_count(), 1);
    }
}
