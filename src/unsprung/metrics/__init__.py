"""Ride metrics: ISO 2631-1 weightings, KPIs and measured records.

- :mod:`~unsprung.metrics.quantities`: the one table of every KPI and run check, its key,
  unit and definition;
- :mod:`~unsprung.metrics.weighting`: Wv, Wms (Zuo & Nayfeh, thesis eqs. 2.13/2.14), exact
  Wk and Wf, applied in the frequency domain (``apply_weighting``);
- :mod:`~unsprung.metrics.kpi`: VDV, MSDV, a_peak, σ_Fz (eq. 2.16), e_c (eq. 2.17),
  ``ride_comfort`` of a record and the frequency-domain index J (``performance_index``);
- :mod:`~unsprung.metrics.records`: reading a vertical-acceleration record from CSV
  (``read_record``), with the input checks of ``unsprung metrics``;
- :mod:`~unsprung.metrics.doubt`: how far a run's KPIs can be trusted, graded from its run
  checks (``assess``).
"""
