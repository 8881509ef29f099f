"""Type stubs of holodesign's Python package (see __init__.py for the documentation)."""

import os
from typing import Any, Mapping, Optional, Sequence, Union

import numpy as np
import numpy.typing as npt

Design = Union[str, os.PathLike[str], Mapping[str, Any], None]

class HolodesignError(ValueError):
    """An input holodesign refuses; ``field`` names it (``pitch_um``, ``scene``, ...)."""

    field: Optional[str]

def design_spec(design: Design = ..., **keys: Any) -> dict[str, Any]: ...
def model(design: Design = ..., **keys: Any) -> dict[str, Any]: ...
def sweep(
    spec: Union[str, os.PathLike[str], Mapping[str, Any]], *, dataframe: Optional[bool] = ...
) -> Any: ...
def hologram(
    design: Design = ...,
    scene: str = ...,
    method: Optional[str] = ...,
    *,
    phases: str = ...,
    seed: int = ...,
    fit: bool = ...,
    complex64: bool = ...,
    **keys: Any,
) -> dict[float, npt.NDArray[np.complexfloating[Any, Any]]]: ...
def propagate(
    field: npt.ArrayLike,
    distance_mm: float,
    pitch_um: float,
    wavelength_nm: float,
    *,
    padding: str = ...,
) -> npt.NDArray[np.complexfloating[Any, Any]]: ...
def reconstruct(
    design: Design = ...,
    holograms: Union[None, Mapping[float, npt.ArrayLike], Sequence[npt.ArrayLike]] = ...,
    *,
    focus_mm: Sequence[float],
    scene: Optional[str] = ...,
    method: Optional[str] = ...,
    phases: str = ...,
    seed: int = ...,
    fit: bool = ...,
    pupil_mm: float = ...,
    pupil_at_mm: tuple[float, float] = ...,
    oversample: int = ...,
    **keys: Any,
) -> list[dict[str, Any]]: ...
def validate(
    design: Design = ...,
    scene: str = ...,
    methods: Union[None, str, Sequence[str]] = ...,
    *,
    fit: bool = ...,
    design_keys: Optional[Mapping[str, Any]] = ...,
    **options: Any,
) -> dict[str, Any]: ...
