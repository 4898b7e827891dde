"""Generate the cffi source of pywear's extension from wear.h (run by Meson, never at import).

    python _ffi_build.py path/to/wear.h path/to/_wear_cffi.c

Out-of-line API mode: the C file this writes is compiled by Meson into ``pywear._wear_cffi``
and linked against libwear, so the compiler checks every declaration against the real header.
The cdef is the text of wear.h itself with what cffi's parser does not take removed:
preprocessor lines (except ``#define NAME <integer>``), the ``extern "C"`` braces of the
``__cplusplus`` guards and any ``__attribute__((...))``.
"""

import re
import sys

import cffi

# Python callbacks the library calls back into (see pywear/_context.py and pywear/scene.py).
CALLBACKS = """
extern "Python" void _pywear_log(void *user, int level, const char *message);
extern "Python" int _pywear_observer(void *user, WearScene *scene, int64_t step);
"""

_DEFINE_INT = re.compile(r"^\s*#\s*define\s+([A-Za-z_]\w*)\s+(-?(?:0[xX][0-9a-fA-F]+|\d+))[uUlL]*\s*(?:/\*.*\*/)?\s*$")


def _strip_attributes(text):
    """Remove __attribute__((...)) with balanced parentheses."""
    out = []
    i = 0
    key = "__attribute__"
    while True:
        j = text.find(key, i)
        if j < 0:
            out.append(text[i:])
            break
        out.append(text[i:j])
        k = j + len(key)
        while k < len(text) and text[k].isspace():
            k += 1
        if k >= len(text) or text[k] != "(":
            raise SystemExit(f"_ffi_build: malformed __attribute__ at offset {j}")
        depth = 0
        while k < len(text):
            if text[k] == "(":
                depth += 1
            elif text[k] == ")":
                depth -= 1
                if depth == 0:
                    k += 1
                    break
            k += 1
        i = k
    return "".join(out)


def cdef_from_header(text):
    """Turn the text of wear.h into something cffi.FFI.cdef accepts."""
    # Join continued preprocessor lines first so that a multi-line macro is dropped whole.
    text = re.sub(r"\\\n", " ", text)
    lines = []
    skip_depth = 0   # inside #ifdef __cplusplus ... #endif
    depth = 0        # conditional nesting
    for line in text.splitlines():
        stripped = line.strip()
        if stripped.startswith("#"):
            directive = stripped[1:].strip()
            if directive.startswith(("if", "ifdef", "ifndef")):
                depth += 1
                if skip_depth == 0 and re.match(r"ifdef\s+__cplusplus\b|if\s+defined\s*\(?\s*__cplusplus", directive):
                    skip_depth = depth
            elif directive.startswith("endif"):
                if skip_depth == depth:
                    skip_depth = 0
                depth -= 1
            elif skip_depth == 0:
                m = _DEFINE_INT.match(line)
                if m:
                    lines.append(f"#define {m.group(1)} {m.group(2)}")
            continue
        if skip_depth:
            continue
        lines.append(line)
    return _strip_attributes("\n".join(lines)) + "\n"


def make_ffi(header_text):
    ffi = cffi.FFI()
    ffi.cdef(cdef_from_header(header_text) + CALLBACKS)
    ffi.set_source("pywear._wear_cffi", "#include <wear/wear.h>")
    return ffi


def main(argv):
    if len(argv) != 3:
        raise SystemExit("usage: _ffi_build.py WEAR_H OUTPUT_C")
    with open(argv[1], encoding="utf-8") as f:
        ffi = make_ffi(f.read())
    ffi.emit_c_code(argv[2])


if __name__ == "__main__":
    main(sys.argv)
