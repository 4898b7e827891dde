"""Exceptions: one WearError subclass per libwear status code.

Every C call that returns a status goes through :func:`_check`, which raises the subclass for
that code with the context's message ("message (file:line:function)").  Errors about the
caller's input are also ``ValueError`` subclasses (argument, range, key, format, mesh), so code
that does not know pywear can still catch them; an unknown key is also a ``KeyError`` so that
mapping helpers such as ``Material.get`` behave as for a dict.
"""

from ._wear_cffi import ffi, lib

__all__ = [
    "WearError", "ArgumentError", "RangeError", "UnknownKeyError", "WearMemoryError",
    "WearIOError", "FormatError", "PluginError", "NotBuiltError", "StateError", "MeshError",
    "SolverError", "DependencyError", "CancelledError", "StaleViewError", "VersionError",
    "error_for_status",
]


class WearError(Exception):
    """Base of every error raised by pywear for a libwear status code.

    Attributes: ``status`` (the integer code), ``code`` (its name, ``"WEAR_ERR_RANGE"``) and
    ``message`` (the text, with the C origin when the error came from the library).
    """

    status = None  # set on each subclass

    def __init__(self, message="", status=None):
        if status is None:
            status = type(self).status
        super().__init__(message)
        self.message = message
        self.status = status

    @property
    def code(self):
        if self.status is None:
            return "WEAR_ERR"
        return ffi.string(lib.wear_status_name(self.status)).decode("utf-8", "replace")

    def __str__(self):  # KeyError and OSError would otherwise format the message their way
        return self.message


class ArgumentError(WearError, ValueError):
    """A bad argument: wrong type, wrong size, NULL (WEAR_ERR_ARGUMENT)."""
    status = lib.WEAR_ERR_ARGUMENT


class RangeError(WearError, ValueError):
    """A value outside its allowed range (WEAR_ERR_RANGE)."""
    status = lib.WEAR_ERR_RANGE


class UnknownKeyError(WearError, ValueError, KeyError):
    """An unknown name: parameter, field, effect, region, material, scene-file key
    (WEAR_ERR_KEY)."""
    status = lib.WEAR_ERR_KEY


class WearMemoryError(WearError, MemoryError):
    """An allocation failed in the library (WEAR_ERR_MEMORY)."""
    status = lib.WEAR_ERR_MEMORY


class WearIOError(WearError, OSError):
    """A file could not be opened, read or written (WEAR_ERR_IO)."""
    status = lib.WEAR_ERR_IO


class FormatError(WearError, ValueError):
    """A malformed file or text: TOML, HDF5 layout (WEAR_ERR_FORMAT).

    For TOML, ``lineno`` and ``colno`` give the position when known (else None)."""
    status = lib.WEAR_ERR_FORMAT

    def __init__(self, message="", status=None, lineno=None, colno=None):
        super().__init__(message, status)
        self.lineno = lineno
        self.colno = colno


class PluginError(WearError):
    """A plugin could not be found or loaded, or misbehaved (WEAR_ERR_PLUGIN)."""
    status = lib.WEAR_ERR_PLUGIN


class NotBuiltError(PluginError):
    """A known plugin left out of this build; the message says how to enable it
    (WEAR_ERR_NOT_BUILT)."""
    status = lib.WEAR_ERR_NOT_BUILT


class StateError(WearError, RuntimeError):
    """A call in the wrong phase, e.g. step before setup (WEAR_ERR_STATE)."""
    status = lib.WEAR_ERR_STATE


class MeshError(WearError, ValueError):
    """An invalid mesh: inverted or degenerate element, bad index (WEAR_ERR_MESH)."""
    status = lib.WEAR_ERR_MESH


class SolverError(WearError, RuntimeError):
    """A numerical solver failed (WEAR_ERR_SOLVER)."""
    status = lib.WEAR_ERR_SOLVER


class DependencyError(WearError):
    """Effect ordering failed: a field nobody provides, or a cycle (WEAR_ERR_DEPENDENCY)."""
    status = lib.WEAR_ERR_DEPENDENCY


class CancelledError(WearError):
    """The observer asked to stop (WEAR_ERR_CANCELLED)."""
    status = lib.WEAR_ERR_CANCELLED


class StaleViewError(WearError):
    """A view or handle made stale by remeshing, resizing or closing (WEAR_ERR_STALE)."""
    status = lib.WEAR_ERR_STALE


class VersionError(WearError):
    """A version or ABI mismatch (WEAR_ERR_VERSION)."""
    status = lib.WEAR_ERR_VERSION


_BY_STATUS = {cls.status: cls for cls in (
    ArgumentError, RangeError, UnknownKeyError, WearMemoryError, WearIOError, FormatError,
    PluginError, NotBuiltError, StateError, MeshError, SolverError, DependencyError,
    CancelledError, StaleViewError, VersionError)}


def error_for_status(status):
    """The WearError subclass raised for a status code (WearError for an unknown code)."""
    return _BY_STATUS.get(status, WearError)


def _raw_ctx(ctx):
    """A WearCtx* from a Context, a cdata pointer or None."""
    if ctx is None:
        return ffi.NULL
    ptr = getattr(ctx, "ptr", ctx)
    return ptr


def _check(ctx, status):
    """Raise the WearError subclass for status, with the context's last message.

    ctx is a :class:`pywear.Context`, a ``WearCtx *`` or None.  Returns None for WEAR_OK."""
    if status == lib.WEAR_OK:
        return
    raise _make_error(ctx, status)


def _make_error(ctx, status):
    ptr = _raw_ctx(ctx)
    message = ""
    if ptr != ffi.NULL:
        message = ffi.string(lib.wear_ctx_last_error(ptr)).decode("utf-8", "replace")
    if not message:
        generic = lib.wear_status_message(status)
        message = ffi.string(generic).decode("utf-8", "replace") if generic != ffi.NULL else ""
        message = message or f"libwear status {status}"
    return error_for_status(status)(message, status)
