"""python -m gisym batch SOURCE -o OUT [--scheduler ADDRESS] [--workers N] [--quiet] [detect options]

SOURCE: a directory of meshes (subfolders included) or a file listing one mesh a line. Each mesh
gets OUT/<stem>/ (what `gisym detect` writes); OUT/summary.csv and OUT/summary.parquet list every
mesh. Without --scheduler, a local Dask cluster of --workers processes (default: one per core);
with it, the Dask scheduler at ADDRESS (tcp://host:8786). Detect options as for `gisym detect`
(`gisym --help-all`). Exit status: 0 when every mesh is done, 1 when some failed, 2 usage error.
"""

import argparse
import sys

from . import _SPECS, batch


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m gisym", description=__doc__.split("\n\n")[1],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    commands = ap.add_subparsers(dest="command", required=True)
    run = commands.add_parser("batch", help="gisym detect on many meshes, with Dask",
                              description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    run.add_argument("source", help="a directory of meshes or a file listing them")
    run.add_argument("-o", "--output", required=True, help="output directory")
    run.add_argument("--scheduler", help="address of a running Dask scheduler (default: a local cluster)")
    run.add_argument("--workers", type=int, help="local cluster's worker processes (default: one per core)")
    run.add_argument("--quiet", action="store_true", help="no progress bar and no summary line")
    for key, (name, value_name, help_, default, _) in _SPECS.items():
        if value_name:
            run.add_argument("--" + name, dest=key, metavar=value_name, help="%s [%s]" % (help_, default))
        else:
            run.add_argument("--" + name, dest=key, action="store_true", default=None, help=help_)
    args = vars(ap.parse_args(argv))
    options = {k: v for k, v in args.items() if k in _SPECS and v is not None}
    try:
        table = batch(args["source"], args["output"], scheduler=args["scheduler"], workers=args["workers"],
                      progress=False if args["quiet"] else None, **options)
    except (ValueError, TypeError, FileNotFoundError) as e:
        print("gisym: error: %s" % e, file=sys.stderr)
        return 2
    failed = int((table["status"] != "ok").sum())
    if not args["quiet"]:
        print("%d of %d meshes done, %d failed; summary in %s/summary.csv" % (
            len(table) - failed, len(table), failed, args["output"]))
        for _, row in table[table["status"] != "ok"].iterrows():
            print("failed  %s: %s" % (row["mesh"], row["error"]))
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
