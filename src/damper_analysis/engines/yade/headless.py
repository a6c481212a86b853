"""Run a YADE script as `yade -n -x -j N script.py` does, without YADE's servers.

Run by the interpreter of YADE's launcher (Debian's python3), not the package's:
    python3 headless.py /usr/bin/yade-double -n -x -j N script.py
It imports nothing of damper_analysis.

YADE's launcher starts a TCP Python prompt (ports 9000+, a 6-letter cookie printed to its
log) and an XML-RPC info server (ports 21000+), both on every interface, only when it runs
as the main program (`if __name__ == "__main__"` before `yade.remote.runServers()`); run
as a module, the way YADE documents for using yade from another Python program (the
launcher under a `.py` name, imported), it parses the same options, sets the same
OpenMP threads, log levels and mpmath precision, imports the same names
(`from yade.utils import *`, ...), and neither listens nor opens a shell. This runs the
launcher's own code as a module, puts its names into `__main__` (YADE's PyRunner executes
its commands there), then runs the script as the launcher's `-x` does: `execfile` in that
namespace, an exception's traceback printed and exit code 1, else exit code 0.
"""

import os
import sys
import traceback
import types


def main() -> None:
    launcher, *options = sys.argv[1:]
    script = options[-1]
    sys.argv = [launcher, *options]  # what the launcher's argparse reads
    sys.path[0] = os.path.dirname(os.path.abspath(launcher))  # as when the launcher runs itself
    module = types.ModuleType("yade_headless")  # not "__main__": no servers, no shell
    module.__file__ = launcher
    with open(launcher, "rb") as source:
        exec(compile(source.read(), launcher, "exec"), module.__dict__)
    names = module.__dict__  # the launcher leaves sys.argv = [script, script args...]
    here = sys.modules["__main__"].__dict__
    here.update({k: v for k, v in names.items() if not k.startswith("__")})
    sys.stderr.write(f"Running script {script} (headless: no YADE servers)\n")
    try:
        names["execfile"](script, here)
    except SystemExit:
        raise
    except BaseException:  # as the launcher's runScript under -x
        traceback.print_exc()
        sys.exit(1)
    sys.exit(0)


if __name__ == "__main__":
    main()
