"""A plugin registered without installing it: an installed distribution's metadata written into a
folder, which a process with that folder on its path (sys.path, PYTHONPATH) finds as it finds
installed packages' entry points (the tests' broken and refusing plugins, the peer benchmark's
kernel)."""
from __future__ import annotations

from pathlib import Path


def distribution(root: Path, name: str, version: str, groups: dict[str, list[str]]) -> Path:
    """Write an installed distribution into ``root``: ``groups`` maps an entry-point group to its
    lines ("name = module:attribute"). Returns ``root``, the folder to put on the path."""
    info = Path(root) / f"{name.replace('-', '_')}-{version}.dist-info"
    info.mkdir(parents=True)
    (info / "METADATA").write_text(f"Metadata-Version: 2.1\nName: {name}\nVersion: {version}\n")
    (info / "entry_points.txt").write_text("".join(f"[{g}]\n" + "".join(f"{line}\n" for line in lines)
                                                   for g, lines in groups.items()))
    return Path(root)
