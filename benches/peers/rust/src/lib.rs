//! The BRW (Alg 4) and ANT (Alg 2, 8-neighbourhood) models of usar, engine-free, for the
//! side-by-side benchmark: the map, the 8-cell window, each agent's decision. Each engine
//! (`bin/krabmaga.rs`, `bin/raw.rs`) only stores agents, schedules them and moves them by
//! usar's rules (SPEC §2):
//!
//! - every agent senses its window at the start of the step and decides on it;
//! - an agent aims only at a cell its window shows free of obstacles, victims and agents;
//! - two agents aiming at one cell: the lower id takes it, the other waits;
//! - after the moves the mother releases the next agent into the entrance if it is empty;
//! - a victim is discovered when one of its cells is in the window of an agent arriving
//!   (moved or released); a first-victim run stops at that step.

pub mod cli;

use rand::Rng;
pub use rand_pcg::Pcg64Mcg as Rng64;

/// E, NE, N, NW, W, SW, S, SE: counter-clockwise from east, as usar's `NEIGHBOURS_8`.
pub const DIRS: [(i32, i32); 8] = [(1, 0), (1, 1), (0, 1), (-1, 1), (-1, 0), (-1, -1), (0, -1), (1, -1)];

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Cell {
    Free,
    Obstacle,
    Victim,
}

/// A search field read from a MovingAI `.map` as `usar export --format map` writes it
/// (`.` free, `@` obstacle, `V` victim; the first row is the north edge).
#[derive(Debug, Clone)]
pub struct Map {
    pub width: i32,
    pub height: i32,
    pub cells: Vec<Cell>,
    /// Whether a victim cell is in the 8-cell window of each cell.
    pub sees_victim: Vec<bool>,
    /// The free cell nearest the south-west corner (usar's rule for imported maps).
    pub entrance: (i32, i32),
}

impl Map {
    pub fn load(path: &str) -> Result<Map, String> {
        let text = std::fs::read_to_string(path).map_err(|e| format!("{path}: {e}"))?;
        let mut lines = text.lines();
        let mut header = |key: &str| -> Result<String, String> {
            let line = lines.next().ok_or(format!("{path}: missing '{key}'"))?;
            line.strip_prefix(key).map(|v| v.trim().to_string()).ok_or(format!("{path}: expected '{key}', found '{line}'"))
        };
        header("type")?;
        let height: i32 = header("height")?.parse().map_err(|_| format!("{path}: bad height"))?;
        let width: i32 = header("width")?.parse().map_err(|_| format!("{path}: bad width"))?;
        header("map")?;
        let mut cells = vec![Cell::Obstacle; (width * height) as usize];
        let rows: Vec<&str> = lines.filter(|l| !l.trim().is_empty()).collect();
        if rows.len() != height as usize {
            return Err(format!("{path}: {} rows for a height of {height}", rows.len()));
        }
        for (r, row) in rows.iter().enumerate() {
            let y = height - 1 - r as i32;
            for (x, c) in row.chars().enumerate() {
                cells[(y * width + x as i32) as usize] = match c {
                    '.' | 'G' | 'S' => Cell::Free,
                    'V' => Cell::Victim,
                    _ => Cell::Obstacle,
                };
            }
        }
        let mut map = Map { width, height, cells, sees_victim: Vec::new(), entrance: (0, 0) };
        map.sees_victim = (0..width * height)
            .map(|i| DIRS.iter().any(|&(dx, dy)| map.cell(i % width + dx, i / width + dy) == Cell::Victim))
            .collect();
        map.entrance = (0..width * height)
            .filter(|&i| map.cells[i as usize] == Cell::Free)
            .map(|i| (i % width, i / width))
            .min_by_key(|&(x, y)| (x * x + y * y, y, x))
            .ok_or(format!("{path}: no free cell"))?;
        Ok(map)
    }

    #[inline]
    pub fn index(&self, x: i32, y: i32) -> usize {
        (y * self.width + x) as usize
    }

