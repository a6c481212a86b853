"""The hypothesis study (studies/protocol.py): the paper's studies under named sets of assumptions, scored
against the paper's trends, each hypothesis judged by criteria stated before the runs.

A study file (config/studies/hypotheses.yaml) names the paper's case table, the packing
seeds (shared by every case of a study), the engine, and the *sets*. A set is the paper's
studies with some assumptions changed (scene overrides for every case, per study or per
case; a damping constant anchored on a named contact; a sweep of one case's contact
parameters; a reading of the decay time), a hypothesis in words with what would support
and what would refute it, and `tests`: the same criteria as machine checks, applied to the
runs by `verdicts`. Every set refits the box damper C on each study's fit case (as the
paper studies do), unless it takes another set's fit (`calibration: {from: set}`) because
its fit case is that set's very scene, and reads another set's runs of the same scenes
(`shared`, or `share_all` for a set that only reads them differently) instead of running
them again.

Overrides of a case, later wins: the pipeline config's `overrides`, the paper study's and
case's, the set's (all studies), the set's per study, the set's per case, the packing seed,
the calibrated C. A case the scene model refuses under a set (e.g. a damping constant
beyond the no-rebound limit) is left out of that set, with the message kept (`refused`).

Scores per set x study x measure (decay_time measures: crossing, fit, knee); no order,
tau or p_order where a case has a seed without a value (it did not decay: `not_decayed`):
- kendall_tau of the order of the seed means against the paper's simulated order;
- p_order: the fraction of bootstrap resamples of the packing seeds (drawn jointly for all
  cases of a study: the seeds are shared) whose order of means is the paper's full order;
- rms_log: the RMS over the non-fitted cases of log(T / T_fit) - log(P / P_fit), T ours, P
  the paper's simulated times, _fit the study's fit case: the shape of the trend, free of
  the overall time scale C sets.

The study by its parts: spec.py (the file, validated, and what each set runs and reads),
scores.py (the scores, the case table, the headline measure), verdicts.py (the tests
applied to the runs), report.py (the tables for the report), figures.py (its figures).
"""

from damper_analysis.studies.hypotheses.report import cpu_seconds, html_table, plain, study_info
from damper_analysis.studies.hypotheses.scores import case_table, headline_choice, score, scores_table
from damper_analysis.studies.hypotheses.spec import (
    MEASURES,
    TEST_KINDS,
    HypothesesSpec,
    HypothesisSet,
    HypothesisStudy,
    Test,
    fit_overrides,
    load_hypotheses,
    run_overrides,
)
from damper_analysis.studies.hypotheses.verdicts import (
    ALPHA,
    HEADLINE,
    Comparison,
    calibration_ok,
    compare,
    overall,
    paired_difference,
    set_verdicts,
    verdicts,
)
from damper_analysis.studies.tables import StudyError

__all__ = [
    "ALPHA",
    "HEADLINE",
    "MEASURES",
    "TEST_KINDS",
    "Comparison",
    "HypothesesSpec",
    "HypothesisSet",
    "HypothesisStudy",
    "StudyError",
    "Test",
    "calibration_ok",
    "case_table",
    "compare",
    "cpu_seconds",
    "fit_overrides",
    "headline_choice",
    "html_table",
    "load_hypotheses",
    "overall",
    "paired_difference",
    "plain",
    "run_overrides",
    "score",
    "scores_table",
    "set_verdicts",
    "study_info",
    "verdicts",
]
