"""The JSON Schemas of docs/schema/ against the files of the project and against the readers
(docs/schema/README.md).

Every schema is a valid Draft 2020-12 schema; every ship, case, sweep, calibration and report
campaign file of the project validates against its schema, and so does every JSON example of
docs/ marked with its schema; every JSON block of docs/ is JSON. And the schemas say what the
program's readers say: each file is mutated field by field (a key deleted, an unknown key
added, a number negated, zeroed or written as a string, a string emptied or written as a
number), and the schema and the reader must agree on each mutant, accepted or refused, but
for the rules a schema cannot state, each named below.

Run by ctest (python.pytest) with PYTHONPATH at build/python, DISSEL_CLI the program and
DISSEL_SOURCE_DIR the source tree.
"""
import copy
import json
import os
import pathlib
import re
import subprocess

import jsonschema
import pytest

import dissel

SOURCE = pathlib.Path(os.environ["DISSEL_SOURCE_DIR"])
CLI = os.environ["DISSEL_CLI"]
SCHEMAS = SOURCE / "docs" / "schema"
FILES = {
    "ship": sorted((SOURCE / "data" / "ships").glob("*.json")),
    "case": sorted((SOURCE / "data" / "cases").glob("*.json")),
    "sweep": sorted((SOURCE / "data" / "sweeps").glob("*.json")),
    "calibration": sorted((SOURCE / "calibration").glob("*.json")),
    "report-campaign": sorted((SOURCE / "data" / "campaigns").glob("*.json")),
}


# The ship reader's fuzz seeds: the valid ones validate, the invalid ones are refused (but the
# one whose fault is a rule no schema states, and those that are not JSON at all).
CORPUS = SOURCE / "tests" / "fuzz" / "corpus" / "ship_json"
CORPUS_VALID = sorted(p for p in CORPUS.glob("*.json") if not p.name.startswith(("invalid_", "syntax_", "duplicate_")))
CORPUS_INVALID = sorted(p for p in CORPUS.glob("invalid_*.json") if p.name != "invalid_j_not_increasing.json")
# Files the ship reader can read whole from where they are (their hull files are there too).
SHIP_DIFFERENTIAL = FILES["ship"] + [CORPUS / "kvlcc2_mmg_no_hull.json", CORPUS / "wigley_minimal.json"]


def validator(name):
    schema = json.loads((SCHEMAS / f"{name}.schema.json").read_text())
    return jsonschema.Draft202012Validator(schema)


def errors(name, doc):
    return [f"{e.json_path}: {e.message[:200]}" for e in validator(name).iter_errors(doc)]


def test_every_schema_is_a_draft_2020_12_schema_and_has_files():
    names = sorted(p.name[: -len(".schema.json")] for p in SCHEMAS.glob("*.schema.json"))
    assert names == sorted(FILES)
    for name in names:
        schema = json.loads((SCHEMAS / f"{name}.schema.json").read_text())
        jsonschema.Draft202012Validator.check_schema(schema)
        assert schema["$schema"] == "https://json-schema.org/draft/2020-12/schema"
        assert FILES[name], name


@pytest.mark.parametrize("name", sorted(FILES))
def test_every_file_of_the_project_validates(name):
    for path in FILES[name]:
        assert errors(name, json.loads(path.read_text())) == [], path


def test_the_readers_fuzz_seeds_validate_or_are_refused_as_they_are_by_the_reader():
    assert CORPUS_VALID and CORPUS_INVALID
    for path in CORPUS_VALID:
        assert errors("ship", json.loads(path.read_text())) == [], path
    for path in CORPUS_INVALID:
        assert errors("ship", json.loads(path.read_text())) != [], path


def json_blocks():
    """Every ```json block of docs/*.md: (file, line, text, the schema it is marked with)."""
    for path in sorted((SOURCE / "docs").glob("*.md")):
        lines = path.read_text().splitlines()
        i = 0
        while i < len(lines):
            if re.match(r"^```json\s*$", lines[i]):
                end = i + 1
                while not lines[end].startswith("```"):
                    end += 1
                mark = re.match(r"^<!-- schema: ([a-z-]+) -->$", lines[i - 1].strip()) if i else None
                yield path.name, i + 1, "\n".join(lines[i + 1:end]), mark.group(1) if mark else None
                i = end
            i += 1


def test_every_json_example_of_the_docs_is_json_and_validates_where_marked():
    blocks = list(json_blocks())
    marked = [b for b in blocks if b[3]]
    assert len(marked) >= 4, "the examples of the ship, case, sweep and campaign files are marked"
    for name, line, text, schema in blocks:
        try:
            doc = json.loads(text)
        except json.JSONDecodeError as e:
            pytest.fail(f"docs/{name}:{line}: not JSON ({e})")
        if schema:
            assert schema in FILES, f"docs/{name}:{line}: no schema {schema}"
            assert errors(schema, doc) == [], f"docs/{name}:{line}"
        if schema == "ship":  # and the reader takes it
            dissel.load_ship(doc, base_dir=str(SOURCE / "docs"))


