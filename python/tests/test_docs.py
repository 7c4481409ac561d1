"""docs/python.md's ablation example, extracted from the page and run as it stands."""
import os
import re
import subprocess
import sys

from conftest import SOURCE


def test_the_ablation_example_of_docs_python_md_runs(tmp_path):
    page = (SOURCE / "docs" / "python.md").read_text()
    block = re.search(r"<!-- python example: begin -->\n```python\n(.*?)```\n<!-- python example: end -->",
                      page, re.S)
    assert block, "docs/python.md has no python example between the markers"
    script = tmp_path / "ablation.py"
    script.write_text(block.group(1))
    env = dict(os.environ, POIPLAN_CONFIGS=str(SOURCE / "configs"))
    # Its own process, as a reader runs it (bench forks its workers from a quiet process).
    r = subprocess.run([sys.executable, str(script)], capture_output=True, text=True, env=env,
                       cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    lines = r.stdout.strip().splitlines()
    assert lines[0].split()[:2] == ["searcher", "map"]
    table = [line.split() for line in lines[1:]]
    assert [(t[0], t[1]) for t in table] == [("hybrid_astar", "heuristic_map"), ("hybrid_astar", "esdf_map"),
                                             ("astar", "heuristic_map"), ("astar", "esdf_map")]
    for t in table:
        ok, total = map(int, t[2].split("/"))
        assert total == 2 and ok >= 1, lines  # every combination plans at least one of two
