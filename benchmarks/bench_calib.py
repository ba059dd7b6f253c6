"""Calibration accuracy against the Cramér–Rao bound / the derived LSQ bound, and run time.

Run: python benchmarks/bench_calib.py [--runs N] [--out benchmarks/calib.md]

- Magnetometer: parameter RMSE over Monte-Carlo runs divided by the Cramér–Rao bound (isotropic
  white noise σ on the raw samples, 1000 samples spread over the sphere), per method and noise level:
  sphere fit (hard iron only), Li–Griffiths algebraic ellipsoid alone, and the ellipsoid with the
  maximum-likelihood refinement (what ``fit_mag`` returns). Ratio 1 = efficient.
- Accelerometer: six-position RMSE / derived first-order σ (simulator, six faces); worst-direction
  error of the orientation-free fit from 12 and 24 arbitrary poses (every typical error on); the
  six-position error from faces tilted off level.
- Gyroscope: relative scale error from ±90° turns and from ±10-revolution turns (simulator).
"""

from __future__ import annotations

import argparse
import os
import platform
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from imukit.calib import fit_accel, fit_gyro, fit_mag, fit_six_position, mag_crb  # noqa: E402
from imukit.calib.accel import FACE_VECTORS, six_position_covariance  # noqa: E402
from imukit.calib.lsq import sqrtm_spd  # noqa: E402
from imukit.calib.mag import ellipsoid_li_griffiths, ellipsoid_params  # noqa: E402
from imukit.calib.model import TriadCalibration  # noqa: E402
from imukit.calib.static import FACES  # noqa: E402
from imukit.calib.truth import true_calibration, upper_triangular  # noqa: E402
from imukit.recording import Recording  # noqa: E402
from imukit.rotations import from_rotvec, to_matrix  # noqa: E402
from imukit.sensors.presets import imu  # noqa: E402
from imukit.sim import simulate, six_position, turntable  # noqa: E402

B = 50.0
MG = 9.80665e-3
W = np.array([[1.05, 0.03, -0.02], [0.03, 0.95, 0.01], [-0.02, 0.01, 1.0]])
MAG_TRUE = TriadCalibration.from_K(
    W / np.linalg.det(W) ** (1 / 3), np.array([10.0, -5.0, 20.0]), sensor="mag", units="uT"
)
HARD_TRUE = TriadCalibration.from_K(
    np.eye(3), np.array([10.0, -5.0, 20.0]), sensor="mag", units="uT"
)


def _unit(n, rng):
    u = rng.normal(size=(n, 3))
    return u / np.linalg.norm(u, axis=1, keepdims=True)


