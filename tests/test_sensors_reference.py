"""The fast error-model engine (TriadModel.measure) against the model as written (measure_reference).

Every error on, a temperature that varies, an output data rate held below the sampling rate
(dense and sparse updates) and records spanning several blocks: the two must agree sample for
sample, random draws included.
"""

from __future__ import annotations

import numpy as np
import pytest

import imukit.sensors.models as models
from imukit.sensors.models import TRIAD_ERRORS, TriadModel


def _everything(kind: str = "gyr", odr_hz: float | None = 40.0) -> TriadModel:
    unit = {"acc": "m/s^2", "gyr": "rad/s", "mag": "uT"}[kind]
    return TriadModel(
        kind=kind,
        unit=unit,
        offset=[0.02, -0.01, 0.015],
        scale_error=[0.01, -0.02, 0.005],
        nonlin_quadratic=[1e-3, -2e-3, 5e-4],
        nonlin_cubic=[1e-4, 2e-4, -1e-4],
        cross_axis=[[0, 0.01, -0.005], [0.008, 0, 0.002], [-0.01, 0.004, 0]],
        alignment=[0.003, -0.002, 0.004],
        g_sensitivity=np.full((3, 3), 2e-4),
        vibration_rectification=[1e-5, 2e-5, -1e-5],
        offset_tc=[[1e-3, -5e-4, 2e-4], [1e-5, 0, -1e-5]],
        scale_tc=[[1e-4, 2e-4, -1e-4]],
        offset_supply=[1e-3, 0, -2e-3],
        noise_density=[2e-3, 3e-3, 2.5e-3],
        bias_instability=[1e-3, 2e-3, 1.5e-3],
        bias_random_walk=[1e-4, 1e-4, 2e-4],
        full_scale=[4.0, 4.0, 4.0],
        lsb=[1e-3, 1e-3, 1e-3],
        odr_hz=odr_hz,
        hard_iron=[0.1, -0.2, 0.05],
        soft_iron=[[1.02, 0.01, 0], [0.01, 0.98, 0], [0, 0, 1.0]],
    )


def _inputs(n: int, dt: float):
    rng = np.random.default_rng(7)
    t = np.arange(n) * dt
    true = np.column_stack([np.sin(0.7 * t), 1.5 * np.cos(0.3 * t), 4.2 * np.sin(1.1 * t)])
    true += rng.normal(0, 0.05, true.shape)
    accel = np.column_stack([np.sin(2 * t), np.cos(3 * t), 9.8 + rng.normal(0, 0.5, n)])
    temp = 20.0 + 15.0 * t / t[-1]
    supply = 3.0 + 0.1 * np.sin(t)
    return true, accel, temp, supply


def test_every_error_is_on():
    model = _everything()
    assert set(model.errors_on) == set(TRIAD_ERRORS)


@pytest.mark.parametrize(
    "rate_hz, odr_hz",
    [(400.0, None), (400.0, 250.0), (400.0, 40.0), (1000.0, 120.0), (100.0, 100.0)],
    ids=["no-odr", "dense-hold", "sparse-hold", "slow-bias-decimated", "odr-equal"],
)
def test_the_fast_engine_is_the_model(monkeypatch, rate_hz, odr_hz):
    monkeypatch.setattr(models, "BLOCK", 1000)  # many block boundaries in a short record
    n, dt = 4321, 1.0 / rate_hz
    true, accel, temp, supply = _inputs(n, dt)
    model = _everything("gyr", odr_hz)
    fast = model.measure(true, dt, rng=11, temp=temp, supply_v=supply, accel=accel)
    ref = model.measure_reference(true, dt, rng=11, temp=temp, supply_v=supply, accel=accel)
    assert fast.shape == ref.shape == (n, 3)
    assert np.max(np.abs(fast - ref)) < 1e-12
    clipped = np.abs(ref) >= 3.999
    assert clipped.any() and not clipped.all()  # the range limit is exercised


def test_the_fast_engine_is_the_model_at_a_constant_temperature():
    n, dt = 3000, 0.01
    true, accel, _, _ = _inputs(n, dt)
    model = _everything("acc", None)
    fast = model.measure(true, dt, rng=3, temp=30.0, accel=accel)
    ref = model.measure_reference(true, dt, rng=3, temp=30.0, accel=accel)
    assert np.max(np.abs(fast - ref)) < 1e-12
