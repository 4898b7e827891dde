"""Tetrahedral meshes (WearMesh): generators, numpy views, meshio conversion.

A Mesh created in Python owns its WearMesh.  Giving it to a scene (``scene.set_mesh(mesh)``)
hands the C object over to the scene, and the Python Mesh becomes a borrowed handle of the
scene's mesh: it stays usable while that mesh is the scene's current one and raises
StaleViewError once the scene replaces it.  Node ordering of 10-node tets is VTK's (corners,
then edges 01 12 20 03 13 23), which is also what meshio uses.
"""

import numpy as np

from ._context import _cstr, _pystr, context
from ._wear_cffi import ffi, lib
from .errors import ArgumentError, MeshError, StaleViewError, UnknownKeyError, _check
from .field import MeshArrayView, MeshGuard, make_view

__all__ = ["Mesh"]


def _destroy_mesh(ptr):
    lib.wear_mesh_destroy(ffi.new("WearMesh **", ptr))


def _vec3(value, what, kind=float):
    arr = np.asarray(value, dtype=float)
    if arr.ndim == 0:
        arr = np.full(3, float(arr))
    if arr.shape != (3,):
        raise ArgumentError(f"{what} must be 3 numbers, got shape {arr.shape}")
    if kind is int:
        if not np.all(np.isfinite(arr)) or np.any(arr != np.round(arr)):
            raise ArgumentError(f"{what} must be 3 integers, got {value!r}")
        return [int(x) for x in arr]
    return [float(x) for x in arr]


def _index_array(value, what, ncols_allowed, nnodes):
    try:
        arr = np.asarray(value)
    except Exception as exc:
        raise ArgumentError(f"{what}: not an array ({exc})") from None
    if arr.size == 0:
        arr = arr.reshape(0, ncols_allowed[0])
    if arr.ndim != 2 or arr.shape[1] not in ncols_allowed:
        cols = " or ".join(str(c) for c in ncols_allowed)
        raise ArgumentError(f"{what} must have shape (n, {cols}), got {arr.shape}")
    if arr.dtype.kind not in "iu":
        if arr.dtype.kind == "f" and np.all(arr == np.round(arr)):
            arr = arr.astype(np.int64)
        else:
            raise ArgumentError(f"{what} must hold integer node indices, got dtype {arr.dtype}")
    arr = np.ascontiguousarray(arr, dtype=np.int64)
    if arr.size and (arr.min() < 0 or arr.max() >= nnodes):
        bad = int(arr.min()) if arr.min() < 0 else int(arr.max())
        raise MeshError(f"{what}: node index {bad} outside 0..{nnodes - 1}")
    return arr