def bench_mag(runs: int, rng) -> list[list[str]]:
    rows = []
    full = _unit(1000, rng)
    cap = _unit(3000, rng)
    cap = cap[cap[:, 2] > -0.2][:1000]  # 60 % of the sphere: the bottom cap never seen
    for cover, pts, sigma in [("full", full, s) for s in (0.1, 0.5, 2.0)] + [
        ("cap", cap, s) for s in (0.5, 2.0)
    ]:
        # Sphere (hard iron only): parameters [c, R].
        m0 = HARD_TRUE.invert(pts * B)
        crb = np.sqrt(np.diag(mag_crb(m0, HARD_TRUE, B, sigma, method="sphere")))
        errs, t = [], 0.0
        for _ in range(runs):
            m = m0 + rng.normal(0, sigma, m0.shape)
            t0 = time.perf_counter()
            cal = fit_mag(m, "sphere")
            t += time.perf_counter() - t0
            errs.append(
                np.concatenate([cal.offset, [cal.fit["field_ut"]]])
                - np.concatenate([HARD_TRUE.offset, [B]])
            )
        r = np.sqrt(np.mean(np.square(errs), axis=0)) / crb
        rows.append(
            [
                "sphere (hard iron)",
                cover,
                f"{sigma:g}",
                f"{r[:3].mean():.3f}",
                f"{r[3]:.3f} (R)",
                f"{r.max():.3f}",
                f"{1e3 * t / runs:.1f}",
            ]
        )
        # Ellipsoid: algebraic alone, and with the ML refinement.
        m0 = MAG_TRUE.invert(pts * B)
        crb = np.sqrt(np.diag(mag_crb(m0, MAG_TRUE, B, sigma)))
        e_alg, e_ml, t_alg, t_ml = [], [], 0.0, 0.0
        for _ in range(runs):
            m = m0 + rng.normal(0, sigma, m0.shape)
            t0 = time.perf_counter()
            c, A = ellipsoid_li_griffiths(m)
            Wa = sqrtm_spd(A) * B
            t_alg += time.perf_counter() - t0
            e_alg.append(
                ellipsoid_params(TriadCalibration.from_K(Wa, c)) - ellipsoid_params(MAG_TRUE)
            )
            t0 = time.perf_counter()
            cal = fit_mag(m, "ellipsoid", field_ut=B)
            t_ml += time.perf_counter() - t0
            e_ml.append(ellipsoid_params(cal) - ellipsoid_params(MAG_TRUE))
        for name, e, tt in (
            ("ellipsoid, Li–Griffiths only", e_alg, t_alg),
            ("ellipsoid + ML (fit_mag)", e_ml, t_ml),
        ):
            r = np.sqrt(np.mean(np.square(e), axis=0)) / crb
            rows.append(
                [
                    name,
                    cover,
                    f"{sigma:g}",
                    f"{r[:3].mean():.3f}",
                    f"{r[3:].mean():.3f} (W)",
                    f"{r.max():.3f}",
                    f"{1e3 * tt / runs:.1f}",
                ]
            )
    return rows


def bench_six(runs: int) -> list[str]:
    board = imu("course").only("offset", "scale", "cross_axis", "alignment", "noise")
    truth = true_calibration(board.acc)
    sigma = board.acc.noise_density * np.sqrt(100.0)
    z, t = [], 0.0
    for seed in range(runs):
        rec, tr = simulate(six_position(dwell=6.0, transition=3.0), board, rng=seed)
        t0 = time.perf_counter()
        cal = fit_accel(rec, method="six", gravity=tr.gravity)
        t += time.perf_counter() - t0
        n = np.array([cal.fit["face_samples"][f] for f in FACES], float)
        refs = np.array([FACE_VECTORS[f] * tr.gravity for f in FACES])
        std = np.sqrt(np.diag(six_position_covariance(truth.invert(refs), truth, sigma, n)))
        p = np.concatenate([cal.offset, cal.scale, cal.misalignment[~np.eye(3, dtype=bool)]])
        q = np.concatenate([truth.offset, truth.scale, truth.misalignment[~np.eye(3, dtype=bool)]])
        z.append((p - q) / std)
    ratio = np.sqrt(np.mean(np.square(z), axis=0))
    return [f"{ratio.mean():.3f}", f"{ratio.min():.3f}–{ratio.max():.3f}", f"{1e3 * t / runs:.0f}"]


def _poses(model, dirs, g, rng, dwell=8.0, move=2.0, rate=100.0):
    parts = []
    for k, d in enumerate(dirs):
        if k:
            s = 0.5 - 0.5 * np.cos(np.pi * np.linspace(0, 1, int(move * rate), endpoint=False))
            v = (1 - s)[:, None] * dirs[k - 1] + s[:, None] * d
            parts.append(v / np.linalg.norm(v, axis=1, keepdims=True))
        parts.append(np.repeat(d[None], int(dwell * rate), axis=0))
    f = np.vstack(parts) * g
    return Recording(
        np.arange(len(f)) / rate, acc=model.measure(f, 1 / rate, rng), meta={"sample_rate_hz": rate}
    )


