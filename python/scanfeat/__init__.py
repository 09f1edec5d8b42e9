# SPDX-License-Identifier: BSD-3-Clause
"""scanfeat: natural landmarks (lines, circles, ellipses, corners, edges) with calibrated
covariances from 2D laser scans.

The C++ library's extraction path, segmenters, fitters and readers, with numpy arrays in and
out. C++ runs without the GIL, so threads scale. Bad parameters or arrays raise ValueError; a
file that cannot be read raises InputError(where, reason).

    import scanfeat
    ex = scanfeat.Extractor(scanfeat.Params({"noise": {"sigma_range": 0.01}}))
    for rec in scanfeat.read("data/carmen/intel-corrected-excerpt.log"):
        lm = ex.extract_record(rec)
        print(lm.lines.theta, lm.lines.cov.shape)
"""
import json as _json
from types import SimpleNamespace as _NS

from . import _scanfeat
from ._scanfeat import InputError

__all__ = ["Params", "Extractor", "Landmarks", "Record", "InputError", "read", "segment",
           "fit_line", "fit_circle", "render", "can_render", "kinds", "Slam",
           "synthesise_odometry"]

can_render = bool(_scanfeat._can_render)


class Params:
    """Every configuration key of docs/configuration.md, validated as the YAML reader does (with
    its messages). `overrides` is a nested dict of keys (``{"lines": {"min_points": 8}}``) or
    dotted names (``{"lines.min_points": 8}``); keywords work as dotted names with ``__``
    (``Params(lines__min_points=8)``)."""

    def __init__(self, overrides=None, **keys):
        tree = {}
        for name, value in list((overrides or {}).items()) + [(k.replace("__", "."), v)
                                                               for k, v in keys.items()]:
            if isinstance(value, dict) and "." not in name:
                _merge(tree.setdefault(name, {}), value)
                continue
            node = tree
            parts = name.split(".")
            for p in parts[:-1]:
                node = node.setdefault(p, {})
            node[parts[-1]] = value
        self._p = _scanfeat._params_from_dict(tree)

    @classmethod
    def from_yaml(cls, path):
        """The parameters of a YAML file (keys not given keep their defaults)."""
        self = cls.__new__(cls)
        self._p = _scanfeat._params_from_yaml(str(path))
        return self

    def to_dict(self):
        """Every key with its value, as nested dicts (what --print-config writes)."""
        return self._p.to_dict()

    def to_yaml(self):
        return self._p.to_yaml()

    def __repr__(self):
        return "scanfeat.Params(%r)" % (self.to_dict(),)


def _merge(into, d):
    for k, v in d.items():
        if isinstance(v, dict):
            _merge(into.setdefault(k, {}), v)
        else:
            into[k] = v


def _params(params):
    if params is None:
        return Params()._p
    if isinstance(params, Params):
        return params._p
    if isinstance(params, dict):
        return Params(params)._p
    raise TypeError("params must be a scanfeat.Params, a dict or None")


class Landmarks:
    """The landmarks of one scan: numpy arrays per type.

    lines: theta, d, cov (n, 2, 2) over (theta, d), p0, p1 (n, 2), first, last (beam indices),
    n (readings), rms, and the quality figure extent, sigma_theta, sigma_offset, range,
    incidence and stability (the predicted probability that the next scan finds the line
    again; docs/real-data.md). circles: xc, yc, rho, cov (n, 3, 3), first, last, n, rms. ellipses: xc, yc,
    a, b, phi, cov (n, 5, 5), first, last, n, rms. corners: x, y, alpha, cov (n, 3, 3), type
    ('real' or 'virtual'), lines (n, 2) into lines. edges: x, y, alpha, cov (n, 3, 3), index
    (beam), line (into lines). beams and time_us of the scan."""

    _KINDS = ("lines", "circles", "ellipses", "corners", "edges")

    def __init__(self, result, source="", index=0, stamp=None, pose=None, frame_id="",
                 intensities=None):
        self._r = result
        self._meta = (source, index, stamp, pose, frame_id,
                      [] if intensities is None else intensities)
        self.beams = result.beams
        self.time_us = result.time_us

    def __getattr__(self, name):
        # The arrays are made on first use: an extraction whose result is only counted or
        # written as JSON pays for none of them.
        if name in Landmarks._KINDS:
            for kind, arrays in self._r.arrays().items():
                self.__dict__[kind] = _NS(**arrays)
            return self.__dict__[name]
        raise AttributeError(name)

    def __len__(self):
        return sum(len(getattr(self, k).x if k in ("corners", "edges") else getattr(self, k).first)
                   for k in ("lines", "circles", "ellipses", "corners", "edges"))

    def to_json(self, timing=True, line_quality=False):
        """The JSON Lines line `scanfeat extract` writes for this scan (docs/schema.json), byte
        for byte (with timing=False as `--no-timing` writes it, with line_quality=True as
        `--line-quality` does), without the newline."""
        source, index, stamp, pose, frame_id, intensities = self._meta
        return self._r.json(source, index, stamp, pose, frame_id, intensities, timing,
                            line_quality)

    def to_dict(self, timing=True, line_quality=False):
        """The JSON Lines object `scanfeat extract` writes for this scan (docs/schema.json)."""
        return _json.loads(self.to_json(timing, line_quality))