class Mesh:
    """A tetrahedral mesh with boundary triangles in named regions."""

    def __init__(self, _ptr=None, _ctx=None):
        self._ctx = _ctx or context()
        if _ptr is None:
            out = ffi.new("WearMesh **")
            _check(self._ctx, lib.wear_mesh_create(self._ctx.ptr, out))
            _ptr = out[0]
        self._ptr = ffi.gc(_ptr, _destroy_mesh)
        self._scene = None        # set when borrowed from a scene
        self._serial = None
        self._generation = None

    # ---- construction ----------------------------------------------------------------------
    @classmethod
    def _from_out(cls, ctx, status, out):
        if status != lib.WEAR_OK:
            if out[0] != ffi.NULL:
                _destroy_mesh(out[0])
            _check(ctx, status)
        return cls(_ptr=out[0], _ctx=ctx)

    @classmethod
    def box(cls, lo, hi, n, order=1):
        """The box [lo, hi] (m) with n = (nx, ny, nz) cells, each split into 6 tets; regions
        xmin xmax ymin ymax zmin zmax."""
        ctx = context()
        lo3, hi3 = _vec3(lo, "lo"), _vec3(hi, "hi")
        n3 = _vec3(n, "n", int)
        out = ffi.new("WearMesh **")
        status = lib.wear_mesh_box(ctx.ptr, lo3, hi3, n3, int(order), out)
        return cls._from_out(ctx, status, out)

    @classmethod
    def cylinder(cls, radius, length, nr, nz, order=1):
        """A cylinder about z from z=0 to length (m); regions side, bottom, top."""
        ctx = context()
        out = ffi.new("WearMesh **")
        status = lib.wear_mesh_cylinder(ctx.ptr, float(radius), float(length), int(nr), int(nz),
                                        int(order), out)
        return cls._from_out(ctx, status, out)

    @classmethod
    def from_arrays(cls, nodes, tets, tris=None, regions=None, region_names=None):
        """A mesh from numpy arrays (copied).

        nodes (n, 3) in m; tets (m, 4) or (m, 10), 0-based; tris (k, 3) boundary triangles
        with outward normals, and regions (k,) their region tags.  region_names maps tags to
        names (a dict, or a sequence indexed by tag); tags without a name become
        "region<tag>".  Without tris the boundary is extracted (region "boundary")."""
        mesh = cls()
        mesh._set_arrays(nodes, tets, tris, regions, region_names)
        return mesh

    def _set_arrays(self, nodes, tets, tris, regions, region_names):
        try:
            xyz = np.ascontiguousarray(nodes, dtype=np.float64)
        except (TypeError, ValueError) as exc:
            raise ArgumentError(f"nodes: not an array of numbers ({exc})") from None
        if xyz.ndim != 2 or xyz.shape[1] != 3:
            raise ArgumentError(f"nodes must have shape (n, 3), got {xyz.shape}")
        if not np.all(np.isfinite(xyz)):
            raise ArgumentError("nodes must be finite")
        nn = xyz.shape[0]
        conn = _index_array(tets, "tets", (4, 10), nn)
        ptr = self._raw()
        _check(self._ctx, lib.wear_mesh_set_nodes(ptr, nn, ffi.from_buffer("double[]", xyz)))
        _check(self._ctx, lib.wear_mesh_set_tets(ptr, conn.shape[0], conn.shape[1],
                                                 ffi.from_buffer("int64_t[]", conn)))
        if tris is None:
            if regions is not None:
                raise ArgumentError("regions given without tris")
            _check(self._ctx, lib.wear_mesh_extract_boundary(ptr))
        else:
            tri = _index_array(tris, "tris", (3,), nn)
            if regions is None:
                tags = np.zeros(tri.shape[0], dtype=np.int64)
                if region_names is None:
                    region_names = {0: "boundary"}
            else:
                tags = np.asarray(regions)
                if tags.shape != (tri.shape[0],) or (tags.size and tags.dtype.kind not in "iu"):
                    raise ArgumentError(
                        f"regions must be {tri.shape[0]} integer tags, got shape {tags.shape} "
                        f"dtype {tags.dtype}")
            names = {}
            if region_names is not None:
                if isinstance(region_names, dict):
                    items = region_names.items()
                else:
                    items = enumerate(region_names)
                for tag, name in items:
                    names[int(tag)] = str(name)
            ids = np.zeros(tags.shape[0], dtype=np.int32)
            for tag in np.unique(tags):
                name = names.get(int(tag), f"region{int(tag)}")
                rid = ffi.new("int32_t *")
                _check(self._ctx, lib.wear_mesh_add_region(ptr, _cstr(name, "region name"), rid))
                ids[tags == tag] = rid[0]
            _check(self._ctx, lib.wear_mesh_set_boundary(
                ptr, tri.shape[0], ffi.from_buffer("int64_t[]", tri),
                ffi.from_buffer("int32_t[]", ids)))

    @classmethod
    def from_meshio(cls, m, region_names=None):
        """A mesh from a meshio.Mesh: its tetra or tetra10 cells, and its triangle (or
        triangle6) cells as the boundary with regions from cell data "gmsh:physical" or
        "region".  Names come from region_names ({tag: name}) or the mesh's field_data (as
        Gmsh writes physical names).  Without triangles the boundary is extracted."""
        tets, tris, tags = [], [], []
        tet_type = None
        for i, block in enumerate(m.cells):
            ctype, data = block.type, np.asarray(block.data)
            if ctype in ("tetra", "tetra10"):
                if tet_type not in (None, ctype):
                    raise MeshError("mesh mixes tetra and tetra10 cells")
                tet_type = ctype
                tets.append(data)
            elif ctype in ("triangle", "triangle6"):
                tris.append(data[:, :3])
                tag = None
                for key in ("gmsh:physical", "region"):
                    if key in m.cell_data:
                        tag = np.asarray(m.cell_data[key][i]).reshape(-1)
                        break
                tags.append(tag if tag is not None else np.zeros(len(data), dtype=np.int64))
        if not tets:
            kinds = sorted({b.type for b in m.cells})
            raise MeshError(f"no tetra or tetra10 cells in the mesh (cells: {', '.join(kinds) or 'none'})")
        names = {}
        for name, value in (getattr(m, "field_data", None) or {}).items():
            value = np.asarray(value).reshape(-1)
            if value.size >= 2 and int(value[1]) == 2:
                names[int(value[0])] = name
        if region_names:
            names.update({int(k): str(v) for k, v in dict(region_names).items()})
        if tris:
            tri = np.concatenate(tris)
            tag = np.concatenate(tags).astype(np.int64)
            return cls.from_arrays(m.points[:, :3] if m.points.shape[1] >= 3 else m.points,
                                   np.concatenate(tets), tri, tag, names or None)
        return cls.from_arrays(m.points, np.concatenate(tets))

    def to_meshio(self):
        """A meshio.Mesh: points, tetra/tetra10 cells and triangle cells, with cell data
        "region" (tets: -1) and the region names in field_data as Gmsh does ({name: [id, 2]})."""
        import meshio
        tets = self.tets.copy()
        tris = self.tris.copy()
        cells = [("tetra" if tets.shape[1] == 4 else "tetra10", tets), ("triangle", tris)]
        region = [np.full(len(tets), -1, dtype=np.int32), self.tri_regions.copy()]
        field_data = {name: np.array([rid, 2]) for name, rid in self.regions.items()}
        return meshio.Mesh(self.nodes.copy(), cells, cell_data={"region": region},
                           field_data=field_data)

    def copy(self):
        """An independent Mesh with the same nodes, tets, boundary and region names."""
        names = {rid: name for name, rid in self.regions.items()}
        return Mesh.from_arrays(self.nodes.copy(), self.tets.copy(), self.tris.copy(),
                                self.tri_regions.copy(), names)

    # ---- ownership --------------------------------------------------------------------------
    def _ptr_and_reason(self):
        """(pointer, None) while the handle is valid, else (None, why)."""
        ptr = self._ptr
        if ptr is None:
            return None, "the mesh was closed"
        scene = self._scene
        if scene is None:
            return ptr, None
        sptr = scene._ptr_or_none()
        if sptr is None:
            return None, "its scene was closed"
        if (lib.wear_scene_mesh(sptr) != ptr or scene._mesh_serial != self._serial
                or int(lib.wear_mesh_generation(ptr)) != self._generation):
            return None, "the scene's mesh was replaced"
        return ptr, None

    def _raw(self):
        ptr, reason = self._ptr_and_reason()
        if ptr is None:
            raise StaleViewError(f"mesh handle is stale: {reason}; use scene.mesh again")
        return ptr

    def _owned(self, what):
        if self._scene is not None:
            raise ArgumentError(f"cannot {what} a mesh that belongs to a scene; change it before "
                                "scene.set_mesh() or work on mesh.copy()")
        return self._raw()

    def _give_to(self, scene):
        """Hand the WearMesh to scene (called by Scene.set_mesh)."""
        if self._scene is not None:
            raise ArgumentError("this mesh already belongs to a scene; pass mesh.copy()")
        ptr = self._raw()
        pp = ffi.new("WearMesh **", ptr)
        status = lib.wear_scene_set_mesh(scene._ptr_checked(), pp)
        if pp[0] == ffi.NULL:
            # The scene owns it now (or destroyed it on failure): never free it from here.
            ffi.gc(self._ptr, None)
            if status == lib.WEAR_OK:
                self._borrow(scene, ptr)
            else:
                self._ptr = None
        _check(scene._ctx, status)

    def _borrow(self, scene, ptr):
        self._ptr = ptr
        self._scene = scene
        self._serial = scene._mesh_serial
        self._generation = int(lib.wear_mesh_generation(ptr))

    @classmethod
    def _borrowed(cls, scene, ptr):
        self = cls.__new__(cls)
        self._ctx = scene._ctx
        self._ptr = None
        self._borrow(scene, ptr)
        return self

    @property
    def owner(self):
        """The Scene this mesh belongs to, or None for a mesh of its own."""
        return self._scene

    def close(self):
        """Free the mesh now (a mesh owned by a scene is only released by this handle)."""
        ptr = self._ptr
        self._ptr = None
        if ptr is not None and self._scene is None:
            ffi.gc(ptr, None)
            _destroy_mesh(ptr)
        self._scene = None

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    # ---- queries ---------------------------------------------------------------------------
    @property
    def node_count(self):
        return int(lib.wear_mesh_node_count(self._raw()))

    @property
    def tet_count(self):
        return int(lib.wear_mesh_tet_count(self._raw()))

    @property
    def tri_count(self):
        return int(lib.wear_mesh_tri_count(self._raw()))

    @property
    def nodes_per_tet(self):
        return int(lib.wear_mesh_nodes_per_tet(self._raw()))

    @property
    def order(self):
        """1 for 4-node tets, 2 for 10-node tets."""
        return 2 if self.nodes_per_tet == 10 else 1

    @property
    def generation(self):
        return int(lib.wear_mesh_generation(self._raw()))

    def _view(self, name, ptr, ctype, dtype, shape, writeable):
        guard = MeshGuard(self, name, int(lib.wear_mesh_generation(self._raw())))
        return make_view(MeshArrayView, guard, ptr, ctype, dtype, shape, writeable)

    @property
    def nodes(self):
        """Node coordinates (n, 3) in m: a writable zero-copy view."""
        ptr = self._raw()
        return self._view("nodes", lib.wear_mesh_nodes(ptr), "double", np.float64,
                          (int(lib.wear_mesh_node_count(ptr)), 3), True)

    @property
    def tets(self):
        """Connectivity (m, 4 or 10), 0-based: a read-only zero-copy view."""
        ptr = self._raw()
        return self._view("tets", lib.wear_mesh_tets(ptr), "int64_t", np.int64,
                          (int(lib.wear_mesh_tet_count(ptr)), int(lib.wear_mesh_nodes_per_tet(ptr))),
                          False)

    @property
    def tris(self):
        """Boundary triangles (k, 3): a read-only zero-copy view."""
        ptr = self._raw()
        return self._view("tris", lib.wear_mesh_tris(ptr), "int64_t", np.int64,
                          (int(lib.wear_mesh_tri_count(ptr)), 3), False)

    @property
    def tri_regions(self):
        """Region id of each boundary triangle (k,): a read-only zero-copy view."""
        ptr = self._raw()
        return self._view("tri_regions", lib.wear_mesh_tri_regions(ptr), "int32_t", np.int32,
                          (int(lib.wear_mesh_tri_count(ptr)),), False)

    @property
    def regions(self):
        """{region name: id} in id order."""
        ptr = self._raw()
        return {_pystr(lib.wear_mesh_region_name(ptr, i)): i
                for i in range(int(lib.wear_mesh_region_count(ptr)))}

    def region_id(self, name):
        out = ffi.new("int32_t *")
        _check(self._ctx, lib.wear_mesh_region_id(self._raw(), _cstr(name, "region name"), out))
        return int(out[0])

    def quality(self):
        """Element quality: a dict of the WearMeshQuality fields."""
        q = ffi.new("WearMeshQuality *")
        _check(self._ctx, lib.wear_mesh_quality(self._raw(), q))
        return {name: (int(getattr(q, name)) if name.startswith("n") else float(getattr(q, name)))
                for name in ("ntets", "ninverted", "ndegenerate", "min_volume", "max_volume",
                             "min_dihedral_deg", "max_dihedral_deg", "max_aspect_ratio",
                             "mean_aspect_ratio")}

    def check(self):
        """Raise MeshError naming the first inverted or degenerate tet or bad index."""
        _check(self._ctx, lib.wear_mesh_check(self._raw()))

    def volume(self):
        """Total volume in m^3."""
        out = ffi.new("double *")
        _check(self._ctx, lib.wear_mesh_volume(self._raw(), out))
        return float(out[0])

    def area(self, region=None):
        """Boundary area in m^2 of one region (name or id), or of the whole boundary."""
        if region is None:
            rid = -1
        elif isinstance(region, str):
            rid = self.region_id(region)
        elif isinstance(region, (int, np.integer)) and not isinstance(region, bool):
            rid = int(region)
            if rid < 0:
                raise UnknownKeyError(f"region id {rid}: ids start at 0 (None means all)")
        else:
            raise ArgumentError(f"region must be a name, an id or None, not {type(region).__name__}")
        out = ffi.new("double *")
        _check(self._ctx, lib.wear_mesh_area(self._raw(), rid, out))
        return float(out[0])

    # ---- changes (own meshes only) -----------------------------------------------------------
    def extract_boundary(self):
        """Replace the boundary by the faces used by one tet (region "boundary")."""
        _check(self._ctx, lib.wear_mesh_extract_boundary(self._owned("change")))

    def make_quadratic(self):
        """Add midside nodes (4-node to 10-node tets)."""
        _check(self._ctx, lib.wear_mesh_make_quadratic(self._owned("change")))

    def __repr__(self):
        ptr, reason = self._ptr_and_reason()
        if ptr is None:
            return f"<Mesh: stale, {reason}>"
        return (f"<Mesh nodes={int(lib.wear_mesh_node_count(ptr))} "
                f"tets={int(lib.wear_mesh_tet_count(ptr))} "
                f"tris={int(lib.wear_mesh_tri_count(ptr))} "
                f"order={2 if lib.wear_mesh_nodes_per_tet(ptr) == 10 else 1}"
                f"{' (in a scene)' if self._scene is not None else ''}>")
