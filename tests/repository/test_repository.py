"""The repository stands on its own (CTest "repository: ...", pytest).

1. No file refers to anything outside the repository: no absolute paths of a developer's machine, no
   ../shared folder, none of the background notes that are not part of the project (the design
   sketch, the style guide, the fact sheets: the project's own are docs/architecture.md and
   docs/facts/*.md).
2. Every docs/... file named anywhere exists.
3. The general planner (pddl/) includes nothing of declutter but common/ and pddl/.
4. No function body in the product's C++ sources is longer than 100 lines (docs/architecture.md,
   "the rules of the house"): a brace counter that skips comments, string and char literals,
   preprocessor lines and namespace braces finds each body and counts its lines, both braces' lines
   included.

Run: python3 -m pytest tests/repository (the repository root is found from this file, or given as
DECLUTTER_SOURCE_DIR).
"""

import os
import re
import subprocess
from pathlib import Path

import pytest

ROOT = Path(os.environ.get("DECLUTTER_SOURCE_DIR", Path(__file__).resolve().parents[2]))
THIS = Path(__file__).resolve()

# Names are split so that this file does not match its own patterns.
_NOTES = ["DESIGN" + r"\.md", "STYLE" + r"\.md", "original-implementation" + r"\.md", "mujoco-notes" + r"\.md"]
OUTSIDE = re.compile(r"(/work/|\.\./shared|shared/fa" + r"cts|(?<![/A-Za-z_])fa" + r"cts/|" + "|".join(_NOTES) + ")")
DOC_NAME = re.compile(r"docs/[A-Za-z0-9_./-]*[A-Za-z0-9_]\.(?:md|png)")
INCLUDE = re.compile(r'^#include "([^"]+)"')
MD_LINK = re.compile(r"\]\(([^)\s]+)\)")
BINARY = {".png", ".pcd", ".jpg", ".gz", ".bin"}


def repository_files(root):
    """The files of the repository: git's list (tracked, and untracked but not ignored) in a git
    checkout, otherwise every file outside build*/ and hidden folders."""
    root = Path(root)
    files = []
    if (root / ".git").exists():
        try:
            out = subprocess.run(["git", "ls-files", "--cached", "--others", "--exclude-standard"], cwd=root,
                                 check=True, capture_output=True, text=True).stdout
            files = [line for line in out.splitlines() if line]
        except (OSError, subprocess.CalledProcessError):
            files = []
    if not files:
        for p in root.rglob("*"):
            rel = p.relative_to(root)
            if p.is_file() and not any(part.startswith(".") or part.startswith("build") for part in rel.parts[:-1]):
                files.append(rel.as_posix())
    return sorted(f for f in files if (root / f).is_file() and Path(f).suffix not in BINARY
                  and (root / f).resolve() != THIS)


def findings(root):
    """Every problem found under `root`, as 'file:line: what' strings."""
    root = Path(root)
    out = []
    for rel in repository_files(root):
        try:
            text = (root / rel).read_text(encoding="utf-8")
        except UnicodeDecodeError:
            continue
        for n, line in enumerate(text.splitlines(), 1):
            if rel.endswith(".md"):
                # Markdown links are relative to the file: they must resolve inside the repository.
                for link in MD_LINK.finditer(line):
                    target = link.group(1).split("#")[0]
                    if not target or re.match(r"[a-z]+:", target):
                        continue
                    path = ((root / rel).parent / target).resolve()
                    if root.resolve() not in path.parents and path != root.resolve() or not path.exists():
                        out.append(f"{rel}:{n}: links to {target}, which is not a file of the repository")
                line = MD_LINK.sub("]()", line)
            m = OUTSIDE.search(line)
            if m:
                out.append(f"{rel}:{n}: refers outside the repository ('{m.group(1)}')")
            for doc in DOC_NAME.finditer(line):
                if not (root / doc.group(0)).exists():
                    out.append(f"{rel}:{n}: names {doc.group(0)}, which does not exist")
            if rel.startswith("pddl/"):
                inc = INCLUDE.match(line)
                if inc and not re.match(r"(common|pddl)/", inc.group(1)):
                    out.append(f"{rel}:{n}: the general planner includes {inc.group(1)} "
                               "(pddl/ may include only common/ and pddl/)")
    return out


def test_the_repository_refers_to_nothing_outside_it_and_every_named_doc_exists():
    found = findings(ROOT)
    assert not found, "\n".join(found)
    assert (ROOT / "docs" / "architecture.md").exists()


