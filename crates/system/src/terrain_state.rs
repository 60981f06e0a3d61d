//! The terrain's changing state, shared by every contact of a run: the multi-pass rut map
//! (issue 5, item 2). It is part of the simulation state (snapshotted with it); contacts read it
//! during rate evaluations and write it only in `after_step`, from the accepted state, so an
//! evaluation stays a pure function of the state. A deformable height field (ruts and berms that
//! change the surface itself) belongs here too, beside the rut map: contacts would read it as an
//! offset of their environment surface and the after-step stage would write it.
//!
//! The rut map is a regular grid of square cells of side `cell_m` over the world's (x, y). Per
//! cell it stores the deepest plastic sinkage the soil has reached, so a following wheel rolls in
//! the leading wheel's rut and reloads along seed eq. (C.4). Each wheel that uses it has a user
//! id, given when the scenario is built (file order).
//!
//! A wheel must not reload on the rut it is digging right now: under a rolling wheel the soil
//! ahead is the one it compresses. So a cell a wheel is pressing is *pending* for that wheel: the
//! other wheels see it at once, the wheel itself only once its contact line has left the cell by
//! more than a cell length (then the depth is committed to the cell's memory; the margin keeps
//! round-off jitter across a cell boundary from committing a rut still being dug). A wheel that
//! drives back, or lifts off and lands again, therefore reloads on its own old rut.
//!
//! Writes take maxima, which commute, so the map does not depend on the order in which the
//! wheels' `after_step` run; storage is a `BTreeMap` (sparse, ordered: deterministic).
//!
//! Energy: the memory is the soil's plastic state, not an energy store; an update of the map
//! removes no stored energy.

use std::collections::{BTreeMap, BTreeSet};

/// The terrain's changing state in a run; empty (no memory) by default.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct TerrainState {
    /// The multi-pass rut map, if any component asked for one.
    pub ruts: Option<RutMap>,
}

impl TerrainState {
    /// Makes sure a rut map of cell side `cell_m` exists and knows user `user`. Two users asking
    /// for different cell sizes is an error (they would not share one map).
    pub fn require_ruts(&mut self, cell_m: f64, user: usize) -> Result<(), String> {
        let map = self.ruts.get_or_insert_with(|| RutMap::new(cell_m));
        if map.cell_m != cell_m {
            return Err(format!(
                "the terrain memory has cells of {} m, this wheel asks for {cell_m} m",
                map.cell_m
            ));
        }
        if map.pressed.len() <= user {
            map.pressed.resize(user + 1, BTreeSet::new());
        }
        Ok(())
    }
}

/// A cell index: `(floor(x / cell_m), floor(y / cell_m))`.
pub type CellKey = (i64, i64);

/// One cell's memory.
#[derive(Debug, Clone, Default, PartialEq)]
struct Cell {
    /// Depth left by patches that have left the cell [m].
    committed: f64,
    /// Depth of the wheels pressing the cell now, by wheel id (ascending).
    pending: Vec<(usize, f64)>,
}

impl Cell {
    /// What wheel `user` sees: the committed rut and the other wheels' pending ones.
    fn seen_by(&self, user: usize) -> f64 {
        self.pending
            .iter()
            .filter(|(u, _)| *u != user)
            .fold(self.committed, |a, (_, z)| a.max(*z))
    }
}

/// A rectangular patch on the terrain, in world coordinates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Footprint {
    /// Origin of the patch (the contact point), world x, y [m].
    pub origin_m: [f64; 2],
    /// Unit heading of the wheel projected on (x, y).
    pub heading: [f64; 2],
    /// The patch extends from the origin to `length_m` along the heading (negative: backwards) [m].
    pub length_m: f64,
    /// Its full width across the heading, centred on the origin [m].
    pub width_m: f64,
}

