"""The repository stands on its own (CTest "repository: ...", pytest).

1. No file refers to anything outside the repository: no absolute paths of a developer's machine, no
   ../shared folder, none of the background notes that are not part of the project (the design
   sketch, the style guide, the fact sheets: the project's own are docs/architecture.md and
   docs/facts/*.md).
2. Every docs/... file named anywhere exists.
3. The general planner (pddl/) includes nothing of declutter but common/ and pddl/.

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
