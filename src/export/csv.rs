//! The CSV files of one design's cycle, one row per sample, comma-separated, a header row of
//! names with their units (`A_x_mm`, `A_vx_mm_per_s`, `lift_N`): every point's position and,
//! where the cycle has rates, its velocity (`<name>_points.csv`); and every per-sample series
//! of the loads the design was evaluated with (`<name>_loads.csv`). Numbers are written in
//! full (Rust's shortest exact form), so that reading them back gives the same `f64`.

use crate::evaluate::Evaluation;
use crate::model::Drive;
use crate::motion::Motion;
use std::borrow::Cow;
use std::fmt::Write as _;

/// A points file and what it holds.
#[derive(Debug, Clone, PartialEq)]
pub struct PointsCsv {
    /// The file's text.
    pub text: String,
    /// Why the velocities are missing, when they are (the cycle could not be sampled with
    /// rates: a dyad at a toggle on a sample).
    pub no_velocities: Option<String>,
}

/// `name` as one CSV field: quoted (quotes doubled) when it holds a comma, quote or line end.
fn field(name: &str) -> Cow<'_, str> {
    if name.contains([',', '"', '\n', '\r']) {
        Cow::Owned(format!("\"{}\"", name.replace('"', "\"\"")))
    } else {
        Cow::Borrowed(name)
    }
}

/// A number as a CSV field, its shortest exact form (with an exponent when very small or
/// large); empty where it is not finite.
fn number(s: &mut String, v: f64) {
    if !v.is_finite() {
        return;
    }
    let a = v.abs();
    if a != 0.0 && !(1e-5..1e15).contains(&a) {
        let _ = write!(s, "{v:e}");
    } else {
        let _ = write!(s, "{v}");
    }
}

/// The cycle of `e` with rates: its own when it has them, else sampled again with them.
fn with_rates(e: &Evaluation) -> Result<Cow<'_, Motion>, String> {
    if e.motion.has_rates() {
        return Ok(Cow::Borrowed(&e.motion));
    }
    Motion::sample(&e.model, e.motion.steps(), e.motion.frequency_hz(), true)
        .map(Cow::Owned)
        .map_err(|err| {
            err.to_string()
                .split_whitespace()
                .collect::<Vec<_>>()
                .join(" ")
        })
}

/// The crank angle at each sample of a cycle whose samples are phases (rad); `None` where
/// the samples' angles are the crank's own.
fn crank_angles(e: &Evaluation, motion: &Motion) -> Option<Vec<f64>> {
    if !motion.angles_are_phases() {
        return None;
    }
    match &e.model.drive {
        Drive::SteadyCrank => None,
        &Drive::Rocking { amplitude, offset } => Some(
            motion
                .angles()
                .iter()
                .map(|a| offset + amplitude * a.sin())
                .collect(),
        ),
        Drive::SpringWing(_) => motion
            .integrated_cycle()
            .map(|c| c.stroke.clone())
            .filter(|s| s.len() == motion.steps()),
    }
}

/// The first columns of every row: sample, the cycle phase (for a cycle of phases), the
/// crank angle, the time.
struct Clock {
    phases: bool,
    crank: Option<Vec<f64>>,
}

impl Clock {
    fn of(e: &Evaluation, motion: &Motion) -> Clock {
        Clock {
            phases: motion.angles_are_phases(),
            crank: crank_angles(e, motion),
        }
    }

    fn header(&self, s: &mut String) {
        s.push_str("sample,");
        if self.phases {
            s.push_str("cycle_phase_deg,");
        }
        if !self.phases || self.crank.is_some() {
            s.push_str("crank_angle_deg,");
        }
        s.push_str("time_s");
    }

    fn row(&self, s: &mut String, motion: &Motion, k: usize) {
        let _ = write!(s, "{k},");
        number(s, motion.angle(k).to_degrees());
        s.push(',');
        if let Some(crank) = &self.crank {
            number(s, crank.get(k).map_or(f64::NAN, |a| a.to_degrees()));
            s.push(',');
        }
        number(s, motion.time(k));
    }
}

