"""Materials from data/materials (written by the lead; skipped with a reason if absent)."""

import os

import numpy as np
import pytest

import pywear

DATA = os.environ.get("WEAR_DATA_PATH", "")


def need(relpath):
    path = os.path.join(DATA, relpath)
    if not os.path.exists(path):
        pytest.skip(f"data file {path} not written yet")


def test_25crmo4_carbon_in_en10083_range():
    need("materials/steel/25CrMo4.toml")
    steel = pywear.materials.load("steel", "25CrMo4")
    assert steel.name == "25CrMo4" and steel.kind == "steel"
    # EN 10083-3 cast analysis: C 0.22-0.29 wt%
    assert 0.22 <= steel["composition.C"] <= 0.29
    assert steel.unit("composition.C") == "wt%"
    table = steel["thermal.conductivity.value"]
    assert isinstance(table, np.ndarray) and table.ndim == 1 and table.size > 1
    assert "composition.C" in steel.keys() and len(steel) == len(steel.keys())
    assert steel.get("no.such.key") is None          # a Mapping: unknown key -> KeyError


def test_seed001_soil_density():
    need("materials/soil/seed001_soil.toml")
    soil = pywear.materials.load("soil", "seed001_soil")
    # seed 001 Table 2: particle density 2550 kg/m^3 (an exact value from the source)
    assert soil["density"] == 2550.0
    assert soil.unit("density") in ("kg/m^3", "kg/m3")


def test_available_and_load_file():
    need("materials/steel/25CrMo4.toml")
    found = pywear.materials.available()
    assert "25CrMo4" in found["steel"]
    assert pywear.materials.available("steel") == found["steel"]
    m = pywear.materials.load_file(os.path.join(DATA, "materials", "steel", "25CrMo4.toml"))
    assert m["composition.C"] == pywear.materials.load("steel", "25CrMo4")["composition.C"]


def test_unknown_material():
    with pytest.raises(pywear.WearError):
        pywear.materials.load("steel", "unobtainium")
