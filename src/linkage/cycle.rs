//! One turn of any mechanism solved at once, in structure-of-arrays form: every point's
//! coordinates over all samples in contiguous arrays, filled point by point in solving order
//! (one placement rule per pass, never per sample), over a [`CrankTable`] of crank directions
//! shared by every design sampled at that count. Each pass is a loop without branches or
//! transcendental calls (a dyad costs one division and one square root per sample), so the
//! compiler vectorises it; a dyad that does not close is counted in the pass and reported
//! after it. Velocities and accelerations per radian of crank angle follow the same order.
//!
//! [`Mechanism::solve`] stays the reference: the property tests hold the two to 1e-12.

use super::mechanism::{Mechanism, Placement};
use std::cell::RefCell;
use std::f64::consts::TAU;
use std::rc::Rc;

/// The crank's direction at `steps` equally spaced crank angles over one turn, `2 pi k /
/// steps`, each from its own exact sine and cosine.
#[derive(Debug, Clone, PartialEq)]
pub struct CrankTable {
    angles: Vec<f64>,
    cos: Vec<f64>,
    sin: Vec<f64>,
}

/// Tables kept per thread by [`CrankTable::shared`].
const SHARED_TABLES: usize = 4;

thread_local! {
    static TABLES: RefCell<Vec<Rc<CrankTable>>> = const { RefCell::new(Vec::new()) };
}

impl CrankTable {
    /// The table of `steps` crank angles.
    pub fn new(steps: usize) -> Self {
        let angles: Vec<f64> = (0..steps).map(|k| Self::angle_of(k, steps)).collect();
        let (sin, cos) = angles.iter().map(|a| a.sin_cos()).unzip();
        CrankTable { angles, cos, sin }
    }

    /// The table of `steps` crank angles, built once per thread and shared by every design
    /// sampled at that count (the few counts used last are kept).
    pub fn shared(steps: usize) -> Rc<CrankTable> {
        TABLES.with(|tables| {
            let mut tables = tables.borrow_mut();
            if let Some(t) = tables.iter().find(|t| t.steps() == steps) {
                return Rc::clone(t);
            }
            let table = Rc::new(CrankTable::new(steps));
            if tables.len() == SHARED_TABLES {
                tables.remove(0);
            }
            tables.push(Rc::clone(&table));
            table
        })
    }

    fn angle_of(k: usize, steps: usize) -> f64 {
        TAU * k as f64 / steps as f64
    }

    /// Samples over the turn.
    pub fn steps(&self) -> usize {
        self.cos.len()
    }

    /// Crank angle of sample `k`, radians.
    pub fn angle(&self, k: usize) -> f64 {
        self.angles[k]
    }

    /// Every sample's crank angle, radians.
    pub fn angles(&self) -> &[f64] {
        &self.angles
    }

    /// Cosines of the crank angles.
    pub fn cos(&self) -> &[f64] {
        &self.cos
    }

    /// Sines of the crank angles.
    pub fn sin(&self) -> &[f64] {
        &self.sin
    }
}

/// Which rates a sweep adds to the positions.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Rates {
    /// Positions only.
    None,
    /// Positions and velocities.
    Velocities,
    /// Positions, velocities and accelerations.
    Accelerations,
}

/// One turn of a mechanism: point `i`'s coordinate at sample `k` is at `i * steps + k` of
/// each array, m; velocities per radian of crank angle (m/rad) and accelerations per radian
/// squared, when swept.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct CycleArrays {
    steps: usize,
    /// x of every point at every sample.
    pub x: Vec<f64>,
    /// y of every point at every sample.
    pub y: Vec<f64>,
    /// Velocity x (empty without rates).
    pub vx: Vec<f64>,
    /// Velocity y.
    pub vy: Vec<f64>,
    /// Acceleration x (empty without accelerations).
    pub ax: Vec<f64>,
    /// Acceleration y.
    pub ay: Vec<f64>,
}

/// Where a sweep failed: the first point (in solving order) that could not be placed at some
/// sample, or that sits at a toggle where its rates are asked for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SweepFailure {
    /// The point's index.
    pub point: usize,
    /// Whether it failed at a toggle (rates) rather than by reach.
    pub toggle: bool,
}

/// Relative slack under which a dyad at full stretch or fold still closes (as in
/// [`super::dyad::position`]).
const STRETCH_TOLERANCE: f64 = 1e-12;
/// Relative size of the dyad's determinant below which it is at a toggle (as in the dyad's
/// velocity solve).
const TOGGLE_TOLERANCE: f64 = 1e-14;

