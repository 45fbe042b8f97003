"""The filter comparisons of seed §4.6 and Appendices A-B (``kind: filter_bench``): a rigid
body's true motion, its sampled sensors and the filters under test side by side, their
metrics and plots."""