Record = _scanfeat._Record


class Extractor:
    """The whole pipeline (pre-processing, segmentation, fits with covariances, corners,
    edges) with the given parameters. One extractor per thread."""

    def __init__(self, params=None):
        self._ex = _scanfeat._Extractor(_params(params))

    def extract(self, ranges, angle_min, angle_increment, *, times=None, twist=None):
        """Landmarks of one scan: `ranges` [m] a 1-D float64 array (read in place; NaN, inf,
        <= 0 or beyond 10 km = no return) on the bearings angle_min + i * angle_increment [rad].
        `times` [s] per beam and `twist` (vx, vy, omega) enable de-skew (pre-processing)."""
        return Landmarks(self._ex.extract(ranges, angle_min, angle_increment, times, twist))

    def extract_many(self, scans, angle_min, angle_increment):
        """Landmarks of many scans of one geometry (a sequence of 1-D arrays or the rows of a 2-D
        array), in one call: the GIL is released once for all of them, so threads that each
        call this scale with the cores where one call per scan cannot (bench/RESULTS.md)."""
        return [Landmarks(r) for r in self._ex.extract_many(list(scans), angle_min,
                                                             angle_increment)]

    def extract_points(self, xy):
        """Landmarks of an ordered (N, 2) array of points in the sensor frame, NaN rows for no
        return (bearings from the points)."""
        return Landmarks(self._ex.extract_points(xy))

    def extract_record(self, record):
        """Landmarks of a scan from read(), with its source, index, stamp and pose."""
        r = self._ex.extract_record(record)
        return Landmarks(r, record.source, record.index, record.stamp, record.pose,
                         record.frame_id, record.intensities)

    def scan_points(self):
        """The last extracted scan's readings in the sensor frame (after pre-processing), an
        (N, 2) array: what Slam(motion='icp') matches."""
        return self._ex.scan_points()


def read(path, topic=None, format=None):
    """Iterate over the scans of a PCD, CARMEN, ROS 1 bag, ROS 2 bag (MCAP, .db3) or range (CSV)
    file as records (ranges, angle_min, angle_increment, time_increment, stamp, pose, odometry,
    velocity, frame_id, intensities, source, index; clouds: xy). The file is read on a thread of its own, a few scans ahead, so a
    large log is never all in memory (``list(read(path))`` when it should be). Raises InputError
    at the first bad scan, naming the file and the reason, after the scans before it."""
    return _scanfeat._ScanIterator(str(path), topic or "", format or "")


def segment(ranges, angle_min, angle_increment, method="abd", params=None):
    """Clusters of one scan by a segmenter (kinds()["segmenters"]), as an (n, 2) array of first
    and last beam indices."""
    return _scanfeat._segment(ranges, angle_min, angle_increment, method, _params(params))


def fit_line(xy, method="tls", params=None):
    """A line through (N, 2) points seen from the origin (kinds()["line_fitters"]): theta, d,
    cov over (theta, d) from the noise model of `params`, p0, p1, rms, n."""
    return _NS(**_scanfeat._fit_line(xy, method, _params(params)))


def fit_circle(xy, method="lm", params=None):
    """A circle through (N, 2) points seen from the origin (kinds()["circle_fitters"]): xc, yc,
    rho, cov over (xc, yc, rho), rms, n."""
    return _NS(**_scanfeat._fit_circle(xy, method, _params(params)))