/// Calls `row(i, j0, j1)` for every cell column `i` the footprint's rectangle crosses, with the
/// range `j0..=j1` of the cells it covers in that column: the rectangle is convex, so within the
/// strip `x ∈ [i c, (i + 1) c]` its y-extent is that of its four edges clipped to the strip.
fn for_each_row(cell_m: f64, f: &Footprint, mut row: impl FnMut(i64, i64, i64)) {
    let [hx, hy] = f.heading;
    let (lx, ly) = (-hy, hx); // the heading turned +90° about z
    let [ox, oy] = f.origin_m;
    let half = 0.5 * f.width_m;
    let a = f.length_m;
    let corners = [
        (ox - half * lx, oy - half * ly),
        (ox + half * lx, oy + half * ly),
        (ox + a * hx + half * lx, oy + a * hy + half * ly),
        (ox + a * hx - half * lx, oy + a * hy - half * ly),
    ];
    if corners
        .iter()
        .any(|(x, y)| !(x.is_finite() && y.is_finite()))
    {
        return;
    }
    let key = |v: f64| (v / cell_m).floor() as i64;
    let (x_min, x_max) = corners
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), c| {
            (lo.min(c.0), hi.max(c.0))
        });
    for i in key(x_min)..=key(x_max) {
        let (xa, xb) = (
            (i as f64 * cell_m).max(x_min),
            ((i + 1) as f64 * cell_m).min(x_max),
        );
        let (mut y_min, mut y_max) = (f64::INFINITY, f64::NEG_INFINITY);
        for k in 0..4 {
            let (p, q) = (corners[k], corners[(k + 1) % 4]);
            let dx = q.0 - p.0;
            let (t0, t1) = if dx.abs() < 1e-15 {
                if p.0 < xa || p.0 > xb {
                    continue;
                }
                (0.0, 1.0)
            } else {
                let (ta, tb) = ((xa - p.0) / dx, (xb - p.0) / dx);
                (ta.min(tb).max(0.0), ta.max(tb).min(1.0))
            };
            if t0 > t1 {
                continue;
            }
            for t in [t0, t1] {
                let y = p.1 + t * (q.1 - p.1);
                y_min = y_min.min(y);
                y_max = y_max.max(y);
            }
        }
        if y_min <= y_max {
            row(i, key(y_min), key(y_max));
        }
    }
}

/// The rut map: per cell the deepest sinkage reached, and the cells each user presses now.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct RutMap {
    cell_m: f64,
    cells: BTreeMap<CellKey, Cell>,
    /// The cells each user is pressing, by user id.
    pressed: Vec<BTreeSet<CellKey>>,
}

impl RutMap {
    /// An empty map (virgin soil everywhere) with square cells of side `cell_m` (> 0, checked
    /// by the section's spec).
    pub fn new(cell_m: f64) -> Self {
        Self {
            cell_m,
            ..Self::default()
        }
    }

    /// The cell side [m].
    pub fn cell_m(&self) -> f64 {
        self.cell_m
    }

    /// Registers a user and returns its id (ids count up in registration order).
    pub fn register(&mut self) -> usize {
        self.pressed.push(BTreeSet::new());
        self.pressed.len() - 1
    }

    /// The cells a footprint covers, as a set (for the writes in `record`).
    pub fn cells(&self, f: &Footprint) -> BTreeSet<CellKey> {
        let mut out = BTreeSet::new();
        for_each_row(self.cell_m, f, |i, j0, j1| {
            out.extend((j0..=j1).map(|j| (i, j)));
        });
        out
    }

    /// The depth user `user` reloads on under footprint `f` [m]: the deepest rut among the
    /// cells it covers, its own pending cells excluded (see the module docs); 0 on virgin soil.
    /// Allocation-free: one ordered range query per cell column.
    pub fn read(&self, user: usize, f: &Footprint) -> f64 {
        let mut deepest = 0.0_f64;
        for_each_row(self.cell_m, f, |i, j0, j1| {
            for (_, c) in self.cells.range((i, j0)..=(i, j1)) {
                let z = c.seen_by(user);
                if z.is_finite() {
                    deepest = deepest.max(z);
                }
            }
        });
        deepest
    }

    /// Records an accepted step of user `user` pressing the cells under `line` (the contact
    /// line across the rim) down to `sinkage_m`; `None`: the wheel is off the ground.
    ///
    /// The user keeps its pending cells while they lie within one cell length of the contact
    /// line (along and across the heading); cells it pressed before and has now left by more
    /// than that are committed, and from then on the user itself reloads on them. The margin
    /// keeps a wheel that rests on a cell boundary (its contact point jittering across it by
    /// round-off) from committing, and then reloading on, the rut it is still digging.
    pub fn record(&mut self, user: usize, line: Option<&Footprint>, sinkage_m: f64) {
        let cell = self.cell_m;
        let (press, hold) = match line {
            Some(f) if sinkage_m.is_finite() && sinkage_m > 0.0 => {
                let held = Footprint {
                    origin_m: [
                        f.origin_m[0] - cell * f.heading[0],
                        f.origin_m[1] - cell * f.heading[1],
                    ],
                    length_m: f.length_m + 2.0 * cell,
                    width_m: f.width_m + 2.0 * cell,
                    ..*f
                };
                (self.cells(f), self.cells(&held))
            }
            _ => (BTreeSet::new(), BTreeSet::new()),
        };
        let Some(old) = self.pressed.get(user).cloned() else {
            return;
        };
        for k in old.difference(&hold) {
            if let Some(c) = self.cells.get_mut(k)
                && let Some(i) = c.pending.iter().position(|(u, _)| *u == user)
            {
                let (_, z) = c.pending.remove(i);
                if z.is_finite() {
                    c.committed = c.committed.max(z);
                }
            }
        }
        for k in &press {
            let c = self.cells.entry(*k).or_default();
            match c.pending.iter_mut().find(|(u, _)| *u == user) {
                Some((_, z)) => *z = z.max(sinkage_m),
                None => {
                    c.pending.push((user, sinkage_m));
                    c.pending.sort_by_key(|(u, _)| *u);
                }
            }
        }
        let kept: BTreeSet<CellKey> = old.intersection(&hold).copied().chain(press).collect();
        self.pressed[user] = kept;
    }

