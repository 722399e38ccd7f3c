//! The twin against a machine that differs from its file (tests/field/,
//! docs/validation.md): a truth `cmm-lift` that picks up and sets down
//! cassettes of other masses than its file's 9000 kg, recorded as a field
//! logger would (noise, offsets, dropped samples, jittered times, 50 to
//! 1000 Hz). The twin runs its nominal file on that telemetry alone; the
//! truth's lifts and stresses are kept out of its inputs and only compared
//! with what it reports.
//!
//! Targets (issue "The twin follows the real machine", item 4): payload
//! within 1 % of the rated mass, pick-up and set-down within 0.2 s, hot-spot
//! stress mean within 2 %, range within 10 %, damage within 25 %.

use hydrotwin_core::fatigue::{DamageModel, FatigueAccumulator, catalogue};
use hydrotwin_core::machine::payload::{LiftSpec, PayloadMassSpec};
use hydrotwin_core::machine::{InputSpec, Machine, MachineDescription, ScenarioSpec, builtin};
use hydrotwin_core::twin::payload::PayloadSource;
use hydrotwin_core::twin::{RunOptions, RunOutput, SensorModel, field_telemetry, run};

/// One lift cycle of the cmm-lift valve (fraction of full opening) from
/// `t0`: closed while the cassette is picked up (t0 .. t0 + 0.5 s), lift
/// at full opening 1.0-2.0 s, hold, lower at 30 % 2.6-3.6 s, closed again
/// for the set-down at t0 + 4.5 s.
fn lift_cycle(t0: f64) -> (Vec<f64>, Vec<f64>) {
    let t = [1.0, 1.1, 2.0, 2.1, 2.6, 2.7, 3.6, 3.7].map(|x| t0 + x);
    (t.to_vec(), vec![0.0, 1.0, 1.0, 0.0, 0.0, -0.3, -0.3, 0.0])
}

struct Case {
    /// Truth lifts: (pick-up start, set-down start, mass kg).
    lifts: Vec<(f64, f64, f64)>,
    sensors: SensorModel,
}

const CYCLE_S: f64 = 6.0;

fn truth_description(case: &Case) -> MachineDescription {
    let mut d = builtin::find("cmm-lift").unwrap().build().unwrap().description;
    let (mut t, mut y) = (vec![0.0], vec![0.0]);
    for k in 0..case.lifts.len() {
        let (tc, yc) = lift_cycle(k as f64 * CYCLE_S);
        t.extend(tc);
        y.extend(yc);
    }
    let valve: &mut InputSpec = d.inputs.iter_mut().find(|i| i.id == "valve_command").unwrap();
    valve.scenario = Some(ScenarioSpec::Table {
        time_s: t,
        values: y,
        interpolation: hydrotwin_core::machine::InterpolationSpec::Linear,
    });
    d.payloads[0].mass = PayloadMassSpec::Lifts {
        lifts: case
            .lifts
            .iter()
            .map(|&(p, s, m)| LiftSpec {
                pick_up_s: Some(p),
                set_down_s: Some(s),
                mass_kg: m,
            })
            .collect(),
    };
    d.simulation.t_end_s = Some(case.lifts.len() as f64 * CYCLE_S);
    d
}

/// Mean, range and damage of a stress series (Pa) on the hot spot's curve.
fn stress_figures(stress_pa: &[f64], curve: &str) -> (f64, f64, f64) {
    let mean = stress_pa.iter().sum::<f64>() / stress_pa.len() as f64;
    let (lo, hi) = stress_pa
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), &x| (l.min(x), h.max(x)));
    let mut acc = FatigueAccumulator::new(DamageModel::plain(catalogue::curve(curve).unwrap()), 0.0).unwrap();
    let mpa: Vec<f64> = stress_pa.iter().map(|s| s * 1e-6).collect();
    acc.feed(&mpa).unwrap();
    (mean, hi - lo, acc.report().unwrap().damage())
}