impl CycleArrays {
    /// Samples per point.
    pub fn steps(&self) -> usize {
        self.steps
    }

    /// Point `i`'s x over the turn.
    pub fn xs(&self, i: usize) -> &[f64] {
        &self.x[i * self.steps..(i + 1) * self.steps]
    }

    /// Point `i`'s y over the turn.
    pub fn ys(&self, i: usize) -> &[f64] {
        &self.y[i * self.steps..(i + 1) * self.steps]
    }

    fn reset(&mut self, points: usize, steps: usize, rates: Rates) {
        let n = points * steps;
        self.steps = steps;
        // Every element is written by the sweep: storage of the right size is reused as it
        // stands.
        let size = |v: &mut Vec<f64>, wanted: bool| {
            let length = if wanted { n } else { 0 };
            if v.len() != length {
                v.clear();
                v.resize(length, 0.0);
            }
        };
        size(&mut self.x, true);
        size(&mut self.y, true);
        size(&mut self.vx, rates >= Rates::Velocities);
        size(&mut self.vy, rates >= Rates::Velocities);
        size(&mut self.ax, rates >= Rates::Accelerations);
        size(&mut self.ay, rates >= Rates::Accelerations);
    }
}

/// Earlier points' arrays (read) and point `i`'s (written), from one array.
fn split(v: &mut [f64], i: usize, steps: usize) -> (&[f64], &mut [f64]) {
    let (before, rest) = v.split_at_mut(i * steps);
    (before, &mut rest[..steps])
}

fn of(v: &[f64], i: usize, steps: usize) -> &[f64] {
    &v[i * steps..(i + 1) * steps]
}

impl Mechanism {
    /// Place every point at every crank angle of `table` (and its rates, per radian of crank
    /// angle, when asked) into `out`, reusing its storage. Fails with the first point that
    /// cannot be placed somewhere on the turn; [`Mechanism::sweep_positions`] then names the
    /// sample and the lock position.
    pub fn sweep_arrays(
        &self,
        table: &CrankTable,
        rates: Rates,
        out: &mut CycleArrays,
    ) -> Result<(), SweepFailure> {
        #[cfg(target_arch = "x86_64")]
        {
            if std::arch::is_x86_feature_detected!("avx512f") {
                // SAFETY: the CPU has AVX-512F.
                return unsafe { self.sweep_arrays_avx512(table, rates, out) };
            }
            if std::arch::is_x86_feature_detected!("avx2") {
                // SAFETY: the CPU has AVX2.
                return unsafe { self.sweep_arrays_avx2(table, rates, out) };
            }
        }
        self.sweep_arrays_here(table, rates, out)
    }

    /// [`Mechanism::sweep_arrays`] compiled for AVX-512F.
    ///
    /// # Safety
    /// The CPU must support AVX-512F.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx512f")]
    unsafe fn sweep_arrays_avx512(
        &self,
        table: &CrankTable,
        rates: Rates,
        out: &mut CycleArrays,
    ) -> Result<(), SweepFailure> {
        self.sweep_arrays_here(table, rates, out)
    }