# --- the schemas against the readers ----------------------------------------------------

DELETE = object()


def walk(node, path=()):
    yield path, node
    if isinstance(node, dict):
        for k, v in node.items():
            yield from walk(v, path + (k,))
    elif isinstance(node, list):
        for i, v in enumerate(node):
            yield from walk(v, path + (i,))


def replaced(doc, path, value):
    out = copy.deepcopy(doc)
    node = out
    for p in path[:-1]:
        node = node[p]
    if value is DELETE:
        del node[path[-1]]
    else:
        node[path[-1]] = value
    return out


def mutants(doc):
    """(JSON pointer, what was done, the mutated document)."""
    for path, node in walk(doc):
        pointer = "/" + "/".join(map(str, path))
        if isinstance(node, dict):
            yield pointer, "an unknown key", replaced(doc, path + ("zz_unknown",), 1)
        if path and isinstance(path[-1], str):
            yield pointer, "deleted", replaced(doc, path, DELETE)
        if isinstance(node, bool):
            yield pointer, "a number for a boolean", replaced(doc, path, 1)
        elif isinstance(node, (int, float)):
            yield pointer, "negated less one", replaced(doc, path, -node - 1)
            yield pointer, "zero", replaced(doc, path, 0)
            yield pointer, "a string for a number", replaced(doc, path, "1")
        elif isinstance(node, str):
            yield pointer, "a number for a string", replaced(doc, path, 5)
            yield pointer, "empty", replaced(doc, path, "")


def disagreements(name, doc, reader, unstated):
    """The mutants on which the schema and `reader` (None: accepted, else the message) differ,
    less those the reader refuses for a rule in `unstated` (message fragments)."""
    v = validator(name)
    out = []
    for pointer, what, mutant in mutants(doc):
        schema_ok = v.is_valid(mutant)
        message = reader(mutant)
        if schema_ok == (message is None):
            continue
        if schema_ok and any(rule in message for rule in unstated):
            continue
        out.append(f"{pointer} {what}: schema {'accepts' if schema_ok else 'refuses'}, reader "
                   f"{'accepts' if message is None else 'refuses: ' + message[:160]}")
    return out


# The ship reader's rules that JSON Schema cannot state.
SHIP_UNSTATED = ("greater than the previous one",  # the open-water advance ratios strictly increasing
                 "at most the depth",              # the draft at most the depth
                 "a name not used by another",     # unique rudder and propeller names
                 "one per advance ratio")          # equal lengths of the open-water columns


@pytest.mark.parametrize("path", SHIP_DIFFERENTIAL, ids=lambda p: p.name)
def test_the_ship_schema_says_what_the_ship_reader_says(path):
    def reader(doc):
        try:
            dissel.load_ship(doc, base_dir=str(path.parent))
            return None
        except ValueError as e:
            return str(e)
    assert disagreements("ship", json.loads(path.read_text()), reader, SHIP_UNSTATED) == []


def program_reader(tmp_path, args_of):
    """A reader that writes the document beside the original and runs the program on it: None
    when it exits 0, the message on exit 2 (bad input); anything else fails the test."""
    def reader(doc):
        target = tmp_path / "mutant.json"
        target.write_text(json.dumps(doc))
        out = tmp_path / "out"
        r = subprocess.run([CLI, *args_of(target, out)], capture_output=True, text=True)
        assert r.returncode in (0, 2, 4), r.stderr
        return None if r.returncode != 2 else r.stderr
    return reader


def relocated(doc, key, folder):
    """The document with its relative path `key` made absolute, so that it can move."""
    return dict(doc, **{key: str((folder / doc[key]).resolve())})


def test_the_case_schema_says_what_the_case_reader_says(tmp_path):
    path = SOURCE / "data" / "cases" / "kvlcc2-zigzag-10.json"
    doc = relocated(json.loads(path.read_text()), "ship", path.parent)
    reader = program_reader(tmp_path, lambda f, out: ["simulate", str(f), "--out", str(out)])
    # The reader opens the ship file (a path that names no file is refused there).
    assert disagreements("case", doc, reader, ("a readable file",)) == []


def test_the_sweep_schema_says_what_the_sweep_reader_says(tmp_path):
    path = SOURCE / "data" / "sweeps" / "kvlcc2-rudder-area.json"
    doc = relocated(json.loads(path.read_text()), "ship", path.parent)
    reader = program_reader(tmp_path, lambda f, out: ["sweep", str(f), "--out", str(out), "--quiet"])
    # The reader opens the ship file and patches it: what the ship refuses, and a rudder
    # beyond the ship's stop, a schema of the sweep cannot know.
    unstated = ("a readable file", "as the sweep", "within the rudder's", "a pointer to a value of")
    assert disagreements("sweep", doc, reader, unstated) == []
