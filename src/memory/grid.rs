//! The occupancy grid memory of §5.2 (SPEC §5), in believed coordinates over a predefined
//! frame (§3.3: its size is known from outside, so an agent can tell when it is complete).

use bevy::math::IVec2;

use crate::agent::Window;
use crate::field::{NEIGHBOURS_8, Pos, Seen};

/// Occupancy of a cell never sensed.
pub const UNKNOWN: f32 = 0.5;
/// Occupancy of a cell sensed free (a pathway, possibly holding an agent).
pub const FREE: f32 = 0.0;
/// Occupancy of a cell sensed closed: rubble, a victim's part, or beyond the border.
pub const OCCUPIED: f32 = 1.0;

use crate::limits::ZEROED_ANEW;

/// Which state of which grid's occupancies and frame a reader saw: a grid's own number
/// (unique among all grids made, clones included) and how many changes it has had since.
/// Two equal revisions are the same occupancies and frame, so a search through memory may
/// keep what it found until the revision moves ([`super::PathSearch::toward`]).
///
/// A clone takes a new number (the clones diverge), and revisions are not part of a grid's
/// equality.
#[derive(Debug)]
pub struct Revision {
    grid: u64,
    changes: u64,
    /// Cells whose visit count has gone from none to some or back: with `changes`, what
    /// tells a reader that new ground (known free, never stood on) may have changed.
    first_visits: u64,
}

impl Revision {
    fn fresh() -> Self {
        static GRIDS: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(0);
        Self { grid: GRIDS.fetch_add(1, std::sync::atomic::Ordering::Relaxed), changes: 0, first_visits: 0 }
    }

    /// The grid and change this revision is, for a cache to compare.
    pub fn key(&self) -> (u64, u64) {
        (self.grid, self.changes)
    }

    /// [`Self::key`] with the first visits: two equal ground keys are the same new ground
    /// (EDAEA's unbounded V keeps its distances to it until this moves).
    pub fn ground_key(&self) -> (u64, u64, u64) {
        (self.grid, self.changes, self.first_visits)
    }
}

impl Clone for Revision {
    fn clone(&self) -> Self {
        Self::fresh()
    }
}

impl PartialEq for Revision {
    fn eq(&self, _: &Self) -> bool {
        true
    }
}

/// An occupancy as stored: its bits XOR those of [`UNKNOWN`], so that an unknown cell is a
/// zero word and a fresh grid is zeroed memory. Exact for every value.
#[inline]
fn encode(v: f32) -> u32 {
    v.to_bits() ^ UNKNOWN.to_bits()
}

/// The occupancy a stored word holds (see [`encode`]).
#[inline]
fn decode(c: u32) -> f32 {
    f32::from_bits(c ^ UNKNOWN.to_bits())
}

/// One occupancy grid memory: what an agent (or a team sharing it) believes of its frame.
///
/// Besides the occupancy probabilities it keeps the visit counter of every cell (C[Nr] of
/// Alg 2) and the virtual walls of Brick & Mortar (§5.3: "visited" cells, equivalent to
/// obstacles). It also keeps, incrementally, how many cells are still *unresolved*: known
/// free and either never visited or next to an unknown cell. The memory is complete when
/// none is left — every pathway the agent can know of has been stood on, and standing on a
/// cell senses all eight around it, so nothing reachable remains unknown.
///
/// Every array of a fresh grid is zeroed memory — an unknown cell's occupancy is stored as
/// zero ([`encode`]), and the unknown neighbours as their shortfall from an empty memory's —
/// so the OS backs the pages an agent writes and no others: its memory grows with what it
/// has seen, not with the field (100 ANT agents on 2048×2048, docs/performance.md).
#[derive(Debug, Clone, PartialEq)]
pub struct MemoryGrid {
    width: i32,
    height: i32,
    /// Occupancy probabilities, [`encode`]d.
    occupancy: Vec<u32>,
    visits: Vec<u32>,
    walls: Vec<bool>,
    /// Per cell, how many of its in-frame 8-neighbours are known, stored as the empty grid's
    /// unknown count ([`Self::around_empty`]) less the unknown count now: frontier tests and
    /// the unresolved count stay O(1) per cell (they run for every cell a step senses anew).
    known_around: Vec<u8>,
    unresolved: u32,
    /// Known free cells next to an unknown cell of the frame: the memory is *known* — every
    /// cell it can reach sensed, free or occupied — when none is left (`filler-done=known`).
    frontiers: u32,
    /// Bounding box of the visited cells (min, max), to scan only where error cells can be.
    visited_box: Option<(Pos, Pos)>,
    /// The predefined frame the memory holds, from `lo` (inclusive) to `end` (exclusive):
    /// the whole grid, or a TeSLiSMA Filler's local M′×M′ frame (§6.2.3), beyond which
    /// cells read as closed (its virtual walls). Checked in place of the grid's bounds, so a
    /// frame costs nothing on the hot path.
    lo: Pos,
    end: Pos,
    /// Moves with every change of an occupancy or of the frame.
    revision: Revision,
}