    /// The cell at (x, y); outside the field is an obstacle.
    #[inline]
    pub fn cell(&self, x: i32, y: i32) -> Cell {
        if x < 0 || y < 0 || x >= self.width || y >= self.height { Cell::Obstacle } else { self.cells[self.index(x, y)] }
    }

    /// Eq 3.1's cap on a segment: the larger side.
    pub fn cap(&self) -> u32 {
        self.width.max(self.height) as u32
    }
}

/// What an agent sees in one window cell.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Seen {
    /// Obstacle, victim or outside the field.
    Blocked,
    Free,
    Agent(u16),
}

impl Seen {
    #[inline]
    fn open(self) -> bool {
        self == Seen::Free
    }

    /// A pathway, whether or not an agent stands on it.
    #[inline]
    fn terrain_free(self) -> bool {
        self != Seen::Blocked
    }
}

pub type Window = [Seen; 8];

/// The 8-cell window of (x, y), given which cells are pathways inside the field (`free`) and
/// who stands where: each engine answers both from its own storage.
#[inline]
pub fn window(x: i32, y: i32, free: impl Fn(i32, i32) -> bool, occupant: impl Fn(i32, i32) -> Option<u16>) -> Window {
    DIRS.map(|(dx, dy)| match free(x + dx, y + dy) {
        true => occupant(x + dx, y + dy).map_or(Seen::Free, Seen::Agent),
        false => Seen::Blocked,
    })
}

/// No corner cutting: a diagonal needs both orthogonal cells free of obstacles.
#[inline]
fn corner_ok(w: &Window, k: usize) -> bool {
    k % 2 == 0 || (w[(k + 7) % 8].terrain_free() && w[(k + 1) % 8].terrain_free())
}

#[inline]
fn can_move(w: &Window, k: usize) -> bool {
    w[k].open() && corner_ok(w, k)
}

/// Alg 4 with eq 3.1: straight segments of ω = max(1, round(|1/Z|)) steps (Z by Box–Muller,
/// capped at the larger side), a new random open direction of the four when ω runs out or the
/// cell ahead is closed.
#[derive(Debug, Clone, Default)]
pub struct Brownian {
    heading: Option<usize>,
    remaining: u32,
    spare: Option<f64>,
}

impl Brownian {
    fn normal(&mut self, rng: &mut Rng64) -> f64 {
        if let Some(z) = self.spare.take() {
            return z;
        }
        let u1 = 1.0 - rng.random::<f64>();
        let u2 = rng.random::<f64>();
        let r = (-2.0 * u1.ln()).sqrt();
        let a = std::f64::consts::TAU * u2;
        self.spare = Some(r * a.sin());
        r * a.cos()
    }

    /// The direction (an index of [`DIRS`], always orthogonal) of this step's move, if any.
    pub fn decide(&mut self, w: &Window, rng: &mut Rng64, cap: u32) -> Option<usize> {
        if let Some(h) = self.heading
            && self.remaining > 0
            && w[h].open()
        {
            self.remaining -= 1;
            return Some(h);
        }
        let omega = ((1.0 / self.normal(rng)).abs().round().min(cap as f64) as u32).clamp(1, cap.max(1));
        let (mut open, mut n) = ([0usize; 4], 0);
        for k in (0..8).step_by(2) {
            if w[k].open() {
                open[n] = k;
                n += 1;
            }
        }
        if n == 0 {
            *self = Self { spare: self.spare, ..Self::default() };
            return None;
        }
        let h = open[rng.random_range(0..n)];
        self.heading = Some(h);
        self.remaining = omega - 1;
        Some(h)
    }
}

/// Alg 2 with usar's traffic rules: the least-visited free neighbour of eight by the agent's
/// own visit counts (ties at random); a teammate standing there is waited for, or given way to
/// at once if its id is lower, or after `PATIENCE` steps with probability ½ a step; giving way
/// is a step to a random open cell and up to `PATIENCE` more in that direction.
#[derive(Debug, Clone)]
pub struct Ant {
    visits: Vec<u32>,
    blocked: u32,
    backoff: u32,
    heading: usize,
}

