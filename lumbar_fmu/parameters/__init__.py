"""Parameters and data: every constant with its source (``constants``), the data tables
(``tables``, ``data/*.csv``), the bodies, joints and muscle groups by name (``anatomy``), the
subjects, the activation states and the sensitivity study's variables. Nothing here imports the
rest of the package."""