def bench_free(runs: int, rng) -> list[list[str]]:
    model = imu("course").acc
    ut = upper_triangular(true_calibration(model))
    quiet = model.without("noise", "flicker", "random_walk", "quantization")
    lin = model.only("offset", "scale", "cross_axis", "alignment")
    f = _unit(2000, rng) * 9.81
    rows = []
    for n, dwell in ((12, 8.0), (12, 30.0), (18, 8.0), (24, 8.0), (24, 15.0)):
        errs = []
        for _ in range(runs):
            cal = fit_accel(
                _poses(model, _unit(n, rng), 9.81, rng, dwell=dwell), method="free", gravity=9.81
            )
            errs.append(
                np.linalg.norm(
                    cal.apply(quiet.measure(f, 0.01, 0)) - ut.apply(lin.measure(f, 0.01, 0)), axis=1
                ).max()
                / MG
            )
        rows.append([str(n), f"{dwell:g}", f"{np.mean(errs):.3f}", f"{np.max(errs):.3f}"])
    return rows


def bench_free_terms(runs: int, rng) -> list[list[str]]:
    """What limits the orientation-free fit: 24 poses of 15 s, one error group added at a time."""
    full = imu("course").acc
    lin = ("offset", "scale", "cross_axis", "alignment")
    f = _unit(2000, rng) * 9.81
    rows = []
    for label, extra in (
        ("white noise", ("noise",)),
        ("+ flicker, random walk", ("noise", "flicker", "random_walk")),
        ("+ non-linearity", ("noise", "nonlinearity")),
        ("+ 4 mg quantization", ("noise", "quantization")),
        ("all typical errors", None),
    ):
        model = full if extra is None else full.only(*lin, *extra)
        ut = upper_triangular(true_calibration(model))
        quiet = model.without("noise", "flicker", "random_walk", "quantization")
        errs = []
        for _ in range(runs):
            cal = fit_accel(
                _poses(model, _unit(24, rng), 9.81, rng, dwell=15.0), method="free", gravity=9.81
            )
            errs.append(
                np.linalg.norm(
                    cal.apply(quiet.measure(f, 0.01, 0))
                    - ut.apply(model.only(*lin).measure(f, 0.01, 0)),
                    axis=1,
                ).max()
                / MG
            )
        rows.append([label, f"{np.mean(errs):.3f}", f"{np.max(errs):.3f}"])
    return rows