impl MemoryGrid {
    /// An empty memory of a `width` × `height` frame: every cell unknown, nothing visited.
    pub fn new(width: u32, height: u32) -> Self {
        let cells = width as usize * height as usize;
        let (w, h) = (width as i32, height as i32);
        Self {
            width: w,
            height: h,
            occupancy: vec![0; cells],
            visits: vec![0; cells],
            walls: vec![false; cells],
            known_around: vec![0; cells],
            unresolved: 0,
            frontiers: 0,
            visited_box: None,
            lo: Pos::ZERO,
            end: Pos::new(w, h),
            revision: Revision::fresh(),
        }
    }

    /// The state of the occupancies and frame (see [`Revision`]).
    pub fn revision(&self) -> &Revision {
        &self.revision
    }

    /// Forgets everything: a small grid keeps its allocation, a large one is allocated anew
    /// ([`ZEROED_ANEW`]).
    pub fn clear(&mut self) {
        if self.occupancy.len() >= ZEROED_ANEW {
            *self = Self::new(self.width(), self.height());
            return;
        }
        self.occupancy.fill(0);
        self.visits.fill(0);
        self.walls.fill(false);
        self.known_around.fill(0);
        self.unresolved = 0;
        self.frontiers = 0;
        self.visited_box = None;
        (self.lo, self.end) = (Pos::ZERO, Pos::new(self.width, self.height));
        self.revision.changes += 1;
    }

    pub fn width(&self) -> u32 {
        self.width as u32
    }

    pub fn height(&self) -> u32 {
        self.height as u32
    }

    #[inline]
    fn index(&self, p: Pos) -> Option<usize> {
        (p.x >= self.lo.x && p.y >= self.lo.y && p.x < self.end.x && p.y < self.end.y)
            .then(|| p.y as usize * self.width as usize + p.x as usize)
    }

    /// How many of `p`'s 8-neighbours are in the grid: the unknown count of an empty memory.
    #[inline]
    fn around_empty(&self, p: Pos) -> u8 {
        let span = |v: i32, n: i32| 1 + (v > 0) as u8 + (v < n - 1) as u8;
        span(p.x, self.width) * span(p.y, self.height) - 1
    }

    /// How many of the in-frame 8-neighbours of `p` (at index `i`) are unknown.
    #[inline]
    fn unknown_around(&self, i: usize, p: Pos) -> u8 {
        self.around_empty(p).wrapping_sub(self.known_around[i])
    }

    /// All eight neighbours of `p` are in the frame: they sit at fixed offsets from its index.
    #[inline]
    fn is_interior(&self, p: Pos) -> bool {
        p.x > self.lo.x && p.y > self.lo.y && p.x < self.end.x - 1 && p.y < self.end.y - 1
    }

    /// The indices of the eight neighbours of an [interior](Self::is_interior) cell `p`, in the
    /// order of [`NEIGHBOURS_8`]: its own index and eight fixed offsets, no bounds checks.
    #[inline]
    fn ring_indices(&self, p: Pos) -> [usize; 8] {
        let (base, w) = (p.y as isize * self.width as isize + p.x as isize, self.width as isize);
        NEIGHBOURS_8.map(|d| (base + d.y as isize * w + d.x as isize) as usize)
    }

    pub fn contains(&self, p: Pos) -> bool {
        self.index(p).is_some()
    }

    /// The nearest cell of the frame: a believed pose never leaves the frame the agent knows.
    pub fn clamp(&self, p: Pos) -> Pos {
        p.clamp(self.lo, self.end - Pos::ONE)
    }

    /// Occupancy probability; beyond the frame a cell is known closed.
    #[inline]
    pub fn occupancy(&self, p: Pos) -> f32 {
        self.index(p).map_or(OCCUPIED, |i| decode(self.occupancy[i]))
    }

    /// Known free (SPEC §5: probability 0).
    #[inline]
    pub fn is_free(&self, p: Pos) -> bool {
        self.occupancy(p) == FREE
    }

    #[inline]
    pub fn is_unknown(&self, p: Pos) -> bool {
        self.occupancy(p) == UNKNOWN
    }

    /// Times the cell has been recorded as stood on (C[Nr] of Alg 2).
    #[inline]
    pub fn visits(&self, p: Pos) -> u32 {
        self.index(p).map_or(0, |i| self.visits[i])
    }

    /// The visit counts of the eight cells around `p`, in the order of [`NEIGHBOURS_8`] (0
    /// beyond the frame): one index and eight fixed offsets inside the frame, for ANT's
    /// least-visited choice on every agent-step.
    #[inline]
    pub fn visits_around(&self, p: Pos) -> [u32; 8] {
        if self.is_interior(p) {
            let (base, w) = (p.y as isize * self.width as isize + p.x as isize, self.width as isize);
            let around = &self.visits[(base - w - 1) as usize..=(base + w + 1) as usize];
            let at = |dx: isize, dy: isize| around[((dy + 1) * w + dx + 1) as usize];
            [at(1, 0), at(1, 1), at(0, 1), at(-1, 1), at(-1, 0), at(-1, -1), at(0, -1), at(1, -1)]
        } else {
            NEIGHBOURS_8.map(|d| self.visits(p + d))
        }
    }

    /// Which of the eight cells around `p` are [accessible](Self::is_accessible): bit k for
    /// direction k of [`NEIGHBOURS_8`]. One index and eight fixed offsets inside the frame,
    /// for Brick & Mortar's marking rule on every agent-step.
    #[inline]
    pub fn accessible_around(&self, p: Pos) -> u8 {
        let open = |i: usize| (decode(self.occupancy[i]) == FREE && !self.walls[i]) as u8;
        if self.is_interior(p) {
            self.ring_indices(p).iter().enumerate().fold(0, |ring, (k, &i)| ring | open(i) << k)
        } else {
            NEIGHBOURS_8.iter().enumerate().fold(0, |ring, (k, &d)| ring | (self.is_accessible(p + d) as u8) << k)
        }
    }

