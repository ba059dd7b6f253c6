"""Numbers quoted in lesson 07: drift of double integration, from imukit.analysis.drift (the
analytic growth laws, a strapdown integration of a simulated still recording) and
imukit.analysis.zupt (zero-velocity updates on a simulated realistic walk, and on two real
walks with motion-capture truth: tests/data/footwalk_gaitmap, gaitmap's example data, MIT; and
x-io's two closed loops: tests/data/footwalk_xio, MIT).
"""

import csv
import gzip
import math
from pathlib import Path

import numpy as np

from imukit import datasets
from imukit.analysis.drift import (
    gyro_bias_drift,
    offset_drift,
    offset_for_drift,
    strapdown_recording,
    tilt_drift,
    white_noise_drift,
)
from imukit.analysis.zupt import free_integration, navigate, zupt_filter
from imukit.fusion.tilt import tilt_angle
from imukit.io.reader import load
from imukit.sensors.models import IMUModel, TriadModel
from imukit.sensors.presets import imu
from imukit.sim import simulate
from imukit.sim.motions import static, walk
from imukit.units import G0, from_si, to_si

RATE_HZ = 100.0
WALK_RATE_HZ = 200.0  # the walk's heel-strike shocks last 16–26 ms: a few samples each at 200 Hz
SIM_S = 60.0
GYRO_BIAS_DPS = 0.1
SEED = 7  # also the seed of the Try-it walk (imukit simulate walk --rate 200 --seed 7)
REAL = Path(__file__).resolve().parents[2] / "tests" / "data" / "footwalk_gaitmap"
XIO = REAL.with_name("footwalk_xio")


def _horizontal_error(pos: np.ndarray, truth_pos: np.ndarray) -> float:
    return float(np.linalg.norm((pos[-1] - truth_pos[-1])[:2]))


def compute() -> dict[str, str]:
    b80 = to_si(80.0, "mg")
    out = {"b80_si": f"{b80:.3f}"}
    times = {"1s": 1.0, "10s": 10.0, "1min": 60.0, "10min": 600.0, "1h": 3600.0}
    for key, t in times.items():
        v, s = offset_drift(b80, t)
        out[f"v80_{key}"] = f"{float(v):.3g}" if v < 100 else f"{float(v):.0f}"
        # position: metres up to 10 s, kilometres from a minute on (the text says which)
        if t <= 10.0:
            out[f"s80_{key}"] = f"{float(s):.2f}" if s < 1 else f"{float(s):.0f}"
        else:
            km = float(s) / 1000.0
            out[f"s80_{key}"] = f"{km:.2f}" if km < 10 else f"{km:.0f}"

    # White noise: the course accelerometer's density (ADXL34x family), σ of position after 1 h.
    nd = imu("course").acc.noise_density[0]
    out["noise_density_ug"] = f"{from_si(nd, 'ug/sqrt(Hz)'):.0f}"
    out["noise_1h_m"] = f"{float(white_noise_drift(nd, 3600.0)[1]):.0f}"

    # A tilt of 0.1° leaks g·sin θ: the velocity error after 1 s is that acceleration.
    leak = float(tilt_drift(to_si(0.1, "deg"), 1.0)[0])
    out["tilt_01_mg"] = f"{from_si(leak, 'mg'):.1f}"

    # A gyro bias about a level axis tilts the platform: position error after a minute.
    _, _, p = gyro_bias_drift(to_si(GYRO_BIAS_DPS, "deg/s"), 60.0)
    out["gyro_bias_dps"] = f"{GYRO_BIAS_DPS:.1f}"
    out["gyro_tilt_1min_m"] = f"{float(p):.0f}"

    # The lecture's 100 km in an hour.
    b100 = float(offset_for_drift(100e3, 3600.0))
    out["b100_mg"] = f"{from_si(b100, 'mg'):.2f}"
    out["b100_ratio"] = f"{80.0 / from_si(b100, 'mg'):.0f}"
    out["b100_tilt_deg"] = f"{from_si(float(tilt_angle(np.array([b100, 0.0, G0]))), 'deg'):.2f}"

    # Strapdown integration of a simulated still board: only an 80 mg offset on x.
    board = IMUModel(
        name="offset-only",
        acc=TriadModel(kind="acc", offset=[b80, 0.0, 0.0]),
        gyr=TriadModel(kind="gyr", unit="rad/s"),
    )
    # one sample more than SIM_S·rate, so that the last sample is at t = SIM_S exactly (the text says 60 s)
    rec, truth = simulate(static(duration=SIM_S + 1.0 / RATE_HZ), board, rate_hz=RATE_HZ, rng=SEED)
    assert abs(rec.t[-1] - SIM_S) < 1e-9, rec.t[-1]
    nav = strapdown_recording(rec, q0=truth.q[0], gravity=truth.gravity)
    out["sim_duration_s"] = f"{rec.t[-1]:.0f}"
    out["sim_drift_m"] = f"{float(np.linalg.norm(nav.pos[-1])):.1f}"
    out["sim_formula_m"] = f"{float(offset_drift(b80, rec.t[-1])[1]):.1f}"

    # Zero-velocity updates on the simulated realistic walk (the dataset's): a calibrated IMU (its
    # random errors, g-sensitivity and range remain), the raw course board (offsets of 15–25 °/s,
    # scale and axis errors), and perfect sensors. Free integration for comparison, from the same
    # start with the same gyro offset removed.
    m = walk()
    boards = (
        (
            "walk",
            imu("course").only(
                "noise", "flicker", "random_walk", "quantization", "g_sensitivity", "saturation"
            ),
        ),
        ("raw", imu("course")),
        ("ideal", imu("course", errors="none")),
    )
    for name, b in boards:
        rec, truth = simulate(m, b, rate_hz=WALK_RATE_HZ, rng=SEED)
        tk = zupt_filter(rec.t, rec.acc, rec.gyr)
        free = free_integration(tk, rec.t, rec.acc, rec.gyr)
        fe = float(np.hypot(*free.pos[-1, :2]))
        out[f"{name}_free_m"] = f"{fe:.1f}" if fe < 10 else f"{fe:.0f}"
        out[f"{name}_zupt_m"] = f"{tk.end_error_h:.2f}"
        out[f"{name}_pct"] = f"{100 * tk.end_error_h / tk.path_length:.2g}"
        if name == "walk":
            true_len = sum(
                float(np.hypot(*np.subtract(s.info["to"], s.info["from"])[:2]))
                for s in m.segments_of("move")
            )
            out["walk_distance_m"] = f"{true_len:.1f}"
            out["walk_path_m"] = f"{tk.path_length:.1f}"
            out["walk_steps"] = f"{len(m.segments_of('move'))}"
            out["walk_stances"] = f"{tk.n_stances}"
            out["walk_duration_s"] = f"{rec.t[-1]:.0f}"
        if name == "raw":
            true_b = np.degrees(np.linalg.norm(b.gyr.offset))
            out["raw_offset_dps"] = f"{true_b:.1f}"
            out["raw_offset_err_dps"] = (
                f"{float(np.degrees(np.linalg.norm(tk.bias[-1] - b.gyr.offset))):.2f}"
            )
    # the walk dataset itself: one more recording of the same walk (the raw board, its own seed)
    ds = datasets.load("walk")
    tk = navigate(ds.t, ds.acc, ds.gyr).track
    out["dataset_zupt_m"] = f"{tk.end_error_h:.2f}"
    out["dataset_pct"] = f"{100 * tk.end_error_h / tk.path_length:.2g}"
    out.update(_real_walks())
    out.update(_xio_loops())
    return out


