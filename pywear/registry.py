"""Plugin introspection: what is there, what each plugin needs and provides, its parameters.

Scanning opens every module found on the plugin path (a scene never does that: it opens only
the plugins its effects name), so use this for tools and documentation, not in a scene.
"""

import dataclasses
import math

from ._context import _cstr, _pystr, context
from ._wear_cffi import ffi, lib
from .errors import _check

__all__ = ["PluginInfo", "ParamSpec", "scan", "info", "params", "CLOCKS", "PARAM_TYPES"]

CLOCKS = {lib.WEAR_CLOCK_TIME: "time", lib.WEAR_CLOCK_DISTANCE: "distance",
          lib.WEAR_CLOCK_ONCE: "once"}
PARAM_TYPES = {lib.WEAR_PARAM_REAL: "real", lib.WEAR_PARAM_INT: "int",
               lib.WEAR_PARAM_BOOL: "bool", lib.WEAR_PARAM_STRING: "string"}


def _split(text):
    return [s.strip() for s in text.split(",") if s.strip()]


@dataclasses.dataclass(frozen=True)
class ParamSpec:
    """One row of a plugin's parameter table."""
    name: str
    type: str            # real | int | bool | string
    unit: str
    default: object      # float, int, bool, str, or None (required string)
    min: float
    max: float
    min_open: bool
    max_open: bool
    choices: tuple       # allowed strings, () for any
    doc: str

    @property
    def required(self):
        return self.type == "string" and self.default is None

    def range_text(self):
        """"(0, inf)" style interval for real and int, the choices for strings, else ""."""
        if self.type in ("real", "int"):
            if math.isinf(self.min) and math.isinf(self.max):
                return ""
            def fmt(x):
                return ("-inf" if x < 0 else "inf") if math.isinf(x) else f"{x:g}"
            lo = "(" if self.min_open or math.isinf(self.min) else "["
            hi = ")" if self.max_open or math.isinf(self.max) else "]"
            return f"{lo}{fmt(self.min)}, {fmt(self.max)}{hi}"
        if self.type == "string" and self.choices:
            return " | ".join(self.choices)
        return ""


@dataclasses.dataclass(frozen=True)
class PluginInfo:
    name: str
    version: str
    license: str
    summary: str
    path: str
    built: bool
    why: str
    requires: tuple
    provides: tuple
    clock: str
    nparams: int

    @property
    def status(self):
        """"built" or the reason it was not built ("not built: ...")."""
        if self.built:
            return "built"
        why = self.why or "not built"
        return why if why.startswith("not built") else "not built: " + why


def _info(c):
    return PluginInfo(
        name=_pystr(c.name), version=_pystr(c.version), license=_pystr(c.license),
        summary=_pystr(c.summary), path=_pystr(c.path), built=bool(c.built), why=_pystr(c.why),
        requires=tuple(_split(_pystr(c.requires))), provides=tuple(_split(_pystr(c.provides))),
        clock=CLOCKS.get(c.clock, str(c.clock)), nparams=int(c.nparams))


def scan():
    """Every plugin on the plugin path plus the known ones left out of the build."""
    ctx = context()
    count = ffi.new("int *")
    _check(ctx, lib.wear_ctx_scan_plugins(ctx.ptr, count))
    result = []
    for i in range(int(count[0])):
        c = ffi.new("WearPluginInfo *")
        _check(ctx, lib.wear_ctx_plugin_info(ctx.ptr, i, c))
        result.append(_info(c))
    return result


def info(name):
    """One plugin by name (loads it); NotBuiltError or PluginError when unavailable."""
    ctx = context()
    c = ffi.new("WearPluginInfo *")
    _check(ctx, lib.wear_ctx_plugin_by_name(ctx.ptr, _cstr(name, "plugin name"), c))
    return _info(c)


def params(name):
    """The parameter table of a plugin, as ParamSpec rows."""
    ctx = context()
    n = info(name).nparams
    rows = []
    for i in range(n):
        s = ffi.new("WearParamSpec *")
        _check(ctx, lib.wear_ctx_plugin_param(ctx.ptr, _cstr(name, "plugin name"), i, s))
        ptype = PARAM_TYPES.get(s.type, str(s.type))
        if ptype == "string":
            default = None if s.def_str == ffi.NULL else _pystr(s.def_str)
        elif ptype == "bool":
            default = bool(getattr(s, "def"))
        elif ptype == "int":
            default = int(getattr(s, "def"))
        else:
            default = float(getattr(s, "def"))
        choices = tuple(c for c in _pystr(s.choices).split("|") if c) if s.choices != ffi.NULL else ()
        rows.append(ParamSpec(name=_pystr(s.name), type=ptype, unit=_pystr(s.unit),
                              default=default, min=float(s.min), max=float(s.max),
                              min_open=bool(s.min_open), max_open=bool(s.max_open),
                              choices=choices, doc=_pystr(s.doc)))
    return rows
