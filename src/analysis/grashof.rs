//! Grashof classification of a four-bar by the signs of three terms (seed 003, Table 3.1):
//! with input crank a, output link b, ground g and coupler h,
//! T1 = g + h - a - b, T2 = b + g - a - h, T3 = b + h - a - g.
//! Any term equal to zero is a change-point linkage (s + l = p + q).

use serde::{Deserialize, Serialize};
use std::fmt;

/// The eight sign classes of Table 3.1, and the change point between them.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum GrashofClass {
    /// Grashof, shortest link grounded: crank and output both turn fully (drag link).
    CrankCrank,
    /// Grashof, crank shortest: the crank turns, the output rocks.
    CrankRocker,
    /// Grashof, output shortest: the output turns, the crank rocks.
    RockerCrank,
    /// Grashof, coupler shortest: both rock.
    RockerRocker,
    /// Non-Grashof: both rock through zero.
    ZeroZeroRocker,
    /// Non-Grashof: both rock through pi.
    PiPiRocker,
    /// Non-Grashof: the crank rocks through pi, the output through zero.
    PiZeroRocker,
    /// Non-Grashof: the crank rocks through zero, the output through pi.
    ZeroPiRocker,
    /// A term is zero (s + l = p + q): the linkage can fold flat.
    ChangePoint,
}

impl GrashofClass {
    /// Every class, in the order of Table 3.1.
    pub const ALL: [GrashofClass; 9] = [
        GrashofClass::CrankCrank,
        GrashofClass::CrankRocker,
        GrashofClass::RockerCrank,
        GrashofClass::RockerRocker,
        GrashofClass::ZeroZeroRocker,
        GrashofClass::PiPiRocker,
        GrashofClass::PiZeroRocker,
        GrashofClass::ZeroPiRocker,
        GrashofClass::ChangePoint,
    ];

    /// Required signs of (T1, T2, T3); `None` for the change point.
    pub fn signs(self) -> Option<[f64; 3]> {
        use GrashofClass::*;
        Some(match self {
            CrankCrank => [-1.0, -1.0, 1.0],
            CrankRocker => [1.0, 1.0, 1.0],
            RockerCrank => [1.0, -1.0, -1.0],
            RockerRocker => [-1.0, 1.0, -1.0],
            ZeroZeroRocker => [-1.0, -1.0, -1.0],
            PiPiRocker => [-1.0, 1.0, 1.0],
            PiZeroRocker => [1.0, -1.0, 1.0],
            ZeroPiRocker => [1.0, 1.0, -1.0],
            ChangePoint => return None,
        })
    }

    /// Whether s + l < p + q (a link turns fully relative to its neighbours).
    pub fn is_grashof(self) -> bool {
        use GrashofClass::*;
        matches!(self, CrankCrank | CrankRocker | RockerCrank | RockerRocker)
    }

    /// Whether the input link (the crank) turns fully relative to the ground.
    pub fn input_turns_fully(self) -> bool {
        matches!(self, GrashofClass::CrankCrank | GrashofClass::CrankRocker)
    }

    /// The class as reports print it.
    pub fn name(self) -> &'static str {
        use GrashofClass::*;
        match self {
            CrankCrank => "crank-crank",
            CrankRocker => "crank-rocker",
            RockerCrank => "rocker-crank",
            RockerRocker => "rocker-rocker",
            ZeroZeroRocker => "0-rocker/0-rocker",
            PiPiRocker => "pi-rocker/pi-rocker",
            PiZeroRocker => "pi-rocker/0-rocker",
            ZeroPiRocker => "0-rocker/pi-rocker",
            ChangePoint => "change-point",
        }
    }

    /// The class named as in problem files (`crank_rocker`, ...) or reports (`crank-rocker`).
    pub fn parse(name: &str) -> Option<GrashofClass> {
        let key = name.replace(['-', '/'], "_");
        GrashofClass::ALL.into_iter().find(|c| {
            let own = serde_json::to_value(c).ok();
            own.as_ref().and_then(|v| v.as_str()) == Some(key.as_str()) || c.name() == name
        })
    }
}

impl fmt::Display for GrashofClass {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// The three Grashof terms of one four-bar, in the lengths' own unit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GrashofTerms {
    /// T1 = g + h - a - b.
    pub t1: f64,
    /// T2 = b + g - a - h.
    pub t2: f64,
    /// T3 = b + h - a - g.
    pub t3: f64,
    /// Sum of the four lengths: the scale of the change-point tolerance.
    pub perimeter: f64,
}

