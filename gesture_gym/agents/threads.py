"""One compute thread for torch and for numpy's OpenBLAS: small matrices gain nothing from two,
and on a busy machine a two-thread BLAS runs many times slower."""

from __future__ import annotations

import ctypes
import functools
from pathlib import Path

import numpy as np
import torch

_SETTERS = (
    "scipy_openblas_set_num_threads64_", "scipy_openblas_set_num_threads",
    "openblas_set_num_threads64_", "openblas_set_num_threads",
)


@functools.cache
def _openblas_setter() -> ctypes._CFuncPtr | None:
    root = Path(np.__file__).resolve().parent
    candidates = [*root.parent.glob("numpy.libs/*openblas*"), *root.glob(".dylibs/*openblas*")]
    for lib_path in candidates:
        try:
            lib = ctypes.CDLL(str(lib_path))
        except OSError:
            continue
        for name in _SETTERS:
            fn = getattr(lib, name, None)
            if fn is not None:
                fn.argtypes = [ctypes.c_int]
                fn.restype = None
                return fn
    return None


def single_thread() -> bool:
    """Make torch and numpy's BLAS single-threaded; True if numpy's BLAS could be told too."""
    torch.set_num_threads(1)
    setter = _openblas_setter()
    if setter is None:
        return False
    setter(1)
    return True
