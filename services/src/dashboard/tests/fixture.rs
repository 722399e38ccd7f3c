//! A small tenant with one asset and one finished run, and a hostile name
//! in every user-supplied text field to prove escaping.

use crate::dashboard::view_model::*;
use crate::domain::{LiftSummary, PayloadSummary};

/// Text that would break the page if it were not escaped.
pub const HOSTILE: &str = r#"<img src=x onerror="alert(1)">&'"#;

pub fn tenant() -> Tenant {
    Tenant {
        id: "t1".into(),
        name: format!("Tenant {HOSTILE}"),
    }
}

pub fn run_link() -> RunLink {
    RunLink {
        run_id: "r/1".into(),
        status: RunStatus::Done,
        submitted_at: "2026-03-01T10:00:00Z".into(),
    }
}

pub fn fleet() -> FleetView {
    FleetView {
        tenant: tenant(),
        assets: vec![
            FleetRow {
                asset_id: "a1".into(),
                serial: format!("SN-1 {HOSTILE}"),
                machine: "cmm-lift".into(),
                worst_hot_spot: Some(format!("lug {HOSTILE}")),
                damage: Some(0.0123),
                allowed_damage: 0.5,
                remaining_hours: Some(41_234.0),
                end_of_life: Some("2041-05-02".into()),
                remaining_years: Some(41_234.0 / (8.0 * 365.25)),
                last_run: Some(run_link()),
            },
            FleetRow {
                asset_id: "a3".into(),
                serial: "SN-3".into(),
                machine: "cmm-lift".into(),
                worst_hot_spot: Some("rear lug".into()),
                damage: Some(0.45),
                allowed_damage: 0.5,
                remaining_hours: Some(2000.0),
                end_of_life: Some("2027-09-01".into()),
                remaining_years: Some(2000.0 / (8.0 * 365.25)),
                last_run: Some(run_link()),
            },
            FleetRow {
                asset_id: "a4".into(),
                serial: "SN-4".into(),
                machine: "cmm-lift".into(),
                worst_hot_spot: Some("arm root".into()),
                damage: Some(2.11e-55),
                allowed_damage: 1.0,
                remaining_hours: Some(4.9e13),
                end_of_life: None,
                remaining_years: Some(4.9e13 / (8.0 * 365.25)),
                last_run: Some(run_link()),
            },
            FleetRow {
                asset_id: "a2".into(),
                serial: "SN-2".into(),
                machine: "hooklift".into(),
                worst_hot_spot: None,
                damage: None,
                allowed_damage: 1.0,
                remaining_hours: None,
                end_of_life: None,
                remaining_years: None,
                last_run: None,
            },
        ],
    }
}

pub fn asset() -> AssetView {
    let time_s: Vec<f64> = (0..50).map(|i| i as f64 * 0.2).collect();
    let value: Vec<f64> = time_s.iter().map(|t| 80.0 + 40.0 * (t * 1.3).sin()).collect();
    AssetView {
        tenant: tenant(),
        asset_id: "a1".into(),
        serial: format!("SN-1 {HOSTILE}"),
        machine: "cmm-lift".into(),
        commissioned: "2025-01-15".into(),
        usage_hours_per_day: 8.0,
        prior_damage: 0.01,
        allowed_damage: 0.5,
        hot_spots: vec![HotSpotLife {
            name: format!("lug {HOSTILE}"),
            curve: "EC3 FAT 71".into(),
            damage: 0.0123,
            residue_damage: 1e-5,
            remaining_hours: Some(41_234.0),
            end_of_life: Some("2041-05-02".into()),
            figures: LifeFigures {
                damage_low: 0.0111,
                damage_high: 0.0137,
                remaining_hours_low: Some(36_500.0),
                remaining_hours_high: Some(47_800.0),
                mean_remaining_hours: Some(98_765.0),
                damage_estimated: 0.0021,
                stress_class: Some("S2".into()),
                calibration_stress_uncertainty: 0.0,
            },
        }],
        damage_history: vec![DamageHistory {
            hot_spot: format!("lug {HOSTILE}"),
            points: vec![
                DamagePoint {
                    time_unix_s: 1_736_899_200.0,
                    damage: 0.01,
                },
                DamagePoint {
                    time_unix_s: 1_740_000_000.0,
                    damage: 0.011,
                },
                DamagePoint {
                    time_unix_s: 1_772_359_200.0,
                    damage: 0.0123,
                },
            ],
        }],
        last_run: Some(LastRunView {
            run: run_link(),
            stress: vec![DecimatedSeries {
                name: format!("lug {HOSTILE}"),
                unit: "MPa".into(),
                min: value.iter().map(|v| v - 5.0).collect(),
                max: value.iter().map(|v| v + 5.0).collect(),
                time_s: time_s.clone(),
                value: value.clone(),
            }],
            rainflow: Some(RangeHistogram {
                hot_spot: format!("lug {HOSTILE}"),
                unit: "MPa".into(),
                bins: vec![
                    RangeBin {
                        lower: 0.0,
                        upper: 20.0,
                        cycles: 12.5,
                    },
                    RangeBin {
                        lower: 20.0,
                        upper: 40.0,
                        cycles: 3.0,
                    },
                    RangeBin {
                        lower: 40.0,
                        upper: 60.0,
                        cycles: 0.5,
                    },
                ],
            }),
            comparisons: vec![SensorComparison {
                sensor: format!("p_lift_a {HOSTILE}"),
                quantity: "pressure".into(),
                unit: "bar".into(),
                measured: value.iter().map(|v| v * 1.5).collect(),
                model: value.iter().map(|v| v * 1.45).collect(),
                time_s,
            }],
        }),
        lifts: vec![
            LiftPoint {
                time_unix_s: 1_740_000_000.0,
                mass_kg: 3600.0,
                standard_error_kg: Some(4.0),
                source: "estimated".into(),
            },
            LiftPoint {
                time_unix_s: 1_772_359_200.0,
                mass_kg: 10_800.0,
                standard_error_kg: Some(12.0),
                source: "estimated".into(),
            },
        ],
        rated_payload_kg: Some(9000.0),
        unfollowed_sensors: vec![format!("p_lift_a {HOSTILE}")],
        duty: Some(DutyView {
            seen_hours: 300.0,
            declared_hours: Some(400.0),
            unseen_hours: 100.0,
            recording_method: "incomplete".into(),
            f1: 1.3,
            spectrum_factor: Some(0.5625),
            spectrum_class: Some("Q4".into()),
            design_group: Some("A4".into()),
            working_period_used: Some(0.1134),
        }),
        as_of: "2026-12-21".into(),
        twin: twin(),
    }
}