def render(record, landmarks, path, params=None, title=None):
    """Draw a scan from read() with landmarks extracted from it (Extractor.extract_record) into
    a PNG, off-screen (a virtual X display is started if there is none). `params`: those of the
    extraction, for the clusters drawn. Only where the library was built with VTK (can_render)."""
    if not can_render:
        raise RuntimeError("scanfeat was built without the visualization module (VTK)")
    _scanfeat._render(record, landmarks._r, str(path),
                      title or "%s  scan %d" % (record.source, record.index), _params(params))


def kinds():
    """The names of the segmenters and fitters."""
    return {k: v.split(", ") for k, v in _scanfeat._kinds().items()}


class Slam:
    """Landmark SLAM over a sequence of scans, as `scanfeat slam` runs it (docs/slam.md): per
    scan the odometry pose the robot reports and the scan's Landmarks; the estimate is the pose
    with its covariance and a map of lines, corners and circles with theirs.

    backend 'ekf' or 'graph'; association 'jcbb' or 'nn'; odometry_model the (a1, a2, a3, a4) of
    the odometry motion model the estimator assumes; model_error (theta [deg], d [m], point [m])
    standard deviations added to every observation (real walls are not straight: the shared logs
    want (0.5, 0.01, 0.02)); use the landmark types observed; min_line_stability leaves out the
    lines whose stability score (Lines.stability) is below it (0 = every line). motion 'icp'
    fuses ICP's step between consecutive scans with odometry's where the two agree (`--motion
    icp`; add() then needs each scan's points), with scan_match_noise (xy [m], xy per m,
    theta [deg], theta per rad) and scan_match_inliers as `--scan-match-noise` and
    `--scan-match-inliers`. smooth (ekf only) keeps every step and observation, so that
    smoothed_trajectory() can re-estimate the trajectory after the run (`--smooth`)."""

    def __init__(self, backend="ekf", association="jcbb", odometry_model=(0.01, 0.001, 0.01, 0.001),
                 model_error=(0.0, 0.0, 0.0), use=("lines", "corners", "virtual-corners", "circles"),
                 min_line_stability=0.0, motion="odometry", scan_match_noise=(0.04, 0.03, 0.5, 0.03),
                 scan_match_inliers=0.6, smooth=False):
        self._s = _scanfeat._Slam(backend, association, tuple(odometry_model), tuple(model_error),
                                  list(use), float(min_line_stability), str(motion),
                                  tuple(scan_match_noise), float(scan_match_inliers), bool(smooth))

    def add(self, landmarks, odometry, start=None, points=None):
        """The next scan: its Landmarks and the odometry pose (x, y, theta) at it. The first scan
        starts the map at `start` (default: its odometry pose). With motion='icp', `points` are the
        scan's readings in the sensor frame, an (N, 2) array (Extractor.scan_points() after the
        extraction). Returns a dict: pose, cov (3, 3), matched (observations associated with the
        map), new (landmarks that entered it), tentative (held until seen again), scan_matched
        (ICP's step was fused in)."""
        return self._s.add(landmarks._r, tuple(odometry), None if start is None else tuple(start),
                           points)

    def finish(self):
        """After the last scan (the graph's final solve)."""
        self._s.finish()

    def trajectory(self):
        """The estimated pose of every scan so far, an (N, 3) array of x, y, theta."""
        return self._s.trajectory()

    def smoothed_trajectory(self):
        """After finish(), with smooth=True: the pose of every scan re-estimated from all the
        steps and observations the filter was given (docs/slam.md, "The EKF's trajectory
        smoothed"), an (N, 3) array as trajectory()."""
        return self._s.smoothed_trajectory()

    def map(self):
        """The map's landmarks: dicts of type ('line', 'corner', 'virtual_corner', 'circle',
        'edge'), params (lines theta, d; points x, y; circles x, y, rho), cov, seen (scans that
        saw it) and, for lines, extent (two end points)."""
        return self._s.map()

    def duplicates(self):
        """Map landmarks that duplicate an earlier one (the map-quality rule of docs/slam.md)."""
        return self._s.duplicates()


def synthesise_odometry(poses, noise=(0.01, 0.001, 0.01, 0.001), seed=1):
    """Noisy odometry for an (N, 3) array of true poses, by the rotation-translation-rotation
    motion model with noise (a1, a2, a3, a4): the same poses `scanfeat slam --odometry-noise
    ... --seed` uses. Returns an (N, 3) array; the first pose is the first true one."""
    import numpy as _np
    return _scanfeat._synthesise_odometry(_np.asarray(poses, dtype=float), tuple(noise), seed)
