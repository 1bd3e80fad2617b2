"""Independent checks of any method's plan: ``verify`` (exact integration of the
segments against every limit, continuity and the waypoints), ``compare`` (the
methods side by side: durations, deviations from the polyline, torques),
``deviation`` (its compiled kernels)."""
