//! The parameter boxes the unit tests of the envelopes share: a loop with well separated
//! corners under 15 % slope and 35 % intercept deviations, and a narrow sensor-like loop under
//! the same deviations, with the valid vertices of the first box.

#![allow(clippy::unwrap_used)]

use crate::nonlinear::hysteresis::{
    Deviation, HysteresisCoefficients, HysteresisParams, Parameter, ParameterBox,
};

/// The nominal coefficients of [`uncertain`].
pub(super) fn nominal() -> HysteresisCoefficients {
    HysteresisCoefficients {
        m_t: 0.25,
        m_l: 2.2,
        m_r: 1.8,
        m_b: 0.15,
        m_s: 1.1,
        m_i: 1.3,
        c_t: 0.18,
        c_l: -0.1,
        c_r: 0.12,
        c_b: -0.22,
    }
}

/// The loop of [`nominal`], slopes ±15 % and intercepts ±35 %.
pub(super) fn uncertain() -> ParameterBox {
    let mut d = Vec::new();
    for p in Parameter::ALL {
        let r = match p {
            Parameter::CT | Parameter::CL | Parameter::CR | Parameter::CB => 0.35,
            _ => 0.15,
        };
        d.push((p, Deviation::Relative(r)));
    }
    ParameterBox::new(nominal(), &d).unwrap()
}

/// Vertices of the full box that are valid parameter sets (corner order may fail at a
/// few; those are not hystereses of the model and are skipped).
pub(super) fn vertices(bx: &ParameterBox) -> Vec<HysteresisParams> {
    let k0 = nominal();
    (0..1024_u32)
        .filter_map(|vertex| {
            let mut k = k0;
            for (bit, &p) in Parameter::ALL.iter().enumerate() {
                let s = if vertex & (1 << bit) == 0 { -1.0 } else { 1.0 };
                k = k.with(p, k0.get(p) + s * bx.radius(p));
            }
            HysteresisParams::new(k).ok()
        })
        .collect()
}

/// A narrow loop (intercepts ±0.02, shallow top and bottom) under the same deviations.
pub(super) fn sensor_box() -> ParameterBox {
    let k = HysteresisCoefficients {
        m_t: 0.35,
        m_l: 1.3,
        m_r: 1.1,
        m_b: 0.3,
        m_s: 1.05,
        m_i: 0.95,
        c_t: 0.025,
        c_l: -0.015,
        c_r: 0.025,
        c_b: -0.03,
    };
    let mut d = Vec::new();
    for p in Parameter::ALL {
        let r = match p {
            Parameter::CT | Parameter::CL | Parameter::CR | Parameter::CB => 0.35,
            _ => 0.15,
        };
        d.push((p, Deviation::Relative(r)));
    }
    ParameterBox::new(k, &d).unwrap()
}
