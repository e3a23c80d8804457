"""Deprecated module: gust and buffet responses are :mod:`aerovib.aero.random` (``gust``,
``buffet``), the spectra and the Sears function :mod:`aerovib.aero.spectra`."""

from __future__ import annotations

from typing import Any

from .spectra import __all__ as _SPECTRA

_MOVED = {name: f"aerovib.aero.spectra:{name}" for name in _SPECTRA} | {
    "GustResponse": "aerovib.aero.random:GustResponse",
    "BuffetResponse": "aerovib.aero.random:BuffetResponse",
    "section_gust": "aerovib.aero.random:gust",
    "wing_gust": "aerovib.aero.random:gust",
    "section_buffet": "aerovib.aero.random:buffet",
    "wing_buffet": "aerovib.aero.random:buffet",
}


def __getattr__(name: str) -> Any:
    from ..lazy import moved

    return moved(__name__, name, _MOVED)
