"""The elastic effect from Python, through the scene path the DEM uses: per-triangle forces on a
surface made from the mesh, mapped onto the mesh by the effect.  Skipped where the plugin is not
built (CHOLMOD missing)."""

import numpy as np
import pytest

import pywear
from plugin_marks import needs_plugin


pytestmark = needs_plugin("elastic")


def _bar_scene():
    scene = pywear.Scene()
    scene.set_mesh(pywear.Mesh.box([0, 0, 0], [1.0, 0.1, 0.1], (6, 2, 2)))
    return scene


def _tri_geometry(surface):
    x = np.asarray(surface.nodes)[np.asarray(surface.tris)]
    centroid = x.mean(axis=1)
    area = 0.5 * np.linalg.norm(np.cross(x[:, 1] - x[:, 0], x[:, 2] - x[:, 0]), axis=1)
    return centroid, area


def test_surface_forces_conserve_force_and_moment():
    with _bar_scene() as scene:
        tool = scene.surface_from_mesh("tool", "xmax,zmax")
        force = scene.add_field("contact_force", "N", "surface", 3, surface="tool")
        k = np.arange(tool.tri_count)
        F = np.stack([1e3 * np.sin(k + 1.0), 1e3 * np.cos(2.0 * k), 300.0 * (k % 3) - 250], 1)
        force[:] = F
        scene.add_effect("elastic", order=2, fixed="xmin", force_field="contact_force")
        scene.step()
        s = scene.series("elastic")
        c, _ = _tri_geometry(tool)
        want_f, want_m = F.sum(0), np.cross(c, F).sum(0)
        got_f = np.array([s[f"field_force_{a}[N]"][-1] for a in "xyz"])
        got_m = np.array([s[f"field_moment_{a}[N m]"][-1] for a in "xyz"])
        # exact by construction (shape functions sum to one, moment corrected): round-off of
        # sums over ~70 triangles
        scale_f = np.abs(F).sum()
        scale_m = (np.linalg.norm(F, axis=1) * np.linalg.norm(c, axis=1)).sum()
        np.testing.assert_allclose(got_f, want_f, rtol=0, atol=1e-13 * scale_f)
        np.testing.assert_allclose(got_m, want_m, rtol=0, atol=1e-13 * scale_m)


def test_surface_forces_equal_the_traction_on_p1():
    # 3-node faces at the centroid: 1/3 of the force on each corner, which is the consistent
    # load of a uniform traction, so traction x area per triangle gives the traction's answer
    t = np.array([1e5, 2e5, -1e6])
    u = []
    for mode in ("traction", "surface"):
        with _bar_scene() as scene:
            params = dict(order=1, fixed="xmin")
            if mode == "traction":
                params["traction"] = "xmax: 1e5, 2e5, -1e6"
            else:
                tool = scene.surface_from_mesh("tool", "xmax")
                force = scene.add_field("contact_force", "N", "surface", 3, surface="tool")
                _, area = _tri_geometry(tool)
                force[:] = area[:, None] * t[None, :]
                params["force_field"] = "contact_force"
            scene.add_effect("elastic", **params)
            scene.step()
            u.append(np.array(scene.field("displacement")))
    scale = np.abs(u[0]).max()
    np.testing.assert_allclose(u[1], u[0], rtol=0, atol=1e-12 * scale)  # round-off


def test_surface_off_the_body_is_refused():
    with _bar_scene() as scene:
        scene.add_surface("tool", [[1.01, 0.02, 0.02], [1.01, 0.08, 0.02], [1.01, 0.02, 0.08]],
                          [[0, 1, 2]])
        force = scene.add_field("contact_force", "N", "surface", 3, surface="tool")
        force[0] = [0, 0, -100]
        scene.add_effect("elastic", fixed="xmin", force_field="contact_force")
        with pytest.raises(pywear.WearError, match="0.01 m from the mesh boundary"):
            scene.step()
