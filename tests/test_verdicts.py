"""Replication of verdicts on a second, disjoint seed sample (studies/verdicts.py)."""

from __future__ import annotations

import pandas as pd

from damper_analysis.studies import verdicts as V


def test_replication_says_which_verdicts_hold_on_a_second_sample():
    """Established only when both samples resolve the same way; a flip or a verdict resolved
    on one sample only is not reproducible; a test scored on neither stays as it is."""
    first = ["supported", "refuted", "supported", "not resolved", "refuted", "not scored"]
    second = ["supported", "refuted", "refuted", "not resolved", "not resolved", "not scored"]
    a = pd.DataFrame({"set": list("abcdef"), "test": "t", "verdict": first})
    b = pd.DataFrame({"set": list("abcdef"), "test": "t", "verdict": second})
    r = V.replication(a, b).set_index("set")["replication"]
    assert r.to_dict() == {
        "a": "established",
        "b": "established",
        "c": "flipped",
        "d": "not resolved on either",
        "e": "not replicated",
        "f": "not scored / not scored",
    }
    # keys missing from a table are not matched on (here: no engine, no measure columns)
    assert list(V.replication(a, b).columns) == ["set", "test", "verdict_first", "verdict_second", "replication"]


def test_a_replicate_runs_the_study_on_its_own_seeds():
    """config hypotheses.seeds replaces the study file's seeds: the replicate's runs are on
    those seeds only, disjoint from the first sample's."""
    import yaml
    from conftest import ROOT as REPO

    from damper_analysis.studies import hypotheses as H

    config = yaml.safe_load((REPO / "config" / "config.yaml").read_text())
    study = REPO / config["hypotheses"]["study"]
    first = H.load_hypotheses(study, config["overrides"])
    second = H.load_hypotheses(study, config["overrides"], seeds=[7, 8, 9, 10, 11, 12])
    assert second.seeds == (7, 8, 9, 10, 11, 12) and not set(first.seeds) & set(second.seeds)
    runs = {seed for name in second.sets for *_, seed in second.run_keys(name)}
    assert runs == set(second.seeds)
