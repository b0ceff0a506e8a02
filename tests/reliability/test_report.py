"""The committed Reliability section (benchmarks/report/reliability.md) is what its script renders
from the committed figures (reliability.json), and those figures say every trial passed."""

import json
from pathlib import Path

from ._harness import load

REPORT = Path(__file__).resolve().parents[2] / "benchmarks" / "report"


def test_section_matches_its_figures_and_every_trial_passed():
    res = json.loads((REPORT / "reliability.json").read_text())
    assert (REPORT / "reliability.md").read_text() == load().render(res)
    kr = res["kill_resume"]
    assert len(kr) >= 30 and all(t["ok"] for t in kr)
    assert {t["signal"] for t in kr} == {"SIGINT", "SIGTERM", "SIGKILL"}
    assert sum(0 < t["points_stored"] < 202 for t in kr) >= 10  # many killed inside the solve
    dk = res["deviations_kill_resume"]
    assert len(dk) >= 9 and all(d["ok"] for d in dk)
    assert res["worker_loss"] and all(w["ok"] for w in res["worker_loss"])
    assert res["scheduler_loss"] and all(s["ok"] for s in res["scheduler_loss"])
    assert res["fuzz"]["other"] == 0 and res["fuzz"]["cases"] >= 1000 and res["fuzz"]["tables"] > 0
    cases = {m["case"] for m in res["memory"]}
    assert {"cap_1e4", "axisym_1e3"} <= cases
