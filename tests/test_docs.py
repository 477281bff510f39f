"""The repository documents itself: every file a docstring, comment or page names is in it."""

from __future__ import annotations

import re
import subprocess
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def _tracked(*patterns: str) -> list[Path]:
    out = subprocess.run(["git", "ls-files", *patterns], cwd=ROOT, capture_output=True, text=True, check=True).stdout
    return [ROOT / line for line in out.splitlines()] + [p for pattern in patterns for p in ROOT.glob(f"docs/{pattern}")]


def test_every_named_markdown_file_and_docs_page_exists():
    missing = set()
    for path in set(_tracked("*.py", "*.md")):
        text = path.read_text(encoding="utf-8")
        for name in re.findall(r"\b(docs/[\w-]+\.md|[A-Z][A-Z_]+\.md)\b", text):
            target = ROOT / name if name.startswith("docs/") else None
            if target is None:
                if not any(p.name == name for p in ROOT.rglob(name) if ".venv" not in p.parts):
                    missing.add(f"{path.relative_to(ROOT)} names {name}")
            elif not target.exists():
                missing.add(f"{path.relative_to(ROOT)} names {name}")
        if path.suffix == ".md":
            for link in re.findall(r"\]\(([^)#:]+\.md)\)", text):
                if not (path.parent / link).exists():
                    missing.add(f"{path.relative_to(ROOT)} links {link}")
    assert not missing, sorted(missing)


def test_the_equation_map_names_functions_that_exist():
    import importlib

    text = (ROOT / "docs" / "equations.md").read_text(encoding="utf-8")
    names = set(re.findall(r"`(mcwcm(?:\.\w+)+)`", text))
    assert len(names) > 15
    for dotted in sorted(names):
        parts = dotted.split(".")
        for cut in range(len(parts), 0, -1):
            try:
                obj = importlib.import_module(".".join(parts[:cut]))
            except ImportError:
                continue
            for attr in parts[cut:]:
                obj = getattr(obj, attr)
            break