    /// [`Mechanism::sweep_arrays`] compiled for AVX2.
    ///
    /// # Safety
    /// The CPU must support AVX2.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    unsafe fn sweep_arrays_avx2(
        &self,
        table: &CrankTable,
        rates: Rates,
        out: &mut CycleArrays,
    ) -> Result<(), SweepFailure> {
        self.sweep_arrays_here(table, rates, out)
    }

    /// [`Mechanism::sweep_arrays`] for whatever vector unit the caller is compiled for: the
    /// same arithmetic in every build (no fused multiply-adds), so every build gives the same
    /// bits.
    #[inline(always)]
    fn sweep_arrays_here(
        &self,
        table: &CrankTable,
        rates: Rates,
        out: &mut CycleArrays,
    ) -> Result<(), SweepFailure> {
        let n = table.steps();
        out.reset(self.point_count(), n, rates);
        for (i, placement) in self.placements().iter().enumerate() {
            if !self.place_all(i, placement, table, &mut out.x, &mut out.y) {
                return Err(SweepFailure {
                    point: i,
                    toggle: false,
                });
            }
        }
        if rates == Rates::None {
            return Ok(());
        }
        for (i, placement) in self.placements().iter().enumerate() {
            if !velocities(i, placement, n, out) {
                return Err(SweepFailure {
                    point: i,
                    toggle: true,
                });
            }
        }
        if rates == Rates::Accelerations {
            for (i, placement) in self.placements().iter().enumerate() {
                if !accelerations(i, placement, n, out) {
                    return Err(SweepFailure {
                        point: i,
                        toggle: true,
                    });
                }
            }
        }
        Ok(())
    }

    /// Point `i`'s positions over the turn; false if a dyad does not close somewhere.
    #[inline(always)]
    fn place_all(
        &self,
        i: usize,
        placement: &Placement,
        table: &CrankTable,
        x: &mut [f64],
        y: &mut [f64],
    ) -> bool {
        let n = table.steps();
        let (xs, xi) = split(x, i, n);
        let (ys, yi) = split(y, i, n);
        match *placement {
            Placement::Fixed(at) => {
                xi.fill(at.x);
                yi.fill(at.y);
                true
            }
            Placement::Crank {
                pivot,
                radius,
                ratio,
                phase,
            } => {
                let (px, py) = (of(xs, pivot.0, n), of(ys, pivot.0, n));
                crank_pins(table, ratio, phase, radius, px, py, xi, yi);
                true
            }
            Placement::Dyad {
                first,
                first_length,
                second,
                second_length,
                branch,
            } => {
                let (px, py) = (of(xs, first.0, n), of(ys, first.0, n));
                let (qx, qy) = (of(xs, second.0, n), of(ys, second.0, n));
                let lp2 = first_length * first_length;
                let half_difference = 0.5 * (lp2 - second_length * second_length);
                let dyad = DyadPass {
                    lp2,
                    half_difference,
                    sign: branch.sign(),
                };
                dyad.run([px, py, qx, qy], xi, yi) == 0
            }
            Placement::Rigid {
                origin,
                toward,
                along,
                across,
            } => {
                let (ox, oy) = (of(xs, origin.0, n), of(ys, origin.0, n));
                let (tx, ty) = (of(xs, toward.0, n), of(ys, toward.0, n));
                match self.rigid_frame(i) {
                    // The base length is known: no square root.
                    Some((a, c)) => {
                        for k in 0..n {
                            let (dx, dy) = (tx[k] - ox[k], ty[k] - oy[k]);
                            xi[k] = ox[k] + a * dx - c * dy;
                            yi[k] = oy[k] + a * dy + c * dx;
                        }
                    }
                    None => {
                        for k in 0..n {
                            let (dx, dy) = (tx[k] - ox[k], ty[k] - oy[k]);
                            let inv = 1.0 / (dx * dx + dy * dy).sqrt();
                            let (ex, ey) = (dx * inv, dy * inv);
                            xi[k] = ox[k] + ex * along - ey * across;
                            yi[k] = oy[k] + ey * along + ex * across;
                        }
                    }
                }
                true
            }
        }
    }
}

/// One dyad's circle intersections over the turn.
struct DyadPass {
    lp2: f64,
    half_difference: f64,
    sign: f64,
}

impl DyadPass {
    /// Place the dyad point from its known points' arrays `[px, py, qx, qy]`, returning how
    /// many samples do not close.
    #[inline(always)]
    fn run(&self, [px, py, qx, qy]: [&[f64]; 4], xi: &mut [f64], yi: &mut [f64]) -> usize {
        let n = xi.len().min(yi.len());
        let (px, py, qx, qy) = (&px[..n], &py[..n], &qx[..n], &qy[..n]);
        let (lp2, half_difference, sign) = (self.lp2, self.half_difference, self.sign);
        let mut closed = 0usize;
        for k in 0..n {
            let (dx, dy) = (qx[k] - px[k], qy[k] - py[k]);
            let inv = 1.0 / (dx * dx + dy * dy);
            let along = half_difference * inv + 0.5;
            let h2 = lp2 * inv - along * along;
            // NaN is not counted: a dyad whose known points coincide does not close.
            closed += usize::from(h2 >= -STRETCH_TOLERANCE * lp2 * inv);
            let height = sign * h2.max(0.0).sqrt();
            xi[k] = px[k] + along * dx - height * dy;
            yi[k] = py[k] + along * dy + height * dx;
        }
        n - closed
    }
}

