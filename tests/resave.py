"""Re-saved copies of one recording, as other tools and spreadsheets write them (test helper).

``write_dialects(rec, folder)`` writes 15 files and returns {name: path}. Each holds the same
acc (and gyr) samples, in the units and dialect its name says; values keep 9 significant
digits (float32-exact, finer than any sensor), so a reader that understands the dialect gets
the same calibration to ~1e-8. What each imitates:

- Excel/LibreOffice in a Russian locale: ';' and decimal commas, cp1251 or UTF-8 with a BOM,
  CRLF, Russian headers ('Время, с', 'Ускорение X, м/с²'), quoted comment lines split into cells;
- a units row under the header; extra columns (text, quoted text with commas, a counter);
- tabs (phyphox's "Tab, decimal comma"); the x-io NGIMU/x-IMU3 header with a host's repeated
  and swapped time stamps; unit-suffixed names (BROAD, VQF); ms and mg; gzip.
"""

from __future__ import annotations

import gzip
import json

import numpy as np

from imukit.units import DEG, G0

XIO = [
    "Time (s)",
    *(f"Gyroscope {a} (deg/s)" for a in "XYZ"),
    *(f"Accelerometer {a} (g)" for a in "XYZ"),
]
RU = [
    "Время, с",
    *(f"Ускорение {a}, м/с²" for a in "XYZ"),
    *(f"Угловая скорость {a}, °/с" for a in "XYZ"),
]


def _fmt(x: float, comma: bool = False) -> str:
    s = f"{x:.9g}"
    return s.replace(".", ",") if comma else s


def _rows(cols, sep=",", comma=False, quote=False):
    out = []
    for row in zip(*cols, strict=True):
        cells = [_fmt(v, comma) if isinstance(v, float) else str(v) for v in row]
        if quote:
            cells = [f'"{c}"' for c in cells]
        out.append(sep.join(cells))
    return out


def host_stamps(t: np.ndarray, every: int = 37) -> np.ndarray:
    """Stamps as a host writes them on receipt: every ``every``-th repeats the one before,
    and every 3·``every``-th pair is swapped (out of order)."""
    s = np.array(t, float)
    s[every::every] = s[every - 1 :: every][: len(s[every::every])]
    k = np.arange(3 * every + 5, len(s) - 1, 3 * every)
    s[k], s[k + 1] = s[k + 1].copy(), s[k].copy()
    return s


