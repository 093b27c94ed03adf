"""Simulating a loop from its description: the closed loop's behaviour against its
sliding-mode theory (reaching, then the motion of the surface's pole), and description
errors naming their key."""

import copy

import numpy as np
import pytest

import vs

# A lightly damped oscillator, the surface s = 2 x1 + x2 (sliding pole −2), the constant-rate
# reaching law with a thin boundary layer.
LOOP = {
    "plant": {"a": [[0.0, 1.0], [-2.0, -0.5]], "b": [[0.0], [1.0]]},
    "surface": {"method": "poles", "poles": [-2.0]},
    "law": {
        "kind": "regulator",
        "sample_period": 0.001,
        "reaching": {"kind": "constant_rate", "rate": 1.0},
        "switching": {"kind": "boundary_layer", "width": 0.001},
    },
    "initial_state": [1.0, 0.0],
    "horizon": 5.0,
    "step": 0.001,
    "metrics": {"band": 0.02, "window": 0.1},
}


def test_regulator_reaches_and_slides():
    run = vs.simulate(LOOP)
    t = run.column("t")
    x1, x2 = run.column("xp1"), run.column("xp2")
    assert t[0] == 0.0 and abs(t[-1] - 5.0) < 1e-9
    s = 2.0 * x1 + x2
    # Constant-rate reaching from |s(0)| = 2 at rate 1: on the surface by t ≈ 2 (with the
    # layer's width and the sampling as slack).
    on_surface = np.abs(s) < 0.01
    t_reach = t[np.argmax(on_surface)]
    assert on_surface.any() and 1.8 < t_reach < 2.3
    assert np.all(np.abs(s[t > t_reach + 0.1]) < 0.01)
    # On the surface x1 decays like exp(−2 t).
    late = t > t_reach + 0.5
    rate = np.polyfit(t[late], np.log(np.abs(x1[late])), 1)[0]
    assert abs(rate + 2.0) < 0.05
    metrics = run.metrics
    assert set(metrics) == set(vs.METRIC_NAMES)
    assert metrics["final_state_norm"] == pytest.approx(np.hypot(x1[-1], x2[-1]), rel=1e-12)
    assert metrics["max_abs_input"] == pytest.approx(np.abs(run.column("u1")).max(), rel=1e-12)
    trace = run.trace
    assert list(trace) == run.columns and all(len(v) == len(t) for v in trace.values())


def test_numpy_arrays_are_accepted_in_a_description():
    loop = copy.deepcopy(LOOP)
    loop["plant"]["a"] = np.array(loop["plant"]["a"])
    loop["initial_state"] = np.array([1.0, 0.0])
    loop["horizon"] = np.float64(1.0)
    assert vs.simulate(loop).column("t")[-1] == pytest.approx(1.0)


def test_saturated_actuator_limits_the_input():
    loop = copy.deepcopy(LOOP)
    loop["actuator"] = [{"kind": "saturation", "lower": -0.5, "upper": 0.5}]
    run = vs.simulate(loop)
    assert np.abs(run.column("u1")).max() <= 0.5
    assert np.abs(run.column("v1")).max() > 0.5


def test_description_errors_name_the_key():
    loop = copy.deepcopy(LOOP)
    loop["step"] = -0.001
    with pytest.raises(vs.DescriptionError) as info:
        vs.simulate(loop)
    assert "key `step`" in str(info.value) and info.value.kind == "Invalid"
    loop = copy.deepcopy(LOOP)
    loop["law"]["reaching"]["speed"] = 1.0
    with pytest.raises(vs.DescriptionError) as info:
        vs.simulate(loop)
    assert info.value.kind == "Syntax" and "key `law" in str(info.value)
    assert issubclass(vs.DescriptionError, vs.VsError)


def test_unknown_trace_column():
    run = vs.simulate({**LOOP, "horizon": 0.01})
    with pytest.raises(vs.SimError) as info:
        run.column("nope")
    assert info.value.kind == "UnknownColumn"
    assert str(info.value).startswith('no trace column named "nope"')


def test_library_refusals_inside_a_description_raise_the_layer_class():
    # A reaching rate the control layer refuses: vs.ControlError (not DescriptionError), with
    # the description's message naming the key and the library's variant as kind.
    loop = copy.deepcopy(LOOP)
    loop["law"]["reaching"]["rate"] = -1.0
    with pytest.raises(vs.ControlError) as info:
        vs.simulate(loop)
    assert info.value.kind == "InvalidParameter"
    assert "key `law" in str(info.value)
    assert not isinstance(info.value, vs.DescriptionError)
