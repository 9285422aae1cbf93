"""The one serialisation of an FMU's state (FMI ``fmi2SerializeFMUstate``): a JSON header with the
FMU's identity and scalar fields, then its float64 arrays, little-endian. ``unpack`` checks the
header, every array's size and the identity, and says what is wrong with a blob that is not a
state of this FMU."""
from __future__ import annotations

import base64
import json

import numpy as np

from ..errors import FmuCallError
from ..version import __version__

FORMAT = "lumbar-fmu-state/1"


def pack(model: str, meta: dict, arrays: dict[str, np.ndarray]) -> bytes:
    """The bytes of a state: ``meta`` (JSON-able) and ``arrays`` (float64) of FMU ``model``."""
    head = {"format": FORMAT, "model": model, "version": __version__, "meta": meta,
            "arrays": {k: base64.b64encode(np.ascontiguousarray(a, "<f8").tobytes()).decode("ascii")
                       for k, a in arrays.items()}}
    return json.dumps(head).encode("utf-8")


def unpack(model: str, data: bytes, sizes: dict[str, int]) -> tuple[dict, dict[str, np.ndarray]]:
    """``meta`` and ``arrays`` of a blob of FMU ``model`` whose arrays have the ``sizes`` given;
    FmuCallError naming the problem otherwise."""
    try:
        head = json.loads(bytes(data).decode("utf-8"))
    except (UnicodeDecodeError, ValueError, TypeError):
        raise FmuCallError("not a serialised state of this FMU (unreadable bytes)") from None
    if not isinstance(head, dict) or head.get("format") != FORMAT:
        raise FmuCallError(f"not a serialised state of this FMU (format {FORMAT} expected)")
    if head.get("model") != model:
        raise FmuCallError(f"a state of {head.get('model')!r}, not of {model}")
    arrays = {}
    for k, n in sizes.items():
        try:
            a = np.frombuffer(base64.b64decode(head["arrays"][k], validate=True), "<f8").copy()
        except (KeyError, TypeError, ValueError):
            raise FmuCallError(f"serialised state: array {k!r} missing or unreadable") from None
        if a.size != n:
            raise FmuCallError(f"serialised state: array {k!r} has {a.size} values, expected {n}")
        arrays[k] = a
    if not isinstance(head.get("meta"), dict):
        raise FmuCallError("serialised state: no scalar fields")
    return head["meta"], arrays
