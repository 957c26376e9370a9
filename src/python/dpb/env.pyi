"""Type stubs of dpb.env: the paper's simulated environments (Tosser and Avoiding when built)."""

from typing import ClassVar, List, Optional

import numpy as np
import numpy.typing as npt

has_tosser: bool
has_avoiding: bool

class _Environment:
    name: ClassVar[str]
    def __init__(self) -> None: ...
    @property
    def dim(self) -> int: ...
    @property
    def parameters(self) -> str: ...
    def sample_features(self, item_seed: int) -> npt.NDArray[np.float64]: ...
    def features(self, n: int, seed: int, *, threads: int = 0, cache: Optional[str] = None) -> npt.NDArray[np.float64]: ...

class Driver(_Environment):
    feature_names: ClassVar[List[str]]

class Tosser(_Environment):
    feature_names: ClassVar[List[str]]

class Avoiding(_Environment): ...