def _xio_loops() -> dict[str, str]:
    """x-io's two closed loops (tests/data/footwalk_xio): the end's distance from the start."""
    out = {}
    for name in ("short", "long"):
        rec = load(XIO / f"{name}_walk.csv.gz")
        tk = navigate(rec.t, rec.acc, rec.gyr).track
        out[f"xio_{name}_m"] = f"{tk.end_error_h:.2f}"
        out[f"xio_{name}_up_m"] = f"{tk.end_offset[2]:.2f}"
        out[f"xio_{name}_path_m"] = f"{tk.path_length:.1f}"
        out[f"xio_{name}_stances"] = f"{tk.n_stances}"
    return out


def _real_walks() -> dict[str, str]:
    """The 2x20 m walks of both feet against the motion-capture heel (heading aligned)."""
    with gzip.open(REAL / "mocap_heel.csv.gz", "rt") as fh:
        heel = np.array(list(csv.reader(fh))[1:], dtype=float)
    out, heel_steps, heel_ends = {}, [], []
    for side, cols in (("left", slice(1, 4)), ("right", slice(4, 7))):
        rec = load(REAL / f"walk_2x20m_{side}.csv.gz")
        tk = navigate(rec.t, rec.acc, rec.gyr).track
        out[f"real_{side}_m"] = f"{tk.end_error_to(heel[:, 0], heel[:, cols]):.2f}"
        out[f"real_{side}_cmd_m"] = f"{tk.end_error_h:.2f}"  # what `imukit drift --zupt` prints
        raw = navigate(rec.t, rec.acc, rec.gyr, learn_offset=False).track  # --keep-gyro-bias
        out[f"real_{side}_keep_m"] = f"{raw.end_error_to(heel[:, 0], heel[:, cols]):.2f}"
        # what the gyro reads about the vertical in the first and the last rest (a standing foot sways)
        rests = tk.stances.rest_runs
        for which, (a, b) in (("first", rests[0]), ("last", rests[-1])):
            k = slice(a, b + 1)
            up = rec.acc[k].mean(axis=0)
            w = float(rec.gyr[k].mean(axis=0) @ up / np.linalg.norm(up))
            out[f"real_{side}_rest_{which}_dps"] = f"{math.degrees(w):+.2f}"
        # the cameras' heel measured the way the command measures its path: stance to stance
        mid = np.array([rec.t[a : b + 1].mean() for a, b in tk.stances.runs])
        hx, hy = (np.interp(mid, heel[:, 0], heel[:, c]) for c in (cols.start, cols.start + 1))
        heel_steps.append(float(np.sum(np.hypot(np.diff(hx), np.diff(hy)))))
        heel_ends.append(float(np.hypot(*(heel[-1, cols][:2] - heel[0, cols][:2]))))
        out[f"real_{side}_path_m"] = f"{tk.path_length:.1f}"
        out[f"real_{side}_stances"] = f"{tk.n_stances}"
        out[f"real_{side}_up_m"] = f"{tk.end_offset[2]:.2f}"
        st = tk.stances  # over the whole record (the track starts at its first stance)
        rolling = np.degrees(np.median(rec.gyr[st.stance & ~st.rest], axis=0))
        out[f"real_{side}_roll_dps"] = f"{float(np.linalg.norm(rolling)):.0f}"
    truth = heel[::10]
    out["real_truth_path_m"] = f"{float(np.sum(np.hypot(*np.diff(truth[:, 1:3], axis=0).T))):.1f}"
    out["real_truth_stance_path_m"] = f"{np.mean(heel_steps):.1f}"
    out["real_heel_end_m"] = f"{max(heel_ends):.2f}"
    return out
