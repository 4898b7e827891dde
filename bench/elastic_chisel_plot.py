#!/usr/bin/env python3
"""Plot bench/elastic_chisel.sh's CSV (the real chisel's rows `chisel_file`): error of the tip
displacement and of von Mises at the probe against the wall time of the first step and against
peak memory, P1 red, P2 blue.  The panels are bench/elastic_plot.py's, plain SVG.

usage: elastic_chisel_plot.py elastic_chisel.csv out.svg
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import elastic_plot  # noqa: E402  (the sibling script's panels)

elastic_plot.PANELS = [
    ("chisel_file", "err1", "chisel: |error| of the mean tip displacement"),
    ("chisel_file", "err2", "chisel: |error| of von Mises at the probe"),
    ("chisel_file", "err1", "chisel: |error| of tip displacement vs memory", "maxrss_kB"),
    ("chisel_file", "err2", "chisel: |error| of von Mises vs memory", "maxrss_kB"),
]

if __name__ == "__main__":
    elastic_plot.main()
