"""Condition-monitoring analysis (numpy only; no bag or offline imports).

- ``analysis``: BlockAnalyzer (indicators, envelope, impulse attribution, gaps);
- ``configure``: an analyzer set up from a stream_info (node and ``analyze``).
"""

__all__ = ["analysis", "configure"]
