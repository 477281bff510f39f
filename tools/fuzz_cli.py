"""Seeded fuzzing of ``mcwcm analyze`` with generated configuration documents.

Every document is written to a file and put to the command. It passes when the command ends with
exit 0, or with 2 (bad input) or 3 (a solver failure) and exactly one ``error:`` line on stderr,
within 10 s. Anything else (a traceback, a second line, a hang) is a failure and is listed.

Documents start from a valid configuration (point, rectangle and polygon contacts, normal or
rotation frames, YAML or JSON) and receive mutations of the kinds bad input takes: numbers in
every spelling YAML 1.1, YAML 1.2 and JSON have (huge integers, non-finite values, octal,
sexagesimal), wrong shapes and ragged lists, deep nesting, alias bombs and self-references, merge
keys, non-scalar and duplicate keys, sizes past the stated limits, truncated and binary text; and
random ``--com`` arguments.

    python tools/fuzz_cli.py --documents 10000 --seed 2026 [--json out.json] [--subprocess N]

By default the command runs in worker processes through `mcwcm.cli.main` (the CLI's own entry
point, argparse included); ``--subprocess N`` also runs the first N documents as real
``python -m mcwcm`` processes, as a user would.
"""

from __future__ import annotations

import argparse
import contextlib
import copy
import io
import json
import multiprocessing as mp
import os
import subprocess
import sys
import tempfile
import time
from collections import Counter

import numpy as np
import yaml

#: A document must be answered within this many seconds (the issue's promise for inputs < 1 MB).
TIME_LIMIT_S = 10.0

NASTY_NUMBERS = [
    "1e-3", "1E3", ".5", "5.", "+1", "-0", "-0.0", "010", "0o17", "0x1F", "0b101", "1_000", "1:30", "190:20:30",
    ".inf", "-.inf", ".Inf", ".NaN", ".nan", "NaN", "Infinity", "-Infinity", "inf", "nan", "1e309", "-1e309", "4.9e-324",
    "yes", "no", "on", "off", "y", "~", "null", "true", "False", "2001-12-14", "0.", "1e", "--1", "0x", "١٢٣",
    "9" * 300, "-" + "9" * 300, "1" * 5000, "0." + "0" * 400 + "1", "1e-400",
]
NASTY_VALUES = [None, True, False, 0, -1, 1e300, -1e300, 1e-300, 3.0, 4.5, 2**70, -(2**70), "", "a", "x" * 5000, [], {},
                [[]], [1, 2], [1, 2, 3, 4], [[0, 0], [1], [0, 1]], [[1, 2, 3]] * 3, {"a": 1}, [None] * 3, [True, False, True],
                ["1", "2", "3"], [1e300, 1e300, 0], [1e200, 0, 0], [0, 0, 0], [float("nan")] * 3]
FIELDS = ["com", "mass", "name", "contacts", "extra"]
CONTACT_FIELDS = ["name", "position", "normal", "rotation", "mu", "sides", "rectangle", "polygon", "bogus"]


def valid_document(rng: np.random.Generator) -> dict:
    """A valid configuration of 1-8 contacts of every kind."""
    contacts = []
    for i in range(int(rng.integers(1, 9))):
        kind = rng.choice(["point", "rectangle", "polygon"])
        entry: dict = {"name": f"c{i}", "mu": float(np.round(rng.uniform(0.1, 1.2), 3))}
        if rng.random() < 0.7:
            entry["sides"] = int(rng.integers(3, 9))
        centre = np.round(rng.uniform(-1, 1, 3), 3).tolist()
        normal = np.round(np.array([0, 0, 1.0]) + rng.normal(scale=0.5, size=3), 3).tolist()
        if rng.random() < 0.8:
            entry["normal"] = normal
        else:
            entry["rotation"] = np.roll(np.eye(3), int(rng.integers(3)), axis=0).tolist()  # a cyclic permutation: det +1
        if kind == "point":
            entry["position"] = centre
        elif kind == "rectangle":
            entry["rectangle"] = {"center": centre, "length": float(rng.uniform(0.05, 0.4)), "width": float(rng.uniform(0.05, 0.3))}
        else:
            n = int(rng.integers(3, 9))
            angles = np.sort(rng.uniform(0, 2 * np.pi, n))
            entry["polygon"] = {"center": centre, "vertices": np.round(0.1 * np.c_[np.cos(angles), np.sin(angles)], 4).tolist()}
        contacts.append(entry)
    doc: dict = {"contacts": contacts}
    if rng.random() < 0.6:
        doc["com"] = np.round(rng.uniform(-0.5, 0.5, 3) + np.array([0, 0, 0.9]), 3).tolist()
    if rng.random() < 0.5:
        doc["mass"] = float(np.round(rng.uniform(20, 120), 1))
    return doc


