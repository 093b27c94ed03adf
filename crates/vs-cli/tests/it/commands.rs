//! The subcommands on the example files, against independent references.

use std::f64::consts::PI;

use super::{example, json_of, rows, scratch, vs};

/// Closed-loop gain of the companion-form plant of `plant.toml`: with
/// `A − B K` of characteristic polynomial `s³ + (1 + k3) s² + (2 + k2) s + (k1 − 1)`, the
/// poles −1, −2, −3 (`s³ + 6 s² + 11 s + 6`) need K = [7, 9, 5], and −1, −1 ± 2j
/// (`s³ + 3 s² + 7 s + 5`) need K = [6, 5, 2].
#[test]
fn place_matches_the_characteristic_polynomial_in_both_argument_forms() {
    for args in [
        vec![
            "place",
            "--plant",
            &example("plant.toml"),
            "--poles",
            "-1,-2,-3",
            "--json",
        ],
        vec![
            "place",
            "--plant",
            &example("plant.toml"),
            "--poles=-1,-2,-3",
            "--json",
        ],
        vec![
            "place",
            "--json",
            "--plant",
            &example("plant.json"),
            "--poles",
            "-3,-1,-2",
        ],
    ]
    .iter()
    {
        let json = json_of(&vs(args));
        let object = json.as_object().unwrap();
        let mut keys: Vec<&str> = object.keys().map(String::as_str).collect();
        keys.sort_unstable();
        assert_eq!(
            keys,
            ["accuracy", "achieved_poles", "gain", "uncontrollable_modes"]
        );
        let gain = rows(&json["gain"]);
        for (k, expected) in gain[0].iter().zip([7.0, 9.0, 5.0]) {
            assert!((k - expected).abs() < 1e-9, "{gain:?}");
        }
        let mut achieved: Vec<f64> = rows(&json["achieved_poles"]).iter().map(|p| p[0]).collect();
        achieved.sort_by(f64::total_cmp);
        for (p, expected) in achieved.iter().zip([-3.0, -2.0, -1.0]) {
            assert!((p - expected).abs() < 1e-9);
        }
        assert!(json["accuracy"].as_f64().unwrap() < 1e-9);
        assert_eq!(json["uncontrollable_modes"].as_array().unwrap().len(), 0);
    }
    let json = json_of(&vs(&[
        "place",
        "--plant",
        &example("plant.toml"),
        "--poles",
        "-1-2j,-1,-1+2j",
        "--json",
    ]));
    let gain = rows(&json["gain"]);
    for (k, expected) in gain[0].iter().zip([6.0, 5.0, 2.0]) {
        assert!((k - expected).abs() < 1e-9, "{gain:?}");
    }
    // The table form names the gain and the poles.
    let table = vs(&[
        "place",
        "--plant",
        &example("plant.toml"),
        "--poles",
        "-1,-2,-3",
    ]);
    assert!(table.status.success());
    let text = String::from_utf8(table.stdout).unwrap();
    assert!(
        text.contains("gain K") && text.contains("achieved poles"),
        "{text}"
    );
}

/// On `C = [c1, c2, c3]` the sliding motion of the companion form has the characteristic
/// polynomial `c3 s² + c2 s + c1`: poles −1 ± j need `C ∝ [2, 2, 1]`, poles −2, −3
/// `C ∝ [6, 5, 1]`.
#[test]
fn surface_by_poles_gives_the_sliding_polynomial() {
    let check = |json: &serde_json::Value, expected: [f64; 3]| {
        let c = rows(&json["c"]);
        let scale = c[0][2];
        for (ci, e) in c[0].iter().zip(expected) {
            assert!((ci / scale - e).abs() < 1e-9, "{c:?}");
        }
        assert_eq!(json["sliding_eigenvalues"].as_array().unwrap().len(), 2);
    };
    let json = json_of(&vs(&[
        "surface",
        "--plant",
        &example("plant.toml"),
        "--surface",
        &example("surface.toml"),
        "--json",
    ]));
    assert_eq!(json["method"], "poles");
    check(&json, [2.0, 2.0, 1.0]);
    let json = json_of(&vs(&[
        "surface",
        "--plant",
        &example("plant.toml"),
        "--method",
        "poles",
        "--poles",
        "-2,-3",
        "--json",
    ]));
    check(&json, [6.0, 5.0, 1.0]);
}

/// The quadratic surface's sliding motion is stable, and C B is nonzero.
#[test]
fn quadratic_surface_has_a_stable_sliding_motion() {
    let json = json_of(&vs(&[
        "surface",
        "--plant",
        &example("plant.toml"),
        "--method",
        "quadratic",
        "--weights",
        &example("weights.toml"),
        "--json",
    ]));
    for p in rows(&json["sliding_eigenvalues"]) {
        assert!(p[0] < 0.0, "{p:?}");
    }
    assert!(rows(&json["cb"])[0][0].abs() > 1e-6);
}