def test_the_check_finds_each_kind_of_bad_reference(tmp_path):
    (tmp_path / "pddl").mkdir()
    (tmp_path / "docs").mkdir()
    up = ".."
    (tmp_path / "a.h").write_text(f"// see {up}/shared/notes.txt\n")
    (tmp_path / "b.cc").write_text("// as in DESIGN" + ".md\n")
    (tmp_path / "c.txt").write_text("x\nsee docs/missing.md\n")
    (tmp_path / "d.md").write_text("from fa" + "cts/kinect.md\n")
    (tmp_path / "e.sh").write_text("cat /wo" + "rk/x\n")
    (tmp_path / "pddl" / "x.h").write_text('#include "common/error.h"\n#include "planning/predicates.h"\n')
    (tmp_path / "docs" / "ok.md").write_text("see docs/ok.md and docs/facts/none.md\n")
    (tmp_path / "docs" / "links.md").write_text("[ok](ok.md) [web](https://example.org) [gone](facts/gone.md) [up](../../x.md)\n")
    found = findings(tmp_path)
    expected = [
        "a.h:1: refers outside the repository",
        "b.cc:1: refers outside the repository",
        "c.txt:2: names docs/missing.md, which does not exist",
        "d.md:1: refers outside the repository",
        "e.sh:1: refers outside the repository",
        "pddl/x.h:2: the general planner includes planning/predicates.h",
        "docs/ok.md:1: names docs/facts/none.md, which does not exist",
        "docs/links.md:1: links to facts/gone.md, which is not a file of the repository",
        "docs/links.md:1: links to ../../x.md, which is not a file of the repository",
    ]
    for e in expected:
        assert any(f.startswith(e) for f in found), (e, found)
    assert len(found) == len(expected), found


def test_a_clean_tree_passes(tmp_path):
    (tmp_path / "docs" / "facts").mkdir(parents=True)
    (tmp_path / "docs" / "facts" / "wam.md").write_text("# wam\n")
    (tmp_path / "a.h").write_text("// see docs/facts/wam.md §1.1\n")
    (tmp_path / "docs" / "index.md").write_text("[the arm](facts/wam.md), [the code](../a.h)\n")
    (tmp_path / "pddl").mkdir()
    (tmp_path / "pddl" / "p.h").write_text('#include "pddl/parser.h"\n#include <string>\n')
    assert findings(tmp_path) == []


if __name__ == "__main__":
    raise SystemExit(pytest.main([__file__, "-q"]))


def test_the_ros_package_files_are_well_formed():
    """package.xml and the launch files parse; every $(find declutter)/PATH they name exists; the RViz
    configuration is YAML and shows the topics RosBackend publishes by default."""
    import json
    import xml.dom.minidom

    manifest = xml.dom.minidom.parse(str(ROOT / "package.xml"))
    assert manifest.getElementsByTagName("name")[0].firstChild.data == "declutter"
    launches = sorted((ROOT / "launch").glob("*.launch"))
    assert {p.name for p in launches} >= {"sim.launch", "robot.launch", "executor.launch"}
    for path in launches:
        text = path.read_text()
        xml.dom.minidom.parseString(text)  # raises on malformed XML (e.g. "--" inside a comment)
        for rel in re.findall(r"\$\(find declutter\)/([^\s\"')]+)", text):
            if rel.startswith("build/"):
                continue  # the build output, not part of the repository
            assert (ROOT / rel).exists(), f"{path.name} names $(find declutter)/{rel}, which does not exist"
    yaml = pytest.importorskip("yaml")
    rviz = yaml.safe_load((ROOT / "launch" / "declutter.rviz").read_text())
    displays = {d["Class"]: d for d in rviz["Visualization Manager"]["Displays"]}
    defaults = json.loads((ROOT / "control" / "ros" / "wam_ros.json").read_text())
    assert displays["rviz/MarkerArray"]["Marker Topic"] == defaults["markers_topic"]
    assert displays["rviz/PointCloud2"]["Topic"] == "/declutter/sensed/points"
    assert rviz["Visualization Manager"]["Global Options"]["Fixed Frame"] == defaults["base_frame"]


# ---------------------------------------------------------------------------------------------------
# 4. Functions of at most 100 lines.
# ---------------------------------------------------------------------------------------------------