/// A twin calibrated twice, the second time because the fit degraded.
pub fn twin() -> TwinView {
    let calibration = |id: &str, trigger: &str, t: f64, b: f64, version: i64| CalibrationEntry {
        id: id.into(),
        trigger: trigger.into(),
        status: RunStatus::Done,
        time_unix_s: t,
        progress: 1.0,
        duty_cycles: 3,
        result_version: Some(version),
        reason: None,
        parameters: vec![
            ParameterEstimate {
                path: "fluid.bulk_modulus_mpa".into(),
                estimate: b,
                standard_error: 0.64,
            },
            ParameterEstimate {
                path: format!("sensors.p_lift_a {HOSTILE}.offset"),
                estimate: 3.02,
                standard_error: 0.025,
            },
        ],
        channels: vec![ChannelFit {
            channel: format!("p_lift_a {HOSTILE}"),
            noise_sd: 0.49,
            rms_before: 3.21,
            rms_after: 0.57,
        }],
    };
    TwinView {
        machine_version: Some(3),
        version_origin: Some("calibration".into()),
        versions: 3,
        recalibration: Some((2.0, 3)),
        calibrations: vec![
            calibration("c1", "request", 1_740_000_000.0, 1010.0, 2),
            calibration("c2", "fit_degraded", 1_772_359_200.0, 734.1, 3),
        ],
        sensor_fits: vec![SensorFitHistory {
            sensor: format!("p_lift_a {HOSTILE}"),
            points: vec![(1_740_000_000.0, 1.1), (1_760_000_000.0, 6.5), (1_772_359_200.0, 1.2)],
        }],
    }
}

pub fn run() -> RunView {
    RunView {
        tenant: tenant(),
        run: run_link(),
        asset_id: "a1".into(),
        asset_serial: format!("SN-1 {HOSTILE}"),
        machine: "cmm-lift".into(),
        failure: None,
        progress: 1.0,
        started_at: Some("2026-03-01T10:00:01Z".into()),
        finished_at: Some("2026-03-01T10:00:03Z".into()),
        duty_cycle_s: Some(60.0),
        wall_time_s: Some(2.1),
        drive_modes: vec![DriveModeRow {
            input: format!("lift {HOSTILE}"),
            mode: "valve".into(),
        }],
        fits: vec![SensorFitRow {
            sensor: format!("p_lift_a {HOSTILE}"),
            channel: "p_lift_a_bar".into(),
            unit: "bar".into(),
            rms_error: 3.2,
            max_error: 9.8,
            samples: 6000,
            noise_sd: 0.5,
            follows: false,
        }],
        hot_spots: vec![HotSpotRunRow {
            name: format!("lug {HOSTILE}"),
            max_stress_mpa: 120.0,
            min_stress_mpa: 40.0,
            damage: 2.5e-7,
        }],
        payloads: vec![PayloadSummary {
            payload: format!("cassette {HOSTILE}"),
            rated_mass_kg: 9000.0,
            source: "estimated".into(),
            detail: String::new(),
            lifts: vec![LiftSummary {
                pick_up_s: Some(0.31),
                set_down_s: Some(4.5),
                mass_kg: 3597.6,
                standard_error_kg: Some(3.4),
                flag: None,
            }],
        }],
    }
}