/// Crank pins `pivot + radius * direction(ratio * angle + phase)` over the table: an integer
/// ratio reads the table (exactly: sample `k` of ratio `m` is the table's `m k mod steps`) and
/// turns it by the phase; any other ratio takes each angle's own sine and cosine.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn crank_pins(
    table: &CrankTable,
    ratio: f64,
    phase: f64,
    radius: f64,
    px: &[f64],
    py: &[f64],
    xi: &mut [f64],
    yi: &mut [f64],
) {
    let n = table.steps();
    let (sp, cp) = phase.sin_cos();
    let (cos, sin) = (table.cos(), table.sin());
    let pin = |k: usize, c: f64, s: f64, xi: &mut [f64], yi: &mut [f64]| {
        // direction(angle) turned by the phase.
        xi[k] = px[k] + radius * (c * cp - s * sp);
        yi[k] = py[k] + radius * (s * cp + c * sp);
    };
    if ratio == 1.0 {
        for k in 0..n {
            pin(k, cos[k], sin[k], xi, yi);
        }
    } else if ratio == -1.0 {
        for k in 0..n {
            pin(k, cos[k], -sin[k], xi, yi);
        }
    } else if ratio.fract() == 0.0 && ratio.abs() <= 1e6 {
        let m = ratio as i64;
        for k in 0..n {
            let j = (m * k as i64).rem_euclid(n as i64) as usize;
            pin(k, cos[j], sin[j], xi, yi);
        }
    } else {
        for k in 0..n {
            let (s, c) = (ratio * table.angle(k)).sin_cos();
            pin(k, c, s, xi, yi);
        }
    }
}

/// Point `i`'s velocities per radian of crank angle over the turn; false at a toggle.
#[inline(always)]
fn velocities(i: usize, placement: &Placement, n: usize, out: &mut CycleArrays) -> bool {
    let (x, y) = (&out.x, &out.y);
    let (vxs, vxi) = split(&mut out.vx, i, n);
    let (vys, vyi) = split(&mut out.vy, i, n);
    let (xi, yi) = (of(x, i, n), of(y, i, n));
    match *placement {
        Placement::Fixed(_) => {
            vxi.fill(0.0);
            vyi.fill(0.0);
            true
        }
        Placement::Crank { pivot, ratio, .. } => {
            let p = pivot.0;
            let (px, py, vpx, vpy) = (of(x, p, n), of(y, p, n), of(vxs, p, n), of(vys, p, n));
            for k in 0..n {
                vxi[k] = vpx[k] - (yi[k] - py[k]) * ratio;
                vyi[k] = vpy[k] + (xi[k] - px[k]) * ratio;
            }
            true
        }
        Placement::Dyad {
            first,
            first_length,
            second,
            second_length,
            ..
        } => {
            let (p, q) = (first.0, second.0);
            let (px, py, vpx, vpy) = (of(x, p, n), of(y, p, n), of(vxs, p, n), of(vys, p, n));
            let (qx, qy, vqx, vqy) = (of(x, q, n), of(y, q, n), of(vxs, q, n), of(vys, q, n));
            let scale = TOGGLE_TOLERANCE * first_length * second_length;
            let mut clear = 0usize;
            for k in 0..n {
                let (ax, ay) = (xi[k] - px[k], yi[k] - py[k]);
                let (bx, by) = (xi[k] - qx[k], yi[k] - qy[k]);
                let det = ax * by - ay * bx;
                clear += usize::from(det.abs() > scale);
                let rp = ax * vpx[k] + ay * vpy[k];
                let rq = bx * vqx[k] + by * vqy[k];
                let inv = 1.0 / det;
                vxi[k] = (rp * by - rq * ay) * inv;
                vyi[k] = (ax * rq - bx * rp) * inv;
            }
            clear == n
        }
        Placement::Rigid { origin, toward, .. } => {
            let (o, t) = (origin.0, toward.0);
            let (ox, oy, vox, voy) = (of(x, o, n), of(y, o, n), of(vxs, o, n), of(vys, o, n));
            let (tx, ty, vtx, vty) = (of(x, t, n), of(y, t, n), of(vxs, t, n), of(vys, t, n));
            for k in 0..n {
                let (bx, by) = (tx[k] - ox[k], ty[k] - oy[k]);
                let w = (bx * (vty[k] - voy[k]) - by * (vtx[k] - vox[k])) / (bx * bx + by * by);
                vxi[k] = vox[k] - (yi[k] - oy[k]) * w;
                vyi[k] = voy[k] + (xi[k] - ox[k]) * w;
            }
            true
        }
    }
}

