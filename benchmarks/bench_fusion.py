"""Fusion benchmark: speed (one stream, pure Python; 1000 streams, batch) and BROAD accuracy.

    python benchmarks/bench_fusion.py            # print the tables
    python benchmarks/bench_fusion.py --write    # also write benchmarks/fusion.md (+ trial-32 figure)
    python benchmarks/bench_fusion.py --batch-only --write   # re-time run_batch, replace that section

Speed is the best of several runs (five; seven for the batch) in CPU time (process_time). The ``ahrs`` package (pip install ahrs) is timed beside ours
when it is installed; it is not an imukit dependency. Accuracy needs ../shared/realdata/broad
(or $IMUKIT_REALDATA); BROAD's own metric (imukit.fusion.evaluate).
"""

from __future__ import annotations

import argparse
import json
import math
import os
import platform
import sys
from pathlib import Path

import numpy as np
from common import best_cpu, cpu_name, load_average

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent / "tests"))

FILTERS = ("tilt", "gyro", "complementary", "mahony", "madgwick")
TRIALS = {
    "02_undisturbed_slow_rotation_B": "02 slow",
    "07_undisturbed_fast_rotation_B": "07 fast",
    "32_disturbed_attached_magnet_1cm": "32 magnet",
}


def machine() -> str:
    return (
        f"{cpu_name()}, {os.cpu_count()} cores (load average {load_average():.1f} while timing: other jobs shared the machine, "
        "so repeated runs differ by up to ±30 %), "
        f"Python {platform.python_version()}, numpy {np.__version__}, {platform.system()} {platform.release()}"
    )


def best_of(fn, repeat=5) -> float:
    return best_cpu(fn, repeat)


def sim_recording(seconds=120.0):
    from imukit.sensors.presets import imu
    from imukit.sim import simulate
    from imukit.sim.motions import tumble

    rec, _ = simulate(tumble(seconds), imu("course").only("noise"), rate_hz=100.0, rng=1)
    return rec


def speed_single(rec) -> list[tuple[str, float, float | None]]:
    """(filter, imukit samples/s, ahrs samples/s or None) on one stream with gyr, acc, mag."""
    from imukit.fusion import run

    try:
        import ahrs.filters as af
    except ImportError:
        af = None
    n = len(rec)
    rows = []
    ahrs_runs = {}
    if af is not None:
        g, a, m = rec.gyr, rec.acc, rec.mag
        ahrs_runs = {
            "complementary": lambda: af.Complementary(gyr=g, acc=a, mag=m, frequency=100.0),
            "mahony": lambda: af.Mahony(gyr=g, acc=a, mag=m, frequency=100.0),
            "madgwick": lambda: af.Madgwick(gyr=g, acc=a, mag=m, frequency=100.0),
            "tilt": lambda: af.Tilt(acc=a, mag=m),
        }
    for name in FILTERS:
        ours = n / best_of(lambda name=name: run(rec, name))
        theirs = n / best_of(ahrs_runs[name]) if name in ahrs_runs else None
        rows.append((name, ours, theirs))
    from imukit.fusion import orientation_from_acc_mag

    vec = n / best_of(lambda: orientation_from_acc_mag(rec.acc, rec.mag))
    rows.append(("tilt, vectorized (`orientation_from_acc_mag`)", vec, rows[0][2]))
    return rows


def speed_update(rec, name="madgwick") -> float:
    """Samples/s through the public per-sample ``update()`` (numpy rows in, numpy q out)."""
    from imukit.fusion import make_filter

    g, a, m = rec.gyr, rec.acc, rec.mag
    n = min(len(rec), 5000)

    def go():
        f = make_filter(name)
        for i in range(n):
            f.update(g[i], a[i], m[i], dt=0.01)

    return n / best_of(go)


BATCH_FILTERS = ("tilt", "gyro", "complementary", "mahony", "madgwick")