/// `C = [6, 5, 1]`: sliding poles −2, −3, C B = 1; e3 is matched, e1 unmatched with relative
/// residual 1 (it is orthogonal to range B = span e3).
#[test]
fn analyse_splits_matched_and_unmatched_directions() {
    let json = json_of(&vs(&[
        "analyse",
        "--plant",
        &example("plant.toml"),
        "--switching",
        &example("analyse.toml"),
        "--json",
    ]));
    let mut poles: Vec<f64> = rows(&json["sliding_eigenvalues"])
        .iter()
        .map(|p| p[0])
        .collect();
    poles.sort_by(f64::total_cmp);
    assert!(
        (poles[0] + 3.0).abs() < 1e-9 && (poles[1] + 2.0).abs() < 1e-9,
        "{poles:?}"
    );
    assert!((rows(&json["cb"])[0][0] - 1.0).abs() < 1e-15);
    let split = json["disturbances"].as_array().unwrap();
    assert_eq!(split[0]["matched"], true);
    assert!(split[0]["relative_unmatched_residual"].as_f64().unwrap() < 1e-15);
    assert_eq!(split[1]["matched"], false);
    assert!((split[1]["relative_unmatched_residual"].as_f64().unwrap() - 1.0).abs() < 1e-15);
}

/// The saturation's describing function against its closed form
/// `N(M) = (2/π)(asin(1/M) + (1/M)√(1 − 1/M²))` for M > 1 (1 below); the backlash's Fourier
/// value against the closed form at D/M = 1/2, `N = 1/2 − j/π`. The Fourier integral uses
/// 4096 samples per period: the output's corners are late by at most one sample, so the
/// error is below 1e-3.
#[test]
fn describing_functions_match_their_closed_forms() {
    let json = json_of(&vs(&[
        "df",
        "--element",
        &example("saturation.toml"),
        "--amplitudes",
        "0.5,2,4",
        "--json",
    ]));
    for value in json["values"].as_array().unwrap() {
        let m = value["amplitude"].as_f64().unwrap();
        let n = value["fourier"][0].as_f64().unwrap();
        let expected = if m <= 1.0 {
            1.0
        } else {
            2.0 / PI * ((1.0 / m).asin() + (1.0 / m) * (1.0 - 1.0 / (m * m)).sqrt())
        };
        assert!((n - expected).abs() < 1e-3, "M = {m}: {n} vs {expected}");
        assert!(value["fourier"][1].as_f64().unwrap().abs() < 1e-3);
    }
    let json = json_of(&vs(&[
        "df",
        "--element",
        &example("backlash.toml"),
        "--amplitudes",
        "1",
        "--json",
    ]));
    let value = &json["values"][0];
    assert!((value["fourier"][0].as_f64().unwrap() - 0.5).abs() < 1e-3);
    assert!((value["fourier"][1].as_f64().unwrap() + 1.0 / PI).abs() < 1e-3);
    assert!((value["closed_form"][0].as_f64().unwrap() - 0.5).abs() < 1e-12);
    // The dead zone (JSON file) is zero inside the zone.
    let json = json_of(&vs(&[
        "df",
        "--element",
        &example("dead_zone.json"),
        "--amplitudes",
        "0.1",
        "--json",
    ]));
    assert!(json["values"][0]["fourier"][0].as_f64().unwrap().abs() < 1e-12);
}

/// The regulator reaches its band, the state decays to the boundary layer's neighbourhood,
/// and the actuator respects its saturation; the trace is written in both formats with the
/// same number of rows.
#[test]
fn simulate_reaches_the_surface_and_writes_traces() {
    let dir = scratch("simulate");
    let csv = dir.join("trace.csv");
    let parquet = dir.join("trace.parquet");
    let json = json_of(&vs(&[
        "simulate",
        &example("loop.toml"),
        "--trace",
        csv.to_str().unwrap(),
        "--json",
    ]));
    let metrics = &json["metrics"];
    let reaching = metrics["reaching_time"].as_f64().expect("reached");
    assert!(reaching > 0.0 && reaching < 3.0, "{reaching}");
    // On S = 0 the state decays with the slowest sliding pole −2: after 6 s and a reaching
    // phase under 3 s, e^{−2·3} ≈ 2.5e-3 of the initial size, plus the layer's offset.
    assert!(
        metrics["final_state_norm"].as_f64().unwrap() < 0.05,
        "{metrics}"
    );
    assert!(metrics["max_abs_input"].as_f64().unwrap() <= 20.0);
    let text = std::fs::read_to_string(&csv).unwrap();
    let header = text.lines().next().unwrap();
    assert!(
        header.starts_with("t,") && header.contains("S1"),
        "{header}"
    );
    let samples = json["samples"].as_u64().unwrap() as usize;
    assert_eq!(text.lines().count(), samples + 1);
    let json2 = json_of(&vs(&[
        "simulate",
        &example("loop.toml"),
        "--trace",
        parquet.to_str().unwrap(),
        "--json",
    ]));
    assert_eq!(json, json2, "the same run twice");
    let bytes = std::fs::read(&parquet).unwrap();
    assert_eq!(&bytes[..4], b"PAR1");
}

