"""The comparison's report: what a reader opens after ``unsprung compare``.

- :mod:`~unsprung.study.report.summary`: ``summary.md`` beside the thesis's Tables 6.1–6.8,
  findings reproduced / contradicted / undecided (``render_summary``);
- :mod:`~unsprung.study.report.takeaways`: the sentences the summary opens with, each made
  from the results it states;
- :mod:`~unsprung.study.report.discussion`: "Where and why we differ", from what was run;
- :mod:`~unsprung.study.report.figures`: the per-case KPI and signal figures, the overview;
- :mod:`~unsprung.study.report.signals`: a run's time histories and spectra, condensed for
  the figures;
- :mod:`~unsprung.study.report.html`: ``report.html``, the summary as one self-contained page;
- :mod:`~unsprung.study.report.style`: the one figure set-up (backend, law colours, PNG bytes)
  of every plot the project draws.
"""
