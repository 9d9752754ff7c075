#!/usr/bin/env python3
"""Non-test lines of Rust per crate of the workspace.

Usage: scripts/line-counts.py [ROOT]

Counts the lines of crates/*/src/**/*.rs — code (neither blank nor comment) and all lines —
leaving out tests/, benches/ and examples/ (not under src/) and every `#[cfg(test)]` item. Prints one
line per crate, the total and each crate's share; the binary is the crate with a
src/main.rs (hiirs-cli).
"""
import importlib.util
import pathlib
import sys

HERE = pathlib.Path(__file__).resolve().parent
spec = importlib.util.spec_from_file_location("longest", HERE / "longest-functions.py")
longest = importlib.util.module_from_spec(spec)
spec.loader.exec_module(longest)


def code_lines(path):
    """(Lines with code, all lines) outside `#[cfg(test)]` items: a line of only a comment or
    blank is not code; a line inside a string is."""
    text = path.read_text(encoding="utf-8")
    code = longest.blank_code(text)
    skip = longest.test_spans(code)
    lines, every = set(), 0
    offset = 0
    for number, (raw, blanked) in enumerate(zip(text.split("\n"), code.split("\n"))):
        start = offset
        offset += len(raw) + 1
        if any(a <= start <= b for a, b in skip):
            continue
        every += 1
        if not blanked.strip() and not raw.strip():
            continue
        if not blanked.strip() and raw.lstrip().startswith(("//", "/*", "*")):
            continue
        lines.add(number)
    return len(lines), every


def main():
    root = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else ".")
    counts = {}
    for crate in sorted((root / "crates").iterdir()):
        src = crate / "src"
        if src.is_dir():
            per_file = [code_lines(p) for p in src.rglob("*.rs")]
            counts[crate.name] = (sum(c for c, _ in per_file), sum(a for _, a in per_file))
    code = sum(c for c, _ in counts.values())
    every = sum(a for _, a in counts.values())
    print(f"{'crate':20s} {'code':>7s} {'share':>7s}  {'all lines':>9s} {'share':>7s}")
    for name, (c, a) in counts.items():
        print(f"{name:20s} {c:7d} {100.0 * c / code:5.1f} %  {a:9d} {100.0 * a / every:5.1f} %")
    print(f"{'total':20s} {code:7d} {'':7s}  {every:9d}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
