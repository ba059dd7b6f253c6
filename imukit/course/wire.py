"""Plain data between the student's process and the judge: values, exceptions, messages.

What crosses is data only, never code: ``None``, bools, numbers, strings, lists, tuples,
dicts, numeric numpy arrays and scalars, named tuples and objects' attributes (as a
:class:`Record`). A value of any other kind arrives as an :class:`Opaque` naming its type.
A message is a JSON header (arrays replaced by references) followed by the arrays' raw
bytes; the decoder accepts only numeric dtypes (no pickles, no object arrays), bounded
sizes and depth, so whatever the student's process sends, the judge builds plain values.

Exceptions cross as data too: their type name, the names of their bases, the message
and where in the student's files they were raised; :func:`raise_remote` raises, in the
judge, an exception of the nearest built-in type with that name and message, so that
``pytest.raises(ValueError)`` behaves as it does at home.
"""

from __future__ import annotations

import builtins
import json
import struct
from collections import namedtuple

MAX_BYTES = 256 * 1024 * 1024  # one message, header and arrays
# The JSON header (the structure, arrays left out): decoded, a byte of it can cost ~20 bytes
# of Python objects (``[[],[],...]``), so it is bounded apart from the arrays' raw bytes.
MAX_HEADER = 16 * 1024 * 1024
MAX_DEPTH = 32
_NUMERIC = "biufc"


class WireError(Exception):
    """A message that is not valid plain data (malformed, too large, too deep)."""


class Record:
    """An object's attributes as they crossed (a dataclass or any object with ``__dict__``)."""

    def __init__(self, type_name: str, fields: dict) -> None:
        self.__dict__.update(fields)
        self._type_name = type_name

    def __repr__(self) -> str:
        items = ", ".join(f"{k}={v!r}" for k, v in vars(self).items() if k != "_type_name")
        return f"{self._type_name}({items})"

    def __eq__(self, other) -> bool:
        return isinstance(other, Record) and vars(self) == vars(other)


class Opaque:
    """A value that is not data (a generator, a function, a file...): only its type crossed."""

    def __init__(self, type_name: str) -> None:
        self.type_name = type_name

    def __repr__(self) -> str:
        return f"<{self.type_name}>"


def _tree(x, arrays: list, depth: int):
    import numpy as np

    if depth > MAX_DEPTH:
        raise WireError("nested too deeply")
    if x is None or isinstance(x, (bool, str)):
        return x
    if isinstance(x, np.ndarray) or isinstance(x, np.generic):
        a = np.asarray(x)
        if a.dtype.kind not in _NUMERIC or a.dtype.fields is not None:
            return {"$opaque": f"numpy array of {a.dtype}"}
        if not a.flags.c_contiguous:
            a = a.copy(order="C")
        arrays.append(a)
        return {"$nd": [a.dtype.str, list(a.shape), len(arrays) - 1, isinstance(x, np.generic)]}
    if isinstance(x, int):
        return int(x)
    if isinstance(x, float):
        return {"$f": repr(float(x))} if x != x or x in (float("inf"), float("-inf")) else float(x)
    if isinstance(x, complex):
        return {"$complex": [_tree(x.real, arrays, depth), _tree(x.imag, arrays, depth)]}
    if isinstance(x, tuple) and hasattr(x, "_fields"):
        return {
            "$ntuple": type(x).__name__,
            "fields": [str(f) for f in x._fields],
            "items": [_tree(v, arrays, depth + 1) for v in x],
        }
    if isinstance(x, tuple):
        return {"$tuple": [_tree(v, arrays, depth + 1) for v in x]}
    if isinstance(x, list):
        return [_tree(v, arrays, depth + 1) for v in x]
    if isinstance(x, dict):
        return {
            "$dict": [
                [_tree(k, arrays, depth + 1), _tree(v, arrays, depth + 1)] for k, v in x.items()
            ]
        }
    if isinstance(x, Record):
        fields = {k: v for k, v in vars(x).items() if k != "_type_name"}
        return {"$obj": x._type_name, "fields": _tree(fields, arrays, depth + 1)}
    d = getattr(x, "__dict__", None)
    if isinstance(d, dict) and not callable(x) and type(x).__module__ not in ("builtins",):
        fields = {str(k): v for k, v in d.items() if not str(k).startswith("_")}
        return {"$obj": type(x).__name__, "fields": _tree(fields, arrays, depth + 1)}
    return {"$opaque": type(x).__name__}


def encode(obj) -> bytes:
    """A JSON-able header (``obj`` with its arrays as references) and the arrays' bytes."""
    arrays: list = []
    head = json.dumps(_tree(obj, arrays, 0), ensure_ascii=False, allow_nan=False).encode()
    parts = [struct.pack(">Q", len(head)), head, struct.pack(">I", len(arrays))]
    for a in arrays:
        raw = a.tobytes()
        parts += [struct.pack(">Q", len(raw)), raw]
    out = b"".join(parts)
    if len(head) > MAX_HEADER:
        raise WireError(f"a structure of {len(head) // 2**20} MB is more than a result may be")
    if len(out) > MAX_BYTES:
        raise WireError(f"{len(out) // 2**20} MB is more than a result may be")
    return out


