"""The shape of the package, held: a rule about an env family, a game mode, a gesture mapping or an
agent format lives in its registry, not in a string switch elsewhere; and no two packages import
each other, at module level or inside a function."""

from __future__ import annotations

import ast
import itertools
import re
from pathlib import Path

PACKAGE = Path(__file__).resolve().parents[2] / "gesture_gym"
REGISTRIES = ("game/families/", "game/modes/", "control/mappings.py", "agents/formats.py")
SWITCHED = {"family", "kind", "mode", "mapping", "feature", "format"}  # names a rule is looked up by
# the same names for other things: a path's file type, a rating's competitor (a player or an agent),
# a class server message's type
OTHER_MEANINGS = {("outputs.py", "kind"), ("commands/ratings.py", "kind"), ("classroom/app.py", "kind")}


def _modules() -> list[tuple[str, ast.Module]]:
    return [(p.relative_to(PACKAGE).as_posix(), ast.parse(p.read_text(encoding="utf-8")))
            for p in sorted(PACKAGE.rglob("*.py"))]


def _name(node: ast.expr) -> str | None:
    if isinstance(node, ast.Name):
        return node.id
    return node.attr if isinstance(node, ast.Attribute) else None


def _literal(node: ast.expr) -> bool:
    """A string, or a tuple / list / set of them."""
    if isinstance(node, ast.Constant):
        return isinstance(node.value, str)
    return isinstance(node, ast.Tuple | ast.List | ast.Set) and bool(node.elts) and all(
        map(_literal, node.elts))


def switches(rel: str, tree: ast.Module) -> list[str]:
    """`x.family == "pendulum"`-like tests in a module: 'file:line: source'."""
    out = []
    for node in ast.walk(tree):
        if not isinstance(node, ast.Compare) or not all(
                isinstance(op, ast.Eq | ast.NotEq | ast.In | ast.NotIn) for op in node.ops):
            continue
        sides = [node.left, *node.comparators]
        names = {n for n in map(_name, sides) if n in SWITCHED and (rel, n) not in OTHER_MEANINGS}
        if names and any(map(_literal, sides)):
            out.append(f"{rel}:{node.lineno}: {ast.unparse(node)}")
    return out


def test_switch_finder_sees_the_switches_it_is_for():
    tree = ast.parse('if s.kind == "cartpole" or mode in ("watch", "assist") or x.mapping != "roll": pass\n'
                     'if render_mode == "human" or kind == other or family is None: pass')
    assert [line.split(": ", 1)[1] for line in switches("x.py", tree)] == [
        "s.kind == 'cartpole'", "mode in ('watch', 'assist')", "x.mapping != 'roll'"]


def test_no_family_kind_or_mode_switch_outside_the_registries():
    found = [line for rel, tree in _modules() if not rel.startswith(REGISTRIES)
             for line in switches(rel, tree)]
    assert found == [], "a rule outside its registry:\n" + "\n".join(found)


STATIC = PACKAGE / "classroom" / "static"
_RULE = r"\w*(?:family|kind|mode)\b"
JS_SWITCH = re.compile(rf"{_RULE}\s*[!=]==?\s*[\"'`]|[\"'`]\s*[!=]==?\s*[\w.]*?{_RULE}", re.IGNORECASE)


def js_switches(source: str) -> list[str]:
    """`family === "pendulum"`-like tests in a script: the lines."""
    return [line.strip() for line in source.splitlines() if JS_SWITCH.search(line)]


def test_the_script_check_finds_a_switch():
    assert js_switches('if (family === "pendulum") {\n  x = 1;\n} else if ("cartpole" == c.family) {}') == [
        'if (family === "pendulum") {', '} else if ("cartpole" == c.family) {}']
    assert js_switches('const draw = DRAWERS[drawer] || DRAWERS.numbers;') == []


def test_the_class_pages_draw_by_a_registry_of_drawers_the_families_name():
    """No family switch in the class pages' scripts; each family's `drawer` is an entry of draw.js."""
    from gesture_gym.game import families

    scripts = sorted(STATIC.glob("*.js"))  # our own (vendor/ holds MediaPipe's)
    found = [f"{p.name}: {line}" for p in scripts for line in js_switches(p.read_text(encoding="utf-8"))]
    assert found == [], "a family switch in a class page's script:\n" + "\n".join(found)
    draw = (STATIC / "draw.js").read_text(encoding="utf-8")
    table = draw[draw.index("export const DRAWERS = {"):draw.index("\n};")]
    drawers = set(re.findall(r"^  (\w+)\(g, obs, w, h\)", table, re.M))
    named = {rules.drawer for rules in [families.DEFAULT, *families.FAMILIES.values()]}
    assert named <= drawers and "numbers" in drawers, named - drawers


TESTS = PACKAGE.parent / "tests"