def speed_batch(rec, streams=1000, steps=1000, repeat=7) -> list[tuple[str, float, float]]:
    """(filter, 9-axis sample-updates/s, 6-axis sample-updates/s) over ``streams`` streams.

    Each stream is the recording plus its own white noise (the sensor's level), so the
    streams differ as in a Monte-Carlo run. Best of ``repeat`` in CPU time, the whole
    run_batch call (validation, start, output) included.
    """
    from imukit.fusion import run_batch

    rng = np.random.default_rng(7)
    steps = min(steps, len(rec))

    def streams_of(x, sigma):
        x = np.repeat(x[None, :steps], streams, 0)
        return x + rng.normal(0.0, sigma, x.shape)

    g = streams_of(rec.gyr, 0.003)
    a = streams_of(rec.acc, 0.02)
    m = streams_of(rec.mag, 0.3)
    rows = []
    for name in BATCH_FILTERS:
        n = streams * steps
        marg = n / best_of(lambda name=name: run_batch(g, a, m, 0.01, name), repeat)
        imu = n / best_of(lambda name=name: run_batch(g, a, None, 0.01, name), repeat)
        rows.append((name, marg, imu))
    return rows


def broad_table(folder: Path):
    from imukit.fusion.evaluate import broad_errors, load_broad_trial
    from imukit.fusion.run import run

    trials = {k: load_broad_trial(folder / f"{k}.csv.gz") for k in TRIALS}
    res = {}
    outputs = {}
    for name in FILTERS:
        for k, tr in trials.items():
            o = run(tr.rec, name)
            res[name, k] = broad_errors(o.q, tr.q_ref, tr.movement)
            if k.startswith("32") and name == "madgwick":
                outputs["on"] = o
    off = {}
    for name in ("complementary", "mahony", "madgwick"):
        tr = trials["32_disturbed_attached_magnet_1cm"]
        o = run(tr.rec, name, mag_rejection_norm=math.inf, mag_rejection_dip_deg=math.inf)
        off[name] = broad_errors(o.q, tr.q_ref, tr.movement)
        if name == "madgwick":
            outputs["off"] = o
    six = {}
    for name in ("gyro", "complementary", "mahony", "madgwick"):
        for k, tr in trials.items():
            o = run(tr.rec, name, use_mag=False)
            six[name, k] = broad_errors(o.q, tr.q_ref, tr.movement)["inclination_rmse_deg"]
    return trials, res, off, six, outputs


