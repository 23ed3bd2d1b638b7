"""``unsprung bench``: what a simulated second costs, measured against MuJoCo's own limit.

- :mod:`~unsprung.study.bench.limit`: MuJoCo's limit, the bare plane step, and a study
  timed between two measurements of it (``bracketed``);
- :mod:`~unsprung.study.bench.measure`: the benchmark's figures (``run_bench``,
  ``format_bench``);
- :mod:`~unsprung.study.bench.scaling`: throughput against cars per batch and workers
  (``--scaling``);
- :mod:`~unsprung.study.bench.sweep`: the 200-run sweep against MuJoCo's limit
  (``ratio_sweep_to_limit``) and the kernels' compile time (``compile_s``).
"""