/// usar's default `patience`.
pub const PATIENCE: u32 = 3;

impl Ant {
    pub fn new(map: &Map) -> Self {
        Self { visits: vec![0; map.cells.len()], blocked: 0, backoff: 0, heading: 0 }
    }

    pub fn arrive(&mut self, map: &Map, x: i32, y: i32) {
        self.visits[map.index(x, y)] += 1;
    }

    pub fn decide(&mut self, map: &Map, x: i32, y: i32, id: u16, w: &Window, rng: &mut Rng64) -> Option<usize> {
        let (mut best, mut ties, mut choice) = (u32::MAX, 0u32, None);
        for k in 0..8 {
            if !(w[k].terrain_free() && corner_ok(w, k)) {
                continue;
            }
            let v = self.visits[map.index(x + DIRS[k].0, y + DIRS[k].1)];
            if v < best {
                (best, ties, choice) = (v, 1, Some(k));
            } else if v == best {
                ties += 1;
                if rng.random_range(0..ties) == 0 {
                    choice = Some(k);
                }
            }
        }
        let k = choice?;
        if self.backoff > 0 {
            self.backoff -= 1;
            if can_move(w, self.heading) {
                return Some(self.heading);
            }
            self.backoff = 0;
        }
        if can_move(w, k) {
            self.blocked = 0;
            return Some(k);
        }
        let Seen::Agent(other) = w[k] else { return None };
        self.blocked += 1;
        if !(other < id || (self.blocked > PATIENCE && rng.random::<bool>())) {
            return None;
        }
        self.blocked = 0;
        let (mut open, mut n) = ([0usize; 8], 0);
        for j in 0..8 {
            if can_move(w, j) {
                open[n] = j;
                n += 1;
            }
        }
        if n == 0 {
            return None;
        }
        self.heading = open[rng.random_range(0..n)];
        self.backoff = rng.random_range(0..=PATIENCE);
        Some(self.heading)
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Model {
    Brw,
    Ant,
}

#[derive(Debug, Clone)]
pub enum Brain {
    Brw(Brownian),
    Ant(Ant),
}

/// One robot: id (release order), cell, strategy state and its own random stream.
#[derive(Debug, Clone)]
pub struct Walker {
    pub id: u16,
    pub x: i32,
    pub y: i32,
    pub brain: Brain,
    pub rng: Rng64,
}

impl Walker {
    /// Released into the entrance; returns it and whether it sees a victim there.
    pub fn release(model: Model, id: u16, map: &Map, run_seed: u64) -> (Self, bool) {
        use rand::SeedableRng;
        let brain = match model {
            Model::Brw => Brain::Brw(Brownian::default()),
            Model::Ant => Brain::Ant(Ant::new(map)),
        };
        let rng = Rng64::seed_from_u64(run_seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) ^ id as u64);
        let mut w = Self { id, x: map.entrance.0, y: map.entrance.1, brain, rng };
        let seen = w.arrive(map, w.x, w.y);
        (w, seen)
    }

    /// This step's target cell, if it moves.
    #[inline]
    pub fn decide(&mut self, map: &Map, w: &Window) -> Option<(i32, i32)> {
        let k = match &mut self.brain {
            Brain::Brw(b) => b.decide(w, &mut self.rng, map.cap()),
            Brain::Ant(a) => a.decide(map, self.x, self.y, self.id, w, &mut self.rng),
        }?;
        Some((self.x + DIRS[k].0, self.y + DIRS[k].1))
    }

    /// Enters (x, y); whether a victim is in view there.
    #[inline]
    pub fn arrive(&mut self, map: &Map, x: i32, y: i32) -> bool {
        (self.x, self.y) = (x, y);
        if let Brain::Ant(a) = &mut self.brain {
            a.arrive(map, x, y);
        }
        map.sees_victim[map.index(x, y)]
    }
}
