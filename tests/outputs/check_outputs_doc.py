#!/usr/bin/python3
"""Every output name documented, every documented name an output (ctest outputs_documented).

check_outputs_doc.py DOC SRC_DIR RUN_DIR... --campaign CAMPAIGN_DIR...

Reads the tables of DOC (docs/outputs.md): one section per output file ("## `name`"), each
table row's first cell holding one or more backticked names, with {a,b} alternatives and
<placeholder> parts (any text), a trailing [group] or † kept out of the name. Collects the
names the given runs and campaigns wrote: trajectory.csv's and runs.csv's header columns, and
the key paths of the JSON files (objects joined by '.', lists of objects as '[]'). Fails when a
written name matches no entry, or when an entry matches nothing written; an entry marked † need
not be written, but its last name part must appear in SRC_DIR/src as a string literal.
"""
import csv
import itertools
import json
import os
import re
import sys


def expand(name):
    parts = re.split(r"(\{[^}]*\})", name)
    choices = [p[1:-1].split(",") if p.startswith("{") else [p] for p in parts]
    return ["".join(c) for c in itertools.product(*choices)]


def read_doc(path):
    sections = {}
    current = None
    for line in open(path, encoding="utf-8"):
        m = re.match(r"^## `([^`]+)`", line)
        if m:
            current = sections.setdefault(m.group(1), [])
            continue
        if current is None or not line.startswith("| `"):
            continue
        cell = line.split("|")[1]
        conditional = "†" in cell
        for raw in re.findall(r"`([^`]+)`", cell):
            for name in expand(raw):
                current.append((name, conditional))
    return sections


def pattern(name, columns):
    """<trajectory column> stands for a documented trajectory.csv column, any other
    <placeholder> for any text."""
    out = ""
    for piece in re.split(r"(<[^>]*>)", name):
        if piece == "<trajectory column>":
            out += "(?:" + "|".join(re.escape(c) for c in columns) + ")"
        elif piece.startswith("<"):
            out += ".+"
        else:
            out += re.escape(piece)
    return re.compile(out + r"\Z")


def json_names(value, prefix, out):
    if isinstance(value, dict) and value:
        for k, v in value.items():
            json_names(v, f"{prefix}.{k}" if prefix else k, out)
    elif isinstance(value, list) and value and all(isinstance(v, dict) for v in value):
        for v in value:
            json_names(v, prefix + "[]", out)
    else:
        out.add(prefix)


def csv_names(path):
    with open(path, newline="") as f:
        return set(next(csv.reader(f)))


def main(argv):
    doc, src = argv[1], argv[2]
    runs, campaigns, target = [], [], None
    for a in argv[3:]:
        if a == "--campaign":
            target = campaigns
        else:
            (target if target is not None else runs).append(a)
    written = {"trajectory.csv": set(), "summary.json": set(), "runs.csv": set(),
               "statistics.json": set(), "campaign.json": set()}
    for d in runs:
        written["trajectory.csv"] |= csv_names(os.path.join(d, "trajectory.csv"))
        json_names(json.load(open(os.path.join(d, "summary.json"))), "", written["summary.json"])
    for d in campaigns:
        written["runs.csv"] |= csv_names(os.path.join(d, "runs.csv"))
        for f in ("statistics.json", "campaign.json"):
            json_names(json.load(open(os.path.join(d, f))), "", written[f])
    sections = read_doc(doc)
    source = ""
    for root, _, files in os.walk(os.path.join(src, "src")):
        for f in files:
            if f.endswith((".cpp", ".hpp")):
                source += open(os.path.join(root, f), encoding="utf-8").read()
    problems = []
    for output, names in written.items():
        entries = sections.get(output)
        if entries is None:
            problems.append(f"{doc}: no section ## `{output}`")
            continue
        columns = [n for n, _ in sections.get("trajectory.csv", [])]
        compiled = [(n, c, pattern(n, columns)) for n, c in entries]
        used = set()
        for w in sorted(names):
            hits = [n for n, _, p in compiled if p.match(w)]
            # A null or empty object stands for its documented fields.
            if not hits:
                hits = [n for n, _, _ in compiled if n.startswith(w + ".") or n.startswith(w + "[]")]
            if not hits:
                problems.append(f"{output}: '{w}' is written but not documented in {doc}")
            used.update(hits)
            # An object written stands for its documented parent entry ("insertion").
            parts = re.split(r"(?=\.)|(?=\[\])", w)
            used.update("".join(parts[:k]) for k in range(1, len(parts)))
        for n, conditional, _ in compiled:
            if n in used:
                continue
            if conditional:
                last = re.split(r"[.\[\]]+", n.replace("<", "").replace(">", ""))[-1]
                if f'"{last}"' not in source and last not in source:
                    problems.append(f"{output}: '{n}' (†) is named nowhere in src/")
                continue
            problems.append(f"{output}: '{n}' is documented in {doc} but no run wrote it")
    for p in problems:
        print(p)
    total = sum(len(v) for v in written.values())
    print(f"check_outputs_doc: {total} names written, "
          f"{sum(len(v) for v in sections.values())} documented, {len(problems)} problems")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