    /// Which of the eight cells around `p` are in the frame, and which are known free: bit k
    /// for direction k of [`NEIGHBOURS_8`]. One index and eight fixed offsets inside the
    /// frame, for the searches through memory ([`super::PathSearch`]), which ask it of every
    /// cell they reach.
    #[inline]
    pub fn around(&self, p: Pos) -> (u8, u8) {
        if self.is_interior(p) {
            let free = |i: usize| (decode(self.occupancy[i]) == FREE) as u8;
            (u8::MAX, self.ring_indices(p).iter().enumerate().fold(0, |ring, (k, &i)| ring | free(i) << k))
        } else {
            NEIGHBOURS_8.iter().enumerate().fold((0, 0), |(inside, free), (k, &d)| {
                (inside | (self.contains(p + d) as u8) << k, free | (self.is_free(p + d) as u8) << k)
            })
        }
    }

    /// A Brick & Mortar virtual wall (§5.3).
    #[inline]
    pub fn is_wall(&self, p: Pos) -> bool {
        self.index(p).is_some_and(|i| self.walls[i])
    }

    /// Known free, not walled: a cell Brick & Mortar may still enter.
    #[inline]
    pub fn is_accessible(&self, p: Pos) -> bool {
        self.index(p).is_some_and(|i| decode(self.occupancy[i]) == FREE && !self.walls[i])
    }

    /// Known free and next to an unknown cell of the frame: Yamauchi's frontier (§5.2).
    pub fn is_frontier(&self, p: Pos) -> bool {
        self.index(p).is_some_and(|i| decode(self.occupancy[i]) == FREE && self.unknown_around(i, p) > 0)
    }

    /// Cells still to resolve before the memory is complete (see the type's docs).
    pub fn unresolved(&self) -> u32 {
        self.unresolved
    }

    /// No known pathway left unvisited or next to the unknown (§3.3, §5.5: "fills its
    /// occupancy grid memory").
    pub fn is_complete(&self) -> bool {
        self.unresolved == 0
    }

    /// Every cell the memory can reach is known, free or occupied, whether stood on or not:
    /// no known free cell of the frame is next to an unknown one (Alg 8 l.1616: "ogm is
    /// completed", read as an occupancy grid with nothing left to sense).
    pub fn is_known(&self) -> bool {
        self.frontiers == 0
    }

    /// Cells of the frame recorded free.
    pub fn known_free(&self) -> usize {
        self.frame_cells().filter(|&p| self.is_free(p)).count()
    }

    /// What is recorded of a cell of the grid, whatever the frame: (occupancy, visits).
    pub fn recorded(&self, p: Pos) -> Option<(f32, u32)> {
        (p.x >= 0 && p.y >= 0 && p.x < self.width && p.y < self.height).then(|| {
            let i = p.y as usize * self.width as usize + p.x as usize;
            (decode(self.occupancy[i]), self.visits[i])
        })
    }