/// Relative tolerance (of the perimeter) under which a term counts as zero.
pub const CHANGE_POINT_TOLERANCE: f64 = 1e-9;

impl GrashofTerms {
    /// Terms for input crank `a`, coupler `h`, output link `b`, ground `g`.
    pub fn new(crank: f64, coupler: f64, rocker: f64, ground: f64) -> Self {
        let (a, h, b, g) = (crank, coupler, rocker, ground);
        GrashofTerms {
            t1: g + h - a - b,
            t2: b + g - a - h,
            t3: b + h - a - g,
            perimeter: a + b + g + h,
        }
    }

    /// (T1, T2, T3).
    pub fn terms(&self) -> [f64; 3] {
        [self.t1, self.t2, self.t3]
    }

    /// The class, with the default change-point tolerance.
    pub fn class(&self) -> GrashofClass {
        self.class_with_tolerance(CHANGE_POINT_TOLERANCE)
    }

    /// Classify, treating any |T| <= `tolerance * perimeter` as zero (change point).
    pub fn class_with_tolerance(&self, tolerance: f64) -> GrashofClass {
        let zero = tolerance * self.perimeter;
        if self.terms().iter().any(|t| t.abs() <= zero) {
            return GrashofClass::ChangePoint;
        }
        let signs = self.terms().map(f64::signum);
        GrashofClass::ALL
            .into_iter()
            .find(|c| c.signs() == Some(signs))
            .expect("every sign pattern has a class")
    }

    /// Signed margin to `class`: the smallest of the terms multiplied by their required signs
    /// (>= 0 when the lengths are in the class or on its change-point boundary).
    pub fn margin_to(&self, class: GrashofClass) -> f64 {
        match class.signs() {
            Some(signs) => signs
                .iter()
                .zip(self.terms())
                .map(|(s, t)| s * t)
                .fold(f64::INFINITY, f64::min),
            None => -self
                .terms()
                .iter()
                .map(|t| t.abs())
                .fold(f64::INFINITY, f64::min),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn seed_designs_are_crank_rockers() {
        assert_eq!(
            GrashofTerms::new(13.0, 64.0, 31.0, 58.0).class(),
            GrashofClass::CrankRocker
        );
        assert_eq!(
            GrashofTerms::new(15.0, 29.0, 30.0, 42.0).class(),
            GrashofClass::CrankRocker
        );
    }

    #[test]
    fn each_table_row_is_reached() {
        // (crank, coupler, rocker, ground) chosen by hand for each row of Table 3.1.
        let cases = [
            ((2.0, 3.0, 3.5, 1.0), GrashofClass::CrankCrank), // ground shortest: drag link
            ((1.0, 3.0, 2.5, 3.0), GrashofClass::CrankRocker), // crank shortest
            ((3.0, 3.0, 1.0, 3.5), GrashofClass::RockerCrank), // output link shortest
            ((3.0, 1.0, 3.5, 2.5), GrashofClass::RockerRocker), // coupler shortest
            ((5.0, 2.0, 2.5, 3.0), GrashofClass::ZeroZeroRocker), // non-Grashof, crank longest
            ((4.0, 2.0, 7.0, 3.0), GrashofClass::PiPiRocker),
            ((4.0, 6.0, 1.5, 3.0), GrashofClass::PiZeroRocker),
            ((3.0, 3.1, 3.2, 9.0), GrashofClass::ZeroPiRocker),
            ((1.0, 3.0, 2.0, 2.0), GrashofClass::ChangePoint),
        ];
        for ((a, h, b, g), class) in cases {
            assert_eq!(
                GrashofTerms::new(a, h, b, g).class(),
                class,
                "{a} {h} {b} {g}"
            );
        }
    }

    #[test]
    fn margins_are_signed() {
        let t = GrashofTerms::new(13.0, 64.0, 31.0, 58.0);
        assert_eq!(t.margin_to(GrashofClass::CrankRocker), 12.0);
        assert!(t.margin_to(GrashofClass::RockerRocker) < 0.0);
        assert_eq!(
            GrashofClass::parse("crank_rocker"),
            Some(GrashofClass::CrankRocker)
        );
        assert_eq!(
            GrashofClass::parse("pi-rocker/0-rocker"),
            Some(GrashofClass::PiZeroRocker)
        );
    }
}
