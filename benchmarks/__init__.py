"""Performance targets of activitykg, run by ``make bench`` (``python -m benchmarks``).

Each ``bench_*.py`` module has ``run(report)``; it measures the project's code and a baseline in
the same run (so machine noise cancels in the ratio) and states its targets.
"""