def write_dialects(rec, folder) -> dict:
    """Write the 15 copies of ``rec`` (needs t, acc, gyr) into ``folder``; {name: path}."""
    t = [float(v) for v in rec.t]
    a = [[float(v) for v in rec.acc[:, k]] for k in range(3)]
    ag = [[float(v) / G0 for v in rec.acc[:, k]] for k in range(3)]
    w = [[float(v) for v in rec.gyr[:, k]] for k in range(3)]
    wd = [[float(v) / DEG for v in rec.gyr[:, k]] for k in range(3)]
    n = len(t)
    meta = json.dumps({"source": "sim", "sample_rate_hz": rec.sample_rate})
    files: dict[str, tuple[str, list[str], str, str]] = {}

    def add(name, header_lines, rows, encoding="utf-8", eol="\n"):
        files[name] = (name, header_lines + rows, encoding, eol)

    imukit_names = ["t", "acc_x", "acc_y", "acc_z", "gyr_x", "gyr_y", "gyr_z"]
    add(
        "01_imukit.csv",
        ["# imukit-recording 1", f"# {meta}", ",".join(imukit_names)],
        _rows([t, *a, *w]),
    )
    add(
        "02_suffix_si.csv",
        ["t_s,acc_x_m_s2,acc_y_m_s2,acc_z_m_s2,gyr_x_rad_s,gyr_y_rad_s,gyr_z_rad_s"],
        _rows([t, *a, *w]),
    )
    add(
        "03_suffix_g_dps.csv",
        ["t_s,acc_x_g,acc_y_g,acc_z_g,gyr_x_dps,gyr_y_dps,gyr_z_dps"],
        _rows([t, *ag, *wd]),
    )
    add(
        "04_xio_repeated_stamps.csv",
        [",".join(XIO)],
        _rows([[float(v) for v in host_stamps(np.array(t))], *wd, *ag]),
    )
    add(
        "05_excel_ru_cp1251.csv",
        [";".join(RU).replace("²", "^2")],  # cp1251 has no ²
        _rows([t, *a, *wd], sep=";", comma=True),
        encoding="cp1251",
        eol="\r\n",
    )
    # LibreOffice opened the imukit CSV (comma), split the comment lines at commas into
    # cells, and saved with ';', decimal commas and a BOM in a Russian locale.
    split_meta = ";".join('"' + c.replace('"', '""') + '"' for c in f"# {meta}".split(","))
    add(
        "06_libreoffice_ru_bom.csv",
        [
            '"# imukit-recording 1";;;;;;',
            split_meta + ";" * (7 - len(meta.split(","))),
            ";".join(imukit_names),
        ],
        _rows([t, *a, *w], sep=";", comma=True),
        encoding="utf-8-sig",
        eol="\r\n",
    )
    add(
        "07_tab_units_row.tsv",
        ["\t".join(imukit_names), "\t".join(["s"] + ["m/s^2"] * 3 + ["rad/s"] * 3)],
        _rows([t, *a, *w], sep="\t"),
    )
    add(
        "08_tab_decimal_comma.txt",
        [
            "\t".join(
                [
                    "Time (s)",
                    *(f"Acceleration {x} (m/s^2)" for x in "xyz"),
                    *(f"Gyroscope {x} (rad/s)" for x in "xyz"),
                ]
            )
        ],
        _rows([t, *a, *w], sep="\t", comma=True),
    )
    add(
        "09_units_row_g_dps.csv",
        [",".join(imukit_names), ",".join(["(s)"] + ["(g)"] * 3 + ["(deg/s)"] * 3)],
        _rows([t, *ag, *wd]),
    )
    notes = [f'"pose {i // 500}, ok"' for i in range(n)]
    add(
        "10_extra_columns_text.csv",
        ["sample,t_s,acc_x_g,acc_y_g,acc_z_g,label,gyr_x_dps,gyr_y_dps,gyr_z_dps,operator"],
        [
            f"{i},{r.split(',', 4)[0]},{','.join(r.split(',')[1:4])},{notes[i]},{','.join(r.split(',')[4:])},Иван"
            for i, r in enumerate(_rows([t, *ag, *wd]))
        ],
    )
    add(
        "11_comma_quoted_decimal_comma.csv",
        [
            '"t [s]","acc_x [m/s^2]","acc_y [m/s^2]","acc_z [m/s^2]","gyr_x [rad/s]","gyr_y [rad/s]","gyr_z [rad/s]"'
        ],
        _rows([t, *a, *w], sep=",", comma=True, quote=True),
    )
    add(
        "12_bom_crlf_brackets.csv",
        [
            "t [s],gyr_x [deg/s],gyr_y [deg/s],gyr_z [deg/s],acc_x [m/s^2],acc_y [m/s^2],acc_z [m/s^2]"
        ],
        _rows([t, *wd, *a]),
        encoding="utf-8-sig",
        eol="\r\n",
    )
    add(
        "13_ms_mg_comments.csv",
        [
            '"# exported by logger v2, board #3";;;;;;',
            '"# operator: test";;;;;;',
            "t_ms;gyr_x_dps;gyr_y_dps;gyr_z_dps;acc_x_mg;acc_y_mg;acc_z_mg",
        ],
        _rows([[v * 1000 for v in t], *wd, *[[v * 1000 for v in c] for c in ag]], sep=";"),
    )
    add(
        "14_semicolon_gzip.csv.gz",
        ["t_s;acc_x_m_s2;acc_y_m_s2;acc_z_m_s2;gyr_x_rad_s;gyr_y_rad_s;gyr_z_rad_s"],
        _rows([t, *a, *w], sep=";", comma=True),
    )
    add(
        "15_ru_units_row_cp1251.csv",
        [
            "Время;Ускорение X;Ускорение Y;Ускорение Z;Угловая скорость X;Угловая скорость Y;Угловая скорость Z;Температура, °C;Примечание",
            "с;м/с2;м/с2;м/с2;рад/с;рад/с;рад/с;;",
        ],
        [r + ";24,5;покой" for r in _rows([t, *a, *w], sep=";", comma=True)],
        encoding="cp1251",
        eol="\r\n",
    )
    out = {}
    for name, lines, encoding, eol in files.values():
        data = (eol.join(lines) + eol).encode(encoding)
        path = folder / name
        path.write_bytes(gzip.compress(data) if name.endswith(".gz") else data)
        out[name] = path
    return out
