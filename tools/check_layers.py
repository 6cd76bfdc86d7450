#!/usr/bin/env python3
"""Fails when an area of core/ includes a header of a higher layer.

Usage: check_layers.py [CORE_DIR]   (default: the core/ beside this script's tools/)

Every folder directly under core/ is an area with a rank. A source file (.h, .cpp) may
include, as "area/file.h", headers of its own area and of areas of strictly lower rank; an
include of the same rank or above is a violation, and so is an area folder missing from the
table, so that a new area must be given a place before it can be used. A relative include
("../x.h") is a violation too, since it would name another area without the check seeing
it. Each violation prints as `file:line: message`; the exit code is 1 if there is any, 0
otherwise, and 2 when CORE_DIR is not a directory. Standard library only, so that ctest can
run it on any machine that builds tripla.
"""

import re
import sys
from pathlib import Path

# Lowest first. The same rank means neither may include the other: areas of one rank are
# independent of each other, which keeps each one testable on its own. app/, tools/ and
# tests/ sit above all of core and are not scanned.
RANKS = {
    # The run-wide guards (memory budget, bounded file reads, message text, the bad-input
    # error) and the numerics every layer computes with.
    "io": 0,
    "math": 0,
    # Colour (Spectrum, the sRGB transfer functions), triangles and rays, and sampling:
    # values built on math alone.
    "color": 1,
    "geom": 1,
    "sampling": 1,
    # Acceleration over geometry, and images and their files (which store colour).
    "bvh": 2,
    "image": 2,
    # The loaded scene: meshes, materials, lights, textures (decoded through image/).
    "scene": 3,
    # BSDFs evaluated on the scene's materials.
    "shading": 4,
    # The integrator and the render that joins scene, BVH, shading and film.
    "render": 5,
    # Split renders and their merge, on top of whole renders.
    "split": 6,
}

SOURCE_SUFFIXES = {".h", ".cpp"}
INCLUDE = re.compile(r'^\s*#\s*include\s*"([^"]+)"')


def violations(core: Path):
    """Yields (path, line number, message) for every rule broken under core."""
    folders = sorted(p.name for p in core.iterdir() if p.is_dir() and not p.name.startswith("."))
    for name in folders:
        if name not in RANKS:
            yield (core / name, 0, f"area '{name}' has no rank (give it one in RANKS, "
                   f"{Path(__file__).name})")
    for path in sorted(p for p in core.rglob("*") if p.suffix in SOURCE_SUFFIXES and p.is_file()):
        parts = path.relative_to(core).parts
        if len(parts) < 2:
            yield (path, 0, "source file outside any area folder")
            continue
        area = parts[0]
        if area not in RANKS:
            continue  # reported once, for its folder
        text = path.read_text(encoding="utf-8", errors="replace")
        for number, line in enumerate(text.splitlines(), 1):
            match = INCLUDE.match(line)
            if not match:
                continue
            target = match.group(1)
            if target.startswith("../") or "/../" in target:
                yield (path, number, f"area '{area}' includes '{target}' by a relative path "
                       "(name the area: \"area/file.h\")")
                continue
            if "/" not in target:
                continue  # the file's own folder
            other = target.split("/", 1)[0]
            if other == area or other not in RANKS:
                # Not a core area (a third-party "lib/x.h"); a core folder without a rank is
                # reported above.
                continue
            mine, theirs = RANKS[area], RANKS[other]
            if theirs > mine:
                yield (path, number, f"area '{area}' includes '{target}' "
                       f"(rank {theirs} above rank {mine})")
            elif theirs == mine:
                yield (path, number, f"area '{area}' includes '{target}' (rank {theirs}, "
                       f"the same as rank {mine}: areas of one rank are independent)")


def main(argv):
    if len(argv) > 2:
        print(__doc__.strip().splitlines()[2], file=sys.stderr)
        return 2
    core = Path(argv[1]) if len(argv) == 2 else Path(__file__).resolve().parent.parent / "core"
    if not core.is_dir():
        print(f"check_layers: {core} is not a directory", file=sys.stderr)
        return 2
    found = list(violations(core))
    for path, number, message in found:
        location = f"{path}:{number}" if number else f"{path}"
        print(f"{location}: {message}")
    if found:
        print(f"check_layers: {len(found)} violation(s) under {core}", file=sys.stderr)
        return 1
    print(f"check_layers: every include under {core} points to its own area or below")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
