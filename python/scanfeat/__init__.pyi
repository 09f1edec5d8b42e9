# SPDX-License-Identifier: BSD-3-Clause
from typing import Any, Dict, Iterator, List, Optional, Tuple, Union

import numpy as np
import numpy.typing as npt

can_render: bool

class InputError(Exception): ...

class Params:
    def __init__(self, overrides: Optional[Dict[str, Any]] = ..., **keys: Any) -> None: ...
    @classmethod
    def from_yaml(cls, path: str) -> "Params": ...
    def to_dict(self) -> Dict[str, Any]: ...
    def to_yaml(self) -> str: ...

class Record:
    source: str
    index: int
    position: str
    is_cloud: bool
    ranges: Optional[npt.NDArray[np.float64]]
    xy: Optional[npt.NDArray[np.float64]]
    angle_min: float
    angle_increment: float
    time_increment: float
    stamp: Optional[float]
    pose: Optional[Tuple[float, float, float]]
    odometry: Optional[Tuple[float, float, float]]
    velocity: Optional[Tuple[float, float]]
    frame_id: str
    intensities: Optional[npt.NDArray[np.float32]]

class Landmarks:
    lines: Any
    circles: Any
    ellipses: Any
    corners: Any
    edges: Any
    beams: int
    time_us: float
    def __len__(self) -> int: ...
    def to_json(self, timing: bool = ...) -> str: ...
    def to_dict(self, timing: bool = ...) -> Dict[str, Any]: ...

_ParamsLike = Union[Params, Dict[str, Any], None]

class Extractor:
    def __init__(self, params: _ParamsLike = ...) -> None: ...
    def extract(self, ranges: npt.ArrayLike, angle_min: float, angle_increment: float, *,
                times: Optional[npt.ArrayLike] = ...,
                twist: Optional[Tuple[float, float, float]] = ...) -> Landmarks: ...
    def extract_many(self, scans: Any, angle_min: float, angle_increment: float) -> List[Landmarks]: ...
    def extract_points(self, xy: npt.ArrayLike) -> Landmarks: ...
    def extract_record(self, record: Record) -> Landmarks: ...

def read(path: str, topic: Optional[str] = ..., format: Optional[str] = ...) -> Iterator[Record]: ...
def segment(ranges: npt.ArrayLike, angle_min: float, angle_increment: float, method: str = ...,
            params: _ParamsLike = ...) -> npt.NDArray[np.int32]: ...
def fit_line(xy: npt.ArrayLike, method: str = ..., params: _ParamsLike = ...) -> Any: ...
def fit_circle(xy: npt.ArrayLike, method: str = ..., params: _ParamsLike = ...) -> Any: ...
def render(record: Record, landmarks: Landmarks, path: str, params: _ParamsLike = ...,
           title: Optional[str] = ...) -> None: ...
def kinds() -> Dict[str, List[str]]: ...