/// Point `i`'s accelerations per radian squared over the turn (the crank turning steadily);
/// false at a toggle.
#[inline(always)]
fn accelerations(i: usize, placement: &Placement, n: usize, out: &mut CycleArrays) -> bool {
    let (x, y, vx, vy) = (&out.x, &out.y, &out.vx, &out.vy);
    let (axs, axi) = split(&mut out.ax, i, n);
    let (ays, ayi) = split(&mut out.ay, i, n);
    let (xi, yi, vxi, vyi) = (of(x, i, n), of(y, i, n), of(vx, i, n), of(vy, i, n));
    match *placement {
        Placement::Fixed(_) => {
            axi.fill(0.0);
            ayi.fill(0.0);
            true
        }
        Placement::Crank { pivot, ratio, .. } => {
            let p = pivot.0;
            let (px, py, apx, apy) = (of(x, p, n), of(y, p, n), of(axs, p, n), of(ays, p, n));
            let w2 = ratio * ratio;
            for k in 0..n {
                axi[k] = apx[k] - (xi[k] - px[k]) * w2;
                ayi[k] = apy[k] - (yi[k] - py[k]) * w2;
            }
            true
        }
        Placement::Dyad {
            first,
            first_length,
            second,
            second_length,
            ..
        } => {
            let (p, q) = (first.0, second.0);
            let (px, py, vpx, vpy) = (of(x, p, n), of(y, p, n), of(vx, p, n), of(vy, p, n));
            let (qx, qy, vqx, vqy) = (of(x, q, n), of(y, q, n), of(vx, q, n), of(vy, q, n));
            let (apx, apy, aqx, aqy) = (of(axs, p, n), of(ays, p, n), of(axs, q, n), of(ays, q, n));
            let scale = TOGGLE_TOLERANCE * first_length * second_length;
            let mut clear = 0usize;
            for k in 0..n {
                let (ax, ay) = (xi[k] - px[k], yi[k] - py[k]);
                let (bx, by) = (xi[k] - qx[k], yi[k] - qy[k]);
                let det = ax * by - ay * bx;
                clear += usize::from(det.abs() > scale);
                let (dpx, dpy) = (vxi[k] - vpx[k], vyi[k] - vpy[k]);
                let (dqx, dqy) = (vxi[k] - vqx[k], vyi[k] - vqy[k]);
                let rp = ax * apx[k] + ay * apy[k] - (dpx * dpx + dpy * dpy);
                let rq = bx * aqx[k] + by * aqy[k] - (dqx * dqx + dqy * dqy);
                let inv = 1.0 / det;
                axi[k] = (rp * by - rq * ay) * inv;
                ayi[k] = (ax * rq - bx * rp) * inv;
            }
            clear == n
        }
        Placement::Rigid { origin, toward, .. } => {
            let (o, t) = (origin.0, toward.0);
            let (ox, oy, vox, voy) = (of(x, o, n), of(y, o, n), of(vx, o, n), of(vy, o, n));
            let (tx, ty, vtx, vty) = (of(x, t, n), of(y, t, n), of(vx, t, n), of(vy, t, n));
            let (aox, aoy, atx, aty) = (of(axs, o, n), of(ays, o, n), of(axs, t, n), of(ays, t, n));
            for k in 0..n {
                let (bx, by) = (tx[k] - ox[k], ty[k] - oy[k]);
                let inv = 1.0 / (bx * bx + by * by);
                let w = (bx * (vty[k] - voy[k]) - by * (vtx[k] - vox[k])) * inv;
                let alpha = (bx * (aty[k] - aoy[k]) - by * (atx[k] - aox[k])) * inv;
                let (rx, ry) = (xi[k] - ox[k], yi[k] - oy[k]);
                axi[k] = aox[k] - ry * alpha - rx * w * w;
                ayi[k] = aoy[k] + rx * alpha - ry * w * w;
            }
            true
        }
    }
}

impl CycleArrays {
    /// The cosine of the transmission angle at the dyad point `point` at every sample, into
    /// `out`: a decreasing function of the angle, so the samples nearest its extremes are
    /// found without an arccosine per sample. `false` (and `out` empty) if `point` is not a
    /// dyad.
    pub fn transmission_cosines(
        &self,
        mechanism: &Mechanism,
        point: super::PointId,
        out: &mut Vec<f64>,
    ) -> bool {
        out.clear();
        let Placement::Dyad {
            first,
            first_length,
            second,
            second_length,
            ..
        } = *mechanism.placement(point)
        else {
            return false;
        };
        let n = self.steps;
        let (xi, yi) = (self.xs(point.0), self.ys(point.0));
        let (px, py) = (self.xs(first.0), self.ys(first.0));
        let (qx, qy) = (self.xs(second.0), self.ys(second.0));
        let inv = 1.0 / (first_length * second_length);
        out.extend((0..n).map(|k| {
            ((px[k] - xi[k]) * (qx[k] - xi[k]) + (py[k] - yi[k]) * (qy[k] - yi[k])) * inv
        }));
        true
    }
}
