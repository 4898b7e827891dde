"""The libwear context: one per thread (and per process), created lazily.

A ``WearCtx`` holds the error state, the log sink and the plugin registry; the library has no
global state, so each thread and each worker process gets its own.  Objects created from a
context keep a counted reference to it on the C side, so no destructor here depends on the
order in which Python finalises objects.

C log messages go to ``logging.getLogger("pywear")``.  The C side filters by a minimum level,
taken from that logger's effective level when the context is created and again whenever a
Scene is created or :func:`pywear.sync_log_level` is called.
"""

import importlib.resources
import logging
import os
import pathlib
import threading

from ._wear_cffi import ffi, lib
from .errors import ArgumentError, _check, error_for_status

logger = logging.getLogger("pywear")


# ---- strings ----------------------------------------------------------------------------------
def _cstr(value, what="string"):
    """bytes for a char* argument: UTF-8, refusing NUL characters (C would truncate)."""
    if isinstance(value, bytes):
        data = value
    elif isinstance(value, str):
        try:
            data = value.encode("utf-8")
        except UnicodeEncodeError as exc:
            raise ArgumentError(f"{what} {value!r} is not valid text: {exc}") from None
    else:
        raise ArgumentError(f"{what} must be a string, not {type(value).__name__}")
    if b"\0" in data:
        raise ArgumentError(f"{what} {value!r} contains a NUL character")
    return data


def _cpath(path, what="path"):
    """bytes for a file-name argument (os.fsencode of a str or os.PathLike)."""
    try:
        data = os.fsencode(os.fspath(path))
    except TypeError:
        raise ArgumentError(f"{what} must be a str or os.PathLike, not {type(path).__name__}") from None
    if b"\0" in data:
        raise ArgumentError(f"{what} {path!r} contains a NUL character")
    return data


def _pystr(ptr):
    """str from a const char* ("" for NULL)."""
    if ptr == ffi.NULL:
        return ""
    return ffi.string(ptr).decode("utf-8", "replace")


# ---- logging ----------------------------------------------------------------------------------
@ffi.def_extern()
def _pywear_log(user, level, message):
    # Called from C: must not raise (an exception here could not propagate anyway).
    try:
        logger.log(int(level), "%s", _pystr(message))
    except Exception:  # pragma: no cover - logging itself failed
        pass


def _c_log_level():
    level = logger.getEffectiveLevel()
    return lib.WEAR_LOG_DEBUG if level <= 0 else int(level)


# ---- context ----------------------------------------------------------------------------------
def _destroy_ctx(ptr):
    lib.wear_ctx_destroy(ffi.new("WearCtx **", ptr))


def _package_dir(name):
    """pywear/<name> when the package has one on disk (a wheel carries plugins/ and data/)."""
    try:
        path = importlib.resources.files("pywear") / name
    except Exception:  # pragma: no cover
        return None
    if isinstance(path, pathlib.Path) and path.is_dir():
        return str(path)
    return None


class Context:
    """A ``WearCtx``: error state, log sink, plugin registry and search paths.

    Use :func:`pywear.context` for the calling thread's context rather than creating one; a
    separate Context is only useful to isolate plugin registries (tests)."""

    def __init__(self):
        out = ffi.new("WearCtx **")
        status = lib.wear_ctx_create(out)
        if status != lib.WEAR_OK or out[0] == ffi.NULL:
            raise error_for_status(status)(
                f"wear_ctx_create failed: {_pystr(lib.wear_status_message(status))}", status)
        self.ptr = ffi.gc(out[0], _destroy_ctx)
        self.pid = os.getpid()
        self.sync_log_level()
        for name, add in (("plugins", self.add_plugin_dir), ("data", self.add_data_dir)):
            path = _package_dir(name)
            if path is not None:
                add(path)

    def check(self, status):
        """Raise the WearError for status (no-op for WEAR_OK)."""
        _check(self.ptr, status)

    def sync_log_level(self):
        """Set the C side's minimum log level from logging.getLogger('pywear')."""
        self.check(lib.wear_ctx_set_log(self.ptr, lib._pywear_log, ffi.NULL, _c_log_level()))

    def add_plugin_dir(self, path):
        """Search path for plugin modules, before WEAR_PLUGIN_PATH and the install directory."""
        self.check(lib.wear_ctx_add_plugin_dir(self.ptr, _cpath(path)))

    def add_data_dir(self, path):
        """Search path for data files, before WEAR_DATA_PATH and the install directory."""
        self.check(lib.wear_ctx_add_data_dir(self.ptr, _cpath(path)))

    def find_data(self, relpath):
        """The full path of a data file ("materials/steel/25CrMo4.toml"), or None."""
        buf = ffi.new("char[]", 4096)
        status = lib.wear_ctx_find_data(self.ptr, _cpath(relpath), buf, len(buf))
        if status != lib.WEAR_OK:
            lib.wear_ctx_clear_error(self.ptr)
            return None
        return os.fsdecode(ffi.string(buf))

    @property
    def loaded_count(self):
        """Number of plugin modules this context has opened so far."""
        return int(lib.wear_ctx_loaded_count(self.ptr))

    def last_error(self):
        return _pystr(lib.wear_ctx_last_error(self.ptr))


_local = threading.local()


def context():
    """The calling thread's Context (created on first use; a forked child gets a new one)."""
    ctx = getattr(_local, "ctx", None)
    if ctx is None or ctx.pid != os.getpid():
        ctx = Context()
        _local.ctx = ctx
    return ctx


def sync_log_level():
    """Pass the current level of logging.getLogger('pywear') to this thread's context."""
    context().sync_log_level()