MAX_FUNCTION_LINES = 100
PRODUCT_DIRS = ["common", "perception", "planning", "pddl", "control", "sim", "tools", "python"]

def strip_code(text):
    """`text` with comments, string and char literals and preprocessor lines blanked (newlines kept)."""
    out = []
    i, n = 0, len(text)
    line_start = True
    while i < n:
        c = text[i]
        if c == "\n":
            out.append(c); i += 1; line_start = True; continue
        if line_start and c == "#":
            while i < n and text[i] != "\n":
                if text[i] == "\\" and i + 1 < n and text[i + 1] == "\n":
                    out.append("\n"); i += 2; continue
                i += 1
            continue
        if not c.isspace():
            line_start = False
        if text.startswith("//", i):
            while i < n and text[i] != "\n":
                i += 1
            continue
        if text.startswith("/*", i):
            end = text.find("*/", i + 2)
            end = n if end < 0 else end + 2
            out.append("\n" * text.count("\n", i, end)); i = end; continue
        if c == '"':
            m = re.search(r'(?:\b|(?<=[^A-Za-z0-9_]))(?:u8|u|U|L)?R$', text[max(0, i - 3):i])
            if m and text[i - 1] == "R":
                raw = re.match(r'"([^()\\\s]{0,16})\(', text[i:])
                if raw:
                    close = ")" + raw.group(1) + '"'
                    end = text.find(close, i + len(raw.group(0)))
                    end = n if end < 0 else end + len(close)
                    out.append('""' + "\n" * text.count("\n", i, end)); i = end; continue
            j = i + 1
            while j < n and text[j] != '"' and text[j] != "\n":
                j += 2 if text[j] == "\\" else 1
            out.append('""'); i = j + 1; continue
        if c == "'":
            k = i - 1
            while k >= 0 and (text[k].isalnum() or text[k] in "_.'"):
                k -= 1
            if k + 1 < i and text[k + 1].isdigit():  # a digit separator (1'000)
                i += 1; continue
            j = i + 1
            while j < n and text[j] != "'" and text[j] != "\n":
                j += 2 if text[j] == "\\" else 1
            out.append("' '"); i = j + 1; continue
        out.append(c); i += 1
    return "".join(out)

_QUALIFIERS = {"const", "noexcept", "override", "final", "mutable", "volatile", "&", "&&", ")", "}"}

def _depth0(head):
    """`head` with the insides of (), [] and <> blanked (one level kept as the brackets)."""
    out, depth = [], 0
    for ch in head:
        if ch in "([":
            if depth == 0:
                out.append(ch)
            depth += 1
        elif ch in ")]":
            depth = max(0, depth - 1)
            if depth == 0:
                out.append(ch)
        elif depth == 0:
            out.append(ch)
    return "".join(out)

def _classify(head):
    """What a '{' at declaration scope opens: 'scope' (namespace, class), 'function' or 'other'."""
    h = re.sub(r"\s+", " ", head).strip()
    h = re.sub(r"^template ?<.*?> ?(?=[A-Za-z_])", "", h)  # a template head
    if re.match(r"(inline )?namespace\b", h) or re.fullmatch(r'extern ""', h):
        return "scope"
    flat = _depth0(re.sub(r"\boperator ?(\(\)|[^\sA-Za-z_(]+)", "operator", h))
    if re.search(r"\benum\b", flat):
        return "other"
    if "(" not in flat:
        if re.match(r"(typedef )?(class|struct|union)\b", flat) and "=" not in flat:
            return "scope"
        return "other"
    before_params, _, after = flat.partition("(")
    if "=" in before_params:  # a variable: a namespace-scope lambda is a function, an initializer not
        return "function" if "[" in before_params.split("=", 1)[1] and flat.rstrip().endswith((")", "mutable")) else "other"
    last = re.findall(r"&&|[A-Za-z_0-9]+|\S", flat)[-1]
    if last in _QUALIFIERS:
        return "function"
    if re.search(r"\)[^:]*->", flat) and not re.search(r"\)[^:]*(?<!:):(?!:)", flat):
        return "function"  # a trailing return type
    return "other"  # a member initializer or a variable's braces

def _name(head):
    h = re.sub(r"\s+", " ", head).strip()
    flat = _depth0(h)
    if "=" in flat.partition("(")[0]:
        m = re.search(r"([A-Za-z_][A-Za-z_0-9:]*) ?=", flat)
        return m.group(1) if m else "lambda"
    m = re.search(r"((?:[A-Za-z_][A-Za-z_0-9]*(?:<[^()]*>)? ?:: ?)*~?(?:operator ?\S+?|[A-Za-z_][A-Za-z_0-9]*)) ?\(", h)
    return m.group(1).replace(" ", "") if m else h[:40]

