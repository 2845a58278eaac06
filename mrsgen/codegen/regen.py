"""`make regen`: rewrite generated/ from the shipped example specs (sources only)."""

from __future__ import annotations

from pathlib import Path

from ..spec import load_spec
from .package import write_package
from .render import generate

ROOT = Path(__file__).resolve().parents[2]


def example_specs() -> list[Path]:
    """The shipped examples, whose packages are committed under generated/."""
    return sorted((ROOT / "examples").glob("*.yaml"))


def regenerate() -> list[Path]:
    """Rewrites generated/<name>/ of every example (`make regen`); returns the directories."""
    out = []
    for path in example_specs():
        spec = load_spec(path)
        rel = path.relative_to(ROOT)
        target = ROOT / "generated" / spec.name
        write_package(generate(spec, str(rel)), target)
        out.append(target)
    return out


if __name__ == "__main__":
    for d in regenerate():
        print(f"regenerated {d}")