def bench_tilt(runs: int, rng) -> list[list[str]]:
    truth = true_calibration(imu("course").acc.only("offset", "scale", "cross_axis", "alignment"))
    g = 9.81
    rows = []
    for tilt_deg in (0.1, 0.3, 0.5, 1.0):
        errs = []
        for _ in range(runs):
            faces = []
            for i, face in enumerate(FACES):
                rv = rng.normal(size=3)
                rv[i // 2] = 0
                faces.append(
                    to_matrix(from_rotvec(rv / np.linalg.norm(rv) * np.radians(tilt_deg))).T
                    @ FACE_VECTORS[face]
                    * g
                )
            cal = fit_six_position(truth.invert(np.array(faces)), gravity=g)
            u = _unit(2000, rng) * g
            errs.append(np.linalg.norm(cal.apply(truth.invert(u)) - u, axis=1).max() / MG)
        gt = g * np.radians(tilt_deg) / MG
        rows.append(
            [
                f"{tilt_deg:g}",
                f"{gt:.2f}",
                f"{np.mean(errs):.2f}",
                f"{np.max(errs):.2f}",
                f"{np.mean(errs) / gt:.2f}",
            ]
        )
    return rows


def bench_gyro(runs: int) -> list[list[str]]:
    board = imu("course").only(
        "offset", "scale", "cross_axis", "alignment", "noise", "quantization", "saturation"
    )
    truth = true_calibration(board.gyr)
    rows = []
    for label, motion, angle in (
        ("±90° at 60 °/s", turntable(angle_deg=90.0, rest=3.0), 90.0),
        ("±10 rev at 360 °/s", turntable(angle_deg=3600.0, rate_dps=360.0, rest=3.0), 3600.0),
    ):
        errs, t = [], 0.0
        for seed in range(runs):
            rec, _ = simulate(motion, board, rng=seed)
            t0 = time.perf_counter()
            cal = fit_gyro(rec, angle_deg=angle)
            t += time.perf_counter() - t0
            errs.append(cal.scale / truth.scale - 1)
        e = np.abs(errs)
        rows.append(
            [
                label,
                f"{1e6 * np.sqrt(np.mean(np.square(errs))):.0f}",
                f"{1e6 * e.max():.0f}",
                f"{1e3 * t / runs:.0f}",
            ]
        )
    return rows


def _table(header, rows) -> str:
    out = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    out += ["| " + " | ".join(r) + " |" for r in rows]
    return "\n".join(out)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=100)
    ap.add_argument("--out", type=Path, default=Path(__file__).with_name("calib.md"))
    args = ap.parse_args()
    rng = np.random.default_rng(2026)
    t0 = time.perf_counter()
    mag = bench_mag(args.runs, rng)
    six = bench_six(max(args.runs // 2, 10))
    free = bench_free(max(args.runs // 5, 5), rng)
    terms = bench_free_terms(max(args.runs // 10, 5), rng)
    tilt = bench_tilt(max(args.runs // 2, 10), rng)
    gyro = bench_gyro(max(args.runs // 5, 5))
    total = time.perf_counter() - t0
    cpu = platform.processor() or platform.machine()
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    text = f"""# Calibration benchmarks

`python benchmarks/bench_calib.py --runs {args.runs}` — {total:.0f} s on {cpu}, {os.cpu_count()} cores
(shared), Python {platform.python_version()}, numpy {np.__version__}, {platform.system()}.

## Magnetometer: parameter RMSE / Cramér–Rao bound

1000 samples uniform over the whole sphere ("full") or over the part with m_z > −0.2·|m| ("cap",
60 % of it), |B| = 50 µT, hard iron (10, −5, 20) µT, soft iron with up to
5 % axis differences and 3 % cross terms (det 1); isotropic white noise σ; {args.runs} runs each.
Columns: mean ratio over the offset components, mean ratio over the other parameters (R, or the 6
entries of the symmetric W), the worst single parameter, and the mean time per fit. 1.00 = at the bound.

{_table(["method", "coverage", "σ, µT", "offset RMSE/CRB", "shape RMSE/CRB", "worst", "ms per fit"], mag)}

## Accelerometer

Six-position fit on the simulator (course board: offset, scale, cross-axis, alignment, white noise;
six faces 6 s each at 100 Hz): RMSE over seeds divided by the derived first-order σ
(`six_position_covariance`): mean over the 12 parameters {six[0]} (range {six[1]}), {six[2]} ms per fit
(static detection included, five detector thresholds tried).

Orientation-free fit from arbitrary (random) still poses, every typical error of the ADXL344 model on:
noise, flicker, random walk, 4 mg quantization, non-linearity); error = worst of 2000 directions,
|ã − f| after aligning the frames:

{_table(["poses", "s per pose", "mean worst-direction error, mg", "max over runs, mg"], free)}

What limits it (24 poses of 15 s; the linear errors always on, plus):

{_table(["errors on", "mean worst-direction error, mg", "max, mg"], terms)}

Six-position fit when each face is tilted off level by a fixed angle in a random direction
(noise-free, so the tilt is the only error): worst-direction error, and its ratio to g·tilt.

{_table(["tilt, °", "g·tilt, mg", "mean worst error, mg", "max, mg", "mean / (g·tilt)"], tilt)}

## Gyroscope: relative scale error from known-angle turns

Simulator turntable, course board (I3G4250D model: offset, scale, cross-axis, alignment, white noise
{np.degrees(imu("course").gyr.noise_density[0]):.3f} °/s/√Hz, quantization), both directions about
each axis; the derived 1σ is N·√T/(θ·√n) per axis.

{_table(["turns", "RMS error, ppm", "max, ppm", "ms per fit"], gyro)}
"""
    args.out.write_text(text, encoding="utf-8")
    print(text)


if __name__ == "__main__":
    main()