    /// The committed rut depth of the cell holding world point (x, y) [m] (0: virgin), for
    /// inspection and tests.
    pub fn committed_depth_m(&self, x_m: f64, y_m: f64) -> f64 {
        let k = (
            (x_m / self.cell_m).floor() as i64,
            (y_m / self.cell_m).floor() as i64,
        );
        self.cells.get(&k).map_or(0.0, |c| c.committed)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn line_at(x: f64) -> Footprint {
        Footprint {
            origin_m: [x, 0.0],
            heading: [1.0, 0.0],
            length_m: 0.0,
            width_m: 0.1,
        }
    }

    #[test]
    fn a_turned_footprint_covers_what_a_dense_lattice_of_its_points_hits() {
        // Second algorithm: sample the rectangle on a lattice 1/50 of a cell apart; every cell
        // it hits must be in the cover, and the cover may only add cells the rectangle clips
        // by less than the lattice spacing (checked by a 1/500 lattice on the difference).
        let m = RutMap::new(0.02);
        for angle in [0.0_f64, 0.3, 0.785, 2.0, -1.2] {
            let f = Footprint {
                origin_m: [0.013, -0.007],
                heading: [angle.cos(), angle.sin()],
                length_m: 0.077,
                width_m: 0.1,
            };
            let cover = m.cells(&f);
            let lattice = |n: usize| {
                let mut hit = BTreeSet::new();
                for ia in 0..=n {
                    for iw in 0..=n {
                        let a = f.length_m * ia as f64 / n as f64;
                        let w = f.width_m * (iw as f64 / n as f64 - 0.5);
                        let x = f.origin_m[0] + a * f.heading[0] - w * f.heading[1];
                        let y = f.origin_m[1] + a * f.heading[1] + w * f.heading[0];
                        hit.insert(((x / 0.02).floor() as i64, (y / 0.02).floor() as i64));
                    }
                }
                hit
            };
            let coarse = lattice(250);
            assert!(coarse.is_subset(&cover), "angle {angle}");
            let fine = lattice(2500);
            assert_eq!(fine, cover, "angle {angle}");
        }
    }

    #[test]
    fn a_footprint_covers_the_cells_of_its_rectangle() {
        let m = RutMap::new(0.02);
        let cells = m.cells(&Footprint {
            origin_m: [0.001, 0.0],
            heading: [1.0, 0.0],
            length_m: 0.05,
            width_m: 0.04,
        });
        // x ∈ [0.001, 0.051] → cells 0..=2; y ∈ [−0.02, 0.02] → cells −1..=1.
        let want: BTreeSet<CellKey> = (0..=2)
            .flat_map(|i| (-1..=1).map(move |j| (i, j)))
            .collect();
        assert_eq!(cells, want);
    }

    #[test]
    fn a_wheel_sees_others_at_once_and_itself_only_after_leaving() {
        let mut m = RutMap::new(0.02);
        let (a, b) = (m.register(), m.register());
        m.record(a, Some(&line_at(0.01)), 0.03);
        assert_eq!(m.read(a, &line_at(0.01)), 0.0);
        assert_eq!(m.read(b, &line_at(0.01)), 0.03);
        assert_eq!(m.committed_depth_m(0.01, 0.0), 0.0);
        // Moving on by less than a cell keeps it pending; beyond, it is committed, also for the
        // wheel itself.
        m.record(a, Some(&line_at(0.03)), 0.02);
        assert_eq!(m.read(a, &line_at(0.01)), 0.0);
        m.record(a, Some(&line_at(0.061)), 0.02);
        assert_eq!(m.read(a, &line_at(0.01)), 0.03);
        assert_eq!(m.committed_depth_m(0.01, 0.0), 0.03);
        // A shallower later pass does not lower the memory; lifting off commits.
        m.record(b, Some(&line_at(0.01)), 0.01);
        m.record(b, None, 0.0);
        assert_eq!(m.committed_depth_m(0.01, 0.0), 0.03);
        assert_eq!(m.committed_depth_m(0.03, 0.0), 0.02);
    }

    #[test]
    fn a_wheel_jittering_on_a_cell_boundary_keeps_its_rut_pending() {
        let mut m = RutMap::new(0.02);
        let a = m.register();
        for k in 0..10 {
            let x = if k % 2 == 0 { 1e-12 } else { -1e-12 };
            m.record(a, Some(&line_at(x)), 0.02);
            assert_eq!(m.read(a, &line_at(x)), 0.0);
        }
        // Lifting off commits: landing again reloads on the rut (C.4).
        m.record(a, None, 0.0);
        assert_eq!(m.read(a, &line_at(0.0)), 0.02);
    }
}
