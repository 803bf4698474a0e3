"""Route studies from Python: load a study, run it, get the result tables as DataFrames.

The CLI's ``run``, ``sweep``, ``summary`` and ``plot`` commands only call this module, so a
notebook can do the same::

    import wavefoil_routes as wr

    study = wr.load_study("configs/study_default.yaml")
    study = wr.override_study(study, n_voyages=100, brake_power_kw=[686, 2150])
    res = wr.run_study(study, n_jobs=2)
    res.summary            # one row per cell (route, direction, brake power, thrust model, ...)
    res.voyages            # one row per voyage and cell
    res.histograms         # savings histograms (Figs. 17-20)
    res.convergence        # running mean saving (Fig. 21)
    res.write("results/default")
    res = wr.read_results("results/default")   # the same tables back, with their metadata

A study is split into *units* (route, direction, brake power): the ship without foils is the same
for every thrust model and for the zero-thrust variant, so these share one simulation of their
unit. The (unit, voyage slot) pairs of all units are cut into chunks of at most
``chunk_voyages`` voyages, each marched as one vectorised batch; a chunk is one task
(``n_jobs`` local worker processes, or a Dask cluster with ``backend="dask"``).
Results do not depend on ``n_jobs``, the backend or the chunk size (see
:mod:`wavefoil_routes.voyage.simulate` for the random streams).

The package follows the steps of a run:

* :mod:`.plan` -- the validated config, its units, foil variants and tasks;
* :mod:`.context` -- what the tasks need (ship physics, hindcast, routes, tables), opened once
  per process and cached, and the checks before any work (:func:`check_study`);
* :mod:`.executor` -- the tasks in this process, in worker processes or on Dask, and
  :func:`run_study`;
* :mod:`.results` -- the result tables (:class:`StudyResults`, :func:`read_results`);
* :mod:`.ensemble` -- ensembles of model variants run beside a study on the same voyages
  (:func:`run_ensemble`): the band of the saving and the one-at-a-time breakdown;
* :mod:`.stages` -- the stages an ensemble's runs share (the hindcast's track sampling, the
  march of the ship without foils, the foil ship) and the one pool of tasks of its marches.
"""

from __future__ import annotations

from ..output import TABLE_FILES
from .context import PowerAboveMCR, check_study
from .ensemble import BAND_COLUMNS, ENSEMBLE_COLUMNS, ENSEMBLE_FILE, run_ensemble
from .executor import BACKENDS, JobsCapped, StudyNote, resolve_jobs, run_study
from .plan import (
    MAX_CHUNK_VOYAGES,
    MIN_CHUNK_VOYAGES,
    Unit,
    load_study,
    override_study,
    study_units,
    study_variants,
)
from .results import StudyResults, read_results

__all__ = [
    "Unit",
    "StudyResults",
    "load_study",
    "override_study",
    "study_units",
    "check_study",
    "run_study",
    "read_results",
    "resolve_jobs",
    "StudyNote",
    "JobsCapped",
    "PowerAboveMCR",
    "BACKENDS",
    "TABLE_FILES",
    "MAX_CHUNK_VOYAGES",
    "MIN_CHUNK_VOYAGES",
    "study_variants",
    "run_ensemble",
    "ENSEMBLE_COLUMNS",
    "ENSEMBLE_FILE",
    "BAND_COLUMNS",
]
