"""Studies: the thesis's comparisons rebuilt, sweeps, their report, and the benchmark.

Base modules, which the packages and studies below import:

- :mod:`~unsprung.study.thesis`: the thesis's published tables, as data;
- :mod:`~unsprung.study.columns`: the columns of a run's row (``kpis.csv``, sweep tables) and
  the largest differences between two studies' rows;
- :mod:`~unsprung.study.ensemble`: seed ensembles, ratios to passive with 95 % intervals;
- :mod:`~unsprung.study.calibration`: named calibrations of the roads' and car's unknowns;
- :mod:`~unsprung.study.joint_fit`: fitting unknowns together to a reference from
  Latin-hypercube samples (the joint calibration's surrogates, fit, profiles);
- :mod:`~unsprung.study.provenance`: the software versions a result was made with;
- :mod:`~unsprung.study.progress`: progress of long work (a bar, or plain lines).

Packages:

- :mod:`~unsprung.study.report`: ``summary.md``, ``report.html``, figures and discussion;
- :mod:`~unsprung.study.sweep`: sweep specs, the Dask engine, batches, the run table;
- :mod:`~unsprung.study.bench`: ``unsprung bench`` and its scaling figure.

Studies, on top of those:

- :mod:`~unsprung.study.compare`: the full-car comparison, roads × speeds × controllers on the
  engine (``run_compare``, :class:`~unsprung.study.compare.CompareSettings`), ``kpis.csv``,
  ``results.json``;
- :mod:`~unsprung.study.scenario`: the body of the scenario scripts (one road and speed);
- :mod:`~unsprung.study.quarter`: the quarter-car study (figures, Tables 5.1/5.2,
  ``run_study``).
"""
