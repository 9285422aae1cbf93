"""Analysis of results: injury risk and criteria (``risk``), the one result summary of every JSON
output (``summary``), text reports (``report``) and plots (``plotting``)."""
