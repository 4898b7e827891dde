"""pywear: Python front end of libwear (tool wear over a service life).

    import pywear
    with pywear.Scene.from_toml("demo.toml") as scene:
        scene.run(20, progress=True)
        T = scene.field("temperature")      # zero-copy numpy view
        scene.save("demo.h5")

The extension module (_wear_cffi) is compiled by Meson against wear.h; importing it with a
libwear of another version fails here instead of misbehaving later.
"""

try:
    from ._wear_cffi import ffi, lib
except ImportError as exc:  # pragma: no cover - depends on the installation
    raise ImportError(
        f"pywear: cannot load its compiled extension pywear._wear_cffi ({exc}); build the "
        "project with Meson (meson compile -C build) and put the build directory on "
        "PYTHONPATH, or install it with pip") from exc

_HEADER_VERSION = (lib.WEAR_VERSION_MAJOR, lib.WEAR_VERSION_MINOR, lib.WEAR_VERSION_PATCH)


def _version_mismatch(header, runtime, loaded):
    """The ImportError text when the header version (major, minor, patch) differs from the
    runtime wear_version_number(); None when they agree."""
    number = 10000 * header[0] + 100 * header[1] + header[2]
    if number == runtime:
        return None
    built = ".".join(str(v) for v in header)
    return (f"pywear was built against libwear {built} (wear.h) but the libwear it loaded is "
            f"{loaded} (wear_version_number() = {runtime}); rebuild pywear against the library "
            "it runs with, or fix the library search path")


def _check_library_version():
    loaded = ffi.string(lib.wear_version_string()).decode("utf-8", "replace")
    message = _version_mismatch(_HEADER_VERSION, int(lib.wear_version_number()), loaded)
    if message is not None:
        raise ImportError(message)


_check_library_version()

__version__ = ".".join(str(v) for v in _HEADER_VERSION)
#: version of the C library actually loaded (equal to __version__ once imported)
library_version = ffi.string(lib.wear_version_string()).decode("utf-8", "replace")

from .errors import (ArgumentError, CancelledError, DependencyError, FormatError,  # noqa: E402
                     MeshError, NotBuiltError, PluginError, RangeError, SolverError,
                     StaleViewError, StateError, UnknownKeyError, VersionError, WearError,
                     WearIOError, WearMemoryError)
from ._context import Context, context, sync_log_level  # noqa: E402
from .field import FieldView, GuardedArray, MeshArrayView, ParticleArrayView  # noqa: E402
from .mesh import Mesh  # noqa: E402
from .materials import Material  # noqa: E402
from . import materials  # noqa: E402
from .particles import Particles  # noqa: E402
from .surface import Surface  # noqa: E402
from .scene import Effect, Scene, Series  # noqa: E402
from . import dem  # noqa: E402
from . import geometry  # noqa: E402
from . import quench  # noqa: E402
from . import wear  # noqa: E402
from . import registry, scenefile  # noqa: E402


def plugins():
    """Every plugin on the plugin path plus the known ones left out of the build
    (pywear.registry.PluginInfo rows)."""
    return registry.scan()


__all__ = [
    "__version__", "library_version", "Context", "context", "sync_log_level",
    "Scene", "Effect", "Series", "Mesh", "Material", "materials", "Particles", "Surface",
    "FieldView", "GuardedArray", "MeshArrayView", "ParticleArrayView", "registry", "scenefile",
    "plugins", "WearError", "ArgumentError", "RangeError", "UnknownKeyError", "WearMemoryError",
    "WearIOError", "FormatError", "PluginError", "NotBuiltError", "StateError", "MeshError",
    "SolverError", "DependencyError", "CancelledError", "StaleViewError", "VersionError",
]
