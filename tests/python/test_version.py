"""Version check between the header pywear was compiled against and the loaded library."""

import re

import pywear
from pywear import _wear_cffi


def test_versions_agree():
    lib = _wear_cffi.lib
    header = (lib.WEAR_VERSION_MAJOR, lib.WEAR_VERSION_MINOR, lib.WEAR_VERSION_PATCH)
    # wear_version_number() is defined as 10000*major + 100*minor + patch (wear.h).
    assert lib.wear_version_number() == 10000 * header[0] + 100 * header[1] + header[2]
    assert pywear.__version__ == "%d.%d.%d" % header
    assert pywear.library_version == pywear.__version__
    assert re.fullmatch(r"\d+\.\d+\.\d+", pywear.__version__)


def test_mismatch_message_names_both_versions():
    assert pywear._version_mismatch((0, 1, 0), 100, "0.1.0") is None
    msg = pywear._version_mismatch((0, 1, 0), 10203, "1.2.3")
    assert "0.1.0" in msg and "1.2.3" in msg and "10203" in msg


def test_errors_map_every_status():
    lib = _wear_cffi.lib
    seen = set()
    for status in range(1, lib.WEAR_STATUS_COUNT):
        cls = pywear.errors.error_for_status(status)
        assert issubclass(cls, pywear.WearError)
        assert cls.status == status
        seen.add(cls)
    assert len(seen) == lib.WEAR_STATUS_COUNT - 1   # one class per code
    for cls in (pywear.ArgumentError, pywear.RangeError, pywear.UnknownKeyError,
                pywear.FormatError):
        assert issubclass(cls, ValueError)
    assert issubclass(pywear.UnknownKeyError, KeyError)
    assert issubclass(pywear.WearIOError, OSError)
    assert issubclass(pywear.NotBuiltError, pywear.PluginError)
    err = pywear.UnknownKeyError("no such key 'x'")
    assert str(err) == "no such key 'x'"           # not KeyError's repr-quoting
    assert err.code == "WEAR_ERR_KEY"


def test_c_error_carries_origin():
    try:
        pywear.Mesh.box([0, 0, 0], [1, 1, 1], [0, 1, 1])
    except pywear.RangeError as exc:
        # "message (file:line:function)" from the context
        assert "n[0] = 0" in str(exc)
        assert re.search(r"\(\w+\.c:\d+:\w+\)", str(exc))
    else:
        raise AssertionError("n = 0 cells accepted")
