# SPDX-License-Identifier: BSD-3-Clause
"""The Python module against ground truth and against the command: exact recovery on noise-free
scans, calibrated covariances (NEES) on noisy ones with fixed seeds, the JSON of to_dict equal
to `scanfeat extract --no-timing`, the readers, errors and threads."""
import json
import os
import subprocess
import threading

import numpy as np
import pytest

import scanfeat

SRC = os.environ.get("SCANFEAT_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
BIN = os.environ.get("SCANFEAT_BIN", os.path.join(SRC, "build", "scanfeat"))
WRITE_BAG = os.environ.get("SCANFEAT_WRITE_BAG")
LOG = os.path.join(SRC, "data", "carmen", "intel-corrected-excerpt.log")


def wall_ranges(theta, d, n, phi0, phi1, sigma=0.0, rng=None):
    phi = np.linspace(phi0, phi1, n)
    r = d / np.cos(phi - theta)
    if sigma:
        r = r + rng.normal(0.0, sigma, n)
    return r, phi0, (phi1 - phi0) / (n - 1)


def test_exact_line_and_corner_on_noise_free_walls():
    # Two walls meeting at (2, 2): x = 2 (theta 0) and y = 2 (theta 90 deg), 361 beams over 180 deg.
    n = 361
    phi = np.linspace(-np.pi / 2, np.pi / 2, n)
    with np.errstate(divide="ignore"):
        rx, ry = 2.0 / np.cos(phi), 2.0 / np.sin(phi)
    r = np.where((rx > 0) & ((ry <= 0) | (rx < ry)), rx, ry)
    r[(phi > 1.2)] = np.nan  # keep the far end of the y wall in range
    lm = scanfeat.Extractor().extract(r, -np.pi / 2, np.pi / (n - 1))
    assert len(lm.lines.theta) == 2
    order = np.argsort(lm.lines.theta)
    np.testing.assert_allclose(lm.lines.theta[order], [0.0, np.pi / 2], atol=1e-9)
    np.testing.assert_allclose(lm.lines.d[order], [2.0, 2.0], atol=1e-9)
    assert lm.lines.cov.shape == (2, 2, 2)
    real = lm.corners.type == "real"
    assert real.sum() == 1
    np.testing.assert_allclose([lm.corners.x[real][0], lm.corners.y[real][0]], [2.0, 2.0], atol=1e-6)


def test_line_covariance_is_calibrated():
    # 400 noisy walls (sigma 1 cm, fixed seed): the normalised estimation error squared of
    # (theta, d) averages 2 (its degrees of freedom) within the Monte Carlo spread.
    rng = np.random.default_rng(7)
    fit = scanfeat.fit_line
    nees = []
    for _ in range(400):
        r, a0, inc = wall_ranges(0.3, 3.0, 60, -0.4, 0.9, 0.01, rng)
        phi = a0 + inc * np.arange(len(r))
        f = fit(np.c_[r * np.cos(phi), r * np.sin(phi)], "tls", {"noise": {"sigma_range": 0.01}})
        e = np.array([f.theta - 0.3, f.d - 3.0])
        nees.append(e @ np.linalg.solve(f.cov, e))
    assert abs(np.mean(nees) - 2.0) < 0.3  # 3 standard errors of the mean (sqrt(4 / 400) = 0.1)


def test_circle_fitters_on_an_arc():
    t = np.linspace(-1.0, 1.0, 40)
    xy = np.c_[3.0 + 0.4 * np.cos(np.pi + t), 1.0 + 0.4 * np.sin(np.pi + t)]
    for method in scanfeat.kinds()["circle_fitters"]:
        c = scanfeat.fit_circle(xy, method)
        assert c.cov.shape == (3, 3) and np.all(np.isfinite(c.cov)), method
        if method in ("lm", "gander-algebraic", "gander-geometric"):  # the others are approximate
            np.testing.assert_allclose([c.xc, c.yc, c.rho], [3.0, 1.0, 0.4], atol=1e-6,
                                       err_msg=method)


def test_segmenters_by_name_split_two_walls_at_different_depths():
    r = np.r_[np.full(100, 2.0), np.full(100, 4.0)]
    for method in scanfeat.kinds()["segmenters"]:
        seg = scanfeat.segment(r, -0.5, 0.005, method=method)
        assert seg.tolist() == [[0, 99], [100, 199]], method


SHARED = os.path.join(SRC, "..", "shared", "data")
DATA_FILES = sorted(
    [os.path.join(SRC, "data", d, f) for d in ("laboratory", "corridor", "real", "carmen")
     for f in os.listdir(os.path.join(SRC, "data", d)) if f.endswith((".pcd", ".log"))] +
    ([os.path.join(SHARED, d, f) for d in ("carmen", "rosbag")
      for f in os.listdir(os.path.join(SHARED, d))] if os.path.isdir(SHARED) else []))
# The option sets of scripts/output-digest.sh: CLI options and the same as parameters.
OPTION_SETS = [
    ([], {}),
    (["--ellipses", "--segmenter", "ada", "--deskew"],
     {"circles": {"ellipses": True}, "segmenter": "ada", "preprocess": {"deskew": True}}),
    (["--classifier", "iav", "--line-fit", "lrm", "--median", "3"],
     {"segmentation": {"classifier": "iav"}, "lines": {"method": "lrm"},
      "preprocess": {"median_window": 3}}),
]


def command_json(files, options):
    out = subprocess.run([BIN, "extract", "--no-timing"] + options + files, capture_output=True,
                         text=True).stdout.splitlines()
    return [json.loads(line) for line in out]


@pytest.mark.parametrize("k", range(len(OPTION_SETS)))
def test_to_dict_is_the_commands_json_on_all_data(k):
    # The same landmarks, every number to the bit (JSON of both sides from the same writer, the
    # parameters set once as CLI options and once as Params), on data/ and the shared logs.
    options, params = OPTION_SETS[k]
    files = DATA_FILES if k == 0 else [f for f in DATA_FILES if "/data/" in f]
    ex_params = scanfeat.Params(params)
    mine = []
    for f in files:
        ex = scanfeat.Extractor(ex_params)  # the command starts each file afresh as well
        mine += [ex.extract_record(rec).to_dict(timing=False) for rec in scanfeat.read(f)]
    want = command_json(files, options)
    assert len(mine) == len(want) > 0
    assert mine == want


def test_line_quality_is_the_commands():
    # The quality figure as arrays and in to_dict(line_quality=True), against
    # `scanfeat extract --line-quality` on the same log.
    mine = []
    ex = scanfeat.Extractor()
    for rec in scanfeat.read(LOG):
        lm = ex.extract_record(rec)
        d = lm.to_dict(timing=False, line_quality=True)
        q = [l["quality"] for l in d["lines"]]
        assert np.array_equal(lm.lines.stability, [x["stability"] for x in q])
        assert np.array_equal(lm.lines.extent, [x["extent"] for x in q])
        assert np.all((lm.lines.stability > 0) & (lm.lines.stability < 1))
        assert np.allclose(lm.lines.extent, np.linalg.norm(lm.lines.p1 - lm.lines.p0, axis=1))
        assert np.allclose(lm.lines.sigma_theta, np.sqrt(lm.lines.cov[:, 0, 0]))
        mine.append(d)
    assert mine == command_json([LOG], ["--line-quality"])
    assert "quality" not in lm.to_dict(timing=False)["lines"][0]


def test_ranges_are_read_in_place():
    r = np.linspace(1.0, 2.0, 361)
    assert scanfeat._scanfeat._buffer_address(r) == r.ctypes.data  # no copy
    f32 = r.astype(np.float32)
    assert scanfeat._scanfeat._buffer_address(f32) != f32.ctypes.data  # converted
    lm = scanfeat.Extractor().extract(r[::2], -1.5, 0.02)  # a strided view is converted too
    assert lm.beams == 181


def read_or_extract(path):
    ex = scanfeat.Extractor()
    for rec in scanfeat.read(path):
        ex.extract_record(rec)


def bad_rows():
    rows = []
    with open(os.path.join(SRC, "test", "data", "bad", "EXPECTED.tsv")) as f:
        for line in f:
            if line.startswith("#") or not line.strip():
                continue
            name, mode, message = line.rstrip("\n").split("\t")
            rows.append((name, mode, message))
    return rows


@pytest.mark.parametrize("name,mode,message", bad_rows())
def test_every_malformed_file_raises_with_its_reason(name, mode, message):
    path = os.path.join(SRC, "test", "data", "bad", name)
    if mode == "config":
        with pytest.raises(ValueError) as e:
            scanfeat.Params.from_yaml(path)
        assert message in str(e.value)
        return
    with pytest.raises(scanfeat.InputError) as e:
        read_or_extract(path)
    where, why = e.value.args
    assert name in where
    assert message.split(name + ":")[-1].strip() in where + ": " + why


def test_params_validate_with_the_yaml_readers_messages(tmp_path):
    with pytest.raises(ValueError, match="unknown configuration key 'lines.min_pts'"):
        scanfeat.Params({"lines": {"min_pts": 3}})
    with pytest.raises(ValueError, match="wrong type"):
        scanfeat.Params(lines__min_points="many")
    p = scanfeat.Params({"lines.min_points": 9, "noise": {"sigma_range": 0.02}})
    d = p.to_dict()
    assert d["lines"]["min_points"] == 9 and d["noise"]["sigma_range"] == 0.02
    y = tmp_path / "p.yaml"
    y.write_text(p.to_yaml())
    assert scanfeat.Params.from_yaml(y).to_dict() == d
    # A string is a value, never YAML text (no key injection).
    with pytest.raises(ValueError):
        scanfeat.Params({"lines": {"method": 'tls"\nnoise:\n  sigma_range: 5 #'}})


def test_readers_give_records_of_every_format(tmp_path):
    recs = list(scanfeat.read(LOG))
    assert len(recs) == 30 and recs[0].ranges.shape == (180,) and recs[0].pose is not None
    pcd = list(scanfeat.read(os.path.join(SRC, "data", "laboratory", "scan_0000.pcd")))
    assert len(pcd) == 1 and pcd[0].is_cloud and pcd[0].xy.shape[1] == 2
    csv = tmp_path / "s.csv"
    csv.write_text("# angle_min_deg = -90\n# angle_increment_deg = 1\n" +
                   ",".join(["2.0"] * 181) + "\n")
    c = list(scanfeat.read(csv))
    assert len(c) == 1 and c[0].ranges.shape == (181,)
    np.testing.assert_allclose(c[0].angle_min, -np.pi / 2)
    if WRITE_BAG:
        bag = tmp_path / "t.bag"
        subprocess.run([WRITE_BAG, str(bag)], check=True)
        b = list(scanfeat.read(bag))
        assert len(b) > 0 and ":" in b[0].source
        assert len(scanfeat.Extractor().extract_record(b[0]).to_dict()["lines"]) >= 0


def test_ros2_bags_give_frame_and_intensities():
    bags = os.path.join(SRC, "test", "data", "bags")
    csv = list(scanfeat.read(os.path.join(bags, "scans.csv")))
    for name in ("scans.mcap", "scans-zstd.mcap", "scans.db3", "scans-lz4.bag"):
        recs = list(scanfeat.read(os.path.join(bags, name)))
        assert [r.source for r in recs] == [name + ":/scan"] * 6
        for r, c in zip(recs, csv):
            np.testing.assert_array_equal(r.ranges, c.ranges)  # NaN where no return
            assert r.frame_id == "base_laser" and r.intensities.shape == r.ranges.shape
        d = scanfeat.Extractor().extract_record(recs[0]).to_dict()
        assert d["frame_id"] == "base_laser" and d["source"] == name + ":/scan"
        # Every landmark's mean intensity, as the command writes it.
        ex = scanfeat.Extractor()
        mine = [ex.extract_record(r).to_dict(timing=False) for r in recs]
        assert mine == command_json([os.path.join(bags, name)], [])
        assert all("intensity" in l for l in mine[0]["lines"])
    assert csv[0].frame_id == "" and csv[0].intensities is None


def test_bad_files_raise_input_error_naming_them():
    bad = os.path.join(SRC, "test", "data", "bad", "carmen_bad_range.log")
    with pytest.raises(scanfeat.InputError) as e:
        list(scanfeat.read(bad))
    where, why = e.value.args
    assert "carmen_bad_range.log" in where and "range 1 is not a number" in why
    with pytest.raises(scanfeat.InputError):
        next(scanfeat.read(os.path.join(SRC, "no-such-file.log")))
    # The scans before the damage come first: a truncated log yields its two complete scans.
    got = []
    with pytest.raises(scanfeat.InputError):
        for rec in scanfeat.read(os.path.join(SRC, "test", "data", "bad", "carmen_truncated.log")):
            got.append(rec.index)
    assert got == [0, 1]
    # An iterator left early stops its reader (no hang at exit).
    big = os.path.join(SHARED, "carmen", "intel-corrected.log")
    it = scanfeat.read(big if os.path.isfile(big) else LOG)
    assert next(it).index == 0
    del it


def test_bad_arrays_raise_value_error():
    ex = scanfeat.Extractor()
    with pytest.raises(ValueError):
        ex.extract(np.zeros((3, 3)), 0.0, 0.01)
    with pytest.raises(ValueError, match="no valid readings"):
        ex.extract(np.full(10, np.nan), 0.0, 0.01)
    with pytest.raises(ValueError):
        ex.extract_points(np.zeros(5))
    with pytest.raises(ValueError, match="unknown line fitter 'nope'"):
        scanfeat.fit_line(np.zeros((5, 2)), "nope")


def test_threads_give_the_sequential_results():
    recs = list(scanfeat.read(LOG))
    ex = scanfeat.Extractor()
    want = [ex.extract_record(r).to_dict(timing=False) for r in recs]
    got = [None] * len(recs)

    def work(k):
        e = scanfeat.Extractor()  # one extractor per thread
        for i in range(k, len(recs), 4):
            got[i] = e.extract_record(recs[i]).to_dict(timing=False)

    threads = [threading.Thread(target=work, args=(k,)) for k in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert got == want


def test_points_and_ranges_give_the_same_lines():
    rng = np.random.default_rng(3)
    r, a0, inc = wall_ranges(0.2, 2.5, 181, -0.6, 0.8, 0.005, rng)
    ex = scanfeat.Extractor()
    a = ex.extract(r, a0, inc)
    phi = a0 + inc * np.arange(len(r))
    b = ex.extract_points(np.c_[r * np.cos(phi), r * np.sin(phi)])
    assert len(a.lines.theta) == len(b.lines.theta) == 1
    np.testing.assert_allclose(a.lines.theta, b.lines.theta, atol=1e-5)
    np.testing.assert_allclose(a.lines.d, b.lines.d, atol=1e-5)


@pytest.mark.skipif(not scanfeat.can_render, reason="built without VTK")
def test_render_writes_a_png(tmp_path):
    out = tmp_path / "scan.png"
    rec = next(scanfeat.read(LOG))
    scanfeat.render(rec, scanfeat.Extractor().extract_record(rec), out)
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_examples_run(tmp_path):
    env = dict(os.environ)
    ex = os.path.join(SRC, "examples", "python")
    png = tmp_path / "log.png"
    subprocess.run(["/usr/bin/python3", os.path.join(ex, "plot_log.py"), LOG, str(png)], check=True,
                   env=env, capture_output=True, timeout=300)
    assert png.read_bytes()[:4] == b"\x89PNG"
    # Dask, two workers, on the shared logs (the bundled excerpts where they are absent): each
    # output file is what the command writes for that log.
    logs = ([os.path.join(SHARED, "carmen", f) for f in sorted(os.listdir(os.path.join(SHARED, "carmen")))]
            if os.path.isdir(SHARED) else
            [LOG, os.path.join(SRC, "data", "carmen", "aces-corrected-excerpt.log")])
    subprocess.run(["/usr/bin/python3", os.path.join(ex, "dask_batch.py"), str(tmp_path / "out"),
                    "--workers", "2"] + logs, check=True, env=env, capture_output=True, timeout=600)
    for log in logs:
        got = (tmp_path / "out" / (os.path.basename(log) + ".jsonl")).read_bytes()
        want = subprocess.run([BIN, "extract", "--no-timing", log], capture_output=True).stdout
        assert got == want and len(got) > 0


def test_arrays_hold_what_the_json_holds():
    ex = scanfeat.Extractor({"circles": {"ellipses": True}})
    for rec in scanfeat.read(LOG):
        lm = ex.extract_record(rec)
        d = lm.to_dict()
        assert lm.lines.theta.tolist() == [x["theta"] for x in d["lines"]]
        assert lm.lines.cov.tolist() == [x["cov"] for x in d["lines"]]
        assert lm.lines.p0.tolist() == [x["p0"] for x in d["lines"]]
        assert lm.lines.first.tolist() == [x["first"] for x in d["lines"]]
        assert lm.circles.rho.tolist() == [x["rho"] for x in d["circles"]]
        assert lm.circles.cov.tolist() == [x["cov"] for x in d["circles"]]
        assert lm.ellipses.a.tolist() == [x["a"] for x in d["ellipses"]]
        assert lm.corners.type.tolist() == [x["type"] for x in d["corners"]]
        assert lm.corners.lines.tolist() == [x["lines"] for x in d["corners"]]
        assert lm.edges.index.tolist() == [x["index"] for x in d["edges"]]
        assert lm.edges.line.tolist() == [x["line"] for x in d["edges"]]


def test_extract_many_equals_one_call_per_scan():
    recs = list(scanfeat.read(LOG))
    ex = scanfeat.Extractor()
    one = [ex.extract(r.ranges, r.angle_min, r.angle_increment).to_dict(timing=False)
           for r in recs]
    many = ex.extract_many([r.ranges for r in recs], recs[0].angle_min, recs[0].angle_increment)
    assert [m.to_dict(timing=False) for m in many] == one
    rows = np.stack([r.ranges for r in recs])  # the rows of a 2-D array
    assert len(ex.extract_many(rows, recs[0].angle_min, recs[0].angle_increment)) == len(recs)
    with pytest.raises(ValueError, match="scan 1"):
        ex.extract_many([recs[0].ranges, np.full(5, np.nan)], 0.0, 0.01)


def _slam_run(records, odometry, **kw):
    ex = scanfeat.Extractor()
    slam = scanfeat.Slam(**kw)
    steps = [slam.add(ex.extract_record(r), o, start=records[0].pose) for r, o in zip(records, odometry)]
    slam.finish()
    return slam, steps


def test_slam_is_the_commands_run(tmp_path):
    """The same synthesised odometry, extraction and estimator as `scanfeat slam`: the same
    trajectory to the last digit the JSON keeps."""
    records = list(scanfeat.read(LOG))
    poses = np.array([r.pose for r in records])
    odometry = scanfeat.synthesise_odometry(poses, (0.01, 0.001, 0.01, 0.001), seed=3)
    assert np.allclose(odometry[0], poses[0])
    assert np.abs(odometry - poses).max() > 0.01  # noisy after the first pose
    slam, steps = _slam_run(records, odometry)
    out = tmp_path / "traj.jsonl"
    subprocess.run([BIN, "slam", LOG, "--odometry-noise", "0.01,0.001,0.01,0.001", "--seed", "3",
                    "--no-icp", "-o", str(out)], check=True, capture_output=True)
    command = [json.loads(line) for line in out.read_text().splitlines()]
    assert len(command) == len(steps) == len(records)
    traj = slam.trajectory()
    for c, s, t in zip(command, steps, traj):
        assert np.allclose(c["pose"], s["pose"], rtol=0, atol=1e-12)
        assert np.allclose(c["pose"], t, rtol=0, atol=1e-12)
        assert np.allclose(c["cov"], s["cov"], rtol=0, atol=1e-15)
        assert (c["matched"], c["new"]) == (s["matched"], s["new"])


def test_slam_min_line_stability_is_the_commands(tmp_path):
    """Leaving out the lines that score below 0.6 (Lines.stability): the command's run with
    --min-line-stability 0.6, and fewer line observations than with every line."""
    records = list(scanfeat.read(LOG))
    poses = np.array([r.pose for r in records])
    odometry = scanfeat.synthesise_odometry(poses, (0.01, 0.001, 0.01, 0.001), seed=3)
    _, every = _slam_run(records, odometry)
    slam, steps = _slam_run(records, odometry, min_line_stability=0.6)
    out = tmp_path / "traj.jsonl"
    subprocess.run([BIN, "slam", LOG, "--odometry-noise", "0.01,0.001,0.01,0.001", "--seed", "3",
                    "--min-line-stability", "0.6", "--no-icp", "-o", str(out)], check=True,
                   capture_output=True)
    command = [json.loads(line) for line in out.read_text().splitlines()]
    assert len(command) == len(steps)
    for c, s in zip(command, steps):
        assert np.allclose(c["pose"], s["pose"], rtol=0, atol=1e-12)
        assert (c["matched"], c["new"]) == (s["matched"], s["new"])
    assert sum(s["matched"] + s["new"] for s in steps) < sum(s["matched"] + s["new"] for s in every)


def test_slam_icp_motion_is_the_commands(tmp_path):
    """ICP's steps fused with odometry (motion='icp', each scan's points from the extractor):
    the command's run with --motion icp, and most steps (22 of 29) scan-matched."""
    records = list(scanfeat.read(LOG))
    poses = np.array([r.pose for r in records])
    odometry = scanfeat.synthesise_odometry(poses, (0.01, 0.001, 0.01, 0.001), seed=3)
    ex = scanfeat.Extractor()
    slam = scanfeat.Slam(motion="icp")
    steps = []
    for r, o in zip(records, odometry):
        lm = ex.extract_record(r)
        steps.append(slam.add(lm, o, start=records[0].pose, points=ex.scan_points()))
    slam.finish()
    out = tmp_path / "traj.jsonl"
    subprocess.run([BIN, "slam", LOG, "--odometry-noise", "0.01,0.001,0.01,0.001", "--seed", "3",
                    "--motion", "icp", "--no-icp", "-o", str(out)], check=True, capture_output=True)
    command = [json.loads(line) for line in out.read_text().splitlines()]
    assert len(command) == len(steps)
    for c, s in zip(command, steps):
        assert np.allclose(c["pose"], s["pose"], rtol=0, atol=1e-12)
        assert (c["matched"], c["new"]) == (s["matched"], s["new"])
    assert sum(s["scan_matched"] for s in steps) > 0.6 * (len(steps) - 1)
    with pytest.raises(ValueError, match="points"):
        scanfeat.Slam(motion="icp").add(lm, odometry[0])
    with pytest.raises(ValueError, match="motion"):
        scanfeat.Slam(motion="wheels")
    with pytest.raises(ValueError, match="floors"):
        scanfeat.Slam(motion="icp", scan_match_noise=(0, 0.03, 0.5, 0.03))


def test_slam_smoothed_trajectory_is_the_commands(tmp_path):
    """Slam(smooth=True).smoothed_trajectory() after finish(): the command's smoothed_pose with
    --smooth, and closer to the corrected poses than the filter's trajectory."""
    records = list(scanfeat.read(LOG))
    poses = np.array([r.pose for r in records])
    odometry = scanfeat.synthesise_odometry(poses, (0.01, 0.001, 0.01, 0.001), seed=3)
    ex, slam = scanfeat.Extractor(), scanfeat.Slam(smooth=True)
    for r, o in zip(records, odometry):
        slam.add(ex.extract_record(r), o, start=records[0].pose)
    slam.finish()
    smoothed = slam.smoothed_trajectory()
    out = tmp_path / "traj.jsonl"
    subprocess.run([BIN, "slam", LOG, "--odometry-noise", "0.01,0.001,0.01,0.001", "--seed", "3",
                    "--smooth", "--no-icp", "-o", str(out)], check=True, capture_output=True)
    command = [json.loads(line) for line in out.read_text().splitlines()]
    assert smoothed.shape == (len(records), 3) and len(command) == len(records)
    for c, t in zip(command, smoothed):
        assert np.allclose(c["smoothed_pose"], t, rtol=0, atol=1e-12)
    rmse = lambda t: np.sqrt(((t - poses)[:, :2] ** 2).sum(axis=1).mean())
    assert rmse(smoothed) < rmse(slam.trajectory())
    with pytest.raises(ValueError, match="smooth"):
        scanfeat.Slam().smoothed_trajectory()
    with pytest.raises(ValueError, match="smooth"):
        scanfeat.Slam(backend="graph", smooth=True)


def test_slam_beats_its_odometry_and_maps_with_covariances():
    """30 scans of the Intel excerpt (0.7 m and 22 deg apart) with synthesised odometry: the
    estimate is several times closer to the corrected poses than the odometry, every seed."""
    records = list(scanfeat.read(LOG))
    poses = np.array([r.pose for r in records])
    rmse = lambda t: np.sqrt(((t - poses)[:, :2] ** 2).sum(axis=1).mean())
    for seed in (1, 2, 3, 4):
        odometry = scanfeat.synthesise_odometry(poses, seed=seed)
        slam, steps = _slam_run(records, odometry)
        assert rmse(slam.trajectory()) < 0.6
        assert rmse(slam.trajectory()) < 0.5 * rmse(odometry)
        assert sum(s["matched"] for s in steps) > len(steps)  # about 2 per scan
        m = slam.map()
        assert len(m) > 10 and slam.duplicates() <= 0.05 * len(m)
        for lm in m:
            assert lm["type"] in ("line", "corner", "virtual_corner", "circle")
            assert lm["cov"].shape == (len(lm["params"]),) * 2
            assert np.all(np.linalg.eigvalsh(lm["cov"]) > 0)
            assert lm["seen"] >= 1
        assert all(len(lm["extent"]) == 2 for lm in m if lm["type"] == "line")


def test_slam_bad_options_raise_value_error():
    with pytest.raises(ValueError, match="backend"):
        scanfeat.Slam(backend="kalman")
    with pytest.raises(ValueError, match="association"):
        scanfeat.Slam(association="greedy")
    with pytest.raises(ValueError, match="unknown landmark type 'walls'"):
        scanfeat.Slam(use=["walls"])
    with pytest.raises(ValueError, match="model_error"):
        scanfeat.Slam(model_error=(-1.0, 0.0, 0.0))
    with pytest.raises(ValueError, match="model_error"):
        scanfeat.Slam(model_error=(0.5, 11.0, 0.0))
    scanfeat.Slam(model_error=(45.0, 0.01, 0.02))  # theta in degrees, as the command takes it
    with pytest.raises(ValueError, match="stability"):
        scanfeat.Slam(min_line_stability=1.0)
    with pytest.raises(ValueError):
        scanfeat.synthesise_odometry(np.zeros((3, 2)))
    slam = scanfeat.Slam()
    ex = scanfeat.Extractor()
    rec = next(iter(scanfeat.read(LOG)))
    with pytest.raises(ValueError, match="finite"):
        slam.add(ex.extract_record(rec), (float("nan"), 0.0, 0.0))
