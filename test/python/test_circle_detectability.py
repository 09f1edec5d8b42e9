# SPDX-License-Identifier: BSD-3-Clause
"""scripts/circle-detectability.py against what it claims: the line misfit of collinear readings
is zero, the power is the chi-square's tail at the level (Monte Carlo), the misfit is the
non-centrality of the line statistic on noisy readings (fixed seed), and on a simulated scene
its bound lies below the attainable r; bad input names the file."""
import importlib.util
import math
import os
import subprocess
import tempfile

import numpy as np

SRC = os.environ.get("SCANFEAT_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
BIN = os.environ.get("SCANFEAT_BIN", os.path.join(SRC, "build", "scanfeat"))
SCRIPT = os.path.join(SRC, "scripts", "circle-detectability.py")

spec = importlib.util.spec_from_file_location("circle_detectability", SCRIPT)
cd = importlib.util.module_from_spec(spec)
spec.loader.exec_module(cd)


def arc(n, rng_=None, sigma=0.0):
    """Ranges of a post of 0.25 m at 5 m straight ahead over its n middle beams (0.5 deg apart)."""
    phi = (np.arange(n) - (n - 1) / 2) * math.radians(0.5)
    r = cd.circle_range(phi, 5.0, 0.0, 0.25)
    if sigma:
        r = r + rng_.normal(0.0, sigma, n)
    return r, phi


def test_collinear_readings_have_no_misfit():
    phi = np.linspace(-0.4, 0.3, 12)
    r = 3.0 / np.cos(phi - 0.3)
    assert cd.line_misfit(r, phi, 0.02) < 1e-6


def test_power_is_the_tail_of_the_non_central_chi_square():
    assert abs(cd.power(0.0, 3.841) - 0.05) < 1e-3
    assert abs(cd.power(0.0, 6.635) - 0.01) < 1e-3
    z = np.random.default_rng(3).standard_normal(400000)
    for lam, t in ((5.0, 3.841), (12.0, 6.635)):
        mc = np.mean((z + math.sqrt(lam)) ** 2 > t)
        assert abs(cd.power(lam, t) - mc) < 0.005


def test_misfit_is_the_non_centrality_of_the_line_statistic():
    # On noisy readings the best line's statistic is chi-square with n - 2 dof and non-centrality
    # the noise-free misfit: its mean is lambda + n - 2, its variance 2 (n - 2 + 2 lambda).
    n, sigma = 9, 0.02
    r, phi = arc(n)
    lam = cd.line_misfit(r, phi, sigma)
    assert 10 < lam < 60  # a post this close and this far is neither flat nor obvious
    g = np.random.default_rng(11)
    draws = [cd.line_misfit(*arc(n, g, sigma), sigma) for _ in range(400)]
    se = math.sqrt(2 * (n - 2 + 2 * lam) / len(draws))
    assert abs(np.mean(draws) - (lam + n - 2)) < 4 * se


def test_bound_lies_below_the_attainable_r_on_a_simulated_scene():
    with tempfile.TemporaryDirectory() as d:
        sim = os.path.join(d, "sim")
        subprocess.run([BIN, "simulate", "--scene", "laboratory", "--seed", "1", "--scans", "10",
                        "--sigma-range", "0.02", "-o", sim], check=True, capture_output=True)
        out = subprocess.run(["/usr/bin/python3", SCRIPT, sim, "0.02"], check=True,
                             capture_output=True, text=True).stdout
    lines = out.splitlines()
    attainable = float(lines[1].split()[-1])
    rows = [l.split("|") for l in lines if l.startswith("| ") and "%" in l]
    assert len(rows) == 3
    told = [float(r[3]) for r in rows]
    bound = [float(r[4]) for r in rows]
    # Stricter levels tell fewer circles from a line, and no bound exceeds what estimation allows.
    assert told[0] >= told[1] >= told[2] > 0.5
    assert all(b <= attainable + 1e-9 for b in bound)


def test_bad_input_names_the_file_and_fails():
    with tempfile.TemporaryDirectory() as d:
        with open(os.path.join(d, "ground_truth.jsonl"), "w") as f:
            f.write('{"scan": 0}\n')
        for args in ([os.path.join(d, "missing"), "0.02"], [d, "0.02"], [d, "-1"]):
            p = subprocess.run(["/usr/bin/python3", SCRIPT] + args, capture_output=True, text=True)
            assert p.returncode == 1 and p.stdout == ""
            assert p.stderr.startswith("circle-detectability: ")
        p = subprocess.run(["/usr/bin/python3", SCRIPT, d, "0.02"], capture_output=True, text=True)
        assert "ground_truth.jsonl:1" in p.stderr
        # A scan the ground truth names that is no PCD: the reader's message, naming the file.
        sim = os.path.join(d, "sim")
        subprocess.run([BIN, "simulate", "--scene", "circle", "--scans", "1", "-o", sim],
                       check=True, capture_output=True)
        with open(os.path.join(sim, "scan_0000.pcd"), "w") as f:
            f.write("junk\n")
        p = subprocess.run(["/usr/bin/python3", SCRIPT, sim, "0.01"], capture_output=True,
                           text=True)
        assert p.returncode == 1 and "scan_0000.pcd: not a PCD file" in p.stderr