/// The points file of `e`: per sample, every point's x and y (mm) and, where the cycle has
/// rates, vx and vy (mm/s), points in the mechanism's order.
pub fn points(e: &Evaluation) -> PointsCsv {
    let (motion, no_velocities) = match with_rates(e) {
        Ok(m) => (m, None),
        Err(why) => (Cow::Borrowed(&e.motion), Some(why)),
    };
    let m = &e.model.mechanism;
    let rates = motion.has_rates();
    let clock = Clock::of(e, &motion);
    let mut s = String::new();
    clock.header(&mut s);
    for name in m.names() {
        let name = field(name);
        let _ = write!(s, ",{name}_x_mm,{name}_y_mm");
        if rates {
            let _ = write!(s, ",{name}_vx_mm_per_s,{name}_vy_mm_per_s");
        }
    }
    s.push('\n');
    let speed = motion.crank_speed();
    for k in 0..motion.steps() {
        clock.row(&mut s, &motion, k);
        let pose = motion.pose(k);
        for (i, p) in motion.positions(k).iter().enumerate() {
            s.push(',');
            number(&mut s, p.x * 1e3);
            s.push(',');
            number(&mut s, p.y * 1e3);
            if let Some(pose) = &pose {
                let v = pose.velocity.get(i).map_or(crate::Vec2::zeros(), |v| *v);
                s.push(',');
                number(&mut s, v.x * speed * 1e3);
                s.push(',');
                number(&mut s, v.y * speed * 1e3);
            }
        }
        s.push('\n');
    }
    PointsCsv {
        text: s,
        no_velocities,
    }
}

/// Named series of one value per sample, each name once.
struct Columns {
    steps: usize,
    names: Vec<String>,
    series: Vec<Vec<f64>>,
}

impl Columns {
    /// Add `values` as column `name` when it has one value per sample (a name already taken
    /// is prefixed with `cycle_`).
    fn push(&mut self, name: String, values: Vec<f64>) {
        if values.len() != self.steps {
            return;
        }
        let name = if self.names.contains(&name) {
            format!("cycle_{name}")
        } else {
            name
        };
        if !self.names.contains(&name) {
            self.names.push(name);
            self.series.push(values);
        }
    }
}

fn scaled(v: &[f64], by: f64) -> Vec<f64> {
    v.iter().map(|x| x * by).collect()
}