def _nasty_value(rng: np.random.Generator) -> object:
    """A fresh copy of one of NASTY_VALUES (the lists are mutated later: they must not be shared)."""
    return copy.deepcopy(NASTY_VALUES[int(rng.integers(len(NASTY_VALUES)))])


def _random_path(rng: np.random.Generator, doc: dict) -> tuple[object, object]:
    """A random (container, key) inside the document."""
    container: object = doc
    key: object = rng.choice(list(doc)) if doc else "contacts"
    for _ in range(int(rng.integers(0, 4))):
        value = container[key] if isinstance(container, dict) and key in container else None
        if isinstance(value, dict) and value:
            container, key = value, rng.choice(list(value))
        elif isinstance(value, list) and value:
            container, key = value, int(rng.integers(len(value)))
        else:
            break
    return container, key


def _set(container: object, key: object, value: object) -> None:
    if isinstance(container, dict) or (isinstance(container, list) and isinstance(key, int) and key < len(container)):
        container[key] = value


MARK = "@@NASTY@@"


def mutate_document(rng: np.random.Generator, doc: dict) -> tuple[dict, list[str]]:
    """Replace 1-3 random values by nasty ones; number spellings are left as text markers."""
    spellings = []
    for _ in range(int(rng.integers(1, 4))):
        container, key = _random_path(rng, doc)
        r = rng.random()
        if r < 0.4:
            spellings.append(str(rng.choice(NASTY_NUMBERS)))
            _set(container, key, f"{MARK}{len(spellings) - 1}")
        elif r < 0.8:
            _set(container, key, _nasty_value(rng))
        elif r < 0.9 and isinstance(container, dict):
            container[str(rng.choice(CONTACT_FIELDS + FIELDS))] = _nasty_value(rng)
        elif isinstance(doc.get("contacts"), list):
            doc["contacts"] = doc["contacts"] * int(rng.integers(20, 60))  # past the contact limit
    return doc, spellings


def _dump(doc: dict, spellings: list[str], as_json: bool) -> str:
    flow = bool(np.random.default_rng(len(spellings)).random() < 0.5)
    text = json.dumps(doc) if as_json else yaml.safe_dump(doc, default_flow_style=flow)
    for i, spelling in enumerate(spellings):
        for quoted in (f'"{MARK}{i}"', f"'{MARK}{i}'", f"{MARK}{i}"):
            text = text.replace(quoted, spelling)
    return text