    /// The occupancy recorded of the cells `xs` of row `y`, whatever the frame, if they are
    /// all in the grid: EDAEA's filter reads the square around its window row by row.
    pub fn recorded_row(&self, y: i32, xs: std::ops::Range<i32>) -> Option<impl Iterator<Item = f32> + '_> {
        let inside = y >= 0 && y < self.height && xs.start >= 0 && xs.end <= self.width;
        inside.then(|| {
            let row = y as usize * self.width as usize;
            self.occupancy[row + xs.start as usize..row + xs.end as usize].iter().map(|&c| decode(c))
        })
    }

    /// Occupancy as recorded, whatever the frame (closed beyond the grid): what the agent
    /// compares its window with to localise itself — a Filler's virtual walls are no
    /// evidence against the pathways it sees beyond them.
    #[inline]
    pub fn recorded_occupancy(&self, p: Pos) -> f32 {
        self.recorded(p).map_or(OCCUPIED, |(o, _)| o)
    }

    /// The frame the memory holds now: its first cell and the cell past its last.
    pub fn frame(&self) -> (Pos, Pos) {
        (self.lo, self.end)
    }

    /// The frame of the whole grid.
    pub fn whole(&self) -> (Pos, Pos) {
        (Pos::ZERO, Pos::new(self.width, self.height))
    }

    /// The cells of the frame, row by row.
    pub fn frame_cells(&self) -> impl Iterator<Item = Pos> + use<> {
        let (lo, end) = (self.lo, self.end);
        (lo.y..end.y).flat_map(move |y| (lo.x..end.x).map(move |x| Pos::new(x, y)))
    }

    /// Holds only the frame from `lo` to `end` (clamped to the grid; the whole grid for
    /// `None`): a Filler confined to its local memory (§6.2.3), or freed again to travel and
    /// report. What was recorded outside is kept and reads again once the frame includes it.
    /// The unknown counts and the unresolved count are rebuilt for the new frame.
    pub fn set_frame(&mut self, frame: Option<(Pos, Pos)>) {
        let full = self.whole();
        let (lo, end) = frame.map_or(full, |(lo, end)| (lo.max(full.0), end.min(full.1)));
        (self.lo, self.end) = (lo, end.max(lo + Pos::ONE));
        self.revision.changes += 1;
        self.recount();
    }

    /// Rebuilds the unknown counts and the unresolved count from the cells.
    fn recount(&mut self) {
        let (mut unresolved, mut frontiers) = (0, 0);
        for p in self.frame_cells() {
            let i = self.index(p).expect("in the frame");
            // Inside the frame's border the eight sit at fixed offsets (a Filler's frame is
            // recounted each time it is set, §6.2.3).
            let unknown = if self.is_interior(p) {
                self.ring_indices(p).iter().filter(|&&j| decode(self.occupancy[j]) == UNKNOWN).count() as u8
            } else {
                NEIGHBOURS_8.iter().filter(|&&d| self.is_unknown(p + d)).count() as u8
            };
            let known = self.around_empty(p).wrapping_sub(unknown);
            // Unchanged cells are not written: their pages stay unbacked if never touched.
            if self.known_around[i] != known {
                self.known_around[i] = known;
            }
            unresolved += self.unresolved_at(i, p);
            frontiers += self.frontier_at(i, p);
        }
        (self.unresolved, self.frontiers) = (unresolved, frontiers);
    }

    /// Replaces the whole memory by `cell(p)` = (occupancy, visited) for every cell of the
    /// grid: a team member sent in again with the mother's global map loaded (§6.2.4).
    pub fn load(&mut self, cell: impl Fn(Pos) -> (f32, bool)) {
        self.clear();
        for y in 0..self.height {
            for x in 0..self.width {
                let p = Pos::new(x, y);
                let i = self.index(p).expect("in the grid");
                let (occupancy, visited) = cell(p);
                // An unknown cell stays a zero word, its page unwritten.
                if encode(occupancy) != 0 {
                    self.occupancy[i] = encode(occupancy);
                    self.revision.changes += 1;
                }
                if visited {
                    self.visits[i] = 1;
                    self.visited_box = Some(self.visited_box.map_or((p, p), |(lo, hi)| (lo.min(p), hi.max(p))));
                }
            }
        }
        self.recount();
    }

    /// Automatic filling (§6.2.3, Fig 6.11): every group of unknown cells of the frame is
    /// filled — as occupied (1) when real walls seal it, and with `virtual_wall` (0.75) when
    /// it touches the frame's border inside the field or a pathway the agent could not reach
    /// within its frame: there it cannot tell rubble from pathways. Returns the cells
    /// filled each way (real, virtual).
    pub fn fill_enclosed(&mut self, virtual_wall: f32) -> (usize, usize) {
        let (mut real, mut virt) = (0, 0);
        for (group, behind_virtual) in self.unknown_groups() {
            let value = if behind_virtual { virtual_wall } else { OCCUPIED };
            for p in &group {
                self.set_occupancy(*p, value);
            }
            if behind_virtual { virt += group.len() } else { real += group.len() }
        }
        (real, virt)
    }

    /// The walk round the areas real walls seal (§6.2.3: before automatic filling "the agent
    /// has closed an area inside its memory grid it should perform a wall following procedure
    /// around it"): the known free cells of the frame next to (8-adjacent) a wall cell of a
    /// sealed group — every cell from which that wall is followed. In a fixed order.
    pub fn sealed_wall_walk(&self) -> Vec<Pos> {
        let mut walk = Vec::new();
        for (group, behind_virtual) in self.unknown_groups() {
            if behind_virtual {
                continue;
            }
            for p in group {
                for d in NEIGHBOURS_8 {
                    let wall = p + d;
                    if self.index(wall).is_none_or(|j| decode(self.occupancy[j]) != OCCUPIED) {
                        continue;
                    }
                    walk.extend(NEIGHBOURS_8.iter().map(|&e| wall + e).filter(|&q| self.is_free(q)));
                }
            }
        }
        walk.sort_unstable_by_key(|p| (p.y, p.x));
        walk.dedup();
        walk
    }

    /// Every group (8-connected) of unknown cells of the frame, and whether it touches the
    /// frame's border inside the field or a known free cell (else real walls seal it).
    fn unknown_groups(&self) -> Vec<(Vec<Pos>, bool)> {
        let mut seen = vec![false; self.occupancy.len()];
        let mut groups = Vec::new();
        let grid = self.whole();
        for start in self.frame_cells() {
            let i = self.index(start).expect("in the frame");
            if seen[i] || !self.is_unknown(start) {
                continue;
            }
            let (mut group, mut stack, mut behind_virtual) = (Vec::new(), vec![start], false);
            seen[i] = true;
            while let Some(p) = stack.pop() {
                group.push(p);
                for d in NEIGHBOURS_8 {
                    let q = p + d;
                    match self.index(q) {
                        Some(j) if decode(self.occupancy[j]) == UNKNOWN && !seen[j] => {
                            seen[j] = true;
                            stack.push(q);
                        }
                        // A pathway the agent could not reach inside its frame leads in.
                        Some(j) => behind_virtual |= decode(self.occupancy[j]) == FREE,
                        None => behind_virtual |= q.cmpge(grid.0).all() && q.cmplt(grid.1).all(),
                    }
                }
            }
            groups.push((group, behind_virtual));
        }
        groups
    }

    /// Known free and never visited or next to an unknown cell: still to be stood on or
    /// looked past before the memory is complete.
    pub fn is_unresolved(&self, p: Pos) -> bool {
        self.index(p).is_some_and(|i| self.unresolved_at(i, p) == 1)
    }

    /// The unresolved status of cell `p`, at index `i` (see [`Self::is_unresolved`]).
    #[inline]
    fn unresolved_at(&self, i: usize, p: Pos) -> u32 {
        (decode(self.occupancy[i]) == FREE && (self.visits[i] == 0 || self.unknown_around(i, p) > 0)) as u32
    }

    /// Whether cell `p`, at index `i`, is known free next to an unknown cell of the frame.
    #[inline]
    fn frontier_at(&self, i: usize, p: Pos) -> u32 {
        (decode(self.occupancy[i]) == FREE && self.unknown_around(i, p) > 0) as u32
    }

    /// Sets the visit count of cell `p`, at index `i`, and keeps the unresolved count: visits
    /// touch that cell's status alone.
    #[inline]
    fn set_visits(&mut self, i: usize, p: Pos, visits: u32) {
        let before = self.unresolved_at(i, p);
        self.revision.first_visits += u64::from((self.visits[i] == 0) != (visits == 0));
        self.visits[i] = visits;
        self.unresolved = self.unresolved + self.unresolved_at(i, p) - before;
    }

    /// Sets the occupancy of `p` and keeps the unresolved count. It touches the cell's own
    /// status, and — when the cell leaves the unknown — its eight neighbours' unknown counts:
    /// a neighbour's status changes only when its last unknown neighbour becomes known (a
    /// visited free cell is then resolved), so only that is tested. This runs for every cell
    /// a step senses anew, the hot path of an exploring agent.
    fn set_occupancy(&mut self, p: Pos, value: f32) {
        if let Some(i) = self.index(p) {
            self.set_occupancy_at(i, p, value);
        }
    }

    /// [`Self::set_occupancy`] of the cell `p` of the frame, at index `i`.
    #[inline]
    fn set_occupancy_at(&mut self, i: usize, p: Pos, value: f32) {
        let old = decode(self.occupancy[i]);
        if old == value {
            return;
        }
        let before = (self.unresolved_at(i, p), self.frontier_at(i, p));
        self.occupancy[i] = encode(value);
        self.revision.changes += 1;
        self.unresolved = self.unresolved + self.unresolved_at(i, p) - before.0;
        self.frontiers = self.frontiers + self.frontier_at(i, p) - before.1;
        if old != UNKNOWN {
            return;
        }
        let leave_unknown = |m: &mut Self, j: usize, q: Pos| {
            m.known_around[j] += 1;
            if m.unknown_around(j, q) == 0 && decode(m.occupancy[j]) == FREE {
                m.frontiers -= 1;
                if m.visits[j] > 0 {
                    m.unresolved -= 1;
                }
            }
        };
        if self.is_interior(p) {
            for (j, d) in self.ring_indices(p).into_iter().zip(NEIGHBOURS_8) {
                leave_unknown(self, j, p + d);
            }
        } else {
            for d in NEIGHBOURS_8 {
                if let Some(j) = self.index(p + d) {
                    leave_unknown(self, j, p + d);
                }
            }
        }
    }

    /// Records what the agent senses (§3.1.1) around the cell it believes it stands on: that
    /// cell is free, and each window cell is free (pathway or teammate) or occupied.
    pub fn sense(&mut self, at: Pos, window: &Window) {
        let sensed: [f32; 8] = std::array::from_fn(|k| match window.seen(k) {
            Seen::Free | Seen::Agent(_) => FREE,
            Seen::Obstacle | Seen::Victim | Seen::Outside => OCCUPIED,
        });
        // Most steps sense nothing new: an interior cell's nine values are compared in place
        // before anything is written (the hot path of every memory-based agent-step).
        if self.is_interior(at) {
            let base = at.y as usize * self.width as usize + at.x as usize;
            let ring = self.ring_indices(at);
            let at_index = |i: usize| decode(self.occupancy[i]);
            let same = at_index(base) == FREE && ring.iter().zip(&sensed).all(|(&i, &v)| at_index(i) == v);
            if !same {
                self.set_occupancy_at(base, at, FREE);
                for ((i, d), &value) in ring.into_iter().zip(NEIGHBOURS_8).zip(&sensed) {
                    self.set_occupancy_at(i, at + d, value);
                }
            }
            return;
        }
        self.set_occupancy(at, FREE);
        for (d, &value) in NEIGHBOURS_8.iter().zip(&sensed) {
            self.set_occupancy(at + *d, value);
        }
    }

    /// Counts an arrival on `p`; true when it is the first (Nr grows, Alg 2 line 7).
    pub fn visit(&mut self, p: Pos) -> bool {
        let Some(i) = self.index(p) else { return false };
        let first = self.visits[i] == 0;
        if first {
            self.visited_box = Some(self.visited_box.map_or((p, p), |(lo, hi)| (lo.min(p), hi.max(p))));
            self.set_visits(i, p, 1);
        } else {
            self.visits[i] += 1;
        }
        first
    }

    /// Takes back one recorded arrival on `p` (a kidnap's lost records, SPEC §5).
    pub fn unvisit(&mut self, p: Pos) {
        let Some(i) = self.index(p) else { return };
        match self.visits[i] {
            0 => {}
            1 => self.set_visits(i, p, 0),
            _ => self.visits[i] -= 1,
        }
    }

    /// RF merging (§6.3.1): what `other` (a grid of the same size) records is combined with
    /// this grid by eq 6.6 read as the mother reads it: a cell unknown here takes the other's
    /// value; a sensed 0 or 1 outweighs a filled-in probability (0.75); two sensed readings
    /// that disagree cancel (eq 6.6 with equal confidence gives 0.5, unknown); of two filled-in
    /// probabilities the larger stays — agents in range exchange every step, and fusing the
    /// same guess again and again by eq 6.6 would drive it to certainty. Visits stay the
    /// agent's own.
    pub fn merge_from(&mut self, other: &MemoryGrid) {
        let sensed = |v: f32| v == FREE || v == OCCUPIED;
        for y in 0..self.height.min(other.height) {
            for x in 0..self.width.min(other.width) {
                let p = Pos::new(x, y);
                // What each recorded, a frame's virtual walls aside.
                let (a, b) = (self.recorded_occupancy(p), other.recorded_occupancy(p));
                if b == UNKNOWN || a == b || (sensed(a) && !sensed(b)) {
                    continue;
                }
                let merged = if a == UNKNOWN || sensed(b) && !sensed(a) {
                    b
                } else if sensed(a) {
                    UNKNOWN
                } else {
                    a.max(b)
                };
                // Inside this grid's frame only (a Filler's world is its frame).
                self.set_occupancy(p, merged);
            }
        }
    }

    /// Marks `p` as a virtual wall (§5.3 "visited").
    pub fn brick(&mut self, p: Pos) {
        if let Some(i) = self.index(p) {
            self.walls[i] = true;
        }
    }

    /// The odometry error of §5.4.4: a cell never stood on is recorded as free, visited and
    /// explored — for Brick & Mortar that is a virtual wall ("added to the list of visited
    /// and explored cells").
    pub fn record_false_visit(&mut self, p: Pos) {
        if self.index(p).is_none() {
            return;
        }
        self.set_occupancy(p, FREE);
        self.visit(p);
        self.brick(p);
    }

    /// The error cells §5.4.4 draws from: not visited, 8-adjacent to a visited cell, free,
    /// unknown or occupied alike. Calls `each` for every one, in a fixed order (row by row).
    ///
    /// Every error cell touches a visited one, so it lies within one cell of their box (the
    /// box only grows: a kidnap's forgotten cells leave it as it was). The box's rows are read
    /// into bit sets of visited cells, and a row's error cells are the unvisited ones under
    /// its own and its two neighbours' sets widened by a cell each way: the periodic error
    /// scans the box every few steps of every agent, and with eight reads per cell it was most
    /// of a Fig 7.1 step.
    pub fn for_each_error_cell(&self, mut each: impl FnMut(Pos)) {
        let Some((lo, hi)) = self.visited_box else { return };
        let (lo, hi) = (self.clamp(lo - IVec2::ONE), self.clamp(hi + IVec2::ONE));
        let (columns, rows) = ((hi.x - lo.x + 1) as usize, (hi.y - lo.y + 1) as usize);
        let words = columns.div_ceil(64);
        // Row r + 1 of `visited` is the box's row r; rows 0 and rows + 1 stay empty.
        let mut visited = vec![0u64; (rows + 2) * words];
        for r in 0..rows {
            let start = (lo.y as usize + r) * self.width as usize + lo.x as usize;
            let row = &mut visited[(r + 1) * words..(r + 2) * words];
            for (c, &v) in self.visits[start..start + columns].iter().enumerate() {
                row[c / 64] |= ((v > 0) as u64) << (c % 64);
            }
        }
        let widened = |row: &[u64], j: usize| {
            let (before, after) = (if j > 0 { row[j - 1] >> 63 } else { 0 }, row.get(j + 1).map_or(0, |w| w << 63));
            row[j] | row[j] << 1 | before | row[j] >> 1 | after
        };
        let last = if columns.is_multiple_of(64) { u64::MAX } else { (1 << (columns % 64)) - 1 };
        for r in 0..rows {
            let [below, here, above] = [r, r + 1, r + 2].map(|q| &visited[q * words..(q + 1) * words]);
            for j in 0..words {
                let near = widened(below, j) | widened(here, j) | widened(above, j);
                let mut errors = near & !here[j] & if j + 1 == words { last } else { u64::MAX };
                while errors != 0 {
                    let c = j * 64 + errors.trailing_zeros() as usize;
                    errors &= errors - 1;
                    each(Pos::new(lo.x + c as i32, lo.y + r as i32));
                }
            }
        }
    }

    /// The error cells as [`Self::for_each_error_cell`] finds them, one cell at a time (the
    /// reference of the tests).
    #[cfg(test)]
    fn error_cells_one_by_one(&self) -> Vec<Pos> {
        let Some((lo, hi)) = self.visited_box else { return Vec::new() };
        let (lo, hi) = (self.clamp(lo - IVec2::ONE), self.clamp(hi + IVec2::ONE));
        (lo.y..=hi.y)
            .flat_map(|y| (lo.x..=hi.x).map(move |x| Pos::new(x, y)))
            .filter(|&p| self.visits(p) == 0 && NEIGHBOURS_8.iter().any(|&d| self.visits(p + d) > 0))
            .collect()
    }

    /// Recomputes the unresolved count from the occupancies and visits alone (for tests of
    /// the incremental bookkeeping).
    pub fn count_unresolved(&self) -> u32 {
        (0..self.height)
            .flat_map(|y| (0..self.width).map(move |x| Pos::new(x, y)))
            .filter(|&p| self.is_free(p) && (self.visits(p) == 0 || NEIGHBOURS_8.iter().any(|&d| self.is_unknown(p + d))))
            .count() as u32
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::field::CellCode;

    /// The error cells read through row bit sets are those found one cell at a time, in the
    /// same order: on grids narrower and wider than a word, sparse and dense visits, and
    /// under a frame that leaves visited cells outside.
    #[test]
    fn error_cells_by_rows_are_error_cells_one_by_one() {
        use rand::RngExt;
        let mut found = 0;
        for seed in 0..40u64 {
            let mut rng = crate::rng::rng_from(seed);
            let (w, h) = (10 + 7 * seed as u32 % 150, 5 + seed as u32 % 60);
            let mut m = MemoryGrid::new(w, h);
            let density = [0.01, 0.1, 0.5, 0.95][seed as usize % 4];
            for y in 0..h as i32 {
                for x in 0..w as i32 {
                    if rng.random_bool(density) {
                        m.visit(Pos::new(x, y));
                    }
                }
            }
            if seed % 3 == 0 {
                m.set_frame(Some((Pos::new(w as i32 / 4, h as i32 / 5), Pos::new(3 * w as i32 / 4, h as i32))));
            }
            let mut by_rows = Vec::new();
            m.for_each_error_cell(|p| by_rows.push(p));
            assert_eq!(by_rows, m.error_cells_one_by_one(), "seed {seed}, {w}x{h}");
            found += by_rows.len();
        }
        assert!(found > 5000, "{found} error cells");
    }

    fn all_free() -> Window {
        Window([CellCode::FREE; 8])
    }

    /// A 5×5 memory: the ring stood on, the 3×3 inside it believed rubble around an unknown
    /// centre — a sealed area, one wall cell of which (2, 1) may be false.
    fn sealed_centre() -> MemoryGrid {
        let mut m = MemoryGrid::new(5, 5);
        m.load(|p| {
            let inner = (1..=3).contains(&p.x) && (1..=3).contains(&p.y);
            match (inner, p == Pos::new(2, 2)) {
                (_, true) => (UNKNOWN, false),
                (true, false) => (OCCUPIED, false),
                (false, false) => (FREE, true),
            }
        });
        m
    }

    #[test]
    fn a_sealed_area_is_walked_round_and_a_false_wall_found_on_the_walk_unseals_it() {
        // Before filling, the walk round the sealed centre is every ring cell (each is next
        // to one of its walls); believed, the centre is filled as rubble.
        let m = sealed_centre();
        assert_eq!(m.sealed_wall_walk().len(), 16);
        assert_eq!(m.clone().fill_enclosed(0.75), (1, 0));
        // On the walk, standing on (2, 0), the agent sees (2, 1) is a pathway: the area is no
        // longer sealed, so it is not filled with 1 (EDAEA has a cell to explore there).
        let mut m = m;
        let o = CellCode::OBSTACLE;
        m.sense(
            Pos::new(2, 0),
            &Window([CellCode::FREE, o, CellCode::FREE, o, CellCode::FREE, CellCode::OUTSIDE, CellCode::OUTSIDE, CellCode::OUTSIDE]),
        );
        assert!(m.is_unresolved(Pos::new(2, 1)));
        assert!(m.sealed_wall_walk().is_empty());
        assert_eq!(m.fill_enclosed(0.75), (0, 1));
    }

    #[test]
    fn sensing_and_visiting_resolve_cells_and_complete_a_closed_room() {
        // A 3×3 frame: standing in the middle senses all of it.
        let mut m = MemoryGrid::new(3, 3);
        m.sense(Pos::new(1, 1), &all_free());
        assert_eq!(m.unresolved(), 9, "nine free cells, none visited");
        m.visit(Pos::new(1, 1));
        assert_eq!(m.unresolved(), 8);
        for y in 0..3 {
            for x in 0..3 {
                if (x, y) != (1, 1) {
                    m.visit(Pos::new(x, y));
                }
            }
        }
        assert!(m.is_complete());
        assert_eq!(m.count_unresolved(), 0);
        m.unvisit(Pos::new(0, 0));
        assert_eq!(m.unresolved(), 1);
    }

    #[test]
    fn the_ring_of_accessible_cells_reads_the_same_inside_the_frame_and_at_its_border() {
        let mut m = MemoryGrid::new(4, 4);
        let mut w = all_free();
        w.0[3] = CellCode::OBSTACLE; // north-west
        m.sense(Pos::new(1, 1), &w);
        m.sense(Pos::new(2, 2), &all_free());
        m.brick(Pos::new(2, 1));
        for y in 0..4 {
            for x in 0..4 {
                let p = Pos::new(x, y);
                let each = NEIGHBOURS_8.iter().enumerate().fold(0, |ring, (k, &d)| ring | (m.is_accessible(p + d) as u8) << k);
                assert_eq!(m.accessible_around(p), each, "around {p}");
            }
        }
    }

    #[test]
    fn a_visited_cell_next_to_the_unknown_stays_unresolved() {
        let mut m = MemoryGrid::new(5, 1);
        let mut w = Window([CellCode::OUTSIDE; 8]);
        w.0[0] = CellCode::FREE; // east
        w.0[4] = CellCode::FREE; // west
        m.sense(Pos::new(2, 0), &w);
        m.visit(Pos::new(2, 0));
        assert_eq!(m.unresolved(), 2, "(1,0) and (3,0): free, unvisited");
        m.record_false_visit(Pos::new(3, 0));
        assert!(m.is_frontier(Pos::new(3, 0)), "(4,0) is still unknown");
        assert_eq!(m.unresolved(), m.count_unresolved());
        assert!(m.is_wall(Pos::new(3, 0)) && !m.is_accessible(Pos::new(3, 0)));
        assert_eq!(m.occupancy(Pos::new(-1, 0)), OCCUPIED, "beyond the frame is closed");
    }

    #[test]
    fn rf_merging_takes_the_unknown_keeps_sensed_over_filled_and_cancels_disagreement() {
        let cells = [FREE, UNKNOWN, OCCUPIED, 0.75, FREE, 0.75];
        let other = [UNKNOWN, OCCUPIED, FREE, 0.75, 0.75, FREE];
        let grid = |values: [f32; 6]| {
            let mut m = MemoryGrid::new(6, 1);
            m.load(|p| (values[p.x as usize], false));
            m
        };
        let mut a = grid(cells);
        a.merge_from(&grid(other));
        let got: Vec<f32> = (0..6).map(|x| a.occupancy(Pos::new(x, 0))).collect();
        // Unknown there: kept; unknown here: taken; sensed 1 vs 0: cancel; 0.75 twice: 0.75
        // (no double counting); sensed 0 vs filled 0.75: the sensed stays; filled vs sensed
        // 0: the sensed wins.
        assert_eq!(got, [FREE, OCCUPIED, UNKNOWN, 0.75, FREE, FREE]);
        let mut b = grid([0.75, 0.9, UNKNOWN, UNKNOWN, UNKNOWN, UNKNOWN]);
        b.merge_from(&grid([0.9, 0.75, UNKNOWN, UNKNOWN, UNKNOWN, UNKNOWN]));
        assert_eq!((b.occupancy(Pos::new(0, 0)), b.occupancy(Pos::new(1, 0))), (0.9, 0.9));
    }

    /// Stored as zero words, every occupancy reads back exactly as written (−0, subnormals,
    /// the mother's probabilities), and the unknown counts hold at the grid's edges and a
    /// frame's: random senses, visits and frames on a small grid keep the incremental
    /// unresolved count and the frontier equal to their recomputation from scratch.
    #[test]
    fn the_zeroed_encoding_reads_back_exactly_and_keeps_the_counts_at_every_edge() {
        for v in [FREE, UNKNOWN, OCCUPIED, 0.75, -0.0, 1e-40, 0.123_456_79, 0.999_999_9] {
            assert_eq!(decode(encode(v)).to_bits(), v.to_bits(), "{v}");
        }
        assert_eq!(encode(UNKNOWN), 0, "unknown is the zero word");
        let (w, h) = (9, 7);
        let mut m = MemoryGrid::new(w, h);
        let mut seed = 12345u64;
        let mut next = |n: u64| {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (seed >> 33) % n
        };
        for round in 0..3000 {
            let at = Pos::new(next(w as u64) as i32, next(h as u64) as i32);
            let mut window = all_free();
            for k in 0..8 {
                if next(3) == 0 {
                    window.0[k] = CellCode::OBSTACLE;
                }
            }
            match next(40) {
                0 => {
                    let lo = Pos::new(next(4) as i32, next(3) as i32);
                    m.set_frame(Some((lo, lo + Pos::new(2 + next(6) as i32, 2 + next(5) as i32))));
                }
                1 => m.set_frame(None),
                2 => m.unvisit(at),
                3..=12 => {
                    m.visit(at);
                }
                _ => m.sense(at, &window),
            }
            let (lo, end) = m.frame();
            let frame_count = (lo.y..end.y)
                .flat_map(|y| (lo.x..end.x).map(move |x| Pos::new(x, y)))
                .filter(|&p| m.is_free(p) && (m.visits(p) == 0 || NEIGHBOURS_8.iter().any(|&d| m.is_unknown(p + d))))
                .count() as u32;
            assert_eq!(m.unresolved(), frame_count, "round {round}");
            let known = !m.frame_cells().any(|p| m.is_free(p) && NEIGHBOURS_8.iter().any(|&d| m.is_unknown(p + d)));
            assert_eq!(m.is_known(), known, "round {round}");
            for p in m.frame_cells() {
                let frontier = m.is_free(p) && NEIGHBOURS_8.iter().any(|&d| m.is_unknown(p + d));
                assert_eq!(m.is_frontier(p), frontier, "round {round}, {p}");
                let unresolved = m.is_free(p) && (m.visits(p) == 0 || frontier);
                assert_eq!(m.is_unresolved(p), unresolved, "round {round}, {p}");
            }
        }
        let mut cleared = m.clone();
        cleared.clear();
        assert_eq!(cleared, MemoryGrid::new(w, h), "a cleared grid is a new one");
    }
}
