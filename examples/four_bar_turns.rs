//! Times the placing of one four-bar over whole turns of the crank, 360 steps a turn, and
//! prints the best rate of several repeats as one line of JSON (`scripts/compare_peers.sh`
//! reads it).
//!
//! The four-bar: crank 15, coupler 29, rocker 30, ground 42 (mm; built in metres), crank pivot
//! O2 at the origin, rocker pivot O4 on +x (ground angle 0), the open circuit (the joint B
//! above the ground line when the crank points along it). The line also gives the rocker's
//! angle at crank angle 0: the direction of O4 -> B, degrees counter-clockwise from +x.
//!
//! Run with `cargo run --release --example four_bar_turns -- --turns 20000 --repeats 5`.

use std::hint::black_box;
use std::process::ExitCode;
use std::time::{Duration, Instant};

use flapsynth::linkage::cycle::{CrankTable, CycleArrays, Rates};
use flapsynth::linkage::fourbar::{Circuit, FourBar, FourBarMechanism};
use flapsynth::linkage::Lock;

/// Crank steps in one turn.
const STEPS_PER_TURN: usize = 360;
/// Most turns one repeat may time (3.6e9 steps: about a few minutes).
const MAX_TURNS: u64 = 10_000_000;
/// Most repeats.
const MAX_REPEATS: u32 = 100;

/// Places every point of the four-bar at each of one turn's crank steps: the whole turn at
/// once over the shared crank table, into arrays reused from turn to turn (the path every
/// analysis takes). The one function the timing calls.
fn place_one_turn(four_bar: &FourBarMechanism) -> Result<(), Lock> {
    let table = CrankTable::shared(STEPS_PER_TURN);
    ARRAYS.with(|arrays| {
        let mut arrays = arrays.borrow_mut();
        match four_bar
            .mechanism
            .sweep_arrays(&table, Rates::None, &mut arrays)
        {
            Ok(()) => {
                black_box(&*arrays);
                Ok(())
            }
            // The point-by-point sweep names where it locks.
            Err(_) => four_bar
                .mechanism
                .sweep_positions(STEPS_PER_TURN, |_, _, _| {}),
        }
    })
}

thread_local! {
    static ARRAYS: std::cell::RefCell<CycleArrays> = std::cell::RefCell::new(CycleArrays::default());
}

/// The rocker's direction O4 -> B at crank angle 0, degrees counter-clockwise from +x.
fn rocker_angle_at_crank_zero_deg(four_bar: &FourBarMechanism) -> Result<f64, Lock> {
    let mut angle = f64::NAN;
    four_bar
        .mechanism
        .sweep_positions(STEPS_PER_TURN, |step, _, positions| {
            if step == 0 {
                let rocker = positions[four_bar.b.0] - positions[four_bar.o4.0];
                angle = rocker.y.atan2(rocker.x).to_degrees();
            }
        })?;
    Ok(angle)
}

/// The time `turns` whole turns take.
fn time_turns(four_bar: &FourBarMechanism, turns: u64) -> Result<Duration, Lock> {
    let started = Instant::now();
    for _ in 0..turns {
        place_one_turn(black_box(four_bar))?;
    }
    Ok(started.elapsed())
}

/// `--turns N` and `--repeats R`, each bounded; a one-line error names the option.
fn parse_arguments() -> Result<(u64, u32), String> {
    let mut turns: u64 = 20_000;
    let mut repeats: u32 = 5;
    let mut arguments = std::env::args().skip(1);
    while let Some(option) = arguments.next() {
        let value = arguments.next();
        match option.as_str() {
            "--turns" => {
                turns = value
                    .as_deref()
                    .and_then(|v| v.parse().ok())
                    .filter(|t| (1..=MAX_TURNS).contains(t))
                    .ok_or(format!("--turns: expected a whole number 1..={MAX_TURNS}"))?;
            }
            "--repeats" => {
                repeats = value
                    .as_deref()
                    .and_then(|v| v.parse().ok())
                    .filter(|r| (1..=MAX_REPEATS).contains(r))
                    .ok_or(format!(
                        "--repeats: expected a whole number 1..={MAX_REPEATS}"
                    ))?;
            }
            other => return Err(format!("{other}: unknown option (--turns N, --repeats R)")),
        }
    }
    Ok((turns, repeats))
}

fn main() -> ExitCode {
    let (turns, repeats) = match parse_arguments() {
        Ok(parsed) => parsed,
        Err(message) => {
            eprintln!("error: {message}");
            return ExitCode::from(2);
        }
    };
    let four_bar = match FourBar::new(0.015, 0.029, 0.030, 0.042, 0.0, Circuit::Open).mechanism() {
        Ok(built) => built,
        Err(error) => {
            eprintln!("error: the four-bar cannot be built: {error}");
            return ExitCode::FAILURE;
        }
    };
    let timed = || -> Result<(f64, Duration), Lock> {
        let rocker_deg = rocker_angle_at_crank_zero_deg(&four_bar)?;
        // Warm-up: a tenth of a repeat, untimed.
        time_turns(&four_bar, turns.div_ceil(10))?;
        let mut best = Duration::MAX;
        for _ in 0..repeats {
            best = best.min(time_turns(&four_bar, turns)?);
        }
        Ok((rocker_deg, best))
    };
    match timed() {
        Ok((rocker_deg, best)) => {
            let steps = turns as f64 * STEPS_PER_TURN as f64;
            println!(
                "{{\"steps_per_turn\": {STEPS_PER_TURN}, \"turns\": {turns}, \"repeats\": {repeats}, \
                 \"best_seconds\": {:.6}, \"steps_per_second\": {:.0}, \
                 \"rocker_angle_at_crank_0_deg\": {rocker_deg:.12}}}",
                best.as_secs_f64(),
                steps / best.as_secs_f64()
            );
            ExitCode::SUCCESS
        }
        Err(lock) => {
            eprintln!(
                "error: the four-bar locks at crank angle {:.6} rad",
                lock.sample_angle
            );
            ExitCode::FAILURE
        }
    }
}
