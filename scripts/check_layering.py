#!/usr/bin/env python3
"""The layering of docs/architecture.md, checked on every #include of the tree.

    scripts/check_layering.py [ROOT]      exit 1 and list every include that breaks a rule
    scripts/check_layering.py --self-test  the check must catch planted violations

A rule: files under a prefix may not include headers matching a pattern (quoted paths are
repository paths; <...> are system headers). Run by ctest (test `layering`).
"""
import os
import re
import sys
import tempfile

# (files whose path starts with, forbidden include regex, why)
RULES = [
    ("controller/", r'^"server/', "controller/ never includes server code"),
    ("controller/", r"^<(boost|nlohmann)/", "controller/ never includes Beast or JSON"),
    ("controller/robot_interface.h", r'^"(?!controller/)|^<(?!Eigen/|[a-z_]+>)',
     "the interface headers need only the standard library and Eigen"),
    ("controller/joint_speed_limits.h", r'^"(?!controller/robot_interface\.h")|^<(?!Eigen/|[a-z_]+>)',
     "the interface headers need only the standard library and Eigen"),
    ("controller/profile.h", r'^"|^<(?!Eigen/|[a-z_]+>)', "the interface headers need only the standard library"),
    ("controller/heading.h", r'^"|^<(?!Eigen/|[a-z_]+>)', "the interface headers need only the standard library"),
    ("controller/solver/", r'^"controller/(fall|estimation)/', "the solver is below estimation and fall"),
    ("controller/estimation/", r'^"controller/fall/', "estimation is below the fall controller"),
    ("controller/fall/", r"^<mujoco/", "only the solver parses MJCF"),
    ("controller/estimation/", r"^<mujoco/", "only the solver parses MJCF"),
    ("server/backend/", r'^"server/(sim|nao|session|api|app)/', "the backend seam is below every backend"),
    ("server/backend/", r"^<(mujoco|boost)/", "the backend seam knows no physics and no network"),
    ("server/sim/", r'^"server/(session|api|app|nao)/', "sim is below the session and the API"),
    ("server/sim/", r"^<boost/", "sim never includes Beast"),
    ("server/session/live_session", r'^"server/(sim|nao)/', "the live session sees only LiveBackend"),
    ("server/session/", r'^"server/(api|app)/', "the session is below the API"),
    ("server/api/", r'^"server/(app|sim|nao)/', "the API sees the session, not a backend"),
]

INCLUDE = re.compile(r'^\s*#\s*include\s+(["<][^">]+[">])')


def violations(root):
    found = []
    for top in ("controller", "server"):
        for dirpath, _, files in os.walk(os.path.join(root, top)):
            for name in sorted(files):
                if not name.endswith((".h", ".cc", ".in")):
                    continue
                path = os.path.join(dirpath, name)
                rel = os.path.relpath(path, root).replace(os.sep, "/")
                with open(path, encoding="utf-8") as f:
                    for number, line in enumerate(f, 1):
                        m = INCLUDE.match(line)
                        if not m:
                            continue
                        header = m.group(1)
                        for prefix, pattern, why in RULES:
                            if rel.startswith(prefix) and re.search(pattern, header):
                                found.append(f"{rel}:{number}: {header}: {why}")
    return found


def self_test():
    planted = {
        "controller/fall/x.cc": '#include "server/api/json_codec.h"\n',
        "controller/solver/y.h": '#include "controller/fall/fall_controller.h"\n',
        "server/sim/z.cc": '#include "server/session/live_session.h"\n',
        "server/backend/w.h": '#include "server/sim/simulation.h"\n',
        "server/session/live_session.cc": '#include "server/sim/simulation.h"\n',
        "controller/robot_interface.h": '#include <mujoco/mujoco.h>\n',
        "server/api/ok.cc": '#include "server/session/live_session.h"\n',  # allowed
    }
    with tempfile.TemporaryDirectory() as root:
        for rel, text in planted.items():
            os.makedirs(os.path.dirname(os.path.join(root, rel)), exist_ok=True)
            with open(os.path.join(root, rel), "w", encoding="utf-8") as f:
                f.write(text)
        found = violations(root)
    caught = {v.split(":")[0] for v in found}
    expected = set(planted) - {"server/api/ok.cc"}
    if caught != expected:
        print("self-test failed: caught", sorted(caught), "expected", sorted(expected))
        return 1
    print(f"self-test: all {len(expected)} planted violations caught, the allowed include passed")
    return 0


def main(argv):
    if len(argv) > 1 and argv[1] in ("-h", "--help"):
        print(__doc__)
        return 0
    if len(argv) > 1 and argv[1] == "--self-test":
        return self_test()
    root = argv[1] if len(argv) > 1 else os.path.join(os.path.dirname(__file__), "..")
    found = violations(root)
    for v in found:
        print(v)
    if found:
        print(f"{len(found)} include(s) break the layering (docs/architecture.md *Layers*)")
        return 1
    print("layering: ok")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