/// Super-twisting (implicit) on a sine disturbance reaches S = 0 in finite time and, once
/// converged, holds it to the implicit law's offset `O(τ² L)` (here τ = 1e-3 and the
/// perturbation's rate bound L = 1, so about 1e-6): the tail of the trace after t = 3 s is
/// checked against 1e-4.
#[test]
fn simulate_super_twisting_from_json() {
    let dir = scratch("super-twisting");
    let csv = dir.join("trace.csv");
    let json = json_of(&vs(&[
        "simulate",
        &example("super_twisting.json"),
        "--trace",
        csv.to_str().unwrap(),
        "--json",
    ]));
    assert!(
        json["metrics"]["reaching_time"].as_f64().is_some(),
        "{json}"
    );
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let t = header.iter().position(|h| *h == "t").unwrap();
    let s = header.iter().position(|h| *h == "S1").unwrap();
    let tail = lines
        .map(|l| {
            l.split(',')
                .map(|v| v.parse::<f64>().unwrap())
                .collect::<Vec<_>>()
        })
        .filter(|row| row[t] >= 3.0)
        .map(|row| row[s].abs())
        .fold(0.0_f64, f64::max);
    assert!(tail < 1e-4, "{tail}");
}

/// The 50-state, 4-input pair of the performance figure: its poles (the open-loop
/// eigenvalues mirrored into the left half-plane and moved left by 0.5) are all achieved.
#[test]
fn place_on_fifty_states_and_four_inputs() {
    let poles = std::fs::read_to_string(super::examples().join("poles50.txt")).unwrap();
    let json = json_of(&vs(&[
        "place",
        "--plant",
        &example("plant50x4.json"),
        "--poles",
        poles.trim(),
        "--json",
    ]));
    let gain = rows(&json["gain"]);
    assert_eq!((gain.len(), gain[0].len()), (4, 50));
    assert_eq!(json["achieved_poles"].as_array().unwrap().len(), 50);
    assert!(json["accuracy"].as_f64().unwrap() < 1e-6);
}

/// `--save` writes the library's serde form: the placement loads back (its check rerun) with
/// the gain printed, bit for bit, and a gain edited in the file is refused on load; the saved
/// switching matrix loads back with the printed C.
#[test]
fn saved_designs_load_back_in_the_library() {
    let dir = scratch("save");
    let file = dir.join("placement.json");
    let json = json_of(&vs(&[
        "place",
        "--plant",
        &example("plant.toml"),
        "--poles",
        "-1,-1+2j,-1-2j",
        "--save",
        file.to_str().unwrap(),
        "--json",
    ]));
    let text = std::fs::read_to_string(&file).unwrap();
    let loaded: vs_design::placement::Placement = serde_json::from_str(&text).unwrap();
    let printed = rows(&json["gain"]);
    for (j, k) in printed[0].iter().enumerate() {
        assert_eq!(loaded.gain()[(0, j)].to_bits(), k.to_bits());
    }
    // K = [6, 5, 2] places −1, −1 ± 2j; a gain of 7 for the first state does not.
    let mut record: serde_json::Value = serde_json::from_str(&text).unwrap();
    record["gain"][0][0] = serde_json::json!(7.0);
    let error = serde_json::from_value::<vs_design::placement::Placement>(record).unwrap_err();
    assert!(error.to_string().contains("gain"), "{error}");

    let file = dir.join("surface.json");
    let json = json_of(&vs(&[
        "surface",
        "--plant",
        &example("plant.toml"),
        "--method",
        "poles",
        "--poles",
        "-2,-3",
        "--save",
        file.to_str().unwrap(),
        "--json",
    ]));
    let text = std::fs::read_to_string(&file).unwrap();
    let loaded: vs_control::sliding_mode::SwitchingMatrix = serde_json::from_str(&text).unwrap();
    for (j, c) in rows(&json["c"])[0].iter().enumerate() {
        assert_eq!(loaded.c()[(0, j)].to_bits(), c.to_bits());
    }
}
