"""The ``pywear`` command.

    pywear run SCENE.toml [-o OUT.h5] [--steps N] [--no-progress]
    pywear plugins
    pywear show OUT.h5
    (-v / -vv before the subcommand: the library's info / debug log messages on stderr)

Exit status: 0 on success, 2 with the error message on stderr for any libwear error (a bad
scene file, a parameter out of range, a plugin not built, ...), 130 when interrupted.
"""

import argparse
import os
import sys

__all__ = ["main"]


def _error(message):
    print(f"pywear: error: {message}", file=sys.stderr)
    return 2


def _cmd_run(args):
    import pywear
    scene = pywear.scenefile.load_file(args.scene)
    with scene:
        steps = args.steps if args.steps is not None else scene.meta.get("steps")
        if steps is None:
            return _error(f"{args.scene}: no step count: give --steps N or [scene] steps")
        out = args.output or scene.meta.get("output")
        if not out:
            return _error(f"{args.scene}: no output file: give -o OUT.h5 or [scene] output")
        parent = os.path.dirname(os.path.abspath(out))
        if not os.path.isdir(parent):
            return _error(f"output directory {parent} does not exist")
        scene.setup()
        taken = scene.run(steps, progress=not args.no_progress)
        scene.save(out)
        base = os.path.splitext(out)[0]
        print(f"{scene.meta.get('name') or os.path.basename(args.scene)}: {taken} steps "
              f"-> {out} (+ {base}.xdmf)")
    return 0


def _cmd_plugins(args):
    import pywear
    for p in pywear.registry.scan():
        status = "built" if p.built else p.status
        version = p.version or "-"
        print(f"{p.name} {version} {status}  requires={','.join(p.requires)} "
              f"provides={','.join(p.provides)}")
    return 0


def _stats(view):
    import numpy as np
    arr = np.asarray(view)
    if arr.size == 0:
        return "empty"
    finite = arr[np.isfinite(arr)]
    if finite.size == 0:
        return "no finite values"
    return f"min {finite.min():.6g} max {finite.max():.6g}"


def _meta_line(path):
    """The versions line of a saved file's /meta, read by the library (wear_file_meta), so
    `show` needs no h5py.  Keys the file does not record are left out."""
    from pywear._context import _cpath, context, ffi, lib
    from pywear.errors import _check
    ctx = context()
    meta = ffi.new("WearFileMeta *")
    _check(ctx, lib.wear_file_meta(ctx.ptr, _cpath(path), meta))
    attrs = {}
    for key in ("wear_version", "hdf5_version", "format", "kind"):
        value = ffi.string(getattr(meta, key)).decode("utf-8", "replace")
        if value:
            attrs[key] = value
    return "meta: " + ", ".join(f"{k} {v}" for k, v in attrs.items())


def _cmd_show(args):
    import pywear
    path = args.file
    if not os.path.isfile(path):
        return _error(f"{path}: no such file")
    lines = [f"{path}"]
    scene = pywear.Scene.load(path)
    with scene:
        mesh = scene.mesh
        if mesh is None:
            lines.append("mesh: none")
        else:
            lines.append(f"mesh: {mesh.node_count} nodes, {mesh.tet_count} tets "
                         f"({mesh.nodes_per_tet}-node), {mesh.tri_count} boundary triangles, "
                         f"regions {', '.join(mesh.regions) or '-'}")
        names = scene.fields
        lines.append(f"fields: {len(names)}")
        for name in names:
            info = scene.field_info(name)
            view = scene.field(name)
            where = info["location"] + (f" of {info['surface']}" if info["surface"] else "")
            lines.append(f"  {name} [{info['unit']}] {where} shape {tuple(view.shape)} "
                         f"{_stats(view)}")
        series = scene.series_names
        lines.append(f"series: {len(series)}")
        for name in series:
            table = scene.series(name)
            nrows = len(next(iter(table.values()))) if table else 0
            lines.append(f"  {name}: {nrows} rows; columns {', '.join(table)}")
        effects = scene.effects
        lines.append(f"effects: {len(effects)}")
        for e in effects:
            lines.append(f"  {e.name} (plugin {e.plugin}) clock {e.clock:g}")
        lines.append(f"particles: {len(scene.particles)}")
        surfaces = scene.surfaces
        lines.append(f"surfaces: {len(surfaces)}"
                     + "".join(f"\n  {n}: {s.node_count} nodes, {s.tri_count} triangles"
                               for n, s in surfaces.items()))
        lines.append(f"steps: {scene.step_count}")
    lines.append(_meta_line(path))
    print("\n".join(lines))
    return 0


def _parser():
    import pywear
    parser = argparse.ArgumentParser(prog="pywear", description="libwear from the command line")
    parser.add_argument("-v", "--verbose", action="count", default=0,
                        help="show the library's log messages (-v info, -vv debug)")
    parser.add_argument("--version", action="version",
                        version=f"pywear {pywear.__version__} (libwear {pywear.library_version})")
    sub = parser.add_subparsers(dest="command", required=True)
    run = sub.add_parser("run", help="run a scene file and write the result (HDF5 + XDMF)")
    run.add_argument("scene", help="scene file (TOML)")
    run.add_argument("-o", "--output", help="output file (default: [scene] output)")
    run.add_argument("--steps", type=int, help="number of steps (default: [scene] steps)")
    run.add_argument("--no-progress", action="store_true", help="no progress bar")
    run.set_defaults(func=_cmd_run)
    plugins = sub.add_parser("plugins", help="list the plugins, built or not, with what they need")
    plugins.set_defaults(func=_cmd_plugins)
    show = sub.add_parser("show", help="summarise a file written by run, save or checkpoint")
    show.add_argument("file")
    show.set_defaults(func=_cmd_show)
    return parser


def main(argv=None):
    try:
        import pywear
    except ImportError as exc:
        return _error(str(exc))
    args = _parser().parse_args(argv)
    import logging
    level = {0: logging.WARNING, 1: logging.INFO}.get(args.verbose, logging.DEBUG)
    logging.basicConfig(format="pywear: %(levelname)s: %(message)s", level=level)
    logging.getLogger("pywear").setLevel(level)
    if getattr(args, "steps", None) is not None and args.steps < 0:
        return _error(f"--steps {args.steps}: must be >= 0")
    try:
        return args.func(args)
    except pywear.WearError as exc:
        return _error(str(exc))
    except KeyboardInterrupt:
        print("pywear: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:  # `pywear plugins | head`
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
