"""What the plot scripts share: their command line (CSV|- OUT.png [--title
TEXT]), matplotlib without a display, and the CSV rows.

begin() returns (plt, rows, title), or the exit code a script returns as it
is: 2 for a usage error (the usage line printed), 3 when matplotlib is missing
(the tessera commands report that as a note, the CSV being complete without
the plot).
"""
import csv
import io
import sys


def begin(argv, doc, default_title):
    if len(argv) < 3:
        print(doc.strip().splitlines()[2])
        return 2
    title = argv[argv.index("--title") + 1] if "--title" in argv[3:-1] else default_title
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("matplotlib is not installed (Debian: apt-get install python3-matplotlib)")
        return 3
    text = sys.stdin.read() if argv[1] == "-" else open(argv[1], encoding="utf-8").read()
    return plt, list(csv.DictReader(io.StringIO(text))), title