def _value(node, arrays: list, depth: int):
    import numpy as np

    if depth > MAX_DEPTH:
        raise WireError("nested too deeply")
    if node is None or isinstance(node, (bool, int, float, str)):
        return node
    if isinstance(node, list):
        return [_value(v, arrays, depth + 1) for v in node]
    if not isinstance(node, dict) or len(node) == 0:
        raise WireError("not plain data")
    (key, *_rest) = node
    if key == "$nd":
        dtype, shape, index, scalar = node["$nd"]
        dt = np.dtype(str(dtype))
        if dt.kind not in _NUMERIC or dt.fields is not None or dt.subdtype is not None:
            raise WireError(f"dtype {dt} is not numeric")
        shape = tuple(int(s) for s in shape)
        raw = arrays[int(index)]
        a = np.frombuffer(raw, dtype=dt).copy()
        if a.size != int(np.prod(shape, dtype=np.int64)):
            raise WireError("array size does not match its shape")
        a = a.reshape(shape)
        return a[()] if scalar else a
    if key == "$f":
        return float(node["$f"])
    if key == "$complex":
        re_, im = node["$complex"]
        return complex(_value(re_, arrays, depth + 1), _value(im, arrays, depth + 1))
    if key == "$tuple":
        return tuple(_value(v, arrays, depth + 1) for v in node["$tuple"])
    if key == "$ntuple":
        fields = [str(f) for f in node["fields"]]
        try:
            cls = namedtuple(str(node["$ntuple"]), fields)
        except ValueError:
            return tuple(_value(v, arrays, depth + 1) for v in node["items"])
        return cls(*[_value(v, arrays, depth + 1) for v in node["items"]])
    if key == "$dict":
        out = {}
        for k, v in node["$dict"]:
            k = _value(k, arrays, depth + 1)
            try:
                out[k] = _value(v, arrays, depth + 1)
            except TypeError:  # an unhashable key
                raise WireError("a dict key that is not hashable") from None
        return out
    if key == "$obj":
        fields = _value(node["fields"], arrays, depth + 1)
        if not isinstance(fields, dict):
            raise WireError("object fields are not a dict")
        return Record(str(node["$obj"]), {str(k): v for k, v in fields.items()})
    if key == "$opaque":
        return Opaque(str(node["$opaque"]))
    raise WireError(f"unknown tag {key!r}")


def decode(data: bytes):
    """The value :func:`encode` made; raises WireError on anything else."""
    try:
        view = memoryview(data)
        (n,) = struct.unpack(">Q", view[:8])
        if n > MAX_HEADER:
            raise WireError(f"a structure of {n // 2**20} MB is more than a result may be")
        head = json.loads(bytes(view[8 : 8 + n]).decode())
        pos = 8 + n
        (count,) = struct.unpack(">I", view[pos : pos + 4])
        pos += 4
        arrays = []
        for _ in range(count):
            (m,) = struct.unpack(">Q", view[pos : pos + 8])
            pos += 8
            if pos + m > len(data):
                raise WireError("truncated")
            arrays.append(view[pos : pos + m])
            pos += m
        return _value(head, arrays, 0)
    except WireError:
        raise
    except (ValueError, TypeError, KeyError, IndexError, struct.error, RecursionError) as exc:
        raise WireError(f"not plain data ({type(exc).__name__})") from None


# --- messages over a stream socket: a length, then the bytes -------------------------------


def send(sock, payload: bytes) -> None:
    sock.sendall(struct.pack(">Q", len(payload)) + payload)


def _exactly(sock, n: int) -> bytes:
    chunks, got = [], 0
    while got < n:
        b = sock.recv(min(n - got, 1 << 20))
        if not b:
            raise EOFError("the other side closed the connection")
        chunks.append(b)
        got += len(b)
    return b"".join(chunks)


def recv(sock, limit: int = MAX_BYTES) -> bytes:
    (n,) = struct.unpack(">Q", _exactly(sock, 8))
    if n > limit:
        raise WireError(f"a message of {n} bytes is over the limit")
    return _exactly(sock, n)


def send_json(sock, obj, fds=()) -> None:
    """A control message (JSON), with file descriptors when given."""
    import socket

    data = json.dumps(obj).encode()
    head = struct.pack(">Q", len(data))
    if fds:
        socket.send_fds(sock, [head + data], list(fds))
    else:
        sock.sendall(head + data)


def recv_json(sock, with_fds: bool = False):
    import socket

    if with_fds:
        msg, fds, _flags, _addr = socket.recv_fds(sock, 8, 4)
        if not msg:
            raise EOFError("closed")
        head = msg + (_exactly(sock, 8 - len(msg)) if len(msg) < 8 else b"")
        (n,) = struct.unpack(">Q", head)
        return json.loads(_exactly(sock, n).decode()), fds
    (n,) = struct.unpack(">Q", _exactly(sock, 8))
    return json.loads(_exactly(sock, n).decode())


# --- exceptions as data ------------------------------------------------------------------


def exception_data(exc: BaseException, where: str = "") -> dict:
    """What the judge needs of an exception the student's code raised."""
    try:
        message = str(exc)
    except Exception:
        message = ""
    return {
        "type": type(exc).__name__,
        "bases": [c.__name__ for c in type(exc).__mro__],
        "message": message[:2000],
        "where": where[:200],
    }


class StudentError(Exception):
    """An exception of the student's code that maps to no built-in type."""


def raise_remote(data: dict):
    """Raise, here, the exception the student's process described (see exception_data)."""
    base = StudentError
    for name in data.get("bases", []):
        cand = getattr(builtins, str(name), None)
        if isinstance(cand, type) and issubclass(cand, Exception) and cand is not Exception:
            base = cand
            break
    name = str(data.get("type", "Exception"))
    if name in ("SystemExit", "KeyboardInterrupt", "GeneratorExit"):
        base = StudentError
    cls = type(name if name.isidentifier() else "StudentError", (base,), {"__module__": "student"})
    try:
        exc = cls(str(data.get("message", "")))
    except Exception:  # a built-in whose constructor wants more (UnicodeDecodeError...)
        exc = type(name if name.isidentifier() else "StudentError", (StudentError,), {})(
            str(data.get("message", ""))
        )
    exc.student_where = str(data.get("where", ""))
    raise exc