/// The loads file of `e`: every per-sample series of its loads (all wings together where
/// forces and powers are summed, as the figures count them; the moment about one wing's
/// root; the crank's torque by term and with the spring, its power; the motor's and
/// battery's currents, voltages and power) and of an integrated cycle (stroke, pitch,
/// torques, lift, power). `None` when the design has neither.
pub fn loads(e: &Evaluation) -> Option<String> {
    let motion = &e.motion;
    let steps = motion.steps();
    let mut c = Columns {
        steps,
        names: Vec::new(),
        series: Vec::new(),
    };
    let deg = |v: &[f64]| scaled(v, 1f64.to_degrees());
    if let Some(l) = &e.loads {
        let wings = l.wings as f64;
        c.push("flap_angle_deg".into(), deg(&l.motion.angle));
        c.push("flap_rate_deg_per_s".into(), deg(&l.motion.rate));
        let t = &l.aero.total;
        c.push("lift_N".into(), scaled(&t.lift, wings));
        c.push("thrust_N".into(), scaled(&t.thrust, wings));
        c.push("root_moment_Nm".into(), t.moment.clone());
        c.push("aero_power_W".into(), scaled(&t.power, wings));
        let on: Vec<_> = l
            .aero
            .parts
            .iter()
            .filter(|p| l.aero.terms.is_on(p.term))
            .collect();
        if on.len() > 1 {
            for p in on {
                let key = p.term.key();
                c.push(format!("lift_{key}_N"), scaled(&p.loads.lift, wings));
                c.push(format!("thrust_{key}_N"), scaled(&p.loads.thrust, wings));
                c.push(format!("aero_power_{key}_W"), scaled(&p.loads.power, wings));
            }
        }
        if l.panels.len() > 1 {
            for p in &l.panels {
                let n = &p.name;
                c.push(format!("lift_{n}_N"), scaled(&p.aero.total.lift, wings));
                c.push(format!("thrust_{n}_N"), scaled(&p.aero.total.thrust, wings));
                c.push(format!("moment_{n}_Nm"), p.aero.total.moment.clone());
                c.push(
                    format!("aero_power_{n}_W"),
                    scaled(&p.aero.total.power, wings),
                );
            }
        }
        if let Some(crank) = &l.crank {
            c.push("crank_torque_aero_Nm".into(), crank.aero.clone());
            c.push("crank_torque_inertia_Nm".into(), crank.inertia.clone());
            c.push("crank_torque_gravity_Nm".into(), crank.gravity.clone());
            if l.spring.is_some() {
                c.push("crank_torque_without_spring_Nm".into(), crank.total.clone());
            }
            if let Some(torque) = l.torque() {
                c.push("crank_torque_Nm".into(), torque.to_vec());
                c.push("crank_power_W".into(), scaled(torque, crank.crank_speed));
            }
        }
        if let Some(d) = &l.drive {
            c.push("motor_current_A".into(), d.motor_current_a.clone());
            c.push("motor_voltage_V".into(), d.motor_voltage_v.clone());
            if let Some(b) = &d.battery_current_a {
                c.push("battery_current_A".into(), b.clone());
            }
            c.push("electrical_power_W".into(), d.electrical_power_w.clone());
        }
    }
    if let Some(cycle) = motion.integrated_cycle() {
        c.push("stroke_deg".into(), deg(&cycle.stroke));
        c.push("stroke_rate_deg_per_s".into(), deg(&cycle.stroke_rate));
        c.push("pitch_deg".into(), deg(&cycle.pitch));
        c.push("motor_torque_Nm".into(), cycle.torque.clone());
        c.push("spring_torque_Nm".into(), cycle.spring_torque.clone());
        c.push("drag_moment_Nm".into(), cycle.drag_moment.clone());
        c.push("lift_N".into(), cycle.lift.clone());
        c.push("input_power_W".into(), cycle.input_power.clone());
    }
    if c.names.is_empty() {
        return None;
    }
    let clock = Clock::of(e, motion);
    let mut s = String::new();
    clock.header(&mut s);
    for name in &c.names {
        let _ = write!(s, ",{}", field(name));
    }
    s.push('\n');
    for k in 0..steps {
        clock.row(&mut s, motion, k);
        for series in &c.series {
            s.push(',');
            number(&mut s, series[k]);
        }
        s.push('\n');
    }
    Some(s)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fields_with_commas_or_quotes_are_quoted() {
        assert_eq!(field("A"), "A");
        assert_eq!(field("a,b"), "\"a,b\"");
        assert_eq!(field("say \"x\""), "\"say \"\"x\"\"\"");
    }

    #[test]
    fn numbers_read_back_exactly_and_non_finite_ones_are_empty() {
        let mut s = String::new();
        for v in [0.1 + 0.2, -1.25e-300, 123456.789, f64::NAN] {
            number(&mut s, v);
            s.push(';');
        }
        let back: Vec<&str> = s.split(';').collect();
        assert_eq!(back[0].parse::<f64>().unwrap(), 0.1 + 0.2);
        assert_eq!(back[1], "-1.25e-300");
        assert_eq!(back[1].parse::<f64>().unwrap(), -1.25e-300);
        assert_eq!(back[2].parse::<f64>().unwrap(), 123456.789);
        assert_eq!(back[3], "");
    }
}
