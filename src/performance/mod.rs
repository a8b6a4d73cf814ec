//! Performance awareness (Ch 4–5, SPEC §8): every agent's own Ns, Nr and visit counts C
//! in its believed coordinates, its effectiveness of coverage U (eq 4.9) after each step, and
//! the reward (eq 5.1) it earns for each step — the on-line metric DAEA and EDAEA steer by,
//! measured for every strategy as in Fig 5.2 ("the search agent receives reward after taking
//! each step") by the metrics' Record system, in the same pass over the agents.

mod effectiveness;

use bevy::prelude::*;

pub use effectiveness::Effectiveness;

use crate::field::Pos;
use crate::schedule::{ClearSet, ResetSet, SimReset};

/// Every agent's visit-count frame, kept across resets.
pub struct PerformancePlugin;

impl Plugin for PerformancePlugin {
    fn build(&self, app: &mut App) {
        app.init_resource::<SpareFrames>();
        app.add_systems(SimReset, (keep_frames.in_set(ClearSet::Keep), hand_out_frames.in_set(ResetSet::Start)));
    }
}

/// The visit-count frames of the previous run's agents, for the next run's: a new frame
/// would be allocated at each release, and its pages faulted in during the steps (512 KB an
/// agent on 512×512); a kept one is cleared in the reset instead.
#[derive(Resource, Debug, Default)]
struct SpareFrames(Vec<FrameValues<u16>>);

fn keep_frames(mut spare: ResMut<SpareFrames>, mut agents: Query<&mut Performance>) {
    for mut p in &mut agents {
        spare.0.push(std::mem::take(&mut p.counts));
    }
}

fn hand_out_frames(mut spare: ResMut<SpareFrames>, mut agents: Query<&mut Performance, Added<Performance>>) {
    for mut p in &mut agents {
        if let Some(mut frame) = spare.0.pop() {
            // A large frame is allocated anew, zeroed: its pages are backed only where the
            // agent goes (crate::limits::ZEROED_ANEW).
            if frame.values.len() >= crate::limits::ZEROED_ANEW {
                frame.values = vec![0; frame.values.len()];
            } else {
                frame.values.fill(0);
            }
            p.counts = frame;
        }
    }
}

/// One agent's performance account: Ns, Nr and C (Table 4.1) as its odometry records them,
/// and what eq 4.9 and 5.1 make of them.
#[derive(Component, Debug, Clone, Default, PartialEq)]
pub struct Performance {
    /// Ns: steps taken.
    pub steps: u32,
    /// Nr: unique cells stood on.
    pub unique_cells: u32,
    /// C: visits of each believed cell of the frame, sized at release.
    counts: FrameValues<u16>,
    /// The largest entry of C.
    pub max_visits: u16,
    /// U^t after the latest step (eq 4.9).
    pub coverage: f64,
    /// Σ R over the steps taken (eq 5.1).
    pub earned: f64,
    /// (step, U^t, earned so far), every `trace_every` steps when the run traces.
    pub trace: Vec<(u64, f32, f32)>,
}

impl Performance {
    /// C of a believed cell (0 beyond the frame).
    pub fn visits(&self, p: Pos) -> u32 {
        self.counts.get(p) as u32
    }

    /// How many cells were stood on exactly k times, for k = 0 (unused) ..= max_visits.
    pub fn visit_histogram(&self) -> Vec<u32> {
        let mut h = vec![0; self.max_visits as usize + 1];
        for &c in &self.counts.values {
            h[c as usize] += 1;
        }
        h[0] = 0;
        h
    }

    /// The reward (eq 5.1) of the step just taken, on cell `here`.
    fn step_reward(&self, e: &Effectiveness, here: Pos) -> f64 {
        e.reward(self.coverage, self.visits(here) as f64)
    }
}

impl Performance {
    /// After the moves (the metrics' Record system calls this for every agent): an arrival
    /// counts as a visit of the believed cell `here`, and a step spent in the field is scored
    /// by eq 4.9 and rewarded by eq 5.1; at a `trace` step the account is sampled at `now`.
    pub(crate) fn track(
        &mut self,
        e: &Effectiveness,
        frame: (u32, u32),
        here: Pos,
        arrived: bool,
        taken: u32,
        done: bool,
        trace: Option<u64>,
    ) {
        self.counts.fit(frame.0, frame.1);
        if arrived && let Some(c) = self.counts.get_mut(here) {
            *c = c.saturating_add(1);
            self.unique_cells += (*c == 1) as u32;
            self.max_visits = self.max_visits.max(*c);
        }
        if taken != self.steps {
            self.steps = taken;
            self.coverage = e.coverage(self.steps as f64, self.unique_cells as f64);
            self.earned += self.step_reward(e, here);
        }
        if let Some(now) = trace
            && self.unique_cells > 0
            && !done
        {
            self.trace.push((now, self.coverage as f32, self.earned as f32));
        }
    }
}

/// One value per cell of a frame (row-major), for per-agent tallies over believed cells.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct FrameValues<T> {
    values: Vec<T>,
    width: i32,
    height: i32,
}

impl<T: Copy + Default> FrameValues<T> {
    /// Sizes the tally for a `width` × `height` frame, all default, unless it already is.
    pub fn fit(&mut self, width: u32, height: u32) {
        if (self.width, self.height) != (width as i32, height as i32) {
            *self = Self { values: vec![T::default(); width as usize * height as usize], width: width as i32, height: height as i32 };
        }
    }

    #[inline]
    fn index(&self, p: Pos) -> Option<usize> {
        (p.x >= 0 && p.y >= 0 && p.x < self.width && p.y < self.height).then(|| (p.y * self.width + p.x) as usize)
    }

    /// The value of `p`; the default beyond the frame.
    #[inline]
    pub fn get(&self, p: Pos) -> T {
        self.index(p).map_or_else(T::default, |i| self.values[i])
    }

    #[inline]
    pub fn get_mut(&mut self, p: Pos) -> Option<&mut T> {
        self.index(p).map(|i| &mut self.values[i])
    }
}