def structural_text(rng: np.random.Generator) -> str:
    """Texts that attack the parser rather than the fields."""
    kind = int(rng.integers(12))
    good = yaml.safe_dump(valid_document(rng))
    if kind == 0:  # alias bomb, 3-9 levels of 9 references each
        levels = int(rng.integers(3, 10))
        lines = ["a0: &a0 [0, 0, 0, 0, 0, 0, 0, 0, 0]"]
        lines += [f"a{i}: &a{i} [" + ", ".join([f"*a{i - 1}"] * 9) + "]" for i in range(1, levels)]
        return "\n".join(lines) + f"\ncom: *a{levels - 1}\n" + good
    if kind == 1:  # deep nesting, flow or block
        depth = int(rng.choice([33, 100, 1000, 20000]))
        return "com: " + "[" * depth + "]" * depth + "\n" + good if rng.random() < 0.5 else "com:\n" + "".join(
            " " * i + "- \n" for i in range(min(depth, 2000)))
    if kind == 2:
        return "a: &a [*a]\n" + good
    if kind == 3:
        return "? [1, 2]\n: 3\n" + good if rng.random() < 0.5 else "? {a: 1}\n: 3\n" + good
    if kind == 4:
        return good + good.splitlines()[0] + "\n"  # a duplicate top-level key
    if kind == 5:
        base = "contacts:\n  - &b {position: [0, 0, 0], normal: [0, 0, 1], mu: 0.5}\n"
        return base + "  - {<<: *b, position: [0.2, 0, 0]}\n" + ("  - {<<: 5}\n" if rng.random() < 0.5 else "")
    if kind == 6:
        cut = int(rng.integers(1, max(2, len(good))))
        return good[:cut]
    if kind == 7:
        return bytes(rng.integers(0, 256, int(rng.integers(1, 300)), dtype=np.uint8)).decode("latin-1")
    if kind == 8:
        return "\ufeff" + good
    if kind == 9:
        return "!!python/object/apply:os.system ['true']\n" if rng.random() < 0.5 else "contacts: !!set {a, b}\n"
    if kind == 10:
        return good.replace("mu:", "mu: &m", 1).replace("sides:", "sides: *m", 1)
    return "contacts:\n" + "".join(f"  - {{position: [{i % 7}, {i // 7}, 0], normal: [0, 0, 1], mu: 0.5, sides: 64}}\n" for i in range(40))


def generate(rng: np.random.Generator) -> dict:
    """One fuzz case: a document text, its file suffix and the command's extra arguments."""
    as_json = rng.random() < 0.3
    if rng.random() < 0.25:
        text, as_json = structural_text(rng), False
    else:
        doc = valid_document(rng)
        spellings: list[str] = []
        if rng.random() < 0.7:
            doc, spellings = mutate_document(rng, doc)
        text = _dump(doc, spellings, as_json)
    args = []
    if rng.random() < 0.5:
        args.append("--json")
    if rng.random() < 0.25:
        args += ["--com", *[str(rng.choice(["0", "0.9", "1e300", "-1e7", "nan", "inf", "1e6", "abc", "0x10", "1" * 400]))
                             for _ in range(3)]]
    return {"text": text, "suffix": ".json" if as_json else ".yaml", "args": args}


def run_in_process(case: dict) -> dict:
    """Run ``mcwcm analyze`` on the case through `mcwcm.cli.main`, capturing what it prints."""
    from mcwcm import cli

    with tempfile.TemporaryDirectory() as folder:
        path = os.path.join(folder, "config" + case["suffix"])
        with open(path, "w", encoding="utf-8", errors="surrogatepass") as f:
            f.write(case["text"])
        out, err = io.StringIO(), io.StringIO()
        t0 = time.perf_counter()
        try:
            with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
                status = cli.main(["analyze", path, *case["args"]])
        except SystemExit as exc:  # argparse's usage errors
            status = exc.code
        except BaseException as exc:  # a crash: exactly what the fuzzer is for
            status = f"{type(exc).__name__}: {str(exc)[:200]}"
        seconds = time.perf_counter() - t0
    return {"status": status, "stderr": err.getvalue(), "seconds": seconds, "stdout_bytes": len(out.getvalue())}


def run_subprocess(case: dict) -> dict:
    """The same as a user runs it: a fresh ``python -m mcwcm`` process."""
    with tempfile.TemporaryDirectory() as folder:
        path = os.path.join(folder, "config" + case["suffix"])
        with open(path, "w", encoding="utf-8", errors="surrogatepass") as f:
            f.write(case["text"])
        t0 = time.perf_counter()
        try:
            res = subprocess.run([sys.executable, "-m", "mcwcm", "analyze", path, *case["args"]], capture_output=True,
                                 text=True, timeout=TIME_LIMIT_S + 20)
            status, stderr = res.returncode, res.stderr
        except subprocess.TimeoutExpired:
            status, stderr = "timeout", ""
        return {"status": status, "stderr": stderr, "seconds": time.perf_counter() - t0, "stdout_bytes": 0}