def function_lengths(text):
    """(name, first line, body lines) of every function body in C++ `text`: a '{' at namespace or class
    scope whose head is a function's, to its matching '}', both brace lines counted"""
    code = strip_code(text)
    result = []
    stack = []  # per open brace: 'scope', 'function', 'other'
    head_start = 0
    line = 1
    i = 0
    func_open = None
    while i < len(code):
        c = code[i]
        if c == "\n":
            line += 1
        in_decl = all(s == "scope" for s in stack)
        if in_decl:
            if c == ";":
                head_start = i + 1
            elif c == "{":
                kind = _classify(code[head_start:i])
                if kind == "other":
                    # skip the braces as part of the head
                    depth, j = 0, i
                    while j < len(code):
                        if code[j] == "{":
                            depth += 1
                        elif code[j] == "}":
                            depth -= 1
                            if depth == 0:
                                break
                        j += 1
                    line += code.count("\n", i, j)
                    i = j + 1
                    continue
                stack.append(kind)
                if kind == "function":
                    func_open = (_name(code[head_start:i]), line)
                head_start = i + 1
            elif c == "}":
                if stack:
                    stack.pop()
                head_start = i + 1
        else:
            if c == "{":
                stack.append("block")
            elif c == "}":
                top = stack.pop()
                if top == "function":
                    name, first = func_open
                    result.append((name, first, line - first + 1))
                    head_start = i + 1
        i += 1
    return result


def long_functions(root, limit=MAX_FUNCTION_LINES):
    """'file:line: NAME has N lines' for every function body under the product's folders longer than
    `limit` lines."""
    root = Path(root)
    out = []
    for rel in repository_files(root):
        if rel.split("/")[0] not in PRODUCT_DIRS or Path(rel).suffix not in (".cc", ".h"):
            continue
        for name, first, n in function_lengths((root / rel).read_text(encoding="utf-8")):
            if n > limit:
                out.append(f"{rel}:{first}: {name} has {n} lines (at most {limit}: split it into named stages)")
    return out


def test_no_function_is_longer_than_100_lines():
    found = long_functions(ROOT)
    assert not found, "\n".join(found)


def test_the_function_counter_on_a_made_up_snippet(tmp_path):
    body = "".join(f"  x += {i};\n" for i in range(97))
    snippet = (
        "#include <string>  // { not a brace\n"
        "#define OPEN {\n"
        "namespace a::b {\n"
        "namespace {\n"
        "const int kTable[] = {1, 2, 3};\n"
        "enum class Kind { kA, kB };\n"
        "/* a comment { with a brace\n"
        "   over two lines } */\n"
        "int Short(int x) { return x; }\n"
        "struct Holder {\n"
        "  Holder(int a) : a_{a}, s_(\"}\") {\n"
        "    if (a > 0) { a_ = \'{\'; }\n"
        "  }\n"
        "  int Get() const { return a_; }\n"
        "  int a_;\n"
        "  std::string s_;\n"
        "};\n"
        "}  // namespace\n"
        "int Hundred(int x) {\n" + body + "  return x;\n}\n"
        "int HundredOne(int x) {\n" + body + "  auto f = [](int y) { return y; };\n  return f(x);\n}\n"
        "std::string Raw() {\n  return R\"(}}})\";\n}\n"
        "}  // namespace a::b\n"
    )
    found = function_lengths(snippet)
    lengths = {name: n for name, _, n in found}
    assert lengths == {"Short": 1, "Holder": 3, "Get": 1, "Hundred": 100, "HundredOne": 101, "Raw": 3}, found
    lines = {name: first for name, first, _ in found}
    assert lines["Short"] == 9 and lines["Holder"] == 11 and lines["Hundred"] == 19
    (tmp_path / "tools").mkdir()
    (tmp_path / "tests").mkdir()
    (tmp_path / "tools" / "x.cc").write_text(snippet)
    (tmp_path / "tests" / "x_test.cc").write_text(snippet)  # not a product folder
    assert long_functions(tmp_path) == [
        "tools/x.cc:119: HundredOne has 101 lines (at most 100: split it into named stages)"]
