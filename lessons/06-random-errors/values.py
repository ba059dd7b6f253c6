"""Numbers quoted in lesson 06: noise terms read back from the Allan deviation of a simulated
still gyroscope (imukit.sim, imukit.analysis.allan, imukit.analysis.noise), and the standard
deviation of white and quantization noise measured on the sensor model (imukit.sensors.models).
"""

import math

import numpy as np

from imukit.analysis.allan import allan_recording
from imukit.analysis.noise import identify_noise
from imukit.sensors.models import TriadModel
from imukit.sensors.presets import imu
from imukit.sim import simulate
from imukit.sim.motions import static
from imukit.units import from_si, to_si

HOURS = 6.0
RATE_HZ = 10.0
SEED = 6
# the seed of the lesson's command, imukit simulate static -t 21600 -r 10 --seed 1: the student
# who runs it and imukit allan reads this table's numbers
ALLAN_SEED = 1


def _fmt(x: float, digits: int) -> str:
    """A number, or a dash where the Allan curve never showed that slope (NaN)."""
    return "—" if not math.isfinite(x) else f"{x:.{digits}f}"


def compute() -> dict[str, str]:
    board = imu("course")  # the whole board, as the command simulates it
    gyr = board.gyr
    rec, _ = simulate(static(duration=HOURS * 3600.0), board, rate_hz=RATE_HZ, rng=ALLAN_SEED)
    result = allan_recording(rec, "gyr")
    terms = identify_noise(result)

    out = {
        "duration_h": f"{HOURS:.0f}",
        "rate_hz": f"{RATE_HZ:.0f}",
        "arw_true": f"{from_si(gyr.noise_density[0], 'deg/sqrt(h)'):.2f}",
        "bi_true": f"{from_si(gyr.bias_instability[0], 'deg/h'):.0f}",
        # K in °/h/√h: rad/s/√s -> (°/h)/√s, times √3600 s/√h
        "rrw_true": f"{from_si(gyr.bias_random_walk[0], 'deg/h') * 60.0:.0f}",
    }
    for i, ax in enumerate("xyz"):
        out[f"arw_{ax}"] = _fmt(from_si(terms.random_walk[i], "deg/sqrt(h)"), 2)
        out[f"bi_{ax}"] = _fmt(from_si(terms.bias_instability[i], "deg/h"), 1)
        out[f"rrw_{ax}"] = _fmt(from_si(terms.rate_random_walk[i], "deg/h") * 60.0, 0)
    out["tau_min_s"] = f"{result.tau[int(np.nanargmin(result.dev[:, 0]))]:.0f}"
    out["n_clusters_max"] = f"{HOURS * 3600.0 / result.tau[-1]:.0f}"
    out["tau_max_s"] = f"{result.tau[-1]:.0f}"

    # White noise seen through two bandwidths: sample the same noise density at 2·B.
    white = TriadModel(kind="gyr", unit="rad/s", noise_density=gyr.noise_density)
    for bw in (50.0, 400.0):
        fs = 2.0 * bw
        x = white.measure(np.zeros((int(20 * fs), 3)), 1.0 / fs, rng=SEED)
        out[f"sigma_{bw:.0f}"] = f"{from_si(x.std(), 'deg/s'):.2f}"
    out["nd_dps"] = f"{from_si(gyr.noise_density[0], 'deg/s'):.3f}"
    # the one-sided density n = √2·N that a datasheet quotes for σ = n·√B
    out["nd_one_sided"] = f"{from_si(gyr.noise_density[0], 'deg/s') * math.sqrt(2.0):.3f}"

    # Quantization: a slow ramp rounded to the I3G4250D's LSB; the error's standard deviation.
    lsb = gyr.lsb[0]
    quant = TriadModel(kind="gyr", unit="rad/s", lsb=gyr.lsb)
    ramp = np.outer(np.linspace(0.0, 100.0 * lsb, 100_001), np.ones(3)) + to_si(0.01, "deg/s")
    err = quant.measure(ramp, 0.01) - ramp
    out["lsb_dps"] = f"{from_si(lsb, 'deg/s'):.2f}"
    out["sigma_q"] = f"{from_si(err.std(), 'deg/s'):.4f}"
    return out
