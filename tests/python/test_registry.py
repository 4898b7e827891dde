"""Plugin introspection through pywear.registry (what `pywear plugins` and
tools/gen_param_docs.py print)."""

import pytest

import pywear


def test_scan_lists_built_and_unbuilt(unbuilt_plugin):
    plugins = {p.name: p for p in pywear.registry.scan()}
    for name in ("probe", "fill", "decay"):
        assert plugins[name].built and plugins[name].path.endswith(f"wear-{name}.so")
    assert plugins[unbuilt_plugin].status.startswith("not built")
    assert plugins["decay"].clock == "time" and plugins["fill"].clock == "once"
    assert plugins["decay"].requires == ("@field",)
    assert plugins["fill"].provides == ("@field",)


def test_param_tables():
    rows = {p.name: p for p in pywear.registry.params("decay")}
    tau = rows["tau"]
    assert (tau.type, tau.unit, tau.default) == ("real", "s", 10.0)
    assert tau.min == 0.0 and tau.min_open and tau.range_text().startswith("(0, ")
    fill = {p.name: p for p in pywear.registry.params("fill")}
    assert fill["field"].required
    assert fill["location"].choices == ("node", "element", "face")
    assert fill["unit"].default == "1"


def test_info_of_unbuilt_plugin(unbuilt_plugin):
    with pytest.raises(pywear.NotBuiltError, match="not built"):
        pywear.registry.info(unbuilt_plugin)