/// Truth run, its telemetry, and the twin's run on it.
fn run_case(case: &Case) -> (RunOutput, RunOutput) {
    let mut truth = Machine::build(truth_description(case)).unwrap();
    let options = RunOptions {
        output_interval_s: Some((1.0 / case.sensors.rate_hz).min(0.01)),
        ..RunOptions::default()
    };
    let truth_out = run(&mut truth, None, &options, &mut |_| {}).unwrap();
    let telemetry = field_telemetry(&truth, &truth_out, &case.sensors, &[]);
    let mut twin = builtin::find("cmm-lift").unwrap().build().unwrap();
    let twin_out = run(&mut twin, Some(&telemetry), &RunOptions::default(), &mut |_| {}).unwrap();
    (truth_out, twin_out)
}

fn check(case: &Case) {
    let (truth, twin) = run_case(case);
    let rated = 9000.0;
    // payload per lift
    let report = &twin.payloads[0];
    assert_eq!(report.source, PayloadSource::Estimated, "{report:?}");
    let carried: Vec<_> = case.lifts.iter().filter(|l| l.2 > 0.03 * rated).collect();
    assert_eq!(report.lifts.len(), carried.len(), "lifts found: {:?}", report.lifts);
    for (lift, truth_lift) in report.lifts.iter().zip(&carried) {
        let (p, s, m) = **truth_lift;
        let dm = (lift.mass_kg - m).abs();
        eprintln!(
            "lift {p}-{s} s, {m} kg: estimated {:?}-{:?} s, {:.1} +- {:.1} kg (error {:.2} % of rated)",
            lift.pick_up_s,
            lift.set_down_s,
            lift.mass_kg,
            lift.standard_error_kg.unwrap_or(f64::NAN),
            100.0 * dm / rated
        );
        assert!(dm <= 0.01 * rated, "payload {} kg vs truth {m} kg", lift.mass_kg);
        assert!(
            (lift.pick_up_s.unwrap() - p).abs() <= 0.2,
            "pick-up {:?} vs {p}",
            lift.pick_up_s
        );
        assert!(
            (lift.set_down_s.unwrap() - s).abs() <= 0.2,
            "set-down {:?} vs {s}",
            lift.set_down_s
        );
    }
    // what a user reads: stresses and damage per hot spot, over the common times
    for (h_truth, h_twin) in truth.hot_spots.iter().zip(&twin.hot_spots) {
        let at_twin_times: Vec<f64> = twin
            .time_s
            .iter()
            .map(|&t| {
                let k = truth
                    .time_s
                    .partition_point(|&x| x <= t)
                    .clamp(1, truth.time_s.len() - 1);
                let (t0, t1) = (truth.time_s[k - 1], truth.time_s[k]);
                let w = ((t - t0) / (t1 - t0)).clamp(0.0, 1.0);
                h_truth.stress_pa[k - 1] * (1.0 - w) + h_truth.stress_pa[k] * w
            })
            .collect();
        let (mean_t, range_t, damage_t) = stress_figures(&at_twin_times, &h_truth.curve);
        let (mean, range, damage) = stress_figures(&h_twin.stress_pa, &h_twin.curve);
        eprintln!(
            "{}: mean {:.3} / {:.3} MPa, range {:.3} / {:.3} MPa, damage {:.3e} / {:.3e} (twin / truth)",
            h_twin.name,
            mean * 1e-6,
            mean_t * 1e-6,
            range * 1e-6,
            range_t * 1e-6,
            damage,
            damage_t
        );
        assert!((mean - mean_t).abs() <= 0.02 * mean_t.abs(), "{}: mean", h_twin.name);
        assert!((range - range_t).abs() <= 0.10 * range_t, "{}: range", h_twin.name);
        assert!((damage - damage_t).abs() <= 0.25 * damage_t, "{}: damage", h_twin.name);
    }
}

/// Three lifts of 40 %, 120 % and 0 % (nothing picked up) of the rated
/// cassette at 100 Hz with 0.5 bar and 0.05 mm of noise.
#[test]
fn cmm_lift_payloads_from_0_to_120_percent_at_100_hz() {
    check(&Case {
        lifts: vec![(0.3, 4.5, 3600.0), (6.3, 10.5, 10800.0), (12.3, 16.5, 0.0)],
        sensors: SensorModel::default(),
    });
}