def misplaced_tests(tests: Path = TESTS, package: Path = PACKAGE) -> list[str]:
    """Test files not at tests/<package>/test_<module>[_<aspect>].py for a module of that package
    (tests/project/ holds what pins the project as a whole)."""
    out = []
    for path in sorted(tests.rglob("test_*.py")):
        rel = path.relative_to(tests)
        if rel.parts[0] == "project":
            continue
        folder = package.joinpath(*rel.parts[:-1])
        names = {p.stem for p in folder.glob("*.py")} | {p.parent.name for p in folder.glob("*/__init__.py")}
        if folder != package:
            names.add(folder.name)  # the package's own __init__
        name = path.stem.removeprefix("test_")
        if not any(name == n or name.startswith(n + "_") for n in names):
            out.append(rel.as_posix())
    return out


def test_the_layout_check_finds_a_misplaced_test(tmp_path: Path):
    (tmp_path / "pkg" / "game").mkdir(parents=True)
    (tmp_path / "pkg" / "game" / "match.py").write_text("")
    for rel in ("game/test_match.py", "game/test_match_edges.py", "game/test_game.py", "game/test_rules.py",
                "test_rules.py", "project/test_docs.py"):
        (tmp_path / "tests" / rel).parent.mkdir(parents=True, exist_ok=True)
        (tmp_path / "tests" / rel).write_text("")
    assert misplaced_tests(tmp_path / "tests", tmp_path / "pkg") == ["game/test_rules.py", "test_rules.py"]


def test_each_test_file_sits_beside_the_module_it_pins():
    assert misplaced_tests() == [], "move to tests/<package>/test_<module>.py (tests/conftest.py says how)"


def _unit(module: str) -> str | None:
    """The package (or top-level module) of gesture_gym that `module` is in."""
    parts = module.split(".")
    return parts[1] if parts[0] == "gesture_gym" and len(parts) > 1 else None


def imports_between_packages() -> dict[str, dict[str, str]]:
    """unit -> {unit it imports: the first file that does}, over every import, however deep."""
    graph: dict[str, dict[str, str]] = {}
    for rel, tree in _modules():
        here = rel.split("/")[0].removesuffix(".py")
        for node in ast.walk(tree):
            if isinstance(node, ast.Import):
                targets = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom) and node.module and not node.level:
                targets = ([f"gesture_gym.{a.name}" for a in node.names] if node.module == "gesture_gym"
                           else [node.module])
            else:
                continue
            for unit in filter(None, map(_unit, targets)):
                if unit != here:
                    graph.setdefault(here, {}).setdefault(unit, rel)
    return graph


def cycles(graph: dict[str, dict[str, str]]) -> list[list[str]]:
    """Each import cycle found by a depth-first walk, as the units around it."""
    found, done = [], set()

    def walk(unit: str, path: list[str]) -> None:
        for nxt in sorted(graph.get(unit, {})):
            if nxt in path:
                found.append([*path[path.index(nxt):], nxt])
            elif nxt not in done:
                walk(nxt, [*path, nxt])
        done.add(unit)

    for unit in sorted(graph):
        walk(unit, [unit])
    return found


def test_cycle_finder_finds_a_cycle():
    assert cycles({"a": {"b": "a.py"}, "b": {"c": "b.py"}, "c": {"a": "c.py"}}) == [["a", "b", "c", "a"]]
    assert cycles({"a": {"b": "a.py"}, "b": {}}) == []


def test_no_two_packages_import_each_other():
    graph = imports_between_packages()
    assert "game" in graph["play"] and "envs" in graph["game"]  # the walk sees imports at all
    found = cycles(graph)
    said = [" -> ".join(c) + "  (" + ", ".join(graph[a][b] for a, b in itertools.pairwise(c)) + ")"
            for c in found]
    assert found == [], "import cycles:\n" + "\n".join(said)


def test_envs_import_nothing_of_the_rest():
    assert set(imports_between_packages().get("envs", {})) <= {"errors"}


def _module_name(rel: str) -> str:
    parts = ["gesture_gym", *rel.removesuffix(".py").split("/")]
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def imports_between_modules() -> dict[str, dict[str, str]]:
    """module -> {gesture_gym module it imports: the file}, at module level or inside a function."""
    known = {_module_name(rel) for rel, _ in _modules()}
    graph: dict[str, dict[str, str]] = {}
    for rel, tree in _modules():
        here = _module_name(rel)
        for node in ast.walk(tree):
            if isinstance(node, ast.Import):
                targets = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom) and node.module and not node.level:
                targets = [f"{node.module}.{a.name}" if f"{node.module}.{a.name}" in known else node.module
                           for a in node.names]
            else:
                continue
            for target in targets:
                if target in known and target != here and not here.startswith(target + "."):
                    graph.setdefault(here, {}).setdefault(target, rel)
    return graph


def test_no_two_modules_import_each_other():
    graph = imports_between_modules()
    assert "gesture_gym.game.families" in graph["gesture_gym.game.opponents"]  # the walk resolves names
    found = cycles(graph)
    assert found == [], "import cycles between modules:\n" + "\n".join(" -> ".join(c) for c in found)
