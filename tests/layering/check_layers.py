#!/usr/bin/env python3
"""Checks the include rules of docs/ARCHITECTURE.md on the source tree:

- the core's rooms form a stack,
  base < model < runtime < io < import < quality < bake < select < capi:
  a file may include headers of its own room and of the rooms below it, never above;
- core/ includes neither Qt, VTK nor OpenIGTLink, and nothing of sim/, ui/ or app/;
- sim/ includes the core and itself only; ui/ never includes app/;
- the installed headers (FIELDCAL_PUBLIC_HEADERS in core/CMakeLists.txt) include only
  each other and the generated fieldcal_export.h / version.h, so an installed tree is
  self-contained.
Exit status 1 with one line per violation (file:line: what and why)."""
import re
import sys
from pathlib import Path

ROOMS = ["base", "model", "runtime", "io", "import", "quality", "bake", "select", "capi"]
GENERATED = {"fieldcal_export.h", "version.h"}
INCLUDE = re.compile(r'^\s*#\s*include\s*[<"]([^>"]+)[>"]')


def includes(path):
    for n, line in enumerate(path.read_text(encoding="utf-8").splitlines(), 1):
        m = INCLUDE.match(line)
        if m:
            yield n, m.group(1)


def room_of_core_file(rel):
    """The room of a file under core/ (include/fieldcal/<room>/ or src/<room>/)."""
    parts = rel.parts
    if parts[:2] == ("include", "fieldcal"):
        if len(parts) == 3:  # fieldcal.h: the C API's header
            return "capi"
        return parts[2]
    if parts[0] == "src":
        return parts[1]
    return None


def room_of_include(inc):
    parts = inc.split("/")
    if parts[0] != "fieldcal":
        return None
    if len(parts) == 2:
        return None if parts[1] in GENERATED else "capi"
    return parts[1]


def main(root):
    root = Path(root)
    errors = []
    core = root / "core"
    for path in sorted(core.rglob("*")):
        if path.suffix not in (".h", ".cpp"):
            continue
        rel = path.relative_to(core)
        room = room_of_core_file(rel)
        if room not in ROOMS:
            errors.append(f"{path}: not in a room ({', '.join(ROOMS)})")
            continue
        for n, inc in includes(path):
            where = f"{path.relative_to(root)}:{n}"
            if re.match(r"(Q[A-Za-z]|vtk|qt)", inc):
                errors.append(f"{where}: core includes Qt/VTK ({inc})")
            if re.match(r"(igtl|openigtlink)", inc):
                errors.append(f"{where}: core includes OpenIGTLink ({inc}); only app/cli/serve may")
            if inc.startswith("fieldcal/sim/") or inc.split("/")[0] in ("ui", "app"):
                errors.append(f"{where}: core includes a tool ({inc})")
                continue
            target = room_of_include(inc)
            if target is None:
                # A private header of src/, named by its room ("model/dense_lu.h").
                first = inc.split("/")[0]
                target = first if first in ROOMS else None
            if target in ROOMS and ROOMS.index(target) > ROOMS.index(room):
                errors.append(f"{where}: {room}/ includes {inc} from {target}/, a room above it")
    for path in sorted((root / "sim").rglob("*")):
        if path.suffix in (".h", ".cpp"):
            for n, inc in includes(path):
                if inc.split("/")[0] in ("ui", "app") or re.match(r"(Q[A-Za-z]|vtk)", inc):
                    errors.append(f"{path.relative_to(root)}:{n}: the simulator includes {inc}")
    for path in sorted((root / "ui").rglob("*")):
        if path.suffix in (".h", ".cpp"):
            for n, inc in includes(path):
                if inc.startswith("app/") or inc in ("cli_common.h", "commands.h"):
                    errors.append(f"{path.relative_to(root)}:{n}: ui includes the app ({inc})")
    cmake = (core / "CMakeLists.txt").read_text(encoding="utf-8")
    m = re.search(r"set\(FIELDCAL_PUBLIC_HEADERS\s+([^)]*)\)", cmake)
    if not m:
        errors.append("core/CMakeLists.txt: no FIELDCAL_PUBLIC_HEADERS list")
    else:
        public = set(m.group(1).split())
        for h in sorted(public):
            path = core / "include" / "fieldcal" / h
            if not path.exists():
                errors.append(f"core/CMakeLists.txt: installed header {h} does not exist")
                continue
            for n, inc in includes(path):
                if inc.startswith("fieldcal/"):
                    name = inc[len("fieldcal/"):]
                    if name not in public and name not in GENERATED:
                        errors.append(f"core/include/fieldcal/{h}:{n}: installed header includes "
                                      f"{inc}, which is not installed")
    for e in errors:
        print(e)
    print(f"layering: {len(errors)} violation(s)")
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1] if len(sys.argv) > 1 else Path(__file__).resolve().parents[2]))