def trial32_figure(trial, outputs, path: Path):
    from imukit.fusion.base import Flag
    from imukit.fusion.evaluate import error_angles
    from imukit.plots.common import pyplot

    plt = pyplot(headless=True)
    fig, ax = plt.subplots(figsize=(9, 4))
    t = trial.rec.t
    for key, label in (
        ("off", "Madgwick, no magnetic rejection"),
        ("on", "Madgwick, rejection on (default)"),
    ):
        _, head, _ = error_angles(outputs[key].q, trial.q_ref)
        ax.plot(t, np.degrees(head), lw=0.8, label=label)
    rej = (outputs["on"].flags & int(Flag.MAG_REJECTED)) != 0
    ax.fill_between(
        t,
        0,
        1,
        where=rej,
        transform=ax.get_xaxis_transform(),
        color="tab:red",
        alpha=0.12,
        lw=0,
        label="magnetometer rejected",
    )
    mv = trial.movement
    ax.fill_between(
        t,
        0,
        0.03,
        where=mv,
        transform=ax.get_xaxis_transform(),
        color="k",
        alpha=0.3,
        lw=0,
        label="movement phase (scored)",
    )
    ax.set_xlabel("time, s")
    ax.set_ylabel("heading error, °")
    ax.set_title("BROAD trial 32: a magnet attached 1 cm from the IMU (about 38-95 s)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="upper right")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


BATCH_HEADING = "## Speed, 1000 streams at once (`run_batch`, numpy over streams)"


def render_batch(batch) -> list[str]:
    """The batch section: the 1000-stream table, the 10 000-stream line."""
    lines = [BATCH_HEADING, ""]
    lines += [
        "`run_batch(gyr, acc, mag, 0.01, name)` over (1000, 1000, 3) arrays: the tumble's first 10 s, each",
        "stream with its own white noise added; the whole call (checks, start, output) in CPU time, best of",
        "seven. numpy only, float64; batch equals `run` stream by stream to ~1e-14 (tests/test_fusion_batch.py).",
        "",
        "| filter | 9-axis sample-updates/s | 6-axis sample-updates/s |",
        "|---|---:|---:|",
    ]
    for name, marg, imu in batch[0]:
        lines.append(f"| {name} | {marg / 1e6:.2f} M | {imu / 1e6:.2f} M |")
    big = ", ".join(
        f"{name} {marg / 1e6:.2f} M / {imu / 1e6:.2f} M" for name, marg, imu in batch[1]
    )
    lines += [
        "",
        f"With 10 000 streams (60 steps; 9-axis / 6-axis): {big} sample-updates/s.",
        "",
        "How (imukit/fusion/batch.py): what does not depend on the orientation (norms, unit vectors,",
        "acc/mag rejections, the rest detector and its gyro bias, the gyro increments, the acc/mag",
        "orientation where the field is accepted) is computed for blocks of 8 steps at once; each step",
        "is then only the filter's algebra, on one contiguous row of 1000 numbers per quaternion",
        "component, into preallocated buffers. numpy runs broadcast or strided operands through its",
        "buffered path two to three times slower per element, so the per-step code avoids both; inputs",
        "and output are transposed block by block, each stream's rows copied whole (a direct transposed",
        "copy misses the TLB on every element).",
    ]
    return lines


def splice_batch(text: str, mach: str, batch) -> str:
    """``text`` (fusion.md) with the machine line and the batch section replaced."""
    lines = text.splitlines()
    lines = [f"Machine: {mach}." if ln.startswith("Machine: ") else ln for ln in lines]
    start = lines.index(BATCH_HEADING)
    end = next((i for i in range(start + 1, len(lines)) if lines[i].startswith("## ")), len(lines))
    return "\n".join(lines[:start] + render_batch(batch) + [""] + lines[end:]) + "\n"


def render(mach, single, upd, batch, broad, published) -> str:
    lines = [
        "# Fusion benchmarks",
        "",
        "Written by `python benchmarks/bench_fusion.py --write`.",
        "",
        f"Machine: {mach}.",
        "",
    ]
    lines += ["## Speed, one stream (pure Python, gyr + acc + mag)", ""]
    lines += [
        "`run(rec, name)` over a 120 s, 100 Hz simulated tumble; `ahrs` 0.4 for comparison (its filters take the whole arrays too).",
        "",
    ]
    lines += ["| filter | imukit samples/s | ahrs samples/s | ratio |", "|---|---:|---:|---:|"]
    for name, ours, theirs in single:
        t = f"{theirs:,.0f}" if theirs else "—"
        r = f"{ours / theirs:.1f}×" if theirs else "—"
        lines.append(f"| {name} | {ours:,.0f} | {t} | {r} |")
    lines += [
        "",
        f"Through the public per-sample `Madgwick.update(gyr, acc, mag, dt)` (numpy rows in, a numpy quaternion out): {upd:,.0f} samples/s.",
        "",
    ]
    lines += render_batch(batch)
    if broad is not None:
        trials, res, off, six, _ = broad
        lines += ["", "## Accuracy on BROAD (real motion with optical ground truth)", ""]
        lines += [
            "Three trials of BROAD (Laidig et al., Data 2021, CC-BY-4.0), scored as BROAD's `example_code` does: start",
            "from the first acc/mag sample, error quaternion q_imu ⊗ q_opt* in the earth frame, RMSE over the",
            "movement phase only; no heading offset is removed (BROAD's reference is already ENU). One set of",
            "settings, the defaults, for every trial. Total / heading / inclination RMSE in degrees.",
            "",
            "| filter | " + " | ".join(TRIALS.values()) + " | mean total |",
            "|---|" + "---:|" * (len(TRIALS) + 1),
        ]
        for name in FILTERS:
            cells = []
            for k in TRIALS:
                r = res[name, k]
                cells.append(
                    f"**{r['total_rmse_deg']:.2f}** / {r['heading_rmse_deg']:.2f} / {r['inclination_rmse_deg']:.2f}"
                )
            mean = np.mean([res[name, k]["total_rmse_deg"] for k in TRIALS])
            lines.append(f"| {name} | " + " | ".join(cells) + f" | **{mean:.2f}** |")
        best = [published[f"trial_{k}"]["best_total_rmse_deg"] for k in TRIALS]
        at01 = [published[f"trial_{k}"]["at_beta_0.1"]["total_rmse_deg"] for k in TRIALS]
        grid = np.mean([published[f"trial_{k}"]["total_rmse_deg"] for k in TRIALS], axis=0)
        lines.append(
            "| BROAD's Madgwick, best β per trial | "
            + " | ".join(f"{b:.2f}" for b in best)
            + f" | {np.mean(best):.2f} |"
        )
        lines.append(
            "| BROAD's Madgwick, β = 0.1 | "
            + " | ".join(f"{b:.2f}" for b in at01)
            + f" | {np.mean(at01):.2f} |"
        )
        lines.append(
            f"| BROAD's Madgwick, one β for all three (best: {grid.min():.2f} mean) | — | — | — | {grid.min():.2f} |"
        )
        lines += [
            "",
            "tilt (acc + mag per sample, no gyro) and gyro (integration from the first sample, no correction) are",
            "the two halves the filters fuse, shown as baselines; they are not expected to beat anything.",
            "",
            "### Trial 32: the attached magnet",
            "",
            "Heading / total RMSE with the magnetic-disturbance rejection (field norm within 10 % and dip within 10°",
            "of the values learned in the first second) against the same filter with it switched off:",
            "",
            "| filter | rejection on: total / heading | off: total / heading |",
            "|---|---:|---:|",
        ]
        k32 = "32_disturbed_attached_magnet_1cm"
        for name in ("complementary", "mahony", "madgwick"):
            a, b = res[name, k32], off[name]
            lines.append(
                f"| {name} | {a['total_rmse_deg']:.2f} / {a['heading_rmse_deg']:.2f} | {b['total_rmse_deg']:.2f} / {b['heading_rmse_deg']:.2f} |"
            )
        lines += ["", "![heading error on trial 32](fusion_trial32.png)", ""]
        lines += [
            "### 6-axis (no magnetometer): inclination RMSE only (heading is unobservable)",
            "",
        ]
        lines += [
            "| filter | " + " | ".join(TRIALS.values()) + " |",
            "|---|" + "---:|" * len(TRIALS),
        ]
        for name in ("gyro", "complementary", "mahony", "madgwick"):
            lines.append(f"| {name} | " + " | ".join(f"{six[name, k]:.2f}" for k in TRIALS) + " |")
    lines += [
        "",
        "Default settings (what the table used): Madgwick β = 0.03 rad/s; Mahony kp = 0.5, ki = 0.001;",
        "complementary gain 0.15 /s with acc rejection 3 %; acc rejection 25 % of g for the others; field",
        "norm ±10 %, dip ±10°; at-rest gyro bias (2 °/s, 0.25 m/s² for 1.5 s; τ = 2 s); 1 s initialisation at 10× gain.",
        "They were chosen on these three trials, so the numbers are in-sample.",
        "",
    ]
    return "\n".join(lines)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument(
        "--write", action="store_true", help="write benchmarks/fusion.md and fusion_trial32.png"
    )
    ap.add_argument("--no-broad", action="store_true", help="skip the BROAD accuracy tables")
    ap.add_argument(
        "--batch-only",
        action="store_true",
        help="time only run_batch; with --write, replace only the batch section and the machine line",
    )
    args = ap.parse_args()
    from conftest import realdata_dir

    rec = sim_recording()
    mach = machine()
    if args.batch_only:
        batch = (speed_batch(rec), speed_batch(rec, streams=10_000, steps=60, repeat=3))
        mach = machine()  # the load average while timing
        print("\n".join(render_batch(batch)))
        if args.write:
            md = HERE / "fusion.md"
            md.write_text(
                splice_batch(md.read_text(encoding="utf-8"), mach, batch), encoding="utf-8"
            )
        return
    single = speed_single(rec)
    upd = speed_update(rec)
    batch = (speed_batch(rec), speed_batch(rec, streams=10_000, steps=60, repeat=3))
    broad = published = None
    rd = realdata_dir()
    if rd is not None and not args.no_broad:
        broad = broad_table(rd / "broad")
        published = json.loads((rd / "vectors" / "broad_madgwick_rmse.json").read_text())["trials"]
    text = render(mach, single, upd, batch, broad, published)
    print(text)
    if args.write:
        (HERE / "fusion.md").write_text(text, encoding="utf-8")
        if broad is not None:
            trials, _, _, _, outputs = broad
            trial32_figure(
                trials["32_disturbed_attached_magnet_1cm"], outputs, HERE / "fusion_trial32.png"
            )


if __name__ == "__main__":
    main()