def verdict(result: dict, time_limit: float = TIME_LIMIT_S) -> str:
    """'ok 0', 'ok 2', 'ok 3', or what went wrong."""
    status, lines = result["status"], result["stderr"].strip().splitlines()
    if result["seconds"] > time_limit:
        return "too slow"
    if status == 0:
        return "ok 0"
    if status in (2, 3):
        if len(lines) == 1 and lines[0].startswith("error: ") and "Traceback" not in result["stderr"]:
            return f"ok {status}"
        return "bad message"
    return "crash"


def _worker(seed_and_index: tuple[int, int]) -> tuple[int, str, dict]:
    seed, i = seed_and_index
    case = generate(np.random.default_rng([seed, i]))
    result = run_in_process(case)
    return i, verdict(result), {k: result[k] for k in ("status", "seconds")} | {"stderr": result["stderr"][:300],
                                                                               "text": case["text"][:300], "args": case["args"]}


def fuzz(documents: int, seed: int, workers: int = 2, progress=None) -> dict:
    """Run `documents` cases in worker processes; a case that takes past the limit is a hang."""
    counts: Counter = Counter()
    failures, solver_failures, slowest = [], [], 0.0
    ctx = mp.get_context("spawn")
    todo = list(range(documents))
    while todo:
        with ctx.Pool(workers, maxtasksperchild=500) as pool:
            it = pool.imap_unordered(_worker, [(seed, i) for i in todo])  # chunksize 1: next() takes a timeout
            done = set()
            try:
                for _ in range(len(todo)):
                    i, v, detail = it.next(timeout=TIME_LIMIT_S * 4 + 30)
                    done.add(i)
                    counts[v] += 1
                    slowest = max(slowest, detail["seconds"])
                    if not v.startswith("ok"):
                        failures.append({"index": i, "verdict": v, **detail})
                    elif v == "ok 3":  # allowed, but worth reading: which input made a solver fail?
                        solver_failures.append({"index": i, **detail})
                    if progress and sum(counts.values()) % 500 == 0:
                        progress(f"{sum(counts.values())}/{documents} {dict(counts)}")
            except mp.TimeoutError:
                hung = [i for i in todo if i not in done]
                counts["hang"] += 1
                failures.append({"index": hung[0], "verdict": "hang"})
                done.add(hung[0])
                pool.terminate()
            todo = [i for i in todo if i not in done]
    return {"documents": documents, "seed": seed, "counts": dict(counts), "slowest_s": slowest, "failures": failures,
            "solver_failures": solver_failures}


def main(argv: list[str] | None = None) -> int:
    """The command line: run the fuzz, print the counts, exit 1 if any case failed."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--documents", type=int, default=10_000)
    parser.add_argument("--seed", type=int, default=2026)
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--subprocess", type=int, default=0, metavar="N", help="also run the first N cases as real processes")
    parser.add_argument("--json", metavar="PATH")
    args = parser.parse_args(argv)
    t0 = time.perf_counter()
    report = fuzz(args.documents, args.seed, args.workers, progress=lambda s: print(s, file=sys.stderr))
    report["wall_s"] = time.perf_counter() - t0
    if args.subprocess:
        sub = Counter()
        for i in range(args.subprocess):
            result = run_subprocess(generate(np.random.default_rng([args.seed, i])))
            v = verdict(result)
            sub[v] += 1
            if not v.startswith("ok"):
                report["failures"].append({"index": i, "verdict": f"subprocess {v}", "stderr": result["stderr"][-300:]})
        report["subprocess_counts"] = dict(sub)
    from mcwcm.benchmark import machine

    report["machine"] = machine()
    print(json.dumps({k: v for k, v in report.items() if k != "failures"}, indent=1))
    for failure in report["failures"][:20]:
        print(json.dumps(failure), file=sys.stderr)
    if args.json:
        with open(args.json, "w") as f:
            json.dump(report, f, indent=1)
    return 0 if not report["failures"] else 1


if __name__ == "__main__":
    sys.exit(main())
